//! Constraints as vectors, as pymoo has them: inequality constraints
//! `g_i(x) <= 0` and equality constraints `h_j(x) = 0`, reduced to the one
//! violation the rankings compare by a [`ViolationMeasure`] (the
//! normalised sum of positive parts).

use crate::error::{Error, Result};
use crate::problem::{
    Bounds, ConstraintCounts, Evaluation, EvaluationFailure, EvaluationResult, Problem,
};

/// The total violation of a constraint vector: the normalised sum of
/// positive parts,
///
/// ```text
/// sum_i max(0, g_i) / s_i  +  sum_j max(0, |h_j| - eps) / t_j
/// ```
///
/// with a scale per constraint (`s_i`, `t_j`, default 1: put each
/// constraint in units where 1 is "a lot", so that no constraint drowns
/// the others) and a tolerance `eps` on the equalities (default 1e-4, as
/// pymoo's). A NaN constraint value gives a NaN total: the run counts the
/// evaluation as invalid, never as feasible.
///
/// ```
/// use hpsoga::{ConstraintCounts, ViolationMeasure};
///
/// let m = ViolationMeasure::new(ConstraintCounts::new(2, 1))?
///     .with_inequality_scales(vec![1.0, 10.0])?;
/// // g = (0.5, 20) violates by 0.5 / 1 + 20 / 10; h = 0.00005 is within 1e-4.
/// assert_eq!(m.total(&[0.5, 20.0], &[0.00005]), 2.5);
/// assert_eq!(m.total(&[-1.0, 0.0], &[0.0]), 0.0);
/// assert!(m.total(&[f64::NAN, 0.0], &[0.0]).is_nan());
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[must_use]
pub struct ViolationMeasure {
    inequality_scales: Vec<f64>,
    equality_scales: Vec<f64>,
    equality_tolerance: f64,
}

fn check_scales(what: &'static str, scales: &[f64], expected: usize) -> Result<()> {
    if scales.len() != expected {
        return Err(Error::LengthMismatch {
            what,
            actual: scales.len(),
            expected,
        });
    }
    if let Some((index, &value)) = scales
        .iter()
        .enumerate()
        .find(|(_, s)| !(s.is_finite() && **s > 0.0))
    {
        return Err(Error::OutOfBounds {
            what,
            index,
            value,
            lower: f64::MIN_POSITIVE,
            upper: f64::MAX,
        });
    }
    Ok(())
}

impl ViolationMeasure {
    /// Unit scales and an equality tolerance of 1e-4 for this many
    /// constraints.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for counts past
    /// [`MAX_CONSTRAINTS`](crate::MAX_CONSTRAINTS), before anything is
    /// allocated.
    pub fn new(counts: ConstraintCounts) -> Result<Self> {
        counts.check()?;
        Ok(ViolationMeasure {
            inequality_scales: vec![1.0; counts.inequality],
            equality_scales: vec![1.0; counts.equality],
            equality_tolerance: 1e-4,
        })
    }

    /// The number of constraints it measures.
    pub fn counts(&self) -> ConstraintCounts {
        ConstraintCounts::new(self.inequality_scales.len(), self.equality_scales.len())
    }

    /// One scale per inequality constraint.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] for another number of scales,
    /// [`Error::OutOfBounds`] naming a scale that is not finite and
    /// positive.
    pub fn with_inequality_scales(mut self, scales: Vec<f64>) -> Result<Self> {
        check_scales("inequality scales", &scales, self.inequality_scales.len())?;
        self.inequality_scales = scales;
        Ok(self)
    }

    /// One scale per equality constraint.
    ///
    /// # Errors
    /// As [`with_inequality_scales`](Self::with_inequality_scales).
    pub fn with_equality_scales(mut self, scales: Vec<f64>) -> Result<Self> {
        check_scales("equality scales", &scales, self.equality_scales.len())?;
        self.equality_scales = scales;
        Ok(self)
    }

    /// The tolerance within which an equality counts as met (>= 0).
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for a negative or non-finite tolerance.
    pub fn with_equality_tolerance(mut self, tolerance: f64) -> Result<Self> {
        crate::error::check_non_negative("equality tolerance", tolerance)?;
        self.equality_tolerance = tolerance;
        Ok(self)
    }

    /// The total violation of `inequality` (the `g_i`) and `equality` (the
    /// `h_j`); zero exactly when every constraint holds.
    pub fn total(&self, inequality: &[f64], equality: &[f64]) -> f64 {
        let mut total = 0.0;
        for (&g, &s) in inequality.iter().zip(&self.inequality_scales) {
            if g.is_nan() {
                return f64::NAN;
            }
            if g > 0.0 {
                total += g / s;
            }
        }
        for (&h, &s) in equality.iter().zip(&self.equality_scales) {
            if h.is_nan() {
                return f64::NAN;
            }
            let excess = h.abs() - self.equality_tolerance;
            if excess > 0.0 {
                total += excess / s;
            }
        }
        total
    }
}

/// A problem written as an objective and vectors of constraints, the way
/// pymoo writes them. Wrap it in [`VectorConstrained`] to minimise it.
///
/// ```
/// use hpsoga::{Bounds, ConstrainedProblem, ConstraintCounts, De, EvaluationFailure,
///              Optimizer, Termination, VectorConstrained};
///
/// /// Minimise x0 + x1 subject to x0 * x1 >= 1 and x0 = 2 x1.
/// struct Example(Bounds);
///
/// impl ConstrainedProblem for Example {
///     fn bounds(&self) -> &Bounds { &self.0 }
///     fn constraint_counts(&self) -> ConstraintCounts { ConstraintCounts::new(1, 1) }
///     fn objective_and_constraints(&self, x: &[f64], g: &mut [f64], h: &mut [f64])
///         -> Result<f64, EvaluationFailure> {
///         g[0] = 1.0 - x[0] * x[1];
///         h[0] = x[0] - 2.0 * x[1];
///         Ok(x[0] + x[1])
///     }
/// }
///
/// let problem = VectorConstrained::new(Example(Bounds::uniform(2, 0.0, 4.0)?))?;
/// let report = De::new().minimize(&problem, &Termination::new().max_evaluations(40_000), 1)?;
/// assert!(report.best.is_feasible());
/// // The optimum is x = (sqrt 2, 1 / sqrt 2), f = 3 / sqrt 2.
/// assert!((report.best.objective - 1.5 * 2f64.sqrt()).abs() < 1e-3);
/// # Ok::<(), hpsoga::Error>(())
/// ```
pub trait ConstrainedProblem: Sync {
    /// The box every decision vector lies in.
    fn bounds(&self) -> &Bounds;

    /// How many inequality and equality constraints it writes.
    fn constraint_counts(&self) -> ConstraintCounts;

    /// The objective at `x`, with each `g_i(x)` (holds when `<= 0`) written
    /// into `inequality` and each `h_j(x)` (holds when `= 0`) into
    /// `equality`.
    ///
    /// # Errors
    /// Why the evaluation failed (a simulation that blew up): the engines
    /// count it and treat the point as the worst.
    fn objective_and_constraints(
        &self,
        x: &[f64],
        inequality: &mut [f64],
        equality: &mut [f64],
    ) -> Result<f64, EvaluationFailure>;

    /// Where the constraint Jacobian can be non-zero, if the problem
    /// offers derivatives (see [`Problem::derivative_pattern`]); `None` by
    /// default.
    fn derivative_pattern(&self) -> Option<crate::Sparsity> {
        None
    }

    /// The objective's gradient and the Jacobian's entries at `x` (see
    /// [`Problem::derivatives`]).
    ///
    /// # Errors
    /// The evaluation's failure at `x`; by default, no derivatives.
    fn derivatives(
        &self,
        x: &[f64],
        gradient: &mut [f64],
        jacobian: &mut [f64],
    ) -> Result<(), EvaluationFailure> {
        let _ = (x, gradient, jacobian);
        Err(EvaluationFailure::new(
            "this problem offers no derivatives (its derivative_pattern is None)",
        ))
    }

    /// What identifies the problem (see [`Problem::fingerprint`]); `None`
    /// by default. [`VectorConstrained`] adds its measure's scales and
    /// tolerance to it.
    fn fingerprint(&self) -> Option<crate::Fingerprint> {
        None
    }
}

/// A [`ConstrainedProblem`] as a [`Problem`]: its violation is the
/// [`ViolationMeasure`] of its constraint vectors, and it reports them one
/// by one through [`Problem::constraints`].
#[derive(Debug, Clone)]
pub struct VectorConstrained<P> {
    problem: P,
    measure: ViolationMeasure,
    /// The measure's scales, inequalities then equalities, as
    /// [`Problem::constraint_scales`] hands them out.
    scales: Vec<f64>,
}

impl<P: ConstrainedProblem> VectorConstrained<P> {
    /// With unit scales and an equality tolerance of 1e-4.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for a problem with more constraints than
    /// [`MAX_CONSTRAINTS`](crate::MAX_CONSTRAINTS).
    pub fn new(problem: P) -> Result<Self> {
        let measure = ViolationMeasure::new(problem.constraint_counts())?;
        Ok(Self::wrap(problem, measure))
    }

    /// With a measure of one's own (scales, tolerance).
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] when the measure is for another number of
    /// constraints than the problem has.
    pub fn with_measure(problem: P, measure: ViolationMeasure) -> Result<Self> {
        let (have, want) = (measure.counts(), problem.constraint_counts());
        if have != want {
            return Err(Error::LengthMismatch {
                what: "violation measure constraints",
                actual: have.total(),
                expected: want.total(),
            });
        }
        Ok(Self::wrap(problem, measure))
    }

    fn wrap(problem: P, measure: ViolationMeasure) -> Self {
        let scales = [&measure.inequality_scales[..], &measure.equality_scales[..]].concat();
        VectorConstrained {
            problem,
            measure,
            scales,
        }
    }

    /// The wrapped problem.
    pub fn inner(&self) -> &P {
        &self.problem
    }

    /// The measure.
    pub fn measure(&self) -> &ViolationMeasure {
        &self.measure
    }

    /// The problem's constraint counts, if still those of the measure: a
    /// problem whose counts changed after it was wrapped would have its
    /// extra constraints weighed by no scale, that is, ignored.
    fn current_counts(&self) -> Result<ConstraintCounts, EvaluationFailure> {
        let (now, then) = (self.problem.constraint_counts(), self.measure.counts());
        if now != then {
            return Err(EvaluationFailure::new(format!(
                "the problem now has {} inequality and {} equality constraints, {} and {} when it was wrapped",
                now.inequality, now.equality, then.inequality, then.equality
            )));
        }
        Ok(now)
    }

    fn evaluate_into(&self, x: &[f64], buffer: &mut Vec<f64>) -> EvaluationResult {
        let counts = self.current_counts()?;
        buffer.clear();
        buffer.resize(counts.total(), 0.0);
        let (g, h) = buffer.split_at_mut(counts.inequality);
        let f = self.problem.objective_and_constraints(x, g, h)?;
        Ok(Evaluation::new(f, self.measure.total(g, h)))
    }
}

impl<P: ConstrainedProblem> Problem for VectorConstrained<P> {
    fn bounds(&self) -> &Bounds {
        self.problem.bounds()
    }

    fn evaluate(&self, x: &[f64]) -> EvaluationResult {
        self.evaluate_into(x, &mut Vec::new())
    }

    /// One constraint buffer for the whole batch.
    fn evaluate_batch(&self, points: &[f64], out: &mut [EvaluationResult]) {
        let dim = self.dimension();
        let mut buffer = Vec::new();
        for (x, slot) in points.chunks_exact(dim).zip(out.iter_mut()) {
            *slot = self.evaluate_into(x, &mut buffer);
        }
    }

    fn constraint_counts(&self) -> ConstraintCounts {
        self.problem.constraint_counts()
    }

    fn constraints(
        &self,
        x: &[f64],
        inequality: &mut [f64],
        equality: &mut [f64],
    ) -> Result<(), EvaluationFailure> {
        self.problem
            .objective_and_constraints(x, inequality, equality)
            .map(|_| ())
    }

    /// One call of the wrapped problem for both.
    fn evaluate_with_constraints(
        &self,
        x: &[f64],
        inequality: &mut [f64],
        equality: &mut [f64],
    ) -> EvaluationResult {
        self.current_counts()?;
        let f = self
            .problem
            .objective_and_constraints(x, inequality, equality)?;
        Ok(Evaluation::new(f, self.measure.total(inequality, equality)))
    }

    fn derivative_pattern(&self) -> Option<crate::Sparsity> {
        self.problem.derivative_pattern()
    }

    fn derivatives(
        &self,
        x: &[f64],
        gradient: &mut [f64],
        jacobian: &mut [f64],
    ) -> Result<(), EvaluationFailure> {
        self.problem.derivatives(x, gradient, jacobian)
    }

    /// The measure's scales: the local stage weighs the rows as the
    /// ranking does.
    fn constraint_scales(&self) -> Option<&[f64]> {
        Some(&self.scales)
    }

    /// The wrapped problem's, with the measure that turns its constraints
    /// into a violation.
    fn fingerprint(&self) -> Option<crate::Fingerprint> {
        let m = &self.measure;
        Some(
            self.problem
                .fingerprint()?
                .with_f64s("violation scales", &self.scales)
                .with_f64s("equality tolerance", &[m.equality_tolerance]),
        )
    }
}
