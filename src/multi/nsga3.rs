//! NSGA-III (Deb and Jain 2014), as a [`FrontEngine`]: survival by
//! reference directions, for three objectives and more.

use nalgebra::{DMatrix, DVector};
use rand::RngExt;
use rand::seq::SliceRandom;

use crate::engine::SearchRng;
use crate::error::{Error, Result};
use crate::problem::Bounds;
use crate::termination::Termination;

use super::breed::{Deck, Variation, breed};
use super::dominance::nondominated_ranks;
use super::engine::{FrontContext, FrontEngine};
use super::population::Scored;
use super::simplex::simplex_lattice;

/// NSGA-III: Deb and Jain's reference-point based many-objective
/// algorithm ("An evolutionary many-objective optimization algorithm using
/// reference-point-based nondominated sorting approach, Part I", IEEE TEVC
/// 18(4), 2014).
///
/// Why a second engine: in three objectives and more almost every member
/// of a population is non-dominated, and NSGA-II's crowding distance, a
/// sum of one-objective gaps, no longer tells crowded regions from empty
/// ones. NSGA-III spreads the population along reference directions
/// instead: parents and children sorted into fronts, the objectives
/// normalised by the ideal point and the intercepts of the hyperplane
/// through the extreme points, each member associated with the nearest
/// direction (perpendicular distance), and the last front's places given
/// to the least crowded directions first. MOEA/D would also do, but it
/// needs a neighbourhood size and a scalarising function chosen per
/// problem, and fits Deb's constrained domination less directly.
///
/// Parents are paired at random (the less violating of two wins when
/// either is infeasible), crossed by SBX with probability 1 and index 30
/// and mutated polynomially with index 20 at 1 / dimension a coordinate,
/// the paper's and pymoo's settings. The population defaults to the
/// number of directions rounded up to a multiple of 4 (91 directions of
/// 12 partitions in three objectives: 92 members).
///
/// ```
/// use hpsoga::Termination;
/// use hpsoga::multi::{FrontRun, Hypervolume, Nsga3};
/// use hpsoga::testfns::Dtlz;
///
/// let dtlz2 = Dtlz::new(2, 3)?;
/// let engine = Nsga3::new(3, 12)?;
/// assert_eq!(engine.population, 92);
/// let report = FrontRun::minimize(engine, &dtlz2, Termination::new().max_evaluations(20_000), 1)?;
/// let front = report.population.nondominated();
/// let hv = Hypervolume::new(vec![1.1; 3])?.compute_bounded(front.objectives());
/// // The true front's hypervolume is 1.1^3 - pi/6 = 0.8074.
/// assert!(hv > 0.7);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct Nsga3 {
    /// The reference directions, row after row (`objective_count` values a
    /// row, non-negative, not all zero).
    pub directions: Vec<f64>,
    /// Objectives a direction.
    pub objective_count: usize,
    /// Members of the population, and children a generation (at least 4).
    pub population: usize,
    /// The probability that a pair of parents is crossed, in `[0, 1]`.
    pub crossover_probability: f64,
    /// SBX's distribution index.
    pub crossover_eta: f64,
    /// Polynomial mutation's distribution index.
    pub mutation_eta: f64,
    /// The probability that a coordinate is mutated; `None`: 1 / dimension.
    pub mutation_rate: Option<f64>,
}

impl Nsga3 {
    /// The variation settings, as the breeding takes them.
    fn variation(&self) -> Variation {
        Variation {
            crossover_probability: self.crossover_probability,
            crossover_eta: self.crossover_eta,
            mutation_eta: self.mutation_eta,
            mutation_rate: self.mutation_rate,
        }
    }

    /// With the [`simplex_lattice`] of `partitions` as directions, in
    /// `objective_count` objectives.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for fewer than 2 objectives or 1
    /// partition, or more than 100,000 directions.
    pub fn new(objective_count: usize, partitions: usize) -> Result<Self> {
        if objective_count < 2 {
            return Err(Error::setting(
                "objective_count",
                objective_count,
                "at least 2 objectives",
            ));
        }
        if partitions == 0 {
            return Err(Error::setting("partitions", 0, "at least 1 partition"));
        }
        // C(partitions + m - 1, m - 1), refused before it is built.
        let mut count: u128 = 1;
        for k in 1..objective_count as u128 {
            count = count * (partitions as u128 + k) / k;
            if count > MAX_DIRECTIONS as u128 {
                return Err(Error::setting(
                    "partitions",
                    partitions,
                    "at most 100,000 reference directions",
                ));
            }
        }
        Nsga3::with_directions(
            objective_count,
            simplex_lattice(objective_count, partitions),
        )
    }

    /// With directions of one's own (row after row).
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for fewer than 2 objectives, no direction,
    /// more than 100,000, rows of another length, or a direction with a
    /// negative or non-finite value or all zeros.
    pub fn with_directions(objective_count: usize, directions: Vec<f64>) -> Result<Self> {
        let engine = Nsga3 {
            population: (directions.len() / objective_count.max(1))
                .next_multiple_of(4)
                .max(4),
            directions,
            objective_count,
            crossover_probability: 1.0,
            crossover_eta: 30.0,
            mutation_eta: 20.0,
            mutation_rate: None,
        };
        engine.check_directions()?;
        Ok(engine)
    }

    /// With `n` members.
    pub fn population(mut self, n: usize) -> Self {
        self.population = n;
        self
    }

    /// The number of reference directions.
    pub fn direction_count(&self) -> usize {
        self.directions.len() / self.objective_count.max(1)
    }

    fn check_directions(&self) -> Result<()> {
        let m = self.objective_count;
        if m < 2 {
            return Err(Error::setting(
                "objective_count",
                m,
                "at least 2 objectives",
            ));
        }
        if self.directions.is_empty() || !self.directions.len().is_multiple_of(m) {
            return Err(Error::setting(
                "directions",
                format!("{} values for {m} objectives", self.directions.len()),
                "at least one direction, whole rows of the objective count",
            ));
        }
        if self.direction_count() > MAX_DIRECTIONS {
            return Err(Error::setting(
                "directions",
                self.direction_count(),
                "at most 100,000 reference directions",
            ));
        }
        for (i, row) in self.directions.chunks_exact(m).enumerate() {
            if row.iter().any(|v| !(v.is_finite() && *v >= 0.0)) || row.iter().all(|v| *v == 0.0) {
                return Err(Error::setting(
                    "directions",
                    format!("row {i}: {row:?}"),
                    "non-negative finite values, not all zero",
                ));
            }
        }
        Ok(())
    }

    /// The survivors of `merged`: `keep` of them, feasible ones by
    /// reference directions, infeasible ones by violation.
    fn survive(&self, state: &mut Nsga3State, merged: &Scored, rng: &mut SearchRng) -> Scored {
        let keep = self.population;
        let v = merged.violations();
        let mut feasible: Vec<usize> = (0..merged.len()).filter(|&i| v[i] == 0.0).collect();
        let mut infeasible: Vec<usize> = (0..merged.len()).filter(|&i| v[i] != 0.0).collect();
        infeasible.sort_by(|&a, &b| v[a].total_cmp(&v[b]).then(a.cmp(&b)));
        if !feasible.is_empty() {
            let wanted = keep.min(feasible.len());
            feasible = self.by_directions(state, merged, &feasible, wanted, rng);
        }
        let mut out = Scored::new(merged.dimension(), merged.objective_count());
        for &i in feasible.iter().chain(&infeasible).take(keep) {
            out.push(merged.point(i), merged.objectives_of(i), v[i]);
        }
        out
    }

    /// `keep` of the feasible rows `rows` of `merged` by NSGA-III's
    /// niching, updating the state's ideal, worst and extreme points.
    fn by_directions(
        &self,
        state: &mut Nsga3State,
        merged: &Scored,
        rows: &[usize],
        keep: usize,
        rng: &mut SearchRng,
    ) -> Vec<usize> {
        let m = self.objective_count;
        let f = |i: usize| merged.objectives_of(i);
        let mut flat = Vec::with_capacity(rows.len() * m);
        for &i in rows {
            flat.extend_from_slice(f(i));
        }
        let mut ranks = vec![0; rows.len()];
        nondominated_ranks(&flat, m, &vec![0.0; rows.len()], &mut ranks);
        let mut order: Vec<usize> = (0..rows.len()).collect();
        order.sort_by_key(|&k| (ranks[k], k));
        // The fronts that fill the population, the last of them cut.
        let mut taken = 0;
        let mut last_rank = 0;
        for &k in &order {
            if taken >= keep && ranks[k] > last_rank {
                break;
            }
            last_rank = ranks[k];
            taken += 1;
        }
        let candidates = &order[..taken];
        let nondominated: Vec<usize> = order.iter().copied().filter(|&k| ranks[k] == 0).collect();
        let row = |k: usize| &flat[k * m..(k + 1) * m];
        // The ideal and worst points over everything seen.
        for k in 0..rows.len() {
            for j in 0..m {
                state.ideal[j] = state.ideal[j].min(row(k)[j]);
                state.worst[j] = state.worst[j].max(row(k)[j]);
            }
        }
        let nadir = self.nadir(state, &flat, &nondominated);
        if taken == keep {
            return candidates.iter().map(|&k| rows[k]).collect();
        }
        // Each candidate's direction and distance to it, normalised.
        let scale: Vec<f64> = (0..m)
            .map(|j| match nadir[j] - state.ideal[j] {
                d if d > 0.0 => d,
                _ => 1e-12,
            })
            .collect();
        let mut niche = Vec::with_capacity(taken);
        let mut distance = Vec::with_capacity(taken);
        for &k in candidates {
            let p: Vec<f64> = (0..m)
                .map(|j| (row(k)[j] - state.ideal[j]) / scale[j])
                .collect();
            let (best, d) = self
                .directions
                .chunks_exact(m)
                .map(|w| perpendicular_distance(&p, w))
                .enumerate()
                .fold(
                    (0, f64::INFINITY),
                    |acc, (i, d)| if d < acc.1 { (i, d) } else { acc },
                );
            niche.push(best);
            distance.push(d);
        }
        let directions = self.direction_count();
        let mut count = vec![0usize; directions];
        let mut chosen: Vec<usize> = Vec::with_capacity(keep);
        let mut open: Vec<usize> = Vec::new();
        for (c, &k) in candidates.iter().enumerate() {
            if ranks[k] < last_rank {
                count[niche[c]] += 1;
                chosen.push(rows[k]);
            } else {
                open.push(c);
            }
        }
        // The last front's places, to the least crowded directions first.
        while chosen.len() < keep && !open.is_empty() {
            let mut present: Vec<usize> = open.iter().map(|&c| niche[c]).collect();
            present.sort_unstable();
            present.dedup();
            let least = present.iter().map(|&d| count[d]).min().unwrap_or(0);
            let mut next: Vec<usize> = present.into_iter().filter(|&d| count[d] == least).collect();
            next.shuffle(rng);
            next.truncate(keep - chosen.len());
            for d in next {
                let mut members: Vec<usize> =
                    (0..open.len()).filter(|&o| niche[open[o]] == d).collect();
                members.shuffle(rng);
                let pick = if count[d] == 0 {
                    members
                        .iter()
                        .copied()
                        .min_by(|&a, &b| distance[open[a]].total_cmp(&distance[open[b]]))
                } else {
                    members.first().copied()
                };
                if let Some(o) = pick {
                    chosen.push(rows[candidates[open[o]]]);
                    open.swap_remove(o);
                    count[d] += 1;
                }
            }
        }
        chosen
    }

    /// The nadir estimate: the intercepts of the hyperplane through the
    /// extreme points (each the candidate least far along every axis but
    /// one, by the achievement scalarising function), with the fallbacks of
    /// Deb and Jain (and pymoo) where that plane is degenerate.
    fn nadir(&self, state: &mut Nsga3State, flat: &[f64], nondominated: &[usize]) -> Vec<f64> {
        let m = self.objective_count;
        let mut pool: Vec<f64> = state.extremes.clone();
        for &k in nondominated {
            pool.extend_from_slice(&flat[k * m..(k + 1) * m]);
        }
        let mut extremes = Vec::with_capacity(m * m);
        for axis in 0..m {
            let asf = |p: &[f64]| {
                (0..m)
                    .map(|j| {
                        let v = p[j] - state.ideal[j];
                        let v = if v < 1e-3 { 0.0 } else { v };
                        if j == axis { v } else { v * 1e6 }
                    })
                    .fold(f64::NEG_INFINITY, f64::max)
            };
            let best = pool
                .chunks_exact(m)
                .min_by(|a, b| asf(a).total_cmp(&asf(b)))
                .map(<[f64]>::to_vec)
                .unwrap_or_else(|| state.ideal.clone());
            extremes.extend(best);
        }
        state.extremes = extremes;
        let worst_of = |rows: &mut dyn Iterator<Item = usize>| {
            let mut w = vec![f64::NEG_INFINITY; m];
            for k in rows {
                for j in 0..m {
                    w[j] = w[j].max(flat[k * m + j]);
                }
            }
            w
        };
        let worst_front = worst_of(&mut nondominated.iter().copied());
        let worst_population = worst_of(&mut (0..flat.len() / m));
        let shifted = DMatrix::from_fn(m, m, |r, c| state.extremes[r * m + c] - state.ideal[c]);
        let plane = shifted.clone().lu().solve(&DVector::from_element(m, 1.0));
        let mut nadir = match plane {
            Some(plane)
                // numpy's allclose, as pymoo tests it: |Mx - 1| <= 1e-8 + 1e-5.
                if (&shifted * &plane - DVector::from_element(m, 1.0)).amax() <= 1e-8 + 1e-5
                    && plane.iter().all(|&p| 1.0 / p > 1e-6) =>
            {
                (0..m)
                    .map(|j| (state.ideal[j] + 1.0 / plane[j]).min(state.worst[j]))
                    .collect()
            }
            _ => worst_front,
        };
        for j in 0..m {
            if nadir[j] - state.ideal[j] <= 1e-6 {
                nadir[j] = worst_population[j];
            }
        }
        nadir
    }
}

/// Most reference directions an [`Nsga3`] takes.
const MAX_DIRECTIONS: usize = 100_000;

/// The distance from `p` to the line through the origin along `w`.
fn perpendicular_distance(p: &[f64], w: &[f64]) -> f64 {
    let ww: f64 = w.iter().map(|v| v * v).sum();
    let t = p.iter().zip(w).map(|(a, b)| a * b).sum::<f64>() / ww;
    p.iter()
        .zip(w)
        .map(|(a, b)| (a - t * b).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// The state of an [`Nsga3`] run: the population, the ideal and worst
/// points seen, the last extreme points, and the children of the last ask.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Nsga3State {
    members: Scored,
    #[cfg_attr(feature = "serde", serde(with = "crate::float_serde::vec"))]
    ideal: Vec<f64>,
    #[cfg_attr(feature = "serde", serde(with = "crate::float_serde::vec"))]
    worst: Vec<f64>,
    extremes: Vec<f64>,
    offspring: Vec<f64>,
}

impl FrontEngine for Nsga3 {
    type State = Nsga3State;

    fn name(&self) -> &str {
        "NSGA-III"
    }

    fn validate(&self, _: &Termination) -> Result<()> {
        self.check_directions()?;
        if self.population < 4 {
            return Err(Error::setting(
                "population",
                self.population,
                "at least 4 members",
            ));
        }
        self.variation().validate()
    }

    fn check_objectives(&self, objective_count: usize) -> Result<()> {
        if objective_count != self.objective_count {
            return Err(Error::setting(
                "directions",
                format!("{} objectives", self.objective_count),
                "directions of the problem's objective count",
            ));
        }
        Ok(())
    }

    fn population_size(&self) -> usize {
        self.population
    }

    fn start(&self, context: &mut FrontContext<'_>, initial: Scored) -> Nsga3State {
        let m = self.objective_count;
        let mut state = Nsga3State {
            members: Scored::new(initial.dimension(), m),
            ideal: vec![f64::INFINITY; m],
            worst: vec![f64::NEG_INFINITY; m],
            extremes: Vec::new(),
            offspring: Vec::new(),
        };
        state.members = self.survive(&mut state, &initial, context.rng);
        state
    }

    fn ask(&self, state: &mut Nsga3State, context: &mut FrontContext<'_>) {
        let mut deck = Deck::new(state.members.len());
        let v = state.members.violations();
        // Random pairs; the less violating wins where either is infeasible.
        let pick = |rng: &mut SearchRng| {
            let (a, b) = deck.pair(rng);
            if (v[a] > 0.0 || v[b] > 0.0) && v[a] != v[b] {
                if v[a] < v[b] { a } else { b }
            } else if rng.random::<bool>() {
                a
            } else {
                b
            }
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

    fn candidates<'s>(&self, state: &'s Nsga3State) -> &'s [f64] {
        &state.offspring
    }

    fn tell(
        &self,
        state: &mut Nsga3State,
        context: &mut FrontContext<'_>,
        objectives: &[f64],
        violations: &[f64],
    ) {
        let mut merged = state.members.clone();
        merged.push_rows(&state.offspring, objectives, violations);
        state.members = self.survive(state, &merged, context.rng);
    }

    fn takes_migrants(&self) -> bool {
        true
    }

    /// Migrants join the members, and the reference-direction survival
    /// keeps `population` of both.
    fn immigrate(&self, state: &mut Nsga3State, context: &mut FrontContext<'_>, migrants: &Scored) {
        let merged = state.members.joined(migrants);
        state.members = self.survive(state, &merged, context.rng);
    }

    fn population<'s>(&self, state: &'s Nsga3State) -> &'s Scored {
        &state.members
    }

    fn state_fits(&self, state: &Nsga3State, bounds: &Bounds, objective_count: usize) -> bool {
        let m = self.objective_count;
        objective_count == m
            && state.members.len() == self.population
            && state.members.fits(bounds, m)
            && state.ideal.len() == m
            && state.worst.len() == m
            && (state.extremes.is_empty() || state.extremes.len() == m * m)
            && state.extremes.iter().all(|v| v.is_finite())
            && (state.offspring.is_empty()
                || state.offspring.len() == self.population * bounds.dimension())
            && crate::Population::rows_within(bounds, &state.offspring)
    }
}
