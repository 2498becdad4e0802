//! [`LocalSearch`] as a [`Stage`]: its starts chosen from the run's best
//! and the engine's memory, then handed to the solver.

use crate::error::{Error, Result};
use crate::problem::Problem;
use crate::run::{LocalStart, Stage, StageInput, StageSink};

use super::solve::{Job, run_stage};
use super::{LocalSearch, LocalSolver, starts};

impl Stage for LocalSearch {
    fn name(&self) -> &str {
        match self.solver {
            LocalSolver::Slsqp => "SLSQP",
            LocalSolver::Cobyla { .. } => "COBYLA",
            LocalSolver::Ipopt => "IPOPT",
        }
    }

    fn budget_share(&self) -> f64 {
        self.budget_share
    }

    fn validate(&self) -> Result<()> {
        LocalSearch::validate(self)
    }

    /// Refuses a problem whose solver workspace would pass
    /// [`LocalSearch::MAX_SOLVER_BYTES`], or whose
    /// [`constraint_scales`](Problem::constraint_scales) are not one
    /// positive, finite scale per constraint row.
    fn check_problem(&self, problem: &dyn Problem) -> Result<()> {
        super::memory::check(self, problem)?;
        check_scales(problem)
    }

    /// Starts from the input's best point and from up to
    /// [`starts`](LocalSearch::starts)` - 1` other good points of the
    /// engine's memory, each at least
    /// [`min_separation`](LocalSearch::min_separation) from the others.
    fn run(&self, input: StageInput<'_>, sink: &mut dyn StageSink) -> Result<Vec<LocalStart>> {
        // Again here: a stage run by hand has met no run's check.
        self.check_problem(input.problem)?;
        let starts = starts::choose(
            input.problem.bounds(),
            input.ranking,
            (input.best_point, input.best),
            input.memory,
            self.get_starts(),
            self.min_separation,
        );
        let job = Job {
            problem: input.problem,
            settings: self,
            ranking: input.ranking,
            parallelism: input.parallelism,
            budget: input.budget,
            starts,
        };
        Ok(run_stage(job, sink))
    }
}

/// The problem's constraint scales, if it gives them, are one positive,
/// finite number per row: the stage divides each row by its scale.
fn check_scales(problem: &dyn Problem) -> Result<()> {
    let Some(scales) = problem.constraint_scales() else {
        return Ok(());
    };
    let rows = problem.constraint_counts().total();
    if scales.len() != rows {
        return Err(Error::LengthMismatch {
            what: "constraint scales",
            actual: scales.len(),
            expected: rows,
        });
    }
    if let Some((i, s)) = scales
        .iter()
        .enumerate()
        .find(|(_, s)| !(s.is_finite() && **s > 0.0))
    {
        return Err(Error::setting(
            "constraint scale",
            format!("row {i}: {s}"),
            "a positive, finite scale per constraint row",
        ));
    }
    Ok(())
}
