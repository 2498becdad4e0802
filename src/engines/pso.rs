use crate::engine::{Context, Engine};
use crate::error::Result;
use crate::population::{Population, PopulationView};
use crate::problem::{Bounds, Evaluation};
use crate::termination::Termination;

use super::check_population;
use super::swarm::{Swarm, SwarmMove, Topology};

/// Particle swarm optimisation, the paper's eqs. (1)-(2) and (23)-(24).
///
/// Each particle moves by the [`SwarmMove`]: `r1`, `r2` uniform in [0, 1)
/// drawn per coordinate, `p` its personal best and `g` the best it follows
/// (the swarm's, or its ring neighbours', by the move's [`Topology`]), both
/// under the run's [`Ranking`](crate::Ranking). Moves are synchronous: the
/// whole swarm moves, then is evaluated as one batch.
///
/// Defaults: 40 particles, Clerc and Kennedy's constriction, and a ring of
/// one neighbour on each side: at 30 dimensions and 200,000 evaluations it
/// solves Ackley's and Griewank's functions, which the global-best swarm
/// does not, and does better on Rosenbrock's and Rastrigin's
/// (`docs/measurements/benchmarks.md`). [`Pso::paper`] is the paper's global-best swarm.
///
/// ```
/// use hpsoga::{Optimizer, Pso, Termination, testfns::Rastrigin};
///
/// let problem = Rastrigin::new(2)?;
/// let pso = Pso::new().population(30);
/// let report = pso.minimize(&problem, &Termination::new().max_evaluations(6_000), 7)?;
/// assert!(report.evaluations <= 6_000);
/// assert!(report.best.objective < 1.0);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[must_use]
pub struct Pso {
    /// Number of particles (at least 2).
    pub population: usize,
    /// The move.
    pub swarm: SwarmMove,
}

impl Default for Pso {
    fn default() -> Self {
        Pso {
            population: 40,
            swarm: SwarmMove::default().topology(Topology::Ring { neighbours: 1 }),
        }
    }
}

impl Pso {
    /// The default settings.
    pub fn new() -> Self {
        Self::default()
    }

    /// The paper's swarm settings of Section VI: M = 400, c1 = c2 = 2.01,
    /// inertia from 0.8 falling linearly to 0.4 (the paper's "initial value
    /// of w = 0.8"; the end value is Shi and Eberhart's). Run it with
    /// [`Ranking::Penalty`](crate::Ranking::Penalty) for the paper's
    /// eq. (22).
    pub fn paper() -> Self {
        Pso::new().population(400).swarm(SwarmMove::paper())
    }

    /// Number of particles (at least 2).
    pub fn population(mut self, n: usize) -> Self {
        self.population = n;
        self
    }

    /// The move.
    pub fn swarm(mut self, swarm: SwarmMove) -> Self {
        self.swarm = swarm;
        self
    }

    /// Checks every setting.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`](crate::Error::InvalidSetting) naming the
    /// first bad setting.
    pub fn validate(&self) -> Result<()> {
        check_population(self.population, 2)?;
        self.swarm.validate()
    }
}

/// The state of a [`Pso`] run.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PsoState {
    swarm: Swarm,
}

impl Engine for Pso {
    type State = PsoState;

    fn name(&self) -> &str {
        "PSO"
    }

    /// The `Debug` form: every setting.
    fn description(&self) -> String {
        format!("{self:?}")
    }

    fn validate(&self, termination: &Termination) -> Result<()> {
        Pso::validate(self)?;
        self.swarm.check_schedule(termination)
    }

    fn population_size(&self) -> usize {
        self.population
    }

    fn start(&self, ctx: &mut Context<'_>, initial: &Population) -> PsoState {
        PsoState {
            swarm: Swarm::start(&self.swarm, ctx, initial, true),
        }
    }

    fn ask(&self, s: &mut PsoState, ctx: &mut Context<'_>) {
        let dim = ctx.bounds.dimension();
        let coef = self.swarm.coefficients(ctx.progress.unwrap_or(0.0));
        let sw = &mut s.swarm;
        let mut leaders = Vec::new();
        sw.leaders(self.swarm.topology, ctx.ranking, &mut leaders);
        // The run's best is the best personal best: both are updated with
        // the same ranking from the same evaluations.
        for (((xi, vi), pi), &leader) in
            sw.x.chunks_exact_mut(dim)
                .zip(sw.v.chunks_exact_mut(dim))
                .zip(sw.pbest.chunks_exact(dim))
                .zip(&leaders)
        {
            self.swarm.step(
                coef,
                xi,
                vi,
                pi,
                Swarm::leader(&sw.pbest, dim, leader, ctx.best_point),
                ctx.bounds,
                &sw.vmax,
                ctx.rng,
            );
        }
    }

    fn candidates<'s>(&self, s: &'s PsoState) -> &'s [f64] {
        &s.swarm.x
    }

    fn tell(&self, s: &mut PsoState, ctx: &mut Context<'_>, evaluations: &[Evaluation]) {
        s.swarm.tell(ctx.ranking, evaluations);
    }

    fn population<'s>(&self, s: &'s PsoState) -> PopulationView<'s> {
        s.swarm.view()
    }

    fn memory<'s>(&self, s: &'s PsoState) -> PopulationView<'s> {
        s.swarm.memory()
    }

    fn state_fits(&self, s: &PsoState, bounds: &Bounds) -> bool {
        s.swarm.fits(&self.swarm, self.population, bounds)
    }

    fn takes_migrants(&self) -> bool {
        true
    }

    fn replace(&self, s: &mut PsoState, slot: usize, point: &[f64], evaluation: Evaluation) {
        s.swarm.replace(slot, point, evaluation);
    }
}
