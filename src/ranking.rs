//! How two evaluations compare: one rule shared by every engine.

use std::cmp::Ordering;

use crate::problem::{Evaluation, EvaluationResult};

mod epsilon;
pub use epsilon::EpsilonSchedule;

/// The rule that decides which of two [`Evaluation`]s is better.
///
/// Every engine honours it everywhere it compares: personal and global
/// bests, selection, elitism and the reported best.
///
/// Invalid evaluations (a NaN or infinite objective, a NaN, infinite or
/// negative violation) rank below every valid one and tie with each other,
/// under every rule.
///
/// ```
/// use hpsoga::{Evaluation, Ranking};
/// use std::cmp::Ordering;
///
/// let feasible = Evaluation::feasible(10.0);
/// let infeasible = Evaluation::new(1.0, 0.5);
/// // The penalised sum prefers the lower sum, 1.5 < 10 ...
/// assert_eq!(Ranking::Penalty.compare(&infeasible, &feasible), Ordering::Less);
/// // ... Deb's rules prefer any feasible point.
/// assert_eq!(Ranking::Feasibility.compare(&feasible, &infeasible), Ordering::Less);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Ranking {
    /// Compare `objective + violation` (the paper's eq. 22, where the
    /// problem has already weighted its violations). The paper's rule:
    /// with weights too small, an infeasible point can win on objective.
    Penalty,
    /// Deb's feasibility rules (Deb 2000): a feasible point beats an
    /// infeasible one; two feasible points compare by objective; two
    /// infeasible ones by violation. The default: it needs no weights, and
    /// it never trades a constraint for objective.
    #[default]
    Feasibility,
    /// The epsilon-constrained comparison (Takahama and Sakai 2006):
    /// violations up to a level count as feasible, and the level falls
    /// to 0 over the run as its [`EpsilonSchedule`] says. What the run
    /// reports is judged at level 0.
    Epsilon(EpsilonSchedule),
}

impl std::str::FromStr for Ranking {
    type Err = crate::Error;
    /// `penalty`, `feasibility` or `epsilon` (with the default
    /// [`EpsilonSchedule`]).
    ///
    /// ```
    /// use hpsoga::Ranking;
    /// assert_eq!("penalty".parse::<Ranking>()?, Ranking::Penalty);
    /// assert!("deb".parse::<Ranking>().is_err());
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    fn from_str(s: &str) -> crate::Result<Self> {
        match s {
            "penalty" => Ok(Ranking::Penalty),
            "feasibility" => Ok(Ranking::Feasibility),
            "epsilon" => Ok(Ranking::Epsilon(EpsilonSchedule::new())),
            _ => Err(crate::Error::setting(
                "ranking",
                s,
                "penalty, feasibility or epsilon",
            )),
        }
    }
}

impl Ranking {
    /// Total order on evaluations: `Less` means `a` is better than `b`.
    ///
    /// Inlined where engines compare, in their hot loops; the epsilon
    /// comparison stays out of line so that the two common rules stay small.
    #[inline]
    pub fn compare(&self, a: &Evaluation, b: &Evaluation) -> Ordering {
        match (a.is_valid(), b.is_valid()) {
            (false, false) => return Ordering::Equal,
            (true, false) => return Ordering::Less,
            (false, true) => return Ordering::Greater,
            (true, true) => {}
        }
        match self {
            Ranking::Penalty => a.penalized().total_cmp(&b.penalized()),
            Ranking::Feasibility => match (a.is_feasible(), b.is_feasible()) {
                (true, true) => a.objective.total_cmp(&b.objective),
                (true, false) => Ordering::Less,
                (false, true) => Ordering::Greater,
                (false, false) => a.violation.total_cmp(&b.violation),
            },
            Ranking::Epsilon(schedule) => schedule.compare(a, b),
        }
    }

    /// Checks the ranking's settings (an [`EpsilonSchedule`]'s).
    ///
    /// # Errors
    /// [`Error::InvalidSetting`](crate::Error::InvalidSetting) naming the
    /// first bad one.
    pub fn validate(&self) -> crate::Result<()> {
        match self {
            Ranking::Epsilon(schedule) => schedule.validate(),
            _ => Ok(()),
        }
    }

    /// This ranking as an engine sees it at `progress`, from the level the
    /// initial population set (`start`): an epsilon ranking's level moves
    /// with the run; the other rankings stay as they are.
    pub(crate) fn at_progress(self, start: f64, progress: Option<f64>) -> Ranking {
        match self {
            Ranking::Epsilon(schedule) => {
                let level = schedule.level_at(start, progress.unwrap_or(0.0));
                Ranking::Epsilon(schedule.at_level(level))
            }
            other => other,
        }
    }

    /// Whether `e` counts as feasible under this ranking: a violation of
    /// 0, or within an epsilon ranking's level.
    fn admits(&self, e: &Evaluation) -> bool {
        match self {
            Ranking::Epsilon(schedule) => schedule.excess(e) == 0.0,
            _ => e.is_feasible(),
        }
    }

    /// Whether `a` is strictly better than `b`.
    #[inline]
    pub fn is_better(&self, a: &Evaluation, b: &Evaluation) -> bool {
        self.compare(a, b) == Ordering::Less
    }

    /// Maps each evaluation to one number that orders the population as
    /// [`compare`](Ranking::compare) does (lower is better), for operators
    /// that need a scalar, such as roulette-wheel selection.
    ///
    /// Under [`Penalty`](Ranking::Penalty) it is the penalised sum. Under
    /// [`Feasibility`](Ranking::Feasibility) it is Deb's (2000) fitness: the
    /// objective for a feasible point, and for an infeasible one the worst
    /// feasible objective of the population plus its violation, shifted so
    /// that every infeasible point ranks below every feasible one. Under
    /// [`Epsilon`](Ranking::Epsilon) the same, with every violation within
    /// the level counted as feasible. Invalid evaluations map to `+inf`.
    ///
    /// ```
    /// use hpsoga::{Evaluation, Ranking};
    /// let pop = [Evaluation::feasible(2.0), Evaluation::new(0.0, 1.0), Evaluation::feasible(5.0)];
    /// let mut out = [0.0; 3];
    /// Ranking::Feasibility.scalarize(&pop, &mut out);
    /// assert!(out[0] < out[2] && out[2] < out[1]);
    /// ```
    pub fn scalarize(&self, evaluations: &[Evaluation], out: &mut [f64]) {
        match self {
            Ranking::Penalty => {
                for (e, s) in evaluations.iter().zip(out.iter_mut()) {
                    *s = if e.is_valid() {
                        e.penalized()
                    } else {
                        f64::INFINITY
                    };
                }
            }
            Ranking::Feasibility | Ranking::Epsilon(_) => {
                let worst_feasible = evaluations
                    .iter()
                    .filter(|e| e.is_valid() && self.admits(e))
                    .map(|e| e.objective)
                    .fold(f64::NEG_INFINITY, f64::max);
                // With no feasible point, infeasible ones rank by violation alone.
                let base = if worst_feasible.is_finite() {
                    worst_feasible
                } else {
                    0.0
                };
                for (e, s) in evaluations.iter().zip(out.iter_mut()) {
                    *s = if !e.is_valid() {
                        f64::INFINITY
                    } else if self.admits(e) {
                        e.objective
                    } else {
                        // The smallest violation still lands strictly above
                        // `base`, so the order is kept even when it is tiny.
                        let v = base + e.violation;
                        if v > base { v } else { base.next_up() }
                    };
                }
            }
        }
    }
}

/// The evaluation a result counts as: itself when it is valid, else the
/// worst, counted in `invalid`.
pub(crate) fn admit(result: &EvaluationResult, invalid: &mut u64) -> Evaluation {
    match result {
        Ok(e) if e.is_valid() => *e,
        _ => {
            *invalid += 1;
            Evaluation::WORST
        }
    }
}

/// The rows of `evaluations`, best first under `ranking`; a stable sort,
/// so the lower row comes first among equals.
pub(crate) fn ranked_rows(ranking: Ranking, evaluations: &[Evaluation]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..evaluations.len()).collect();
    order.sort_by(|&a, &b| ranking.compare(&evaluations[a], &evaluations[b]));
    order
}

/// Makes `(e, x)` the best if there is none yet or it is better under the
/// ranking; whether it did.
pub(crate) fn offer(
    ranking: Ranking,
    (best, best_point): (&mut Evaluation, &mut Vec<f64>),
    e: Evaluation,
    x: &[f64],
) -> bool {
    let better = best_point.is_empty() || ranking.is_better(&e, best);
    if better {
        *best = e;
        best_point.clear();
        best_point.extend_from_slice(x);
    }
    better
}
