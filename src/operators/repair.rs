//! Repair at the bounds: the [`RepairOperator`] trait the engines call
//! for a coordinate an operator moved outside its interval, and
//! [`Repair`], the crate's two as values of it.

use std::any::Any;
use std::fmt;

use crate::error::Result;
use crate::slot::{Recorded, Slot};

/// What to do with a coordinate that an operator moved outside its bounds.
///
/// ```
/// use hpsoga::operators::Repair;
/// assert_eq!(Repair::Clamp.apply(1.5, 0.0, 1.0), 1.0);
/// assert_eq!(Repair::Reflect.apply(1.25, 0.0, 1.0), 0.75);
/// assert_eq!(Repair::Reflect.apply(-0.25, 0.0, 1.0), 0.25);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Repair {
    /// Put the coordinate on the bound it crossed (a particle's velocity
    /// along it is zeroed: the "absorbing wall"). The default: it keeps the
    /// boundary reachable, where constrained optima often lie.
    #[default]
    Clamp,
    /// Mirror the coordinate back inside, as often as needed (a particle's
    /// velocity along it changes sign).
    Reflect,
}

impl Repair {
    /// Brings `x` into `[lo, hi]`. A NaN `x` goes to the midpoint, so that
    /// no operator can hand a problem a NaN coordinate.
    ///
    /// `lo < hi` must hold (as it does for every [`Bounds`](crate::Bounds)).
    #[inline]
    pub fn apply(self, x: f64, lo: f64, hi: f64) -> f64 {
        if lo <= x && x <= hi {
            return x;
        }
        if x.is_nan() {
            // Halves first: `lo + hi` overflows on a box near f64::MAX.
            return within(0.5 * lo + 0.5 * hi, lo, hi);
        }
        match self {
            Repair::Clamp => within(x, lo, hi),
            Repair::Reflect => {
                let width = hi - lo;
                let (offset, period) = (x - lo, 2.0 * width);
                if !(offset.is_finite() && period.is_finite()) {
                    // An infinite x, or a box wider than half the range of
                    // f64, where the reflection would overflow: clamp.
                    return within(x, lo, hi);
                }
                // Unfold onto a period of 2 * width, then mirror the upper half.
                let t = offset.rem_euclid(period);
                let y = if t <= width { lo + t } else { hi - (t - width) };
                // Rounding can put y a hair outside; this only fixes that.
                within(y, lo, hi)
            }
        }
    }

    /// Repairs every coordinate of `x` against `lower` and `upper`.
    pub fn apply_all(self, x: &mut [f64], lower: &[f64], upper: &[f64]) {
        for ((v, &lo), &hi) in x.iter_mut().zip(lower).zip(upper) {
            *v = self.apply(*v, lo, hi);
        }
    }
}

/// `x` brought into `[lo, hi]` without `f64::clamp`'s panic on bounds that
/// are out of order or NaN (`apply`'s contract excludes them; this keeps a
/// broken contract from aborting a run).
#[inline]
fn within(x: f64, lo: f64, hi: f64) -> f64 {
    x.max(lo).min(hi)
}

/// A repair: what an engine does with a coordinate that a move or an
/// operator put outside its interval.
///
/// [`Repair`] is the crate's two; a repair of one's own is a type
/// implementing this trait, set with
/// [`GeneticStep::repair`](crate::GeneticStep::repair) or
/// [`SwarmMove::repair`](crate::SwarmMove::repair). It is called only for
/// a coordinate outside `[lo, hi]` (perhaps infinite, never NaN: a NaN
/// goes to the midpoint first), and what it returns outside the interval,
/// or NaN, is clamped: a problem is never handed a point outside its box.
///
/// ```
/// use hpsoga::operators::RepairOperator;
/// use hpsoga::{Pso, SwarmMove, Optimizer, Termination, testfns::Sphere};
///
/// /// Back to the middle of the interval.
/// #[derive(Debug)]
/// struct ToMiddle;
///
/// impl RepairOperator for ToMiddle {
///     fn repair(&self, _x: f64, lo: f64, hi: f64) -> f64 {
///         0.5 * lo + 0.5 * hi
///     }
/// }
///
/// let pso = Pso::new().swarm(SwarmMove::new().repair(ToMiddle));
/// let report = pso.minimize(&Sphere::new(4)?, &Termination::new().max_evaluations(5_000), 3)?;
/// assert!(report.best.objective < 1e-2);
/// # Ok::<(), hpsoga::Error>(())
/// ```
pub trait RepairOperator: Any + fmt::Debug + Send + Sync {
    /// A value inside `[lo, hi]` for `x`, which is outside it.
    fn repair(&self, x: f64, lo: f64, hi: f64) -> f64;

    /// A particle's velocity along a coordinate that was repaired, from
    /// its velocity `v` before: zero by default (an absorbing wall).
    fn velocity(&self, v: f64) -> f64 {
        let _ = v;
        0.0
    }

    /// Checks the operator's settings; called before a run's first
    /// evaluation.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`](crate::Error::InvalidSetting) naming the
    /// first bad value.
    fn validate(&self) -> Result<()> {
        Ok(())
    }

    /// What identifies the operator's settings (in a checkpoint, in a
    /// comparison of two settings); the `Debug` form by default.
    fn description(&self) -> String {
        format!("{self:?}")
    }
}

impl RepairOperator for Repair {
    fn repair(&self, x: f64, lo: f64, hi: f64) -> f64 {
        self.apply(x, lo, hi)
    }

    /// Zero after a clamp, the opposite velocity after a reflection.
    fn velocity(&self, v: f64) -> f64 {
        match self {
            Repair::Clamp => 0.0,
            Repair::Reflect => -v,
        }
    }
}

crate::slot::family!(RepairFamily, dyn RepairOperator, Repair, "repair");

/// The repair an engine's settings hold.
pub(crate) type RepairBox = Slot<RepairFamily>;

impl RepairBox {
    /// `x` brought into `[lo, hi]`: itself when it is inside, the
    /// midpoint for a NaN, else the operator's value, clamped.
    #[inline]
    pub(crate) fn apply(&self, x: f64, lo: f64, hi: f64) -> f64 {
        self.apply_flagged(x, lo, hi).0
    }

    /// [`apply`](Self::apply), and whether `x` was moved.
    #[inline]
    pub(crate) fn apply_flagged(&self, x: f64, lo: f64, hi: f64) -> (f64, bool) {
        if lo <= x && x <= hi {
            return (x, false);
        }
        if x.is_nan() {
            // Halves first: `lo + hi` overflows on a box near f64::MAX.
            return (within(0.5 * lo + 0.5 * hi, lo, hi), true);
        }
        let y = self.0.repair(x, lo, hi);
        let y = if lo <= y && y <= hi {
            y
        } else if y.is_nan() {
            within(x, lo, hi)
        } else {
            within(y, lo, hi)
        };
        (y, true)
    }

    /// Repairs every coordinate of `x` against `lower` and `upper`.
    pub(crate) fn apply_all(&self, x: &mut [f64], lower: &[f64], upper: &[f64]) {
        for ((v, &lo), &hi) in x.iter_mut().zip(lower).zip(upper) {
            *v = self.apply(*v, lo, hi);
        }
    }
}

/// A repair read back from a file clamps if it is ever run (it is not:
/// it refuses to validate).
impl RepairOperator for Recorded {
    fn repair(&self, x: f64, lo: f64, hi: f64) -> f64 {
        within(x, lo, hi)
    }
    fn validate(&self) -> Result<()> {
        Err(self.refusal())
    }
    fn description(&self) -> String {
        self.description.clone()
    }
}
