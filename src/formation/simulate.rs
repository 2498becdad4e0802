//! The simulation every evaluation runs, written once over [`Real`]: on
//! `f64` for one decision, on [`Lanes`] for a batch of decisions side by
//! side in SIMD lanes, with the same bits in each lane as alone.
//!
//! A lane whose model goes singular stops counting (its measures freeze,
//! as a single simulation's would when it stops) while the other lanes fly
//! on; the batch ends when every lane has stopped or the flight is over.

use nalgebra::{SVector, Vector3};

use crate::lanes::{Lanes, Mask, Real};
use crate::problem::EvaluationResult;

use super::problem::{FormationProblem, Outcome, PathMeasure};
use super::scenario::{MAX_VEHICLES, SlotFrame};
use super::vehicle::Vehicle;

const MAX_PAIRS: usize = MAX_VEHICLES * (MAX_VEHICLES - 1) / 2;

/// What sees each node of a simulation: its time, states and controls.
/// Closures are sinks; the constraint vector's sink is a type of its own so
/// that it compiles into a batch's SIMD code (a closure's body may not be
/// inlined there).
pub(super) trait Sink<T, const S: usize, const C: usize> {
    fn node(&mut self, t: T, states: &[SVector<T, S>], controls: &[SVector<T, C>]);

    /// A node at which only `vehicle` moved off a recorded flight whose
    /// values the sink already holds (see [`Start::Resume`]): a sink may
    /// update only what `vehicle` touches.
    #[inline(always)]
    fn vehicle_node(
        &mut self,
        vehicle: usize,
        t: T,
        states: &[SVector<T, S>],
        controls: &[SVector<T, C>],
    ) {
        let _ = vehicle;
        self.node(t, states, controls);
    }
}

/// The index of pair `(a, b)`, `a < b`, among `n` vehicles' pairs in the
/// order (0, 1), (0, 2), ..., (1, 2), ...
#[inline(always)]
fn pair_index(n: usize, a: usize, b: usize) -> usize {
    a * n - a * (a + 1) / 2 + (b - a - 1)
}

impl<T, F, const S: usize, const C: usize> Sink<T, S, C> for F
where
    F: FnMut(T, &[SVector<T, S>], &[SVector<T, C>]),
{
    #[inline(always)]
    fn node(&mut self, t: T, states: &[SVector<T, S>], controls: &[SVector<T, C>]) {
        self(t, states, controls)
    }
}

/// The buffers of one simulation, `n` vehicles (and pairs) long.
pub(super) struct Scratch<'a, T: Real, K, const S: usize, const C: usize> {
    states: &'a mut [SVector<T, S>],
    slope: &'a mut [SVector<T, S>],
    sum: &'a mut [SVector<T, S>],
    controls: &'a mut [SVector<T, C>],
    prepared: &'a mut [K],
    positions: &'a mut [Vector3<T>],
    envelope: &'a mut [T],
    pair_min: &'a mut [T],
    pair_max: &'a mut [T],
}

/// The buffers of a [`Scratch`], owned, on the heap: for batches, and for
/// vehicles too large for [`on_stack`](FormationProblem::on_stack).
pub(super) struct Buffers<T: Real, K, const S: usize, const C: usize> {
    states: Vec<SVector<T, S>>,
    slope: Vec<SVector<T, S>>,
    sum: Vec<SVector<T, S>>,
    controls: Vec<SVector<T, C>>,
    prepared: Vec<K>,
    positions: Vec<Vector3<T>>,
    envelope: Vec<T>,
    pair_min: Vec<T>,
    pair_max: Vec<T>,
}

impl<T: Real, K: Copy, const S: usize, const C: usize> Buffers<T, K, S, C> {
    pub(super) fn new(vehicles: usize, unused: K) -> Self {
        let zero = T::splat(0.0);
        let pairs = vehicles * vehicles.saturating_sub(1) / 2;
        let states = vec![SVector::<T, S>::from([zero; S]); vehicles];
        Buffers {
            slope: states.clone(),
            sum: states.clone(),
            states,
            controls: vec![SVector::<T, C>::from([zero; C]); vehicles],
            prepared: vec![unused; vehicles],
            positions: vec![Vector3::new(zero, zero, zero); vehicles],
            envelope: vec![zero; vehicles],
            pair_min: vec![zero; pairs],
            pair_max: vec![zero; pairs],
        }
    }

    pub(super) fn scratch(&mut self) -> Scratch<'_, T, K, S, C> {
        Scratch {
            states: &mut self.states,
            slope: &mut self.slope,
            sum: &mut self.sum,
            controls: &mut self.controls,
            prepared: &mut self.prepared,
            positions: &mut self.positions,
            envelope: &mut self.envelope,
            pair_min: &mut self.pair_min,
            pair_max: &mut self.pair_max,
        }
    }
}

/// Largest stack a single evaluation's buffers may take: beyond it (a
/// vehicle with more than about a dozen states) they go on the heap, so
/// that a worker thread's stack does not grow with a user's model.
const STACK_LIMIT: usize = 64 * 1024;

/// Whether one decision's buffers for `MAX_VEHICLES` vehicles with `S`
/// states, `C` controls and prepared controls `K` fit in [`STACK_LIMIT`].
const fn fits_on_stack<K, const S: usize, const C: usize>() -> bool {
    let f = std::mem::size_of::<f64>();
    let per_vehicle = 3 * S * f + C * f + std::mem::size_of::<K>() + 4 * f;
    MAX_VEHICLES * per_vehicle + 2 * MAX_PAIRS * f <= STACK_LIMIT
}

/// What one simulation measures, lane by lane. `stopped` marks the lanes
/// whose model went singular, at `stopped_at`.
#[derive(Clone, Copy)]
pub(super) struct Measures<T: Real> {
    terminal_time: T,
    effort: T,
    g1: T,
    safety: T,
    communication: T,
    envelope: T,
    min_d2: T,
    max_d2: T,
    min_speed: T,
    max_speed: T,
    max_abs_gamma: T,
    stopped: T::Mask,
    stopped_at: T,
}

impl<T: Real> Measures<T> {
    /// Nothing measured yet.
    fn new(terminal_time: T) -> Self {
        let zero = T::splat(0.0);
        Measures {
            terminal_time,
            effort: zero,
            g1: zero,
            safety: zero,
            communication: zero,
            envelope: zero,
            min_d2: T::splat(f64::INFINITY),
            max_d2: zero,
            min_speed: T::splat(f64::INFINITY),
            max_speed: zero,
            max_abs_gamma: zero,
            stopped: <T::Mask as Mask>::splat(false),
            stopped_at: zero,
        }
    }

    /// One decision's measures in every lane.
    fn splat(m: &Measures<f64>) -> Self {
        Measures {
            terminal_time: T::splat(m.terminal_time),
            effort: T::splat(m.effort),
            g1: T::splat(m.g1),
            safety: T::splat(m.safety),
            communication: T::splat(m.communication),
            envelope: T::splat(m.envelope),
            min_d2: T::splat(m.min_d2),
            max_d2: T::splat(m.max_d2),
            min_speed: T::splat(m.min_speed),
            max_speed: T::splat(m.max_speed),
            max_abs_gamma: T::splat(m.max_abs_gamma),
            stopped: <T::Mask as Mask>::splat(m.stopped),
            stopped_at: T::splat(m.stopped_at),
        }
    }

    /// Lane 0's measures.
    fn first_lane(&self) -> Measures<f64> {
        Measures {
            terminal_time: self.terminal_time.lane(0),
            effort: self.effort.lane(0),
            g1: self.g1.lane(0),
            safety: self.safety.lane(0),
            communication: self.communication.lane(0),
            envelope: self.envelope.lane(0),
            min_d2: self.min_d2.lane(0),
            max_d2: self.max_d2.lane(0),
            min_speed: self.min_speed.lane(0),
            max_speed: self.max_speed.lane(0),
            max_abs_gamma: self.max_abs_gamma.lane(0),
            stopped: self.stopped.lane(0),
            stopped_at: self.stopped_at.lane(0),
        }
    }
}

/// Where a simulation starts.
#[derive(Clone, Copy)]
pub(super) enum Start<'b, 'v, V, const S: usize> {
    /// At the scenario's initial states.
    Initial,
    /// At the start of `interval` of `base`, a flight of a decision that
    /// differs from every lane's only in `vehicle`'s controls of `interval`
    /// and later: the other vehicles' states are `base`'s, node by node,
    /// and only `vehicle` is integrated. Every lane gets the bits a flight
    /// from [`Start::Initial`] would give it, since the vehicles do not
    /// act on each other and the intervals before `interval` fly the same.
    Resume {
        interval: usize,
        vehicle: usize,
        base: &'b BaseFlight<'v, V, S>,
    },
}

/// The running measures at the start of an interval, of one decision.
struct Mark {
    measures: Measures<f64>,
    envelope: Vec<f64>,
    pair_min: Vec<f64>,
    pair_max: Vec<f64>,
}

/// What a simulation records for flights resumed along it.
pub(super) struct Recording<const S: usize> {
    /// Every vehicle's state at every node, node after node.
    track: Vec<SVector<f64, S>>,
    /// The running measures at the start of each interval, and at the end.
    marks: Vec<Mark>,
}

/// A flight of one decision that flew to the end, recorded, with what
/// the constraint vector's sink gathered: what [`Start::Resume`] starts
/// from.
pub(super) struct BaseFlight<'v, V, const S: usize> {
    recording: Recording<S>,
    sink: IntervalSink<'v, V, f64>,
}

/// One classical RK4 step of size `h` (`half = h / 2`, `sixth = h / 6`)
/// for every vehicle under its control held constant, stage by stage
/// across the fleet: the vehicles' right-hand sides of one stage do not
/// depend on each other, so the processor overlaps them, where a step
/// vehicle after vehicle would wait on each stage's result in turn.
/// `slope` and `sum` are work space.
#[inline(always)]
fn rk4_fleet<T: Real, V: Vehicle<S, C>, const S: usize, const C: usize>(
    vehicles: &[V],
    states: &mut [SVector<T, S>],
    controls: &[V::Control<T>],
    slope: &mut [SVector<T, S>],
    sum: &mut [SVector<T, S>],
    t: T,
    (h, half, sixth): (T, T, T),
) {
    // Slices of the fleet's length, so that the loops below index them
    // without bounds checks.
    let n = vehicles.len();
    let (states, controls) = (&mut states[..n], &controls[..n]);
    let (slope, sum) = (&mut slope[..n], &mut sum[..n]);
    // The stage times: t, t + h/2 twice, t + h.
    let (mid, end) = (t + half, t + h);
    let along = |s: &SVector<T, S>, k: &SVector<T, S>, a: T| {
        let mut out = *s;
        for j in 0..S {
            out[j] = s[j] + k[j] * a;
        }
        out
    };
    for i in 0..n {
        let k1 = vehicles[i].derivative(t, &states[i], &controls[i]);
        (slope[i], sum[i]) = (k1, k1);
    }
    for i in 0..n {
        let k2 = vehicles[i].derivative(mid, &along(&states[i], &slope[i], half), &controls[i]);
        slope[i] = k2;
        sum[i] = along(&sum[i], &k2, T::splat(2.0));
    }
    for i in 0..n {
        let k3 = vehicles[i].derivative(mid, &along(&states[i], &slope[i], half), &controls[i]);
        slope[i] = k3;
        sum[i] = along(&sum[i], &k3, T::splat(2.0));
    }
    for i in 0..n {
        let k4 = vehicles[i].derivative(end, &along(&states[i], &slope[i], h), &controls[i]);
        for j in 0..S {
            states[i][j] = states[i][j] + (sum[i][j] + k4[j]) * sixth;
        }
    }
}

#[inline(always)]
fn squared_distance<T: Real>(a: &Vector3<T>, b: &Vector3<T>) -> T {
    let (dx, dy, dz) = (a.x - b.x, a.y - b.y, a.z - b.z);
    dx * dx + dy * dy + dz * dz
}

/// `*slot = value.min(*slot)`, and [`raise`] its `max` twin: a running
/// extreme, written back whole.
///
/// Written plainly, the compiler sees a store of a blend of the value just
/// loaded from the same address and makes it a masked store of the lanes
/// that change. On AMD's processors before Zen 4 a 256-bit masked store is
/// microcoded: 3.5 to 3.9 ns against 0.5 to 0.6 for a minimum and a plain
/// store, measured on a Zen 2 (EPYC 7002), and every node of a batch has
/// two of them per pair. Passing the address through [`std::hint::black_box`]
/// hides that it is the one loaded, so the store stays a plain one. That
/// changes no value: the barrier is a hint to the optimiser only, and a
/// single `f64` (no blend to fold) is stored plainly.
#[inline(always)]
fn lower<T: Real>(slot: &mut T, value: T) {
    let new = value.min(*slot);
    store_whole(slot, new);
}

/// `*slot = value.max(*slot)`, written back whole (see [`lower`]).
#[inline(always)]
fn raise<T: Real>(slot: &mut T, value: T) {
    let new = value.max(*slot);
    store_whole(slot, new);
}

#[inline(always)]
fn store_whole<T: Real>(slot: &mut T, value: T) {
    if T::LANES == 1 {
        *slot = value;
    } else {
        *std::hint::black_box(slot) = value;
    }
}

/// What the check of a node needs: the constants, and the measures it
/// keeps up to date in the lanes still flying.
struct NodeCheck<'s, 'w, V, T> {
    vehicles: &'s [V],
    integral: bool,
    d_safe: f64,
    d_comm: f64,
    positions: &'w mut [Vector3<T>],
    envelope: &'w mut [T],
    pair_min: &'w mut [T],
    pair_max: &'w mut [T],
}

impl<V, T: Real> NodeCheck<'_, '_, V, T> {
    /// Checks one node in the lanes still flying: envelope, pair
    /// distances, extremes. `weight` is the node's share of the time
    /// integral (none at the initial node).
    #[inline(always)]
    fn check<const DETAIL: bool, const S: usize, const C: usize>(
        &mut self,
        weight: Option<T>,
        alive: T::Mask,
        states: &[SVector<T, S>],
        controls: &[SVector<T, C>],
        m: &mut Measures<T>,
    ) where
        V: Vehicle<S, C>,
    {
        let n = self.vehicles.len();
        for i in 0..n {
            let vehicle = &self.vehicles[i];
            let p = vehicle.position(&states[i]);
            let at = &mut self.positions[i];
            for a in 0..3 {
                at[a] = T::select(alive, p[a], at[a]);
            }
            let e = vehicle.envelope_violation(&states[i]);
            let old = self.envelope[i];
            let updated = match (self.integral, weight) {
                (true, Some(w)) => old + e * w,
                (true, None) => old,
                (false, _) => e.max(old),
            };
            self.envelope[i] = T::select(alive, updated, old);
            if DETAIL {
                note_speeds(vehicle, alive, &states[i], &controls[i], m);
            }
        }
        let (safe2, comm2) = (
            T::splat(self.d_safe * self.d_safe),
            T::splat(self.d_comm * self.d_comm),
        );
        // Pairs in the order (0, 1), (0, 2), ..., (1, 2), ...: the order of
        // the extremes' slots. Iterators, not indices, so that the loop
        // carries no bounds checks (8 % of a batch is this loop).
        let positions = &*self.positions;
        let mut extremes = self.pair_min.iter_mut().zip(self.pair_max.iter_mut());
        for (i, a) in positions.iter().enumerate() {
            for (b, (lo, hi)) in positions[i + 1..].iter().zip(extremes.by_ref()) {
                // A stopped lane's positions are frozen, so its distance is
                // one already counted: the extremes need no mask.
                let d2 = squared_distance(a, b);
                lower(lo, d2);
                raise(hi, d2);
                if let (true, Some(w)) = (self.integral, weight) {
                    let d = d2.sqrt();
                    let inside = alive & d2.lt(safe2);
                    m.safety =
                        T::select(inside, m.safety + (T::splat(self.d_safe) - d) * w, m.safety);
                    let beyond = alive & d2.gt(comm2);
                    m.communication = T::select(
                        beyond,
                        m.communication + (d - self.d_comm) * w,
                        m.communication,
                    );
                }
            }
        }
    }
}

impl<V, T: Real> NodeCheck<'_, '_, V, T> {
    /// [`check`](Self::check) of the pairs `vehicle` is in and of its
    /// envelope, for a flight resumed off a recorded one (see
    /// [`Start::Resume`]) whose other values are restored at the end:
    /// only with the worst-value path measure, whose measures are kept
    /// pair by pair and vehicle by vehicle.
    #[inline(always)]
    fn check_vehicle<const S: usize, const C: usize>(
        &mut self,
        vehicle: usize,
        alive: T::Mask,
        states: &[SVector<T, S>],
    ) where
        V: Vehicle<S, C>,
    {
        let n = self.vehicles.len();
        for ((v, state), at) in self
            .vehicles
            .iter()
            .zip(states)
            .zip(self.positions.iter_mut())
        {
            let p = v.position(state);
            for a in 0..3 {
                at[a] = T::select(alive, p[a], at[a]);
            }
        }
        let e = self.vehicles[vehicle].envelope_violation(&states[vehicle]);
        let old = self.envelope[vehicle];
        self.envelope[vehicle] = T::select(alive, e.max(old), old);
        let here = self.positions[vehicle];
        for other in (0..n).filter(|&j| j != vehicle) {
            let p = pair_index(n, vehicle.min(other), vehicle.max(other));
            let d2 = squared_distance(&here, &self.positions[other]);
            lower(&mut self.pair_min[p], d2);
            raise(&mut self.pair_max[p], d2);
        }
    }
}

/// The speed and flight-path extremes of one vehicle at one node, lane by
/// lane, from the vehicle's own velocity.
fn note_speeds<T: Real, V: Vehicle<S, C>, const S: usize, const C: usize>(
    vehicle: &V,
    alive: T::Mask,
    state: &SVector<T, S>,
    control: &SVector<T, C>,
    m: &mut Measures<T>,
) {
    let velocity =
        |l: usize| vehicle.velocity(&state.map(|v| v.lane(l)), &control.map(|v| v.lane(l)));
    let speeds = T::from_lanes(|l| velocity(l).norm());
    let climbs = T::from_lanes(|l| {
        let vel = velocity(l);
        let speed = vel.norm();
        if speed > 0.0 {
            (-vel.z / speed).clamp(-1.0, 1.0).asin().abs()
        } else {
            0.0
        }
    });
    m.min_speed = T::select(alive, speeds.min(m.min_speed), m.min_speed);
    m.max_speed = T::select(alive, speeds.max(m.max_speed), m.max_speed);
    m.max_abs_gamma = T::select(alive, climbs.max(m.max_abs_gamma), m.max_abs_gamma);
}

/// The terminal error g1 of eq. (19) with each slot turned from the
/// formation's frame (x along the centre's horizontal velocity) into the
/// world's. A centre with no horizontal velocity keeps the world's axes.
fn heading_frame_error(
    slots: &[Vector3<f64>],
    centre: usize,
    velocity: Vector3<f64>,
    position: impl Fn(usize) -> Vector3<f64>,
) -> f64 {
    let horizontal = velocity.x.hypot(velocity.y);
    let (cos, sin) = if horizontal > 0.0 && horizontal.is_finite() {
        (velocity.x / horizontal, velocity.y / horizontal)
    } else {
        (1.0, 0.0)
    };
    let c = position(centre);
    slots
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let target = Vector3::new(cos * s.x - sin * s.y, sin * s.x + cos * s.y, s.z);
            (position(i) - c - target).norm_squared()
        })
        .sum()
}

impl<V: Vehicle<S, C>, const S: usize, const C: usize> FormationProblem<V, S, C> {
    /// Simulates the decisions `rows` (one per lane of `T`), calling `sink`
    /// with each node's time, states and controls while any lane flies.
    /// `DETAIL` adds the speed and flight-path extremes, which cost a
    /// square root and an arcsine per vehicle and node and which the
    /// engines do not need.
    ///
    /// `start` says where the flight begins; `record`, when given, keeps
    /// lane 0's states and running measures for flights resumed along it.
    #[inline(always)]
    pub(super) fn run<T: Real, const DETAIL: bool, const RESUME: bool>(
        &self,
        rows: &[&[f64]],
        w: &mut Scratch<'_, T, V::Control<T>, S, C>,
        sink: &mut impl Sink<T, S, C>,
        start: Start<'_, '_, V, S>,
        mut record: Option<&mut Recording<S>>,
    ) -> Measures<T> {
        let sc = &self.scenario;
        let n = sc.vehicles.len();
        let pairs = n * (n - 1) / 2;
        let substeps = sc.substeps;
        let length_at = self.layout.interval_length_index();
        let dt = T::from_lanes(|l| rows[l][length_at]);
        let h = dt / substeps as f64;
        let steps = (h, h * 0.5, h / 6.0);
        let (d_safe, d_comm) = (sc.safety_distance, sc.communication_distance);
        let integral = self.path_measure == PathMeasure::Integral;
        let zero = T::splat(0.0);

        let Scratch {
            states,
            slope,
            sum,
            controls,
            prepared,
            positions,
            envelope,
            pair_min,
            pair_max,
        } = w;
        // The vehicles integrated; the others, when resuming, follow the
        // base flight's track. `RESUME` is a constant so that a flight from
        // the start compiles without the branches resuming takes (they
        // cost 2 to 4 % of a batch).
        let (first, live, track) = match start {
            Start::Resume {
                interval,
                vehicle,
                base,
            } if RESUME => (
                interval,
                vehicle..vehicle + 1,
                Some(&base.recording.track[..]),
            ),
            _ => (0, 0..n, None),
        };
        let mut m = Measures::new(dt * sc.intervals as f64);
        match start {
            Start::Resume { base, .. } if RESUME && first > 0 => {
                let node = first * substeps * n;
                for (i, state) in states.iter_mut().enumerate() {
                    *state = base.recording.track[node + i].map(T::splat);
                    positions[i] = sc.vehicles[i].position(state);
                }
                let mark = &base.recording.marks[first];
                m = Measures {
                    terminal_time: m.terminal_time,
                    ..Measures::splat(&mark.measures)
                };
                for (to, &from) in envelope.iter_mut().zip(&mark.envelope) {
                    *to = T::splat(from);
                }
                for (to, &from) in pair_min.iter_mut().zip(&mark.pair_min) {
                    *to = T::splat(from);
                }
                for (to, &from) in pair_max.iter_mut().zip(&mark.pair_max) {
                    *to = T::splat(from);
                }
            }
            _ => {
                for (state, initial) in states.iter_mut().zip(&sc.initial) {
                    *state = initial.map(T::splat);
                }
                envelope.fill(zero);
                pair_min.fill(T::splat(f64::INFINITY));
                pair_max.fill(zero);
            }
        }
        let mut alive = <T::Mask as Mask>::splat(true);

        let mut nodes = NodeCheck {
            vehicles: &sc.vehicles,
            integral,
            d_safe,
            d_comm,
            positions,
            envelope,
            pair_min,
            pair_max,
        };
        if first == 0 {
            self.load(rows, 0, controls, prepared);
            nodes.check::<DETAIL, S, C>(None, alive, states, controls, &mut m);
            sink.node(zero, states, controls);
            if let Some(r) = record.as_deref_mut() {
                r.track.extend(states.iter().map(|s| s.map(|v| v.lane(0))));
            }
        }

        'run: for interval in first..sc.intervals {
            self.load(rows, interval, controls, prepared);
            if let Some(r) = record.as_deref_mut() {
                r.marks.push(self.mark(&m, &nodes));
            }
            for u in controls.iter() {
                for (k, &scale) in self.control_scale.iter().enumerate() {
                    let r = u[k] / scale;
                    m.effort = T::select(alive, m.effort + r * r * dt, m.effort);
                }
            }
            for sub in 0..substeps {
                let step = (interval * substeps + sub) as f64;
                let mut ok = alive;
                if let (true, Some(track)) = (RESUME, track) {
                    let l = live.clone();
                    rk4_fleet(
                        &sc.vehicles[l.clone()],
                        &mut states[l.clone()],
                        &prepared[l.clone()],
                        &mut slope[l.clone()],
                        &mut sum[l],
                        h * step,
                        steps,
                    );
                    let node = (interval * substeps + sub + 1) * n;
                    for (i, state) in states.iter_mut().enumerate() {
                        if live.contains(&i) {
                            ok = ok & sc.vehicles[i].is_integrable(state);
                        } else {
                            // It flew the track to the end.
                            *state = track[node + i].map(T::splat);
                        }
                    }
                } else {
                    rk4_fleet(&sc.vehicles, states, prepared, slope, sum, h * step, steps);
                    // A loop, not `zip(..).fold(..)`: the compiler kept that
                    // fold out of line, where it lost the batch's instruction
                    // set (5 % of an AVX-512 batch, in SSE2).
                    for (vehicle, state) in sc.vehicles.iter().zip(states.iter()) {
                        ok = ok & vehicle.is_integrable(state);
                    }
                }
                let stopped = alive & !ok;
                if stopped.any() {
                    m.stopped = m.stopped | stopped;
                    m.stopped_at = T::select(stopped, h * step, m.stopped_at);
                    alive = ok;
                    if !alive.any() {
                        break 'run;
                    }
                }
                let t_node = h * (step + 1.0);
                if RESUME && track.is_some() {
                    if integral {
                        // The integrals run over every pair in turn.
                        nodes.check::<DETAIL, S, C>(Some(h), alive, states, controls, &mut m);
                    } else {
                        nodes.check_vehicle::<S, C>(live.start, alive, states);
                    }
                    sink.vehicle_node(live.start, t_node, states, controls);
                } else {
                    nodes.check::<DETAIL, S, C>(Some(h), alive, states, controls, &mut m);
                    sink.node(t_node, states, controls);
                }
                if let Some(r) = record.as_deref_mut() {
                    r.track.extend(states.iter().map(|s| s.map(|v| v.lane(0))));
                }
            }
        }

        if let Some(r) = record {
            r.marks.push(self.mark(&m, &nodes));
        }
        if let (true, Start::Resume { vehicle, base, .. }) = (RESUME && !integral, start) {
            // What only the other vehicles touch is the base's, as it
            // ended; a lane that stopped early is flown again in full.
            let end = &base.recording.marks[sc.intervals];
            for (i, e) in nodes.envelope.iter_mut().enumerate() {
                if i != vehicle {
                    *e = T::splat(end.envelope[i]);
                }
            }
            let mut p = 0;
            for a in 0..n {
                for b in a + 1..n {
                    if a != vehicle && b != vehicle {
                        nodes.pair_min[p] = T::splat(end.pair_min[p]);
                        nodes.pair_max[p] = T::splat(end.pair_max[p]);
                    }
                    p += 1;
                }
            }
        }
        for p in 0..pairs {
            m.min_d2 = nodes.pair_min[p].min(m.min_d2);
            m.max_d2 = nodes.pair_max[p].max(m.max_d2);
            if !integral {
                let (dmin, dmax) = (nodes.pair_min[p].sqrt(), nodes.pair_max[p].sqrt());
                m.safety = m.safety + (T::splat(d_safe) - dmin).max(zero);
                m.communication = m.communication + (dmax - d_comm).max(zero);
            }
        }
        m.envelope = nodes.envelope.iter().fold(zero, |a, &e| a + e);

        // Terminal error, eq. (19), at the last node each lane reached: a
        // lane that stopped is measured where it stopped, a fair measure of
        // how far off it was. Slots in the heading frame need the centre's
        // heading at T, which `outcome` measures lane by lane for the lanes
        // that flew to the end (a lane that stopped keeps this world-frame
        // error: its state where it stopped is gone, and its violation is
        // dominated by the stop anyway).
        let centre = nodes.positions[sc.centre];
        for (p, slot) in nodes.positions.iter().zip(&sc.slots) {
            let (dx, dy, dz) = (
                (p.x - centre.x) - slot.x,
                (p.y - centre.y) - slot.y,
                (p.z - centre.z) - slot.z,
            );
            m.g1 = m.g1 + (dx * dx + dy * dy + dz * dz);
        }
        m
    }

    /// Lane 0's running measures.
    fn mark<T: Real>(&self, m: &Measures<T>, nodes: &NodeCheck<'_, '_, V, T>) -> Mark {
        let first_lane = |v: &[T]| v.iter().map(|e| e.lane(0)).collect();
        Mark {
            measures: m.first_lane(),
            envelope: first_lane(nodes.envelope),
            pair_min: first_lane(nodes.pair_min),
            pair_max: first_lane(nodes.pair_max),
        }
    }

    /// The controls of `interval`, lane by lane, and what the vehicles
    /// prepare of them.
    #[inline(always)]
    fn load<T: Real>(
        &self,
        rows: &[&[f64]],
        interval: usize,
        controls: &mut [SVector<T, C>],
        prepared: &mut [V::Control<T>],
    ) {
        for (i, (u, p)) in controls.iter_mut().zip(prepared.iter_mut()).enumerate() {
            let start = self.layout.index(i, interval, 0);
            for k in 0..C {
                u[k] = T::from_lanes(|l| rows[l][start + k]);
            }
            *p = self.scenario.vehicles[i].prepare(u);
        }
    }

    /// Lane `lane` of what [`run`](Self::run) measured, with the terminal
    /// alignment of a lane that flew to the end.
    pub(super) fn outcome<T: Real>(
        &self,
        m: &Measures<T>,
        w: &Scratch<'_, T, V::Control<T>, S, C>,
        lane: usize,
    ) -> Outcome {
        let aborted_at = m.stopped.lane(lane).then(|| m.stopped_at.lane(lane));
        let alignment = if aborted_at.is_none() && !self.scenario.alignment.is_off() {
            let n = self.scenario.vehicles.len();
            let state = |i: usize| w.states[i].map(|v| v.lane(lane));
            let control = |i: usize| w.controls[i].map(|v| v.lane(lane));
            if fits_on_stack::<V::Control<f64>, S, C>() {
                let mut states = [SVector::<f64, S>::from([0.0; S]); MAX_VEHICLES];
                let mut controls = [SVector::<f64, C>::from([0.0; C]); MAX_VEHICLES];
                for i in 0..n {
                    (states[i], controls[i]) = (state(i), control(i));
                }
                self.alignment_error(&states[..n], &controls[..n])
            } else {
                let states: Vec<_> = (0..n).map(state).collect();
                let controls: Vec<_> = (0..n).map(control).collect();
                self.alignment_error(&states, &controls)
            }
        } else {
            0.0
        };
        let g1 = match self.scenario.slot_frame {
            SlotFrame::Heading if aborted_at.is_none() => {
                let c = self.scenario.centre;
                let velocity = self.scenario.vehicles[c].velocity(
                    &w.states[c].map(|v| v.lane(lane)),
                    &w.controls[c].map(|v| v.lane(lane)),
                );
                let position = |i: usize| w.positions[i].map(|v| v.lane(lane));
                heading_frame_error(&self.scenario.slots, c, velocity, position)
            }
            _ => m.g1.lane(lane),
        };
        Outcome {
            terminal_time: m.terminal_time.lane(lane),
            effort: m.effort.lane(lane),
            g1,
            safety: m.safety.lane(lane),
            communication: m.communication.lane(lane),
            envelope: m.envelope.lane(lane),
            alignment,
            min_d2: m.min_d2.lane(lane),
            max_d2: m.max_d2.lane(lane),
            min_speed: m.min_speed.lane(lane),
            max_speed: m.max_speed.lane(lane),
            max_abs_gamma: m.max_abs_gamma.lane(lane),
            aborted_at,
        }
    }

    /// Runs `f` on buffers for one decision on `f64`: on the stack (an
    /// evaluation allocates nothing) when they fit in [`STACK_LIMIT`], on
    /// the heap otherwise.
    #[inline(always)]
    fn on_stack<R>(&self, f: impl FnOnce(&mut Scratch<'_, f64, V::Control<f64>, S, C>) -> R) -> R {
        let n = self.scenario.vehicles.len();
        let pairs = n * (n - 1) / 2;
        let unused = self.scenario.vehicles[0].prepare(&SVector::from([0.0; C]));
        if !fits_on_stack::<V::Control<f64>, S, C>() {
            return f(&mut Buffers::new(n, unused).scratch());
        }
        let mut states = [SVector::<f64, S>::from([0.0; S]); MAX_VEHICLES];
        let mut slope = states;
        let mut sum = states;
        let mut controls = [SVector::<f64, C>::from([0.0; C]); MAX_VEHICLES];
        let mut prepared = [unused; MAX_VEHICLES];
        let mut positions = [Vector3::<f64>::zeros(); MAX_VEHICLES];
        let mut envelope = [0.0f64; MAX_VEHICLES];
        let mut pair_min = [0.0f64; MAX_PAIRS];
        let mut pair_max = [0.0f64; MAX_PAIRS];
        f(&mut Scratch {
            states: &mut states[..n],
            slope: &mut slope[..n],
            sum: &mut sum[..n],
            controls: &mut controls[..n],
            prepared: &mut prepared[..n],
            positions: &mut positions[..n],
            envelope: &mut envelope[..n],
            pair_min: &mut pair_min[..pairs],
            pair_max: &mut pair_max[..pairs],
        })
    }

    /// Simulates one decision on `f64`; `sink` sees every node.
    pub(super) fn simulate_with<const DETAIL: bool>(
        &self,
        x: &[f64],
        sink: &mut impl Sink<f64, S, C>,
    ) -> Outcome {
        self.on_stack(|w| {
            let m = self.run::<f64, DETAIL, false>(&[x], w, sink, Start::Initial, None);
            self.outcome(&m, w, 0)
        })
    }

    /// Simulates one decision on `f64` and writes its constraint vector
    /// (`g`, as [`ConstraintLayout`](super::ConstraintLayout) orders it;
    /// NaN if the simulation stopped early).
    pub(super) fn simulate_constraints(&self, x: &[f64], g: &mut [f64]) -> Outcome {
        let mut sink = IntervalSink::<V, f64>::new(self);
        self.on_stack(|w| {
            let m = self.run::<f64, false, false>(&[x], w, &mut sink, Start::Initial, None);
            let o = self.outcome(&m, w, 0);
            self.fill_constraints(&sink, &o, 0, g);
            o
        })
    }

    /// Evaluates the rows of `points` `W` at a time in [`Lanes<W>`]; a
    /// last, partial batch repeats its last row in the spare lanes. With
    /// `constraints` (`counts` entries a row), writes each row's
    /// constraint vector as well.
    #[inline(always)]
    pub(super) fn evaluate_lanes<const W: usize>(
        &self,
        points: &[f64],
        constraints: Option<&mut [f64]>,
        out: &mut [EvaluationResult],
    ) {
        let dim = self.layout.len();
        let width = self.constraint_layout().len();
        let zero = Lanes::<W>::splat(0.0);
        let unused = self.scenario.vehicles[0].prepare(&SVector::from([zero; C]));
        let mut buffers = Buffers::<Lanes<W>, _, S, C>::new(self.scenario.vehicles.len(), unused);
        let mut w = buffers.scratch();
        // The per-interval extremes are gathered only for constraint rows.
        let mut constraints = constraints.map(|g| (g, IntervalSink::<V, Lanes<W>>::new(self)));
        let mut count = out.len().min(points.len() / dim.max(1));
        if let Some((g, _)) = &constraints {
            count = count.min(g.len() / width.max(1));
        }
        for (batch, results) in out[..count].chunks_mut(W).enumerate() {
            let first = batch * W;
            let rows: [&[f64]; W] = std::array::from_fn(|l| {
                let r = first + l.min(results.len() - 1);
                &points[r * dim..(r + 1) * dim]
            });
            match constraints.as_mut() {
                None => {
                    let m = self.run::<Lanes<W>, false, false>(
                        &rows,
                        &mut w,
                        &mut Quiet,
                        Start::Initial,
                        None,
                    );
                    for (lane, slot) in results.iter_mut().enumerate() {
                        *slot = Ok(self.evaluation(rows[lane], &self.outcome(&m, &w, lane)));
                    }
                }
                Some((g, sink)) => {
                    sink.reset();
                    let m = self.run::<Lanes<W>, false, false>(
                        &rows,
                        &mut w,
                        sink,
                        Start::Initial,
                        None,
                    );
                    for (lane, slot) in results.iter_mut().enumerate() {
                        let o = self.outcome(&m, &w, lane);
                        let at = (first + lane) * width;
                        self.fill_constraints(sink, &o, lane, &mut g[at..at + width]);
                        *slot = Ok(self.evaluation(rows[lane], &o));
                    }
                }
            }
        }
    }

    /// Lane `lane`'s constraint vector from what `sink` gathered and the
    /// lane's outcome `o`.
    pub(super) fn fill_constraints<T: Real>(
        &self,
        sink: &IntervalSink<'_, V, T>,
        o: &Outcome,
        lane: usize,
        g: &mut [f64],
    ) {
        if o.aborted_at.is_some() {
            // Nothing is known of the intervals not flown.
            g.fill(f64::NAN);
            return;
        }
        let sc = &self.scenario;
        let layout = self.constraint_layout();
        let (n, k) = (sc.vehicles.len(), sc.intervals);
        g[layout.terminal()] =
            ((o.g1 / n as f64).sqrt() - self.terminal_tolerance) / sc.solution_tolerance;
        if let Some(a) = layout.alignment() {
            g[a] = o.alignment;
        }
        for p in 0..layout.pairs() {
            for interval in 0..k {
                let at = p * k + interval;
                g[layout.safety(p, interval)] =
                    (sc.safety_distance - sink.pair_min[at].lane(lane).sqrt()) / sc.safety_distance;
                g[layout.communication(p, interval)] = (sink.pair_max[at].lane(lane).sqrt()
                    - sc.communication_distance)
                    / sc.communication_distance;
            }
        }
        let first = layout.envelope(0, 0, 0);
        for (slot, e) in g[first..].iter_mut().zip(&sink.envelope) {
            *slot = e.lane(lane);
        }
    }
}

/// A sink that looks at nothing.
pub(super) struct Quiet;

impl<T, const S: usize, const C: usize> Sink<T, S, C> for Quiet {
    #[inline(always)]
    fn node(&mut self, _t: T, _states: &[SVector<T, S>], _controls: &[SVector<T, C>]) {}
}

/// Gathers, lane by lane, what the constraint vector is made of: per pair
/// and interval the smallest and largest squared distance, per vehicle,
/// interval and envelope limit the largest value, over the interval's
/// nodes (the first interval also holds the initial node).
pub(super) struct IntervalSink<'v, V, T> {
    vehicles: &'v [V],
    intervals: usize,
    substeps: usize,
    limits: usize,
    node: usize,
    pair_min: Vec<T>,
    pair_max: Vec<T>,
    envelope: Vec<T>,
    positions: Vec<Vector3<T>>,
    values: Vec<T>,
}

impl<'v, V, T: Real> IntervalSink<'v, V, T> {
    pub(super) fn new<const S: usize, const C: usize>(
        problem: &'v FormationProblem<V, S, C>,
    ) -> Self
    where
        V: Vehicle<S, C>,
    {
        let sc = &problem.scenario;
        let (n, k, limits) = (sc.vehicles.len(), sc.intervals, V::ENVELOPE_LIMITS);
        let pairs = n * (n - 1) / 2;
        let zero = T::splat(0.0);
        let mut sink = IntervalSink {
            vehicles: &sc.vehicles,
            intervals: k,
            substeps: sc.substeps,
            limits,
            node: 0,
            pair_min: vec![zero; pairs * k],
            pair_max: vec![zero; pairs * k],
            envelope: vec![zero; n * k * limits],
            positions: vec![Vector3::new(zero, zero, zero); n],
            values: vec![zero; limits],
        };
        sink.reset();
        sink
    }

    pub(super) fn reset(&mut self) {
        self.node = 0;
        self.pair_min.fill(T::splat(f64::INFINITY));
        self.pair_max.fill(T::splat(0.0));
        self.envelope.fill(T::splat(f64::NEG_INFINITY));
    }

    /// As after `base`'s nodes before `interval`, for a flight in which
    /// only `vehicle` departs from `base` from `interval` on: `vehicle`'s
    /// slots (its envelope's and its pairs') of `interval` and later are
    /// reset, every other slot is `base`'s in every lane.
    fn resume(&mut self, base: &IntervalSink<'_, V, f64>, interval: usize, vehicle: usize) {
        self.node = if interval == 0 {
            0
        } else {
            // Node 0 and the nodes of intervals 0 to interval - 1.
            1 + interval * self.substeps
        };
        let (n, k, limits) = (self.positions.len(), self.intervals, self.limits);
        let mut p = 0;
        for a in 0..n {
            for b in a + 1..n {
                let departs = a == vehicle || b == vehicle;
                for j in 0..k {
                    let at = p * k + j;
                    (self.pair_min[at], self.pair_max[at]) = if departs && j >= interval {
                        (T::splat(f64::INFINITY), T::splat(0.0))
                    } else {
                        (T::splat(base.pair_min[at]), T::splat(base.pair_max[at]))
                    };
                }
                p += 1;
            }
        }
        for (slot, (to, &from)) in self.envelope.iter_mut().zip(&base.envelope).enumerate() {
            let (i, j) = (slot / (k * limits), (slot / limits) % k);
            *to = if i == vehicle && j >= interval {
                T::splat(f64::NEG_INFINITY)
            } else {
                T::splat(from)
            };
        }
    }
}

impl<V: Vehicle<S, C>, const S: usize, const C: usize> FormationProblem<V, S, C> {
    /// Flies `x` on `f64` with the constraint vector's sink, recording
    /// what flights resumed along it need; `None` when the flight stopped
    /// early (nothing after the stop is known).
    pub(super) fn fly_base(&self, x: &[f64]) -> Option<BaseFlight<'_, V, S>> {
        let sc = &self.scenario;
        let nodes = sc.intervals * sc.substeps + 1;
        let mut recording = Recording {
            track: Vec::with_capacity(nodes * sc.vehicles.len()),
            marks: Vec::with_capacity(sc.intervals + 1),
        };
        let mut sink = IntervalSink::<V, f64>::new(self);
        let m = self.on_stack(|w| {
            self.run::<f64, false, false>(&[x], w, &mut sink, Start::Initial, Some(&mut recording))
        });
        (!m.stopped).then_some(BaseFlight { recording, sink })
    }

    /// Flies the decisions `rows` (one per lane), each differing from
    /// `base`'s only in `vehicle`'s controls of `interval` and later,
    /// from `base`'s state at `interval` (see [`Start::Resume`]), and
    /// writes lane `l`'s result and constraint vector through `write(l,
    /// evaluation, outcome-filled constraints)`.
    #[inline(always)]
    pub(super) fn resume_lanes<const W: usize>(
        &self,
        base: &BaseFlight<'_, V, S>,
        (vehicle, interval): (usize, usize),
        rows: &[&[f64]; W],
        w: &mut Scratch<'_, Lanes<W>, V::Control<Lanes<W>>, S, C>,
        sink: &mut IntervalSink<'_, V, Lanes<W>>,
        mut write: impl FnMut(usize, &Outcome, &IntervalSink<'_, V, Lanes<W>>),
    ) {
        sink.resume(&base.sink, interval, vehicle);
        let start = Start::Resume {
            interval,
            vehicle,
            base,
        };
        let m = self.run::<Lanes<W>, false, true>(rows, w, sink, start, None);
        for lane in 0..W {
            let o = self.outcome(&m, w, lane);
            write(lane, &o, sink);
        }
    }
}

impl<V: Vehicle<S, C>, T: Real, const S: usize, const C: usize> Sink<T, S, C>
    for IntervalSink<'_, V, T>
{
    #[inline(always)]
    fn node(&mut self, _t: T, states: &[SVector<T, S>], _controls: &[SVector<T, C>]) {
        // Node 0 is the initial state; node m > 0 ends a sub-step of
        // interval (m - 1) / substeps.
        let interval = self.node.saturating_sub(1) / self.substeps;
        self.node += 1;
        let (k, limits) = (self.intervals, self.limits);
        for (i, (state, vehicle)) in states.iter().zip(self.vehicles).enumerate() {
            self.positions[i] = vehicle.position(state);
            vehicle.envelope_limits(state, &mut self.values);
            for (l, &v) in self.values.iter().enumerate() {
                let slot = &mut self.envelope[(i * k + interval) * limits + l];
                raise(slot, v);
            }
        }
        let n = states.len();
        let mut p = 0;
        for i in 0..n {
            for j in i + 1..n {
                let d2 = squared_distance(&self.positions[i], &self.positions[j]);
                let at = p * k + interval;
                lower(&mut self.pair_min[at], d2);
                raise(&mut self.pair_max[at], d2);
                p += 1;
            }
        }
    }

    #[inline(always)]
    fn vehicle_node(
        &mut self,
        vehicle: usize,
        _t: T,
        states: &[SVector<T, S>],
        _controls: &[SVector<T, C>],
    ) {
        let interval = self.node.saturating_sub(1) / self.substeps;
        self.node += 1;
        let (n, k, limits) = (states.len(), self.intervals, self.limits);
        for (i, (state, v)) in states.iter().zip(self.vehicles).enumerate() {
            self.positions[i] = v.position(state);
        }
        self.vehicles[vehicle].envelope_limits(&states[vehicle], &mut self.values);
        for (l, &v) in self.values.iter().enumerate() {
            let slot = &mut self.envelope[(vehicle * k + interval) * limits + l];
            raise(slot, v);
        }
        let here = self.positions[vehicle];
        for other in (0..n).filter(|&j| j != vehicle) {
            let p = pair_index(n, vehicle.min(other), vehicle.max(other));
            let d2 = squared_distance(&here, &self.positions[other]);
            let at = p * k + interval;
            lower(&mut self.pair_min[at], d2);
            raise(&mut self.pair_max[at], d2);
        }
    }
}
