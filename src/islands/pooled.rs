//! The pooled local stage of an archipelago
//! ([`LocalPlacement::Pooled`](super::LocalPlacement::Pooled)): one stage
//! from the best points of every island, with what all of them left of
//! their budgets.

use crate::engine::Engine;
use crate::error::{Error, Result};
use crate::problem::{Evaluation, EvaluationResult, Problem};
use crate::ranking::{Ranking, admit, offer};
use crate::run::{LocalReport, StageInput, StageSink};

use super::archipelago::{Archipelago, Islands};

/// What a pooled local stage found.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct PooledLocal {
    pub(crate) best_point: Vec<f64>,
    pub(crate) best: Evaluation,
    pub(crate) report: LocalReport,
}

/// The pooled stage's sink: counts its evaluations and keeps its best.
pub(crate) struct PooledSink {
    ranking: Ranking,
    best_point: Vec<f64>,
    best: Evaluation,
    evaluations: u64,
}

impl StageSink for PooledSink {
    fn record(&mut self, x: &[f64], result: &EvaluationResult) {
        self.evaluations += 1;
        // The run's own rules: an invalid result is the worst, and a point
        // replaces the best only if strictly better.
        let e = admit(result, &mut 0);
        offer(self.ranking, (&mut self.best, &mut self.best_point), e, x);
    }

    fn count(&mut self, _result: &EvaluationResult) {
        self.evaluations += 1;
    }

    fn step(&mut self) -> crate::run::Control {
        crate::run::Control::Continue
    }
}

impl<E> Archipelago<E>
where
    E: Engine + Clone + Send + Sync,
    E::State: Send,
{
    /// The pooled stage ([`LocalPlacement::Pooled`]), from the records
    /// every rank has: the same on every rank.
    pub(crate) fn refine_pooled(
        &self,
        st: &Islands<E>,
        problem: &dyn Problem,
    ) -> Result<PooledLocal> {
        let Some(stage) = self.options.get_stage() else {
            return Err(Error::setting("stage", "none", "RunOptions::stage"));
        };
        let ranking = self.options.get_ranking();
        let spent: u64 = st.records.iter().map(|r| r.evaluations).sum();
        let limit = self
            .options
            .get_termination()
            .get_max_evaluations()
            .unwrap_or(0);
        let budget = limit
            .saturating_mul(self.islands() as u64)
            .saturating_sub(spent);
        let (best_point, best, _) = self.overall_best(st);
        let mut sink = PooledSink {
            ranking,
            best_point: best_point.to_vec(),
            best,
            evaluations: 0,
        };
        let input = StageInput {
            problem,
            ranking,
            parallelism: self.options.get_parallelism(),
            budget,
            best_point,
            best,
            memory: st.pool.view(),
            seed: crate::run::stage_seed(self.options.seed()),
        };
        let starts = stage.run(input, &mut sink)?;
        Ok(PooledLocal {
            report: LocalReport {
                starts,
                evaluations: sink.evaluations,
                engine_evaluations: spent,
                // Each island's own reason is in its summary.
                engine_stop: None,
            },
            best_point: sink.best_point,
            best: sink.best,
        })
    }
}
