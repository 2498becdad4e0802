//! The simulation every evaluation runs, written once over [`Real`]: on
//! `f64` for one decision, on [`Lanes`] for a batch of decisions side by
//! side in SIMD lanes, with the same bits in each lane as alone.
//!
//! A lane whose model goes singular stops counting (its measures freeze,
//! as a single simulation's would when it stops) while the other lanes fly
//! on; the batch ends when every lane has stopped or the flight is over.

use nalgebra::{SVector, Vector3};

use crate::lanes::{Mask, Real};

use super::assessment::PathMeasure;
use super::batch::IntervalSink;
use super::measures::{Measures, NodeCheck};
use super::problem::FormationProblem;
use super::scenario::MAX_VEHICLES;
use super::vehicle::Vehicle;

pub(super) const MAX_PAIRS: usize = MAX_VEHICLES * (MAX_VEHICLES - 1) / 2;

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
pub(super) fn pair_index(n: usize, a: usize, b: usize) -> usize {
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
    pub(super) states: &'a mut [SVector<T, S>],
    pub(super) slope: &'a mut [SVector<T, S>],
    pub(super) sum: &'a mut [SVector<T, S>],
    pub(super) controls: &'a mut [SVector<T, C>],
    pub(super) prepared: &'a mut [K],
    pub(super) positions: &'a mut [Vector3<T>],
    pub(super) envelope: &'a mut [T],
    pub(super) pair_min: &'a mut [T],
    pub(super) pair_max: &'a mut [T],
}

/// The buffers of a [`Scratch`], owned, on the heap: for batches, and for
/// vehicles too large for [`on_stack`](FormationProblem::on_stack).
pub(super) struct Buffers<T: Real, K, const S: usize, const C: usize> {
    pub(super) states: Vec<SVector<T, S>>,
    pub(super) slope: Vec<SVector<T, S>>,
    pub(super) sum: Vec<SVector<T, S>>,
    pub(super) controls: Vec<SVector<T, C>>,
    pub(super) prepared: Vec<K>,
    pub(super) positions: Vec<Vector3<T>>,
    pub(super) envelope: Vec<T>,
    pub(super) pair_min: Vec<T>,
    pub(super) pair_max: Vec<T>,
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
pub(super) const STACK_LIMIT: usize = 64 * 1024;

/// Whether one decision's buffers for `MAX_VEHICLES` vehicles with `S`
/// states, `C` controls and prepared controls `K` fit in [`STACK_LIMIT`].
pub(super) const fn fits_on_stack<K, const S: usize, const C: usize>() -> bool {
    let f = std::mem::size_of::<f64>();
    let per_vehicle = 3 * S * f + C * f + std::mem::size_of::<K>() + 4 * f;
    MAX_VEHICLES * per_vehicle + 2 * MAX_PAIRS * f <= STACK_LIMIT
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
pub(super) struct Mark {
    pub(super) measures: Measures<f64>,
    pub(super) envelope: Vec<f64>,
    pub(super) pair_min: Vec<f64>,
    pub(super) pair_max: Vec<f64>,
}

/// What a simulation records for flights resumed along it.
pub(super) struct Recording<const S: usize> {
    /// Every vehicle's state at every node, node after node.
    pub(super) track: Vec<SVector<f64, S>>,
    /// The running measures at the start of each interval, and at the end.
    pub(super) marks: Vec<Mark>,
}

/// A flight of one decision that flew to the end, recorded, with what
/// the constraint vector's sink gathered: what [`Start::Resume`] starts
/// from.
pub(super) struct BaseFlight<'v, V, const S: usize> {
    pub(super) recording: Recording<S>,
    pub(super) sink: IntervalSink<'v, V, f64>,
}

/// One classical RK4 step of size `h` (`half = h / 2`, `sixth = h / 6`)
/// for every vehicle under its control held constant, stage by stage
/// across the fleet: the vehicles' right-hand sides of one stage do not
/// depend on each other, so the processor overlaps them, where a step
/// vehicle after vehicle would wait on each stage's result in turn.
/// `slope` and `sum` are work space.
#[inline(always)]
pub(super) fn rk4_fleet<T: Real, V: Vehicle<S, C>, const S: usize, const C: usize>(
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
            zones: &sc.zones,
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
        for ((p, slot), &c) in nodes
            .positions
            .iter()
            .zip(&sc.slots)
            .zip(&sc.plan.centre_of)
        {
            let centre = nodes.positions[c];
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
    pub(super) fn mark<T: Real>(&self, m: &Measures<T>, nodes: &NodeCheck<'_, '_, V, T>) -> Mark {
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
    pub(super) fn load<T: Real>(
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
}
