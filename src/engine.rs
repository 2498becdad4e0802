//! What a search algorithm is: the [`Engine`] trait, a state machine that
//! proposes candidates ([`ask`](Engine::ask)) and learns from their
//! evaluations ([`tell`](Engine::tell)), and the [`Context`] a
//! [`Run`](crate::Run) hands it.
//!
//! An engine only decides where to look next. Budget, termination,
//! evaluation (serial or threaded), failed and NaN evaluations, the best
//! point, the history, observers and checkpoints belong to the run loop,
//! written once for every engine.

use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::error::Result;
use crate::population::PopulationView;
use crate::problem::{Bounds, Evaluation};
use crate::ranking::Ranking;
use crate::termination::Termination;

/// The random generator of every run: xoshiro256++ (Blackman and Vigna),
/// seeded through SplitMix64.
///
/// Both are fixed algorithms with published reference outputs, so a seed
/// gives the same stream on every platform and in every version; at under a
/// nanosecond a draw it is 2.5 times faster than ChaCha8 on the swarm's hot
/// loop, which needs two uniforms per coordinate per move. It implements
/// [`rand::Rng`], so every `rand` and `rand_distr` distribution draws from
/// it.
///
/// It is seeded as every `rand` generator is, through
/// [`SeedableRng`]: [`seed_from_u64`](SeedableRng::seed_from_u64) from a
/// run's seed (what every run does), or
/// [`from_seed`](SeedableRng::from_seed) from 32 bytes of xoshiro's state.
///
/// ```
/// use hpsoga::SearchRng;
/// use rand::{RngExt, SeedableRng};
///
/// let mut a = SearchRng::seed_from_u64(7);
/// let mut b = SearchRng::seed_from_u64(7);
/// let x: f64 = a.random();
/// assert_eq!(x, b.random::<f64>());
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SearchRng(Xoshiro256PlusPlus);

impl SeedableRng for SearchRng {
    type Seed = <Xoshiro256PlusPlus as SeedableRng>::Seed;

    fn from_seed(seed: Self::Seed) -> Self {
        SearchRng(Xoshiro256PlusPlus::from_seed(seed))
    }

    /// Xoshiro's own expansion of a `u64` through SplitMix64, which the
    /// generator's authors recommend (`rand`'s default would be PCG32).
    fn seed_from_u64(state: u64) -> Self {
        SearchRng(Xoshiro256PlusPlus::seed_from_u64(state))
    }
}

impl rand::TryRng for SearchRng {
    type Error = std::convert::Infallible;

    #[inline]
    fn try_next_u32(&mut self) -> std::result::Result<u32, Self::Error> {
        self.0.try_next_u32()
    }

    #[inline]
    fn try_next_u64(&mut self) -> std::result::Result<u64, Self::Error> {
        self.0.try_next_u64()
    }

    #[inline]
    fn try_fill_bytes(&mut self, dst: &mut [u8]) -> std::result::Result<(), Self::Error> {
        self.0.try_fill_bytes(dst)
    }
}

/// What an engine may read (and draw from) while it proposes candidates or
/// learns from their evaluations.
///
/// The run builds it; engines never see the problem itself, only its
/// bounds, so an engine cannot evaluate behind the run's back.
#[derive(Debug)]
#[non_exhaustive]
pub struct Context<'a> {
    /// The problem's box: every candidate must lie in it.
    pub bounds: &'a Bounds,
    /// How evaluations compare, the same everywhere in the run.
    pub ranking: Ranking,
    /// The run's only random stream: every draw of the run comes from here,
    /// on one thread, in the order the engine makes them.
    pub rng: &'a mut SearchRng,
    /// The best point evaluated so far, under `ranking`.
    pub best_point: &'a [f64],
    /// Its evaluation.
    pub best: Evaluation,
    /// Iterations completed (0 while the initial population is in hand).
    pub iteration: usize,
    /// How far the run has gone, in `[0, 1]`, by the tighter of its
    /// iteration and evaluation limits; `None` when it has neither (a run
    /// bounded by a target or a stall limit only).
    pub progress: Option<f64>,
}

/// A search algorithm, as a state machine.
///
/// The engine value holds settings only and never changes during a run;
/// everything that evolves lives in [`State`](Engine::State). The run loop
/// drives it:
///
/// 1. it draws or takes the initial population, evaluates it and calls
///    [`start`](Engine::start) with it;
/// 2. then, every iteration, [`ask`](Engine::ask) writes the candidates,
///    the run evaluates the rows of [`candidates`](Engine::candidates),
///    and [`tell`](Engine::tell) hands their evaluations back.
///
/// An engine draws random numbers only from [`Context::rng`], inside these
/// calls: that, and the run evaluating in parallel only between them, is
/// what makes a seed give the same run on any number of threads.
///
/// A new engine is a new implementation of this trait; it gets budget,
/// termination, threading, failed-evaluation handling, observers and
/// checkpoints from the run for free. [`De`](crate::De) is written this way
/// in a file that touches no other engine.
///
/// ```
/// use hpsoga::{Context, Engine, Evaluation, Optimizer, Population, PopulationView, Result,
///              Termination, testfns::Sphere};
/// use rand::RngExt;
///
/// /// Random search: a fresh uniform point each iteration.
/// #[derive(Debug, Clone)]
/// struct RandomSearch;
///
/// struct State { point: Vec<f64>, last: Vec<Evaluation> }
///
/// impl Engine for RandomSearch {
///     type State = State;
///     fn name(&self) -> &str { "random" }
///     fn validate(&self, _: &Termination) -> Result<()> { Ok(()) }
///     fn population_size(&self) -> usize { 1 }
///     fn start(&self, _: &mut Context<'_>, initial: &Population) -> State {
///         State { point: initial.points().to_vec(), last: initial.evaluations().to_vec() }
///     }
///     fn ask(&self, s: &mut State, ctx: &mut Context<'_>) {
///         for (x, (lo, hi)) in s.point.iter_mut().zip(ctx.bounds.lower().iter().zip(ctx.bounds.upper())) {
///             *x = ctx.rng.random_range(*lo..=*hi);
///         }
///     }
///     fn candidates<'s>(&self, s: &'s State) -> &'s [f64] { &s.point }
///     fn tell(&self, s: &mut State, _: &mut Context<'_>, evaluations: &[Evaluation]) {
///         s.last.copy_from_slice(evaluations);
///     }
///     fn population<'s>(&self, s: &'s State) -> PopulationView<'s> {
///         PopulationView::new(s.point.len(), &s.point, &s.last)
///     }
/// }
///
/// let report = RandomSearch.minimize(&Sphere::new(2)?, &Termination::new().max_evaluations(2_000), 1)?;
/// assert!(report.best.objective < 0.5);
/// # Ok::<(), hpsoga::Error>(())
/// ```
pub trait Engine {
    /// Everything that changes during a run: positions, velocities, step
    /// memories, buffers.
    type State;

    /// A short name for tables and logs ("PSO", "GA", "HPSOGA", "DE").
    fn name(&self) -> &str;

    /// Checks every setting, and that the run's termination gives what the
    /// settings need (a schedule over the run needs an iteration or
    /// evaluation limit). Called before the first evaluation.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`](crate::Error::InvalidSetting) naming the
    /// first bad setting.
    fn validate(&self, termination: &Termination) -> Result<()>;

    /// The number of individuals the engine keeps: the size of the initial
    /// population the run draws for it.
    fn population_size(&self) -> usize;

    /// Every setting, as text that differs when a setting does: what the
    /// ranks of one [`Archipelago`](crate::islands::Archipelago) compare
    /// before their first evaluation, so that ranks started with other
    /// settings are refused instead of computing another answer. Empty by
    /// default: then only the name and the population size are compared.
    /// The crate's engines give their `Debug` form.
    fn description(&self) -> String {
        String::new()
    }

    /// The state after the initial population, already evaluated (failed
    /// and invalid evaluations replaced by [`Evaluation::WORST`]). The
    /// context's best is the best of it.
    fn start(&self, context: &mut Context<'_>, initial: &crate::Population) -> Self::State;

    /// Makes this iteration's candidates, drawing every random number it
    /// needs from the context; they lie inside the context's bounds.
    fn ask(&self, state: &mut Self::State, context: &mut Context<'_>);

    /// The candidates of the last [`ask`](Engine::ask), row after row.
    fn candidates<'s>(&self, state: &'s Self::State) -> &'s [f64];

    /// Learns from the evaluations of the candidates, in their order. Rows
    /// the run could not afford (the last batch of a budget) arrive as
    /// [`Evaluation::WORST`]; invalid ones too.
    fn tell(&self, state: &mut Self::State, context: &mut Context<'_>, evaluations: &[Evaluation]);

    /// The current population and its evaluations, for observers and for
    /// starting another run from it.
    fn population<'s>(&self, state: &'s Self::State) -> PopulationView<'s>;

    /// The best points the engine remembers, with their evaluations: where
    /// a [`LocalSearch`](crate::LocalSearch) may start. A swarm's personal
    /// bests; by default the population. The run reads it; an engine of
    /// one's own overrides it when its population is not its memory.
    fn memory<'s>(&self, state: &'s Self::State) -> PopulationView<'s> {
        self.population(state)
    }

    /// Whether `state` is one these settings could make inside `bounds`:
    /// its arrays of the population's and the dimension's sizes, its
    /// indices in range, its points inside the bounds, its numbers
    /// finite. Reading a checkpoint checks it, so that a file whose
    /// checksum was forged is refused rather than indexed out of bounds or
    /// run from impossible values. The default trusts the state; an engine
    /// of one's own overrides it to be as safe.
    fn state_fits(&self, state: &Self::State, bounds: &Bounds) -> bool {
        let _ = (state, bounds);
        true
    }

    /// Whether the engine can take migrants from other islands through
    /// [`replace`](Engine::replace): what an
    /// [`Archipelago`](crate::islands::Archipelago) checks before its first
    /// evaluation. `false` by default; every engine of the crate says `true`.
    fn takes_migrants(&self) -> bool {
        false
    }

    /// Puts an evaluated point from elsewhere (a migrant) in place of row
    /// `slot` of [`memory`](Engine::memory), as if the engine had found it
    /// there: the row's current member, its memory (a personal best, a
    /// mutation step) and its evaluation are forgotten. Called only
    /// between a [`tell`](Engine::tell) and the next
    /// [`ask`](Engine::ask), with `slot` below the memory's length, a
    /// point inside the bounds and a valid evaluation.
    ///
    /// The default does nothing; an engine that overrides it says so in
    /// [`takes_migrants`](Engine::takes_migrants).
    fn replace(&self, state: &mut Self::State, slot: usize, point: &[f64], evaluation: Evaluation) {
        let _ = (state, slot, point, evaluation);
    }
}
