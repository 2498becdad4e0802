//! NSGA-II (Deb, Pratap, Agarwal and Meyarivan 2002), as a
//! [`FrontEngine`].

use crate::engine::SearchRng;
use crate::error::{Error, Result};
use crate::problem::Bounds;
use crate::termination::Termination;

use super::breed::{Deck, Variation, breed};

use super::dominance::{crowding_distances, nondominated_ranks};
use super::engine::{FrontContext, FrontEngine};
use super::population::Scored;
pub use super::truncation::Truncation;
use super::truncation::prune_by_neighbours;

/// NSGA-II: the elitist non-dominated sorting genetic algorithm of Deb,
/// Pratap, Agarwal and Meyarivan ("A fast and elitist multiobjective
/// genetic algorithm: NSGA-II", IEEE TEVC 6(2), 2002).
///
/// Each generation makes as many children as the population holds:
/// parents by binary tournament under the crowded comparison (the lower
/// non-domination rank wins, then the larger crowding distance), simulated
/// binary crossover (SBX) with probability `crossover_probability` and
/// index `crossover_eta`, each coordinate crossed with probability 1/2, and
/// polynomial mutation of index `mutation_eta` at a rate per coordinate of
/// `mutation_rate` (1 / dimension by default); a child equal to a member
/// or to an earlier child is bred again. Parents and children are then
/// sorted together into fronts under Deb's constrained domination, and
/// the next population is filled front by front. The last front that does
/// not fit whole is cut as `truncation` says: by default one member at a
/// time, the most crowded by its nearest neighbours first (Kukkonen and
/// Deb 2006, [`Truncation::Neighbours`]), which spreads the front evener
/// than the paper's one cut by crowding distance
/// ([`Truncation::Crowding`]). The other defaults are the paper's and
/// pymoo's: 100 members, 0.9, 15 and 20.
///
/// ```
/// use hpsoga::Termination;
/// use hpsoga::multi::{FrontRun, Hypervolume, Nsga2};
/// use hpsoga::testfns::Zdt;
///
/// let zdt1 = Zdt::new(1)?;
/// let report = FrontRun::minimize(Nsga2::new(), &zdt1, Termination::new().max_evaluations(10_000), 7)?;
/// let front = report.population.nondominated();
/// let hv = Hypervolume::new(vec![1.1, 1.1])?.compute_bounded(front.objectives());
/// // The true front's hypervolume is 1.1^2 - 1/3 = 0.8767.
/// assert!(hv > 0.8);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct Nsga2 {
    /// Members of the population, and children a generation (at least 4).
    pub population: usize,
    /// The probability that a pair of parents is crossed, in `[0, 1]`.
    pub crossover_probability: f64,
    /// SBX's distribution index (`>= 0`; larger: children nearer their
    /// parents).
    pub crossover_eta: f64,
    /// Polynomial mutation's distribution index (`>= 0`).
    pub mutation_eta: f64,
    /// The probability that a coordinate is mutated, in `[0, 1]`; `None`:
    /// 1 / dimension.
    pub mutation_rate: Option<f64>,
    /// How the front that does not fit whole is cut.
    pub truncation: Truncation,
}

impl Default for Nsga2 {
    fn default() -> Self {
        Nsga2 {
            population: 100,
            crossover_probability: 0.9,
            crossover_eta: 15.0,
            mutation_eta: 20.0,
            mutation_rate: None,
            truncation: Truncation::Neighbours,
        }
    }
}

impl Nsga2 {
    /// The variation settings, as the breeding takes them.
    fn variation(&self) -> Variation {
        Variation {
            crossover_probability: self.crossover_probability,
            crossover_eta: self.crossover_eta,
            mutation_eta: self.mutation_eta,
            mutation_rate: self.mutation_rate,
        }
    }

    /// The paper's settings (see the type).
    pub fn new() -> Self {
        Nsga2::default()
    }

    /// With `n` members.
    pub fn population(mut self, n: usize) -> Self {
        self.population = n;
        self
    }

    /// With crossover probability `p`.
    pub fn crossover_probability(mut self, p: f64) -> Self {
        self.crossover_probability = p;
        self
    }

    /// With SBX index `eta`.
    pub fn crossover_eta(mut self, eta: f64) -> Self {
        self.crossover_eta = eta;
        self
    }

    /// With polynomial mutation index `eta`.
    pub fn mutation_eta(mut self, eta: f64) -> Self {
        self.mutation_eta = eta;
        self
    }

    /// With the last front cut by `truncation`.
    pub fn truncation(mut self, truncation: Truncation) -> Self {
        self.truncation = truncation;
        self
    }

    /// With mutation rate `rate` per coordinate.
    pub fn mutation_rate(mut self, rate: f64) -> Self {
        self.mutation_rate = Some(rate);
        self
    }

    /// Ranks and crowding distances of `members`, and the indices of the
    /// best `keep` of them in the order NSGA-II fills a population: front
    /// by front, the last front cut by decreasing crowding distance.
    fn survivors(
        members: &Scored,
        keep: usize,
        truncation: Truncation,
    ) -> (Vec<usize>, Vec<usize>, Vec<f64>) {
        let m = members.objective_count();
        let n = members.len();
        let mut ranks = vec![0; n];
        let fronts = nondominated_ranks(members.objectives(), m, members.violations(), &mut ranks);
        let mut by_front = vec![Vec::new(); fronts];
        for (i, &r) in ranks.iter().enumerate() {
            by_front[r].push(i);
        }
        let mut chosen = Vec::with_capacity(keep);
        let mut crowding = vec![0.0; n];
        let mut distances = Vec::new();
        for front in by_front {
            if chosen.len() >= keep {
                break;
            }
            distances.clear();
            distances.resize(front.len(), 0.0);
            crowding_distances(members.objectives(), m, &front, &mut distances);
            for (&i, &d) in front.iter().zip(&distances) {
                crowding[i] = d;
            }
            if chosen.len() + front.len() <= keep {
                chosen.extend_from_slice(&front);
                continue;
            }
            let room = keep - chosen.len();
            match truncation {
                Truncation::Crowding => {
                    let mut order: Vec<usize> = (0..front.len()).collect();
                    order.sort_by(|&a, &b| distances[b].total_cmp(&distances[a]).then(a.cmp(&b)));
                    chosen.extend(order[..room].iter().map(|&k| front[k]));
                }
                Truncation::Pruning => {
                    // Drop the most crowded member, recompute its
                    // neighbours' distances, and again, until the rest fit.
                    let mut alive = front;
                    while alive.len() > room {
                        let worst = (0..alive.len())
                            .min_by(|&a, &b| distances[a].total_cmp(&distances[b]).then(a.cmp(&b)))
                            .unwrap_or(0);
                        alive.remove(worst);
                        distances.truncate(alive.len());
                        crowding_distances(members.objectives(), m, &alive, &mut distances);
                    }
                    for (&i, &d) in alive.iter().zip(&distances) {
                        crowding[i] = d;
                    }
                    chosen.extend_from_slice(&alive);
                }
                Truncation::Neighbours => {
                    let (alive, density) = prune_by_neighbours(members, &front, room);
                    for (&i, &d) in alive.iter().zip(&density) {
                        crowding[i] = d;
                    }
                    chosen.extend_from_slice(&alive);
                }
            }
        }
        (chosen, ranks, crowding)
    }

    fn settle(&self, members: &Scored) -> Nsga2State {
        let keep = self.population;
        let (chosen, ranks, crowding) = Nsga2::survivors(members, keep, self.truncation);
        let mut next = Scored::new(members.dimension(), members.objective_count());
        for &i in &chosen {
            next.push(
                members.point(i),
                members.objectives_of(i),
                members.violations()[i],
            );
        }
        Nsga2State {
            ranks: chosen.iter().map(|&i| ranks[i]).collect(),
            crowding: chosen.iter().map(|&i| crowding[i]).collect(),
            members: next,
            offspring: Vec::new(),
        }
    }
}

/// The state of an [`Nsga2`] run: the population with each member's rank
/// and crowding distance, and the children of the last ask.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Nsga2State {
    members: Scored,
    ranks: Vec<usize>,
    crowding: Vec<f64>,
    offspring: Vec<f64>,
}

impl Nsga2State {
    /// Each member's non-domination rank (0: not dominated).
    pub fn ranks(&self) -> &[usize] {
        &self.ranks
    }

    /// Each member's crowding distance within its front.
    pub fn crowding(&self) -> &[f64] {
        &self.crowding
    }
}

impl FrontEngine for Nsga2 {
    type State = Nsga2State;

    fn name(&self) -> &str {
        "NSGA-II"
    }

    fn validate(&self, _: &Termination) -> Result<()> {
        if self.population < 4 {
            return Err(Error::setting(
                "population",
                self.population,
                "at least 4 members",
            ));
        }
        self.variation().validate()?;
        Ok(())
    }

    fn population_size(&self) -> usize {
        self.population
    }

    fn start(&self, _: &mut FrontContext<'_>, initial: Scored) -> Nsga2State {
        self.settle(&initial)
    }

    fn ask(&self, state: &mut Nsga2State, context: &mut FrontContext<'_>) {
        let mut deck = Deck::new(state.members.len());
        let (ranks, crowding) = (&state.ranks, &state.crowding);
        // The crowded comparison: rank, then crowding distance.
        let pick = |rng: &mut SearchRng| {
            let (a, b) = deck.pair(rng);
            let better = ranks[b] < ranks[a] || (ranks[b] == ranks[a] && crowding[b] > crowding[a]);
            if better { b } else { a }
        };
        let variation = self.variation();
        breed(
            &state.members,
            context.bounds,
            variation,
            context.rng,
            pick,
            &mut state.offspring,
        );
    }

    fn candidates<'s>(&self, state: &'s Nsga2State) -> &'s [f64] {
        &state.offspring
    }

    fn tell(
        &self,
        state: &mut Nsga2State,
        _: &mut FrontContext<'_>,
        objectives: &[f64],
        violations: &[f64],
    ) {
        let mut merged = state.members.clone();
        merged.push_rows(&state.offspring, objectives, violations);
        let offspring = std::mem::take(&mut state.offspring);
        *state = self.settle(&merged);
        state.offspring = offspring;
    }

    fn takes_migrants(&self) -> bool {
        true
    }

    /// Migrants join the members, and the population is settled again:
    /// the best `population` of both by rank and truncation.
    fn immigrate(&self, state: &mut Nsga2State, _: &mut FrontContext<'_>, migrants: &Scored) {
        let merged = state.members.joined(migrants);
        let offspring = std::mem::take(&mut state.offspring);
        *state = self.settle(&merged);
        state.offspring = offspring;
    }

    fn population<'s>(&self, state: &'s Nsga2State) -> &'s Scored {
        &state.members
    }

    fn state_fits(&self, state: &Nsga2State, bounds: &Bounds, objective_count: usize) -> bool {
        let n = self.population;
        state.members.len() == n
            && state.members.fits(bounds, objective_count)
            && state.ranks.len() == n
            && state.crowding.len() == n
            && (state.offspring.is_empty() || state.offspring.len() == n * bounds.dimension())
            && crate::Population::rows_within(bounds, &state.offspring)
    }
}
