//! Forward-mode automatic differentiation: [`Dual`], a value with its
//! derivatives along `N` directions, as a [`Real`], so that a model
//! written once over `Real` (a vehicle, the formation problem's flight)
//! gives exact derivatives with no line of its own.
//!
//! The value part of every operation is the `f64` operation itself, so a
//! dual computation's values have the bits of the same computation on
//! `f64`: the derivative of a flight is taken along the very flight an
//! evaluation flies.

use std::ops::{Add, Div, Mul, Neg, Sub};

use super::Real;

/// A value and its derivatives along `N` directions: `value + eps .
/// partials` with `eps_i eps_j = 0` (a dual number in `N` directions).
///
/// Arithmetic follows the chain rule; a comparison, a minimum, a maximum
/// or a selection looks at values only and carries the derivatives of the
/// branch taken (the derivative of a kink is the one of the side taken).
///
/// ```
/// use hpsoga::lanes::{Dual, Real};
///
/// // f(x, y) = x sin(y) + sqrt(x), at (4, 0.5), along dx and dy.
/// let x = Dual::<2>::variable(4.0, 0);
/// let y = Dual::<2>::variable(0.5, 1);
/// let f = x * y.sin() + x.sqrt();
/// assert_eq!(f.value, 4.0 * 0.5f64.sin() + 2.0);
/// assert!((f.partials[0] - (0.5f64.sin() + 0.25)).abs() < 1e-15);
/// assert!((f.partials[1] - 4.0 * 0.5f64.cos()).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual<const N: usize> {
    /// The value.
    pub value: f64,
    /// Its derivative along each direction.
    pub partials: [f64; N],
}

impl<const N: usize> Dual<N> {
    /// A constant: every derivative zero.
    #[inline(always)]
    pub fn constant(value: f64) -> Self {
        Dual {
            value,
            partials: [0.0; N],
        }
    }

    /// The variable of direction `direction`: derivative 1 along it, 0
    /// along the others (a constant if `direction >= N`).
    #[inline(always)]
    pub fn variable(value: f64, direction: usize) -> Self {
        let mut partials = [0.0; N];
        if let Some(p) = partials.get_mut(direction) {
            *p = 1.0;
        }
        Dual { value, partials }
    }

    /// `value` with these derivatives.
    #[inline(always)]
    pub fn new(value: f64, partials: [f64; N]) -> Self {
        Dual { value, partials }
    }

    /// The derivatives scaled by `k`, with value `value`: the chain rule
    /// for a function of one argument whose derivative there is `k`.
    #[inline(always)]
    fn chain(self, value: f64, k: f64) -> Self {
        let mut partials = self.partials;
        for p in &mut partials {
            *p *= k;
        }
        Dual { value, partials }
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn add(mut self, o: Self) -> Self {
        self.value += o.value;
        for (p, q) in self.partials.iter_mut().zip(o.partials) {
            *p += q;
        }
        self
    }
}

impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(mut self, o: Self) -> Self {
        self.value -= o.value;
        for (p, q) in self.partials.iter_mut().zip(o.partials) {
            *p -= q;
        }
        self
    }
}

impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        let mut partials = [0.0; N];
        for ((r, p), q) in partials.iter_mut().zip(self.partials).zip(o.partials) {
            *r = p * o.value + self.value * q;
        }
        Dual {
            value: self.value * o.value,
            partials,
        }
    }
}

impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        let value = self.value / o.value;
        let inv = 1.0 / o.value;
        let mut partials = [0.0; N];
        for ((r, p), q) in partials.iter_mut().zip(self.partials).zip(o.partials) {
            *r = (p - value * q) * inv;
        }
        Dual { value, partials }
    }
}

impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self.chain(-self.value, -1.0)
    }
}

impl<const N: usize> Add<f64> for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn add(mut self, o: f64) -> Self {
        self.value += o;
        self
    }
}

impl<const N: usize> Sub<f64> for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(mut self, o: f64) -> Self {
        self.value -= o;
        self
    }
}

impl<const N: usize> Mul<f64> for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: f64) -> Self {
        self.chain(self.value * o, o)
    }
}

impl<const N: usize> Div<f64> for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: f64) -> Self {
        let value = self.value / o;
        let inv = 1.0 / o;
        let mut partials = self.partials;
        for p in &mut partials {
            *p *= inv;
        }
        Dual { value, partials }
    }
}

impl<const N: usize> Real for Dual<N> {
    type Mask = bool;
    const LANES: usize = 1;

    #[inline(always)]
    fn splat(value: f64) -> Self {
        Dual::constant(value)
    }
    #[inline(always)]
    fn from_lanes(mut f: impl FnMut(usize) -> f64) -> Self {
        Dual::constant(f(0))
    }
    #[inline(always)]
    fn lane(self, _i: usize) -> f64 {
        self.value
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        let s = self.value.sqrt();
        self.chain(s, 0.5 / s)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        if self.value < 0.0 { -self } else { self }
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        if self.value < other.value {
            self
        } else {
            other
        }
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        if self.value > other.value {
            self
        } else {
            other
        }
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        // The value's bits are those of the crate's `f64` sine and cosine.
        let (s, c) = <f64 as Real>::sin_cos(self.value);
        (self.chain(s, c), self.chain(c, -s))
    }
    #[inline(always)]
    fn lt(self, other: Self) -> bool {
        self.value < other.value
    }
    #[inline(always)]
    fn le(self, other: Self) -> bool {
        self.value <= other.value
    }
    /// Whether the value is finite: a flight goes on or stops as it does
    /// on `f64`, whatever its derivatives.
    #[inline(always)]
    fn is_finite(self) -> bool {
        self.value.is_finite()
    }
    #[inline(always)]
    fn select(mask: bool, if_true: Self, if_false: Self) -> Self {
        if mask { if_true } else { if_false }
    }
}
