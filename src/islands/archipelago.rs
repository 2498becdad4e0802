//! The archipelago: its settings, and the synchronous loop that runs its
//! islands and migrates between them.

use std::ops::Range;
use std::time::Instant;

use crate::engine::Engine;
use crate::error::{Error, Result};
use crate::parallel::{Evaluator, Parallelism};
use crate::population::Population;
use crate::problem::{Evaluation, Problem};
use crate::ranking::ranked_rows;
use crate::run::{Control, IterationRecord, NoObserver, Observer, Progress};
use crate::run::{Run, RunOptions};
use crate::termination::StopReason;

use super::migration::{LocalPlacement, Migration};
use super::pooled::PooledLocal;
use super::record::{IslandRecord, record_len};
use super::report::{ArchipelagoReport, IslandSummary};
use super::topology::{MigrationGraph, TopologyBox, checked_senders};
use super::transport::{InProcess, Transport};

/// Islands of populations, each evolved by its own engine, exchanging
/// their best members along a [`MigrationTopology`](super::MigrationTopology) (an island model).
///
/// Every island runs the options' termination and ranking with its own
/// seed ([`island_seed`](Self::island_seed)), so that an archipelago of K
/// islands spends up to K times the options' evaluation limit; a local
/// stage, if the options have one, runs where [`LocalPlacement`] says. Every [`Migration::every`] iterations the islands stop together;
/// each island's best [`Migration::migrants`] members go to the islands it
/// sends to, and each island takes, of all it receives, the best
/// `migrants`, each in place of one of its worst members if strictly
/// better ([`Run::immigrate`]).
///
/// The exchange is synchronous, and random numbers are drawn only inside
/// each island's run: for one seed the report is the same to the bit
/// whether the islands run on one thread, on many
/// ([`minimize`](Self::minimize)), or spread over MPI ranks
/// ([`minimize_on`](Self::minimize_on) with an
/// `MpiTransport`, feature `mpi`).
///
/// ```
/// use hpsoga::{AnyEngine, De, NoObserver, Pso, RunOptions, Termination};
/// use hpsoga::islands::{Archipelago, Migration, MigrationTopology};
/// use hpsoga::testfns::Rastrigin;
///
/// let problem = Rastrigin::new(5)?;
/// let engines = vec![
///     AnyEngine::from(Pso::new().population(20)),
///     AnyEngine::from(De::new().population(20)),
///     AnyEngine::from(Pso::new().population(20)),
///     AnyEngine::from(De::new().population(20)),
/// ];
/// let options = RunOptions::new(Termination::new().max_iterations(200), 7);
/// let islands = Archipelago::new(engines, MigrationTopology::Ring, Migration::new(20, 2)?, options)?;
/// let report = islands.minimize(&problem, &mut NoObserver)?;
/// assert_eq!(report.islands.len(), 4);
/// assert_eq!(report.migrations, 9);
/// assert_eq!(report.evaluations, 4 * 20 * 201);
/// assert!(report.best.objective < 5.0);
/// // The same seed, the same archipelago.
/// assert!(report.same_outcome(&islands.minimize(&problem, &mut NoObserver)?));
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Archipelago<E> {
    engines: Vec<E>,
    topology: TopologyBox,
    migration: Migration,
    pub(crate) options: RunOptions,
    senders: Vec<Vec<usize>>,
    placement: LocalPlacement,
}

/// Where an archipelago is: its local islands' runs and what every rank
/// knows of all islands since the last exchange. A checkpoint writes its
/// parts, each island as run-checkpoint bytes.
pub(crate) struct Islands<E: Engine> {
    /// This rank's islands, from island `first`.
    pub(crate) first: usize,
    pub(crate) runs: Vec<Run<E>>,
    /// Migrants each local island took in.
    pub(crate) taken: Vec<u64>,
    /// Exchanges so far.
    pub(crate) epoch: usize,
    pub(crate) migrations: usize,
    pub(crate) history: Vec<IterationRecord>,
    /// Every island, at the last exchange.
    pub(crate) records: Vec<IslandRecord>,
    /// Every island's emigrants at the last exchange, island after island.
    pub(crate) pool: Population,
    /// The pooled local stage's result, once it has run.
    pub(crate) pooled: Option<PooledLocal>,
    pub(crate) stopped: bool,
    pub(crate) done: bool,
    pub(crate) refined: bool,
}

/// What runs after every exchange (a checkpoint, or nothing).
pub(crate) type AfterExchange<'a, E> = dyn FnMut(&Islands<E>, &dyn Transport) -> Result<()> + 'a;

/// The golden-ratio increment of SplitMix64, which spreads consecutive
/// island numbers over the seed space.
const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;

/// SplitMix64's output function (Steele, Lea and Flood): a bijection of
/// `u64` whose outputs of consecutive inputs look independent.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl<E> Archipelago<E>
where
    E: Engine + Clone + Send + Sync,
    E::State: Send,
{
    /// One island per engine, linked by `topology`, exchanging by
    /// `migration`, each running `options` with its own seed.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] naming the value for: no engine or more
    /// than [`MAX_ISLANDS`](super::MAX_ISLANDS); a topology that does not
    /// fit the number of islands or leaves one cut off
    /// ([`MigrationTopology::senders`](super::MigrationTopology::senders)),
    /// or, for one's own [`MigrationGraph`], sender lists that are not one
    /// per island of other islands; an engine that does not take
    /// migrants, or whose population is smaller than the number of
    /// migrants; a bad engine setting or termination; an initial
    /// population (islands draw their own).
    pub fn new(
        engines: Vec<E>,
        topology: impl MigrationGraph,
        migration: Migration,
        options: RunOptions,
    ) -> Result<Self> {
        let seed = mix(options.seed() ^ mix(GOLDEN));
        let senders = checked_senders(&topology, engines.len(), seed)?;
        let topology = TopologyBox::new(std::sync::Arc::new(topology));
        options.get_termination().validate()?;
        if options.get_initial_population().is_some() {
            return Err(Error::setting(
                "initial_population",
                "a population for an archipelago",
                "none: each island draws its own",
            ));
        }
        for (i, engine) in engines.iter().enumerate() {
            let name = |what: &str| format!("islands[{i}] ({}): {what}", engine.name());
            engine.validate(options.get_termination())?;
            if engines.len() > 1 && !engine.takes_migrants() {
                return Err(Error::setting(
                    "engine",
                    name("does not take migrants"),
                    "an engine whose takes_migrants is true",
                ));
            }
            if engine.population_size() < migration.migrants() {
                return Err(Error::setting(
                    "migrants",
                    name(&format!(
                        "{} migrants into a population of {}",
                        migration.migrants(),
                        engine.population_size()
                    )),
                    "at most the smallest island's population",
                ));
            }
        }
        Ok(Archipelago {
            engines,
            topology,
            migration,
            options,
            senders,
            placement: LocalPlacement::default(),
        })
    }

    /// Where the local stage runs ([`LocalPlacement::Pooled`] by
    /// default).
    #[must_use]
    pub fn local_placement(mut self, placement: LocalPlacement) -> Self {
        self.placement = placement;
        self
    }

    /// The local stage's placement.
    pub fn placement(&self) -> LocalPlacement {
        self.placement
    }

    /// The number of islands.
    pub fn islands(&self) -> usize {
        self.engines.len()
    }

    /// The engines, one per island.
    pub fn engines(&self) -> &[E] {
        &self.engines
    }

    /// The topology.
    pub fn topology(&self) -> &dyn MigrationGraph {
        self.topology.get()
    }

    /// The migration settings.
    pub fn migration(&self) -> Migration {
        self.migration
    }

    /// The options every island runs (each with its own seed).
    pub fn options(&self) -> &RunOptions {
        &self.options
    }

    /// For each island, the islands it receives migrants from.
    pub fn senders(&self) -> &[Vec<usize>] {
        &self.senders
    }

    /// The seed of island `island`'s run, derived from the options' seed
    /// by SplitMix64: distinct for distinct islands, and unrelated to the
    /// seeds of neighbouring master seeds' islands.
    ///
    /// ```
    /// use hpsoga::{Pso, RunOptions, Termination};
    /// use hpsoga::islands::{Archipelago, Migration, MigrationTopology};
    ///
    /// let a = Archipelago::new(vec![Pso::new(); 3], MigrationTopology::Ring,
    ///     Migration::default(), RunOptions::new(Termination::new().max_iterations(10), 1))?;
    /// assert_ne!(a.island_seed(0), a.island_seed(1));
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    pub fn island_seed(&self, island: usize) -> u64 {
        mix(self.options.seed() ^ mix((island as u64 + 1).wrapping_mul(GOLDEN)))
    }

    /// The options of island `island`'s run: the archipelago's, with the
    /// island's seed, evaluating on its own thread (islands run side by
    /// side instead).
    pub fn island_options(&self, island: usize) -> RunOptions {
        self.options
            .clone()
            .with_seed(self.island_seed(island))
            .parallelism(Parallelism::Serial)
    }

    /// Runs the archipelago in this process, its islands side by side on
    /// rayon's pool (unless the options say [`Parallelism::Serial`]),
    /// calling `observer` after each exchange with the best of all islands
    /// and, as its population, every island's emigrants.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] or [`Error::InvalidSetting`] for a
    /// problem whose dimension makes a population too large
    /// ([`Run::new`]).
    pub fn minimize(
        &self,
        problem: &dyn Problem,
        observer: &mut dyn Observer,
    ) -> Result<ArchipelagoReport> {
        self.minimize_on(problem, observer, &InProcess)
    }

    /// Runs the archipelago with its islands spread over `transport`'s
    /// ranks: rank `r` of `R` holds islands `r K / R` to `(r + 1) K / R -
    /// 1`. Every rank calls this with the same archipelago and problem,
    /// and every rank gets the same report.
    ///
    /// # Errors
    /// As [`minimize`](Self::minimize), on every rank;
    /// [`Error::InvalidSetting`] when the islands cannot be shared evenly
    /// (more ranks than islands, or a number of islands that is not a
    /// multiple of the ranks); [`Error::RanksDisagree`] on every rank,
    /// before the first evaluation, when a rank's archipelago or problem
    /// is not rank 0's (another seed, population, number of islands...);
    /// [`Error::Transport`] when an exchange fails or another rank failed.
    pub fn minimize_on(
        &self,
        problem: &dyn Problem,
        observer: &mut dyn Observer,
        transport: &dyn Transport,
    ) -> Result<ArchipelagoReport> {
        let clock = Instant::now();
        self.check_ranks_agree(problem, transport)?;
        let state = self.start(problem, transport)?;
        let state = self.drive(state, problem, observer, transport, &mut |_, _| Ok(()))?;
        Ok(self.report(&state, clock))
    }

    /// The islands of this rank.
    pub(crate) fn block(&self, transport: &dyn Transport) -> Result<Range<usize>> {
        let (k, ranks, rank) = (self.islands(), transport.ranks(), transport.rank());
        if rank >= ranks {
            return Err(Error::Transport {
                reason: format!("rank {rank} of a transport of {ranks} ranks"),
            });
        }
        if ranks > k || !k.is_multiple_of(ranks) {
            return Err(Error::setting(
                "ranks",
                format!("{ranks} ranks for {k} islands"),
                "a number of ranks that divides the number of islands",
            ));
        }
        let per = k / ranks;
        Ok(rank * per..(rank + 1) * per)
    }

    /// This rank's islands, drawn and not yet evaluated.
    pub(crate) fn start(
        &self,
        problem: &dyn Problem,
        transport: &dyn Transport,
    ) -> Result<Islands<E>> {
        let block = self.block(transport)?;
        let runs: Result<Vec<Run<E>>> = block
            .clone()
            .map(|i| {
                Run::new(
                    self.engines[i].clone(),
                    problem.bounds(),
                    self.island_options(i),
                )
            })
            .collect();
        let runs = agree(transport, runs)?;
        Ok(Islands {
            first: block.start,
            taken: vec![0; runs.len()],
            runs,
            epoch: 0,
            migrations: 0,
            history: Vec::new(),
            records: Vec::new(),
            pool: Population::default(),
            pooled: None,
            stopped: false,
            done: false,
            refined: false,
        })
    }

    /// Runs the islands from `state` to the end, calling `after` after
    /// every exchange (checkpoints hook in here) and after the local stage.
    pub(crate) fn drive(
        &self,
        mut st: Islands<E>,
        problem: &dyn Problem,
        observer: &mut dyn Observer,
        transport: &dyn Transport,
        after: &mut AfterExchange<'_, E>,
    ) -> Result<Islands<E>> {
        // Each island records the problem the first time and, resumed,
        // refuses another one (bounds, constraint counts, fingerprint).
        let known = st
            .runs
            .iter_mut()
            .try_for_each(|r| r.check_problem(problem));
        agree(transport, known)?;
        while !st.done {
            let target = (st.epoch + 1).saturating_mul(self.migration.every());
            self.each_island(&mut st.runs, &|run| advance(run, problem, target));
            st.epoch += 1;
            self.exchange(&mut st, transport)?;
            let stop = observer.observe(&self.progress(&st)) == Control::Stop;
            if transport.any(stop)? {
                st.stopped = true;
                st.done = true;
                for run in &mut st.runs {
                    run.stop();
                }
            } else if st.records.iter().all(|r| r.finished) {
                st.done = true;
            } else if self.islands() > 1 {
                // Records that a rank's islands refuse (a transport of one's
                // own delivering garbage) must not leave the others waiting.
                let migrated = self.migrate(&mut st);
                agree(transport, migrated)?;
                st.migrations += 1;
            }
            after(&st, transport)?;
        }
        if !st.refined {
            st.refined = true;
            if self.options.get_stage().is_some() && !st.stopped {
                match self.placement {
                    LocalPlacement::EachIsland => {
                        self.each_island(&mut st.runs, &|run| {
                            // Cannot fail: the problem is the runs' own,
                            // and each run has ended.
                            let refined = run.refine_after(problem, &mut NoObserver);
                            debug_assert!(refined.is_ok());
                        });
                        self.exchange(&mut st, transport)?;
                    }
                    LocalPlacement::Pooled => {
                        st.pooled = Some(self.refine_pooled(&st, problem)?);
                        let (_, best, _) = self.overall_best(&st);
                        st.history.push(IterationRecord {
                            evaluations: self.total_evaluations(&st),
                            best,
                        });
                    }
                }
                let _ = observer.observe(&self.progress(&st));
                after(&st, transport)?;
            }
        }
        Ok(st)
    }

    /// Calls `work` on every local island, side by side unless the options
    /// say serial. Each island is serial inside, so the order does not
    /// matter to any result.
    fn each_island(&self, runs: &mut [Run<E>], work: &(dyn Fn(&mut Run<E>) + Sync)) {
        #[cfg(feature = "parallel")]
        if self.options.get_parallelism() != Parallelism::Serial && runs.len() > 1 {
            use rayon::prelude::*;
            runs.par_iter_mut().for_each(work);
            return;
        }
        runs.iter_mut().for_each(work);
    }

    /// Every rank's records to every rank, and the history's next entry.
    fn exchange(&self, st: &mut Islands<E>, transport: &dyn Transport) -> Result<()> {
        let (dim, k) = (self.dim(st), self.migration.migrants());
        let len = record_len(dim, k);
        let mut mine = Vec::with_capacity(st.runs.len() * len);
        for (run, &taken) in st.runs.iter().zip(&st.taken) {
            IslandRecord {
                finished: run.is_finished(),
                stop_reason: run.stop_reason(),
                evaluations: run.evaluations(),
                iterations: run.iterations() as u64,
                migrants_taken: taken,
                best: run.best(),
                best_point: run.best_point().to_vec(),
                emigrants: run.emigrants(k),
            }
            .encode(dim, k, &mut mine);
        }
        let all = transport.all_gather(&mine)?;
        if all.len() != self.islands() * len {
            return Err(Error::Transport {
                reason: format!(
                    "the exchange gave {} values, {} islands of {len} were expected",
                    all.len(),
                    self.islands()
                ),
            });
        }
        st.records = all
            .chunks_exact(len)
            .map(|row| IslandRecord::decode(row, dim, k))
            .collect();
        let (mut points, mut evaluations) = (Vec::new(), Vec::new());
        for r in &st.records {
            points.extend_from_slice(r.emigrants.points());
            evaluations.extend_from_slice(r.emigrants.evaluations());
        }
        st.pool = Population::from_parts(dim, points, evaluations);
        let best = self.best_record(&st.records);
        st.history.push(IterationRecord {
            evaluations: st.records.iter().map(|r| r.evaluations).sum(),
            best: best.map_or(Evaluation::WORST, |i| st.records[i].best),
        });
        Ok(())
    }

    fn dim(&self, st: &Islands<E>) -> usize {
        st.runs.first().map_or(0, |r| r.bounds.dimension())
    }

    /// The island with the best point, the lowest among equals.
    fn best_record(&self, records: &[IslandRecord]) -> Option<usize> {
        let ranking = self.options.get_ranking();
        let mut best: Option<usize> = None;
        for (i, r) in records.iter().enumerate() {
            if r.best_point.is_empty() {
                continue;
            }
            if best.is_none_or(|b| ranking.is_better(&r.best, &records[b].best)) {
                best = Some(i);
            }
        }
        best
    }

    /// Each local island that still runs takes the best migrants of all
    /// its senders send.
    fn migrate(&self, st: &mut Islands<E>) -> Result<()> {
        let ranking = self.options.get_ranking();
        let k = self.migration.migrants();
        let dim = self.dim(st);
        for (j, run) in st.runs.iter_mut().enumerate() {
            if run.is_finished() {
                continue;
            }
            let senders = &self.senders[st.first + j];
            let (mut offered, mut offered_evals) = (Vec::new(), Vec::new());
            for &s in senders {
                let e = &st.records[s].emigrants;
                offered.extend((0..e.len()).map(|m| e.point(m)));
                offered_evals.extend_from_slice(e.evaluations());
            }
            // The best k, the earlier sender first among equals.
            let mut chosen = ranked_rows(ranking, &offered_evals);
            chosen.truncate(k);
            let mut points = Vec::with_capacity(chosen.len() * dim);
            let mut evaluations = Vec::with_capacity(chosen.len());
            for m in chosen {
                points.extend_from_slice(offered[m]);
                evaluations.push(offered_evals[m]);
            }
            let migrants = Population::from_parts(dim, points, evaluations);
            st.taken[j] += run.immigrate(&migrants)? as u64;
        }
        Ok(())
    }

    /// The best point of all islands and of the pooled local stage, its
    /// evaluation, and the island it is from (or whose best the pooled
    /// stage improved on).
    pub(crate) fn overall_best<'s>(
        &self,
        st: &'s Islands<E>,
    ) -> (&'s [f64], Evaluation, Option<usize>) {
        let island = self.best_record(&st.records);
        let (point, best) = island.map_or((&[][..], Evaluation::WORST), |i| {
            (&st.records[i].best_point[..], st.records[i].best)
        });
        match &st.pooled {
            Some(p) if self.options.get_ranking().is_better(&p.best, &best) => {
                (&p.best_point, p.best, island)
            }
            _ => (point, best, island),
        }
    }

    /// Evaluations of all islands and of the pooled local stage.
    fn total_evaluations(&self, st: &Islands<E>) -> u64 {
        let pooled = st.pooled.as_ref().map_or(0, |p| p.report.evaluations);
        st.records.iter().map(|r| r.evaluations).sum::<u64>() + pooled
    }

    /// What the observer sees after an exchange: all islands' totals and
    /// best, and every island's emigrants as the population.
    fn progress<'s>(&self, st: &'s Islands<E>) -> Progress<'s> {
        let (best_point, best, _) = self.overall_best(st);
        let pool = &st.records;
        let (sum, count) = st
            .pool
            .evaluations()
            .iter()
            .filter(|e| e.is_valid())
            .fold((0.0, 0usize), |(s, c), e| (s + e.penalized(), c + 1));
        Progress {
            iteration: pool
                .iter()
                .map(|r| r.iterations as usize)
                .max()
                .unwrap_or(0),
            evaluations: self.total_evaluations(st),
            best,
            best_point,
            mean: if count > 0 {
                sum / count as f64
            } else {
                f64::NAN
            },
            population: st.pool.view(),
        }
    }

    /// The report of a finished state.
    pub(crate) fn report(&self, st: &Islands<E>, clock: Instant) -> ArchipelagoReport {
        let (best_point, best, island) = self.overall_best(st);
        ArchipelagoReport {
            best_point: best_point.to_vec(),
            best,
            best_island: island.unwrap_or(0),
            evaluations: self.total_evaluations(st),
            local: st.pooled.as_ref().map(|p| p.report.clone()),
            migrations: st.migrations,
            history: st.history.clone(),
            islands: st
                .records
                .iter()
                .enumerate()
                .map(|(i, r)| IslandSummary {
                    engine: self.engines[i].name().to_string(),
                    seed: self.island_seed(i),
                    best: r.best,
                    evaluations: r.evaluations,
                    iterations: r.iterations,
                    migrants_taken: r.migrants_taken,
                    stop_reason: r.stop_reason,
                })
                .collect(),
            stop_reason: st.stopped.then_some(StopReason::ObserverStop),
            elapsed: clock.elapsed(),
        }
    }
}

/// Iterates `run` until it has `target` iterations or ends.
fn advance<E: Engine>(run: &mut Run<E>, problem: &dyn Problem, target: usize) {
    let mut evaluator = Evaluator::new(Parallelism::Serial);
    while !run.is_finished() && run.iterations() < target {
        let results = evaluator.evaluate(problem, run.ask());
        // Cannot fail: the results are those of the rows just asked for.
        let told = run.tell(results);
        debug_assert!(told.is_ok());
    }
}

/// `local` on every rank if it is `Ok` on every rank; otherwise an error on
/// every rank: a failing rank's own, and on the others
/// [`Error::Transport`] with the first failing rank's message. Without
/// this, one rank refusing a setting would leave the others waiting at
/// the next exchange.
pub(crate) fn agree<T>(transport: &dyn Transport, local: Result<T>) -> Result<T> {
    if !transport.any(local.is_err())? {
        return local;
    }
    let message = match &local {
        Err(e) => {
            let m = e.to_string();
            if m.is_empty() {
                "an error".to_string()
            } else {
                m
            }
        }
        Ok(_) => String::new(),
    };
    let first = transport
        .gather_bytes(message.as_bytes())?
        .and_then(|all| {
            all.iter()
                .enumerate()
                .find(|(_, m)| !m.is_empty())
                .map(|(r, m)| format!("rank {r}: {}", String::from_utf8_lossy(m)))
        })
        .unwrap_or_default();
    let shared = transport.broadcast_bytes(first.as_bytes())?;
    match local {
        Err(e) => Err(e),
        Ok(_) => Err(Error::Transport {
            reason: String::from_utf8_lossy(&shared).into_owned(),
        }),
    }
}
