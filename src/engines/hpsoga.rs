use rand::RngExt;

use crate::error::{Result, check_probability};
use crate::operators::{AccelerationMutation, Crossover, Repair, Selection};
use crate::optimizer::{Observer, Optimizer, Report, Termination};
use crate::problem::{Evaluation, Problem};
use crate::ranking::Ranking;

use super::driver::Driver;
use super::genetic::{GeneticState, GeneticStep, Parents};
use super::swarm::{Inertia, SwarmMove, keep_personal_bests};
use super::{Parallelism, check_population, rng_from_seed, uniform_points};

/// What velocity a particle carries after the genetic step has replaced
/// its position. The paper does not say; see `docs/paper-notes.md`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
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
    /// dimensions (`docs/paper-notes.md`).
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
/// Defaults: 40 particles, P = 0.5, the swarm move of [`Pso`](super::Pso)
/// and the genetic step of [`Ga`](super::Ga), [`VelocityAfterGa::Displacement`].
/// [`Hpsoga::paper`] gives the settings of the paper's Section VI.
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
pub struct Hpsoga {
    population: usize,
    hybrid_probability: f64,
    swarm: SwarmMove,
    genetic: GeneticStep,
    velocity_after_ga: VelocityAfterGa,
    ranking: Ranking,
    parallelism: Parallelism,
}

impl Default for Hpsoga {
    fn default() -> Self {
        Hpsoga {
            population: 40,
            hybrid_probability: 0.5,
            swarm: SwarmMove::default(),
            genetic: GeneticStep::default(),
            velocity_after_ga: VelocityAfterGa::default(),
            ranking: Ranking::default(),
            parallelism: Parallelism::default(),
        }
    }
}

impl Hpsoga {
    /// The default settings.
    pub fn new() -> Self {
        Self::default()
    }

    /// The settings of the paper's Section VI: M = 400, P = 0.5,
    /// c1 = c2 = 2.01, inertia from 0.8 falling linearly to 0.4 (the
    /// paper's "initial value of w = 0.8"; the end value is Shi and
    /// Eberhart's), roulette selection with the reciprocal fitness,
    /// Pr = 0.9, Pm = 0.05, rho = 1 and beta = 0.2.
    pub fn paper() -> Self {
        Hpsoga::new()
            .population(400)
            .hybrid_probability(0.5)
            .c1(2.01)
            .c2(2.01)
            .inertia(Inertia::LinearDecreasing {
                start: 0.8,
                end: 0.4,
            })
            .selection(Selection::paper())
            .crossover_probability(0.9)
            .mutation_probability(0.05)
            .mutation(AccelerationMutation::section_vi())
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

    /// Cognitive coefficient c1 (>= 0).
    pub fn c1(mut self, c1: f64) -> Self {
        self.swarm.c1 = c1;
        self
    }

    /// Social coefficient c2 (>= 0).
    pub fn c2(mut self, c2: f64) -> Self {
        self.swarm.c2 = c2;
        self
    }

    /// The inertia rule of the swarm move.
    pub fn inertia(mut self, inertia: Inertia) -> Self {
        self.swarm.inertia = inertia;
        self
    }

    /// Largest speed along a coordinate, as a fraction of its range (> 0).
    pub fn velocity_clamp(mut self, fraction: f64) -> Self {
        self.swarm.velocity_clamp = fraction;
        self
    }

    /// What happens at the bounds, for both moves.
    pub fn repair(mut self, repair: Repair) -> Self {
        self.swarm.repair = repair;
        self.genetic.repair = repair;
        self
    }

    /// How the genetic side chooses parents.
    pub fn selection(mut self, selection: Selection) -> Self {
        self.genetic.selection = selection;
        self
    }

    /// Which crossover pairs of parents go through.
    pub fn crossover(mut self, crossover: Crossover) -> Self {
        self.genetic.crossover = crossover;
        self
    }

    /// Probability Pr that a pair of parents is crossed (else copied).
    pub fn crossover_probability(mut self, p: f64) -> Self {
        self.genetic.crossover_probability = p;
        self
    }

    /// Probability Pm that a child is mutated.
    pub fn mutation_probability(mut self, p: f64) -> Self {
        self.genetic.mutation_probability = p;
        self
    }

    /// The mutation's weights.
    pub fn mutation(mut self, mutation: AccelerationMutation) -> Self {
        self.genetic.mutation = mutation;
        self
    }

    /// The velocity of a particle after the genetic step.
    pub fn velocity_after_ga(mut self, rule: VelocityAfterGa) -> Self {
        self.velocity_after_ga = rule;
        self
    }

    /// How evaluations compare.
    pub fn ranking(mut self, ranking: Ranking) -> Self {
        self.ranking = ranking;
        self
    }

    /// Where populations are evaluated (results are identical either
    /// way).
    pub fn parallelism(mut self, parallelism: Parallelism) -> Self {
        self.parallelism = parallelism;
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
        self.swarm.validate()?;
        self.genetic.validate()
    }
}

impl Optimizer for Hpsoga {
    fn name(&self) -> &str {
        "HPSOGA"
    }

    fn minimize_observed(
        &self,
        problem: &dyn Problem,
        termination: &Termination,
        seed: u64,
        observer: &mut dyn Observer,
    ) -> Result<Report> {
        self.validate()?;
        let mut driver = Driver::new(
            problem,
            self.ranking,
            termination,
            observer,
            self.parallelism,
        )?;
        self.swarm
            .check_schedule(driver.fraction_done().is_some())?;
        let bounds = problem.bounds().clone();
        let (m, dim) = (self.population, bounds.dimension());
        let mut rng = rng_from_seed(seed);
        let vmax = self.swarm.max_speeds(&bounds);

        // Step 1: random positions and velocities.
        let mut x = vec![0.0; m * dim];
        let mut v = vec![0.0; m * dim];
        uniform_points(&bounds, &mut x, &mut rng);
        // With P = 0 no particle ever takes a swarm move: no velocity is
        // drawn, and the run is exactly the genetic algorithm's (tested).
        if self.hybrid_probability > 0.0 {
            self.swarm.initial_velocities(&mut v, &vmax, &mut rng);
        }
        // Step 2: evaluate, take the best as the global best.
        let mut evals = vec![Evaluation::WORST; m];
        driver.evaluate(&x, &mut evals);
        let mut pbest = x.clone();
        let mut pbest_eval = evals.clone();
        if let Some(reason) = driver.end_iteration(&evals) {
            return Ok(driver.finish(reason));
        }

        let mut state = GeneticState::new(m, dim);
        let mut children = vec![0.0; m * dim];
        let mut swarm_side = Vec::with_capacity(m);
        let mut genetic_side = Vec::with_capacity(m);
        loop {
            // Step 3: split by the hybrid probability.
            swarm_side.clear();
            genetic_side.clear();
            // With P = 0 or 1 the split is certain and draws nothing, so
            // that the hybrid is then exactly its one half (tested).
            for i in 0..m {
                let swarm = match self.hybrid_probability {
                    p if p >= 1.0 => true,
                    p if p <= 0.0 => false,
                    p => rng.random::<f64>() < p,
                };
                if swarm {
                    swarm_side.push(i);
                } else {
                    genetic_side.push(i);
                }
            }
            let gbest = driver.best_point();

            // Step 5 reads the genetic side's current positions, which
            // step 4 does not touch, so the order of the two is free; the
            // genetic side breeds first into a separate buffer.
            let parents = Parents {
                positions: &x,
                evaluations: &evals,
                pool: &genetic_side,
                best: gbest,
            };
            state.breed(
                &self.genetic,
                self.ranking,
                &bounds,
                &parents,
                &genetic_side,
                &mut children,
                &mut rng,
            );

            // Step 4: the swarm side moves.
            let coef = self
                .swarm
                .coefficients(driver.fraction_done().unwrap_or(0.0));
            for &i in &swarm_side {
                let r = i * dim..(i + 1) * dim;
                self.swarm.step(
                    coef,
                    &mut x[r.clone()],
                    &mut v[r.clone()],
                    &pbest[r],
                    gbest,
                    &bounds,
                    &vmax,
                    &mut rng,
                );
            }
            for &i in &genetic_side {
                let r = i * dim..(i + 1) * dim;
                self.velocity_after_ga.apply(
                    &mut v[r.clone()],
                    &x[r.clone()],
                    &children[r.clone()],
                    &vmax,
                );
                x[r.clone()].copy_from_slice(&children[r]);
            }

            driver.evaluate(&x, &mut evals);
            state.commit(&self.genetic, self.ranking, &genetic_side, &evals);
            // Personal bests survive the genetic step: a child is a new
            // position of its particle, kept as its best only if better.
            keep_personal_bests(self.ranking, &x, &evals, &mut pbest, &mut pbest_eval);
            // Step 6 is the driver's best point; step 7 the termination.
            if let Some(reason) = driver.end_iteration(&evals) {
                return Ok(driver.finish(reason));
            }
        }
    }
}
