//! What one simulation measures node by node, lane by lane: the running
//! extremes of each path constraint ([`Measures`]), the check of one node
//! that keeps them ([`NodeCheck`]), and the terminal alignment error.

use nalgebra::{SVector, Vector3};

use crate::lanes::{Mask, Real};

use super::problem::FormationProblem;
use super::simulate::pair_index;
use super::vehicle::Vehicle;
use super::zones::{NoFlyZone, zone_violation};

/// What one simulation measures, lane by lane. `stopped` marks the lanes
/// whose model went singular, at `stopped_at`.
#[derive(Clone, Copy)]
pub(super) struct Measures<T: Real> {
    pub(super) terminal_time: T,
    pub(super) effort: T,
    pub(super) g1: T,
    pub(super) safety: T,
    pub(super) communication: T,
    pub(super) envelope: T,
    pub(super) min_d2: T,
    pub(super) max_d2: T,
    pub(super) min_speed: T,
    pub(super) max_speed: T,
    pub(super) max_abs_gamma: T,
    pub(super) stopped: T::Mask,
    pub(super) stopped_at: T,
}

impl<T: Real> Measures<T> {
    /// Nothing measured yet.
    pub(super) fn new(terminal_time: T) -> Self {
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
    pub(super) fn splat(m: &Measures<f64>) -> Self {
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
    pub(super) fn first_lane(&self) -> Measures<f64> {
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

#[inline(always)]
pub(super) fn squared_distance<T: Real>(a: &Vector3<T>, b: &Vector3<T>) -> T {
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
pub(super) fn lower<T: Real>(slot: &mut T, value: T) {
    let new = value.min(*slot);
    store_whole(slot, new);
}

/// `*slot = value.max(*slot)`, written back whole (see [`lower`]).
#[inline(always)]
pub(super) fn raise<T: Real>(slot: &mut T, value: T) {
    let new = value.max(*slot);
    store_whole(slot, new);
}

#[inline(always)]
pub(super) fn store_whole<T: Real>(slot: &mut T, value: T) {
    if T::LANES == 1 {
        *slot = value;
    } else {
        *std::hint::black_box(slot) = value;
    }
}

/// What the check of a node needs: the constants, and the measures it
/// keeps up to date in the lanes still flying.
pub(super) struct NodeCheck<'s, 'w, V, T> {
    pub(super) vehicles: &'s [V],
    pub(super) zones: &'s [NoFlyZone],
    pub(super) integral: bool,
    pub(super) d_safe: f64,
    pub(super) d_comm: f64,
    pub(super) positions: &'w mut [Vector3<T>],
    pub(super) envelope: &'w mut [T],
    pub(super) pair_min: &'w mut [T],
    pub(super) pair_max: &'w mut [T],
}

impl<V, T: Real> NodeCheck<'_, '_, V, T> {
    /// Checks one node in the lanes still flying: envelope, pair
    /// distances, extremes. `weight` is the node's share of the time
    /// integral (none at the initial node).
    #[inline(always)]
    pub(super) fn check<const DETAIL: bool, const S: usize, const C: usize>(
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
            let mut e = vehicle.envelope_violation(&states[i]);
            if !self.zones.is_empty() {
                // A zone entered counts as the envelope left.
                e = e + zone_violation(self.zones, &p);
            }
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
    pub(super) fn check_vehicle<const S: usize, const C: usize>(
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
        let mut e = self.vehicles[vehicle].envelope_violation(&states[vehicle]);
        if !self.zones.is_empty() {
            e = e + zone_violation(self.zones, &self.positions[vehicle]);
        }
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
pub(super) fn note_speeds<T: Real, V: Vehicle<S, C>, const S: usize, const C: usize>(
    vehicle: &V,
    alive: T::Mask,
    state: &SVector<T, S>,
    control: &SVector<T, C>,
    m: &mut Measures<T>,
) {
    let velocity =
        |l: usize| vehicle.velocity(&state.map(|v| v.lane(l)), &control.map(|v| v.lane(l)));
    let speeds = T::from_lanes(|l| velocity(l).norm());
    let climbs = T::from_lanes(|l| flight_path_angle(&velocity(l)).abs());
    m.min_speed = T::select(alive, speeds.min(m.min_speed), m.min_speed);
    m.max_speed = T::select(alive, speeds.max(m.max_speed), m.max_speed);
    m.max_abs_gamma = T::select(alive, climbs.max(m.max_abs_gamma), m.max_abs_gamma);
}

/// The flight-path angle of a velocity, rad: positive climbing, with z
/// as the paper's axes have it (a climb lowers z); 0 at rest.
pub(super) fn flight_path_angle(velocity: &Vector3<f64>) -> f64 {
    let speed = velocity.norm();
    if speed > 0.0 {
        (-velocity.z / speed).clamp(-1.0, 1.0).asin()
    } else {
        0.0
    }
}

impl<V: Vehicle<S, C>, const S: usize, const C: usize> FormationProblem<V, S, C> {
    /// The alignment errors at `t = T`, each beyond its tolerance and
    /// relative to it, summed.
    pub(super) fn alignment_error(
        &self,
        states: &[SVector<f64, S>],
        controls: &[SVector<f64, C>],
    ) -> f64 {
        let sc = &self.scenario;
        let a = &sc.alignment;
        if a.is_off() {
            return 0.0;
        }
        let angles = |i: usize| {
            let v = sc.vehicles[i].velocity(&states[i], &controls[i]);
            (v.norm(), v.y.atan2(v.x), flight_path_angle(&v))
        };
        let beyond = |err: f64, tol: f64| (err.abs() - tol).max(0.0) / tol;
        let wrap = |a: f64| {
            let t = (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU);
            t - std::f64::consts::PI
        };
        let (vc, hc, gc) = angles(sc.centre);
        let mut total = 0.0;
        if let Some(r) = a.relative {
            for i in (0..states.len()).filter(|&i| i != sc.centre) {
                let (v, h, g) = angles(i);
                total += beyond(v - vc, r.speed)
                    + beyond(wrap(h - hc), r.heading)
                    + beyond(g - gc, r.flight_path);
            }
        }
        if let Some(tol) = a.level {
            total += beyond(gc, tol);
        }
        if let Some(tol) = a.along_axis {
            let axis = sc.axis.y.atan2(sc.axis.x);
            total += beyond(wrap(hc - axis), tol);
        }
        total
    }
}
