//! Exact derivatives of the formation problem: its objective's gradient
//! and the Jacobian of its constraint vector, by forward-mode automatic
//! differentiation through the same RK4 flight an evaluation flies.
//!
//! The structure is what makes it cheap. A vehicle's trajectory depends
//! on its own controls and on the common interval length only, so each
//! vehicle is flown alone on [`Dual`] numbers carrying `3 n_p + 1`
//! directions (31 for the reference scenario: one pass of [`DIRECTIONS`]),
//! not the decision's 151. A pair's distance couples two vehicles: its
//! derivative is assembled from the two flights by the chain rule,
//! `d|p_a - p_b|^2 = 2 (p_a - p_b) . (dp_a - dp_b)`, and likewise the
//! terminal error, a sum over vehicles. A per-interval extreme takes the
//! derivative of the node attaining it, the node the evaluation's own
//! aggregation picks (the first to attain it).

use nalgebra::{SVector, Vector3};

use crate::lanes::Dual;
use crate::problem::EvaluationFailure;
use crate::sparsity::Sparsity;

use super::assignment::SlotAssignment;
use super::problem::FormationProblem;
use super::scenario::SlotFrame;
use super::simulate::rk4_fleet;
use super::vehicle::Vehicle;
use super::zones::zone_limits;

/// Directions one dual flight carries: the 31 of a vehicle of the
/// reference scenario (10 intervals of 3 controls, and the interval
/// length) fit one pass; a scenario with more intervals flies each
/// vehicle once per 32 of its directions.
pub const DIRECTIONS: usize = 32;

type D = Dual<DIRECTIONS>;

/// One vehicle's dual flight over one pass of directions: its position
/// and envelope limits at every node (node 0 is the initial state).
struct Flight {
    positions: Vec<Vector3<D>>,
    /// `nodes x limits`, node after node.
    limits: Vec<D>,
}

impl<V: Vehicle<S, C>, const S: usize, const C: usize> FormationProblem<V, S, C> {
    /// Whether the problem offers exact derivatives: its objective is a
    /// weighted sum of the terminal time and the control effort
    /// ([`Objective::time_effort_weights`](super::Objective::time_effort_weights)),
    /// its slots are in the world frame and it asks for no terminal
    /// alignment. (The heading frame and the alignment are measured on the
    /// terminal velocity, which this first version does not differentiate.)
    pub(super) fn offers_derivatives(&self) -> bool {
        self.objective.time_effort_weights().is_some()
            && self.scenario.slot_frame == SlotFrame::World
            && self.scenario.alignment.is_off()
    }

    /// The directions of one vehicle: its controls, interval after
    /// interval, then the interval length.
    fn vehicle_directions(&self) -> usize {
        self.scenario.intervals * C + 1
    }

    /// The decision's column of direction `dir` of `vehicle`.
    fn column(&self, vehicle: usize, dir: usize) -> usize {
        let k = self.scenario.intervals;
        if dir < k * C {
            self.layout.index(vehicle, dir / C, dir % C)
        } else {
            self.layout.interval_length_index()
        }
    }

    /// The columns row entries of a quantity of `vehicles` over intervals
    /// `0..=interval` touch, sorted: their controls up to that interval and
    /// the interval length.
    fn columns_through(&self, vehicles: &[usize], interval: usize) -> Vec<usize> {
        let mut cols: Vec<usize> = vehicles
            .iter()
            .flat_map(|&v| (0..(interval + 1) * C).map(move |dir| (v, dir)))
            .map(|(v, dir)| self.column(v, dir))
            .collect();
        cols.push(self.layout.interval_length_index());
        cols.sort_unstable();
        cols.dedup();
        cols
    }

    /// The Jacobian's pattern: the terminal row touches every column; the
    /// rows of a pair (or a vehicle's envelope) in interval `k` touch the
    /// pair's (the vehicle's) controls of intervals `0..=k` and the
    /// interval length.
    pub(super) fn jacobian_pattern(&self) -> Sparsity {
        let sc = &self.scenario;
        let layout = self.constraint_layout();
        let (n, k) = (sc.vehicles.len(), sc.intervals);
        let dim = self.layout.len();
        let mut rows: Vec<Vec<usize>> = vec![Vec::new(); layout.len()];
        rows[layout.terminal()] = (0..dim).collect();
        let mut p = 0;
        for a in 0..n {
            for b in a + 1..n {
                for interval in 0..k {
                    let cols = self.columns_through(&[a, b], interval);
                    rows[layout.safety(p, interval)] = cols.clone();
                    rows[layout.communication(p, interval)] = cols;
                }
                p += 1;
            }
        }
        for i in 0..n {
            for interval in 0..k {
                let cols = self.columns_through(&[i], interval);
                for l in 0..self.path_limits() {
                    rows[layout.envelope(i, interval, l)] = cols.clone();
                }
            }
        }
        let entries = rows
            .iter()
            .enumerate()
            .flat_map(|(r, cols)| cols.iter().map(move |&c| (r, c)))
            .collect();
        Sparsity::new(layout.len(), dim, entries)
            .expect("rows in order, each row's columns sorted and distinct")
    }

    /// [`fly_dual`](Self::fly_dual) compiled for the instruction set the
    /// problem's batches use: a dual's 32 derivatives are four AVX2
    /// registers (the values' bits do not change: nothing is fused).
    fn fly_dual_fast(&self, x: &[f64], vehicle: usize, first: usize) -> Option<Flight> {
        match self.simd {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `with_simd` and `Simd::detected` admit a level only
            // when the CPU has its features, and AVX-512 implies AVX2.
            crate::lanes::Simd::Avx512 | crate::lanes::Simd::Avx2 => unsafe {
                fly_dual_avx2(self, x, vehicle, first)
            },
            _ => self.fly_dual(x, vehicle, first),
        }
    }

    /// Flies `vehicle` alone on duals whose directions are the vehicle's
    /// `first..first + DIRECTIONS`; `None` when the flight stops (the
    /// model went singular: no derivative there).
    #[inline(always)]
    fn fly_dual(&self, x: &[f64], vehicle: usize, first: usize) -> Option<Flight> {
        let sc = &self.scenario;
        let (k, substeps) = (sc.intervals, sc.substeps);
        let seed = |value: f64, dir: usize| match dir.checked_sub(first) {
            Some(d) if d < DIRECTIONS => D::variable(value, d),
            _ => D::constant(value),
        };
        let v = &sc.vehicles[vehicle];
        let dt = seed(x[self.layout.interval_length_index()], k * C);
        let h = dt / substeps as f64;
        let steps = (h, h * 0.5, h / 6.0);
        let nodes = k * substeps + 1;
        let limits = self.path_limits();
        let mut flight = Flight {
            positions: Vec::with_capacity(nodes),
            limits: Vec::with_capacity(nodes * limits),
        };
        let mut values = vec![D::constant(0.0); limits];
        let mut state = [sc.initial[vehicle].map(D::constant)];
        let mut note = |state: &SVector<D, S>, flight: &mut Flight| {
            let p = v.position(state);
            let (own, zones) = values.split_at_mut(V::ENVELOPE_LIMITS);
            v.envelope_limits(state, own);
            zone_limits(&sc.zones, &p, zones);
            flight.positions.push(p);
            flight.limits.extend_from_slice(&values);
        };
        note(&state[0], &mut flight);
        let (mut slope, mut sum) = (state, state);
        for interval in 0..k {
            let start = self.layout.index(vehicle, interval, 0);
            let u = SVector::<D, C>::from_fn(|c, _| seed(x[start + c], interval * C + c));
            let prepared = [v.prepare(&u)];
            for sub in 0..substeps {
                let step = (interval * substeps + sub) as f64;
                rk4_fleet(
                    std::slice::from_ref(v),
                    &mut state,
                    &prepared,
                    &mut slope,
                    &mut sum,
                    h * step,
                    steps,
                );
                if !v.is_integrable(&state[0]) {
                    return None;
                }
                note(&state[0], &mut flight);
            }
        }
        Some(flight)
    }

    /// The objective's gradient and the constraint Jacobian (in the order
    /// of [`jacobian_pattern`](Self::jacobian_pattern)) at `x`.
    pub(super) fn exact_derivatives(
        &self,
        x: &[f64],
        gradient: &mut [f64],
        jacobian: &mut [f64],
    ) -> Result<(), EvaluationFailure> {
        let fail = |why: String| Err(EvaluationFailure::new(why));
        if !self.offers_derivatives() {
            return fail(
                "no derivatives for this problem: its objective is not a sum of time and \
                 effort, or its slots or alignment need the terminal heading"
                    .into(),
            );
        }
        if let Err(e) = self.check_decision(x) {
            return fail(e.to_string());
        }
        let pattern = self.jacobian_pattern();
        if gradient.len() != self.layout.len() || jacobian.len() != pattern.len() {
            return fail(format!(
                "buffers of {} and {} values for a gradient of {} and a Jacobian of {}",
                gradient.len(),
                jacobian.len(),
                self.layout.len(),
                pattern.len()
            ));
        }
        let sc = &self.scenario;
        let layout = self.constraint_layout();
        let (n, k, substeps) = (sc.vehicles.len(), sc.intervals, sc.substeps);
        let dim = self.layout.len();
        let limits = self.path_limits();
        let mut dense = vec![0.0; layout.len() * dim];
        let interval_nodes = |interval: usize| {
            // The first interval also holds the initial node.
            let first = if interval == 0 {
                0
            } else {
                1 + interval * substeps
            };
            first..1 + (interval + 1) * substeps
        };

        for first in (0..self.vehicle_directions()).step_by(DIRECTIONS) {
            let mut flights = Vec::with_capacity(n);
            for i in 0..n {
                match self.fly_dual_fast(x, i, first) {
                    Some(f) => flights.push(f),
                    None => return fail(format!("vehicle {i}'s flight stopped early")),
                }
            }
            let directions = DIRECTIONS.min(self.vehicle_directions() - first);
            // Adds `coef * partials` of `vehicle`'s flight to `row`.
            let mut add = |row: usize, vehicle: usize, coef: f64, partials: &[f64; DIRECTIONS]| {
                for (d, &p) in partials.iter().enumerate().take(directions) {
                    dense[row * dim + self.column(vehicle, first + d)] += coef * p;
                }
            };

            // Pairs: the smallest and largest distance of each interval.
            let mut p = 0;
            for a in 0..n {
                for b in a + 1..n {
                    let (fa, fb) = (&flights[a], &flights[b]);
                    let value = |f: &Flight, node: usize| f.positions[node].map(|c| c.value);
                    let d2 = |node: usize| (value(fa, node) - value(fb, node)).norm_squared();
                    for interval in 0..k {
                        let (mut lo, mut hi) = (None::<(usize, f64)>, None::<(usize, f64)>);
                        for node in interval_nodes(interval) {
                            let v = d2(node);
                            if lo.is_none_or(|(_, m)| v < m) {
                                lo = Some((node, v));
                            }
                            if hi.is_none_or(|(_, m)| v > m) {
                                hi = Some((node, v));
                            }
                        }
                        let rows = [
                            (lo, layout.safety(p, interval), -1.0 / sc.safety_distance),
                            (
                                hi,
                                layout.communication(p, interval),
                                1.0 / sc.communication_distance,
                            ),
                        ];
                        for (at, row, scale) in rows {
                            let Some((node, v)) = at else { continue };
                            if v <= 0.0 {
                                // The distance's kink at a collision: no
                                // direction moves it apart first.
                                continue;
                            }
                            // g = scale sqrt(d2) + const: dg = scale dd2 / (2 sqrt(d2)).
                            let coef = scale / (2.0 * v.sqrt());
                            let delta = value(fa, node) - value(fb, node);
                            for axis in 0..3 {
                                let dv = 2.0 * delta[axis];
                                add(row, a, coef * dv, &fa.positions[node][axis].partials);
                                add(row, b, -coef * dv, &fb.positions[node][axis].partials);
                            }
                        }
                    }
                    p += 1;
                }
            }

            // Envelopes: the largest value of each limit over each interval.
            for (i, f) in flights.iter().enumerate() {
                for interval in 0..k {
                    for l in 0..limits {
                        let mut best: Option<(usize, f64)> = None;
                        for node in interval_nodes(interval) {
                            let v = f.limits[node * limits + l].value;
                            if best.is_none_or(|(_, m)| v > m) {
                                best = Some((node, v));
                            }
                        }
                        if let Some((node, _)) = best {
                            let row = layout.envelope(i, interval, l);
                            add(row, i, 1.0, &f.limits[node * limits + l].partials);
                        }
                    }
                }
            }

            // The terminal error, eq. (19): g = (sqrt(g1 / n) - tol) / tol*,
            // g1 = sum_i |p_i - p_c - s_i|^2 at the last node, s_i the slot
            // vehicle i takes.
            let last = k * substeps;
            let plan = &sc.plan;
            // Under a slot assignment by type, the best one for these
            // positions: it is constant near them (where it is unique), so
            // the derivative of the smallest error is that assignment's.
            let end = |i: usize| flights[i].positions[last].map(|v| v.value);
            let mut slot_of: Vec<usize> = (0..n).collect();
            if sc.slot_assignment == SlotAssignment::ByType {
                sc.assigned_error(end, |_| (1.0, 0.0), &mut slot_of);
            }
            let residual: Vec<Vector3<f64>> = (0..n)
                .map(|i| end(i) - end(plan.centre_of[i]) - sc.slots[slot_of[i]])
                .collect();
            let g1: f64 = residual.iter().map(|r| r.norm_squared()).sum();
            if g1 > 0.0 {
                let dg = 1.0 / (2.0 * (g1 / n as f64).sqrt() * n as f64 * sc.solution_tolerance);
                let row = layout.terminal();
                for i in 0..n {
                    // Vehicle i moves its own residual; a centre moves every
                    // residual of its formation the other way.
                    let weight: Vector3<f64> = if plan.centre_of[i] == i {
                        -(0..n)
                            .filter(|&j| j != i && plan.centre_of[j] == i)
                            .map(|j| residual[j])
                            .sum::<Vector3<f64>>()
                    } else {
                        residual[i]
                    };
                    for axis in 0..3 {
                        let coef = dg * 2.0 * weight[axis];
                        add(row, i, coef, &flights[i].positions[last][axis].partials);
                    }
                }
            }
        }

        for (slot, &(r, col)) in jacobian.iter_mut().zip(pattern.entries()) {
            *slot = dense[r * dim + col];
        }

        // The objective, a T + b E: T = n_p dt, and the effort
        // E = sum over vehicles, intervals and controls of (u / scale)^2 dt.
        let (a, b) = self.objective.time_effort_weights().unwrap_or((0.0, 0.0));
        gradient.fill(0.0);
        let dt_at = self.layout.interval_length_index();
        let dt = x[dt_at];
        gradient[dt_at] = a * k as f64;
        if b != 0.0 {
            for i in 0..n {
                for interval in 0..k {
                    for (cix, &scale) in self.control_scale.iter().enumerate() {
                        let at = self.layout.index(i, interval, cix);
                        let r = x[at] / scale;
                        gradient[at] += b * 2.0 * r / scale * dt;
                        gradient[dt_at] += b * r * r;
                    }
                }
            }
        }
        if gradient
            .iter()
            .chain(jacobian.iter())
            .any(|v| !v.is_finite())
        {
            return fail("a derivative is not finite at this decision".into());
        }
        Ok(())
    }
}

/// The dual flight compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,avx")]
unsafe fn fly_dual_avx2<V: Vehicle<S, C>, const S: usize, const C: usize>(
    problem: &FormationProblem<V, S, C>,
    x: &[f64],
    vehicle: usize,
    first: usize,
) -> Option<Flight> {
    problem.fly_dual(x, vehicle, first)
}
