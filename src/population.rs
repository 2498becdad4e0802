//! Populations as values: what a run starts from, what an observer looks
//! at, what a finished run leaves.

use crate::error::{Error, Result};
use crate::problem::{Bounds, Evaluation};

/// Most numbers a population's points may hold, population x dimension
/// (2^27, 1 GiB of `f64`): an engine keeps a few arrays of that size, so a
/// population beyond it would exhaust a machine's memory rather than run.
pub const MAX_POPULATION_VALUES: usize = 1 << 27;

/// A set of points of one dimension, stored row after row, with their
/// evaluations when they have been evaluated.
///
/// A run can start from one ([`RunOptions::initial_population`](crate::RunOptions::initial_population)):
/// a warm start from an earlier run's [`Report::population`](crate::Report::population),
/// or points of the user's own. An unevaluated population has no
/// evaluations; an evaluated one has exactly one per point.
///
/// ```
/// use hpsoga::Population;
///
/// let p = Population::from_points(2, vec![0.0, 1.0, 2.0, 3.0])?;
/// assert_eq!(p.len(), 2);
/// assert_eq!(p.point(1), &[2.0, 3.0]);
/// assert!(!p.is_evaluated());
/// assert!(Population::from_points(2, vec![0.0, 1.0, 2.0]).is_err());
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Population {
    dimension: usize,
    points: Vec<f64>,
    evaluations: Vec<Evaluation>,
}

impl Population {
    /// Unevaluated points, `points.len() / dimension` rows of `dimension`.
    ///
    /// # Errors
    /// [`Error::ZeroDimension`] for `dimension == 0`,
    /// [`Error::LengthMismatch`] when `points.len()` is not a multiple of
    /// it, [`Error::NonFiniteInput`] for a NaN or infinite coordinate.
    pub fn from_points(dimension: usize, points: Vec<f64>) -> Result<Self> {
        if dimension == 0 {
            return Err(Error::ZeroDimension);
        }
        if !points.len().is_multiple_of(dimension) {
            return Err(Error::LengthMismatch {
                what: "population points",
                actual: points.len(),
                expected: points.len().div_ceil(dimension) * dimension,
            });
        }
        if let Some((index, &value)) = points.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::NonFiniteInput {
                what: "population points",
                index,
                value,
            });
        }
        Ok(Population {
            dimension,
            points,
            evaluations: Vec::new(),
        })
    }

    /// Points with one evaluation each.
    ///
    /// # Errors
    /// As [`from_points`](Self::from_points), and
    /// [`Error::LengthMismatch`] when there is not one evaluation per point.
    pub fn with_evaluations(
        dimension: usize,
        points: Vec<f64>,
        evaluations: Vec<Evaluation>,
    ) -> Result<Self> {
        let mut p = Self::from_points(dimension, points)?;
        if evaluations.len() != p.len() {
            return Err(Error::LengthMismatch {
                what: "population evaluations",
                actual: evaluations.len(),
                expected: p.len(),
            });
        }
        p.evaluations = evaluations;
        Ok(p)
    }

    /// The number of coordinates of each point.
    pub fn dimension(&self) -> usize {
        self.dimension
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.view().len()
    }

    /// Whether there is no point.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Whether every point has its evaluation.
    pub fn is_evaluated(&self) -> bool {
        !self.is_empty() && self.evaluations.len() == self.len()
    }

    /// All points, row after row.
    pub fn points(&self) -> &[f64] {
        &self.points
    }

    /// Point `i`. Panics if `i >= len()`, like slice indexing.
    pub fn point(&self, i: usize) -> &[f64] {
        self.view().point(i)
    }

    /// The evaluations, one per point (empty when unevaluated).
    pub fn evaluations(&self) -> &[Evaluation] {
        &self.evaluations
    }

    /// Iterates over the points.
    pub fn iter(&self) -> impl Iterator<Item = &[f64]> + '_ {
        self.points.chunks_exact(self.dimension.max(1))
    }

    /// A borrowed view of it.
    pub fn view(&self) -> PopulationView<'_> {
        PopulationView::new(self.dimension, &self.points, &self.evaluations)
    }

    /// Checks that every point lies inside `bounds` (and has its dimension).
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] for another dimension,
    /// [`Error::OutOfBounds`] naming the first coordinate outside.
    pub fn check_within(&self, bounds: &Bounds) -> Result<()> {
        if self.dimension != bounds.dimension() {
            return Err(Error::LengthMismatch {
                what: "population point",
                actual: self.dimension,
                expected: bounds.dimension(),
            });
        }
        bounds.check_rows("population points", &self.points)
    }

    /// Whether every row of `points` (rows of the bounds' dimension, a
    /// whole number of them) lies inside `bounds`.
    pub(crate) fn rows_within(bounds: &Bounds, points: &[f64]) -> bool {
        let dim = bounds.dimension();
        points.len().is_multiple_of(dim) && points.chunks_exact(dim).all(|x| bounds.contains(x))
    }

    pub(crate) fn from_parts(
        dimension: usize,
        points: Vec<f64>,
        evaluations: Vec<Evaluation>,
    ) -> Self {
        Population {
            dimension,
            points,
            evaluations,
        }
    }
}

/// A borrowed population: what an engine shows an observer.
///
/// ```
/// use hpsoga::{Evaluation, PopulationView};
/// let points = [0.0, 1.0, 2.0, 3.0];
/// let evals = [Evaluation::feasible(1.0), Evaluation::feasible(13.0)];
/// let view = PopulationView::new(2, &points, &evals);
/// assert_eq!(view.len(), 2);
/// assert_eq!(view.point(1), &[2.0, 3.0]);
/// assert_eq!(view.to_population().evaluations(), &evals);
/// ```
#[derive(Debug, Clone, Copy)]
pub struct PopulationView<'a> {
    dimension: usize,
    points: &'a [f64],
    evaluations: &'a [Evaluation],
}

impl<'a> PopulationView<'a> {
    /// A view of `points` (rows of `dimension`) and their evaluations
    /// (one per row, or none).
    pub fn new(dimension: usize, points: &'a [f64], evaluations: &'a [Evaluation]) -> Self {
        PopulationView {
            dimension,
            points,
            evaluations,
        }
    }

    /// The number of coordinates of each point.
    pub fn dimension(&self) -> usize {
        self.dimension
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.points.len().checked_div(self.dimension).unwrap_or(0)
    }

    /// Whether there is no point.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// All points, row after row.
    pub fn points(&self) -> &'a [f64] {
        self.points
    }

    /// Point `i`. Panics if `i >= len()`, like slice indexing.
    pub fn point(&self, i: usize) -> &'a [f64] {
        &self.points[i * self.dimension..(i + 1) * self.dimension]
    }

    /// The evaluations, one per point (empty when unevaluated).
    pub fn evaluations(&self) -> &'a [Evaluation] {
        self.evaluations
    }

    /// An owned copy.
    pub fn to_population(&self) -> Population {
        Population::from_parts(
            self.dimension,
            self.points.to_vec(),
            self.evaluations.to_vec(),
        )
    }
}
