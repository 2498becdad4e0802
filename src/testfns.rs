//! Standard test functions, each a [`Problem`] in any dimension with its
//! usual bounds and known optimum.
//!
//! | function | bounds | minimiser | minimum |
//! |---|---|---|---|
//! | [`Sphere`] | [-5.12, 5.12] | 0 | 0 |
//! | [`Rosenbrock`] | [-5, 10] | 1 | 0 |
//! | [`Rastrigin`] | [-5.12, 5.12] | 0 | 0 |
//! | [`Ackley`] | [-32.768, 32.768] | 0 | 0 |
//! | [`Griewank`] | [-600, 600] | 0 | 0 |
//! | [`Schwefel`] (2.26) | [-500, 500] | 420.9687... | 0 (to 1e-4 per coordinate) |
//! | [`Ellipsoid`] | [-100, 100] | 0 | 0 |
//! | [`Weierstrass`] | [-0.5, 0.5] | 0 | 0 |
//! | [`ModifiedSchwefel`] | [-500, 500] | 0 | 0 |
//!
//! [`Cec2006`] holds the constrained problems g01 to g13.
//!
//! [`Zdt`] and [`Dtlz`] are the usual multi-objective problems, each a
//! [`MultiProblem`](crate::multi::MultiProblem) with its Pareto front.
//!
//! [`ShiftedRotated`] moves any of them (but Schwefel's) off the origin
//! and off the axes, as the CEC benchmarks do, so that neither a pull to
//! the centre nor coordinate-wise moves find the optimum by construction.
//!
//! ```
//! use hpsoga::{Problem, testfns::{Benchmark, Rastrigin}};
//! let f = Rastrigin::new(3)?;
//! assert_eq!(f.evaluate(&f.minimizer())?.objective, f.minimum());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::f64::consts::PI;

use crate::error::{Error, Result};

mod cec2006;
mod dtlz;
mod shifted_rotated;
mod zdt;
use crate::problem::{Bounds, Evaluation, EvaluationResult, Problem};
pub use cec2006::Cec2006;
pub use dtlz::Dtlz;
pub use shifted_rotated::ShiftedRotated;
pub use zdt::Zdt;

/// A test function with a known optimum.
pub trait Benchmark: Problem {
    /// A short name ("sphere", "rastrigin", ...).
    fn name(&self) -> &'static str;
    /// A point where the minimum is attained.
    fn minimizer(&self) -> Vec<f64>;
    /// The minimum value.
    fn minimum(&self) -> f64;
    /// Whether the minimum is the least value on the whole space, not
    /// only inside the bounds: what a rotation, which moves part of the
    /// box outside the original one, needs ([`ShiftedRotated`]). Schwefel
    /// 2.26 falls without bound outside its box.
    fn minimum_is_global(&self) -> bool {
        true
    }
}

macro_rules! test_function {
    ($(#[$doc:meta])* $name:ident, $label:literal, $lo:expr, $hi:expr, $opt:expr, $min:expr, $global:expr, |$x:ident| $body:expr) => {
        $(#[$doc])*
        #[derive(Debug, Clone, PartialEq)]
        pub struct $name {
            bounds: Bounds,
        }

        impl $name {
            /// The function in `dimension` coordinates, with its standard
            /// bounds.
            ///
            /// # Errors
            /// [`Error::ZeroDimension`] for `dimension == 0`.
            pub fn new(dimension: usize) -> Result<Self> {
                if dimension == 0 {
                    return Err(Error::ZeroDimension);
                }
                Ok($name {
                    bounds: Bounds::uniform(dimension, $lo, $hi)?,
                })
            }

            /// The function value at `x` (any length, any point).
            pub fn value($x: &[f64]) -> f64 {
                $body
            }
        }

        impl Problem for $name {
            fn bounds(&self) -> &Bounds {
                &self.bounds
            }
            fn evaluate(&self, x: &[f64]) -> EvaluationResult {
                Ok(Evaluation::feasible(Self::value(x)))
            }
            fn fingerprint(&self) -> Option<crate::Fingerprint> {
                Some(crate::Fingerprint::new($label))
            }
        }

        impl Benchmark for $name {
            fn name(&self) -> &'static str {
                $label
            }
            fn minimizer(&self) -> Vec<f64> {
                vec![$opt; self.bounds.dimension()]
            }
            fn minimum(&self) -> f64 {
                $min
            }
            fn minimum_is_global(&self) -> bool {
                $global
            }
        }
    };
}

test_function!(
    /// Sphere, `sum x_i^2`: smooth, convex, separable.
    Sphere, "sphere", -5.12, 5.12, 0.0, 0.0, true,
    |x| x.iter().map(|v| v * v).sum()
);

test_function!(
    /// Rosenbrock, `sum 100 (x_{i+1} - x_i^2)^2 + (1 - x_i)^2`: a curved
    /// narrow valley.
    Rosenbrock, "rosenbrock", -5.0, 10.0, 1.0, 0.0, true,
    |x| x
        .windows(2)
        .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2))
        .sum()
);

test_function!(
    /// Rastrigin, `10 d + sum x_i^2 - 10 cos(2 pi x_i)`: a regular grid of
    /// local minima.
    Rastrigin, "rastrigin", -5.12, 5.12, 0.0, 0.0, true,
    |x| x
        .iter()
        .map(|v| v * v - 10.0 * (2.0 * PI * v).cos() + 10.0)
        .sum()
);

test_function!(
    /// Ackley, `-20 exp(-0.2 sqrt(mean x_i^2)) - exp(mean cos(2 pi x_i)) + 20 + e`:
    /// a nearly flat outer region around a deep funnel.
    Ackley, "ackley", -32.768, 32.768, 0.0, 0.0, true,
    |x| {
        let n = x.len() as f64;
        let sq = x.iter().map(|v| v * v).sum::<f64>() / n;
        let cs = x.iter().map(|v| (2.0 * PI * v).cos()).sum::<f64>() / n;
        // exp(1) - exp(cs) first, so that the optimum gives exactly 0.
        (-20.0 * (-0.2 * sq.sqrt()).exp() + 20.0) + (std::f64::consts::E - cs.exp())
    }
);

test_function!(
    /// Griewank, `1 + sum x_i^2 / 4000 - prod cos(x_i / sqrt(i))`: many
    /// shallow local minima on a wide parabola.
    Griewank, "griewank", -600.0, 600.0, 0.0, 0.0, true,
    |x| {
        let s = x.iter().map(|v| v * v).sum::<f64>() / 4000.0;
        let p = x
            .iter()
            .enumerate()
            .map(|(i, v)| (v / ((i + 1) as f64).sqrt()).cos())
            .product::<f64>();
        s + (1.0 - p)
    }
);

/// Value of `x sin(sqrt |x|)` at Schwefel's minimiser, per coordinate.
const SCHWEFEL_PEAK: f64 = 418.982_887_272_433_8;

test_function!(
    /// Schwefel 2.26, `418.9829 d - sum x_i sin(sqrt |x_i|)`: the best
    /// minimum lies far from the next best, near the bounds. Its minimum is
    /// 0 to within 1e-4 per coordinate (the minimiser is known to 7 digits).
    Schwefel, "schwefel", -500.0, 500.0, 420.968_746_359_982, 0.0, false,
    |x| x
        .iter()
        .map(|v| SCHWEFEL_PEAK - v * v.abs().sqrt().sin())
        .sum()
);

test_function!(
    /// High-conditioned elliptic, `sum 10^(6 (i-1)/(d-1)) x_i^2` (CEC 2005
    /// and 2014): a convex valley whose axes differ in length by a factor
    /// of 1000, condition number 10^6. Rotated, it needs a learned metric.
    Ellipsoid, "ellipsoid", -100.0, 100.0, 0.0, 0.0, true,
    |x| {
        let last = x.len().saturating_sub(1).max(1) as f64;
        x.iter()
            .enumerate()
            .map(|(i, v)| 1e6f64.powf(i as f64 / last) * v * v)
            .sum()
    }
);

/// Weierstrass's terms `a^k` and `b^k`, k = 0 to 20, with a = 0.5, b = 3.
fn weierstrass_terms() -> impl Iterator<Item = (f64, f64)> {
    (0..=20).map(|k| (0.5f64.powi(k), 3f64.powi(k)))
}

test_function!(
    /// Weierstrass (CEC 2005 and 2014), `sum_i sum_k a^k cos(2 pi b^k
    /// (x_i + 0.5)) - d sum_k a^k cos(pi b^k)` with a = 0.5, b = 3, k = 0
    /// to 20: continuous but nowhere smooth at fine scales.
    Weierstrass, "weierstrass", -0.5, 0.5, 0.0, 0.0, true,
    |x| {
        let offset: f64 = weierstrass_terms().map(|(a, b)| a * (PI * b).cos()).sum();
        let sum: f64 = x
            .iter()
            .map(|v| {
                weierstrass_terms()
                    .map(|(a, b)| a * (2.0 * PI * b * (v + 0.5)).cos())
                    .sum::<f64>()
            })
            .sum();
        sum - x.len() as f64 * offset
    }
);

/// The coordinate offset of the modified Schwefel function: Schwefel
/// 2.26's minimiser.
const SCHWEFEL_OFFSET: f64 = 420.968_746_227_503_6;

test_function!(
    /// Modified Schwefel (CEC 2014): Schwefel 2.26 moved so that its
    /// minimiser is the origin, `z_i = x_i + 420.9687...`, and continued
    /// outside `|z_i| <= 500` by reflection with a quadratic penalty, so
    /// that its minimum is the least value everywhere and a rotation
    /// keeps it. The best minimum still lies far from the next best.
    ModifiedSchwefel, "modified schwefel", -500.0, 500.0, 0.0, 0.0, true,
    |x| {
        let d = x.len() as f64;
        let g = |z: f64| {
            if z.abs() <= 500.0 {
                z * z.abs().sqrt().sin()
            } else if z > 500.0 {
                let r = 500.0 - z % 500.0;
                r * r.abs().sqrt().sin() - (z - 500.0).powi(2) / (10_000.0 * d)
            } else {
                let r = z.abs() % 500.0 - 500.0;
                r * r.abs().sqrt().sin() - (z + 500.0).powi(2) / (10_000.0 * d)
            }
        };
        x.iter().map(|v| SCHWEFEL_PEAK - g(v + SCHWEFEL_OFFSET)).sum()
    }
);
