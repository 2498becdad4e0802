//! Sine and cosine without branches or fused operations, so that the same
//! code vectorises on every instruction set and gives the same bits in
//! every lane.
//!
//! The argument is reduced by the nearest multiple of pi/2 in three parts
//! (Cody and Waite; the split is Cephes', whose first two parts have at
//! most 23 significant bits, so that their products with the quotient are
//! exact without a fused multiply-add), then Cephes' minimax polynomials on
//! [-pi/4, pi/4] give both values, and the quadrant swaps and signs them.

// The constants are written as Cephes publishes them, digits beyond a
// double's included, so that they can be checked against the source.
#![allow(clippy::excessive_precision)]

/// Beyond this magnitude the three-part reduction loses exactness (the
/// quotient needs more than 29 bits); the platform's `sin_cos` takes over.
const REDUCTION_LIMIT: f64 = 67_108_864.0; // 2^26

/// 1.5 * 2^52: adding it rounds to an integer (ties to even) and leaves
/// the integer in the low bits of the mantissa.
const ROUNDER: f64 = 6_755_399_441_055_744.0;

const SIGN: u64 = 1 << 63;

// pi/2 = DP1 + DP2 + DP3 (Cephes' sin.c split of pi/4, doubled).
const DP1: f64 = 7.853_981_256_484_985_351_56e-1 * 2.0;
const DP2: f64 = 3.774_894_707_930_798_176_68e-8 * 2.0;
const DP3: f64 = 2.695_151_429_079_059_526_45e-15 * 2.0;

// sin r = r + r^3 P(r^2), cos r = 1 - r^2 / 2 + r^4 Q(r^2) (Cephes).
const SIN: [f64; 6] = [
    -1.666_666_666_666_663_072_95e-1,
    8.333_333_333_322_118_588_78e-3,
    -1.984_126_982_958_953_859_96e-4,
    2.755_731_362_138_572_452_13e-6,
    -2.505_074_776_285_780_728_66e-8,
    1.589_623_015_765_465_680_60e-10,
];
const COS: [f64; 6] = [
    4.166_666_666_666_659_292_18e-2,
    -1.388_888_888_887_305_641_16e-3,
    2.480_158_728_885_170_453_48e-5,
    -2.755_731_417_929_673_881_12e-7,
    2.087_570_084_197_473_167_78e-9,
    -1.135_853_652_138_768_173_00e-11,
];

/// `c0 + c1 z + ... + c5 z^5` (with `z2 = z^2`) by Estrin's scheme: three independent pairs
/// joined by `z^2` and `z^4`, half the dependent steps of Horner's rule
/// (the kernel's latency, not its arithmetic, limits a batch).
#[inline(always)]
fn polynomial(z: f64, z2: f64, c: &[f64; 6]) -> f64 {
    (c[0] + c[1] * z) + (c[2] + c[3] * z) * z2 + (c[4] + c[5] * z) * (z2 * z2)
}

/// Sine and cosine of `x` for finite |x| <= 2^26 (NaN for NaN or an
/// infinity); beyond, a value the caller replaces (see [`needs_platform`]).
#[inline(always)]
pub(crate) fn sin_cos_kernel(x: f64) -> (f64, f64) {
    let xa = f64::from_bits(x.to_bits() & !SIGN);
    let t = xa * std::f64::consts::FRAC_2_PI + ROUNDER;
    let q = t.to_bits();
    let y = t - ROUNDER;
    let r = ((xa - y * DP1) - y * DP2) - y * DP3;
    let r2 = r * r;
    let r4 = r2 * r2;
    let s = r + (r * r2) * polynomial(r2, r4, &SIN);
    let c = (1.0 - 0.5 * r2) + r4 * polynomial(r2, r4, &COS);
    // Odd quadrants swap sine and cosine; bit 1 of the quadrant (and the
    // argument's sign) flips the sine, bit 1 of quadrant + 1 the cosine.
    let swap = 0u64.wrapping_sub(q & 1);
    let (sb, cb) = (s.to_bits(), c.to_bits());
    let sin_bits = (cb & swap) | (sb & !swap);
    let cos_bits = (sb & swap) | (cb & !swap);
    let sin_sign = ((q << 62) ^ x.to_bits()) & SIGN;
    let cos_sign = (q.wrapping_add(1) << 62) & SIGN;
    (
        f64::from_bits(sin_bits ^ sin_sign),
        f64::from_bits(cos_bits ^ cos_sign),
    )
}

/// Below this magnitude the nearest multiple of pi/2 is 0: `|x| 2/pi`
/// stays under 0.49975, so the reduction and the quadrant change nothing
/// and [`sin_cos_small`] gives [`sin_cos_kernel`]'s bits.
pub(crate) const SMALL_LIMIT: f64 = 0.785;

/// [`sin_cos_kernel`] for |x| <= [`SMALL_LIMIT`]: the same polynomials
/// on the unreduced argument, to the bit (quadrant 0 leaves `r = |x|`
/// exactly, swaps nothing and gives the sine the sign of `x`). A
/// flight-path angle within 45 degrees of level, or a heading within 45
/// degrees of the first, skips half of the kernel's operations.
///
/// The four polynomial lines repeat the kernel's on purpose: moved into
/// one function that both call (inlined all the same), they made the
/// AVX-512 batch 2.7 times slower (54 against 20 us per evaluation): the
/// compiler stopped vectorising the lanes' loop.
#[inline(always)]
pub(crate) fn sin_cos_small(x: f64) -> (f64, f64) {
    let r = f64::from_bits(x.to_bits() & !SIGN);
    let r2 = r * r;
    let r4 = r2 * r2;
    let s = r + (r * r2) * polynomial(r2, r4, &SIN);
    let c = (1.0 - 0.5 * r2) + r4 * polynomial(r2, r4, &COS);
    (f64::from_bits(s.to_bits() ^ (x.to_bits() & SIGN)), c)
}

/// Whether `x` is small enough for [`sin_cos_small`]. NaN is not (the
/// full kernel gives NaN as the platform does).
#[inline(always)]
pub(crate) fn is_small(x: f64) -> bool {
    x.abs() <= SMALL_LIMIT
}

/// The platform's sine and cosine, for the arguments
/// [`sin_cos_kernel`] does not cover. Kept out of line and cold: the
/// compiler treats `f64::sin_cos` as free of side effects and would
/// otherwise compute it for every argument, ahead of the test that
/// rarely needs it.
#[cold]
#[inline(never)]
pub(crate) fn platform_sin_cos(x: f64) -> (f64, f64) {
    x.sin_cos()
}

/// Whether `x` is too large for [`sin_cos_kernel`]. Infinities count (the
/// platform gives them NaN, as the kernel would); NaN does not.
#[inline(always)]
pub(crate) fn needs_platform(x: f64) -> bool {
    x.abs() > REDUCTION_LIMIT
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Units in the last place between `a` and the platform's `b`,
    /// measured on the larger of |b| and 2^-60 (near a zero the absolute
    /// error is what counts).
    fn ulps(a: f64, b: f64) -> f64 {
        (a - b).abs() / f64::EPSILON / b.abs().max(2f64.powi(-60)).max(f64::MIN_POSITIVE)
    }

    #[test]
    fn exact_at_the_quadrant_points() {
        assert_eq!(sin_cos_kernel(0.0), (0.0, 1.0));
        let (s, c) = sin_cos_kernel(-0.0);
        assert!(s == 0.0 && s.is_sign_negative() && c == 1.0);
        let (s, c) = sin_cos_kernel(std::f64::consts::FRAC_PI_2);
        assert_eq!(s, 1.0);
        assert!(c.abs() < 1e-16);
        let (s, c) = sin_cos_kernel(std::f64::consts::PI);
        assert!(s.abs() < 1.3e-16 && c == -1.0);
    }

    #[test]
    fn non_finite_gives_nan() {
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (s, c) = sin_cos_kernel(x);
            assert!(s.is_nan() && c.is_nan(), "{x}");
            let (s, c) = <f64 as crate::lanes::Real>::sin_cos(x);
            assert!(s.is_nan() && c.is_nan(), "{x}");
        }
        assert!(needs_platform(1e9) && !needs_platform(1e7) && !needs_platform(f64::NAN));
    }

    #[test]
    fn the_small_kernel_gives_the_full_kernels_bits() {
        // Every argument up to the limit on a grid 1e-6 apart, its
        // negation, the limit itself and the values around zero.
        let same = |x: f64| {
            let (a, b) = (sin_cos_small(x), sin_cos_kernel(x));
            a.0.to_bits() == b.0.to_bits() && a.1.to_bits() == b.1.to_bits()
        };
        let mut k = 0u32;
        while f64::from(k) * 1e-6 <= SMALL_LIMIT {
            let x = f64::from(k) * 1e-6;
            assert!(same(x) && same(-x), "{x}");
            k += 1;
        }
        for x in [
            SMALL_LIMIT,
            -SMALL_LIMIT,
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            1e-300,
        ] {
            assert!(is_small(x) && same(x), "{x}");
        }
        assert!(!is_small(f64::NAN) && !is_small(0.786) && !is_small(f64::INFINITY));
    }

    #[test]
    fn close_to_the_platform_on_a_dense_grid() {
        // Away from zeros of the functions the platform's values are
        // within half an ulp of the truth; within 2 ulp of them means
        // within 2.5 of it.
        let mut worst: f64 = 0.0;
        for k in -200_000..=200_000 {
            let x = k as f64 * 1.000_123e-4;
            let (s, c) = sin_cos_kernel(x);
            worst = worst.max(ulps(s, x.sin())).max(ulps(c, x.cos()));
        }
        assert!(worst <= 2.0, "worst {worst} ulp");
    }
}
