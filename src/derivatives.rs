//! A check of the derivatives a problem offers against central
//! differences ([`check_derivatives`]).
//!
//! A [`Problem`] offers derivatives by returning a pattern from
//! [`Problem::derivative_pattern`] and filling the objective's gradient and
//! the Jacobian's entries in
//! [`Problem::derivatives`]: the shape of pygmo's `gradient` and
//! `gradient_sparsity`, and of IPOPT's triplets. The local stage uses them
//! where a problem has them and forward differences otherwise; the engines
//! never ask for them. A wrong derivative is a bug of the problem's, which
//! [`check_derivatives`] finds.

use crate::error::{Error, Result};
use crate::problem::Problem;
use crate::sparsity::Sparsity;

/// One derivative compared with its central-difference estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Discrepancy {
    /// The Jacobian's row, or `None` for the objective's gradient.
    pub row: Option<usize>,
    /// The coordinate.
    pub column: usize,
    /// What the problem gave (0 for an entry outside its pattern).
    pub given: f64,
    /// The central-difference estimate.
    pub estimate: f64,
    /// `|given - estimate| / max(1, |given|, |estimate|)`.
    pub error: f64,
}

/// What [`check_derivatives`] found: the worst entry of the gradient, of
/// the Jacobian inside its pattern, and of the Jacobian outside it (which
/// should be zero).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct DerivativeCheck {
    /// The gradient entry farthest from its estimate.
    pub gradient: Option<Discrepancy>,
    /// The Jacobian entry of the pattern farthest from its estimate.
    pub jacobian: Option<Discrepancy>,
    /// The largest estimate of an entry outside the pattern (one that the
    /// problem says is always zero).
    pub outside_pattern: Option<Discrepancy>,
    /// Entries compared.
    pub entries: usize,
    /// Evaluations spent on the estimates.
    pub evaluations: usize,
}

impl DerivativeCheck {
    /// The largest relative error found anywhere.
    pub fn worst_error(&self) -> f64 {
        [self.gradient, self.jacobian, self.outside_pattern]
            .iter()
            .flatten()
            .map(|d| d.error)
            .fold(0.0, f64::max)
    }

    /// The entry of that largest error.
    pub fn worst(&self) -> Option<Discrepancy> {
        [self.gradient, self.jacobian, self.outside_pattern]
            .into_iter()
            .flatten()
            .max_by(|a, b| a.error.total_cmp(&b.error))
    }
}

/// The objective's gradient and the constraint Jacobian of `problem` at
/// `x`, as [`Problem::derivatives`] writes them, checked against
/// central differences of [`Problem::evaluate_with_constraints`] (a step
/// of `h = step * max(1, |x_j|)` each way; at a bound, the one-sided
/// difference of the same second order).
///
/// `step` of `None` is `eps^(1/3)` (about 6e-6), which balances the
/// truncation error of a central difference (`h^2`) against rounding
/// (`eps / h`): a relative error of about 1e-10 on a smooth problem of
/// moderate scale. An error near 1 means a wrong entry; one near the
/// step means a kink (a maximum whose argument changes between `x - h`
/// and `x + h`).
///
/// ```
/// use hpsoga::{Bounds, ConstraintCounts, Evaluation, EvaluationFailure, EvaluationResult};
/// use hpsoga::{Problem, Sparsity, check_derivatives};
///
/// /// Minimise x0 + x1 subject to x0^2 + x1^2 <= 1.
/// struct Disc(Bounds);
/// impl Problem for Disc {
///     fn bounds(&self) -> &Bounds { &self.0 }
///     fn evaluate(&self, x: &[f64]) -> EvaluationResult {
///         Ok(Evaluation::new(x[0] + x[1], (x[0] * x[0] + x[1] * x[1] - 1.0).max(0.0)))
///     }
///     fn constraint_counts(&self) -> ConstraintCounts { ConstraintCounts::new(1, 0) }
///     fn constraints(&self, x: &[f64], g: &mut [f64], _: &mut [f64]) -> Result<(), EvaluationFailure> {
///         g[0] = x[0] * x[0] + x[1] * x[1] - 1.0;
///         Ok(())
///     }
///     fn derivative_pattern(&self) -> Option<Sparsity> { Some(Sparsity::dense(1, 2)) }
///     fn derivatives(&self, x: &[f64], grad: &mut [f64], jac: &mut [f64]) -> Result<(), EvaluationFailure> {
///         grad.copy_from_slice(&[1.0, 1.0]);
///         jac.copy_from_slice(&[2.0 * x[0], 2.0 * x[1]]);
///         Ok(())
///     }
/// }
///
/// let disc = Disc(Bounds::uniform(2, -2.0, 2.0)?);
/// let check = check_derivatives(&disc, &[0.3, -0.7], None)?;
/// assert!(check.worst_error() < 1e-8);
/// assert_eq!(check.entries, 4);
/// # Ok::<(), hpsoga::Error>(())
/// ```
///
/// # Errors
/// [`Error::InvalidSetting`] when the problem offers no derivatives, when
/// its pattern does not fit its dimension and constraint count, when `x`
/// has the wrong length or lies outside the bounds, for a step that is not
/// finite and positive, and when the problem fails or gives a non-finite
/// value at `x` or at a step from it.
pub fn check_derivatives(
    problem: &dyn Problem,
    x: &[f64],
    step: Option<f64>,
) -> Result<DerivativeCheck> {
    let n = problem.dimension();
    let pattern = checked_pattern(problem)?;
    if x.len() != n {
        return Err(Error::LengthMismatch {
            what: "point",
            actual: x.len(),
            expected: n,
        });
    }
    if !problem.bounds().contains(x) {
        return Err(Error::setting(
            "point",
            format!("{x:?}"),
            "a point inside the problem's bounds",
        ));
    }
    let step = step.unwrap_or(f64::EPSILON.cbrt());
    crate::error::check_positive("step", step)?;
    let m = pattern.rows();
    let mut gradient = vec![0.0; n];
    let mut jacobian = vec![0.0; pattern.len()];
    derivatives_at(problem, &pattern, x, &mut gradient, &mut jacobian)?;
    let mut dense = vec![0.0; m * n];
    pattern.scatter(&jacobian, &mut dense);
    let mut in_pattern = vec![false; m * n];
    for &(r, c) in pattern.entries() {
        in_pattern[r * n + c] = true;
    }

    let (lo, hi) = (problem.bounds().lower(), problem.bounds().upper());
    let mut check = DerivativeCheck {
        gradient: None,
        jacobian: None,
        outside_pattern: None,
        entries: n * (1 + m),
        evaluations: 0,
    };
    let mut point = x.to_vec();
    let mut g0 = vec![0.0; m];
    let f0 = value_at(problem, x, &mut g0)?;
    check.evaluations += 1;
    let (mut g_plus, mut g_minus) = (vec![0.0; m], vec![0.0; m]);
    let f_at = |point: &mut Vec<f64>, j: usize, v: f64, g: &mut [f64]| {
        point[j] = v;
        let f = value_at(problem, point, g);
        point[j] = x[j];
        f
    };
    for j in 0..n {
        let h = step * x[j].abs().max(1.0);
        // Central where the box allows; at a bound, the one-sided
        // difference of the same order, (-3 f(x) + 4 f(x + h) - f(x + 2h)) / 2h;
        // in a box narrower than 3h, a central one over what it has.
        let (f_plus, f_minus, width);
        if x[j] + h <= hi[j] && x[j] - h >= lo[j] {
            f_plus = f_at(&mut point, j, x[j] + h, &mut g_plus)?;
            f_minus = f_at(&mut point, j, x[j] - h, &mut g_minus)?;
            width = 2.0 * h;
        } else if x[j] + 2.0 * h <= hi[j] || x[j] - 2.0 * h >= lo[j] {
            let side = if x[j] + 2.0 * h <= hi[j] { 1.0 } else { -1.0 };
            let f1 = f_at(&mut point, j, x[j] + side * h, &mut g_plus)?;
            let f2 = f_at(&mut point, j, x[j] + 2.0 * side * h, &mut g_minus)?;
            // Written as a difference over a width: the estimate is
            // (f_plus - f_minus) / width with these.
            f_plus = 4.0 * f1 - 3.0 * f0;
            f_minus = f2;
            for r in 0..m {
                g_plus[r] = 4.0 * g_plus[r] - 3.0 * g0[r];
            }
            width = 2.0 * side * h;
        } else {
            let (a, b) = ((x[j] + h).min(hi[j]), (x[j] - h).max(lo[j]));
            f_plus = f_at(&mut point, j, a, &mut g_plus)?;
            f_minus = f_at(&mut point, j, b, &mut g_minus)?;
            width = a - b;
        }
        check.evaluations += 2;
        let record = |slot: &mut Option<Discrepancy>, row, given: f64, estimate: f64| {
            let error = (given - estimate).abs() / 1f64.max(given.abs()).max(estimate.abs());
            if slot.is_none_or(|d| error > d.error) {
                *slot = Some(Discrepancy {
                    row,
                    column: j,
                    given,
                    estimate,
                    error,
                });
            }
        };
        record(
            &mut check.gradient,
            None,
            gradient[j],
            (f_plus - f_minus) / width,
        );
        for r in 0..m {
            let estimate = (g_plus[r] - g_minus[r]) / width;
            let slot = if in_pattern[r * n + j] {
                &mut check.jacobian
            } else {
                &mut check.outside_pattern
            };
            record(slot, Some(r), dense[r * n + j], estimate);
        }
    }
    Ok(check)
}

/// The problem's pattern, checked against its dimension and constraints.
pub(crate) fn checked_pattern(problem: &dyn Problem) -> Result<Sparsity> {
    let Some(pattern) = problem.derivative_pattern() else {
        return Err(Error::setting(
            "derivatives",
            "none",
            "a problem whose derivative_pattern is Some",
        ));
    };
    let (m, n) = (problem.constraint_counts().total(), problem.dimension());
    if (pattern.rows(), pattern.columns()) != (m, n) {
        return Err(Error::setting(
            "derivative pattern",
            format!(
                "{} x {} for {m} constraints and {n} coordinates",
                pattern.rows(),
                pattern.columns()
            ),
            "one row per constraint and one column per coordinate",
        ));
    }
    Ok(pattern)
}

/// The problem's derivatives at `x`, every value finite.
pub(crate) fn derivatives_at(
    problem: &dyn Problem,
    pattern: &Sparsity,
    x: &[f64],
    gradient: &mut [f64],
    jacobian: &mut [f64],
) -> Result<()> {
    problem.derivatives(x, gradient, jacobian).map_err(|e| {
        Error::setting(
            "derivatives",
            format!("{x:?}: {}", e.reason()),
            "derivatives the problem can give at the point",
        )
    })?;
    if let Some(j) = gradient.iter().position(|v| !v.is_finite()) {
        return Err(Error::setting(
            "gradient entry",
            format!("{j} = {}", gradient[j]),
            "a finite derivative",
        ));
    }
    if let Some(k) = jacobian.iter().position(|v| !v.is_finite()) {
        let (r, c) = pattern.entries()[k];
        return Err(Error::setting(
            "Jacobian entry",
            format!("({r}, {c}) = {}", jacobian[k]),
            "a finite derivative",
        ));
    }
    Ok(())
}

/// The objective at `x`, with the constraints in `g`, all finite.
fn value_at(problem: &dyn Problem, x: &[f64], g: &mut [f64]) -> Result<f64> {
    let counts = problem.constraint_counts();
    let (ineq, eq) = g.split_at_mut(counts.inequality);
    let e = problem
        .evaluate_with_constraints(x, ineq, eq)
        .map_err(|e| {
            Error::setting(
                "point",
                format!("{x:?}: {}", e.reason()),
                "a point where the problem evaluates",
            )
        })?;
    if !e.objective.is_finite() || g.iter().any(|v| !v.is_finite()) {
        return Err(Error::setting(
            "point",
            format!("{x:?}"),
            "finite objective and constraints near the checked point",
        ));
    }
    Ok(e.objective)
}
