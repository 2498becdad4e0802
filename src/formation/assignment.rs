//! Which vehicle takes which slot at `t = T`: the listed slot (the paper's
//! type-1 reconfiguration), or the best slot of the vehicle's own type
//! (type 2), found exactly at every evaluation by the Hungarian method.

use nalgebra::Vector3;

use crate::error::Result;

use super::batch::Quiet;
use super::problem::FormationProblem;
use super::scenario::{MAX_VEHICLES, Scenario};
use super::simulate::Start;
use super::vehicle::Vehicle;

/// How the vehicles take the slots of the target formation.
///
/// The paper (Section I) names two kinds of reconfiguration: in type 1
/// each aircraft must reach a given slot; in type 2 a slot may be taken by
/// any aircraft of the right type. Under [`ByType`](Self::ByType) the
/// terminal error of eq. (19) is the RMS slot error under the best
/// assignment of vehicles to slots of their own type for the terminal
/// positions, computed exactly at every evaluation, so that the search
/// finds the assignment together with the controls.
///
/// ```
/// use hpsoga::formation::SlotAssignment;
/// assert_eq!(SlotAssignment::default(), SlotAssignment::Listed);
/// assert_eq!("by_type".parse::<SlotAssignment>()?, SlotAssignment::ByType);
/// assert!("any".parse::<SlotAssignment>().unwrap_err().to_string().contains("\"any\""));
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum SlotAssignment {
    /// Each vehicle takes the slot listed with it (type 1).
    #[default]
    Listed,
    /// Any vehicle takes any slot of its own type, whichever assignment
    /// gives the smallest terminal error (type 2). The centre keeps its
    /// own slot: it is the formation's origin, which every other slot is
    /// relative to.
    ByType,
}

impl std::str::FromStr for SlotAssignment {
    type Err = crate::Error;

    fn from_str(s: &str) -> crate::Result<Self> {
        match s {
            "listed" => Ok(SlotAssignment::Listed),
            "by_type" => Ok(SlotAssignment::ByType),
            other => Err(crate::Error::setting(
                "slot assignment",
                format!("{other:?}"),
                "\"listed\" or \"by_type\"",
            )),
        }
    }
}

/// The vehicles of one formation and type, other than the centres, and
/// the slots of that formation and type, other than the centres': as many
/// of each.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TypeGroup {
    pub(crate) vehicles: Vec<usize>,
    pub(crate) slots: Vec<usize>,
}

/// The slot of each vehicle that makes the sum of squared slot errors
/// smallest, within each group; `slot_of[v]` is vehicle `v`'s slot, and
/// each centre keeps its own slot. `cost(v, s)` is the squared error of
/// vehicle `v` in slot `s`. Returns the sum of the chosen costs, added in
/// the order of the vehicles so that it does not depend on how the
/// assignment was found.
///
/// Allocates nothing: an evaluation keeps every buffer on the stack.
pub(crate) fn best_assignment(
    groups: &[TypeGroup],
    centres: &[usize],
    cost: impl Fn(usize, usize) -> f64,
    slot_of: &mut [usize],
) -> f64 {
    for &c in centres {
        slot_of[c] = c;
    }
    for g in groups {
        let mut columns = [0usize; MAX_VEHICLES];
        let k = g.vehicles.len();
        let solved = hungarian(k, |r, c| cost(g.vehicles[r], g.slots[c]), &mut columns[..k]);
        for (r, &v) in g.vehicles.iter().enumerate() {
            // Costs that are not all finite (a flight that diverged) have
            // no best assignment: the listed order stands, and the error
            // is as non-finite as the flight.
            slot_of[v] = if solved {
                g.slots[columns[r]]
            } else {
                g.slots[r]
            };
        }
    }
    (0..slot_of.len())
        .filter(|v| !centres.contains(v))
        .map(|v| cost(v, slot_of[v]))
        .sum()
}

/// The minimum-cost perfect matching of a `k` x `k` cost matrix given by
/// `cost(row, column)`, by the Hungarian method with potentials and
/// shortest augmenting paths (Kuhn 1955, Munkres 1957; the O(k^3) form of
/// Jonker and Volgenant's row-by-row augmentation): `column_of[r]` is row
/// `r`'s column. `false` (and `column_of` untouched) when a cost is not
/// finite.
///
/// Written here rather than taken from a crate: `pathfinding`'s
/// `kuhn_munkres` needs costs of a totally ordered type (integers, so
/// floats would be rounded), and both it and `lsap` allocate, where one
/// evaluation must not.
pub(crate) fn hungarian(
    k: usize,
    cost: impl Fn(usize, usize) -> f64,
    column_of: &mut [usize],
) -> bool {
    const M: usize = MAX_VEHICLES + 1;
    debug_assert!(k < M && column_of.len() == k);
    // 1-based, index 0 the virtual column the augmenting path starts from.
    let mut u = [0.0f64; M];
    let mut v = [0.0f64; M];
    let mut row_of = [0usize; M];
    let mut way = [0usize; M];
    for i in 1..=k {
        row_of[0] = i;
        let mut j0 = 0;
        let mut minv = [f64::INFINITY; M];
        let mut used = [false; M];
        loop {
            used[j0] = true;
            let i0 = row_of[j0];
            let (mut delta, mut j1) = (f64::INFINITY, 0);
            for j in 1..=k {
                if !used[j] {
                    let reduced = cost(i0 - 1, j - 1) - u[i0] - v[j];
                    if reduced < minv[j] {
                        minv[j] = reduced;
                        way[j] = j0;
                    }
                    if minv[j] < delta {
                        delta = minv[j];
                        j1 = j;
                    }
                }
            }
            if !delta.is_finite() {
                return false;
            }
            for j in 0..=k {
                if used[j] {
                    u[row_of[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
            if row_of[j0] == 0 {
                break;
            }
        }
        loop {
            let j1 = way[j0];
            row_of[j0] = row_of[j1];
            j0 = j1;
            if j0 == 0 {
                break;
            }
        }
    }
    for j in 1..=k {
        column_of[row_of[j] - 1] = j - 1;
    }
    true
}

impl<V, const S: usize, const C: usize> Scenario<V, S, C> {
    /// The terminal error g1 of eq. (19) under the best assignment of
    /// vehicles to slots of their formations and types (`slot_of`,
    /// vehicle by vehicle), with vehicle `i` at `position(i)` and the slots
    /// of formation `k` turned by `rotation(k)` (see [`heading_rotation`]);
    /// under [`SlotAssignment::Listed`], each vehicle in its listed slot.
    pub(super) fn assigned_error(
        &self,
        position: impl Fn(usize) -> Vector3<f64>,
        rotation: impl Fn(usize) -> (f64, f64),
        slot_of: &mut [usize],
    ) -> f64 {
        let n = self.slots.len();
        let plan = &self.plan;
        let mut turns = [(1.0, 0.0); MAX_VEHICLES];
        for (k, turn) in turns.iter_mut().enumerate().take(plan.centres.len()) {
            *turn = rotation(k);
        }
        let mut relative = [Vector3::zeros(); MAX_VEHICLES];
        let mut targets = [Vector3::zeros(); MAX_VEHICLES];
        for i in 0..n {
            relative[i] = position(i) - position(plan.centre_of[i]);
            targets[i] = rotated(&self.slots[i], turns[plan.formation_of[i]]);
            // The listed slot, for vehicles no group reassigns.
            slot_of[i] = i;
        }
        let cost = |v: usize, s: usize| (relative[v] - targets[s]).norm_squared();
        best_assignment(&plan.groups, &plan.centres, cost, &mut slot_of[..n])
    }
}

impl<V: Vehicle<S, C>, const S: usize, const C: usize> FormationProblem<V, S, C> {
    /// The slot each vehicle takes at `t = T` when it flies `x`
    /// (`slots[v]` is vehicle `v`'s, indices of
    /// [`Scenario::slots`]): the one listed with it under
    /// [`SlotAssignment::Listed`], the best assignment by type for the
    /// terminal positions under [`SlotAssignment::ByType`], the one the
    /// terminal error of [`assess`](Self::assess) and of every evaluation
    /// is measured under.
    ///
    /// ```
    /// use hpsoga::formation::{FormationProblem, Scenario, SlotAssignment};
    /// use hpsoga::Problem;
    ///
    /// let listed = FormationProblem::new(Scenario::duan2013())?;
    /// let b = listed.bounds();
    /// let x: Vec<f64> = b.lower().iter().zip(b.upper()).map(|(l, u)| 0.5 * (l + u)).collect();
    /// assert_eq!(listed.assigned_slots(&x)?, [0, 1, 2, 3, 4]);
    ///
    /// let free = Scenario::duan2013().into_builder().slot_assignment(SlotAssignment::ByType);
    /// let free = FormationProblem::new(free.build()?)?;
    /// let mut slots = free.assigned_slots(&x)?;
    /// assert_eq!(slots[2], 2); // the centre keeps its slot
    /// slots.sort();
    /// assert_eq!(slots, [0, 1, 2, 3, 4]);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`check_decision`](Self::check_decision).
    pub fn assigned_slots(&self, x: &[f64]) -> Result<Vec<usize>> {
        self.check_decision(x)?;
        let mut slot_of: Vec<usize> = (0..self.scenario.vehicles.len()).collect();
        self.on_stack(|w| {
            let m = self.run::<f64, false, false>(&[x], w, &mut Quiet, Start::Initial, None);
            self.outcome_assigned(&m, w, 0, Some(&mut slot_of));
        });
        Ok(slot_of)
    }
}

/// The cosine and sine that turn a slot from the formation's frame (x
/// along the centre's horizontal velocity) into the world's; the world's
/// axes for a centre with no horizontal velocity.
pub(super) fn heading_rotation(velocity: Vector3<f64>) -> (f64, f64) {
    let horizontal = velocity.x.hypot(velocity.y);
    if horizontal > 0.0 && horizontal.is_finite() {
        (velocity.x / horizontal, velocity.y / horizontal)
    } else {
        (1.0, 0.0)
    }
}

/// `slot` turned by `(cos, sin)` about the vertical.
pub(super) fn rotated(slot: &Vector3<f64>, (cos, sin): (f64, f64)) -> Vector3<f64> {
    Vector3::new(
        cos * slot.x - sin * slot.y,
        sin * slot.x + cos * slot.y,
        slot.z,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every permutation of `0..k`, for the brute-force reference.
    fn permutations(k: usize) -> Vec<Vec<usize>> {
        if k == 0 {
            return vec![vec![]];
        }
        let mut out = Vec::new();
        for p in permutations(k - 1) {
            for at in 0..=p.len() {
                let mut q = p.clone();
                q.insert(at, k - 1);
                out.push(q);
            }
        }
        out
    }

    proptest::proptest! {
        /// The Hungarian method's total equals the best over every
        /// permutation, and its answer is a permutation.
        #[test]
        fn matches_the_brute_force_optimum(
            k in 1usize..=6,
            costs in proptest::collection::vec(-1e6f64..1e6, 36),
            ties in proptest::bool::ANY,
        ) {
            // With `ties`, costs on a coarse grid, so that several
            // assignments share the optimum.
            let c = |r: usize, j: usize| {
                let v = costs[r * 6 + j];
                if ties { (v / 3e5).round() } else { v }
            };
            let mut col = [0; 6];
            proptest::prop_assert!(hungarian(k, c, &mut col[..k]));
            let mut seen = [false; 6];
            for &j in &col[..k] {
                proptest::prop_assert!(j < k && !seen[j]);
                seen[j] = true;
            }
            let total: f64 = (0..k).map(|r| c(r, col[r])).sum();
            let brute = permutations(k)
                .iter()
                .map(|p| (0..k).map(|r| c(r, p[r])).sum::<f64>())
                .fold(f64::INFINITY, f64::min);
            // Sums of the same numbers in another order: a few ulps.
            proptest::prop_assert!((total - brute).abs() <= 1e-9 * brute.abs().max(1.0),
                "{total} against {brute}");
        }
    }

    #[test]
    fn a_known_matrix_has_its_known_optimum() {
        // The classic 3 x 3 example: rows take columns 1, 0, 2 for 5.
        let c = [[4.0, 1.0, 3.0], [2.0, 0.0, 5.0], [3.0, 2.0, 2.0]];
        let mut col = [0; 3];
        assert!(hungarian(3, |r, j| c[r][j], &mut col));
        let total: f64 = (0..3).map(|r| c[r][col[r]]).sum();
        assert_eq!(total, 5.0);
        let brute = permutations(3)
            .iter()
            .map(|p| (0..3).map(|r| c[r][p[r]]).sum::<f64>())
            .fold(f64::INFINITY, f64::min);
        assert_eq!(brute, 5.0);
    }

    #[test]
    fn a_non_finite_cost_is_reported_not_matched() {
        let mut col = [7; 2];
        assert!(!hungarian(2, |_, _| f64::NAN, &mut col));
        assert_eq!(col, [7, 7]);
        assert!(!hungarian(
            2,
            |r, _| if r == 1 { f64::INFINITY } else { 1.0 },
            &mut col
        ));
    }

    #[test]
    fn the_centre_keeps_its_slot_and_groups_stay_apart() {
        // Vehicles 1 and 2 are of one type, 3 and 4 of another; each
        // prefers the other's listed slot within its type, and slot 3 would
        // suit vehicle 1 best but is of the other type.
        let groups = [
            TypeGroup {
                vehicles: vec![1, 2],
                slots: vec![1, 2],
            },
            TypeGroup {
                vehicles: vec![3, 4],
                slots: vec![3, 4],
            },
        ];
        let cost = |v: usize, s: usize| match (v, s) {
            (1, 3) => 0.0,
            (1, 2) | (2, 1) | (3, 4) | (4, 3) => 1.0,
            _ => 10.0,
        };
        let mut slot_of = [9; 5];
        let total = best_assignment(&groups, &[0], cost, &mut slot_of);
        assert_eq!(slot_of, [0, 2, 1, 4, 3]);
        assert_eq!(total, 4.0);
    }
}
