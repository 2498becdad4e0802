//! `Lanes<W>` computes in each lane exactly what `f64` computes, and the
//! crate's sine and cosine stay within 2 units in the last place of the
//! platform's.

use hpsoga::lanes::{LaneMask, Lanes, Mask, Real};
use proptest::prelude::*;

fn lanes(v: &[f64]) -> Lanes<8> {
    Lanes(std::array::from_fn(|i| v[i]))
}

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -1e3f64..1e3,
        2 => any::<f64>(),
        1 => Just(0.0),
        1 => Just(-0.0),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
    ]
}

/// An `f64` operation of two operands.
type Binary = fn(f64, f64) -> f64;

fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

/// Units in the last place between `a` and `b`, measured on the larger of
/// |b| and 2^-60 (near a zero of the function the absolute error counts).
fn ulps(a: f64, b: f64) -> f64 {
    (a - b).abs() / f64::EPSILON / b.abs().max(2f64.powi(-60))
}

proptest! {
    #[test]
    fn every_lane_is_the_f64_operation(
        a in prop::collection::vec(any_f64(), 8),
        b in prop::collection::vec(any_f64(), 8),
        k in any_f64(),
    ) {
        let (x, y) = (lanes(&a), lanes(&b));
        let results: [(Lanes<8>, Binary); 6] = [
            (x + y, |p, q| p + q),
            (x - y, |p, q| p - q),
            (x * y, |p, q| p * q),
            (x / y, |p, q| p / q),
            (x.min(y), <f64 as Real>::min),
            (x.max(y), <f64 as Real>::max),
        ];
        for (got, f) in results {
            for i in 0..8 {
                prop_assert!(same(got.lane(i), f(a[i], b[i])), "lane {}: {} vs {}", i, got.lane(i), f(a[i], b[i]));
            }
        }
        for i in 0..8 {
            prop_assert!(same((x * k).lane(i), a[i] * k));
            prop_assert!(same((x - k).lane(i), a[i] - k));
            prop_assert!(same((-x).lane(i), -a[i]));
            prop_assert!(same(x.sqrt().lane(i), a[i].sqrt()));
            prop_assert!(same(x.abs().lane(i), a[i].abs()));
            let (s, c) = x.sin_cos();
            let (s1, c1) = <f64 as Real>::sin_cos(a[i]);
            prop_assert!(same(s.lane(i), s1) && same(c.lane(i), c1), "sin_cos lane {}", i);
            prop_assert_eq!(x.lt(y).lane(i), a[i] < b[i]);
            prop_assert_eq!(x.le(y).lane(i), a[i] <= b[i]);
            prop_assert_eq!(x.gt(y).lane(i), a[i] > b[i]);
            prop_assert_eq!(x.is_finite().lane(i), a[i].is_finite());
            let picked = Lanes::select(x.lt(y), x, y).lane(i);
            let expected = if a[i] < b[i] { a[i] } else { b[i] };
            prop_assert!(same(picked, expected));
        }
    }

    #[test]
    fn masks_combine_lane_by_lane(a in prop::collection::vec(any::<bool>(), 8), b in prop::collection::vec(any::<bool>(), 8)) {
        let (m, n) = (LaneMask::<8>::from_lanes(|i| a[i]), LaneMask::<8>::from_lanes(|i| b[i]));
        for i in 0..8 {
            prop_assert_eq!((m & n).lane(i), a[i] && b[i]);
            prop_assert_eq!((m | n).lane(i), a[i] || b[i]);
            prop_assert_eq!((!m).lane(i), !a[i]);
        }
        prop_assert_eq!(m.any(), a.iter().any(|&v| v));
        prop_assert_eq!(m.all(), a.iter().all(|&v| v));
    }

    #[test]
    fn sine_and_cosine_are_within_two_ulp_of_the_platform(x in prop_oneof![-10.0f64..10.0, -1e6f64..1e6, -6e7f64..6e7]) {
        let (s, c) = <f64 as Real>::sin_cos(x);
        prop_assert!(ulps(s, x.sin()) <= 2.0, "sin {}: {} vs {}", x, s, x.sin());
        prop_assert!(ulps(c, x.cos()) <= 2.0, "cos {}: {} vs {}", x, c, x.cos());
    }

    #[test]
    fn a_register_of_small_angles_gives_each_lane_its_own_bits(
        a in prop::collection::vec(-0.785f64..=0.785, 8),
        big in prop::option::of((0usize..8, -1e3f64..1e3)),
    ) {
        // All eight within 45 degrees take the short kernel; one larger
        // lane sends the register through the full one. Either way each
        // lane is the f64 value, and close to the platform's.
        let mut a = a;
        if let Some((i, v)) = big {
            a[i] = v;
        }
        let (s, c) = lanes(&a).sin_cos();
        for (i, &x) in a.iter().enumerate() {
            let (s1, c1) = <f64 as Real>::sin_cos(x);
            prop_assert!(same(s.lane(i), s1) && same(c.lane(i), c1), "lane {}: {}", i, x);
            prop_assert!(ulps(s1, x.sin()) <= 2.0 && ulps(c1, x.cos()) <= 2.0, "{}", x);
        }
    }

    #[test]
    fn beyond_two_to_the_26_the_platform_answers(x in prop_oneof![7e7f64..1e300, -1e300f64..-7e7]) {
        prop_assert_eq!(<f64 as Real>::sin_cos(x), x.sin_cos());
        let (s, c) = Lanes::<8>::splat(x).sin_cos();
        prop_assert!(same(s.lane(3), x.sin()) && same(c.lane(7), x.cos()));
    }
}

/// A function written once over `Real`, for the dual checks: every
/// operation `Dual` implements, composed.
fn composite<T: Real>(x: T, y: T) -> T {
    let (s, c) = (x * 0.7).sin_cos();
    let r = (x * x + y * y + 1.0).sqrt();
    let m = (x - y).abs().max(y * 0.5).min(r);
    s * y + c / r - m * 3.0 + (y + 2.0) / (x * x + 1.5) - x / 4.0
}

proptest! {
    /// A dual's value has the bits of the same computation on `f64`, and
    /// its derivatives match central differences of that computation
    /// (away from the kinks of abs, min and max).
    #[test]
    fn dual_numbers_carry_the_f64_value_and_its_derivatives(
        x in -3.0f64..3.0, y in -3.0f64..3.0,
    ) {
        use hpsoga::lanes::Dual;
        let d = composite(Dual::<2>::variable(x, 0), Dual::<2>::variable(y, 1));
        prop_assert_eq!(d.value.to_bits(), composite(x, y).to_bits());
        let h = 1e-6;
        let fd = [
            (composite(x + h, y) - composite(x - h, y)) / (2.0 * h),
            (composite(x, y + h) - composite(x, y - h)) / (2.0 * h),
        ];
        // A kink within h of the point: the two sides differ, skip.
        let kinked = [(x + h, y), (x - h, y), (x, y + h), (x, y - h)].iter().any(|&(a, b)| {
            let e = composite(Dual::<2>::variable(a, 0), Dual::<2>::variable(b, 1));
            (e.partials[0] - d.partials[0]).abs() > 1e-3 || (e.partials[1] - d.partials[1]).abs() > 1e-3
        });
        if !kinked {
            for k in 0..2 {
                let scale = 1f64.max(fd[k].abs());
                prop_assert!((d.partials[k] - fd[k]).abs() < 1e-6 * scale, "{:?} vs {:?}", d.partials, fd);
            }
        }
    }
}

#[test]
fn dual_rules_match_their_closed_forms() {
    use hpsoga::lanes::Dual;
    let x = Dual::<1>::variable(2.0, 0);
    assert_eq!((x * x).partials, [4.0]);
    assert_eq!((x / 4.0).partials, [0.25]);
    assert_eq!((Dual::constant(1.0) / x).partials, [-0.25]);
    assert_eq!(x.sqrt().partials, [0.5 / 2f64.sqrt()]);
    let (s, c) = x.sin_cos();
    let (s64, c64) = <f64 as Real>::sin_cos(2.0);
    assert_eq!((s.value, c.value), (s64, c64));
    assert_eq!((s.partials, c.partials), ([c64], [-s64]));
    assert_eq!((-x).partials, [-1.0]);
    assert_eq!(x.abs().partials, [1.0]);
    assert_eq!((-x).abs().partials, [1.0]);
    // A direction past N leaves a constant.
    assert_eq!(Dual::<1>::variable(3.0, 5).partials, [0.0]);
}
