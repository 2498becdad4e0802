use crate::error::{Error, Result};
use crate::operators::{AccelerationMutation, Crossover, Repair, Selection};
use crate::optimizer::{Observer, Optimizer, Report, Termination};
use crate::problem::{Evaluation, Problem};
use crate::ranking::Ranking;

use super::driver::Driver;
use super::genetic::{GeneticState, GeneticStep, Parents};
use super::{Parallelism, check_population, rng_from_seed, uniform_points};

/// A real-coded genetic algorithm, the paper's Section V, step 5.
///
/// Each generation keeps the `elites` best individuals unchanged (they are
/// not evaluated again) and fills the rest of the population with
/// children: two parents chosen by the [`Selection`], arithmetic crossover
/// (eqs. 25-26) with probability Pr, then the adaptive acceleration
/// mutation (eqs. 27-28) towards the best individual with probability Pm
/// per child.
///
/// Defaults: 40 individuals, 2 elites, binary tournament, BLX-0.6 crossover
/// with Pr = 0.9, Pm = 0.2 with [`AccelerationMutation::section_vi`],
/// [`Repair::Clamp`], [`Ranking::Penalty`]. The paper's own operators
/// ([`Ga::paper`]: roulette, arithmetic crossover, Pm = 0.05) only ever
/// contract the population towards its best, so a GA made of them alone
/// converges early, far from the optimum (on a 10-dimensional sphere it
/// stalls near 1 after 50,000 evaluations); inside the hybrid the swarm
/// side supplies the exploration they lack.
///
/// ```
/// use hpsoga::{Ga, Optimizer, Termination, testfns::Sphere};
///
/// let report = Ga::new().minimize(&Sphere::new(4)?, &Termination::new().max_iterations(300), 3)?;
/// assert!(report.best.objective < 1e-3);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Ga {
    population: usize,
    elites: usize,
    genetic: GeneticStep,
    ranking: Ranking,
    parallelism: Parallelism,
}

impl Default for Ga {
    fn default() -> Self {
        Ga {
            population: 40,
            elites: 2,
            genetic: GeneticStep {
                crossover: Crossover::Blend { alpha: 0.6 },
                mutation_probability: 0.2,
                mutation: AccelerationMutation::section_vi(),
                ..GeneticStep::default()
            },
            ranking: Ranking::default(),
            parallelism: Parallelism::default(),
        }
    }
}

impl Ga {
    /// The default settings.
    pub fn new() -> Self {
        Self::default()
    }

    /// The paper's genetic operators alone: roulette with the reciprocal
    /// fitness, arithmetic crossover (eqs. 25-26) with Pr = 0.9, Pm = 0.05
    /// and the Section VI mutation (rho = 1, beta = 0.2), 400 individuals.
    pub fn paper() -> Self {
        Ga::new()
            .population(400)
            .selection(Selection::paper())
            .crossover(Crossover::Arithmetic)
            .crossover_probability(0.9)
            .mutation_probability(0.05)
            .mutation(AccelerationMutation::section_vi())
    }

    /// Number of individuals (at least 2).
    pub fn population(mut self, n: usize) -> Self {
        self.population = n;
        self
    }

    /// Number of best individuals copied unchanged into the next
    /// generation (below the population).
    pub fn elites(mut self, n: usize) -> Self {
        self.elites = n;
        self
    }

    /// How parents are chosen.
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

    /// What happens at the bounds after a mutation.
    pub fn repair(mut self, repair: Repair) -> Self {
        self.genetic.repair = repair;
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
    /// [`Error::InvalidSetting`] naming the first bad setting.
    pub fn validate(&self) -> Result<()> {
        check_population(self.population, 2)?;
        if self.elites >= self.population {
            return Err(Error::setting(
                "elites",
                self.elites,
                "fewer elites than the population",
            ));
        }
        self.genetic.validate()
    }
}

impl Optimizer for Ga {
    fn name(&self) -> &str {
        "GA"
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
        let bounds = problem.bounds().clone();
        let (m, dim, e) = (self.population, bounds.dimension(), self.elites);
        let mut rng = rng_from_seed(seed);

        let mut x = vec![0.0; m * dim];
        uniform_points(&bounds, &mut x, &mut rng);
        let mut evals = vec![Evaluation::WORST; m];
        driver.evaluate(&x, &mut evals);
        if let Some(reason) = driver.end_iteration(&evals) {
            return Ok(driver.finish(reason));
        }

        let mut next = x.clone();
        let mut next_evals = evals.clone();
        let mut state = GeneticState::new(m, dim);
        let everyone: Vec<usize> = (0..m).collect();
        let children: Vec<usize> = (e..m).collect();
        let mut order = everyone.clone();
        loop {
            // A stable sort keeps ties in slot order, so elites are
            // deterministic.
            order.copy_from_slice(&everyone);
            order.sort_by(|&a, &b| self.ranking.compare(&evals[a], &evals[b]));
            for (k, &i) in order[..e].iter().enumerate() {
                next[k * dim..(k + 1) * dim].copy_from_slice(&x[i * dim..(i + 1) * dim]);
                next_evals[k] = evals[i];
                state.carry(i, k);
            }
            let parents = Parents {
                positions: &x,
                evaluations: &evals,
                pool: &everyone,
                best: driver.best_point(),
            };
            state.breed(
                &self.genetic,
                self.ranking,
                &bounds,
                &parents,
                &children,
                &mut next,
                &mut rng,
            );
            driver.evaluate(&next[e * dim..], &mut next_evals[e..]);
            state.commit(&self.genetic, self.ranking, &everyone, &next_evals);
            std::mem::swap(&mut x, &mut next);
            std::mem::swap(&mut evals, &mut next_evals);
            if let Some(reason) = driver.end_iteration(&evals) {
                return Ok(driver.finish(reason));
            }
        }
    }
}
