//! The local stage's unit box: each coordinate of the problem's box
//! mapped to [0, 1] and back, so that one difference step and one
//! trust-region radius mean the same on every coordinate.

use crate::problem::Bounds;

/// The unit-box point `u` in `bounds`' coordinates, each inside its
/// interval whatever the rounding.
pub(crate) fn from_unit(bounds: &Bounds, u: &[f64], x: &mut Vec<f64>) {
    x.clear();
    x.extend(
        u.iter()
            .zip(bounds.lower().iter().zip(bounds.upper()))
            .map(|(&u, (&lo, &hi))| from_unit_coordinate(u, lo, hi)),
    );
}

/// One coordinate of [`from_unit`]: the point and its difference
/// neighbours go through the same rounding, so that the step actually
/// taken is measured exactly.
pub(crate) fn from_unit_coordinate(u: f64, lo: f64, hi: f64) -> f64 {
    // A NaN goes to the middle of the interval (`update` refuses one
    // before it gets here; this keeps the map total).
    let u = if u.is_nan() { 0.5 } else { u.clamp(0.0, 1.0) };
    (lo + u * (hi - lo)).clamp(lo, hi)
}

/// `x` in the unit box of `bounds`.
pub(crate) fn to_unit(bounds: &Bounds, x: &[f64]) -> Vec<f64> {
    x.iter()
        .zip(bounds.lower().iter().zip(bounds.upper()))
        .map(|(&x, (&lo, &hi))| ((x - lo) / (hi - lo)).clamp(0.0, 1.0))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// The map to the problem's box keeps every point inside it, and
        /// the round trip through the unit box moves a point by rounding
        /// only.
        #[test]
        fn unit_box_round_trips(
            corners in proptest::collection::vec((-1e6f64..1e6, 1e-6f64..1e6), 1..8),
            seed in proptest::collection::vec(0.0f64..=1.0, 8),
        ) {
            let lower: Vec<f64> = corners.iter().map(|c| c.0).collect();
            let upper: Vec<f64> = corners.iter().map(|c| c.0 + c.1).collect();
            let bounds = Bounds::new(lower.clone(), upper.clone()).unwrap();
            let u = &seed[..corners.len()];
            let mut x = Vec::new();
            from_unit(&bounds, u, &mut x);
            prop_assert!(bounds.contains(&x));
            let back = to_unit(&bounds, &x);
            for ((a, b), (lo, hi)) in back.iter().zip(u).zip(lower.iter().zip(&upper)) {
                prop_assert!((0.0..=1.0).contains(a));
                // One rounding of lo + u (hi - lo), relative to the range.
                let ulp = f64::EPSILON * (lo.abs().max(hi.abs())) / (hi - lo);
                prop_assert!((a - b).abs() <= 4.0 * ulp + 4.0 * f64::EPSILON, "{a} vs {b}");
            }
            // Out-of-range unit values are the box's faces, never outside.
            let wild: Vec<f64> = u.iter().map(|v| 3.0 * v - 1.0).collect();
            from_unit(&bounds, &wild, &mut x);
            prop_assert!(bounds.contains(&x));
        }
    }
}
