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

/// Most directions one dual flight carries: a vehicle's state, its
/// controls and the interval length, `S + C + 1` (10 for the paper's
/// aircraft). A vehicle with more is offered no exact derivatives.
pub const DIRECTIONS: usize = 32;

/// The dual width for vehicles of `S + C + 1 <= SMALL` directions: three
/// AVX2 registers of derivatives.
const SMALL: usize = 12;

/// One vehicle's dual flight, interval by interval. Within interval `j`
/// the duals carry the directions of the state at the interval's start
/// (`0..S`), the interval's controls (`S..S + C`) and the interval length
/// (`S + C`): ten for the paper's aircraft, whatever the number of
/// intervals. `starts` holds the sensitivity of each interval's start
/// state to all the vehicle's directions, carried from interval to
/// interval through the state-transition matrix of the flight between
/// them, so that a node's derivative along all the vehicle's directions
/// is one product away, formed only for the nodes a constraint needs.
struct Flight<const N: usize> {
    /// Position at every node (node 0 is the initial state).
    positions: Vec<Vector3<Dual<N>>>,
    /// `nodes x limits`, node after node.
    limits: Vec<Dual<N>>,
    /// `intervals x S x directions`: row `s` of interval `j` is the
    /// derivative of state `s` at the start of interval `j`.
    starts: Vec<f64>,
    /// The vehicle's directions, `intervals x C + 1`.
    directions: usize,
    substeps: usize,
    state: usize,
    controls: usize,
}

impl<const N: usize> Flight<N> {
    /// Adds `local` (derivatives of some quantity at `node` along the
    /// interval's local directions) to a row of the Jacobian, as
    /// derivatives along the vehicle's directions: the chain rule through
    /// the interval's start. `row[at + d]` takes the vehicle's control
    /// direction `d` (the row holds the vehicle's controls up to the
    /// node's interval at least, in order), `row[dt_at]` the interval length.
    fn add(&self, node: usize, local: &[f64; N], row: &mut [f64], at: usize, dt_at: usize) {
        let (s_n, c_n, dirs) = (self.state, self.controls, self.directions);
        let j = node.saturating_sub(1) / self.substeps;
        let sens = &self.starts[j * s_n * dirs..(j + 1) * s_n * dirs];
        // Interval j's start depends on the controls of intervals before it
        // and on the interval length only.
        let live = j * c_n;
        let mut dt = local[s_n + c_n];
        {
            let out = &mut row[at..at + live + c_n];
            for (s, &w) in local.iter().enumerate().take(s_n) {
                let sens_row = &sens[s * dirs..(s + 1) * dirs];
                for (o, &r) in out[..live].iter_mut().zip(&sens_row[..live]) {
                    *o += w * r;
                }
                dt += w * sens_row[dirs - 1];
            }
            for (o, &l) in out[live..].iter_mut().zip(&local[s_n..s_n + c_n]) {
                *o += l;
            }
        }
        row[dt_at] += dt;
    }
}

/// `sum_k coef_k a_k`, the partials of a linear combination of duals.
fn combine<const N: usize>(terms: &[(f64, &Dual<N>)]) -> [f64; N] {
    let mut out = [0.0; N];
    for &(coef, d) in terms {
        for (o, &p) in out.iter_mut().zip(&d.partials) {
            *o += coef * p;
        }
    }
    out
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
            && S + C < DIRECTIONS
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
    /// problem's batches use: a dual's derivatives are whole AVX2
    /// registers (the values' bits do not change: nothing is fused).
    fn fly_dual_fast<const N: usize>(&self, x: &[f64], vehicle: usize) -> Option<Flight<N>> {
        match self.simd {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `with_simd` and `Simd::detected` admit a level only
            // when the CPU has its features, and AVX-512 implies AVX2.
            crate::lanes::Simd::Avx512 | crate::lanes::Simd::Avx2 => unsafe {
                fly_dual_avx2(self, x, vehicle)
            },
            _ => self.fly_dual(x, vehicle),
        }
    }

    /// Flies `vehicle` alone on duals of its local directions, interval by
    /// interval (see [`Flight`]); `None` when the flight stops (the model
    /// went singular: no derivative there). `N >= S + C + 1`.
    #[inline(always)]
    fn fly_dual<const N: usize>(&self, x: &[f64], vehicle: usize) -> Option<Flight<N>> {
        let sc = &self.scenario;
        let (k, substeps) = (sc.intervals, sc.substeps);
        let dirs = self.vehicle_directions();
        let v = &sc.vehicles[vehicle];
        let dt = Dual::<N>::variable(x[self.layout.interval_length_index()], S + C);
        let h = dt / substeps as f64;
        let steps = (h, h * 0.5, h / 6.0);
        let nodes = k * substeps + 1;
        let limits = self.path_limits();
        let mut flight = Flight {
            positions: Vec::with_capacity(nodes),
            limits: Vec::with_capacity(nodes * limits),
            starts: vec![0.0; k * S * dirs],
            directions: dirs,
            substeps,
            state: S,
            controls: C,
        };
        let mut values = vec![Dual::constant(0.0); limits];
        let mut note = |state: &SVector<Dual<N>, S>, flight: &mut Flight<N>| {
            let p = v.position(state);
            let (own, zones) = values.split_at_mut(V::ENVELOPE_LIMITS);
            v.envelope_limits(state, own);
            zone_limits(&sc.zones, &p, zones);
            flight.positions.push(p);
            flight.limits.extend_from_slice(&values);
        };
        // The initial state is fixed: its sensitivity (interval 0's start)
        // is zero.
        let mut values_at_start = sc.initial[vehicle];
        for interval in 0..k {
            // The state at the interval's start, as the interval's own
            // directions 0..S: its values are the flight's, bit for bit.
            let mut state = [SVector::<Dual<N>, S>::from_fn(|s, _| {
                Dual::variable(values_at_start[s], s)
            })];
            if interval == 0 {
                note(&state[0], &mut flight);
            }
            let (mut slope, mut sum) = (state, state);
            let start = self.layout.index(vehicle, interval, 0);
            let u = SVector::<Dual<N>, C>::from_fn(|c, _| Dual::variable(x[start + c], S + c));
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
            values_at_start = state[0].map(|d| d.value);
            if interval + 1 < k {
                // The next start's sensitivity: the transition matrix of
                // this interval times this start's, plus the interval's
                // own controls and length.
                let block = S * dirs;
                let (done, next) = flight.starts.split_at_mut((interval + 1) * block);
                let this = &done[interval * block..];
                let next = &mut next[..block];
                for s in 0..S {
                    let local = &state[0][s].partials;
                    let row = &mut next[s * dirs..(s + 1) * dirs];
                    for (r, &w) in local.iter().enumerate().take(S) {
                        for (o, &t) in row.iter_mut().zip(&this[r * dirs..(r + 1) * dirs]) {
                            *o += w * t;
                        }
                    }
                    for c in 0..C {
                        row[interval * C + c] += local[S + c];
                    }
                    row[dirs - 1] += local[S + C];
                }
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
                 effort, its slots or alignment need the terminal heading, or its vehicle \
                 has more than 31 states and controls"
                    .into(),
            );
        }
        if let Err(e) = self.check_decision(x) {
            return fail(e.to_string());
        }
        let offsets = self.row_offsets();
        let entries = offsets[offsets.len() - 1];
        if gradient.len() != self.layout.len() || jacobian.len() != entries {
            return fail(format!(
                "buffers of {} and {} values for a gradient of {} and a Jacobian of {}",
                gradient.len(),
                jacobian.len(),
                self.layout.len(),
                entries
            ));
        }
        jacobian.fill(0.0);
        let filled = if S + C < SMALL {
            self.fill_jacobian::<SMALL>(x, &offsets, jacobian)
        } else {
            self.fill_jacobian::<DIRECTIONS>(x, &offsets, jacobian)
        };
        if let Err(vehicle) = filled {
            return fail(format!("vehicle {vehicle}'s flight stopped early"));
        }

        // The objective, a T + b E: T = n_p dt, and the effort
        // E = sum over vehicles, intervals and controls of (u / scale)^2 dt.
        let sc = &self.scenario;
        let (n, k) = (sc.vehicles.len(), sc.intervals);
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

    /// Where each row of [`jacobian_pattern`](Self::jacobian_pattern)
    /// starts in its entries, and (last) their number: the same lengths,
    /// without building the pattern.
    fn row_offsets(&self) -> Vec<usize> {
        let sc = &self.scenario;
        let layout = self.constraint_layout();
        let (n, k) = (sc.vehicles.len(), sc.intervals);
        let mut lengths = vec![0; layout.len()];
        lengths[layout.terminal()] = self.layout.len();
        for p in 0..n * (n - 1) / 2 {
            for interval in 0..k {
                lengths[layout.safety(p, interval)] = 2 * (interval + 1) * C + 1;
                lengths[layout.communication(p, interval)] = 2 * (interval + 1) * C + 1;
            }
        }
        for i in 0..n {
            for interval in 0..k {
                for l in 0..self.path_limits() {
                    lengths[layout.envelope(i, interval, l)] = (interval + 1) * C + 1;
                }
            }
        }
        let mut offsets = Vec::with_capacity(lengths.len() + 1);
        let mut total = 0;
        offsets.push(0);
        for l in lengths {
            total += l;
            offsets.push(total);
        }
        offsets
    }

    /// Adds the constraint Jacobian at `x` into `jacobian` (zeroed; rows
    /// starting at `offsets`, in the pattern's order), from dual flights `N`
    /// wide; `Err` names a vehicle whose flight stopped.
    fn fill_jacobian<const N: usize>(
        &self,
        x: &[f64],
        offsets: &[usize],
        jacobian: &mut [f64],
    ) -> Result<(), usize> {
        let sc = &self.scenario;
        let layout = self.constraint_layout();
        let (n, k, substeps) = (sc.vehicles.len(), sc.intervals, sc.substeps);
        let limits = self.path_limits();
        let interval_nodes = |interval: usize| {
            // The first interval also holds the initial node.
            let first = if interval == 0 {
                0
            } else {
                1 + interval * substeps
            };
            first..1 + (interval + 1) * substeps
        };
        let mut flights = Vec::with_capacity(n);
        for i in 0..n {
            flights.push(self.fly_dual_fast::<N>(x, i).ok_or(i)?);
        }
        // Adds the derivative `local` of a quantity of `vehicle` at `node` to
        // row `r`, whose entries hold the vehicle's controls from `at` on and
        // the interval length at `dt_at` (the pattern's sorted columns).
        let mut add = |r: usize, vehicle: usize, node: usize, local: &[f64; N], at, dt_at| {
            let row = &mut jacobian[offsets[r]..offsets[r + 1]];
            flights[vehicle].add(node, local, row, at, dt_at);
        };

        // Pairs: the smallest and largest distance of each interval.
        let value = |f: &Flight<N>, node: usize| f.positions[node].map(|c| c.value);
        let mut p = 0;
        for a in 0..n {
            for b in a + 1..n {
                let (fa, fb) = (&flights[a], &flights[b]);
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
                        // g = scale sqrt(d2) + const: dg = scale dd2 / (2 sqrt(d2)),
                        // dd2 = 2 (p_a - p_b) . (dp_a - dp_b).
                        let coef = scale / (2.0 * v.sqrt());
                        let delta = value(fa, node) - value(fb, node);
                        let (pa, pb) = (&fa.positions[node], &fb.positions[node]);
                        let w = |axis: usize| coef * 2.0 * delta[axis];
                        let terms = |p: &Vector3<Dual<N>>, sign: f64| {
                            combine(&[
                                (sign * w(0), &p[0]),
                                (sign * w(1), &p[1]),
                                (sign * w(2), &p[2]),
                            ])
                        };
                        // The row's columns: a's controls of intervals
                        // 0..=interval, then b's, then the interval length.
                        let width = (interval + 1) * C;
                        add(row, a, node, &terms(pa, 1.0), 0, 2 * width);
                        add(row, b, node, &terms(pb, -1.0), width, 2 * width);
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
                        let local = f.limits[node * limits + l].partials;
                        let width = (interval + 1) * C;
                        add(layout.envelope(i, interval, l), i, node, &local, 0, width);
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
        let end = |i: usize| value(&flights[i], last);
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
                let at = &flights[i].positions[last];
                let coef = |axis: usize| dg * 2.0 * weight[axis];
                let local = combine(&[(coef(0), &at[0]), (coef(1), &at[1]), (coef(2), &at[2])]);
                // The terminal row holds every column, in the decision's order.
                let dim = self.layout.len();
                add(
                    layout.terminal(),
                    i,
                    last,
                    &local,
                    self.column(i, 0),
                    dim - 1,
                );
            }
        }
        Ok(())
    }
}

/// The dual flight compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,avx")]
unsafe fn fly_dual_avx2<V: Vehicle<S, C>, const S: usize, const C: usize, const N: usize>(
    problem: &FormationProblem<V, S, C>,
    x: &[f64],
    vehicle: usize,
) -> Option<Flight<N>> {
    problem.fly_dual(x, vehicle)
}
