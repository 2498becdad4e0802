//! Children from a population, as the genetic front engines make them:
//! pairs of parents from tournaments, simulated binary crossover,
//! polynomial mutation, and no child that repeats a member or a sibling.

use std::collections::HashSet;

use rand::RngExt;
use rand::seq::SliceRandom;

use crate::engine::SearchRng;
use crate::error::{Error, Result};
use crate::operators::{polynomial_mutation, simulated_binary_crossover};
use crate::problem::Bounds;

use super::population::Scored;

/// Pairs of parents bred in a row whose children are all duplicates,
/// before a duplicate is taken.
const MAX_BREEDING_TRIES: usize = 20;

/// The variation settings of a genetic front engine.
#[derive(Debug, Clone, Copy)]
pub(super) struct Variation {
    pub(super) crossover_probability: f64,
    pub(super) crossover_eta: f64,
    pub(super) mutation_eta: f64,
    /// Per coordinate; `None`: 1 / dimension.
    pub(super) mutation_rate: Option<f64>,
}

impl Variation {
    /// Checks every setting, naming the first bad one.
    pub(super) fn validate(&self) -> Result<()> {
        let rate = self.mutation_rate.map(|r| ("mutation_rate", r));
        for (name, p) in [("crossover_probability", self.crossover_probability)]
            .into_iter()
            .chain(rate)
        {
            if !(0.0..=1.0).contains(&p) {
                return Err(Error::setting(name, p, "a probability in [0, 1]"));
            }
        }
        for (name, eta) in [
            ("crossover_eta", self.crossover_eta),
            ("mutation_eta", self.mutation_eta),
        ] {
            if !(eta >= 0.0 && eta.is_finite()) {
                return Err(Error::setting(
                    name,
                    eta,
                    "a finite distribution index >= 0",
                ));
            }
        }
        Ok(())
    }
}

/// Contestants in pairs from shuffled decks of the members, so that every
/// member enters as many tournaments as every other, as Deb's and pymoo's
/// mating selections do.
pub(super) struct Deck {
    members: usize,
    cards: Vec<usize>,
}

impl Deck {
    pub(super) fn new(members: usize) -> Self {
        Deck {
            members,
            cards: Vec::with_capacity(2 * members),
        }
    }

    /// The next two contestants, never the same member twice.
    pub(super) fn pair(&mut self, rng: &mut SearchRng) -> (usize, usize) {
        if self.cards.len() < 2 {
            let mut fresh: Vec<usize> = (0..self.members).collect();
            fresh.shuffle(rng);
            // A member left over from the last deck must not meet itself:
            // it goes after the new deck's first member.
            self.cards.splice(0..0, fresh);
            let last = self.cards.len() - 1;
            if self.cards.len() > self.members && self.cards[last] == self.cards[last - 1] {
                self.cards.swap(last - 1, 0);
            }
        }
        (self.cards.pop().unwrap_or(0), self.cards.pop().unwrap_or(0))
    }
}

/// Writes `members.len()` children of `members` into `offspring`, each
/// parent chosen by `pick`. A child equal to a member or to an earlier
/// child would spend an evaluation on a point already known, and take a
/// second place in its front: it is bred again (as pymoo eliminates
/// duplicates), a few times at most.
pub(super) fn breed(
    members: &Scored,
    bounds: &Bounds,
    variation: Variation,
    rng: &mut SearchRng,
    mut pick: impl FnMut(&mut SearchRng) -> usize,
    offspring: &mut Vec<f64>,
) {
    let n = members.len();
    let dim = members.dimension();
    let (lower, upper) = (bounds.lower(), bounds.upper());
    let rate = variation.mutation_rate.unwrap_or(1.0 / dim as f64);
    offspring.resize(n * dim, 0.0);
    let mut u = vec![0.0; 3 * dim];
    let (mut c1, mut c2) = (vec![0.0; dim], vec![0.0; dim]);
    let key = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<u64>>();
    let mut seen: HashSet<Vec<u64>> = members.points().chunks_exact(dim).map(key).collect();
    let mut row = 0;
    let mut tries = 0;
    while row < n {
        let (p1, p2) = (pick(rng), pick(rng));
        let (x1, x2) = (members.point(p1), members.point(p2));
        if rng.random::<f64>() < variation.crossover_probability {
            u.iter_mut().for_each(|v| *v = rng.random());
            simulated_binary_crossover(
                x1,
                x2,
                lower,
                upper,
                variation.crossover_eta,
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
            polynomial_mutation(child, lower, upper, variation.mutation_eta, rate, rng);
            if row < n && (seen.insert(key(child)) || tries > MAX_BREEDING_TRIES) {
                offspring[row * dim..(row + 1) * dim].copy_from_slice(child);
                row += 1;
                tries = 0;
            }
        }
    }
}
