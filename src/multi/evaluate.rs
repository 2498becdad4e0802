//! Where a multi-objective batch is evaluated: on the calling thread or on
//! rayon's pool, as [`Parallelism`] says. Nothing here draws a random
//! number, so the choice changes the speed and never the result.

use std::time::Instant;

use crate::parallel::{AUTO_PARALLEL_BATCH_TIME, Parallelism};

use super::problem::{MultiProblem, MultiResult};

/// Evaluates batches through a problem's batch method, keeping its
/// buffers between batches.
pub(super) struct Evaluator {
    use_threads: Option<bool>,
    objectives: Vec<f64>,
    results: Vec<MultiResult>,
}

impl Evaluator {
    pub(super) fn new(parallelism: Parallelism) -> Self {
        Evaluator {
            use_threads: parallelism.threads_chosen(),
            objectives: Vec::new(),
            results: Vec::new(),
        }
    }

    /// The objectives (row after row) and outcomes of the rows of `points`.
    pub(super) fn evaluate(
        &mut self,
        problem: &dyn MultiProblem,
        points: &[f64],
    ) -> (&[f64], &[MultiResult]) {
        let n = points.len() / problem.dimension().max(1);
        let m = problem.objective_count();
        self.objectives.clear();
        self.objectives.resize(n * m, f64::INFINITY);
        self.results.clear();
        self.results.resize(n, Ok(f64::INFINITY));
        let threads = match self.use_threads {
            Some(threads) => threads,
            None => {
                let start = Instant::now();
                rows(
                    problem,
                    points,
                    &mut self.objectives,
                    &mut self.results,
                    false,
                );
                self.use_threads = Some(start.elapsed() >= AUTO_PARALLEL_BATCH_TIME);
                return (&self.objectives, &self.results);
            }
        };
        rows(
            problem,
            points,
            &mut self.objectives,
            &mut self.results,
            threads,
        );
        (&self.objectives, &self.results)
    }
}

fn rows(
    problem: &dyn MultiProblem,
    points: &[f64],
    objectives: &mut [f64],
    results: &mut [MultiResult],
    parallel: bool,
) {
    #[cfg(feature = "parallel")]
    if parallel && results.len() > 1 && rayon::current_num_threads() > 1 {
        use rayon::prelude::*;
        let (dim, m) = (problem.dimension(), problem.objective_count());
        let per_slice = crate::parallel::slice_rows(results.len(), rayon::current_num_threads());
        points
            .par_chunks(per_slice * dim)
            .zip(objectives.par_chunks_mut(per_slice * m))
            .zip(results.par_chunks_mut(per_slice))
            .for_each(|((p, f), r)| problem.evaluate_batch(p, f, r));
        return;
    }
    let _ = parallel;
    problem.evaluate_batch(points, objectives, results);
}
