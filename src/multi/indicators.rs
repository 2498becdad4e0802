//! How good a front is: the hypervolume it dominates (exact, for two and
//! three objectives), and its distance to a reference front (IGD, IGD+).

use crate::error::{Error, Result};

/// The hypervolume indicator: the measure of the objective space a front
/// dominates and a reference point bounds (Zitzler and Thiele 1998).
/// Larger is better.
///
/// Exact for two objectives (one sweep over the points sorted by the
/// first, O(N log N)) and three (a sweep along the third objective that
/// keeps the two-objective staircase of the points below it, O(N^2), the
/// dimension-sweep idea of Fonseca, Paquete and López-Ibáñez 2006 without
/// their balanced tree).
///
/// ```
/// use hpsoga::multi::Hypervolume;
/// let hv = Hypervolume::new(vec![2.0, 2.0])?;
/// // Two boxes of 1 x 2 and 2 x 1 overlapping in a unit square.
/// assert_eq!(hv.compute(&[0.0, 1.0, 1.0, 0.0])?, 3.0);
/// // A point the reference point does not bound is refused ...
/// assert!(hv.compute(&[3.0, 0.0]).is_err());
/// // ... or left out, as pymoo does.
/// assert_eq!(hv.compute_bounded(&[3.0, 0.0, 1.0, 1.0]), 1.0);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Hypervolume {
    reference: Vec<f64>,
}

impl Hypervolume {
    /// The hypervolume bounded by `reference`, one value an objective.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for a reference point of other than two or
    /// three objectives, or with a value that is not finite.
    pub fn new(reference: Vec<f64>) -> Result<Self> {
        if !(2..=3).contains(&reference.len()) {
            return Err(Error::setting(
                "reference point",
                format!("{} objectives", reference.len()),
                "2 or 3 objectives (the exact hypervolume of this crate)",
            ));
        }
        if let Some(v) = reference.iter().find(|v| !v.is_finite()) {
            return Err(Error::setting("reference point", v, "finite values"));
        }
        Ok(Hypervolume { reference })
    }

    /// The reference point.
    pub fn reference(&self) -> &[f64] {
        &self.reference
    }

    /// The hypervolume of `front` (rows of the reference's length, any
    /// order, dominated rows allowed), which the reference point must
    /// bound: every value at most the reference's, as pygmo requires.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] for a front that is not whole rows,
    /// [`Error::NonFiniteInput`] for a value that is not finite, and
    /// [`Error::InvalidSetting`] naming the first row the reference point
    /// does not bound.
    pub fn compute(&self, front: &[f64]) -> Result<f64> {
        let m = self.reference.len();
        if !front.len().is_multiple_of(m) {
            return Err(Error::LengthMismatch {
                what: "front values (whole rows of the reference point's length)",
                actual: front.len(),
                expected: front.len() / m * m,
            });
        }
        if let Some(index) = front.iter().position(|v| !v.is_finite()) {
            return Err(Error::NonFiniteInput {
                what: "front",
                index,
                value: front[index],
            });
        }
        for (row, point) in front.chunks_exact(m).enumerate() {
            if point.iter().zip(&self.reference).any(|(v, r)| v > r) {
                return Err(Error::InvalidSetting {
                    name: "reference point",
                    value: format!(
                        "{:?}, which does not bound row {row} ({point:?})",
                        self.reference
                    ),
                    expected: "a reference point at least as large as every row in every objective",
                });
            }
        }
        Ok(self.volume(front))
    }

    /// The hypervolume of the rows of `front` that the reference point
    /// bounds, leaving out the others (pymoo's convention); rows with a
    /// value that is not finite are left out too, and so is a last row
    /// cut short. [`compute`](Self::compute) refuses all three.
    pub fn compute_bounded(&self, front: &[f64]) -> f64 {
        let m = self.reference.len();
        let inside: Vec<f64> = front
            .chunks_exact(m)
            .filter(|p| {
                p.iter()
                    .zip(&self.reference)
                    .all(|(v, r)| v.is_finite() && v <= r)
            })
            .flatten()
            .copied()
            .collect();
        self.volume(&inside)
    }

    fn volume(&self, front: &[f64]) -> f64 {
        match self.reference.len() {
            2 => area(
                front.chunks_exact(2).map(|p| (p[0], p[1])).collect(),
                (self.reference[0], self.reference[1]),
            ),
            _ => volume3(front, &self.reference),
        }
    }
}

/// The area two-objective points dominate below `reference`.
fn area(mut points: Vec<(f64, f64)>, reference: (f64, f64)) -> f64 {
    points.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut floor = reference.1;
    let mut total = 0.0;
    for (f1, f2) in points {
        if f2 < floor {
            total += (reference.0 - f1) * (floor - f2);
            floor = f2;
        }
    }
    total
}

/// Three objectives: the points sorted by the third, each slab between
/// two successive third values has the area of the staircase of the
/// points below it.
fn volume3(front: &[f64], reference: &[f64]) -> f64 {
    let mut points: Vec<[f64; 3]> = front.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect();
    points.sort_by(|a, b| a[2].total_cmp(&b[2]));
    // The staircase: non-dominated (f1, f2) pairs, f1 ascending, f2
    // descending.
    let mut stair: Vec<(f64, f64)> = Vec::new();
    let mut total = 0.0;
    for (i, p) in points.iter().enumerate() {
        let (f1, f2) = (p[0], p[1]);
        let at = stair.partition_point(|s| s.0 < f1 || (s.0 == f1 && s.1 < f2));
        let dominated = at > 0 && stair[at - 1].1 <= f2
            || stair.get(at).is_some_and(|s| s.0 == f1 && s.1 <= f2);
        if !dominated {
            // Remove what the new pair dominates: the run after it with
            // f2 no smaller.
            let end = at + stair[at..].iter().take_while(|s| s.1 >= f2).count();
            stair.splice(at..end, [(f1, f2)]);
        }
        let next = points.get(i + 1).map_or(reference[2], |q| q[2]);
        if next > p[2] {
            total += stair_area(&stair, (reference[0], reference[1])) * (next - p[2]);
        }
    }
    total
}

fn stair_area(stair: &[(f64, f64)], reference: (f64, f64)) -> f64 {
    let mut floor = reference.1;
    let mut total = 0.0;
    for &(f1, f2) in stair {
        total += (reference.0 - f1) * (floor - f2);
        floor = f2;
    }
    total
}

/// Checks a front against a reference front: whole rows of the same
/// width, finite values, neither empty.
fn check_pair(front: &[f64], reference: &[f64], m: usize) -> Result<()> {
    if m == 0 {
        return Err(Error::setting("objectives", 0, "at least 1 objective"));
    }
    for (what, values) in [("front", front), ("reference front", reference)] {
        if values.is_empty() || !values.len().is_multiple_of(m) {
            return Err(Error::LengthMismatch {
                what,
                actual: values.len(),
                expected: (values.len() / m).max(1) * m,
            });
        }
        if let Some(index) = values.iter().position(|v| !v.is_finite()) {
            return Err(Error::NonFiniteInput {
                what,
                index,
                value: values[index],
            });
        }
    }
    Ok(())
}

/// The inverted generational distance: the mean, over the points of a
/// reference front, of the Euclidean distance to the nearest point of
/// `front` (`m` objectives a row). Lower is better; 0 when `front`
/// contains every reference point.
///
/// # Errors
/// [`Error::LengthMismatch`] for an empty front or one that is not whole
/// rows, [`Error::NonFiniteInput`] for a value that is not finite, and
/// [`Error::InvalidSetting`] for `m == 0`.
///
/// ```
/// use hpsoga::multi::igd;
/// let reference = [0.0, 1.0, 1.0, 0.0];
/// assert_eq!(igd(&[0.0, 1.0], &reference, 2)?, 2f64.sqrt() / 2.0);
/// # Ok::<(), hpsoga::Error>(())
/// ```
pub fn igd(front: &[f64], reference: &[f64], m: usize) -> Result<f64> {
    check_pair(front, reference, m)?;
    Ok(mean_nearest(front, reference, m, |a, z| a - z))
}

/// IGD+ (Ishibuchi, Masuda, Tanigaki and Nojima 2015): as [`igd`], but a
/// point of `front` is only as far from a reference point as it is worse
/// than it, objective by objective, which makes the indicator weakly
/// Pareto-compliant (a front that dominates another never scores worse).
///
/// # Errors
/// As [`igd`].
///
/// ```
/// use hpsoga::multi::igd_plus;
/// // A point better than the reference front is at distance 0 from it.
/// assert_eq!(igd_plus(&[0.0, 0.0], &[0.0, 1.0, 1.0, 0.0], 2)?, 0.0);
/// # Ok::<(), hpsoga::Error>(())
/// ```
pub fn igd_plus(front: &[f64], reference: &[f64], m: usize) -> Result<f64> {
    check_pair(front, reference, m)?;
    Ok(mean_nearest(front, reference, m, |a, z| (a - z).max(0.0)))
}

fn mean_nearest(front: &[f64], reference: &[f64], m: usize, gap: impl Fn(f64, f64) -> f64) -> f64 {
    let total: f64 = reference
        .chunks_exact(m)
        .map(|z| {
            front
                .chunks_exact(m)
                .map(|a| {
                    a.iter()
                        .zip(z)
                        .map(|(&a, &z)| gap(a, z).powi(2))
                        .sum::<f64>()
                })
                .fold(f64::INFINITY, f64::min)
                .sqrt()
        })
        .sum();
    total / (reference.len() / m) as f64
}
