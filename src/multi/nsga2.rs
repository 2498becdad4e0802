//! NSGA-II (Deb, Pratap, Agarwal and Meyarivan 2002), as a
//! [`FrontEngine`].

use std::collections::HashSet;

use rand::RngExt;
use rand::seq::SliceRandom;

use crate::error::{Error, Result};
use crate::operators::{polynomial_mutation, simulated_binary_crossover};
use crate::problem::Bounds;
use crate::termination::Termination;

use super::dominance::{crowding_distances, nondominated_ranks};
use super::engine::{FrontContext, FrontEngine};
use super::population::Scored;

/// Pairs of parents bred in a row whose children are all duplicates,
/// before a duplicate is taken.
const MAX_BREEDING_TRIES: usize = 20;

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

/// How NSGA-II cuts the last front that does not fit whole into the next
/// population.
///
/// ```
/// use hpsoga::multi::{Nsga2, Truncation};
/// assert_eq!(Nsga2::new().truncation, Truncation::Neighbours);
/// let as_in_2002 = Nsga2::new().truncation(Truncation::Crowding);
/// assert_eq!(as_in_2002.truncation, Truncation::Crowding);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Truncation {
    /// Deb et al. 2002: the crowding distances are computed once and the
    /// members with the largest kept.
    Crowding,
    /// Kukkonen and Deb 2006 ("Improved pruning of non-dominated solutions
    /// based on crowding distance for bi-objective optimization
    /// problems"): the most crowded member is dropped and its neighbours'
    /// distances computed again, one member at a time. Evener fronts, at
    /// the cost of one crowding computation a member dropped.
    Pruning,
    /// Kukkonen and Deb 2006 ("A fast and effective method for pruning of
    /// non-dominated solutions in many-objective problems"): each member's
    /// crowding is the product of the distances to its `M` nearest
    /// neighbours in the front (objectives scaled to the front's range,
    /// the extremes of each objective kept), and the most crowded member
    /// is dropped, one at a time. The crowding distance's sum of
    /// one-objective gaps says little of how crowded a point is in three
    /// objectives or more; this does. The default: on the benchmark
    /// fronts it gives the largest hypervolume of the three
    /// (`docs/measurements/benchmarks.md`).
    #[default]
    Neighbours,
}

/// The members of `front` that survive [`Truncation::Neighbours`] down to
/// `keep`, with their crowding (the product of the distances to their `M`
/// nearest neighbours; infinite for the extremes).
fn prune_by_neighbours(members: &Scored, front: &[usize], keep: usize) -> (Vec<usize>, Vec<f64>) {
    let m = members.objective_count();
    let k = front.len();
    // The objectives scaled to [0, 1] over the front.
    let mut scaled = vec![0.0; k * m];
    let mut extreme = vec![false; k];
    for j in 0..m {
        let value = |p: usize| members.objectives_of(front[p])[j];
        let (mut lo, mut hi) = (0, 0);
        for p in 0..k {
            if value(p) < value(lo) {
                lo = p;
            }
            if value(p) > value(hi) {
                hi = p;
            }
        }
        extreme[lo] = true;
        extreme[hi] = true;
        let range = value(hi) - value(lo);
        for p in 0..k {
            scaled[p * m + j] = if range > 0.0 {
                (value(p) - value(lo)) / range
            } else {
                0.0
            };
        }
    }
    let distance = |a: usize, b: usize| {
        (0..m)
            .map(|j| (scaled[a * m + j] - scaled[b * m + j]).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let mut alive = vec![true; k];
    // Each member's M nearest distances, ascending, and their product.
    let nearest = |p: usize, alive: &[bool]| {
        let mut d: Vec<f64> = (0..k)
            .filter(|&q| q != p && alive[q])
            .map(|q| distance(p, q))
            .collect();
        let take = m.min(d.len());
        if take > 0 {
            d.select_nth_unstable_by(take - 1, f64::total_cmp);
        }
        d.truncate(take);
        d.sort_by(f64::total_cmp);
        d
    };
    let mut neighbours: Vec<Vec<f64>> = (0..k).map(|p| nearest(p, &alive)).collect();
    let density = |p: usize, neighbours: &[Vec<f64>]| {
        if extreme[p] {
            f64::INFINITY
        } else {
            neighbours[p].iter().product::<f64>()
        }
    };
    let mut left = k;
    while left > keep {
        let worst = (0..k)
            .filter(|&p| alive[p])
            .min_by(|&a, &b| {
                density(a, &neighbours)
                    .total_cmp(&density(b, &neighbours))
                    .then(a.cmp(&b))
            })
            .unwrap_or(0);
        alive[worst] = false;
        left -= 1;
        // Only members that had the dropped one among their nearest need
        // their neighbours again.
        for p in 0..k {
            if alive[p]
                && neighbours[p]
                    .last()
                    .is_some_and(|&far| distance(p, worst) <= far)
            {
                neighbours[p] = nearest(p, &alive);
            }
        }
    }
    let survivors: Vec<usize> = (0..k).filter(|&p| alive[p]).collect();
    let crowding = survivors.iter().map(|&p| density(p, &neighbours)).collect();
    (survivors.iter().map(|&p| front[p]).collect(), crowding)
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

fn in_unit(name: &'static str, p: f64) -> Result<()> {
    if (0.0..=1.0).contains(&p) {
        Ok(())
    } else {
        Err(Error::setting(name, p, "a probability in [0, 1]"))
    }
}

fn index(name: &'static str, eta: f64) -> Result<()> {
    if eta >= 0.0 && eta.is_finite() {
        Ok(())
    } else {
        Err(Error::setting(
            name,
            eta,
            "a finite distribution index >= 0",
        ))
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
        in_unit("crossover_probability", self.crossover_probability)?;
        index("crossover_eta", self.crossover_eta)?;
        index("mutation_eta", self.mutation_eta)?;
        if let Some(rate) = self.mutation_rate {
            in_unit("mutation_rate", rate)?;
        }
        Ok(())
    }

    fn population_size(&self) -> usize {
        self.population
    }

    fn start(&self, _: &mut FrontContext<'_>, initial: Scored) -> Nsga2State {
        self.settle(&initial)
    }

    fn ask(&self, state: &mut Nsga2State, context: &mut FrontContext<'_>) {
        let n = state.members.len();
        let dim = state.members.dimension();
        let (lower, upper) = (context.bounds.lower(), context.bounds.upper());
        let rate = self.mutation_rate.unwrap_or(1.0 / dim as f64);
        let rng = &mut *context.rng;
        // Contestants come in pairs from shuffled decks of the members, so
        // that every member enters as many tournaments as every other (two
        // a generation), as Deb's and pymoo's mating selection do.
        let mut deck: Vec<usize> = Vec::with_capacity(2 * n);
        let mut pick = |rng: &mut crate::SearchRng| {
            if deck.len() < 2 {
                let mut fresh: Vec<usize> = (0..n).collect();
                fresh.shuffle(rng);
                // A member left over from the last deck must not meet
                // itself: it goes after the new deck's first member.
                deck.splice(0..0, fresh);
                let last = deck.len() - 1;
                if deck.len() > n && deck[last] == deck[last - 1] {
                    deck.swap(last - 1, 0);
                }
            }
            let (a, b) = (deck.pop().unwrap_or(0), deck.pop().unwrap_or(0));
            // The crowded comparison: rank, then crowding distance.
            let better = state.ranks[b] < state.ranks[a]
                || (state.ranks[b] == state.ranks[a] && state.crowding[b] > state.crowding[a]);
            if better { b } else { a }
        };
        state.offspring.resize(n * dim, 0.0);
        let mut u = vec![0.0; 3 * dim];
        let (mut c1, mut c2) = (vec![0.0; dim], vec![0.0; dim]);
        // A child equal to a member or to an earlier child would spend an
        // evaluation on a point already known, and take a second place in
        // its front: it is bred again (as pymoo eliminates duplicates), a
        // few times at most.
        let key = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<u64>>();
        let mut seen: HashSet<Vec<u64>> =
            state.members.points().chunks_exact(dim).map(key).collect();
        let mut row = 0;
        let mut tries = 0;
        while row < n {
            let (p1, p2) = (pick(rng), pick(rng));
            let (x1, x2) = (state.members.point(p1), state.members.point(p2));
            if rng.random::<f64>() < self.crossover_probability {
                u.iter_mut().for_each(|v| *v = rng.random());
                simulated_binary_crossover(
                    x1,
                    x2,
                    lower,
                    upper,
                    self.crossover_eta,
                    &u,
                    &mut c1,
                    &mut c2,
                );
            } else {
                c1.copy_from_slice(x1);
                c2.copy_from_slice(x2);
            }
            tries += 1;
            for child in [&mut c1, &mut c2] {
                polynomial_mutation(child, lower, upper, self.mutation_eta, rate, rng);
                if row < n && (seen.insert(key(child)) || tries > MAX_BREEDING_TRIES) {
                    state.offspring[row * dim..(row + 1) * dim].copy_from_slice(child);
                    row += 1;
                    tries = 0;
                }
            }
        }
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
        let (dim, m) = (merged.dimension(), merged.objective_count());
        for (i, &v) in violations.iter().enumerate() {
            merged.push(
                &state.offspring[i * dim..(i + 1) * dim],
                &objectives[i * m..(i + 1) * m],
                v,
            );
        }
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
