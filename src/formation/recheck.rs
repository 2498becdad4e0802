//! The independent check of a decision: every vehicle flown again with the
//! adaptive Dormand-Prince integrator at tight tolerances, sampled more
//! finely than the RK4 nodes the search saw, and every constraint measured
//! again on those samples, so that a solution can be confirmed without
//! trusting the simulation that found it.

use nalgebra::{SVector, Vector3};

use crate::error::{Error, Result};
use crate::integrate::Dopri5;

use super::assignment::{heading_rotation, rotated};
use super::measures::flight_path_angle;
use super::problem::FormationProblem;
use super::scenario::SlotFrame;
use super::vehicle::Vehicle;

/// How [`FormationProblem::recheck`] flies a decision again.
///
/// ```
/// use hpsoga::formation::RecheckSettings;
/// let s = RecheckSettings::default();
/// assert_eq!((s.samples_per_interval, s.rtol, s.atol), (200, 1e-11, 1e-11));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RecheckSettings {
    /// Samples per control interval, from the dense output (200: ten times
    /// the reference scenario's 20 RK4 nodes).
    pub samples_per_interval: usize,
    /// Relative tolerance of every state component (1e-11).
    pub rtol: f64,
    /// Absolute tolerance of every state component, in its own unit
    /// (1e-11).
    pub atol: f64,
}

impl Default for RecheckSettings {
    fn default() -> Self {
        RecheckSettings {
            samples_per_interval: 200,
            rtol: 1e-11,
            atol: 1e-11,
        }
    }
}

/// What the independent re-simulation measures, under the slots the
/// decision takes ([`FormationProblem::assigned_slots`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Recheck {
    /// Samples per interval it was measured on.
    pub samples_per_interval: usize,
    /// RMS slot error at `T`, m, each slot from its formation's centre
    /// (turned with the centre's heading for slots in the heading frame).
    pub rms_slot_error_m: f64,
    /// Smallest distance between any two vehicles at any sample, m.
    pub min_pair_distance_m: f64,
    /// Largest distance between any two vehicles at any sample, m.
    pub max_pair_distance_m: f64,
    /// Smallest speed of any vehicle at any sample, m/s.
    pub min_speed_mps: f64,
    /// Largest speed, m/s.
    pub max_speed_mps: f64,
    /// Largest flight-path angle magnitude, rad (from the velocity).
    pub max_abs_flight_path_rad: f64,
    /// Largest envelope violation of any vehicle at any sample
    /// ([`Vehicle::envelope_violation`]; 0 inside).
    pub max_envelope_violation: f64,
    /// Smallest distance from any vehicle to any no-fly zone's surface at
    /// any sample, m, negative inside; `None` without zones.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub min_zone_clearance_m: Option<f64>,
    /// The terminal alignment errors beyond their tolerances, summed (0
    /// when met, or when none is asked for).
    pub alignment_error: f64,
    /// Whether these measures make a solution under the scenario's limits.
    pub is_solution: bool,
}

impl<V: Vehicle<S, C>, const S: usize, const C: usize> FormationProblem<V, S, C> {
    /// Flies `x` again with [`Dopri5`] at `settings`' tolerances, each
    /// interval sampled `samples_per_interval` times by the integrator's
    /// continuous extension, and measures every constraint on those
    /// samples: the terminal slot error under the slots `x` takes, the pair
    /// distances, the envelope, the no-fly zones and the alignment. For any
    /// [`Vehicle`]; it shares no code with the RK4 simulation but the
    /// vehicle's model and the assignment.
    ///
    /// ```
    /// use hpsoga::formation::{FormationProblem, PointMassAircraft, RecheckSettings, Scenario};
    ///
    /// let problem = FormationProblem::new(Scenario::duan2013())?;
    /// // Level flight at 200 m/s for 100 s: nothing reconfigures.
    /// let level = [PointMassAircraft::default().level_flight_drag(200.0), 1.0, 0.0];
    /// let mut x: Vec<f64> = level.iter().copied().cycle().take(150).collect();
    /// x.push(10.0);
    /// let check = problem.recheck(&x, &RecheckSettings::default())?;
    /// let rk4 = problem.assess(&x)?;
    /// assert!((check.rms_slot_error_m - rk4.rms_slot_error_m).abs() < 1e-3);
    /// assert!(!check.is_solution);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`check_decision`](Self::check_decision); [`Error::InvalidSetting`]
    /// for zero samples or a tolerance that is not positive; the
    /// integrator's error when a flight leaves the model's domain.
    pub fn recheck(&self, x: &[f64], settings: &RecheckSettings) -> Result<Recheck> {
        self.check_decision(x)?;
        let samples = settings.samples_per_interval;
        if samples == 0 {
            return Err(Error::setting(
                "samples_per_interval",
                0,
                "at least one sample per interval",
            ));
        }
        let dp = Dopri5::with_tolerances(vec![settings.rtol], vec![settings.atol])?;
        let slot_of = self.assigned_slots(x)?;
        let sc = &self.scenario;
        let n = sc.vehicles.len();
        let k = sc.intervals;
        let dt = x[self.layout.interval_length_index()];
        // positions[sample * n + vehicle], the initial sample first.
        let mut positions = vec![Vector3::zeros(); (k * samples + 1) * n];
        let mut ends = Vec::with_capacity(n);
        let mut m = Recheck {
            samples_per_interval: samples,
            rms_slot_error_m: 0.0,
            min_pair_distance_m: f64::INFINITY,
            max_pair_distance_m: 0.0,
            min_speed_mps: f64::INFINITY,
            max_speed_mps: 0.0,
            max_abs_flight_path_rad: 0.0,
            max_envelope_violation: 0.0,
            min_zone_clearance_m: None,
            alignment_error: 0.0,
            is_solution: false,
        };
        let mut clearance = f64::INFINITY;
        // Every measure of one vehicle at one sample, `at` in `positions`.
        let mut note = |v: &V, st: &SVector<f64, S>, control: &SVector<f64, C>, at: usize| {
            let p = v.position(st);
            positions[at] = p;
            let vel = v.velocity(st, control);
            let speed = vel.norm();
            m.min_speed_mps = m.min_speed_mps.min(speed);
            m.max_speed_mps = m.max_speed_mps.max(speed);
            let gamma = flight_path_angle(&vel).abs();
            m.max_abs_flight_path_rad = m.max_abs_flight_path_rad.max(gamma);
            m.max_envelope_violation = m.max_envelope_violation.max(v.envelope_violation(st));
            for zone in &sc.zones {
                clearance = clearance.min(-zone.depth(&p));
            }
        };
        for (i, v) in sc.vehicles.iter().enumerate() {
            let mut state: SVector<f64, S> = sc.initial[i];
            let first = |c: usize| x[self.layout.index(i, 0, c)];
            let mut control = SVector::<f64, C>::from_fn(|c, _| first(c));
            // The start, under the first interval's control (as the RK4
            // simulation's first node is).
            note(v, &state, &control, i);
            for interval in 0..k {
                let at = self.layout.index(i, interval, 0);
                control = SVector::from_fn(|c, _| x[at + c]);
                let prepared = v.prepare(&control);
                let t0 = interval as f64 * dt;
                let times: Vec<f64> = (1..=samples)
                    .map(|s| t0 + dt * s as f64 / samples as f64)
                    .collect();
                let rhs = |t: f64, s: &SVector<f64, S>| v.derivative(t, s, &prepared);
                let (flown, _) = dp.integrate_dense(&rhs, t0, &state, &times)?;
                for (s, st) in flown.iter().enumerate() {
                    note(v, st, &control, (1 + interval * samples + s) * n + i);
                }
                state = flown[samples - 1];
            }
            ends.push((state, control));
        }
        for sample in positions.chunks(n) {
            for a in 0..n {
                for b in a + 1..n {
                    let d = (sample[a] - sample[b]).norm();
                    m.min_pair_distance_m = m.min_pair_distance_m.min(d);
                    m.max_pair_distance_m = m.max_pair_distance_m.max(d);
                }
            }
        }
        let end = &positions[k * samples * n..];
        let plan = &sc.plan;
        let g1: f64 = (0..n)
            .map(|i| {
                let c = plan.centre_of[i];
                let rotation = match sc.slot_frame {
                    SlotFrame::Heading => {
                        heading_rotation(sc.vehicles[c].velocity(&ends[c].0, &ends[c].1))
                    }
                    _ => (1.0, 0.0),
                };
                (end[i] - end[c] - rotated(&sc.slots[slot_of[i]], rotation)).norm_squared()
            })
            .sum();
        m.rms_slot_error_m = (g1 / n as f64).sqrt();
        let (states, controls): (Vec<_>, Vec<_>) = ends.into_iter().unzip();
        m.alignment_error = self.alignment_error(&states, &controls);
        m.min_zone_clearance_m = (!sc.zones.is_empty()).then_some(clearance);
        m.is_solution = m.rms_slot_error_m <= sc.solution_tolerance
            && m.min_pair_distance_m >= sc.safety_distance
            && m.max_pair_distance_m <= sc.communication_distance
            && m.max_envelope_violation == 0.0
            && clearance >= 0.0
            && m.alignment_error == 0.0;
        Ok(m)
    }
}
