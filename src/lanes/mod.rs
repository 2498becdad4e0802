//! Arithmetic that runs on one `f64` or on several at once, so that a model
//! written once evaluates one decision or a batch of them in SIMD lanes.
//!
//! - [`Real`]: what a vehicle model's equations need (arithmetic, square
//!   root, sine and cosine, comparisons and selection), implemented for
//!   `f64` and for [`Lanes`], `W` values side by side.
//! - [`Mask`]: the result of a comparison, one truth value per lane.
//! - [`Simd`]: which instruction set the batch path runs on, detected once
//!   at run time, or forced.
//!
//! Every operation of [`Lanes`] is the `f64` operation applied lane by
//! lane, and nothing here fuses a multiplication into an addition, so a
//! value computed in a lane has the same bits as the same value computed on
//! one `f64`, on every instruction set. [`Real::sin_cos`] is the crate's
//! own (a Cody-Waite reduction and Cephes' polynomials, branch-free so that
//! it vectorises; a register whose lanes are all within 45 degrees of zero
//! skips the reduction, with the same bits), not the platform's `libm`, for
//! the same reason.
//!
//! ```
//! use hpsoga::lanes::{Lanes, Mask, Real};
//!
//! /// Written once, for any `T: Real`.
//! fn speed<T: Real>(vx: T, vy: T) -> T {
//!     (vx * vx + vy * vy).sqrt()
//! }
//! assert_eq!(speed(3.0, 4.0), 5.0);
//! let batch = speed(Lanes([3.0, 6.0, 0.0, 1.0]), Lanes([4.0, 8.0, 2.0, 0.0]));
//! assert_eq!(batch, Lanes([5.0, 10.0, 2.0, 1.0]));
//! assert!(batch.gt(Real::splat(1.5)).lane(2));
//! ```

mod dispatch;
mod dual;
mod trig;
mod vector;

pub use dispatch::Simd;
pub use dual::Dual;
pub use vector::{LaneMask, Lanes};

use std::fmt::Debug;
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// One truth value per lane: what [`Real`]'s comparisons return and
/// [`Real::select`] takes.
///
/// ```
/// use hpsoga::lanes::{LaneMask, Mask};
///
/// let m = LaneMask::<4>::from_lanes(|i| i % 2 == 0);
/// assert!(m.any() && !m.all());
/// assert!((m | !m).all());
/// assert!(<bool as Mask>::splat(true) & true);
/// ```
pub trait Mask:
    Copy
    + Debug
    + Send
    + Sync
    + 'static
    + BitAnd<Output = Self>
    + BitOr<Output = Self>
    + Not<Output = Self>
{
    /// The same value in every lane.
    fn splat(value: bool) -> Self;
    /// Whether any lane is true.
    fn any(self) -> bool;
    /// Whether every lane is true.
    fn all(self) -> bool;
    /// The value of lane `i` (`i < LANES`).
    fn lane(self, i: usize) -> bool;
}

impl Mask for bool {
    #[inline(always)]
    fn splat(value: bool) -> Self {
        value
    }
    #[inline(always)]
    fn any(self) -> bool {
        self
    }
    #[inline(always)]
    fn all(self) -> bool {
        self
    }
    #[inline(always)]
    fn lane(self, _i: usize) -> bool {
        self
    }
}

/// A real number, or several side by side: what a model's equations are
/// written over, so that one implementation serves both a single
/// evaluation (`f64`) and a batch in SIMD lanes ([`Lanes`]).
///
/// Arithmetic with `f64` constants works on the right (`x * 2.0`,
/// `x - 1.0`); for a constant on the left write `T::splat(2.0) * x`.
/// Comparisons give a [`Mask`], and [`select`](Real::select) picks per
/// lane, where scalar code would branch.
///
/// Methods named like `f64`'s inherent ones differ in two places, the same
/// on every type: [`min`](Real::min) and [`max`](Real::max) follow the
/// hardware's rule for NaN (the second operand wins), and
/// [`sin_cos`](Real::sin_cos) is the crate's own.
///
/// ```
/// use hpsoga::lanes::{Lanes, Real};
///
/// /// Climb rate `v sin(gamma)`, written once.
/// fn climb<T: Real>(v: T, gamma: T) -> T {
///     v * gamma.sin()
/// }
/// let one = climb(200.0, 0.1);
/// let many = climb(Lanes([200.0; 8]), Lanes([0.1; 8]));
/// // The same bits in a lane as on its own.
/// assert_eq!(many.lane(5).to_bits(), one.to_bits());
/// assert!((one - 200.0 * 0.1f64.sin()).abs() < 1e-13);
/// ```
pub trait Real:
    Copy
    + Debug
    + PartialEq
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// The comparison result.
    type Mask: Mask;
    /// Number of lanes (1 for `f64`).
    const LANES: usize;

    /// `value` in every lane.
    fn splat(value: f64) -> Self;
    /// Lane `i` from `f(i)`.
    fn from_lanes(f: impl FnMut(usize) -> f64) -> Self;
    /// The value of lane `i` (`i < LANES`).
    fn lane(self, i: usize) -> f64;

    /// Square root, correctly rounded.
    fn sqrt(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// `if self < other { self } else { other }`: the second operand when
    /// either is NaN.
    fn min(self, other: Self) -> Self;
    /// `if self > other { self } else { other }`: the second operand when
    /// either is NaN.
    fn max(self, other: Self) -> Self;
    /// Sine and cosine, within 2 units in the last place of libm's for
    /// |x| up to 2^26 (tested), and libm's own beyond.
    fn sin_cos(self) -> (Self, Self);
    /// Sine, as [`sin_cos`](Real::sin_cos).
    #[inline(always)]
    fn sin(self) -> Self {
        self.sin_cos().0
    }
    /// Cosine, as [`sin_cos`](Real::sin_cos).
    #[inline(always)]
    fn cos(self) -> Self {
        self.sin_cos().1
    }

    /// `self < other`, lane by lane.
    fn lt(self, other: Self) -> Self::Mask;
    /// `self <= other`, lane by lane.
    fn le(self, other: Self) -> Self::Mask;
    /// `self > other`, lane by lane.
    #[inline(always)]
    fn gt(self, other: Self) -> Self::Mask {
        other.lt(self)
    }
    /// `self >= other`, lane by lane.
    #[inline(always)]
    fn ge(self, other: Self) -> Self::Mask {
        other.le(self)
    }
    /// Whether each lane is finite (neither infinite nor NaN).
    fn is_finite(self) -> Self::Mask;
    /// `if_true` in the lanes where `mask` is true, `if_false` elsewhere.
    fn select(mask: Self::Mask, if_true: Self, if_false: Self) -> Self;
}

impl Real for f64 {
    type Mask = bool;
    const LANES: usize = 1;

    #[inline(always)]
    fn splat(value: f64) -> Self {
        value
    }
    #[inline(always)]
    fn from_lanes(mut f: impl FnMut(usize) -> f64) -> Self {
        f(0)
    }
    #[inline(always)]
    fn lane(self, _i: usize) -> f64 {
        self
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        if self < other { self } else { other }
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        if self > other { self } else { other }
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        if trig::is_small(self) {
            return trig::sin_cos_small(self);
        }
        let (s, c) = trig::sin_cos_kernel(self);
        if trig::needs_platform(self) {
            trig::platform_sin_cos(self)
        } else {
            (s, c)
        }
    }
    #[inline(always)]
    fn lt(self, other: Self) -> bool {
        self < other
    }
    #[inline(always)]
    fn le(self, other: Self) -> bool {
        self <= other
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
    #[inline(always)]
    fn select(mask: bool, if_true: Self, if_false: Self) -> Self {
        if mask { if_true } else { if_false }
    }
}
