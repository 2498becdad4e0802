//! DTLZ1 and DTLZ2 (Deb, Thiele, Laumanns and Zitzler, "Scalable test
//! problems for evolutionary multiobjective optimization", 2005), in any
//! number of objectives, with their Pareto fronts.

use std::f64::consts::PI;

use crate::error::{Error, Result};
use crate::fingerprint::Fingerprint;
use crate::multi::{MultiProblem, MultiResult, simplex_lattice};
use crate::problem::Bounds;

/// DTLZ1 or DTLZ2 with `m` objectives and the paper's `k` (5 for DTLZ1,
/// 10 for DTLZ2), so `m + k - 1` variables in `[0, 1]`; no constraint.
///
/// - DTLZ1: the front is the simplex `sum f = 1/2`, behind `11^k - 1`
///   local fronts (a Rastrigin-like `g`).
/// - DTLZ2: the front is the unit sphere's positive part, `sum f^2 = 1`.
///
/// On both the Pareto set has every variable after the first `m - 1` at
/// 1/2.
///
/// ```
/// use hpsoga::multi::MultiProblem;
/// use hpsoga::testfns::Dtlz;
///
/// let dtlz2 = Dtlz::new(2, 3)?;
/// assert_eq!(dtlz2.dimension(), 12);
/// let mut f = [0.0; 3];
/// dtlz2.evaluate(&[0.5; 12], &mut f)?;
/// assert!((f.iter().map(|v| v * v).sum::<f64>() - 1.0).abs() < 1e-15);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Dtlz {
    number: u8,
    objectives: usize,
    bounds: Bounds,
}

impl Dtlz {
    /// DTLZ`number` (1 or 2) with `objectives` objectives (at least 2).
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for another number or fewer than two
    /// objectives.
    pub fn new(number: u8, objectives: usize) -> Result<Self> {
        let k = match number {
            1 => 5,
            2 => 10,
            _ => return Err(Error::setting("DTLZ number", number, "1 or 2")),
        };
        if objectives < 2 {
            return Err(Error::setting(
                "objectives",
                objectives,
                "at least 2 objectives",
            ));
        }
        let bounds = Bounds::uniform(objectives + k - 1, 0.0, 1.0)?;
        Ok(Dtlz {
            number,
            objectives,
            bounds,
        })
    }

    /// Which one (1 or 2).
    pub fn number(&self) -> u8 {
        self.number
    }

    /// Its name ("DTLZ1", "DTLZ2").
    pub fn name(&self) -> String {
        format!("DTLZ{}", self.number)
    }

    /// Points of the Pareto front, row after row: the
    /// [`simplex_lattice`] of `partitions`, scaled to `sum f = 1/2`
    /// (DTLZ1) or projected onto the unit sphere (DTLZ2).
    pub fn pareto_front(&self, partitions: usize) -> Vec<f64> {
        let mut points = simplex_lattice(self.objectives, partitions);
        for row in points.chunks_exact_mut(self.objectives) {
            let scale = match self.number {
                1 => 0.5,
                _ => 1.0 / row.iter().map(|v| v * v).sum::<f64>().sqrt(),
            };
            row.iter_mut().for_each(|v| *v *= scale);
        }
        points
    }
}

impl MultiProblem for Dtlz {
    fn bounds(&self) -> &Bounds {
        &self.bounds
    }

    fn objective_count(&self) -> usize {
        self.objectives
    }

    fn evaluate(&self, x: &[f64], f: &mut [f64]) -> MultiResult {
        let m = self.objectives;
        let (position, distance) = x.split_at(m - 1);
        match self.number {
            1 => {
                let k = distance.len() as f64;
                let g = 100.0
                    * (k + distance
                        .iter()
                        .map(|v| (v - 0.5).powi(2) - (20.0 * PI * (v - 0.5)).cos())
                        .sum::<f64>());
                for (j, fj) in f.iter_mut().enumerate() {
                    // f_j: the product of the first m - 1 - j positions,
                    // times (1 - the next one) for every objective but the
                    // first.
                    let kept = m - 1 - j;
                    let mut v = 0.5 * (1.0 + g);
                    v *= position[..kept].iter().product::<f64>();
                    if j > 0 {
                        v *= 1.0 - position[kept];
                    }
                    *fj = v;
                }
            }
            _ => {
                let g: f64 = distance.iter().map(|v| (v - 0.5).powi(2)).sum();
                for (j, fj) in f.iter_mut().enumerate() {
                    let kept = m - 1 - j;
                    let mut v = 1.0 + g;
                    v *= position[..kept]
                        .iter()
                        .map(|p| (0.5 * PI * p).cos())
                        .product::<f64>();
                    if j > 0 {
                        v *= (0.5 * PI * position[kept]).sin();
                    }
                    *fj = v;
                }
            }
        }
        Ok(0.0)
    }

    fn fingerprint(&self) -> Option<Fingerprint> {
        Some(
            Fingerprint::new("dtlz")
                .with_text("number", &self.number.to_string())
                .with_text("objectives", &self.objectives.to_string()),
        )
    }
}
