//! Where the local starts begin: the best point, then good and distinct
//! ones.

use crate::population::PopulationView;
use crate::problem::{Bounds, Evaluation};
use crate::ranking::Ranking;

/// Up to `count` starting points: `best` first, then the members of
/// `memory` in ranking order (ties in their order), each kept only if its
/// RMS distance in the unit box to every point kept is at least
/// `min_separation`. Invalid members are never chosen. Deterministic.
pub(crate) fn choose(
    bounds: &Bounds,
    ranking: Ranking,
    best: (&[f64], Evaluation),
    memory: PopulationView<'_>,
    count: usize,
    min_separation: f64,
) -> Vec<(Vec<f64>, Evaluation)> {
    let mut chosen: Vec<(Vec<f64>, Evaluation)> = Vec::new();
    if count == 0 {
        return chosen;
    }
    if !best.0.is_empty() {
        chosen.push((best.0.to_vec(), best.1));
    }
    let evals = memory.evaluations();
    let mut order: Vec<usize> = (0..evals.len()).filter(|&i| evals[i].is_valid()).collect();
    order.sort_by(|&a, &b| ranking.compare(&evals[a], &evals[b]));
    for i in order {
        if chosen.len() >= count {
            break;
        }
        let x = memory.point(i);
        let far = chosen
            .iter()
            .all(|(y, _)| unit_distance(bounds, x, y) >= min_separation);
        if far {
            chosen.push((x.to_vec(), evals[i]));
        }
    }
    chosen
}

/// RMS distance between two points, each coordinate scaled by its range.
pub(crate) fn unit_distance(bounds: &Bounds, a: &[f64], b: &[f64]) -> f64 {
    let sum: f64 = a
        .iter()
        .zip(b)
        .zip(bounds.lower().iter().zip(bounds.upper()))
        .map(|((x, y), (lo, hi))| ((x - y) / (hi - lo)).powi(2))
        .sum();
    (sum / a.len().max(1) as f64).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn best_first_then_distinct_in_rank_order() {
        let bounds = Bounds::uniform(1, 0.0, 1.0).unwrap();
        let points = [0.50, 0.52, 0.9, 0.1, 0.3];
        let evals = [
            Evaluation::feasible(1.0),
            Evaluation::feasible(0.5),
            Evaluation::feasible(3.0),
            Evaluation::feasible(2.0),
            Evaluation::new(f64::NAN, 0.0),
        ];
        let view = PopulationView::new(1, &points, &evals);
        let best = [0.51];
        let got = choose(
            &bounds,
            Ranking::Feasibility,
            (&best, Evaluation::feasible(0.4)),
            view,
            3,
            0.05,
        );
        let xs: Vec<f64> = got.iter().map(|(x, _)| x[0]).collect();
        // 0.52 and 0.50 are within 0.05 of the best; 0.1 (f = 2) ranks
        // before 0.9 (f = 3); the NaN member is never taken.
        assert_eq!(xs, vec![0.51, 0.1, 0.9]);
    }
}
