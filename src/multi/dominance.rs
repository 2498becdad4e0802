//! Pareto dominance with constraints, and the two rankings NSGA-II
//! builds on: non-dominated sorting and the crowding distance (Deb,
//! Pratap, Agarwal and Meyarivan, "A fast and elitist multiobjective
//! genetic algorithm: NSGA-II", IEEE TEVC 6(2), 2002).

use std::cmp::Ordering;

/// Whether objective vector `a` dominates `b`: no worse in every
/// objective and better in at least one (all minimised).
///
/// ```
/// use hpsoga::multi::dominates;
/// assert!(dominates(&[1.0, 2.0], &[1.0, 3.0]));
/// assert!(!dominates(&[1.0, 2.0], &[1.0, 2.0]));
/// assert!(!dominates(&[1.0, 4.0], &[2.0, 3.0]));
/// ```
pub fn dominates(a: &[f64], b: &[f64]) -> bool {
    let mut better = false;
    for (x, y) in a.iter().zip(b) {
        if x > y {
            return false;
        }
        better |= x < y;
    }
    better
}

/// Deb's constrained domination: a feasible point (violation 0)
/// dominates every infeasible one; of two infeasible points the one with
/// the smaller violation dominates; two feasible points compare by
/// [`dominates`].
///
/// ```
/// use hpsoga::multi::constrained_dominates;
/// // Feasible beats infeasible whatever the objectives.
/// assert!(constrained_dominates((&[9.0, 9.0], 0.0), (&[0.0, 0.0], 0.1)));
/// assert!(constrained_dominates((&[9.0, 9.0], 0.1), (&[0.0, 0.0], 0.2)));
/// assert!(!constrained_dominates((&[0.0, 0.0], 0.2), (&[9.0, 9.0], 0.2)));
/// ```
pub fn constrained_dominates(a: (&[f64], f64), b: (&[f64], f64)) -> bool {
    match (a.1 == 0.0, b.1 == 0.0) {
        (true, true) => dominates(a.0, b.0),
        (true, false) => true,
        (false, true) => false,
        (false, false) => a.1 < b.1,
    }
}

/// The non-domination rank of every row of `objectives` (`m` values a
/// row) under [`constrained_dominates`]: 0 for the rows no other row
/// dominates, 1 for those only rank-0 rows dominate, and so on. Writes
/// `ranks` (one a row) and returns the number of fronts.
///
/// The feasible rows are sorted first. With two objectives a row's front
/// is found by binary search over the fronts' last members after a
/// lexicographic sort, in O(N log N) (Jensen 2003); with more, by the
/// sequential search of Zhang, Tian, Cheng and Jin ("An efficient approach
/// to nondominated sorting", IEEE TEVC 19(2), 2015), which compares a row
/// with the members of each front from the last, and is far below Deb's
/// O(M N^2) on the populations NSGA-II sorts. The infeasible rows follow,
/// one front per distinct violation, smallest first.
///
/// Rows must have finite objectives where their violation is 0; a row
/// with a NaN violation is treated as infinitely infeasible.
///
/// ```
/// use hpsoga::multi::nondominated_ranks;
/// let f = [1.0, 4.0,  2.0, 2.0,  3.0, 3.0,  4.0, 1.0,  0.0, 0.0];
/// let violation = [0.0, 0.0, 0.0, 0.0, 0.5];
/// let mut ranks = [0; 5];
/// assert_eq!(nondominated_ranks(&f, 2, &violation, &mut ranks), 3);
/// assert_eq!(ranks, [0, 0, 1, 0, 2]);
/// ```
pub fn nondominated_ranks(
    objectives: &[f64],
    m: usize,
    violations: &[f64],
    ranks: &mut [usize],
) -> usize {
    let n = ranks.len();
    let row = |i: usize| &objectives[i * m..(i + 1) * m];
    let mut feasible: Vec<usize> = (0..n).filter(|&i| violations[i] == 0.0).collect();
    feasible.sort_by(|&a, &b| lexicographic(row(a), row(b)).then(a.cmp(&b)));
    let fronts = if m == 2 {
        sort_two(&feasible, objectives, ranks)
    } else {
        sort_sequential(&feasible, objectives, m, ranks)
    };
    let mut infeasible: Vec<usize> = (0..n).filter(|&i| violations[i] != 0.0).collect();
    let violation = |i: usize| {
        let v = violations[i];
        if v.is_nan() { f64::INFINITY } else { v }
    };
    infeasible.sort_by(|&a, &b| violation(a).total_cmp(&violation(b)).then(a.cmp(&b)));
    let mut rank = fronts;
    let mut previous = None;
    for &i in &infeasible {
        let v = violation(i);
        if previous.is_some_and(|p: f64| p != v) {
            rank += 1;
        }
        previous = Some(v);
        ranks[i] = rank;
    }
    rank + usize::from(previous.is_some())
}

fn lexicographic(a: &[f64], b: &[f64]) -> Ordering {
    a.iter()
        .zip(b)
        .map(|(x, y)| x.total_cmp(y))
        .find(|o| o.is_ne())
        .unwrap_or(Ordering::Equal)
}

/// Two objectives, rows in lexicographic order: each front is a staircase
/// whose last member has the front's smallest second objective, and a row
/// that one front does not dominate no later front dominates, so the
/// first front that does not dominate it is found by binary search.
fn sort_two(order: &[usize], objectives: &[f64], ranks: &mut [usize]) -> usize {
    let mut last: Vec<(f64, f64)> = Vec::new();
    for &i in order {
        let (f1, f2) = (objectives[2 * i], objectives[2 * i + 1]);
        // A front's last member (g1 <= f1) dominates the row exactly when
        // g2 < f2, or g2 == f2 and g1 < f1.
        let k = last.partition_point(|&(g1, g2)| g2 < f2 || (g2 == f2 && g1 < f1));
        if k == last.len() {
            last.push((f1, f2));
        } else {
            last[k] = (f1, f2);
        }
        ranks[i] = k;
    }
    last.len()
}

/// Any number of objectives, rows in lexicographic order (no row can
/// dominate one before it): the first front none of whose members
/// dominates the row takes it.
fn sort_sequential(order: &[usize], objectives: &[f64], m: usize, ranks: &mut [usize]) -> usize {
    let row = |i: usize| &objectives[i * m..(i + 1) * m];
    let mut fronts: Vec<Vec<usize>> = Vec::new();
    for &i in order {
        let k = fronts
            .iter()
            .position(|front| !front.iter().rev().any(|&j| dominates(row(j), row(i))))
            .unwrap_or(fronts.len());
        if k == fronts.len() {
            fronts.push(Vec::new());
        }
        fronts[k].push(i);
        ranks[i] = k;
    }
    fronts.len()
}

/// The crowding distance of each row of `members` (indices into
/// `objectives`, `m` values a row), as NSGA-II defines it: for each
/// objective, the rows are sorted and each gets the gap between its two
/// neighbours divided by the objective's range; the first and last get
/// infinity. Writes `distances` (one per member, in `members`' order).
///
/// ```
/// use hpsoga::multi::crowding_distances;
/// let f = [0.0, 4.0,  1.0, 2.0,  3.0, 1.0,  4.0, 0.0];
/// let mut d = [0.0; 4];
/// crowding_distances(&f, 2, &[0, 1, 2, 3], &mut d);
/// assert_eq!((d[0], d[3]), (f64::INFINITY, f64::INFINITY));
/// // Row 1: gaps 3/4 in the first objective and 3/4 in the second.
/// assert_eq!(d[1], 1.5);
/// assert_eq!(d[2], 3.0 / 4.0 + 2.0 / 4.0);
/// ```
pub fn crowding_distances(objectives: &[f64], m: usize, members: &[usize], distances: &mut [f64]) {
    distances.fill(0.0);
    let n = members.len();
    if n <= 2 {
        distances.fill(f64::INFINITY);
        return;
    }
    let mut order: Vec<usize> = (0..n).collect();
    for k in 0..m {
        let value = |p: usize| objectives[members[p] * m + k];
        order.sort_by(|&a, &b| value(a).total_cmp(&value(b)).then(a.cmp(&b)));
        let (low, high) = (value(order[0]), value(order[n - 1]));
        distances[order[0]] = f64::INFINITY;
        distances[order[n - 1]] = f64::INFINITY;
        let range = high - low;
        if range <= 0.0 || !range.is_finite() {
            continue;
        }
        for w in order.windows(3) {
            distances[w[1]] += (value(w[2]) - value(w[0])) / range;
        }
    }
}
