use crate::engine::{Context, Engine};
use crate::error::{Error, Result};
use crate::operators::Mutation;
use crate::population::{Population, PopulationView};
use crate::problem::{Bounds, Evaluation};
use crate::termination::Termination;

use super::check_population;
use super::genetic::{GeneticState, GeneticStep, Parents};

/// A real-coded genetic algorithm: the paper's Section V, step 5, or
/// Deb's operators.
///
/// Each generation keeps the `elites` best individuals unchanged (they are
/// not evaluated again) and fills the rest of the population with
/// children of the [`GeneticStep`]: two parents chosen by its
/// [`Selection`](crate::operators::Selection), crossed with probability Pr,
/// each child then mutated with probability Pm.
///
/// Defaults: 40 individuals, 2 elites and [`GeneticStep::deb`]: a binary
/// tournament, simulated binary crossover (eta = 15, Pr = 0.9) and
/// polynomial mutation (eta = 20) of every child, one move in 20 drawn
/// with index 1 instead ([`Mutation::polynomial_with_jumps`]). Without
/// those long moves, a generation's children stay near their parents in
/// every coordinate, and once the population agrees on a coordinate it
/// cannot leave that basin: on the shifted 30-D Weierstrass function the
/// median error was 66 times the unshifted one; with them it is 1.14
/// times, and the rotated suite gets better on five of its seven
/// functions at 30 dimensions and six at 10
/// (`docs/measurements/benchmarks.md`, the shift check). The paper's own operators
/// ([`Ga::paper`]: roulette, arithmetic crossover, the acceleration
/// mutation towards the best) only ever contract the population: every
/// child lies between its parents or closer to the best. On the formation
/// problem, where almost every uniform initial point stops early, the
/// population then collapses within 100 generations onto the one initial
/// point that flies to the end; Deb's operators keep the spread and move
/// on (`docs/measurements/benchmarks.md`). Inside the hybrid the swarm side supplies the
/// exploration the paper's operators lack.
///
/// ```
/// use hpsoga::{Ga, Optimizer, Termination, testfns::Rastrigin};
///
/// let report = Ga::new().minimize(&Rastrigin::new(5)?, &Termination::new().max_evaluations(40_000), 3)?;
/// assert!(report.best.objective < 1e-2);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[must_use]
pub struct Ga {
    /// Number of individuals (at least 2).
    pub population: usize,
    /// Number of best individuals copied unchanged into the next
    /// generation (below the population).
    pub elites: usize,
    /// Selection, crossover and mutation.
    pub genetic: GeneticStep,
}

impl Default for Ga {
    fn default() -> Self {
        Ga {
            population: 40,
            elites: 2,
            genetic: GeneticStep::deb().mutation(Mutation::polynomial_with_jumps(20.0)),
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
    /// and the Section VI mutation (rho = 1, beta = 0.2), 400 individuals,
    /// 2 elites (the paper's GA side has none of its own, but a GA without
    /// elites loses its best between generations). Run it with
    /// [`Ranking::Penalty`](crate::Ranking::Penalty) for the paper's
    /// eq. (22).
    pub fn paper() -> Self {
        Ga::new().population(400).genetic(GeneticStep::paper())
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

    /// Selection, crossover and mutation.
    pub fn genetic(mut self, genetic: GeneticStep) -> Self {
        self.genetic = genetic;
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
                "population",
                format!("{} with {} elites", self.population, self.elites),
                "more individuals than elites (Ga::elites sets them, 2 by default)",
            ));
        }
        self.genetic.validate()
    }
}

/// The state of a [`Ga`] run.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct GaState {
    dim: usize,
    x: Vec<f64>,
    evals: Vec<Evaluation>,
    next: Vec<f64>,
    next_evals: Vec<Evaluation>,
    genetic: GeneticState,
    everyone: Vec<usize>,
    children: Vec<usize>,
    order: Vec<usize>,
}

impl Engine for Ga {
    type State = GaState;

    fn name(&self) -> &str {
        "GA"
    }

    /// The `Debug` form: every setting.
    fn description(&self) -> String {
        format!("{self:?}")
    }

    fn validate(&self, _: &Termination) -> Result<()> {
        Ga::validate(self)
    }

    fn population_size(&self) -> usize {
        self.population
    }

    fn start(&self, ctx: &mut Context<'_>, initial: &Population) -> GaState {
        let (m, dim) = (initial.len(), ctx.bounds.dimension());
        let everyone: Vec<usize> = (0..m).collect();
        GaState {
            dim,
            x: initial.points().to_vec(),
            evals: initial.evaluations().to_vec(),
            next: initial.points().to_vec(),
            next_evals: initial.evaluations().to_vec(),
            genetic: GeneticState::new(m, dim),
            children: (self.elites..m).collect(),
            order: everyone.clone(),
            everyone,
        }
    }

    fn ask(&self, s: &mut GaState, ctx: &mut Context<'_>) {
        let (dim, e) = (s.dim, self.elites);
        // A stable sort keeps ties in slot order, so elites are
        // deterministic.
        s.order.copy_from_slice(&s.everyone);
        let (evals, ranking) = (&s.evals, ctx.ranking);
        s.order
            .sort_by(|&a, &b| ranking.compare(&evals[a], &evals[b]));
        for (k, &i) in s.order[..e].iter().enumerate() {
            s.next[k * dim..(k + 1) * dim].copy_from_slice(&s.x[i * dim..(i + 1) * dim]);
            s.next_evals[k] = s.evals[i];
            s.genetic.carry(i, k);
        }
        let parents = Parents {
            positions: &s.x,
            evaluations: &s.evals,
            pool: &s.everyone,
            best: ctx.best_point,
            neighbours: None,
        };
        s.genetic.breed(
            &self.genetic,
            ctx.ranking,
            ctx.bounds,
            &parents,
            &s.children,
            &mut s.next,
            ctx.rng,
        );
    }

    fn candidates<'s>(&self, s: &'s GaState) -> &'s [f64] {
        &s.next[self.elites * s.dim..]
    }

    fn tell(&self, s: &mut GaState, ctx: &mut Context<'_>, evaluations: &[Evaluation]) {
        s.next_evals[self.elites..].copy_from_slice(evaluations);
        s.genetic
            .commit(&self.genetic, ctx.ranking, &s.everyone, &s.next_evals);
        std::mem::swap(&mut s.x, &mut s.next);
        std::mem::swap(&mut s.evals, &mut s.next_evals);
    }

    fn population<'s>(&self, s: &'s GaState) -> PopulationView<'s> {
        PopulationView::new(s.dim, &s.x, &s.evals)
    }

    fn state_fits(&self, s: &GaState, bounds: &Bounds) -> bool {
        let dimension = bounds.dimension();
        let (m, n) = (self.population, self.population.saturating_mul(dimension));
        s.dim == dimension
            && Population::rows_within(bounds, &s.x)
            && Population::rows_within(bounds, &s.next)
            && [s.x.len(), s.next.len()] == [n; 2]
            && [s.evals.len(), s.next_evals.len(), s.order.len()] == [m; 3]
            && s.genetic.fits(m, dimension)
            && s.everyone.iter().copied().eq(0..m)
            && s.children.iter().copied().eq(self.elites.min(m)..m)
            && s.order.iter().all(|&i| i < m)
    }

    fn takes_migrants(&self) -> bool {
        true
    }

    fn replace(&self, s: &mut GaState, slot: usize, point: &[f64], evaluation: Evaluation) {
        s.x[slot * s.dim..(slot + 1) * s.dim].copy_from_slice(point);
        s.evals[slot] = evaluation;
        s.genetic.forget(slot);
    }
}
