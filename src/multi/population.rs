//! Points with their objective vectors and violations: a multi-objective
//! population, an archive, a front.

use super::dominance::{constrained_dominates, nondominated_ranks};
use crate::error::{Error, Result};

/// Points of one dimension, each with its objective vector and its total
/// constraint violation, row after row: a multi-objective engine's
/// population, the archive of a run, a front.
///
/// A point that failed, or whose values were not finite, carries
/// infinite objectives and an infinite violation.
///
/// ```
/// use hpsoga::multi::Scored;
///
/// let mut s = Scored::new(1, 2);
/// s.push(&[0.5], &[1.0, 2.0], 0.0);
/// s.push(&[0.7], &[2.0, 3.0], 0.0);
/// s.push(&[0.9], &[3.0, 1.0], 0.0);
/// assert_eq!(s.len(), 3);
/// assert_eq!(s.objectives_of(2), &[3.0, 1.0]);
/// // The second point is dominated by the first.
/// assert_eq!(s.nondominated().points(), &[0.5, 0.9]);
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Scored {
    dimension: usize,
    objective_count: usize,
    points: Vec<f64>,
    // A failed point's objectives and violation are infinite: JSON has no
    // such number, so they are written as "inf".
    #[cfg_attr(feature = "serde", serde(with = "crate::float_serde::vec"))]
    objectives: Vec<f64>,
    #[cfg_attr(feature = "serde", serde(with = "crate::float_serde::vec"))]
    violations: Vec<f64>,
}

impl Scored {
    /// Empty, for points of `dimension` coordinates and `objective_count`
    /// objectives.
    pub fn new(dimension: usize, objective_count: usize) -> Self {
        Scored {
            dimension,
            objective_count,
            ..Scored::default()
        }
    }

    /// From rows already laid out: `points` (`dimension` a row),
    /// `objectives` (`objective_count` a row) and one violation a row.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] naming the points or the objectives when
    /// their length is not the violations' count of rows.
    ///
    /// ```
    /// use hpsoga::multi::Scored;
    /// let s = Scored::from_parts(1, 2, vec![0.1, 0.2], vec![1.0, 2.0, 2.0, 1.0], vec![0.0, 0.0])?;
    /// assert_eq!(s.nondominated().len(), 2);
    /// assert!(Scored::from_parts(1, 2, vec![0.1], vec![1.0, 2.0], vec![0.0, 0.0]).is_err());
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    pub fn from_parts(
        dimension: usize,
        objective_count: usize,
        points: Vec<f64>,
        objectives: Vec<f64>,
        violations: Vec<f64>,
    ) -> Result<Self> {
        let n = violations.len();
        for (what, len, width) in [
            ("points", points.len(), dimension),
            ("objectives", objectives.len(), objective_count),
        ] {
            if Some(len) != n.checked_mul(width) {
                return Err(Error::LengthMismatch {
                    what,
                    actual: len,
                    expected: n.saturating_mul(width),
                });
            }
        }
        Ok(Scored {
            dimension,
            objective_count,
            points,
            objectives,
            violations,
        })
    }

    /// Appends one row.
    pub fn push(&mut self, point: &[f64], objectives: &[f64], violation: f64) {
        debug_assert_eq!(point.len(), self.dimension);
        debug_assert_eq!(objectives.len(), self.objective_count);
        self.points.extend_from_slice(point);
        self.objectives.extend_from_slice(objectives);
        self.violations.push(violation);
    }

    /// These rows followed by `other`'s (migrants joining a population).
    pub(crate) fn joined(&self, other: &Scored) -> Scored {
        let mut merged = self.clone();
        merged.push_rows(other.points(), other.objectives(), other.violations());
        merged
    }

    /// Appends rows laid out as in [`from_parts`](Self::from_parts): one
    /// violation a row, `points` and `objectives` of the same rows.
    pub(crate) fn push_rows(&mut self, points: &[f64], objectives: &[f64], violations: &[f64]) {
        let (d, m) = (self.dimension, self.objective_count);
        for (i, &v) in violations.iter().enumerate() {
            self.push(
                &points[i * d..(i + 1) * d],
                &objectives[i * m..(i + 1) * m],
                v,
            );
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.violations.len()
    }

    /// Whether there is no row.
    pub fn is_empty(&self) -> bool {
        self.violations.is_empty()
    }

    /// Coordinates a point.
    pub fn dimension(&self) -> usize {
        self.dimension
    }

    /// Objectives a point.
    pub fn objective_count(&self) -> usize {
        self.objective_count
    }

    /// Every point, row after row.
    pub fn points(&self) -> &[f64] {
        &self.points
    }

    /// Every objective vector, row after row.
    pub fn objectives(&self) -> &[f64] {
        &self.objectives
    }

    /// Every row's total violation.
    pub fn violations(&self) -> &[f64] {
        &self.violations
    }

    /// Point `i`.
    pub fn point(&self, i: usize) -> &[f64] {
        &self.points[i * self.dimension..(i + 1) * self.dimension]
    }

    /// The objectives of row `i`.
    pub fn objectives_of(&self, i: usize) -> &[f64] {
        &self.objectives[i * self.objective_count..(i + 1) * self.objective_count]
    }

    /// The rows no other row dominates under constrained domination
    /// ([`constrained_dominates`]): the feasible
    /// non-dominated rows when any row is feasible, else the rows of least
    /// violation. In their order here.
    pub fn nondominated(&self) -> Scored {
        let mut ranks = vec![0; self.len()];
        nondominated_ranks(
            &self.objectives,
            self.objective_count,
            &self.violations,
            &mut ranks,
        );
        self.select(|i| ranks[i] == 0)
    }

    /// The feasible rows, in their order.
    pub fn feasible(&self) -> Scored {
        self.select(|i| self.violations[i] == 0.0)
    }

    fn select(&self, keep: impl Fn(usize) -> bool) -> Scored {
        let mut out = Scored::new(self.dimension, self.objective_count);
        for i in (0..self.len()).filter(|&i| keep(i)) {
            out.push(self.point(i), self.objectives_of(i), self.violations[i]);
        }
        out
    }

    /// Offers a row to a set kept non-dominated: refused when a row
    /// dominates it or has the same objectives and violation, else added,
    /// and the rows it dominates removed. Returns whether it was added.
    pub(crate) fn offer(&mut self, point: &[f64], objectives: &[f64], violation: f64) -> bool {
        let m = self.objective_count;
        let candidate = (objectives, violation);
        for i in 0..self.len() {
            let member = (self.objectives_of(i), self.violations[i]);
            if constrained_dominates(member, candidate)
                || (member.0 == objectives && member.1 == violation)
            {
                return false;
            }
        }
        let mut keep = 0;
        for i in 0..self.len() {
            let dominated =
                constrained_dominates(candidate, (self.objectives_of(i), self.violations[i]));
            if !dominated {
                if keep != i {
                    let d = self.dimension;
                    self.points.copy_within(i * d..(i + 1) * d, keep * d);
                    self.objectives.copy_within(i * m..(i + 1) * m, keep * m);
                    self.violations[keep] = self.violations[i];
                }
                keep += 1;
            }
        }
        self.points.truncate(keep * self.dimension);
        self.objectives.truncate(keep * m);
        self.violations.truncate(keep);
        self.push(point, objectives, violation);
        true
    }

    /// Whether every array has the lengths of the row count, every point
    /// lies in `bounds`, and no value is NaN.
    #[cfg_attr(not(feature = "serde"), allow(dead_code))]
    pub(crate) fn fits(&self, bounds: &crate::Bounds, objective_count: usize) -> bool {
        let n = self.len();
        self.dimension == bounds.dimension()
            && self.objective_count == objective_count
            && Some(self.points.len()) == n.checked_mul(self.dimension)
            && Some(self.objectives.len()) == n.checked_mul(objective_count)
            && crate::Population::rows_within(bounds, &self.points)
            && !self.objectives.iter().any(|v| v.is_nan())
            && self.violations.iter().all(|v| *v >= 0.0)
    }
}
