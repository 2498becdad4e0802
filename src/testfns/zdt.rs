//! The two-objective ZDT problems (Zitzler, Deb and Thiele, "Comparison
//! of multiobjective evolutionary algorithms: empirical results",
//! Evolutionary Computation 8(2), 2000), with their Pareto fronts.

use std::f64::consts::PI;

use crate::error::{Error, Result};
use crate::fingerprint::Fingerprint;
use crate::multi::{MultiProblem, MultiResult};
use crate::problem::Bounds;

/// The parts of ZDT3's front: the ranges of the first objective where
/// `1 - sqrt(f1) - f1 sin(10 pi f1)` is not dominated (pymoo's values).
const ZDT3_PARTS: [(f64, f64); 5] = [
    (0.0, 0.083_001_534_9),
    (0.182_228_780_1, 0.257_762_363_4),
    (0.409_313_674_8, 0.453_882_104_1),
    (0.618_396_794_4, 0.652_511_703_8),
    (0.823_331_798_3, 0.851_832_865_4),
];

/// ZDT6's smallest first objective on its front: `1 - exp(-4 x) sin^6(6 pi x)`
/// at its minimum over `[0, 1]`.
const ZDT6_LEAST_F1: f64 = 0.280_775_319_1;

/// One of ZDT1, ZDT2, ZDT3, ZDT4 and ZDT6, in the dimension the paper
/// defines (30 variables for ZDT1-3, 10 for ZDT4 and ZDT6): two objectives,
/// no constraint, the Pareto set at `g = 1` (every variable but the first
/// 0).
///
/// | problem | front | what makes it hard |
/// |---|---|---|
/// | ZDT1 | `f2 = 1 - sqrt(f1)`, convex | 30 variables |
/// | ZDT2 | `f2 = 1 - f1^2`, concave | concave front |
/// | ZDT3 | `1 - sqrt(f1) - f1 sin(10 pi f1)`, five parts | disconnected front |
/// | ZDT4 | as ZDT1 | `21^9` local fronts (a Rastrigin `g`) |
/// | ZDT6 | `f2 = 1 - f1^2`, `f1 >= 0.2808` | points crowd at one end |
///
/// ```
/// use hpsoga::multi::MultiProblem;
/// use hpsoga::testfns::Zdt;
///
/// let zdt1 = Zdt::new(1)?;
/// assert_eq!((zdt1.dimension(), zdt1.objective_count()), (30, 2));
/// let mut x = vec![0.0; 30];
/// x[0] = 0.25;
/// let mut f = [0.0; 2];
/// zdt1.evaluate(&x, &mut f)?;
/// assert_eq!(f, [0.25, 0.5]);
/// assert!(Zdt::new(5).is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Zdt {
    number: u8,
    bounds: Bounds,
}

impl Zdt {
    /// ZDT`number`, for `number` in 1, 2, 3, 4 and 6.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for another number.
    pub fn new(number: u8) -> Result<Self> {
        let bounds = match number {
            1..=3 => Bounds::uniform(30, 0.0, 1.0)?,
            4 => {
                let mut lower = vec![-5.0; 10];
                let mut upper = vec![5.0; 10];
                lower[0] = 0.0;
                upper[0] = 1.0;
                Bounds::new(lower, upper)?
            }
            6 => Bounds::uniform(10, 0.0, 1.0)?,
            _ => {
                return Err(Error::setting(
                    "ZDT number",
                    number,
                    "1, 2, 3, 4 or 6 (ZDT5 is binary-coded)",
                ));
            }
        };
        Ok(Zdt { number, bounds })
    }

    /// All five, in order.
    pub fn all() -> Vec<Zdt> {
        [1, 2, 3, 4, 6]
            .into_iter()
            .filter_map(|n| Zdt::new(n).ok())
            .collect()
    }

    /// Which one (1, 2, 3, 4 or 6).
    pub fn number(&self) -> u8 {
        self.number
    }

    /// Its name ("ZDT1", ...).
    pub fn name(&self) -> String {
        format!("ZDT{}", self.number)
    }

    /// `n` points of the Pareto front (objective pairs, row after row),
    /// evenly spaced in the first objective over the front's parts.
    pub fn pareto_front(&self, n: usize) -> Vec<f64> {
        let parts: &[(f64, f64)] = match self.number {
            3 => &ZDT3_PARTS,
            6 => &[(ZDT6_LEAST_F1, 1.0)],
            _ => &[(0.0, 1.0)],
        };
        let total: f64 = parts.iter().map(|(a, b)| b - a).sum();
        let mut out = Vec::with_capacity(2 * n);
        for k in 0..n {
            let mut s = if n > 1 {
                total * k as f64 / (n - 1) as f64
            } else {
                0.0
            };
            let mut f1 = parts[parts.len() - 1].1;
            for &(a, b) in parts {
                if s <= b - a {
                    f1 = a + s;
                    break;
                }
                s -= b - a;
            }
            out.extend([f1, self.front_f2(f1)]);
        }
        out
    }

    /// The front's second objective at `f1` (where `g = 1`).
    fn front_f2(&self, f1: f64) -> f64 {
        match self.number {
            2 | 6 => 1.0 - f1 * f1,
            3 => 1.0 - f1.sqrt() - f1 * (10.0 * PI * f1).sin(),
            _ => 1.0 - f1.sqrt(),
        }
    }
}

impl MultiProblem for Zdt {
    fn bounds(&self) -> &Bounds {
        &self.bounds
    }

    fn objective_count(&self) -> usize {
        2
    }

    fn evaluate(&self, x: &[f64], objectives: &mut [f64]) -> MultiResult {
        let rest = &x[1..];
        let k = rest.len() as f64;
        let (f1, g) = match self.number {
            4 => (
                x[0],
                1.0 + 10.0 * k
                    + rest
                        .iter()
                        .map(|v| v * v - 10.0 * (4.0 * PI * v).cos())
                        .sum::<f64>(),
            ),
            6 => (
                1.0 - (-4.0 * x[0]).exp() * (6.0 * PI * x[0]).sin().powi(6),
                1.0 + 9.0 * (rest.iter().sum::<f64>() / k).powf(0.25),
            ),
            _ => (x[0], 1.0 + 9.0 * rest.iter().sum::<f64>() / k),
        };
        let r = f1 / g;
        let h = match self.number {
            2 | 6 => 1.0 - r * r,
            3 => 1.0 - r.sqrt() - r * (10.0 * PI * f1).sin(),
            _ => 1.0 - r.sqrt(),
        };
        objectives[0] = f1;
        objectives[1] = g * h;
        Ok(0.0)
    }

    fn fingerprint(&self) -> Option<Fingerprint> {
        Some(Fingerprint::new("zdt").with_text("number", &self.number.to_string()))
    }
}
