//! How a genetic front engine cuts the last front that does not fit whole
//! into its next population.

use super::population::Scored;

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
pub(super) fn prune_by_neighbours(
    members: &Scored,
    front: &[usize],
    keep: usize,
) -> (Vec<usize>, Vec<f64>) {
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
