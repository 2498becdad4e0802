//! Every engine of a [`Preset`] on many seeds, and what one run cannot
//! show: success rates, spreads, and whether one engine beats another.

use crate::error::{Error, Result};
use crate::formation::{Assessment, FormationProblem, Vehicle};
use crate::optimizer::Optimizer;
use crate::parallel::{Parallelism, map_in_order};
use crate::problem::Problem;
use crate::run::NoObserver;
use crate::stats::{MannWhitney, mann_whitney_u, median};

use super::preset::{Algorithm, Preset};

/// Most seeds a study may run per algorithm.
pub const MAX_SEEDS: u64 = 100_000;

/// One engine's run on one seed.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SeedRun {
    /// The engine.
    pub algorithm: Algorithm,
    /// The seed.
    pub seed: u64,
    /// Its best decision.
    pub decision: Vec<f64>,
    /// What that decision achieves.
    pub assessment: Assessment,
    /// Evaluations spent.
    pub evaluations: u64,
    /// Its wall time, s.
    pub wall_s: f64,
}

/// One engine over every seed of a study.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SeedSummary {
    /// The engine.
    pub algorithm: Algorithm,
    /// Seeds run.
    pub runs: usize,
    /// Runs that ended with a solution.
    pub solutions: usize,
    /// Median terminal time T of the solutions, s (`None` without one).
    pub median_terminal_time_s: Option<f64>,
    /// Shortest T of a solution, s.
    pub min_terminal_time_s: Option<f64>,
    /// Longest T of a solution, s.
    pub max_terminal_time_s: Option<f64>,
    /// Median RMS slot error of every run, m.
    pub median_rms_slot_error_m: f64,
    /// Median final penalised objective (objective + weighted violation)
    /// of every run.
    pub median_final_objective: f64,
    /// Median wall time, s.
    pub median_wall_s: f64,
}

/// A two-sided Mann-Whitney U test of two engines' final penalised
/// objectives.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Comparison {
    /// The first engine.
    pub a: Algorithm,
    /// The second.
    pub b: Algorithm,
    /// The test.
    pub test: MannWhitney,
    /// Pairs (one run of each) in which `a` ends lower.
    pub pairs_favouring_a: f64,
    /// Pairs in all.
    pub pairs: usize,
}

/// The comparison as a sentence.
impl std::fmt::Display for Comparison {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Mann-Whitney U, {} against {} on the final objective: U = {}, z = {:.3}, two-sided p = {:.3e} ({} of {} pairs favour {})",
            self.a,
            self.b,
            self.test.u,
            self.test.z,
            self.test.p_value,
            self.pairs_favouring_a,
            self.pairs,
            self.a
        )
    }
}

/// What [`SeedStudy::run`] gives: every run, a summary per engine, and
/// HPSOGA against PSO when both ran.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SeedStudy {
    /// The first seed; the others follow it.
    pub first_seed: u64,
    /// Seeds per engine.
    pub seeds: u64,
    /// Every run, engine by engine, seed by seed.
    pub runs: Vec<SeedRun>,
    /// One summary per engine, in the order asked for.
    pub summaries: Vec<SeedSummary>,
    /// HPSOGA against PSO, the paper's comparison, when both ran and the
    /// test could be made.
    pub hpsoga_vs_pso: Option<Comparison>,
}

impl SeedStudy {
    /// `Ok` when `seeds` seeds from `first_seed` make a study: at least
    /// one, at most [`MAX_SEEDS`], the last at most `u64::MAX`. What
    /// [`run`](Self::run) checks first, for a caller to check before it
    /// prepares anything.
    ///
    /// ```
    /// use hpsoga::study::SeedStudy;
    /// assert!(SeedStudy::check_seeds(2013, 20).is_ok());
    /// assert!(SeedStudy::check_seeds(u64::MAX, 2).is_err());
    /// assert!(SeedStudy::check_seeds(1, 0).is_err());
    /// ```
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] naming the count or the first seed.
    pub fn check_seeds(first_seed: u64, seeds: u64) -> Result<()> {
        if !(1..=MAX_SEEDS).contains(&seeds) {
            return Err(Error::setting(
                "seeds",
                seeds,
                "from 1 to MAX_SEEDS (100000)",
            ));
        }
        if first_seed.checked_add(seeds - 1).is_none() {
            return Err(Error::setting(
                "first seed",
                first_seed,
                "a first seed whose last (first + seeds - 1) is at most u64::MAX",
            ));
        }
        Ok(())
    }

    /// Runs each engine of `algorithms` (duplicates run once) under
    /// `preset` on seeds `first_seed`, `first_seed + 1`, ... (`seeds` of
    /// them). Runs go in parallel with the `parallel` feature, each serial
    /// inside, so every result is the one its seed gives alone, on any
    /// number of threads. `progress` sees each run as it ends (in no fixed
    /// order).
    ///
    /// ```
    /// use hpsoga::formation::Scenario;
    /// use hpsoga::study::{Algorithm, Preset, SeedStudy};
    ///
    /// let mut preset = Preset::tuned();
    /// preset.population = 8;
    /// preset.iterations = 2;
    /// let problem = preset.problem(Scenario::duan2013())?;
    /// let study = SeedStudy::run(&problem, &preset, &[Algorithm::Hpsoga, Algorithm::Pso], 1, 3, |_| {})?;
    /// assert_eq!(study.runs.len(), 6);
    /// assert_eq!(study.summaries[0].runs, 3);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for no algorithm, no seed, more than
    /// [`MAX_SEEDS`], or seeds that would pass `u64::MAX`; the preset's
    /// errors ([`Preset::budget`]); an engine's error, before its first
    /// evaluation.
    pub fn run<V: Vehicle<S, C>, const S: usize, const C: usize>(
        problem: &FormationProblem<V, S, C>,
        preset: &Preset,
        algorithms: &[Algorithm],
        first_seed: u64,
        seeds: u64,
        progress: impl Fn(&SeedRun) + Sync,
    ) -> Result<Self> {
        let mut chosen: Vec<Algorithm> = Vec::new();
        for &a in algorithms {
            if !chosen.contains(&a) {
                chosen.push(a);
            }
        }
        if chosen.is_empty() {
            return Err(Error::setting("algorithms", "[]", "at least one algorithm"));
        }
        Self::check_seeds(first_seed, seeds)?;
        preset.budget()?;
        let jobs: Vec<(Algorithm, u64)> = chosen
            .iter()
            .flat_map(|&a| (0..seeds).map(move |i| (a, first_seed + i)))
            .collect();
        let one = |&(algorithm, seed): &(Algorithm, u64)| -> Result<SeedRun> {
            let options = preset
                .options_for(problem, seed)?
                .parallelism(Parallelism::Serial);
            let report = preset
                .engine(algorithm, problem.dimension())
                .minimize_with(problem, &options, &mut NoObserver)?;
            let run = SeedRun {
                algorithm,
                seed,
                assessment: problem.assess(&report.best_point)?,
                decision: report.best_point,
                evaluations: report.evaluations,
                wall_s: report.elapsed.as_secs_f64(),
            };
            progress(&run);
            Ok(run)
        };
        let runs = map_in_order(true, &jobs, one)
            .into_iter()
            .collect::<Result<Vec<_>>>()?;

        let of = |a: Algorithm| runs.iter().filter(move |r| r.algorithm == a);
        let summaries = chosen.iter().map(|&a| summarise(a, of(a))).collect();
        let objectives = |a: Algorithm| -> Vec<f64> {
            of(a).map(|r| r.assessment.evaluation.penalized()).collect()
        };
        let hpsoga_vs_pso = (chosen.contains(&Algorithm::Hpsoga)
            && chosen.contains(&Algorithm::Pso))
        .then(|| {
            let (xa, xb) = (objectives(Algorithm::Hpsoga), objectives(Algorithm::Pso));
            mann_whitney_u(&xa, &xb).ok().map(|test| {
                let pairs = xa.len() * xb.len();
                Comparison {
                    a: Algorithm::Hpsoga,
                    b: Algorithm::Pso,
                    test,
                    // U counts the pairs in which a is larger.
                    pairs_favouring_a: pairs as f64 - test.u,
                    pairs,
                }
            })
        })
        .flatten();
        Ok(SeedStudy {
            first_seed,
            seeds,
            runs,
            summaries,
            hpsoga_vs_pso,
        })
    }

    /// The summaries as a Markdown table: solutions, the median, shortest
    /// and longest T of the solutions, the median RMS slot error, final
    /// objective and wall time.
    pub fn table(&self) -> String {
        let t = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.2}"));
        let mut s = String::from(
            "| algorithm | solutions | median T (s) | min T (s) | max T (s) | median RMS error (m) | median final objective | median wall (s) |\n|---|---|---|---|---|---|---|---|\n",
        );
        for m in &self.summaries {
            s += &format!(
                "| {} | {}/{} | {} | {} | {} | {:.1} | {:.4e} | {:.1} |\n",
                m.algorithm,
                m.solutions,
                m.runs,
                t(m.median_terminal_time_s),
                t(m.min_terminal_time_s),
                t(m.max_terminal_time_s),
                m.median_rms_slot_error_m,
                m.median_final_objective,
                m.median_wall_s
            );
        }
        s
    }

    /// The final penalised objectives (objective + weighted violation) of
    /// one engine, seed by seed.
    pub fn objectives(&self, algorithm: Algorithm) -> Vec<f64> {
        self.runs_of(algorithm)
            .map(|r| r.assessment.evaluation.penalized())
            .collect()
    }

    /// The runs of one engine, seed by seed.
    pub fn runs_of(&self, algorithm: Algorithm) -> impl Iterator<Item = &SeedRun> {
        self.runs.iter().filter(move |r| r.algorithm == algorithm)
    }
}

fn summarise<'a>(algorithm: Algorithm, runs: impl Iterator<Item = &'a SeedRun>) -> SeedSummary {
    let runs: Vec<&SeedRun> = runs.collect();
    let solved: Vec<f64> = runs
        .iter()
        .filter(|r| r.assessment.is_solution)
        .map(|r| r.assessment.terminal_time_s)
        .collect();
    let of = |f: fn(&SeedRun) -> f64| median(&runs.iter().map(|r| f(r)).collect::<Vec<_>>());
    SeedSummary {
        algorithm,
        runs: runs.len(),
        solutions: solved.len(),
        median_terminal_time_s: (!solved.is_empty()).then(|| median(&solved)),
        min_terminal_time_s: solved.iter().copied().reduce(f64::min),
        max_terminal_time_s: solved.iter().copied().reduce(f64::max),
        median_rms_slot_error_m: of(|r| r.assessment.rms_slot_error_m),
        median_final_objective: of(|r| r.assessment.evaluation.penalized()),
        median_wall_s: of(|r| r.wall_s),
    }
}
