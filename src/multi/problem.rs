//! What a multi-objective search minimises: [`MultiProblem`], several
//! objectives and the same constraint interface as a
//! [`Problem`](crate::Problem).

use crate::fingerprint::Fingerprint;
use crate::problem::{Bounds, EvaluationFailure, Problem};

/// The outcome of evaluating one point of a [`MultiProblem`]: its total
/// constraint violation (0 when every constraint holds), the objectives
/// having been written to the caller's slice.
pub type MultiResult = std::result::Result<f64, EvaluationFailure>;

/// A problem with several objectives, all minimised, and constraints.
///
/// It is [`Problem`](crate::Problem)'s sibling: box bounds, one point at a
/// time or a batch (override the batch to vectorise), a total constraint
/// violation that is zero exactly when the point is feasible, a
/// [`Fingerprint`] for checkpoints. A single-objective [`Problem`] is a
/// multi-objective one through [`OneObjective`].
///
/// ```
/// use hpsoga::Bounds;
/// use hpsoga::multi::{MultiProblem, MultiResult};
///
/// /// Schaffer's problem: x^2 against (x - 2)^2.
/// struct Schaffer(Bounds);
///
/// impl MultiProblem for Schaffer {
///     fn bounds(&self) -> &Bounds { &self.0 }
///     fn objective_count(&self) -> usize { 2 }
///     fn evaluate(&self, x: &[f64], objectives: &mut [f64]) -> MultiResult {
///         objectives[0] = x[0] * x[0];
///         objectives[1] = (x[0] - 2.0).powi(2);
///         Ok(0.0)
///     }
/// }
///
/// let p = Schaffer(Bounds::uniform(1, -10.0, 10.0)?);
/// let mut f = [0.0; 2];
/// assert_eq!(p.evaluate(&[1.0], &mut f), Ok(0.0));
/// assert_eq!(f, [1.0, 1.0]);
/// # Ok::<(), hpsoga::Error>(())
/// ```
pub trait MultiProblem: Sync {
    /// The box every decision vector lies in.
    fn bounds(&self) -> &Bounds;

    /// How many objectives [`evaluate`](MultiProblem::evaluate) writes.
    fn objective_count(&self) -> usize;

    /// Writes the objectives of `x` (`objective_count` values) and returns
    /// its total constraint violation, `>= 0`, zero when feasible.
    /// `x` lies inside the bounds.
    ///
    /// # Errors
    /// Why the point could not be evaluated: the run counts it and treats
    /// it as the worst point, infeasible with infinite violation.
    fn evaluate(&self, x: &[f64], objectives: &mut [f64]) -> MultiResult;

    /// Number of decision variables. Defaults to the bounds' dimension.
    fn dimension(&self) -> usize {
        self.bounds().dimension()
    }

    /// Evaluates the rows of `points`, writing their objectives row after
    /// row in `objectives` and their outcomes in `out`. The default loops
    /// over [`evaluate`](MultiProblem::evaluate); an override must give
    /// each row what `evaluate` gives it, whatever slice it arrives in
    /// (runs split batches over threads).
    fn evaluate_batch(&self, points: &[f64], objectives: &mut [f64], out: &mut [MultiResult]) {
        let (dim, m) = (self.dimension().max(1), self.objective_count());
        for ((x, f), slot) in points
            .chunks_exact(dim)
            .zip(objectives.chunks_exact_mut(m.max(1)))
            .zip(out.iter_mut())
        {
            *slot = self.evaluate(x, f);
        }
    }

    /// The objectives (row after row) and violations of the rows of
    /// `points`, by [`evaluate_batch`](MultiProblem::evaluate_batch), a
    /// failed row given infinite objectives and violation: what
    /// [`FrontRun::tell`](super::FrontRun::tell) takes, for a run driven
    /// by hand.
    ///
    /// ```
    /// use hpsoga::multi::MultiProblem;
    /// use hpsoga::testfns::Zdt;
    /// let zdt1 = Zdt::new(1)?;
    /// let (f, v) = zdt1.evaluate_rows(&[0.0; 60]);
    /// assert_eq!((f, v), (vec![0.0, 1.0, 0.0, 1.0], vec![0.0, 0.0]));
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    fn evaluate_rows(&self, points: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let n = points.len() / self.dimension().max(1);
        let mut objectives = vec![f64::INFINITY; n * self.objective_count()];
        let mut out = vec![Ok(f64::INFINITY); n];
        self.evaluate_batch(points, &mut objectives, &mut out);
        let mut violations = Vec::with_capacity(n);
        for (i, r) in out.iter().enumerate() {
            violations.push(*r.as_ref().unwrap_or(&f64::INFINITY));
            if r.is_err() {
                let m = self.objective_count();
                objectives[i * m..(i + 1) * m].fill(f64::INFINITY);
            }
        }
        (objectives, violations)
    }

    /// What identifies the problem among those with the same bounds and
    /// objective count, as [`Problem::fingerprint`]: a resumed run refuses
    /// a problem whose fingerprint differs. `None` by default.
    fn fingerprint(&self) -> Option<Fingerprint> {
        None
    }
}

impl<P: MultiProblem + ?Sized> MultiProblem for &P {
    fn bounds(&self) -> &Bounds {
        (**self).bounds()
    }
    fn objective_count(&self) -> usize {
        (**self).objective_count()
    }
    fn evaluate(&self, x: &[f64], objectives: &mut [f64]) -> MultiResult {
        (**self).evaluate(x, objectives)
    }
    fn dimension(&self) -> usize {
        (**self).dimension()
    }
    fn evaluate_batch(&self, points: &[f64], objectives: &mut [f64], out: &mut [MultiResult]) {
        (**self).evaluate_batch(points, objectives, out)
    }
    fn fingerprint(&self) -> Option<Fingerprint> {
        (**self).fingerprint()
    }
}

/// A single-objective [`Problem`] as a [`MultiProblem`] of one objective,
/// its batch evaluation (SIMD lanes included) kept: the path by which every
/// existing problem runs under a multi-objective engine.
///
/// ```
/// use hpsoga::multi::{MultiProblem, OneObjective};
/// use hpsoga::testfns::Sphere;
///
/// let p = OneObjective(Sphere::new(2)?);
/// let mut f = [0.0];
/// assert_eq!(p.evaluate(&[3.0, 4.0], &mut f), Ok(0.0));
/// assert_eq!(f, [25.0]);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct OneObjective<P>(pub P);

impl<P: Problem> MultiProblem for OneObjective<P> {
    fn bounds(&self) -> &Bounds {
        self.0.bounds()
    }
    fn objective_count(&self) -> usize {
        1
    }
    fn evaluate(&self, x: &[f64], objectives: &mut [f64]) -> MultiResult {
        let e = self.0.evaluate(x)?;
        objectives[0] = e.objective;
        Ok(e.violation)
    }
    fn dimension(&self) -> usize {
        self.0.dimension()
    }
    fn evaluate_batch(&self, points: &[f64], objectives: &mut [f64], out: &mut [MultiResult]) {
        let mut results = vec![Ok(crate::Evaluation::WORST); out.len()];
        self.0.evaluate_batch(points, &mut results);
        for ((r, f), slot) in results.into_iter().zip(objectives.iter_mut()).zip(out) {
            *slot = r.map(|e| {
                *f = e.objective;
                e.violation
            });
        }
    }
    fn fingerprint(&self) -> Option<Fingerprint> {
        self.0.fingerprint()
    }
}
