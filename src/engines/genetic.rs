//! The genetic step of Section V, step 5 (selection, arithmetic crossover,
//! acceleration mutation), shared by [`Ga`](super::Ga) and
//! [`Hpsoga`](super::Hpsoga).

use rand::RngExt;

use crate::engine::SearchRng;
use crate::error::{Result, check_probability};
use std::sync::Arc;

use crate::operators::{
    AccelerationMutation, Crossover, CrossoverBox, CrossoverOperator, CrossoverPair, Mutant,
    Mutation, MutationBox, MutationOperator, Repair, RepairBox, RepairOperator, Selection,
    SelectionBox, SelectionOperator, SelectionPool,
};
use crate::problem::{Bounds, Evaluation};
use crate::ranking::Ranking;

/// The settings of the genetic step of Section V, step 5: parents chosen
/// by the [`Selection`], crossed with probability Pr, each child mutated
/// with probability Pm by the acceleration mutation (eqs. 27-28).
///
/// A value shared by [`Ga`](crate::Ga) and [`Hpsoga`](crate::Hpsoga).
/// Checked when a run starts.
///
/// Defaults: the paper's Pr = 0.9 and Pm = 0.05 with its arithmetic
/// crossover and Section V mutation, a binary tournament,
/// [`Repair::Clamp`]. ([`Ga`](crate::Ga) starts from stronger settings
/// of its own, see there.)
///
/// ```
/// use hpsoga::{GeneticStep, Hpsoga};
/// use hpsoga::operators::{Crossover, Selection};
///
/// let step = GeneticStep::new()
///     .selection(Selection::paper())
///     .crossover(Crossover::Blend { alpha: 0.5 })
///     .mutation_probability(0.1);
/// let hybrid = Hpsoga::new().genetic(step);
/// assert_eq!(hybrid.genetic.mutation_probability, 0.1);
/// assert_eq!(hybrid.genetic.get_selection().description(), "Roulette(Reciprocal)");
/// ```
///
/// Every operator may be one of one's own: see
/// [`SelectionOperator`], [`CrossoverOperator`], [`MutationOperator`] and
/// [`RepairOperator`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[must_use]
pub struct GeneticStep {
    /// How parents are chosen ([`selection`](Self::selection) sets it).
    selection: SelectionBox,
    /// Which crossover pairs of parents go through
    /// ([`crossover`](Self::crossover) sets it).
    crossover: CrossoverBox,
    /// Probability Pr that a pair of parents is crossed (else copied).
    pub crossover_probability: f64,
    /// Probability Pm that a child is mutated.
    pub mutation_probability: f64,
    /// The mutation applied to a child chosen for it
    /// ([`mutation`](Self::mutation) sets it).
    mutation: MutationBox,
    /// What happens at the bounds after a crossover or a mutation
    /// ([`repair`](Self::repair) sets it).
    repair: RepairBox,
}

impl GeneticStep {
    /// The paper's Section VI: roulette with the reciprocal fitness,
    /// arithmetic crossover (eqs. 25-26) with Pr = 0.9, Pm = 0.05, and the
    /// Section VI mutation (rho = 1, beta = 0.2).
    pub fn paper() -> Self {
        GeneticStep::new()
            .selection(Selection::paper())
            .crossover(Crossover::Arithmetic)
            .crossover_probability(0.9)
            .mutation_probability(0.05)
            .mutation(AccelerationMutation::section_vi())
    }

    /// The default step.
    pub fn new() -> Self {
        Self::default()
    }

    /// How parents are chosen: one of the crate's ([`Selection`]) or one
    /// of one's own ([`SelectionOperator`]).
    pub fn selection(mut self, selection: impl SelectionOperator) -> Self {
        self.selection = SelectionBox::new(Arc::new(selection));
        self
    }

    /// The selection.
    pub fn get_selection(&self) -> &dyn SelectionOperator {
        self.selection.get()
    }

    /// Which crossover pairs of parents go through: one of the crate's
    /// ([`Crossover`]) or one of one's own ([`CrossoverOperator`]).
    pub fn crossover(mut self, crossover: impl CrossoverOperator) -> Self {
        self.crossover = CrossoverBox::new(Arc::new(crossover));
        self
    }

    /// The crossover.
    pub fn get_crossover(&self) -> &dyn CrossoverOperator {
        self.crossover.get()
    }

    /// Probability Pr that a pair of parents is crossed (else copied).
    pub fn crossover_probability(mut self, p: f64) -> Self {
        self.crossover_probability = p;
        self
    }

    /// Probability Pm that a child is mutated.
    pub fn mutation_probability(mut self, p: f64) -> Self {
        self.mutation_probability = p;
        self
    }

    /// The mutation applied to a child chosen for it: one of the crate's
    /// ([`Mutation`], or an [`AccelerationMutation`] on its own) or one of
    /// one's own ([`MutationOperator`]).
    pub fn mutation(mut self, mutation: impl MutationOperator) -> Self {
        self.mutation = MutationBox::new(Arc::new(mutation));
        self
    }

    /// The mutation.
    pub fn get_mutation(&self) -> &dyn MutationOperator {
        self.mutation.get()
    }

    /// Deb's operators for real-coded GAs, as NSGA-II and pymoo use them:
    /// simulated binary crossover (eta = 15) with Pr = 0.9, and polynomial
    /// mutation (eta = 20, one coordinate in `dimension` on average)
    /// applied to every child; a binary tournament. [`Ga`](crate::Ga)'s
    /// default is this step with one move in 20 a long one
    /// ([`Mutation::polynomial_with_jumps`]).
    pub fn deb() -> Self {
        GeneticStep::new()
            .selection(Selection::Tournament { size: 2 })
            .crossover(Crossover::SimulatedBinary { eta: 15.0 })
            .crossover_probability(0.9)
            .mutation_probability(1.0)
            .mutation(Mutation::polynomial(20.0))
    }

    /// What happens at the bounds: one of the crate's ([`Repair`]) or one
    /// of one's own ([`RepairOperator`]).
    pub fn repair(mut self, repair: impl RepairOperator) -> Self {
        self.repair = RepairBox::new(Arc::new(repair));
        self
    }

    /// The repair.
    pub fn get_repair(&self) -> &dyn RepairOperator {
        self.repair.get()
    }
}

impl Default for GeneticStep {
    fn default() -> Self {
        GeneticStep {
            selection: SelectionBox::own(Selection::default()),
            crossover: CrossoverBox::own(Crossover::Arithmetic),
            crossover_probability: 0.9,
            mutation_probability: 0.05,
            mutation: MutationBox::own(Mutation::Acceleration(AccelerationMutation::section_v())),
            repair: RepairBox::own(Repair::Clamp),
        }
    }
}

impl GeneticStep {
    /// Checks every setting.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`](crate::Error::InvalidSetting) naming the
    /// first bad one.
    pub fn validate(&self) -> Result<()> {
        self.selection.get().validate()?;
        check_probability("crossover_probability", self.crossover_probability)?;
        self.crossover.get().validate()?;
        check_probability("mutation_probability", self.mutation_probability)?;
        self.mutation.get().validate()?;
        self.repair.get().validate()
    }
}

/// Per-slot memory of the genetic step: the mutation's step memory, and
/// what its acceleration term needs to know after evaluation.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct GeneticState {
    dim: usize,
    /// Step memory `s` of eq. (27), one row per slot.
    pub(crate) memory: Vec<f64>,
    next_memory: Vec<f64>,
    delta: Vec<f64>,
    mutated: Vec<bool>,
    parent_eval: Vec<Evaluation>,
    pool_evals: Vec<Evaluation>,
    /// The selection's work between its `prepare` and its picks.
    selection_scratch: Vec<f64>,
    /// A pair's neighbourhood, its evaluations and its selection's work:
    /// rebuilt for every pair, so not kept in a checkpoint.
    #[cfg_attr(feature = "serde", serde(skip))]
    near: Neighbourhood,
    spare: Vec<f64>,
    uniforms: Vec<f64>,
}

/// The slots around one pair of children, when parents are drawn from
/// there.
#[derive(Debug, Clone, Default)]
struct Neighbourhood {
    slots: Vec<usize>,
    evaluations: Vec<Evaluation>,
    scratch: Vec<f64>,
}

impl Neighbourhood {
    /// The slots within `radius` places of each of `pair` on a ring of
    /// `evaluations.len()` slots, with their evaluations.
    fn gather(&mut self, pair: &[usize], radius: usize, evaluations: &[Evaluation]) {
        let m = evaluations.len();
        let radius = radius.min(m / 2);
        self.slots.clear();
        for &t in pair {
            self.slots
                .extend((0..=2 * radius).map(|k| (t + m - radius + k) % m));
        }
        self.evaluations.clear();
        self.evaluations
            .extend(self.slots.iter().map(|&i| evaluations[i]));
    }
}

/// What a generation is bred from.
pub(crate) struct Parents<'a> {
    /// The whole population, one row per slot.
    pub(crate) positions: &'a [f64],
    /// Its evaluations.
    pub(crate) evaluations: &'a [Evaluation],
    /// The slots that may be chosen as parents.
    pub(crate) pool: &'a [usize],
    /// The best point so far, the target of the mutation.
    pub(crate) best: &'a [f64],
    /// With a radius, each pair's parents are drawn instead from the slots
    /// within it of either child's slot, on the ring of all slots.
    pub(crate) neighbours: Option<usize>,
}

impl GeneticState {
    pub(crate) fn new(slots: usize, dim: usize) -> Self {
        GeneticState {
            dim,
            memory: vec![0.0; slots * dim],
            next_memory: vec![0.0; slots * dim],
            delta: vec![0.0; slots * dim],
            mutated: vec![false; slots],
            parent_eval: vec![Evaluation::WORST; slots],
            pool_evals: Vec::with_capacity(slots),
            selection_scratch: Vec::with_capacity(2 * slots),
            near: Neighbourhood::default(),
            spare: vec![0.0; dim],
            uniforms: Vec::with_capacity(2 * dim),
        }
    }

    fn row(dim: usize, i: usize) -> std::ops::Range<usize> {
        i * dim..(i + 1) * dim
    }

    /// The rows of `children` for one pair of targets (the spare row stands
    /// in for a missing second target).
    fn child_rows<'c>(
        children: &'c mut [f64],
        spare: &'c mut [f64],
        dim: usize,
        pair: &[usize],
    ) -> (&'c mut [f64], &'c mut [f64]) {
        let t0 = pair[0];
        match pair.get(1) {
            Some(&t1) => {
                let (lo, hi) = (t0.min(t1), t0.max(t1));
                let (head, tail) = children.split_at_mut(hi * dim);
                let (r_lo, r_hi) = (&mut head[lo * dim..(lo + 1) * dim], &mut tail[..dim]);
                if t0 < t1 { (r_lo, r_hi) } else { (r_hi, r_lo) }
            }
            None => (&mut children[t0 * dim..(t0 + 1) * dim], spare),
        }
    }

    /// Breeds one child into each row of `children` named by `targets`.
    ///
    /// Children are made in pairs from two parents drawn from the pool:
    /// with probability Pr by arithmetic crossover (eqs. 25-26), otherwise as
    /// copies. Each child then mutates with probability Pm (eq. 27). A child
    /// inherits the step memory of the parent it is closest to (the `P1` of
    /// its equation) and is compared with that parent's evaluation to decide
    /// the acceleration term of eq. (28).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn breed(
        &mut self,
        step: &GeneticStep,
        ranking: Ranking,
        bounds: &Bounds,
        parents: &Parents<'_>,
        targets: &[usize],
        children: &mut [f64],
        rng: &mut SearchRng,
    ) {
        let dim = self.dim;
        if parents.pool.is_empty() {
            return;
        }
        let selection = step.selection.get();
        // Mating anywhere prepares one pool, the whole of it, for the
        // generation; mating within neighbourhoods prepares each pair's.
        self.pool_evals.clear();
        if parents.neighbours.is_none() {
            self.pool_evals
                .extend(parents.pool.iter().map(|&i| parents.evaluations[i]));
            let whole = SelectionPool {
                evaluations: &self.pool_evals,
                ranking,
            };
            selection.prepare(whole, &mut self.selection_scratch);
        }
        let pool = SelectionPool {
            evaluations: &self.pool_evals,
            ranking,
        };
        let last = parents.pool.len() - 1;
        let scratch = &self.selection_scratch;

        for pair in targets.chunks(2) {
            let (a, b) = match parents.neighbours {
                None => (
                    parents.pool[selection.pick(pool, scratch, rng).min(last)],
                    parents.pool[selection.pick(pool, scratch, rng).min(last)],
                ),
                Some(radius) => {
                    let near = &mut self.near;
                    near.gather(pair, radius, parents.evaluations);
                    let local = SelectionPool {
                        evaluations: &near.evaluations,
                        ranking,
                    };
                    selection.prepare(local, &mut near.scratch);
                    let last = near.slots.len() - 1;
                    (
                        near.slots[selection.pick(local, &near.scratch, rng).min(last)],
                        near.slots[selection.pick(local, &near.scratch, rng).min(last)],
                    )
                }
            };
            let cross = rng.random::<f64>() < step.crossover_probability;
            let (pa, pb) = (
                &parents.positions[Self::row(dim, a)],
                &parents.positions[Self::row(dim, b)],
            );
            // Children go to the target rows; an odd last target takes the
            // first child only, the second goes to a spare row.
            let (c0, c1) = Self::child_rows(children, &mut self.spare, dim, pair);
            if cross {
                step.crossover.get().cross(
                    CrossoverPair {
                        parents: [pa, pb],
                        children: [&mut *c0, &mut *c1],
                        bounds,
                        scratch: &mut self.uniforms,
                    },
                    rng,
                );
                // The identity on children inside the bounds (the crate's
                // crossovers keep them there); a user's may leave them.
                step.repair.apply_all(c0, bounds.lower(), bounds.upper());
                step.repair.apply_all(c1, bounds.lower(), bounds.upper());
            } else {
                c0.copy_from_slice(pa);
                c1.copy_from_slice(pb);
            }
            for (&t, parent) in pair.iter().zip([a, b]) {
                self.next_memory[Self::row(dim, t)]
                    .copy_from_slice(&self.memory[Self::row(dim, parent)]);
                self.parent_eval[t] = parents.evaluations[parent];
                let mutate = rng.random::<f64>() < step.mutation_probability;
                self.mutated[t] = mutate;
                if mutate {
                    let child = &mut children[Self::row(dim, t)];
                    step.mutation.get().mutate(
                        Mutant {
                            child: &mut *child,
                            best: parents.best,
                            memory: &self.next_memory[Self::row(dim, t)],
                            delta: &mut self.delta[Self::row(dim, t)],
                            bounds,
                        },
                        rng,
                    );
                    // The identity on a child inside the bounds (the
                    // polynomial mutation keeps it there).
                    step.repair.apply_all(child, bounds.lower(), bounds.upper());
                }
            }
        }
    }

    /// After the children of `targets` are evaluated: applies the memory
    /// update of eqs. (27)-(28) and makes the children's memory current.
    pub(crate) fn commit(
        &mut self,
        step: &GeneticStep,
        ranking: Ranking,
        targets: &[usize],
        evaluations: &[Evaluation],
    ) {
        let dim = self.dim;
        for &t in targets {
            let r = Self::row(dim, t);
            if self.mutated[t] {
                let improved = ranking.is_better(&evaluations[t], &self.parent_eval[t]);
                step.mutation.get().remember(
                    &mut self.next_memory[r.clone()],
                    &self.delta[r.clone()],
                    improved,
                );
            }
            self.memory[r.clone()].copy_from_slice(&self.next_memory[r]);
        }
    }

    /// Whether the state is one of `slots` slots of `dim` coordinates,
    /// its step memories finite.
    pub(crate) fn fits(&self, slots: usize, dim: usize) -> bool {
        let n = slots.saturating_mul(dim);
        self.dim == dim
            && [self.memory.len(), self.next_memory.len(), self.delta.len()] == [n; 3]
            && self.mutated.len() == slots
            && self.parent_eval.len() == slots
            && self.spare.len() == dim
            && (self
                .memory
                .iter()
                .chain(&self.next_memory)
                .chain(&self.delta))
            .all(|v| v.is_finite())
    }

    /// Forgets the step memory of slot `slot` (a migrant took its place).
    pub(crate) fn forget(&mut self, slot: usize) {
        let r = Self::row(self.dim, slot);
        self.memory[r.clone()].fill(0.0);
        self.next_memory[r].fill(0.0);
        self.mutated[slot] = false;
    }

    /// Moves the memory of slot `from` to slot `to` of the next generation
    /// (for an elite copied unchanged).
    pub(crate) fn carry(&mut self, from: usize, to: usize) {
        let dim = self.dim;
        let src = Self::row(dim, from);
        let (m, n) = (&self.memory, &mut self.next_memory);
        n[Self::row(dim, to)].copy_from_slice(&m[src]);
        self.mutated[to] = false;
    }
}
