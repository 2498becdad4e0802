//! What is minimised: the [`Problem`] trait, its [`Bounds`] and the
//! [`Evaluation`] of one point.

use crate::error::{Error, Result};

/// A box `lower[i] <= x[i] <= upper[i]`, validated on construction.
///
/// Every engine keeps every point it evaluates inside this box.
///
/// ```
/// use hpsoga::Bounds;
///
/// let b = Bounds::uniform(3, -5.0, 5.0)?;
/// assert_eq!(b.dimension(), 3);
/// assert!(b.contains(&[0.0, 5.0, -5.0]));
/// assert!(!b.contains(&[0.0, 5.1, 0.0]));
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "RawBounds")
)]
pub struct Bounds {
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl Bounds {
    /// A box from its lower and upper corners.
    ///
    /// # Errors
    /// [`Error::ZeroDimension`] for empty vectors, [`Error::BoundsLength`]
    /// when the lengths differ, [`Error::NonFiniteBound`] for a NaN or
    /// infinite value and [`Error::EmptyInterval`] where a lower bound is not
    /// strictly below its upper bound.
    ///
    /// ```
    /// use hpsoga::{Bounds, Error};
    /// assert!(Bounds::new(vec![0.0, -1.0], vec![1.0, 1.0]).is_ok());
    /// assert_eq!(Bounds::new(vec![], vec![]), Err(Error::ZeroDimension));
    /// assert!(matches!(
    ///     Bounds::new(vec![f64::NAN], vec![1.0]),
    ///     Err(Error::NonFiniteBound { index: 0, .. })
    /// ));
    /// ```
    pub fn new(lower: Vec<f64>, upper: Vec<f64>) -> Result<Self> {
        if lower.len() != upper.len() {
            return Err(Error::BoundsLength {
                lower: lower.len(),
                upper: upper.len(),
            });
        }
        if lower.is_empty() {
            return Err(Error::ZeroDimension);
        }
        for (index, (&lo, &hi)) in lower.iter().zip(&upper).enumerate() {
            if !lo.is_finite() || !hi.is_finite() {
                return Err(Error::NonFiniteBound {
                    index,
                    lower: lo,
                    upper: hi,
                });
            }
            // Also refuses a width that overflows to infinity, which would
            // make every uniform draw and velocity clamp meaningless.
            if lo >= hi || !(hi - lo).is_finite() {
                return Err(Error::EmptyInterval {
                    index,
                    lower: lo,
                    upper: hi,
                });
            }
        }
        Ok(Bounds { lower, upper })
    }

    /// The same interval `[lower, upper]` in every one of `dimension`
    /// coordinates.
    ///
    /// # Errors
    /// As [`Bounds::new`].
    ///
    /// ```
    /// let b = hpsoga::Bounds::uniform(2, 0.0, 1.0)?;
    /// assert_eq!(b.upper(), &[1.0, 1.0]);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    pub fn uniform(dimension: usize, lower: f64, upper: f64) -> Result<Self> {
        Bounds::new(vec![lower; dimension], vec![upper; dimension])
    }

    /// Number of coordinates.
    pub fn dimension(&self) -> usize {
        self.lower.len()
    }

    /// Lower corner.
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }

    /// Upper corner.
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }

    /// Whether `x` has the right length and lies inside the box (bounds
    /// included). A NaN coordinate is outside.
    pub fn contains(&self, x: &[f64]) -> bool {
        x.len() == self.dimension()
            && x.iter()
                .zip(self.lower.iter().zip(&self.upper))
                .all(|(&v, (&lo, &hi))| lo <= v && v <= hi)
    }

    /// Nothing, or [`Error::OutOfBounds`] naming the first value of `rows`
    /// (points of this box's dimension, one after another) outside the box
    /// (a NaN is outside), by its index in `rows`.
    pub(crate) fn check_rows(&self, what: &'static str, rows: &[f64]) -> Result<()> {
        let d = self.dimension().max(1);
        for (index, &value) in rows.iter().enumerate() {
            let (lower, upper) = (self.lower[index % d], self.upper[index % d]);
            if !(lower <= value && value <= upper) {
                return Err(Error::OutOfBounds {
                    what,
                    index,
                    value,
                    lower,
                    upper,
                });
            }
        }
        Ok(())
    }
}

/// Bounds as stored, checked by [`Bounds::new`] when read back.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct RawBounds {
    lower: Vec<f64>,
    upper: Vec<f64>,
}

#[cfg(feature = "serde")]
impl TryFrom<RawBounds> for Bounds {
    type Error = Error;
    fn try_from(raw: RawBounds) -> Result<Self> {
        Bounds::new(raw.lower, raw.upper)
    }
}

/// The value of one point: the objective to minimise and the total
/// constraint violation.
///
/// `violation` is zero exactly when every constraint holds; a problem
/// without constraints always reports zero. How two evaluations compare is
/// decided by a [`Ranking`](crate::Ranking), not here.
///
/// ```
/// use hpsoga::Evaluation;
/// let e = Evaluation::new(3.0, 0.5);
/// assert!(!e.is_feasible());
/// assert_eq!(e.penalized(), 3.5);
/// assert!(Evaluation::feasible(1.0).is_feasible());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Evaluation {
    /// Objective value (lower is better).
    #[cfg_attr(feature = "serde", serde(with = "crate::float_serde"))]
    pub objective: f64,
    /// Total constraint violation, `>= 0`, zero when feasible.
    #[cfg_attr(feature = "serde", serde(with = "crate::float_serde"))]
    pub violation: f64,
}

impl Evaluation {
    /// The worst possible evaluation: what a failed or non-finite
    /// evaluation becomes inside an engine.
    pub const WORST: Evaluation = Evaluation {
        objective: f64::INFINITY,
        violation: f64::INFINITY,
    };

    /// An evaluation with the given objective and violation.
    pub fn new(objective: f64, violation: f64) -> Self {
        Evaluation {
            objective,
            violation,
        }
    }

    /// A feasible evaluation (violation zero).
    pub fn feasible(objective: f64) -> Self {
        Evaluation::new(objective, 0.0)
    }

    /// Whether every constraint holds (`violation == 0`).
    pub fn is_feasible(&self) -> bool {
        self.violation == 0.0
    }

    /// The penalised sum `objective + violation` (the paper's eq. 22 when
    /// the problem has weighted its violations).
    pub fn penalized(&self) -> f64 {
        self.objective + self.violation
    }

    /// Whether this evaluation can take part in a ranking: a finite
    /// objective and a finite, non-negative violation.
    pub fn is_valid(&self) -> bool {
        self.objective.is_finite() && self.violation.is_finite() && self.violation >= 0.0
    }
}

/// Why one evaluation failed: a simulation blew up, a solver did not
/// converge. The engine counts it and treats the point as infeasible with
/// infinite violation; the run goes on.
///
/// ```
/// use hpsoga::EvaluationFailure;
/// let f = EvaluationFailure::new("simulation diverged at t = 3 s");
/// assert_eq!(f.to_string(), "simulation diverged at t = 3 s");
/// ```
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{reason}")]
pub struct EvaluationFailure {
    reason: String,
}

impl EvaluationFailure {
    /// A failure with a human-readable reason.
    pub fn new(reason: impl Into<String>) -> Self {
        EvaluationFailure {
            reason: reason.into(),
        }
    }

    /// The reason given.
    pub fn reason(&self) -> &str {
        &self.reason
    }
}

/// The outcome of evaluating one point.
pub type EvaluationResult = std::result::Result<Evaluation, EvaluationFailure>;

/// What is minimised.
///
/// A problem knows its box bounds and evaluates one point to an
/// [`Evaluation`]. Engines hand it whole populations through
/// [`evaluate_batch`](Problem::evaluate_batch), which by default loops over
/// [`evaluate`](Problem::evaluate); override it to vectorise or to share
/// work between points. Engines never pass a point outside
/// [`bounds`](Problem::bounds), and they may call `evaluate_batch` from
/// several threads at once on disjoint slices, hence the `Sync` bound.
///
/// ```
/// use hpsoga::{Bounds, Evaluation, EvaluationResult, Problem};
///
/// /// Minimise x0 + x1 subject to x0 * x1 >= 1.
/// struct Hyperbola(Bounds);
///
/// impl Problem for Hyperbola {
///     fn bounds(&self) -> &Bounds {
///         &self.0
///     }
///     fn evaluate(&self, x: &[f64]) -> EvaluationResult {
///         let violation = (1.0 - x[0] * x[1]).max(0.0);
///         Ok(Evaluation::new(x[0] + x[1], violation))
///     }
/// }
///
/// let p = Hyperbola(Bounds::uniform(2, 0.0, 4.0)?);
/// assert_eq!(p.dimension(), 2);
/// assert_eq!(p.evaluate(&[1.0, 1.0]), Ok(Evaluation::feasible(2.0)));
/// # Ok::<(), hpsoga::Error>(())
/// ```
pub trait Problem: Sync {
    /// The box every decision vector lies in.
    fn bounds(&self) -> &Bounds;

    /// Evaluates one point. `x.len() == self.dimension()` and `x` lies
    /// inside [`bounds`](Problem::bounds).
    fn evaluate(&self, x: &[f64]) -> EvaluationResult;

    /// Number of decision variables. Defaults to the bounds' dimension.
    fn dimension(&self) -> usize {
        self.bounds().dimension()
    }

    /// How many constraints [`constraints`](Problem::constraints) reports
    /// one by one. Defaults to none: a problem may report only the total
    /// violation of its [`Evaluation`].
    fn constraint_counts(&self) -> ConstraintCounts {
        ConstraintCounts::default()
    }

    /// Writes each inequality constraint `g_i(x)` (it holds when
    /// `g_i(x) <= 0`) and each equality constraint `h_j(x)` (it holds when
    /// `h_j(x) = 0`, within the problem's tolerance), as pymoo's G and H:
    /// what a gradient-based local solver needs, where the engines need
    /// only the total. The slices have the lengths of
    /// [`constraint_counts`](Problem::constraint_counts).
    ///
    /// # Errors
    /// The evaluation's failure, as [`evaluate`](Problem::evaluate) would
    /// report it.
    fn constraints(
        &self,
        x: &[f64],
        inequality: &mut [f64],
        equality: &mut [f64],
    ) -> std::result::Result<(), EvaluationFailure> {
        let _ = (x, inequality, equality);
        Ok(())
    }

    /// Evaluates one point and writes its constraints, as
    /// [`evaluate`](Problem::evaluate) and
    /// [`constraints`](Problem::constraints) would, in one call: what a
    /// local solver ([`LocalSearch`](crate::LocalSearch)) asks for at every
    /// point it visits. The default calls the two in turn; a problem whose
    /// evaluation is a simulation overrides it to simulate once.
    ///
    /// # Errors
    /// The failure of either.
    fn evaluate_with_constraints(
        &self,
        x: &[f64],
        inequality: &mut [f64],
        equality: &mut [f64],
    ) -> EvaluationResult {
        self.constraints(x, inequality, equality)?;
        self.evaluate(x)
    }

    /// Evaluates `out.len()` points stored row after row in `points`, as
    /// [`evaluate_with_constraints`](Problem::evaluate_with_constraints)
    /// would, writing each point's constraints row after row in
    /// `constraints` ([`constraint_counts`](Problem::constraint_counts)'s
    /// total a row: the inequalities, then the equalities). What a local
    /// solver asks for when it takes finite differences.
    ///
    /// The default loops over `evaluate_with_constraints`. As with
    /// [`evaluate_batch`](Problem::evaluate_batch), an override must give
    /// each point what the one-point method gives it.
    fn evaluate_batch_with_constraints(
        &self,
        points: &[f64],
        constraints: &mut [f64],
        out: &mut [EvaluationResult],
    ) {
        let dim = self.dimension();
        let counts = self.constraint_counts();
        let width = counts.total();
        for (i, (x, slot)) in points
            .chunks_exact(dim.max(1))
            .zip(out.iter_mut())
            .enumerate()
        {
            let Some(row) = constraints.get_mut(i * width..(i + 1) * width) else {
                *slot = Err(EvaluationFailure::new("constraint buffer too short"));
                continue;
            };
            let (g, h) = row.split_at_mut(counts.inequality);
            *slot = self.evaluate_with_constraints(x, g, h);
        }
    }

    /// Evaluates points near `base`, as
    /// [`evaluate_batch_with_constraints`](Problem::evaluate_batch_with_constraints)
    /// would: what a local solver asks for when it takes finite
    /// differences, each row of `points` being `base` with one coordinate
    /// moved.
    ///
    /// `base` is only a hint: the default ignores it, and an override must
    /// give each row what
    /// [`evaluate_with_constraints`](Problem::evaluate_with_constraints)
    /// gives it, whatever `base` is. A problem that can reuse the work
    /// `base` shares with its neighbours overrides it: the formation
    /// problem re-flies only the vehicle whose control moved, from the
    /// interval it moved in.
    ///
    /// ```
    /// use hpsoga::{Bounds, ConstraintCounts, Evaluation, EvaluationResult, Problem};
    ///
    /// struct Circle(Bounds);
    /// impl Problem for Circle {
    ///     fn bounds(&self) -> &Bounds {
    ///         &self.0
    ///     }
    ///     fn evaluate(&self, x: &[f64]) -> EvaluationResult {
    ///         let g = x[0] * x[0] + x[1] * x[1] - 1.0;
    ///         Ok(Evaluation::new(x[0] + x[1], g.max(0.0)))
    ///     }
    ///     fn constraint_counts(&self) -> ConstraintCounts {
    ///         ConstraintCounts::new(1, 0)
    ///     }
    ///     fn constraints(
    ///         &self,
    ///         x: &[f64],
    ///         g: &mut [f64],
    ///         _h: &mut [f64],
    ///     ) -> Result<(), hpsoga::EvaluationFailure> {
    ///         g[0] = x[0] * x[0] + x[1] * x[1] - 1.0;
    ///         Ok(())
    ///     }
    /// }
    ///
    /// let p = Circle(Bounds::uniform(2, -2.0, 2.0)?);
    /// let base = [0.5, 0.5];
    /// let neighbours = [0.5 + 1e-6, 0.5, 0.5, 0.5 + 1e-6];
    /// let mut g = [0.0; 2];
    /// let mut out = vec![Ok(Evaluation::WORST); 2];
    /// p.evaluate_neighbours_with_constraints(&base, &neighbours, &mut g, &mut out);
    /// let mut alone = [0.0];
    /// let first = p.evaluate_with_constraints(&neighbours[..2], &mut alone, &mut []);
    /// assert_eq!(out[0], first);
    /// assert_eq!(g[0], alone[0]);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    fn evaluate_neighbours_with_constraints(
        &self,
        base: &[f64],
        points: &[f64],
        constraints: &mut [f64],
        out: &mut [EvaluationResult],
    ) {
        let _ = base;
        self.evaluate_batch_with_constraints(points, constraints, out);
    }

    /// Where the constraint Jacobian can be non-zero, if the problem
    /// offers derivatives ([`derivatives`](Problem::derivatives)); `None`
    /// (the default) when it does not, and a local solver takes forward
    /// differences. One row per constraint of
    /// [`constraint_counts`](Problem::constraint_counts), one column per
    /// coordinate; a problem with no constraint offers a gradient with
    /// `Some(Sparsity::dense(0, dimension))`.
    fn derivative_pattern(&self) -> Option<crate::Sparsity> {
        None
    }

    /// Writes the objective's gradient at `x` (`dimension` values) and the
    /// constraint Jacobian's entries (in the order of
    /// [`derivative_pattern`](Problem::derivative_pattern)). Called only
    /// when the pattern is `Some`, at a point inside the bounds; a local
    /// solver refuses values that are not finite.
    /// [`check_derivatives`](crate::check_derivatives) compares them with
    /// central differences.
    ///
    /// # Errors
    /// The evaluation's failure at `x`. The default fails: no derivatives.
    fn derivatives(
        &self,
        x: &[f64],
        gradient: &mut [f64],
        jacobian: &mut [f64],
    ) -> std::result::Result<(), EvaluationFailure> {
        let _ = (x, gradient, jacobian);
        Err(EvaluationFailure::new(
            "this problem offers no derivatives (its derivative_pattern is None)",
        ))
    }

    /// How large each constraint row is when it is "a lot": one positive
    /// scale per row of [`constraints`](Problem::constraints), the
    /// inequalities then the equalities, as a
    /// [`ViolationMeasure`](crate::ViolationMeasure) weighs them. A local
    /// solver divides each row by its scale, so that its margin and its
    /// tolerances mean the same on every row. `None` (the default): every
    /// row is already in such units.
    ///
    /// ```
    /// use hpsoga::{ConstraintCounts, Problem, VectorConstrained, ViolationMeasure};
    /// use hpsoga::testfns::Sphere;
    ///
    /// assert_eq!(Sphere::new(2)?.constraint_scales(), None);
    /// # struct Volume(hpsoga::Bounds);
    /// # impl hpsoga::ConstrainedProblem for Volume {
    /// #     fn bounds(&self) -> &hpsoga::Bounds { &self.0 }
    /// #     fn constraint_counts(&self) -> ConstraintCounts { ConstraintCounts::new(1, 0) }
    /// #     fn objective_and_constraints(&self, x: &[f64], g: &mut [f64], _: &mut [f64])
    /// #         -> Result<f64, hpsoga::EvaluationFailure> { g[0] = 1e6 - x[0]; Ok(x[0]) }
    /// # }
    /// let measure = ViolationMeasure::new(ConstraintCounts::new(1, 0))?
    ///     .with_inequality_scales(vec![1e6])?;
    /// let volume = VectorConstrained::with_measure(Volume(hpsoga::Bounds::uniform(1, 0.0, 2e6)?), measure)?;
    /// assert_eq!(volume.constraint_scales(), Some(&[1e6][..]));
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    fn constraint_scales(&self) -> Option<&[f64]> {
        None
    }

    /// What identifies this problem among those with the same bounds: a
    /// [`Run`](crate::Run) keeps the fingerprint of the problem it first
    /// evaluates (its checkpoint too) and refuses to go on with a problem
    /// whose fingerprint differs, naming the first part that does.
    ///
    /// `None` (the default): the run checks only the bounds and the
    /// constraint counts, and a checkpoint resumes on any problem that has
    /// the same; a problem whose evaluations depend on data, a model or
    /// settings should give them here. The crate's own problems do.
    ///
    /// ```
    /// use hpsoga::{Bounds, Evaluation, EvaluationResult, Fingerprint, Problem};
    ///
    /// /// Least squares against measured data.
    /// struct Fit { bounds: Bounds, data: Vec<f64> }
    /// impl Problem for Fit {
    ///     fn bounds(&self) -> &Bounds { &self.bounds }
    ///     fn evaluate(&self, x: &[f64]) -> EvaluationResult {
    ///         let sse = self.data.iter().map(|d| (d - x[0]).powi(2)).sum();
    ///         Ok(Evaluation::new(sse, 0.0))
    ///     }
    ///     fn fingerprint(&self) -> Option<Fingerprint> {
    ///         Some(Fingerprint::new("fit").with_f64s("data", &self.data))
    ///     }
    /// }
    ///
    /// use hpsoga::{NoObserver, Pso, Run, RunOptions, Termination};
    /// let bounds = Bounds::uniform(1, -10.0, 10.0)?;
    /// let monday = Fit { bounds: bounds.clone(), data: vec![1.0, 2.0] };
    /// let tuesday = Fit { bounds: bounds.clone(), data: vec![1.0, 2.5] };
    /// let options = RunOptions::new(Termination::new().max_iterations(3), 1);
    /// let mut run = Run::new(Pso::new().population(4), &bounds, options)?;
    /// run.minimize(&monday, &mut NoObserver)?;
    /// let refused = run.minimize(&tuesday, &mut NoObserver).unwrap_err();
    /// assert!(refused.to_string().contains("data"));
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    fn fingerprint(&self) -> Option<crate::Fingerprint> {
        None
    }

    /// Evaluates `out.len()` points stored row after row in `points`
    /// (`points.len() == out.len() * self.dimension()`).
    ///
    /// The default loops over [`evaluate`](Problem::evaluate). An override
    /// must give each point the result `evaluate` would give it, whatever
    /// the slice it arrives in: engines split populations into slices for
    /// their threads, and determinism depends on it.
    fn evaluate_batch(&self, points: &[f64], out: &mut [EvaluationResult]) {
        let dim = self.dimension();
        for (x, slot) in points.chunks_exact(dim).zip(out.iter_mut()) {
            *slot = self.evaluate(x);
        }
    }
}

impl<P: Problem + ?Sized> Problem for &P {
    fn bounds(&self) -> &Bounds {
        (**self).bounds()
    }
    fn evaluate(&self, x: &[f64]) -> EvaluationResult {
        (**self).evaluate(x)
    }
    fn dimension(&self) -> usize {
        (**self).dimension()
    }
    fn evaluate_batch(&self, points: &[f64], out: &mut [EvaluationResult]) {
        (**self).evaluate_batch(points, out)
    }
    fn constraint_counts(&self) -> ConstraintCounts {
        (**self).constraint_counts()
    }
    fn constraints(
        &self,
        x: &[f64],
        inequality: &mut [f64],
        equality: &mut [f64],
    ) -> std::result::Result<(), EvaluationFailure> {
        (**self).constraints(x, inequality, equality)
    }
    fn evaluate_with_constraints(
        &self,
        x: &[f64],
        inequality: &mut [f64],
        equality: &mut [f64],
    ) -> EvaluationResult {
        (**self).evaluate_with_constraints(x, inequality, equality)
    }
    fn evaluate_batch_with_constraints(
        &self,
        points: &[f64],
        constraints: &mut [f64],
        out: &mut [EvaluationResult],
    ) {
        (**self).evaluate_batch_with_constraints(points, constraints, out)
    }
    fn evaluate_neighbours_with_constraints(
        &self,
        base: &[f64],
        points: &[f64],
        constraints: &mut [f64],
        out: &mut [EvaluationResult],
    ) {
        (**self).evaluate_neighbours_with_constraints(base, points, constraints, out)
    }
    fn derivative_pattern(&self) -> Option<crate::Sparsity> {
        (**self).derivative_pattern()
    }
    fn constraint_scales(&self) -> Option<&[f64]> {
        (**self).constraint_scales()
    }
    fn derivatives(
        &self,
        x: &[f64],
        gradient: &mut [f64],
        jacobian: &mut [f64],
    ) -> std::result::Result<(), EvaluationFailure> {
        (**self).derivatives(x, gradient, jacobian)
    }
    fn fingerprint(&self) -> Option<crate::Fingerprint> {
        (**self).fingerprint()
    }
}

/// How many inequality and equality constraints a problem reports one by
/// one (see [`Problem::constraints`]).
///
/// ```
/// use hpsoga::ConstraintCounts;
/// let c = ConstraintCounts::new(3, 1);
/// assert_eq!(c.total(), 4);
/// assert_eq!(ConstraintCounts::default().total(), 0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ConstraintCounts {
    /// Number of inequality constraints `g_i(x) <= 0`.
    pub inequality: usize,
    /// Number of equality constraints `h_j(x) = 0`.
    pub equality: usize,
}

/// The most constraints of each kind a problem may have, 2^24: a run
/// keeps rows of this length per point (the local stage a Jacobian of it
/// times the dimension), so more would exhaust a machine's memory rather
/// than run. Checked ([`ConstraintCounts::check`]) before anything of
/// that size is allocated.
pub const MAX_CONSTRAINTS: usize = 1 << 24;

impl ConstraintCounts {
    /// `inequality` constraints `g <= 0` and `equality` constraints `h = 0`.
    pub fn new(inequality: usize, equality: usize) -> Self {
        ConstraintCounts {
            inequality,
            equality,
        }
    }

    /// Both together.
    pub fn total(&self) -> usize {
        self.inequality.saturating_add(self.equality)
    }

    /// `Ok` when neither count passes [`MAX_CONSTRAINTS`]; a run, a
    /// [`ViolationMeasure`](crate::ViolationMeasure) and
    /// [`VectorConstrained`](crate::VectorConstrained) check it before
    /// they allocate rows of these lengths.
    ///
    /// ```
    /// use hpsoga::ConstraintCounts;
    /// assert!(ConstraintCounts::new(351, 0).check().is_ok());
    /// let huge = ConstraintCounts::new(1 << 40, 0).check().unwrap_err();
    /// assert!(huge.to_string().contains("1099511627776"));
    /// ```
    ///
    /// # Errors
    /// [`Error::InvalidSetting`](crate::Error::InvalidSetting) naming the
    /// counts.
    pub fn check(&self) -> crate::Result<()> {
        if self.inequality > MAX_CONSTRAINTS || self.equality > MAX_CONSTRAINTS {
            return Err(crate::Error::setting(
                "constraint counts",
                format!("({}, {})", self.inequality, self.equality),
                "at most MAX_CONSTRAINTS (2^24) inequality and as many equality constraints",
            ));
        }
        Ok(())
    }
}
