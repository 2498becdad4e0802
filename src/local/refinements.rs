//! What a stage of repeated refinements has found so far: the best point,
//! every start, the budget left; shared by the stages that run an inner
//! stage again and again ([`BasinHopping`](super::BasinHopping),
//! [`ReflectionDescent`](super::ReflectionDescent)).

use crate::error::{Error, Result};
use crate::problem::Evaluation;
use crate::ranking::Ranking;
use crate::run::{LocalStart, LocalStop, Stage, StageInput, StageSink};

/// A setting that is a share, in `(0, 1]`, or the error naming it.
pub(super) fn check_share(name: &'static str, share: f64) -> Result<()> {
    if share > 0.0 && share <= 1.0 {
        Ok(())
    } else {
        Err(Error::setting(name, share, "a share in (0, 1]"))
    }
}

/// `share` of `budget`, rounded down.
pub(super) fn share_of(budget: u64, share: f64) -> u64 {
    (budget as f64 * share) as u64
}

pub(super) struct Refinements {
    /// The best point found and its evaluation (the run's best to begin
    /// with).
    pub(super) best: (Vec<f64>, Evaluation),
    /// Every start, in the order run.
    pub(super) starts: Vec<LocalStart>,
    /// Evaluations left of the stage's budget.
    pub(super) left: u64,
    /// Whether a start ended at the observer's request.
    pub(super) stopped: bool,
    ranking: Ranking,
}

impl Refinements {
    /// Runs `inner` from the run's best on `share` of the stage's budget.
    pub(super) fn first(
        inner: &dyn Stage,
        input: StageInput<'_>,
        share: f64,
        sink: &mut dyn StageSink,
    ) -> Result<Self> {
        let mut r = Refinements {
            best: (input.best_point.to_vec(), input.best),
            starts: Vec::new(),
            left: input.budget,
            stopped: false,
            ranking: input.ranking,
        };
        let budget = share_of(input.budget, share).min(r.left);
        let first = inner.run(StageInput { budget, ..input }, sink)?;
        r.take(first);
        Ok(r)
    }

    /// Takes in the starts of one refinement: their evaluations off the
    /// budget, the best kept; whether one was strictly better than the
    /// best before.
    pub(super) fn take(&mut self, starts: Vec<LocalStart>) -> bool {
        let mut improved = false;
        for start in starts {
            self.left = self.left.saturating_sub(start.evaluations);
            self.stopped |= start.stop == LocalStop::ObserverStop;
            if self.ranking.is_better(&start.to, &self.best.1) {
                self.best = (start.point.clone(), start.to);
                improved = true;
            }
            self.starts.push(start);
        }
        improved
    }
}
