//! The simulation's entry points on a [`FormationProblem`]: one
//! decision's outcome, a batch of decisions in SIMD lanes, the constraint
//! vector, and flights resumed along a recorded one.

use nalgebra::{SVector, Vector3};

use crate::lanes::{Lanes, Mask, Real};
use crate::problem::EvaluationResult;

use super::assessment::Outcome;
use super::assignment::{SlotAssignment, heading_rotation};
use super::measures::{Measures, lower, raise, squared_distance};
use super::problem::FormationProblem;
use super::scenario::{MAX_VEHICLES, SlotFrame};
use super::simulate::{
    BaseFlight, Buffers, MAX_PAIRS, Recording, Scratch, Sink, Start, fits_on_stack, pair_index,
};
use super::vehicle::Vehicle;
use super::zones::{NoFlyZone, zone_limits};

impl<V: Vehicle<S, C>, const S: usize, const C: usize> FormationProblem<V, S, C> {
    /// Lane `lane` of what [`run`](Self::run) measured, with the terminal
    /// alignment of a lane that flew to the end.
    pub(super) fn outcome<T: Real>(
        &self,
        m: &Measures<T>,
        w: &Scratch<'_, T, V::Control<T>, S, C>,
        lane: usize,
    ) -> Outcome {
        self.outcome_assigned(m, w, lane, None)
    }

    /// [`outcome`](Self::outcome), and the slot each vehicle takes in
    /// `slot_of`, if given (under [`SlotAssignment::Listed`] its listed
    /// one, or `slot_of` left as it is where the error needs no
    /// assignment).
    pub(super) fn outcome_assigned<T: Real>(
        &self,
        m: &Measures<T>,
        w: &Scratch<'_, T, V::Control<T>, S, C>,
        lane: usize,
        slot_of: Option<&mut [usize]>,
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
        let sc = &self.scenario;
        let position = |i: usize| w.positions[i].map(|v| v.lane(lane));
        let turned = sc.slot_frame == SlotFrame::Heading && aborted_at.is_none();
        let g1 = if sc.slot_assignment == SlotAssignment::Listed
            && !turned
            && sc.plan.centres.len() == 1
        {
            // The world's frame, measured in the lanes by `run`.
            m.g1.lane(lane)
        } else {
            // Each formation's slots turned with its centre's heading at T,
            // for the lanes that flew to the end (a lane that stopped is
            // measured in the world's frame, see `run`).
            let rotation = |k: usize| {
                if !turned {
                    return (1.0, 0.0);
                }
                let c = sc.plan.centres[k];
                heading_rotation(sc.vehicles[c].velocity(
                    &w.states[c].map(|v| v.lane(lane)),
                    &w.controls[c].map(|v| v.lane(lane)),
                ))
            };
            let mut own = [0; MAX_VEHICLES];
            sc.assigned_error(position, rotation, slot_of.unwrap_or(&mut own))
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
    pub(super) fn on_stack<R>(
        &self,
        f: impl FnOnce(&mut Scratch<'_, f64, V::Control<f64>, S, C>) -> R,
    ) -> R {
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
    pub(super) vehicles: &'v [V],
    pub(super) zones: &'v [NoFlyZone],
    pub(super) intervals: usize,
    pub(super) substeps: usize,
    pub(super) limits: usize,
    pub(super) node: usize,
    pub(super) pair_min: Vec<T>,
    pub(super) pair_max: Vec<T>,
    pub(super) envelope: Vec<T>,
    pub(super) positions: Vec<Vector3<T>>,
    pub(super) values: Vec<T>,
}

impl<'v, V, T: Real> IntervalSink<'v, V, T> {
    pub(super) fn new<const S: usize, const C: usize>(
        problem: &'v FormationProblem<V, S, C>,
    ) -> Self
    where
        V: Vehicle<S, C>,
    {
        let sc = &problem.scenario;
        let (n, k, limits) = (sc.vehicles.len(), sc.intervals, problem.path_limits());
        let pairs = n * (n - 1) / 2;
        let zero = T::splat(0.0);
        let mut sink = IntervalSink {
            vehicles: &sc.vehicles,
            zones: &sc.zones,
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
    pub(super) fn resume(
        &mut self,
        base: &IntervalSink<'_, V, f64>,
        interval: usize,
        vehicle: usize,
    ) {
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
            let (own, zones) = self.values.split_at_mut(V::ENVELOPE_LIMITS);
            vehicle.envelope_limits(state, own);
            zone_limits(self.zones, &self.positions[i], zones);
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
        let (own, zones) = self.values.split_at_mut(V::ENVELOPE_LIMITS);
        self.vehicles[vehicle].envelope_limits(&states[vehicle], own);
        zone_limits(self.zones, &self.positions[vehicle], zones);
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
