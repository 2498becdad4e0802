//! Named settings for solving a formation scenario with each engine: the
//! paper's, a set tuned to solve the reference scenario, and that set
//! followed by a local refinement (the default).

use crate::engines::{
    AnyEngine, BreedFrom, Cmaes, De, Ga, GeneticStep, Hpsoga, HybridSchedule, Inertia, Lshade,
    Mating, Pso, SwarmMove,
};
use crate::error::{Error, Result};
use crate::formation::{FormationProblem, Penalties, Scenario, Vehicle};
use crate::local::{LocalSearch, LocalSolver, ReflectionDescent};
use crate::operators::{AccelerationMutation, Selection};
use crate::optimizer::Optimizer;
use crate::parallel::Parallelism;
use crate::problem::Problem;
use crate::ranking::Ranking;
use crate::run::{Observer, Report, RunOptions};
use crate::termination::Termination;

/// The engines a [`Preset`] sets up.
///
/// ```
/// use hpsoga::study::Algorithm;
/// let a: Algorithm = "hpsoga".parse()?;
/// assert_eq!(a, Algorithm::Hpsoga);
/// assert_eq!(a.name(), "HPSOGA");
/// assert_eq!("cma-es".parse::<Algorithm>()?, Algorithm::Cmaes);
/// assert_eq!("JSO".parse::<Algorithm>()?.name(), "jSO");
/// assert!("SA".parse::<Algorithm>().is_err());
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "UPPERCASE"))]
pub enum Algorithm {
    /// The paper's hybrid (Section V).
    Hpsoga,
    /// Particle swarm, the paper's comparison.
    Pso,
    /// A real-coded genetic algorithm.
    Ga,
    /// Differential evolution (jDE), beyond the paper.
    De,
    /// L-SHADE ([`Lshade::new`]) with its paper's settings for the
    /// problem's dimension, on the preset's budget.
    #[cfg_attr(feature = "serde", serde(rename = "L-SHADE"))]
    Lshade,
    /// jSO ([`Lshade::jso`]) with its paper's settings for the problem's
    /// dimension, on the preset's budget.
    #[cfg_attr(feature = "serde", serde(rename = "jSO"))]
    Jso,
    /// CMA-ES with IPOP restarts ([`Cmaes::new`]) with its settings for
    /// the problem's dimension, on the preset's budget.
    #[cfg_attr(feature = "serde", serde(rename = "CMA-ES"))]
    Cmaes,
}

impl Algorithm {
    /// All seven, in the order tables list them.
    pub const ALL: [Algorithm; 7] = [
        Algorithm::Hpsoga,
        Algorithm::Pso,
        Algorithm::Ga,
        Algorithm::De,
        Algorithm::Lshade,
        Algorithm::Jso,
        Algorithm::Cmaes,
    ];

    /// The name tables and files use: `HPSOGA`, `PSO`, `GA`, `DE`,
    /// `L-SHADE`, `jSO`, `CMA-ES`.
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Hpsoga => "HPSOGA",
            Algorithm::Pso => "PSO",
            Algorithm::Ga => "GA",
            Algorithm::De => "DE",
            Algorithm::Lshade => "L-SHADE",
            Algorithm::Jso => "jSO",
            Algorithm::Cmaes => "CMA-ES",
        }
    }
}

impl std::fmt::Display for Algorithm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Algorithm {
    type Err = Error;
    /// The name in any case, with or without its hyphen (`jso`,
    /// `cmaes`, `L-SHADE`).
    fn from_str(s: &str) -> Result<Self> {
        let plain = |t: &str| t.replace(['-', '_'], "").to_ascii_lowercase();
        Algorithm::ALL
            .into_iter()
            .find(|a| plain(a.name()) == plain(s))
            .ok_or_else(|| {
                Error::setting(
                    "algorithm",
                    s,
                    "HPSOGA, PSO, GA, DE, L-SHADE, jSO or CMA-ES",
                )
            })
    }
}

/// Which of the named presets a [`Preset`] started from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum PresetName {
    /// [`Preset::paper`].
    Paper,
    /// [`Preset::tuned`].
    Tuned,
    /// [`Preset::memetic`].
    Memetic,
    /// [`Preset::basins`].
    Basins,
}

/// Most iterations a preset may run, and most particles or individuals:
/// with both at their limits a run is 10^12 evaluations, far beyond any
/// machine, but the product never overflows.
pub const MAX_PRESET_SIZE: usize = 1_000_000;

/// A named set of settings for every engine and for the problem's
/// penalties, with the budget they share: what the paper example runs.
///
/// ```
/// use hpsoga::formation::Scenario;
/// use hpsoga::study::{Algorithm, Preset};
/// use hpsoga::{NoObserver, Optimizer, Problem};
///
/// let mut preset = Preset::tuned();
/// preset.population = 10;
/// preset.iterations = 3;
/// let problem = preset.problem(Scenario::duan2013())?;
/// let engine = preset.engine(Algorithm::Hpsoga, problem.dimension());
/// let report = engine.minimize_with(&problem, &preset.options(1)?, &mut NoObserver)?;
/// assert_eq!(report.evaluations, preset.budget()?);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Preset {
    /// Which preset these settings started from.
    pub name: PresetName,
    /// Particles (and individuals) per iteration.
    pub population: usize,
    /// Iterations; the budget is `population x (iterations + 1)`.
    pub iterations: usize,
    /// HPSOGA's hybrid probability P.
    pub hybrid_probability: f64,
    /// c1 = c2 of both swarms.
    pub c: f64,
    /// The swarms' inertia.
    pub inertia: Inertia,
    /// Crossover probability Pr of the paper's genetic step.
    pub crossover_probability: f64,
    /// Mutation probability Pm of the paper's genetic step.
    pub mutation_probability: f64,
    /// The paper's acceleration mutation (rho, beta).
    pub mutation: AccelerationMutation,
    /// Selection of the paper's genetic step.
    pub selection: Selection,
    /// The problem's penalty coefficients.
    pub penalties: Penalties,
    /// RMS slot error up to which the terminal constraint counts as met
    /// during the search, as a fraction of the scenario's own solution
    /// tolerance (1: the scenario's; a solution needs at most that), so
    /// that a preset serves a scenario of any size.
    pub terminal_tolerance_fraction: f64,
    /// The local stage that follows each engine, if any.
    pub local: Option<LocalSearch>,
    /// Whether the local stage goes on across the aircraft's turn
    /// reflections ([`ReflectionDescent`](crate::ReflectionDescent) over
    /// [`FormationProblem::turn_reflections`]): from its best point, each
    /// aircraft in turn is made to turn the other way and refined again,
    /// while that improves, then each two aircraft at once where no single
    /// one improves ([`ReflectionDescent::pairs`](crate::ReflectionDescent::pairs)),
    /// with 30 % of the stage's budget for the first refinement and 5 % for
    /// each hop, the hops settling at a relative 1e-4 and a move needing a
    /// gain of 0.1 % ([`ReflectionDescent::survey`],
    /// [`ReflectionDescent::min_gain`]). Taken by
    /// [`options_for`](Self::options_for), which has the problem.
    #[cfg_attr(feature = "serde", serde(default))]
    pub turn_reflections: bool,
    /// How evaluations compare.
    pub ranking: Ranking,
    /// Run the library's default hybrid (`Hpsoga::new()` with the
    /// preset's population) instead of the paper's with the preset's
    /// settings.
    pub library_hybrid: bool,
}

impl Preset {
    /// The paper's Section VI: M = 400, 370 iterations, P = 0.5,
    /// c1 = c2 = 2.01, w from 0.8 falling to 0.4, Pr = 0.9, Pm = 0.05,
    /// rho = 1 and beta = 0.2 (Section VI's values, those of the run it
    /// reports), roulette selection with the reciprocal fitness, the
    /// penalised sum of eq. (22).
    pub fn paper() -> Self {
        Preset {
            name: PresetName::Paper,
            population: 400,
            iterations: 370,
            hybrid_probability: 0.5,
            c: 2.01,
            inertia: Inertia::LinearDecreasing {
                start: 0.8,
                end: 0.4,
            },
            crossover_probability: 0.9,
            mutation_probability: 0.05,
            mutation: AccelerationMutation::section_vi(),
            selection: Selection::paper(),
            penalties: Penalties::default(),
            terminal_tolerance_fraction: 1.0,
            local: None,
            turn_reflections: false,
            ranking: Ranking::Penalty,
            library_hybrid: false,
        }
    }

    /// Settings found to make HPSOGA solve the reference scenario in most
    /// seeds (`docs/results.md` tells how): the paper's budget of 148,400
    /// evaluations spent by 100 particles over 1,483 iterations, Clerc and
    /// Kennedy's constriction (c1 = c2 = 2.05), a binary tournament and
    /// Section V's mutation (rho = 0.6, beta = 0.4), an envelope penalty
    /// ten times the default, and a terminal tolerance of 50 m during the
    /// search, so that it aims inside the 100 m a solution needs.
    pub fn tuned() -> Self {
        Preset {
            name: PresetName::Tuned,
            population: 100,
            iterations: 1483,
            hybrid_probability: 0.5,
            c: 2.05,
            inertia: Inertia::Constriction,
            crossover_probability: 0.9,
            mutation_probability: 0.05,
            mutation: AccelerationMutation::section_v(),
            selection: Selection::Tournament { size: 2 },
            penalties: Penalties {
                envelope: 1e5,
                ..Penalties::default()
            },
            terminal_tolerance_fraction: 0.5,
            local: None,
            turn_reflections: false,
            ranking: Ranking::Penalty,
            library_hybrid: false,
        }
    }

    /// The default: the tuned settings, each engine followed by SLSQP on
    /// the last 40 % of the same budget from up to three distinct good
    /// points (`docs/local-search.md`). The local stage holds the
    /// constraints to a margin, so the search aims at the solution
    /// tolerance itself (100 m), and Deb's rules rank, so that a feasible
    /// point always beats a nearly feasible one.
    pub fn memetic() -> Self {
        Preset {
            name: PresetName::Memetic,
            local: Some(LocalSearch::new()),
            terminal_tolerance_fraction: 1.0,
            ranking: Ranking::Feasibility,
            ..Preset::tuned()
        }
    }

    /// The memetic preset carried to the optimum: the local stage on exact
    /// derivatives (each Jacobian counted as 5 evaluations, what it costs),
    /// on 60 % of the budget, keeping its margin (no polishing: the
    /// envelope holds between the RK4 nodes too), and going on across the
    /// aircraft's turn reflections
    /// ([`turn_reflections`](Self::turn_reflections)), one aircraft or two
    /// at a time, with no restarts of a refinement that has stalled; the
    /// refinements that compare basins settle at a relative 1e-4 and the
    /// best end is refined at 1e-6 ([`ReflectionDescent::survey`]). On
    /// the reference scenario over seeds 5001 to 5020 it ends within 1 %
    /// of the discretisation's optimum in 20 of 20 runs (19 within 0.5 %,
    /// 17 within 0.1 %), where the memetic preset ends within 1 % in 4; a
    /// run takes about seven times the memetic preset's wall time
    /// (`docs/local-search.md`, "Basins").
    ///
    /// ```
    /// use hpsoga::study::Preset;
    ///
    /// let basins = Preset::basins();
    /// assert!(basins.turn_reflections);
    /// assert_eq!(basins.local.as_ref().unwrap().get_exact_derivatives(), Some(5));
    /// assert_eq!(basins.budget()?, Preset::memetic().budget()?);
    /// assert_eq!(Preset::by_name("basins")?, basins);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    pub fn basins() -> Self {
        let local = LocalSearch::new()
            .exact_derivatives(Some(5))
            .budget_share(0.6)
            .polish(false)
            .restarts(0);
        Preset {
            name: PresetName::Basins,
            local: Some(local),
            turn_reflections: true,
            ..Preset::memetic()
        }
    }

    /// The preset of a name: `paper`, `tuned`, `memetic` or `basins`.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] naming any other.
    pub fn by_name(name: &str) -> Result<Self> {
        match name {
            "paper" => Ok(Preset::paper()),
            "tuned" => Ok(Preset::tuned()),
            "memetic" => Ok(Preset::memetic()),
            "basins" => Ok(Preset::basins()),
            _ => Err(Error::setting(
                "preset",
                name,
                "paper, tuned, memetic or basins",
            )),
        }
    }

    /// The preset's name as [`by_name`](Self::by_name) spells it.
    pub fn name_str(&self) -> &'static str {
        match self.name {
            PresetName::Paper => "paper",
            PresetName::Tuned => "tuned",
            PresetName::Memetic => "memetic",
            PresetName::Basins => "basins",
        }
    }

    /// The preset with its local stage replaced: `None` for none, or the
    /// solver with the default stage's other settings (the preset's own,
    /// if it has a stage).
    #[must_use]
    pub fn with_local(mut self, solver: Option<LocalSolver>) -> Self {
        let base = self.local.clone().unwrap_or_default();
        self.local = solver.map(|s| base.solver(s));
        self
    }

    /// Evaluations every engine may spend: the initial population and one
    /// population per iteration.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for a population of 0 or either size above
    /// [`MAX_PRESET_SIZE`].
    pub fn budget(&self) -> Result<u64> {
        if !(1..=MAX_PRESET_SIZE).contains(&self.population) {
            return Err(Error::setting(
                "population",
                self.population,
                "from 1 to MAX_PRESET_SIZE (1000000)",
            ));
        }
        if self.iterations > MAX_PRESET_SIZE {
            return Err(Error::setting(
                "iterations",
                self.iterations,
                "at most MAX_PRESET_SIZE (1000000)",
            ));
        }
        Ok(self.population as u64 * (self.iterations as u64 + 1))
    }

    /// The problem of `scenario` with the preset's penalties and terminal
    /// tolerance.
    ///
    /// # Errors
    /// As [`FormationProblem::new`], and for penalties or a tolerance the
    /// problem refuses.
    pub fn problem<V: Vehicle<S, C>, const S: usize, const C: usize>(
        &self,
        scenario: Scenario<V, S, C>,
    ) -> Result<FormationProblem<V, S, C>> {
        let metres = self.terminal_tolerance_fraction * scenario.solution_tolerance();
        FormationProblem::new(scenario)?
            .with_penalties(self.penalties)?
            .with_terminal_tolerance(metres)
    }

    /// A run's options: the budget, the seed, the ranking and the local
    /// stage, evaluated on threads when that pays
    /// ([`Parallelism::Auto`]).
    ///
    /// # Errors
    /// As [`budget`](Self::budget).
    pub fn options(&self, seed: u64) -> Result<RunOptions> {
        let options = RunOptions::new(Termination::new().max_evaluations(self.budget()?), seed)
            .ranking(self.ranking)
            .parallelism(Parallelism::Auto);
        Ok(match &self.local {
            Some(local) => options.stage(local.clone()),
            None => options,
        })
    }

    /// The swarm move both swarm engines use.
    pub fn swarm(&self) -> SwarmMove {
        SwarmMove::new().c1(self.c).c2(self.c).inertia(self.inertia)
    }

    /// The genetic step of the paper's hybrid and GA.
    pub fn genetic(&self) -> GeneticStep {
        GeneticStep::new()
            .selection(self.selection)
            .crossover_probability(self.crossover_probability)
            .mutation_probability(self.mutation_probability)
            .mutation(self.mutation)
    }

    /// The paper's hybrid (breeding from the positions, a constant P) with
    /// the preset's settings, or the library's with its population.
    pub fn hpsoga(&self) -> Hpsoga {
        if self.library_hybrid {
            return Hpsoga::new().population(self.population);
        }
        Hpsoga::new()
            .population(self.population)
            .hybrid_probability(self.hybrid_probability)
            .swarm(self.swarm())
            .genetic(self.genetic())
            .breed_from(BreedFrom::Positions)
            .schedule(HybridSchedule::Constant)
            .mating(Mating::GeneticSide)
    }

    /// A basic PSO with the hybrid's swarm settings: the paper's
    /// comparison.
    pub fn pso(&self) -> Pso {
        Pso::new().population(self.population).swarm(self.swarm())
    }

    /// The paper preset's GA has the hybrid's genetic operators; the
    /// others' is the crate's default GA (Deb's operators), which, unlike
    /// the paper's, does not collapse onto its first feasible-looking
    /// point.
    pub fn ga(&self) -> Ga {
        match self.name {
            PresetName::Paper => Ga::paper()
                .population(self.population)
                .genetic(self.genetic()),
            _ => Ga::new().population(self.population),
        }
    }

    /// Differential evolution (jDE) with the preset's population.
    pub fn de(&self) -> De {
        De::new().population(self.population)
    }

    /// A run's options on `problem`: [`options`](Self::options), with the
    /// local stage carried across the problem's turn reflections when
    /// [`turn_reflections`](Self::turn_reflections) asks for it and the
    /// problem's vehicles have some.
    ///
    /// # Errors
    /// As [`options`](Self::options).
    pub fn options_for<V: Vehicle<S, C>, const S: usize, const C: usize>(
        &self,
        problem: &FormationProblem<V, S, C>,
        seed: u64,
    ) -> Result<RunOptions> {
        let options = self.options(seed)?;
        let reflections = problem.turn_reflections();
        Ok(match &self.local {
            Some(local) if self.turn_reflections && !reflections.is_empty() => {
                // Less of the stage's budget for the first refinement (0.3,
                // not the descent's default 0.5) and half for each hop, so
                // that a sweep over the pairs fits after the single ones.
                // The first refinement and the hops only tell basins apart:
                // they settle at a relative 1e-4 over 15 steps (about a
                // third of the steps at the inner stage's 1e-6 over 30),
                // and the best end is then refined at the inner stage's own
                // tolerance. A move needs a gain of 0.1 %: the basins lie
                // 0.3 % and more apart, and a coarse end improves a little
                // at every hop back into its own basin.
                let survey = local.clone().tolerance(1e-4).stall(15);
                options.stage(
                    ReflectionDescent::new(local.clone(), reflections)
                        .pairs(true)
                        .first_share(0.3)
                        .hop_share(0.05)
                        .survey(survey)
                        .min_gain(1e-3),
                )
            }
            _ => options,
        })
    }

    /// Runs one engine on `problem` from `seed`, calling `observer` after
    /// every iteration.
    ///
    /// # Errors
    /// As [`options`](Self::options) and the engine's
    /// [`minimize_with`](Optimizer::minimize_with).
    pub fn solve<V: Vehicle<S, C>, const S: usize, const C: usize>(
        &self,
        algorithm: Algorithm,
        problem: &FormationProblem<V, S, C>,
        seed: u64,
        observer: &mut dyn Observer,
    ) -> Result<Report> {
        self.engine(algorithm, problem.dimension()).minimize_with(
            problem,
            &self.options_for(problem, seed)?,
            observer,
        )
    }

    /// As [`solve`](Self::solve), continued from the checkpoint at
    /// `resume_from` if that file exists (a finished run ends at once with
    /// its report), and writing checkpoints as `checkpoints` says. Nothing
    /// at `resume_from` starts a fresh run; anything there but a checkpoint
    /// (a dangling link, a folder) is refused.
    ///
    /// # Errors
    /// As [`solve`](Self::solve); [`Error::Checkpoint`] for a checkpoint of
    /// another run (engine, settings, problem or seed) or a damaged one;
    /// [`Error::File`] when a checkpoint cannot be written.
    #[cfg(feature = "serde")]
    pub fn solve_checkpointed<V: Vehicle<S, C>, const S: usize, const C: usize>(
        &self,
        algorithm: Algorithm,
        problem: &FormationProblem<V, S, C>,
        seed: u64,
        observer: &mut dyn Observer,
        checkpoints: Option<&crate::checkpoint::Checkpointing>,
        resume_from: Option<&std::path::Path>,
    ) -> Result<Report> {
        let options = self.options_for(problem, seed)?;
        let go = Checkpointed {
            problem,
            options: &options,
            observer,
            checkpoints,
            resume_from,
        };
        go.run(self.engine(algorithm, problem.dimension()))
    }

    /// The engine of an algorithm for a problem of `dimension` variables:
    /// the preset's settings for HPSOGA, PSO, the GA and DE, the papers'
    /// own for that dimension for L-SHADE, jSO and CMA-ES (their
    /// population sizes grow with it; the preset's population is not
    /// theirs).
    ///
    /// ```
    /// use hpsoga::study::{Algorithm, Preset};
    /// use hpsoga::{Engine, Lshade};
    /// let preset = Preset::memetic();
    /// let jso = preset.engine(Algorithm::Jso, 151);
    /// assert_eq!(jso.population_size(), Lshade::jso(151).population_size());
    /// assert_eq!(preset.engine(Algorithm::Pso, 151).population_size(), preset.population);
    /// ```
    pub fn engine(&self, algorithm: Algorithm, dimension: usize) -> AnyEngine {
        match algorithm {
            Algorithm::Hpsoga => self.hpsoga().into(),
            Algorithm::Pso => self.pso().into(),
            Algorithm::Ga => self.ga().into(),
            Algorithm::De => self.de().into(),
            Algorithm::Lshade => Lshade::new(dimension).into(),
            Algorithm::Jso => Lshade::jso(dimension).into(),
            Algorithm::Cmaes => Cmaes::new(dimension).into(),
        }
    }
}

/// One line on the preset: its name, budget and local stage.
///
/// ```
/// use hpsoga::study::Preset;
/// assert_eq!(Preset::paper().to_string(), "preset paper: 148400 evaluations per engine");
/// ```
impl std::fmt::Display for Preset {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "preset {}: ", self.name_str())?;
        match self.budget() {
            Ok(b) => write!(f, "{b} evaluations per engine")?,
            Err(e) => write!(f, "{e}")?,
        }
        match &self.local {
            Some(l) => write!(
                f,
                ", {:?} on the last {:.0} % of them",
                l.get_solver(),
                100.0 * l.get_budget_share()
            ),
            None => Ok(()),
        }
    }
}

#[cfg(feature = "serde")]
impl Preset {
    /// What a result file records of these settings: the preset and the
    /// full settings of each of the four engines it sets up (L-SHADE, jSO
    /// and CMA-ES take their papers' settings for the problem's
    /// dimension, which the algorithm's name and the problem determine).
    pub fn record(&self) -> serde_json::Value {
        serde_json::json!({
            "preset": self,
            "hpsoga": self.hpsoga(),
            "pso": self.pso(),
            "ga": self.ga(),
            "de": self.de(),
        })
    }
}

/// What [`Preset::solve_checkpointed`] hands to the run of whichever engine.
#[cfg(feature = "serde")]
struct Checkpointed<'a> {
    problem: &'a dyn crate::problem::Problem,
    options: &'a RunOptions,
    observer: &'a mut dyn Observer,
    checkpoints: Option<&'a crate::checkpoint::Checkpointing>,
    resume_from: Option<&'a std::path::Path>,
}

#[cfg(feature = "serde")]
impl Checkpointed<'_> {
    fn run(self, engine: AnyEngine) -> Result<Report> {
        use crate::run::Run;
        let bounds = self.problem.bounds();
        let mut run = match self.resume_from {
            // Anything at the path is resumed from: a dangling link or a folder
            // in a checkpoint's place is refused, not taken for a fresh start.
            Some(path) if std::fs::symlink_metadata(path).is_ok() => {
                Run::resume(engine, bounds, self.options, path)?
            }
            _ => Run::new(engine, bounds, self.options.clone())?,
        };
        match self.checkpoints {
            Some(c) => run.minimize_checkpointed(self.problem, self.observer, c),
            None => run.minimize(self.problem, self.observer),
        }
    }
}
