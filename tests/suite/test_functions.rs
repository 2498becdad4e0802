//! The test functions added for the rotated suite, against their
//! definitions' own properties.

use hpsoga::testfns::{Benchmark, Ellipsoid, ModifiedSchwefel, Weierstrass};
use proptest::prelude::*;

#[test]
fn each_minimum_is_attained_at_its_minimiser() {
    for f in [
        Box::new(Ellipsoid::new(7).unwrap()) as Box<dyn Benchmark>,
        Box::new(Weierstrass::new(7).unwrap()),
        Box::new(ModifiedSchwefel::new(7).unwrap()),
    ] {
        let value = f.evaluate(&f.minimizer()).unwrap().objective;
        assert!(value.abs() < 1e-12, "{}: {value}", f.name());
    }
}

proptest! {
    /// The ellipsoid's axes: 1 on the first coordinate, 10^6 on the last.
    #[test]
    fn the_ellipsoid_weighs_its_axes_from_one_to_a_million(v in -100.0f64..100.0, d in 2usize..12) {
        let mut x = vec![0.0; d];
        x[0] = v;
        prop_assert!((Ellipsoid::value(&x) - v * v).abs() <= 1e-12 * v * v);
        x[0] = 0.0;
        x[d - 1] = v;
        prop_assert!((Ellipsoid::value(&x) - 1e6 * v * v).abs() <= 1e-9 * v * v);
    }

    /// Weierstrass has period 1 in each coordinate (b = 3 is odd, so
    /// every term's period divides 1), and is never below its minimum.
    #[test]
    fn weierstrass_is_periodic_and_bounded_below(x in proptest::collection::vec(-0.5f64..0.5, 1..6)) {
        let moved: Vec<f64> = x.iter().map(|v| v + 1.0).collect();
        let (a, b) = (Weierstrass::value(&x), Weierstrass::value(&moved));
        prop_assert!((a - b).abs() <= 1e-9 * (1.0 + a.abs()), "{a} {b}");
        prop_assert!(a >= -1e-9);
    }

    /// The modified Schwefel's continuation outside `|z| <= 500` joins the
    /// inside at the seam, and it never goes below its minimum.
    #[test]
    fn the_modified_schwefel_is_continuous_at_its_seams_and_bounded_below(
        x in proptest::collection::vec(-500.0f64..500.0, 1..6),
        far in -3000.0f64..3000.0,
    ) {
        let offset: f64 = 420.968_746_227_503_6;
        for seam in [500.0 - offset, -500.0 - offset] {
            let inside = ModifiedSchwefel::value(&[seam - 1e-9 * seam.signum()]);
            let outside = ModifiedSchwefel::value(&[seam + 1e-9 * seam.signum()]);
            prop_assert!((inside - outside).abs() < 1e-4, "{seam}: {inside} {outside}");
        }
        prop_assert!(ModifiedSchwefel::value(&x) >= -1e-9);
        prop_assert!(ModifiedSchwefel::value(&[far]) >= -1e-9);
    }
}
