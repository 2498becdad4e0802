use crate::error::Result;
use crate::operators::Repair;
use crate::optimizer::{Observer, Optimizer, Report, Termination};
use crate::problem::{Evaluation, Problem};
use crate::ranking::Ranking;

use super::driver::Driver;
use super::swarm::{Inertia, SwarmMove, keep_personal_bests};
use super::{Parallelism, check_population, rng_from_seed, uniform_points};

/// Global-best particle swarm optimisation, the paper's eqs. (1)-(2) and
/// (23)-(24).
///
/// Each particle moves by `v <- k (w v + c1 r1 (p - x) + c2 r2 (g - x))`,
/// `x <- x + v`, with `r1`, `r2` uniform in [0, 1) drawn per coordinate,
/// `p` its personal best and `g` the swarm's best, both under the
/// configured [`Ranking`]. Moves are synchronous: the whole swarm moves,
/// then is evaluated as one batch.
///
/// Defaults: 40 particles, Clerc and Kennedy's constriction with
/// c1 = c2 = 2.05 (chi = 0.7298), speed clamped to half the range,
/// [`Repair::Clamp`] at the bounds, [`Ranking::Penalty`], parallel
/// evaluation when the `parallel` feature is on.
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
pub struct Pso {
    population: usize,
    swarm: SwarmMove,
    ranking: Ranking,
    parallelism: Parallelism,
}

impl Default for Pso {
    fn default() -> Self {
        Pso {
            population: 40,
            swarm: SwarmMove::default(),
            ranking: Ranking::default(),
            parallelism: Parallelism::default(),
        }
    }
}

impl Pso {
    /// The default settings.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of particles (at least 2).
    pub fn population(mut self, n: usize) -> Self {
        self.population = n;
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

    /// The inertia rule.
    pub fn inertia(mut self, inertia: Inertia) -> Self {
        self.swarm.inertia = inertia;
        self
    }

    /// Largest speed along a coordinate, as a fraction of its range (> 0).
    pub fn velocity_clamp(mut self, fraction: f64) -> Self {
        self.swarm.velocity_clamp = fraction;
        self
    }

    /// What happens at the bounds.
    pub fn repair(mut self, repair: Repair) -> Self {
        self.swarm.repair = repair;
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
        self.swarm.validate()
    }
}

impl Optimizer for Pso {
    fn name(&self) -> &str {
        "PSO"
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

        let mut x = vec![0.0; m * dim];
        let mut v = vec![0.0; m * dim];
        uniform_points(&bounds, &mut x, &mut rng);
        self.swarm.initial_velocities(&mut v, &vmax, &mut rng);
        let mut evals = vec![Evaluation::WORST; m];
        driver.evaluate(&x, &mut evals);
        let mut pbest = x.clone();
        let mut pbest_eval = evals.clone();
        if let Some(reason) = driver.end_iteration(&evals) {
            return Ok(driver.finish(reason));
        }

        loop {
            let coef = self
                .swarm
                .coefficients(driver.fraction_done().unwrap_or(0.0));
            // The driver's best is the best personal best: both are updated
            // with the same ranking from the same evaluations.
            let gbest = driver.best_point();
            for ((xi, vi), pi) in x
                .chunks_exact_mut(dim)
                .zip(v.chunks_exact_mut(dim))
                .zip(pbest.chunks_exact(dim))
            {
                self.swarm
                    .step(coef, xi, vi, pi, gbest, &bounds, &vmax, &mut rng);
            }
            driver.evaluate(&x, &mut evals);
            keep_personal_bests(self.ranking, &x, &evals, &mut pbest, &mut pbest_eval);
            if let Some(reason) = driver.end_iteration(&evals) {
                return Ok(driver.finish(reason));
            }
        }
    }
}
