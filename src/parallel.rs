//! Where a batch of candidates is evaluated: on the calling thread or on
//! rayon's pool. Nothing here draws a random number, so the choice changes
//! the speed of a run and never its result.

use std::time::{Duration, Instant};

use crate::problem::{EvaluationResult, Problem};

/// Under [`Parallelism::Auto`], batches that take less than this on one
/// thread stay on one thread: waking rayon's workers and joining them costs
/// tens of microseconds a batch on this kind of machine.
pub(crate) const AUTO_PARALLEL_BATCH_TIME: Duration = Duration::from_micros(500);

/// Where a population is evaluated. Results are identical under every
/// choice: only the speed differs.
///
/// Without the `parallel` feature every choice evaluates on the calling
/// thread.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Parallelism {
    /// On the calling thread.
    Serial,
    /// Spread over rayon's thread pool, in a few slices per thread.
    Parallel,
    /// Time the initial population on the calling thread, and go parallel
    /// for the rest of the run only if one batch took 0.5 ms or more. The
    /// default with the `parallel` feature: a cheap objective (a test
    /// function, tens of nanoseconds) would run several times slower
    /// spread over threads, an expensive one (a simulation) scales.
    Auto,
}

impl Parallelism {
    /// Whether to evaluate on threads, when the choice is made already;
    /// `None` for [`Parallelism::Auto`], which times the first batch.
    pub(crate) fn threads_chosen(self) -> Option<bool> {
        match self {
            Parallelism::Serial => Some(false),
            Parallelism::Parallel => Some(true),
            Parallelism::Auto => None,
        }
    }

    /// Whether whole jobs of a stage (a local start, a hop) may run side
    /// by side: anything but [`Parallelism::Serial`], in a build with the
    /// `parallel` feature.
    pub(crate) fn spreads_jobs(self) -> bool {
        cfg!(feature = "parallel") && self != Parallelism::Serial
    }
}

/// `f` of each job, in the jobs' order, on rayon's threads when `threads`
/// (and the build has the `parallel` feature), otherwise one after
/// another: the same results either way for a deterministic `f`.
pub(crate) fn map_in_order<T: Sync, R: Send>(
    threads: bool,
    jobs: &[T],
    f: impl Fn(&T) -> R + Sync + Send,
) -> Vec<R> {
    #[cfg(feature = "parallel")]
    if threads {
        use rayon::prelude::*;
        return jobs.par_iter().map(f).collect();
    }
    // (Without the feature there is nothing for `threads` to choose.)
    let _ = threads;
    jobs.iter().map(f).collect()
}

impl Default for Parallelism {
    fn default() -> Self {
        if cfg!(feature = "parallel") {
            Parallelism::Auto
        } else {
            Parallelism::Serial
        }
    }
}

/// Evaluates batches through a problem's batch method, keeping its result
/// buffer between batches.
pub(crate) struct Evaluator {
    use_threads: Option<bool>,
    results: Vec<EvaluationResult>,
}

impl Evaluator {
    pub(crate) fn new(parallelism: Parallelism) -> Self {
        Evaluator {
            use_threads: parallelism.threads_chosen(),
            results: Vec::new(),
        }
    }

    /// The results of the rows of `points`, in their order.
    pub(crate) fn evaluate(
        &mut self,
        problem: &dyn Problem,
        points: &[f64],
    ) -> &[EvaluationResult] {
        let n = points.len() / problem.dimension().max(1);
        self.results.clear();
        self.results.resize(n, Ok(crate::Evaluation::WORST));
        match self.use_threads {
            Some(threads) => evaluate_rows(problem, points, &mut self.results, threads),
            None => {
                // Auto: time the first batch on this thread, then spread
                // later batches over threads only if one batch costs well
                // above what spreading it does.
                let start = Instant::now();
                evaluate_rows(problem, points, &mut self.results, false);
                self.use_threads = Some(start.elapsed() >= AUTO_PARALLEL_BATCH_TIME);
            }
        }
        &self.results
    }
}

/// Rows per slice of a batch spread over `threads`: a few slices per
/// thread balance uneven evaluation times without paying rayon's overhead
/// once per point, and a multiple of eight rows keeps a problem that
/// evaluates eight points at a time in SIMD lanes (the formation problem)
/// from padding every slice.
#[cfg(feature = "parallel")]
pub(crate) fn slice_rows(rows: usize, threads: usize) -> usize {
    rows.div_ceil(4 * threads).max(1).next_multiple_of(8)
}

/// Evaluates rows through the problem's batch evaluation, split into
/// slices over rayon's pool when `parallel` is set and the feature is on.
/// The split changes nothing but speed: each row gets what `evaluate`
/// gives it.
fn evaluate_rows(
    problem: &dyn Problem,
    points: &[f64],
    results: &mut [EvaluationResult],
    parallel: bool,
) {
    #[cfg(feature = "parallel")]
    if parallel && results.len() > 1 && rayon::current_num_threads() > 1 {
        use rayon::prelude::*;
        let dim = problem.dimension();
        let per_slice = slice_rows(results.len(), rayon::current_num_threads());
        points
            .par_chunks(per_slice * dim)
            .zip(results.par_chunks_mut(per_slice))
            .for_each(|(p, r)| problem.evaluate_batch(p, r));
        return;
    }
    let _ = parallel;
    problem.evaluate_batch(points, results);
}

/// Evaluates each row of `points` with its constraint vector (`counts`
/// entries, inequalities first), through
/// [`Problem::evaluate_batch_with_constraints`], or through
/// [`Problem::evaluate_neighbours_with_constraints`] when the rows are
/// neighbours of `near`, on rayon's pool when `parallel` is set and the
/// feature is on. Results come back in row order and do not depend on the
/// threads.
pub(crate) fn evaluate_rows_with_constraints(
    problem: &dyn Problem,
    points: &[f64],
    near: Option<&[f64]>,
    counts: crate::ConstraintCounts,
    parallel: bool,
) -> Vec<(EvaluationResult, Vec<f64>)> {
    let dim = problem.dimension().max(1);
    let width = counts.total();
    let rows = points.len() / dim;
    let mut results = vec![Ok(crate::Evaluation::WORST); rows];
    let mut constraints = vec![0.0; rows * width];
    let slice = |p: &[f64], c: &mut [f64], r: &mut [EvaluationResult]| match near {
        Some(base) => problem.evaluate_neighbours_with_constraints(base, p, c, r),
        None => problem.evaluate_batch_with_constraints(p, c, r),
    };
    #[cfg(feature = "parallel")]
    if parallel && rows > 1 && rayon::current_num_threads() > 1 {
        use rayon::prelude::*;
        let threads = rayon::current_num_threads();
        // Neighbours share the work of flying their base once a slice: one
        // slice a thread.
        let per_slice = match near {
            Some(_) => rows.div_ceil(threads).next_multiple_of(8),
            None => slice_rows(rows, threads),
        };
        if width == 0 {
            // No constraint rows to slice: zipping an empty buffer's
            // chunks would end the iteration before the first point.
            points
                .par_chunks(per_slice * dim)
                .zip(results.par_chunks_mut(per_slice))
                .for_each(|(p, r)| slice(p, &mut [], r));
        } else {
            points
                .par_chunks(per_slice * dim)
                .zip(constraints.par_chunks_mut(per_slice * width))
                .zip(results.par_chunks_mut(per_slice))
                .for_each(|((p, c), r)| slice(p, c, r));
        }
    } else {
        slice(points, &mut constraints, &mut results);
    }
    #[cfg(not(feature = "parallel"))]
    {
        let _ = parallel;
        slice(points, &mut constraints, &mut results);
    }
    results
        .into_iter()
        .enumerate()
        .map(|(i, r)| (r, constraints[i * width..(i + 1) * width].to_vec()))
        .collect()
}
