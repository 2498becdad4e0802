use rand::RngExt;

use crate::engine::{Context, Engine};
use crate::error::{Result, check_probability};
use crate::population::{Population, PopulationView};
use crate::problem::{Bounds, Evaluation};
use crate::termination::Termination;

use super::check_population;
use super::genetic::{GeneticState, GeneticStep, Parents};
use super::swarm::{Swarm, SwarmMove, Topology};

/// What velocity a particle carries after the genetic step has replaced
/// its position. The paper does not say; see `docs/paper-notes.md`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum VelocityAfterGa {
    /// Keep the velocity it had: the genetic step moves the particle, its
    /// momentum stays its own (and points the way it pointed from the old
    /// position).
    Keep,
    /// Set it to zero: the particle restarts from rest where the genetic
    /// step put it.
    Zero,
    /// Set it to the move the genetic step made (new minus old position,
    /// clamped to the speed limit), as if eq. (24) had made it. The default:
    /// the velocity stays the last displacement, as it is after a swarm
    /// move, and it beat the other two on sphere and Rosenbrock in 10
    /// dimensions with the paper's hybrid (`docs/paper-notes.md`).
    #[default]
    Displacement,
}

impl VelocityAfterGa {
    /// Sets the velocity `v` of a particle that the genetic step moved from
    /// `old` to `new`, with `vmax` the speed limit per coordinate.
    ///
    /// ```
    /// use hpsoga::VelocityAfterGa;
    /// let (old, new, vmax) = ([0.0, 0.0], [3.0, -0.5], [1.0, 1.0]);
    /// let mut v = [0.2, 0.4];
    /// VelocityAfterGa::Keep.apply(&mut v, &old, &new, &vmax);
    /// assert_eq!(v, [0.2, 0.4]);
    /// VelocityAfterGa::Displacement.apply(&mut v, &old, &new, &vmax);
    /// assert_eq!(v, [1.0, -0.5]);
    /// VelocityAfterGa::Zero.apply(&mut v, &old, &new, &vmax);
    /// assert_eq!(v, [0.0, 0.0]);
    /// ```
    pub fn apply(self, v: &mut [f64], old: &[f64], new: &[f64], vmax: &[f64]) {
        match self {
            VelocityAfterGa::Keep => {}
            VelocityAfterGa::Zero => v.fill(0.0),
            VelocityAfterGa::Displacement => {
                for (((vj, &n), &o), &m) in v.iter_mut().zip(new).zip(old).zip(vmax) {
                    *vj = (n - o).clamp(-m, m);
                }
            }
        }
    }
}

/// What the genetic side of [`Hpsoga`] breeds from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum BreedFrom {
    /// The genetic side's current positions (the paper's step 5).
    Positions,
    /// The genetic side's personal bests: the children of the best points
    /// the particles have found, not of where the swarm's move left them.
    /// The default.
    #[default]
    PersonalBests,
}

/// Where the genetic side of [`Hpsoga`] takes a child's parents from.
///
/// ```
/// use hpsoga::{Hpsoga, Mating};
/// assert_eq!(Hpsoga::new().mating, Mating::Neighbours { radius: 1 });
/// assert_eq!(Hpsoga::paper().mating, Mating::GeneticSide);
/// assert!(Hpsoga::new().mating(Mating::Neighbours { radius: 0 }).validate().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Mating {
    /// Anywhere on the genetic side (the paper's step 5): two children may
    /// join the genes of particles from opposite ends of the swarm.
    GeneticSide,
    /// Among the particles, of either side, within `radius` places of a
    /// child's slot on the ring of particle indices (the ring
    /// [`Topology::Ring`] follows); the two children of a pair draw from
    /// the places around both. A good value then spreads through the
    /// swarm one neighbourhood at a time, as the ring's bests do, instead
    /// of reaching every particle within a few generations. The default,
    /// with radius 1: on the shifted 30-D Weierstrass function, mating
    /// anywhere solved no run of ten and left nine with a coordinate two
    /// basins from its optimum (`docs/measurements/benchmarks.md`, the shift
    /// check).
    Neighbours {
        /// Places on each side (at least 1).
        radius: usize,
    },
}

impl Default for Mating {
    fn default() -> Self {
        Mating::Neighbours { radius: 1 }
    }
}

/// How the hybrid probability P of [`Hpsoga`] changes over a run.
///
/// ```
/// use hpsoga::{Hpsoga, HybridSchedule};
/// let h = Hpsoga::new().schedule(HybridSchedule::RisingToSwarm { until: 0.5 });
/// assert!(h.validate().is_ok());
/// assert!(Hpsoga::new().schedule(HybridSchedule::RisingToSwarm { until: 0.0 }).validate().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum HybridSchedule {
    /// P as set, all run long (the paper's).
    Constant,
    /// P rising linearly from its setting to 1 by the fraction `until` of
    /// the run (measured like the inertia schedule, by the tighter of the
    /// iteration and evaluation limits), then the swarm alone: the genetic
    /// side explores early, the swarm converges late. The default, with
    /// `until = 0.5`.
    RisingToSwarm {
        /// Fraction of the run, in (0, 1], by which P reaches 1.
        until: f64,
    },
}

impl Default for HybridSchedule {
    fn default() -> Self {
        HybridSchedule::RisingToSwarm { until: 0.5 }
    }
}

impl HybridSchedule {
    /// P at `progress` in [0, 1] of the run, for a set P of `p`.
    ///
    /// ```
    /// use hpsoga::HybridSchedule;
    /// let s = HybridSchedule::RisingToSwarm { until: 0.5 };
    /// assert_eq!(s.probability(0.5, 0.0), 0.5);
    /// assert_eq!(s.probability(0.5, 0.25), 0.75);
    /// assert_eq!(s.probability(0.5, 0.9), 1.0);
    /// assert_eq!(HybridSchedule::Constant.probability(0.5, 0.9), 0.5);
    /// ```
    pub fn probability(&self, p: f64, progress: f64) -> f64 {
        match *self {
            HybridSchedule::Constant => p,
            HybridSchedule::RisingToSwarm { until } => {
                let t = (progress / until).clamp(0.0, 1.0);
                p + (1.0 - p) * t
            }
        }
    }
}

/// The paper's hybrid of particle swarm and genetic algorithm (HPSOGA),
/// Section V, steps 1-7 and Fig. 2.
///
/// Every iteration each particle joins the swarm side with probability P
/// (the hybrid probability) and the genetic side otherwise (step 3). The
/// swarm side moves by eqs. (23)-(24) (step 4). The genetic side is
/// replaced by children bred from its own members: selection, arithmetic
/// crossover (eqs. 25-26) and acceleration mutation towards the global best
/// (eqs. 27-28) (step 5). All particles are then evaluated as one batch and
/// every particle, from either side, keeps its personal best. Step 6 makes
/// the two sides' bests equal after each iteration; the engine keeps that
/// one shared global best (the best point found) and both sides use it.
///
/// The hybrid is composed of the settings of its two halves: a
/// [`SwarmMove`] and a [`GeneticStep`], the same values [`Pso`](super::Pso)
/// and [`Ga`](super::Ga) take.
///
/// Defaults: 40 particles; P = 0.5 rising to 1 by half the run
/// ([`HybridSchedule::RisingToSwarm`]); the swarm move of
/// [`SwarmMove::default`] on a ring of one neighbour per side
/// ([`Topology::Ring`](crate::Topology::Ring)); Deb's genetic operators
/// ([`GeneticStep::deb`]) breeding from the personal bests
/// ([`BreedFrom::PersonalBests`]) of each child's ring neighbours
/// ([`Mating::Neighbours`]); [`VelocityAfterGa::Displacement`]. At
/// 30 dimensions and 200,000 evaluations they solve Rastrigin's and
/// Ackley's functions in every seed of ten, and Griewank's in three,
/// where the paper's hybrid ends at 42, 6.0 and 0.025
/// (`docs/measurements/benchmarks.md`). [`Hpsoga::paper`] gives the settings of
/// the paper's Section VI: its operators, its swarm, its constant P.
///
/// ```
/// use hpsoga::{Hpsoga, Optimizer, Termination, testfns::Sphere};
///
/// let hybrid = Hpsoga::new().hybrid_probability(0.5);
/// let report = hybrid.minimize(&Sphere::new(5)?, &Termination::new().max_iterations(300), 11)?;
/// assert!(report.best.objective < 1e-6);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[must_use]
pub struct Hpsoga {
    /// Number of particles (at least 2).
    pub population: usize,
    /// Probability P that a particle takes the swarm move in an iteration
    /// (else the genetic step).
    pub hybrid_probability: f64,
    /// The swarm side's move.
    pub swarm: SwarmMove,
    /// The genetic side's step.
    pub genetic: GeneticStep,
    /// The velocity of a particle after the genetic step.
    pub velocity_after_ga: VelocityAfterGa,
    /// What the genetic side breeds from.
    pub breed_from: BreedFrom,
    /// How P changes over the run.
    pub schedule: HybridSchedule,
    /// Where a child's parents come from. Settings written before this
    /// one existed read as [`Mating::GeneticSide`], what they ran with.
    #[cfg_attr(feature = "serde", serde(default = "mating_before_neighbours"))]
    pub mating: Mating,
}

#[cfg(feature = "serde")]
fn mating_before_neighbours() -> Mating {
    Mating::GeneticSide
}

impl Default for Hpsoga {
    fn default() -> Self {
        Hpsoga {
            population: 40,
            hybrid_probability: 0.5,
            swarm: SwarmMove::default().topology(Topology::Ring { neighbours: 1 }),
            genetic: GeneticStep::deb(),
            velocity_after_ga: VelocityAfterGa::default(),
            breed_from: BreedFrom::default(),
            schedule: HybridSchedule::default(),
            mating: Mating::default(),
        }
    }
}

impl Hpsoga {
    /// The default settings.
    pub fn new() -> Self {
        Self::default()
    }

    /// The settings of the paper's Section VI: M = 400, P = 0.5, the swarm
    /// move of [`SwarmMove::paper`] (c1 = c2 = 2.01, inertia 0.8 falling to
    /// 0.4) and the genetic step of [`GeneticStep::paper`] (roulette with
    /// the reciprocal fitness, Pr = 0.9, Pm = 0.05, rho = 1, beta = 0.2).
    /// The genetic side breeds from the current positions, anywhere on
    /// its side, and P stays constant, as in the paper. Run it with
    /// [`Ranking::Penalty`](crate::Ranking::Penalty) for the paper's
    /// eq. (22).
    pub fn paper() -> Self {
        Hpsoga::new()
            .population(400)
            .hybrid_probability(0.5)
            .swarm(SwarmMove::paper())
            .genetic(GeneticStep::paper())
            .breed_from(BreedFrom::Positions)
            .schedule(HybridSchedule::Constant)
            .mating(Mating::GeneticSide)
    }

    /// Number of particles (at least 2).
    pub fn population(mut self, n: usize) -> Self {
        self.population = n;
        self
    }

    /// Probability P that a particle takes the swarm move in an iteration
    /// (else the genetic step).
    pub fn hybrid_probability(mut self, p: f64) -> Self {
        self.hybrid_probability = p;
        self
    }

    /// The swarm side's move.
    pub fn swarm(mut self, swarm: SwarmMove) -> Self {
        self.swarm = swarm;
        self
    }

    /// The genetic side's step.
    pub fn genetic(mut self, genetic: GeneticStep) -> Self {
        self.genetic = genetic;
        self
    }

    /// The velocity of a particle after the genetic step.
    pub fn velocity_after_ga(mut self, rule: VelocityAfterGa) -> Self {
        self.velocity_after_ga = rule;
        self
    }

    /// What the genetic side breeds from.
    pub fn breed_from(mut self, from: BreedFrom) -> Self {
        self.breed_from = from;
        self
    }

    /// How P changes over the run.
    pub fn schedule(mut self, schedule: HybridSchedule) -> Self {
        self.schedule = schedule;
        self
    }

    /// Where a child's parents come from.
    pub fn mating(mut self, mating: Mating) -> Self {
        self.mating = mating;
        self
    }

    /// Checks every setting.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`](crate::Error::InvalidSetting) naming the
    /// first bad setting.
    pub fn validate(&self) -> Result<()> {
        check_population(self.population, 2)?;
        check_probability("hybrid_probability", self.hybrid_probability)?;
        if let HybridSchedule::RisingToSwarm { until } = self.schedule
            && !(until > 0.0 && until <= 1.0)
        {
            return Err(crate::Error::setting(
                "schedule",
                format!("RisingToSwarm {{ until: {until} }}"),
                "a fraction of the run in (0, 1]",
            ));
        }
        if self.mating == (Mating::Neighbours { radius: 0 }) {
            return Err(crate::Error::setting(
                "mating",
                "Neighbours { radius: 0 }",
                "a radius of at least 1 place",
            ));
        }
        self.swarm.validate()?;
        self.genetic.validate()
    }
}

/// The state of an [`Hpsoga`] run.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct HpsogaState {
    swarm: Swarm,
    genetic: GeneticState,
    children: Vec<f64>,
    swarm_side: Vec<usize>,
    genetic_side: Vec<usize>,
}

impl Engine for Hpsoga {
    type State = HpsogaState;

    fn name(&self) -> &str {
        "HPSOGA"
    }

    /// The `Debug` form: every setting.
    fn description(&self) -> String {
        format!("{self:?}")
    }

    fn validate(&self, termination: &Termination) -> Result<()> {
        Hpsoga::validate(self)?;
        let has_length = termination.get_max_iterations().is_some()
            || termination.get_max_evaluations().is_some();
        if self.schedule != HybridSchedule::Constant && !has_length {
            return Err(crate::Error::setting(
                "schedule",
                format!("{:?}", self.schedule),
                "a termination with max_iterations or max_evaluations to schedule over",
            ));
        }
        self.swarm.check_schedule(termination)
    }

    fn population_size(&self) -> usize {
        self.population
    }

    /// Steps 1 and 2: the initial positions are the run's; velocities are
    /// drawn here.
    fn start(&self, ctx: &mut Context<'_>, initial: &Population) -> HpsogaState {
        let (m, dim) = (initial.len(), ctx.bounds.dimension());
        // With P = 0 no particle ever takes a swarm move: no velocity is
        // drawn, and the run is exactly the genetic algorithm's (tested).
        let draw_velocities =
            self.hybrid_probability > 0.0 || self.schedule != HybridSchedule::Constant;
        HpsogaState {
            swarm: Swarm::start(&self.swarm, ctx, initial, draw_velocities),
            genetic: GeneticState::new(m, dim),
            children: vec![0.0; m * dim],
            swarm_side: Vec::with_capacity(m),
            genetic_side: Vec::with_capacity(m),
        }
    }

    fn ask(&self, s: &mut HpsogaState, ctx: &mut Context<'_>) {
        let (m, dim) = (s.swarm.evals.len(), ctx.bounds.dimension());
        let sw = &mut s.swarm;
        // Step 3: split by the hybrid probability.
        s.swarm_side.clear();
        s.genetic_side.clear();
        // With P = 0 or 1 the split is certain and draws nothing, so that
        // the hybrid is then exactly its one half (tested).
        let p = self
            .schedule
            .probability(self.hybrid_probability, ctx.progress.unwrap_or(0.0));
        for i in 0..m {
            let swarm = match p {
                p if p >= 1.0 => true,
                p if p <= 0.0 => false,
                p => ctx.rng.random::<f64>() < p,
            };
            if swarm {
                s.swarm_side.push(i);
            } else {
                s.genetic_side.push(i);
            }
        }
        let gbest = ctx.best_point;

        // Step 5 reads the genetic side's current positions, which step 4
        // does not touch, so the order of the two is free; the genetic side
        // breeds first into a separate buffer.
        let (positions, evaluations) = match self.breed_from {
            BreedFrom::Positions => (&sw.x, &sw.evals),
            BreedFrom::PersonalBests => (&sw.pbest, &sw.pbest_eval),
        };
        let parents = Parents {
            positions,
            evaluations,
            pool: &s.genetic_side,
            best: gbest,
            neighbours: match self.mating {
                Mating::GeneticSide => None,
                Mating::Neighbours { radius } => Some(radius),
            },
        };
        s.genetic.breed(
            &self.genetic,
            ctx.ranking,
            ctx.bounds,
            &parents,
            &s.genetic_side,
            &mut s.children,
            ctx.rng,
        );

        // Step 4: the swarm side moves.
        let coef = self.swarm.coefficients(ctx.progress.unwrap_or(0.0));
        let mut leaders = Vec::new();
        sw.leaders(self.swarm.topology, ctx.ranking, &mut leaders);
        for &i in &s.swarm_side {
            let r = i * dim..(i + 1) * dim;
            self.swarm.step(
                coef,
                &mut sw.x[r.clone()],
                &mut sw.v[r.clone()],
                &sw.pbest[r],
                Swarm::leader(&sw.pbest, dim, leaders[i], gbest),
                ctx.bounds,
                &sw.vmax,
                ctx.rng,
            );
        }
        for &i in &s.genetic_side {
            let r = i * dim..(i + 1) * dim;
            self.velocity_after_ga.apply(
                &mut sw.v[r.clone()],
                &sw.x[r.clone()],
                &s.children[r.clone()],
                &sw.vmax,
            );
            sw.x[r.clone()].copy_from_slice(&s.children[r]);
        }
    }

    fn candidates<'s>(&self, s: &'s HpsogaState) -> &'s [f64] {
        &s.swarm.x
    }

    fn tell(&self, s: &mut HpsogaState, ctx: &mut Context<'_>, evaluations: &[Evaluation]) {
        s.genetic
            .commit(&self.genetic, ctx.ranking, &s.genetic_side, evaluations);
        // Personal bests survive the genetic step: a child is a new position
        // of its particle, kept as its best only if better. Step 6 is the
        // run's best point; step 7 its termination.
        s.swarm.tell(ctx.ranking, evaluations);
    }

    fn population<'s>(&self, s: &'s HpsogaState) -> PopulationView<'s> {
        s.swarm.view()
    }

    fn memory<'s>(&self, s: &'s HpsogaState) -> PopulationView<'s> {
        s.swarm.memory()
    }

    fn state_fits(&self, s: &HpsogaState, bounds: &Bounds) -> bool {
        let (m, dim) = (self.population, bounds.dimension());
        s.swarm.fits(&self.swarm, m, bounds)
            && s.genetic.fits(m, dim)
            && s.children.len() == m.saturating_mul(dim)
            && s.swarm_side.iter().chain(&s.genetic_side).all(|&i| i < m)
    }

    fn takes_migrants(&self) -> bool {
        true
    }

    fn replace(&self, s: &mut HpsogaState, slot: usize, point: &[f64], evaluation: Evaluation) {
        s.swarm.replace(slot, point, evaluation);
        s.genetic.forget(slot);
    }
}
