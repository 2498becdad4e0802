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
/// the next population is filled front by front, the last front that does
/// not fit whole cut by crowding distance. The defaults are the paper's
/// and pymoo's: 100 members, 0.9, 15 and 20.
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
}

impl Default for Nsga2 {
    fn default() -> Self {
        Nsga2 {
            population: 100,
            crossover_probability: 0.9,
            crossover_eta: 15.0,
            mutation_eta: 20.0,
            mutation_rate: None,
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

    /// With mutation rate `rate` per coordinate.
    pub fn mutation_rate(mut self, rate: f64) -> Self {
        self.mutation_rate = Some(rate);
        self
    }

    /// Ranks and crowding distances of `members`, and the indices of the
    /// best `keep` of them in the order NSGA-II fills a population: front
    /// by front, the last front cut by decreasing crowding distance.
    fn survivors(members: &Scored, keep: usize) -> (Vec<usize>, Vec<usize>, Vec<f64>) {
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
            } else {
                let mut order: Vec<usize> = (0..front.len()).collect();
                order.sort_by(|&a, &b| distances[b].total_cmp(&distances[a]).then(a.cmp(&b)));
                let room = keep - chosen.len();
                chosen.extend(order[..room].iter().map(|&k| front[k]));
            }
        }
        (chosen, ranks, crowding)
    }

    fn settle(members: &Scored, keep: usize) -> Nsga2State {
        let (chosen, ranks, crowding) = Nsga2::survivors(members, keep);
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
        Nsga2::settle(&initial, self.population)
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
        *state = Nsga2::settle(&merged, self.population);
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
