//! What the formation problem reports besides its objective: how
//! violations are weighed ([`Penalties`], [`PathMeasure`]), the raw
//! violations of one decision ([`Violations`]), everything about it
//! ([`Assessment`]), where each constraint entry sits
//! ([`ConstraintLayout`]), and what one simulation measures ([`Outcome`]).

use crate::error::{Result, check_positive};
use crate::problem::Evaluation;

/// The violation of a decision whose simulation stopped early (the model
/// went singular or non-finite): large and finite, and larger the earlier
/// it stopped, so that the engines still see which of two such decisions
/// got further.
pub const ABORT_VIOLATION: f64 = 1e9;

/// How a path constraint's violation is measured over time.
///
/// Either is zero exactly when the constraint holds at every sub-step node.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum PathMeasure {
    /// For each pair (or vehicle), its deepest violation over the run, in
    /// metres (or the envelope's own measure); summed over pairs (the sum
    /// of eq. 22). The default: its scale does not depend on how long the
    /// violation lasts, so it does not couple to the terminal time that the
    /// objective shortens, and a brief deep intrusion counts as much as a
    /// long one (a collision is a collision).
    #[default]
    Worst,
    /// The time integral of the violation, summed over pairs (m s): rewards
    /// shortening a violation as well as reducing it.
    Integral,
}

/// The coefficients that weigh each violation into the total (eq. 22).
///
/// The defaults are in SI units: per square metre of terminal error beyond
/// the tolerance (sigma*), per metre of intrusion below D_safe (sigma_ij) or
/// excess over D_comm (sigma*_ij), per unit of the vehicle's envelope
/// measure, and per unit of alignment error relative to its tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Penalties {
    /// sigma*, on the terminal error g1 of eq. (19), per m^2 (1e-3).
    pub terminal: f64,
    /// sigma_ij, on intrusions below D_safe, per m (1).
    pub safety: f64,
    /// sigma*_ij, on excess over D_comm, per m (1).
    pub communication: f64,
    /// On the envelope violation (1e4).
    pub envelope: f64,
    /// On the terminal alignment error, relative to its tolerance (1e3).
    pub alignment: f64,
}

impl Default for Penalties {
    fn default() -> Self {
        Penalties {
            terminal: 1e-3,
            safety: 1.0,
            communication: 1.0,
            envelope: 1e4,
            alignment: 1e3,
        }
    }
}

impl Penalties {
    pub(super) fn validate(&self) -> Result<()> {
        check_positive("terminal penalty", self.terminal)?;
        check_positive("safety penalty", self.safety)?;
        check_positive("communication penalty", self.communication)?;
        check_positive("envelope penalty", self.envelope)?;
        check_positive("alignment penalty", self.alignment)
    }
}

/// The raw violations of one decision, before weighting.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Violations {
    /// Terminal error g1 beyond the tolerance, `max(0, g1 - N tol^2)`, m^2.
    pub terminal: f64,
    /// Safety-distance violation by the [`PathMeasure`], m (or m s).
    pub safety: f64,
    /// Communication-distance violation by the [`PathMeasure`], m (or m s).
    pub communication: f64,
    /// Envelope violation by the [`PathMeasure`], summed over vehicles.
    pub envelope: f64,
    /// Terminal alignment errors beyond their tolerances, each relative to
    /// its tolerance, summed.
    pub alignment: f64,
    /// Where the simulation stopped, if the model went singular.
    pub aborted_at: Option<f64>,
}

impl Violations {
    /// Whether every constraint holds.
    pub fn is_clear(&self) -> bool {
        self.terminal == 0.0
            && self.safety == 0.0
            && self.communication == 0.0
            && self.envelope == 0.0
            && self.alignment == 0.0
            && self.aborted_at.is_none()
    }
}

/// Everything worth knowing about one decision, separately (a run's
/// report must never give only the penalised sum).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Assessment {
    /// Terminal time T, s.
    pub terminal_time_s: f64,
    /// RMS slot error `sqrt(g1 / N)`, m (the centre's zero term counted).
    pub rms_slot_error_m: f64,
    /// Smallest distance between any two vehicles at any node, m.
    pub min_pair_distance_m: f64,
    /// Largest distance between any two vehicles at any node, m.
    pub max_pair_distance_m: f64,
    /// Smallest speed of any vehicle at any node, m/s.
    pub min_speed_mps: f64,
    /// Largest speed, m/s.
    pub max_speed_mps: f64,
    /// Largest flight-path angle magnitude, rad.
    pub max_abs_flight_path_rad: f64,
    /// The smallest distance from any vehicle to the surface of any
    /// no-fly zone at any node, m, negative inside
    /// ([`NoFlyZone::depth`](super::NoFlyZone::depth) with its sign
    /// turned); `None` without zones.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub min_zone_clearance_m: Option<f64>,
    /// Control effort (see
    /// [`ObjectiveInputs::control_effort`](super::ObjectiveInputs)), s.
    pub control_effort: f64,
    /// The raw violations.
    pub violations: Violations,
    /// The evaluation the engines see: objective and weighted violation.
    pub evaluation: Evaluation,
    /// Whether the decision solves the scenario: RMS slot error at most the
    /// scenario's tolerance, no path constraint violated at any node, the
    /// alignment (if asked for) within its tolerances.
    pub is_solution: bool,
}

/// Where each entry of a [`FormationProblem`](super::FormationProblem)'s constraint vector
/// ([`Problem::constraints`](crate::Problem::constraints)) sits. Every entry holds when it is `<= 0`;
/// there are no equality constraints.
///
/// In this order:
///
/// 1. the terminal constraint: RMS slot error minus the terminal
///    tolerance, relative to the scenario's solution tolerance (eq. 19);
/// 2. if the scenario asks for a terminal alignment, its error beyond the
///    tolerances (each relative to its tolerance, summed; 0 when met);
/// 3. for each pair and interval, the safety distance minus the pair's
///    smallest distance (eq. 11) over the interval's sub-step nodes,
///    relative to the safety distance (eq. 12);
/// 4. for each pair and interval, the pair's largest distance minus the
///    communication distance, relative to the communication distance
///    (eq. 13, whose inequality the paper prints the wrong way round);
/// 5. for each vehicle and interval: for each envelope limit, the largest
///    value of that limit over the interval's nodes
///    ([`Vehicle::envelope_limits`](super::Vehicle::envelope_limits)); then
///    for each no-fly zone, the largest depth inside it over those nodes,
///    relative to its radius.
///
/// Every entry is thus relative to a scale of its own, so that a
/// [`LocalSearch`](crate::LocalSearch) margin of 1e-3 means 0.1 m of slot
/// error, 5 m of safety distance or 0.35 m/s of speed in the reference
/// scenario, and a local solver weighs the entries alike.
///
/// Pairs are numbered (0, 1), (0, 2), ..., (1, 2), ...; the first interval
/// also holds the initial node. Path constraints are aggregated per
/// interval, not reported at each of the nodes: the count stays at
/// (pairs x 2 + vehicles x limits) x intervals (352 for the reference
/// scenario, against 7,000 node by node), each entry depends on the
/// controls of its own and earlier intervals only, and a maximum over 20
/// nodes of a smooth function is kinked only where the node attaining it
/// changes, which a quasi-Newton solver tolerates. The per-run worst that
/// the total violation uses is the largest of these per-interval values.
///
/// ```
/// use hpsoga::Problem;
/// use hpsoga::formation::{FormationProblem, Scenario};
///
/// let problem = FormationProblem::new(Scenario::duan2013())?;
/// let layout = problem.constraint_layout();
/// assert_eq!(layout.len(), 1 + 2 * 10 * 10 + 5 * 10 * 3);
/// assert_eq!(problem.constraint_counts().inequality, layout.len());
/// assert_eq!(layout.safety(0, 0), 1);
/// assert_eq!(layout.communication(0, 0), 1 + 100);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ConstraintLayout {
    /// Number of control intervals.
    pub intervals: usize,
    /// Number of vehicles.
    pub vehicles: usize,
    /// Number of envelope limits per vehicle.
    pub envelope_limits: usize,
    /// Number of no-fly zones: each a row per vehicle and interval, after
    /// the envelope's.
    pub zones: usize,
    /// Whether there is an alignment entry.
    pub alignment: bool,
}

impl ConstraintLayout {
    /// Number of vehicle pairs.
    pub fn pairs(&self) -> usize {
        self.vehicles * (self.vehicles.saturating_sub(1)) / 2
    }

    /// Number of entries.
    pub fn len(&self) -> usize {
        self.first_path()
            + (2 * self.pairs() + self.vehicles * (self.envelope_limits + self.zones))
                * self.intervals
    }

    /// Whether there is no entry (never: the terminal one is always there).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Index of the terminal constraint (always 0).
    pub fn terminal(&self) -> usize {
        0
    }

    /// Index of the alignment constraint, if there is one.
    pub fn alignment(&self) -> Option<usize> {
        self.alignment.then_some(1)
    }

    fn first_path(&self) -> usize {
        1 + usize::from(self.alignment)
    }

    /// Index of the safety constraint of `pair` over `interval`.
    pub fn safety(&self, pair: usize, interval: usize) -> usize {
        self.first_path() + pair * self.intervals + interval
    }

    /// Index of the communication constraint of `pair` over `interval`.
    pub fn communication(&self, pair: usize, interval: usize) -> usize {
        self.safety(self.pairs(), 0) + pair * self.intervals + interval
    }

    /// Index of envelope limit `limit` of `vehicle` over `interval`.
    pub fn envelope(&self, vehicle: usize, interval: usize, limit: usize) -> usize {
        self.communication(self.pairs(), 0)
            + (vehicle * self.intervals + interval) * (self.envelope_limits + self.zones)
            + limit
    }

    /// Index of no-fly zone `zone`'s constraint for `vehicle` over
    /// `interval`: the largest depth inside the zone over the interval's
    /// nodes, relative to its radius ([`NoFlyZone::depth`](super::NoFlyZone::depth)).
    pub fn zone(&self, vehicle: usize, interval: usize, zone: usize) -> usize {
        self.envelope(vehicle, interval, self.envelope_limits + zone)
    }
}

/// What one simulation measures.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Outcome {
    pub(super) terminal_time: f64,
    pub(super) effort: f64,
    pub(super) g1: f64,
    pub(super) safety: f64,
    pub(super) communication: f64,
    pub(super) envelope: f64,
    pub(super) alignment: f64,
    pub(super) min_d2: f64,
    pub(super) max_d2: f64,
    pub(super) min_speed: f64,
    pub(super) max_speed: f64,
    pub(super) max_abs_gamma: f64,
    pub(super) aborted_at: Option<f64>,
}
