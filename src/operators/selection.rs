//! Selection: roulette weights and picks as functions, the
//! [`SelectionOperator`] trait a genetic step calls, and [`Selection`],
//! the crate's two as values of it.

use std::any::Any;
use std::fmt;

use rand::RngExt;

use crate::engine::SearchRng;
use crate::error::{Error, Result};
use crate::problem::Evaluation;
use crate::ranking::Ranking;
use crate::slot::{Recorded, Slot};

/// How roulette-wheel selection turns objective values (lower is better)
/// into weights (higher is likelier).
///
/// Every transform gives weight zero to a non-finite value, so a NaN or
/// infinite individual is never picked while a finite one exists, and each
/// is defined for zero and negative values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum FitnessTransform {
    /// The paper's reciprocal: weight `1 / J` when every finite `J` is
    /// positive. To stay defined otherwise, values are shifted so that the
    /// best one, `J_best`, maps to `|J_best|` (or 1 when it is zero):
    /// `w = 1 / (J - J_best + s)` with `s = |J_best|` (1 if `J_best == 0`).
    /// For a population of positive values this is exactly `1 / J`.
    #[default]
    Reciprocal,
    /// Linear windowing `w = J_worst - J` over the finite values: the worst
    /// is never picked; a population of equal values is picked uniformly.
    WorstMinus,
    /// Linear ranking: the best of `m` finite values gets weight `m`, the
    /// next `m - 1`, ..., the worst 1. Insensitive to the scale of `J`.
    Rank,
}

/// Writes the roulette weight of each value into `weights`.
///
/// ```
/// use hpsoga::operators::{FitnessTransform, roulette_weights};
/// let mut w = [0.0; 4];
/// roulette_weights(&[1.0, 2.0, f64::NAN, 4.0], FitnessTransform::Reciprocal, &mut w);
/// assert_eq!(w, [1.0, 0.5, 0.0, 0.25]);
/// roulette_weights(&[-1.0, 0.0, 3.0, f64::INFINITY], FitnessTransform::WorstMinus, &mut w);
/// assert_eq!(w, [4.0, 3.0, 0.0, 0.0]);
/// ```
pub fn roulette_weights(values: &[f64], transform: FitnessTransform, weights: &mut [f64]) {
    let finite = || values.iter().copied().filter(|v| v.is_finite());
    let best = finite().fold(f64::INFINITY, f64::min);
    let worst = finite().fold(f64::NEG_INFINITY, f64::max);
    match transform {
        FitnessTransform::Reciprocal => {
            let scale = if best == 0.0 { 1.0 } else { best.abs() };
            for (&v, w) in values.iter().zip(weights.iter_mut()) {
                *w = if v.is_finite() {
                    // For best > 0 the shift cancels and this is 1 / v.
                    let shifted = if best > 0.0 { v } else { v - best + scale };
                    let r = 1.0 / shifted;
                    if r.is_finite() { r } else { 0.0 }
                } else {
                    0.0
                };
            }
        }
        FitnessTransform::WorstMinus => {
            let flat = worst <= best;
            for (&v, w) in values.iter().zip(weights.iter_mut()) {
                *w = match (v.is_finite(), flat) {
                    (false, _) => 0.0,
                    (true, true) => 1.0,
                    (true, false) => {
                        let d = worst - v;
                        if d.is_finite() { d } else { 0.0 }
                    }
                };
            }
        }
        FitnessTransform::Rank => {
            // Weight = number of finite values that are >= v (ties share the
            // higher weight). Quadratic, but populations are small next to
            // the cost of evaluating them.
            for (&v, w) in values.iter().zip(weights.iter_mut()) {
                *w = if v.is_finite() {
                    finite().filter(|&u| u >= v).count() as f64
                } else {
                    0.0
                };
            }
        }
    }
}

/// Picks an index with probability proportional to `weights` (each `>= 0`),
/// given a uniform draw `u` in `[0, 1)`. An index of zero weight is never
/// returned, unless every weight is zero, when the pick is uniform.
///
/// ```
/// use hpsoga::operators::roulette_pick;
/// let w = [0.0, 1.0, 0.0, 3.0];
/// assert_eq!(roulette_pick(&w, 0.0), 1);
/// assert_eq!(roulette_pick(&w, 0.2), 1);
/// assert_eq!(roulette_pick(&w, 0.3), 3);
/// assert_eq!(roulette_pick(&w, 0.999), 3);
/// ```
pub fn roulette_pick(weights: &[f64], u: f64) -> usize {
    let total: f64 = weights.iter().sum();
    if !(total > 0.0 && total.is_finite()) {
        return ((u * weights.len() as f64) as usize).min(weights.len().saturating_sub(1));
    }
    let target = u * total;
    let mut acc = 0.0;
    let mut last_positive = 0;
    for (i, &w) in weights.iter().enumerate() {
        if w > 0.0 {
            acc += w;
            last_positive = i;
            if acc > target {
                return i;
            }
        }
    }
    // Rounding left `target` at or above the running sum: the last index
    // that has weight is the right answer.
    last_positive
}

/// How parents are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Selection {
    /// Roulette wheel (the paper's Section V, step 5.1) with the given
    /// transform from objective values to weights.
    Roulette(FitnessTransform),
    /// Tournament: the best of `size` individuals drawn uniformly with
    /// replacement. Independent of the scale of the objective.
    Tournament {
        /// Number of contestants, 1 to [`Selection::MAX_TOURNAMENT`].
        size: usize,
    },
}

impl Default for Selection {
    /// A binary tournament: robust to the scale and sign of the objective.
    fn default() -> Self {
        Selection::Tournament { size: 2 }
    }
}

impl Selection {
    /// The paper's roulette wheel with the reciprocal fitness.
    pub fn paper() -> Self {
        Selection::Roulette(FitnessTransform::Reciprocal)
    }

    /// The largest tournament: every pick draws `size` contestants, so a
    /// size beyond this would only slow a run (at 1024 draws with
    /// replacement a pick is all but the population's best for any
    /// population up to a few hundred) and a huge one would never end.
    pub const MAX_TOURNAMENT: usize = 1024;
}

/// The individuals a selection picks from: their evaluations and how they
/// compare.
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub struct SelectionPool<'a> {
    /// One evaluation per individual that may be picked (never empty).
    pub evaluations: &'a [Evaluation],
    /// How two evaluations compare, the run's.
    pub ranking: Ranking,
}

/// A selection: how a genetic step picks parents from its pool.
///
/// [`Selection`] is the crate's two; a selection of one's own is a type
/// implementing this trait, set with
/// [`GeneticStep::selection`](crate::GeneticStep::selection). Once per
/// pool (a generation, or with [`Mating::Neighbours`](crate::Mating) each
/// pair of children's neighbourhood) [`prepare`](Self::prepare) may write
/// weights or any other work into a buffer the step keeps (so that nothing
/// is allocated once it has grown); then each [`pick`](Self::pick) reads
/// it. An index past the pool is taken as its last. It draws only from
/// `rng`, the run's stream.
///
/// ```
/// use hpsoga::operators::{SelectionOperator, SelectionPool};
/// use hpsoga::{Ga, GeneticStep, Optimizer, SearchRng, Termination, testfns::Sphere};
/// use rand::RngExt;
///
/// /// The better of two individuals drawn without replacement.
/// #[derive(Debug)]
/// struct Duel;
///
/// impl SelectionOperator for Duel {
///     fn pick(&self, pool: SelectionPool<'_>, _: &[f64], rng: &mut SearchRng) -> usize {
///         let n = pool.evaluations.len();
///         let a = rng.random_range(0..n);
///         let b = (a + rng.random_range(1..n.max(2))) % n;
///         let e = pool.evaluations;
///         if pool.ranking.is_better(&e[b], &e[a]) { b } else { a }
///     }
/// }
///
/// let ga = Ga::new().genetic(GeneticStep::deb().selection(Duel));
/// let report = ga.minimize(&Sphere::new(4)?, &Termination::new().max_evaluations(5_000), 3)?;
/// assert!(report.best.objective < 1e-2);
/// # Ok::<(), hpsoga::Error>(())
/// ```
pub trait SelectionOperator: Any + fmt::Debug + Send + Sync {
    /// Once per pool, before its picks: writes what they need into
    /// `scratch`. Nothing by default.
    fn prepare(&self, pool: SelectionPool<'_>, scratch: &mut Vec<f64>) {
        let _ = (pool, scratch);
    }

    /// Picks one index into `pool.evaluations`, given what
    /// [`prepare`](Self::prepare) wrote.
    fn pick(&self, pool: SelectionPool<'_>, scratch: &[f64], rng: &mut SearchRng) -> usize;

    /// Checks the operator's settings; called before a run's first
    /// evaluation.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] naming the first bad value.
    fn validate(&self) -> Result<()> {
        Ok(())
    }

    /// What identifies the operator's settings (in a checkpoint, in a
    /// comparison of two steps); the `Debug` form by default.
    fn description(&self) -> String {
        format!("{self:?}")
    }
}

impl SelectionOperator for Selection {
    /// A roulette wheel writes the ranking's scalar values into the first
    /// half of `scratch` and their weights into the second.
    fn prepare(&self, pool: SelectionPool<'_>, scratch: &mut Vec<f64>) {
        if let Selection::Roulette(transform) = *self {
            let n = pool.evaluations.len();
            scratch.resize(2 * n, 0.0);
            let (scalars, weights) = scratch.split_at_mut(n);
            pool.ranking.scalarize(pool.evaluations, scalars);
            roulette_weights(scalars, transform, weights);
        }
    }

    fn pick(&self, pool: SelectionPool<'_>, scratch: &[f64], rng: &mut SearchRng) -> usize {
        let n = pool.evaluations.len();
        match *self {
            Selection::Roulette(_) => {
                roulette_pick(&scratch[n.min(scratch.len())..], rng.random::<f64>())
            }
            Selection::Tournament { size } => {
                let e = pool.evaluations;
                let mut winner = rng.random_range(0..n);
                for _ in 1..size {
                    let c = rng.random_range(0..n);
                    if pool.ranking.is_better(&e[c], &e[winner]) {
                        winner = c;
                    }
                }
                winner
            }
        }
    }

    /// # Errors
    /// [`Error::InvalidSetting`] for a tournament of no contestant or of
    /// more than [`Selection::MAX_TOURNAMENT`].
    fn validate(&self) -> Result<()> {
        match *self {
            Selection::Tournament { size: 0 } => Err(Error::setting(
                "tournament size",
                0,
                "at least 1 contestant",
            )),
            Selection::Tournament { size } if size > Selection::MAX_TOURNAMENT => {
                Err(Error::setting(
                    "tournament size",
                    size,
                    "at most Selection::MAX_TOURNAMENT (1024) contestants",
                ))
            }
            _ => Ok(()),
        }
    }
}

crate::slot::family!(
    SelectionFamily,
    dyn SelectionOperator,
    Selection,
    "selection"
);

/// The selection a genetic step holds.
pub(crate) type SelectionBox = Slot<SelectionFamily>;

/// A selection read back from a file picks the first individual if it is
/// ever run (it is not: it refuses to validate).
impl SelectionOperator for Recorded {
    fn pick(&self, _: SelectionPool<'_>, _: &[f64], _: &mut SearchRng) -> usize {
        0
    }
    fn validate(&self) -> Result<()> {
        Err(self.refusal())
    }
    fn description(&self) -> String {
        self.description.clone()
    }
}
