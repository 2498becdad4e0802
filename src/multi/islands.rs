//! Islands of front engines: several [`FrontRun`]s side by side, on
//! threads, sending part of their fronts to each other.

use rand::{RngExt, SeedableRng};

use crate::engine::SearchRng;
use crate::error::{Error, Result};
use crate::islands::MigrationTopology;
use crate::problem::Bounds;

use super::engine::FrontEngine;
use super::population::Scored;
use super::problem::MultiProblem;
use super::report::{FrontOptions, FrontReport};
use super::run::FrontRun;

/// When islands exchange migrants, how many, and along which links.
///
/// ```
/// use hpsoga::multi::FrontMigration;
/// let m = FrontMigration::new(10, 4)?;
/// assert_eq!((m.interval(), m.migrants()), (10, 4));
/// assert!(FrontMigration::new(0, 4).is_err());
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FrontMigration {
    every: usize,
    migrants: usize,
    topology: MigrationTopology,
}

impl FrontMigration {
    /// Every `every` iterations, each island sends `migrants` members of
    /// its non-dominated front (spread along the first objective) to its
    /// neighbours on a ring.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for `every == 0`.
    pub fn new(every: usize, migrants: usize) -> Result<Self> {
        if every == 0 {
            return Err(Error::setting(
                "migration interval",
                0,
                "at least 1 iteration",
            ));
        }
        Ok(FrontMigration {
            every,
            migrants,
            topology: MigrationTopology::Ring,
        })
    }

    /// Along `topology`'s links instead of a ring.
    pub fn topology(mut self, topology: MigrationTopology) -> Self {
        self.topology = topology;
        self
    }

    /// Iterations between two migrations.
    pub fn interval(&self) -> usize {
        self.every
    }

    /// Members each island sends.
    pub fn migrants(&self) -> usize {
        self.migrants
    }
}

/// What [`FrontIslands::run`] gives back.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct FrontIslandsReport {
    /// The non-dominated points of every island's archive together.
    pub archive: Scored,
    /// Each island's own report, in island order.
    pub islands: Vec<FrontReport>,
}

/// Islands of multi-objective engines: one [`FrontRun`] an engine, each
/// with its own seed drawn from the options' one, run side by side (on
/// rayon's threads with the `parallel` feature), every
/// [`FrontMigration::interval`] iterations sending the members of its
/// non-dominated front spread along the first objective to its
/// neighbours, who take them in through their own survival
/// ([`FrontEngine::immigrate`]). Random numbers are drawn inside each
/// island and migration happens between iterations, so a seed gives the
/// same islands on any number of threads.
///
/// ```
/// use hpsoga::Termination;
/// use hpsoga::multi::{FrontIslands, FrontMigration, FrontOptions, Hypervolume, Nsga2};
/// use hpsoga::testfns::Zdt;
///
/// let zdt3 = Zdt::new(3)?;
/// let options = FrontOptions::new(Termination::new().max_iterations(60), 5);
/// let mut islands = FrontIslands::new(vec![Nsga2::new().population(40); 3], &zdt3, options,
///                                     FrontMigration::new(10, 4)?)?;
/// let report = islands.run(&zdt3)?;
/// assert_eq!(report.islands.len(), 3);
/// let hv = Hypervolume::new(vec![1.1, 1.1])?.compute_bounded(report.archive.objectives());
/// // ZDT3's exact front dominates 1.3318 from (1.1, 1.1).
/// assert!(hv > 1.0 && hv < 1.3318);
/// # Ok::<(), hpsoga::Error>(())
/// ```
pub struct FrontIslands<E: FrontEngine> {
    runs: Vec<FrontRun<E>>,
    senders: Vec<Vec<usize>>,
    migration: FrontMigration,
}

impl<E: FrontEngine> std::fmt::Debug for FrontIslands<E> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FrontIslands")
            .field("islands", &self.runs.len())
            .field("senders", &self.senders)
            .field("migration", &self.migration)
            .finish()
    }
}

impl<E> FrontIslands<E>
where
    E: FrontEngine + Send,
    E::State: Send,
{
    /// One island an engine, for `problem`'s bounds and objectives; island
    /// `i` runs with the `i`-th seed drawn from `options.seed`, and
    /// evaluates on its own thread.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for no engine, more than
    /// [`MAX_ISLANDS`](crate::islands::MAX_ISLANDS), an engine that takes
    /// no migrants, more migrants than an island holds, or a topology the
    /// number of islands cannot have; what [`FrontRun::new`] refuses.
    pub fn new(
        engines: Vec<E>,
        problem: &dyn MultiProblem,
        options: FrontOptions,
        migration: FrontMigration,
    ) -> Result<Self> {
        let k = engines.len();
        if k == 0 || k > crate::islands::MAX_ISLANDS {
            return Err(Error::setting(
                "islands",
                k,
                "1 to MAX_ISLANDS (4096) engines",
            ));
        }
        if let Some(e) = engines.iter().find(|e| !e.takes_migrants()) {
            return Err(Error::setting(
                "engine",
                e.name().to_string(),
                "an engine that takes migrants (FrontEngine::takes_migrants)",
            ));
        }
        if engines
            .iter()
            .any(|e| e.population_size() < migration.migrants)
        {
            return Err(Error::setting(
                "migrants",
                migration.migrants,
                "at most the population of every island",
            ));
        }
        let senders = if k == 1 {
            vec![Vec::new()]
        } else {
            migration.topology.senders(k, options.seed)?
        };
        let mut seeds = SearchRng::seed_from_u64(options.seed);
        let bounds: &Bounds = problem.bounds();
        let mut runs = Vec::with_capacity(k);
        for engine in engines {
            let mut island = options.clone().parallelism(crate::Parallelism::Serial);
            island.seed = seeds.random();
            runs.push(FrontRun::new(
                engine,
                bounds,
                problem.objective_count(),
                island,
            )?);
        }
        Ok(FrontIslands {
            runs,
            senders,
            migration,
        })
    }

    /// The islands' runs.
    pub fn runs(&self) -> &[FrontRun<E>] {
        &self.runs
    }

    /// Runs every island to its end, migrating as the settings say.
    ///
    /// # Errors
    /// As [`FrontRun::run`].
    pub fn run(&mut self, problem: &dyn MultiProblem) -> Result<FrontIslandsReport> {
        let mut generation = 0;
        while self.runs.iter().any(|r| !r.is_finished()) {
            step_all(&mut self.runs, problem)?;
            generation += 1;
            if generation % self.migration.every == 0 && self.migration.migrants > 0 {
                self.migrate()?;
            }
        }
        let m = problem.objective_count();
        let mut archive = Scored::new(problem.dimension(), m);
        for run in &self.runs {
            let a = run.archive();
            for i in 0..a.len() {
                archive.offer(a.point(i), a.objectives_of(i), a.violations()[i]);
            }
        }
        Ok(FrontIslandsReport {
            archive,
            islands: self.runs.iter().map(FrontRun::report).collect(),
        })
    }

    /// Each island's emigrants to every island that listens to it.
    fn migrate(&mut self) -> Result<()> {
        let emigrants: Vec<Scored> = self
            .runs
            .iter()
            .map(|r| spread(&r.population().nondominated(), self.migration.migrants))
            .collect();
        for (to, from) in self.senders.iter().enumerate() {
            if self.runs[to].is_finished() {
                continue;
            }
            for &i in from {
                self.runs[to].immigrate(&emigrants[i])?;
            }
        }
        Ok(())
    }
}

/// One iteration of every island still running, side by side.
fn step_all<E>(runs: &mut [FrontRun<E>], problem: &dyn MultiProblem) -> Result<()>
where
    E: FrontEngine + Send,
    E::State: Send,
{
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        runs.par_iter_mut()
            .try_for_each(|r| r.step(problem).map(|_| ()))
    }
    #[cfg(not(feature = "parallel"))]
    {
        runs.iter_mut()
            .try_for_each(|r| r.step(problem).map(|_| ()))
    }
}

/// `n` rows of `front` spread evenly along its first objective (all of
/// them if it has no more).
fn spread(front: &Scored, n: usize) -> Scored {
    let mut order: Vec<usize> = (0..front.len()).collect();
    order.sort_by(|&a, &b| {
        front.objectives_of(a)[0]
            .total_cmp(&front.objectives_of(b)[0])
            .then(a.cmp(&b))
    });
    let mut out = Scored::new(front.dimension(), front.objective_count());
    let take = n.min(order.len());
    for k in 0..take {
        let at = if take > 1 {
            k * (order.len() - 1) / (take - 1)
        } else {
            0
        };
        let i = order[at];
        out.push(
            front.point(i),
            front.objectives_of(i),
            front.violations()[i],
        );
    }
    out
}
