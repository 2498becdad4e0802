//! [`Lanes`], `W` values of `f64` side by side, and [`LaneMask`].
//!
//! Each operation is a loop over the lanes applying the `f64` operation,
//! written so that the compiler turns it into whole-register instructions
//! (the loops have no branches and a fixed trip count); what a lane
//! computes is therefore exactly what `f64` computes.

// Index loops over 0..W, lanes of several arrays at once, are the form
// the vectoriser turns into whole-register instructions most reliably.
#![allow(clippy::needless_range_loop)]

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

use super::{Mask, Real, trig};

/// `W` values of `f64` side by side, computed on together: a batch of `W`
/// evaluations in SIMD lanes. See [`Real`].
///
/// ```
/// use hpsoga::lanes::{Lanes, Real};
///
/// let x = Lanes([1.0, 4.0, 9.0, 16.0]);
/// assert_eq!((x.sqrt() + 1.0).0, [2.0, 3.0, 4.0, 5.0]);
/// assert_eq!(Lanes::<4>::splat(2.5).lane(3), 2.5);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(transparent)]
pub struct Lanes<const W: usize>(pub [f64; W]);

/// One truth value per lane of a [`Lanes<W>`](Lanes), stored as all ones
/// or all zeros in 64 bits, which is what SIMD comparisons produce and
/// blends consume.
///
/// ```
/// use hpsoga::lanes::{LaneMask, Lanes, Mask, Real};
///
/// let m = Lanes([1.0, 5.0]).lt(Lanes([2.0, 2.0]));
/// assert_eq!(m, LaneMask::from_lanes(|i| i == 0));
/// assert!(m.lane(0) && !m.lane(1));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(transparent)]
pub struct LaneMask<const W: usize>([u64; W]);

impl<const W: usize> LaneMask<W> {
    /// Lane `i` from `f(i)`.
    #[inline(always)]
    pub fn from_lanes(mut f: impl FnMut(usize) -> bool) -> Self {
        let mut m = [0u64; W];
        for (i, slot) in m.iter_mut().enumerate() {
            *slot = all_ones_if(f(i));
        }
        LaneMask(m)
    }
}

#[inline(always)]
fn all_ones_if(b: bool) -> u64 {
    0u64.wrapping_sub(u64::from(b))
}

macro_rules! mask_binary {
    ($trait:ident, $method:ident, $op:tt) => {
        impl<const W: usize> $trait for LaneMask<W> {
            type Output = Self;
            #[inline(always)]
            fn $method(self, other: Self) -> Self {
                let mut out = self.0;
                for i in 0..W {
                    out[i] = self.0[i] $op other.0[i];
                }
                LaneMask(out)
            }
        }
    };
}
mask_binary!(BitAnd, bitand, &);
mask_binary!(BitOr, bitor, |);

impl<const W: usize> Not for LaneMask<W> {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        let mut out = self.0;
        for v in &mut out {
            *v = !*v;
        }
        LaneMask(out)
    }
}

impl<const W: usize> Mask for LaneMask<W> {
    #[inline(always)]
    fn splat(value: bool) -> Self {
        LaneMask([all_ones_if(value); W])
    }
    #[inline(always)]
    fn any(self) -> bool {
        self.0.iter().fold(0, |a, &b| a | b) != 0
    }
    #[inline(always)]
    fn all(self) -> bool {
        self.0.iter().fold(u64::MAX, |a, &b| a & b) == u64::MAX
    }
    #[inline(always)]
    fn lane(self, i: usize) -> bool {
        self.0[i] != 0
    }
}

impl<const W: usize> Lanes<W> {
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        let mut out = self.0;
        for v in &mut out {
            *v = f(*v);
        }
        Lanes(out)
    }

    #[inline(always)]
    fn zip(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let mut out = self.0;
        for i in 0..W {
            out[i] = f(self.0[i], other.0[i]);
        }
        Lanes(out)
    }

    #[inline(always)]
    fn compare(self, other: Self, f: impl Fn(f64, f64) -> bool) -> LaneMask<W> {
        let mut out = [0u64; W];
        for i in 0..W {
            out[i] = all_ones_if(f(self.0[i], other.0[i]));
        }
        LaneMask(out)
    }
}

macro_rules! lanes_binary {
    ($trait:ident, $method:ident, $op:tt) => {
        impl<const W: usize> $trait for Lanes<W> {
            type Output = Self;
            #[inline(always)]
            fn $method(self, other: Self) -> Self {
                self.zip(other, |a, b| a $op b)
            }
        }
        impl<const W: usize> $trait<f64> for Lanes<W> {
            type Output = Self;
            #[inline(always)]
            fn $method(self, other: f64) -> Self {
                self.map(|a| a $op other)
            }
        }
    };
}
lanes_binary!(Add, add, +);
lanes_binary!(Sub, sub, -);
lanes_binary!(Mul, mul, *);
lanes_binary!(Div, div, /);

impl<const W: usize> Neg for Lanes<W> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self.map(|a| -a)
    }
}

impl<const W: usize> Real for Lanes<W> {
    type Mask = LaneMask<W>;
    const LANES: usize = W;

    #[inline(always)]
    fn splat(value: f64) -> Self {
        Lanes([value; W])
    }
    #[inline(always)]
    fn from_lanes(mut f: impl FnMut(usize) -> f64) -> Self {
        let mut out = [0.0; W];
        for (i, v) in out.iter_mut().enumerate() {
            *v = f(i);
        }
        Lanes(out)
    }
    #[inline(always)]
    fn lane(self, i: usize) -> f64 {
        self.0[i]
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        self.map(f64::sqrt)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        self.map(f64::abs)
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        self.zip(other, <f64 as Real>::min)
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        self.zip(other, <f64 as Real>::max)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (mut s, mut c) = ([0.0; W], [0.0; W]);
        // One test for the whole register: when every lane is within 45
        // degrees of zero, the reduction and quadrant are skipped, with
        // the same bits (`trig::sin_cos_small`).
        let mut small = true;
        for i in 0..W {
            small &= trig::is_small(self.0[i]);
        }
        if small {
            for i in 0..W {
                (s[i], c[i]) = trig::sin_cos_small(self.0[i]);
            }
            return (Lanes(s), Lanes(c));
        }
        let mut large = false;
        for i in 0..W {
            (s[i], c[i]) = trig::sin_cos_kernel(self.0[i]);
            large |= trig::needs_platform(self.0[i]);
        }
        if large {
            // Rare (|x| > 2^26): the lanes that need it, as f64 would.
            for i in 0..W {
                if trig::needs_platform(self.0[i]) {
                    (s[i], c[i]) = trig::platform_sin_cos(self.0[i]);
                }
            }
        }
        (Lanes(s), Lanes(c))
    }
    #[inline(always)]
    fn lt(self, other: Self) -> LaneMask<W> {
        self.compare(other, |a, b| a < b)
    }
    #[inline(always)]
    fn le(self, other: Self) -> LaneMask<W> {
        self.compare(other, |a, b| a <= b)
    }
    #[inline(always)]
    fn is_finite(self) -> LaneMask<W> {
        let mut out = [0u64; W];
        for i in 0..W {
            out[i] = all_ones_if(self.0[i].is_finite());
        }
        LaneMask(out)
    }
    #[inline(always)]
    fn select(mask: LaneMask<W>, if_true: Self, if_false: Self) -> Self {
        let mut out = [0.0; W];
        for i in 0..W {
            let m = mask.0[i];
            out[i] = f64::from_bits((if_true.0[i].to_bits() & m) | (if_false.0[i].to_bits() & !m));
        }
        Lanes(out)
    }
}
