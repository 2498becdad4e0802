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

    /// Repairs `x` and says whether it was moved, for engines that adjust
    /// a velocity with the position.
    #[inline]
    pub(crate) fn apply_flagged(self, x: f64, lo: f64, hi: f64) -> (f64, bool) {
        if lo <= x && x <= hi {
            (x, false)
        } else {
            (self.apply(x, lo, hi), true)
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
