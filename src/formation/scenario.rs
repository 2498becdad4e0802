//! A reconfiguration scenario: who flies, from where, into which
//! formation, under which distance constraints. [`Scenario::duan2013`] is
//! the paper's Table 1, made fully specified.

use nalgebra::{SVector, Vector3};

use crate::error::{Result, check_positive};

use super::assignment::SlotAssignment;
use super::formations::Plan;
use super::scenario_builder::ScenarioBuilder;
use super::vehicle::{PointMassAircraft, Vehicle};
use super::zones::NoFlyZone;

/// The farthest from the origin, in metres, a start, a slot or a distance
/// of a scenario may be: 10^9 m, a million kilometres. Beyond it a flight
/// cannot be simulated (squared distances and the integrator's error
/// estimates overflow long before `f64::MAX`), so it is refused when the
/// scenario is built, before any evaluation.
///
/// ```
/// use hpsoga::formation::{MAX_DISTANCE, Scenario};
/// let far = Scenario::from_toml_str(
///     "centre = 1\n[[uav]]\nposition_km = [0, 0, 1]\nslot_km = [0, 0, 0]\n\
///      [[uav]]\nposition_km = [1e305, 10, 2]\nslot_km = [-10, 10, 0]\n");
/// assert!(far.unwrap_err().to_string().contains("MAX_DISTANCE"));
/// assert_eq!(MAX_DISTANCE, 1e9);
/// ```
pub const MAX_DISTANCE: f64 = 1e9;

/// Most vehicles a scenario may hold: one evaluation keeps every state on
/// the stack, so that it allocates nothing.
pub const MAX_VEHICLES: usize = 64;

/// Most control intervals n_p a scenario may have. The decision grows as
/// vehicles x intervals x controls; a thousand intervals of five aircraft
/// is a 15,001-dimensional search, beyond what population methods do well.
pub const MAX_INTERVALS: usize = 1000;

/// Most RK4 sub-steps per interval.
pub const MAX_SUBSTEPS: usize = 1000;

/// Most sub-steps in all, intervals x sub-steps: one evaluation's work and a
/// trajectory's length are proportional to it (the reference scenario has
/// 200). At the limit, one evaluation of five aircraft takes about 0.1 s and
/// its trajectory file some 100 MB.
pub const MAX_STEPS: usize = 100_000;

/// How slots are given: fixed to the world's axes, or in the formation's
/// own frame, which turns with the centre's heading at `t = T`.
///
/// ```
/// use hpsoga::formation::SlotFrame;
/// assert_eq!(SlotFrame::default(), SlotFrame::World);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
#[non_exhaustive]
pub enum SlotFrame {
    /// x, y, z of the world (the paper's eq. 19): the V must point where
    /// the slots say, whatever way the centre flies at `T`.
    #[default]
    World,
    /// x along the centre's horizontal heading at `T`, y to its left
    /// (x, y, z right-handed with the world's z), z as the world's: the V
    /// may form on any heading, and points the way the centre flies.
    Heading,
}

/// Tolerances of the terminal alignment of the velocity vectors, an option
/// that the paper does not have (see `docs/scenario-duan2013.md`).
///
/// Eq. (19) constrains positions only: a minimum-time solution crosses the V
/// at `t = T` and scatters. Each part set here adds a terminal constraint.
/// Relative alignment alone is a trap (the cheapest way to align headings is
/// to climb steeply); ask for all three to mean "fly on in formation".
///
/// ```
/// use hpsoga::formation::Alignment;
/// let a = Alignment::fly_on();
/// assert!(a.relative.is_some() && a.level.is_some() && a.along_axis.is_some());
/// assert!(Alignment::default().is_off());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Alignment {
    /// Every vehicle's speed, heading and flight-path angle equal to the
    /// centre's at `t = T`, within these tolerances.
    pub relative: Option<RelativeAlignment>,
    /// The centre's flight-path angle zero within this tolerance, rad.
    pub level: Option<f64>,
    /// The centre's heading along the axis of the formation (the direction
    /// in which the V points) within this tolerance, rad.
    pub along_axis: Option<f64>,
}

/// Tolerances of [`Alignment::relative`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RelativeAlignment {
    /// Speed difference, m/s.
    pub speed: f64,
    /// Heading difference (modulo 2 pi), rad.
    pub heading: f64,
    /// Flight-path angle difference, rad.
    pub flight_path: f64,
}

impl Alignment {
    /// All three parts, with tolerances 2 m/s and 2 degrees.
    pub fn fly_on() -> Self {
        let deg2 = 2f64.to_radians();
        Alignment {
            relative: Some(RelativeAlignment {
                speed: 2.0,
                heading: deg2,
                flight_path: deg2,
            }),
            level: Some(deg2),
            along_axis: Some(deg2),
        }
    }

    /// Whether no part is asked for (the reference scenario, and the paper).
    pub fn is_off(&self) -> bool {
        self.relative.is_none() && self.level.is_none() && self.along_axis.is_none()
    }

    pub(super) fn validate(&self) -> Result<()> {
        if let Some(r) = self.relative {
            check_positive("alignment speed tolerance", r.speed)?;
            check_positive("alignment heading tolerance", r.heading)?;
            check_positive("alignment flight-path tolerance", r.flight_path)?;
        }
        if let Some(t) = self.level {
            check_positive("level tolerance", t)?;
        }
        if let Some(t) = self.along_axis {
            check_positive("axis tolerance", t)?;
        }
        Ok(())
    }
}

/// A formation-reconfiguration scenario for vehicles with `S` states and
/// `C` controls. Built and validated by [`ScenarioBuilder`].
///
/// With the `serde` feature it serialises as what its builder was given,
/// and deserialises through the builder, so that a scenario read from any
/// format is checked as one built by hand.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(
        bound(
            serialize = "V: serde::Serialize + Clone",
            deserialize = "V: serde::Deserialize<'de> + Vehicle<S, C>"
        ),
        into = "ScenarioBuilder<V, S, C>",
        try_from = "ScenarioBuilder<V, S, C>"
    )
)]
pub struct Scenario<V, const S: usize, const C: usize> {
    pub(crate) name: String,
    pub(crate) vehicles: Vec<V>,
    pub(crate) initial: Vec<SVector<f64, S>>,
    pub(crate) centre: usize,
    pub(crate) slots: Vec<Vector3<f64>>,
    pub(crate) slot_frame: SlotFrame,
    pub(crate) slot_assignment: SlotAssignment,
    /// Each vehicle's type and each slot's, or none (one type for all).
    pub(crate) vehicle_types: Vec<String>,
    pub(crate) slot_types: Vec<String>,
    /// Formations, centres and the groups of the slot assignment.
    pub(crate) plan: Plan,
    pub(crate) zones: Vec<NoFlyZone>,
    pub(crate) safety_distance: f64,
    pub(crate) communication_distance: f64,
    pub(crate) intervals: usize,
    pub(crate) substeps: usize,
    pub(crate) interval_length: (f64, f64),
    pub(crate) alignment: Alignment,
    pub(crate) axis: Vector3<f64>,
    /// The axis as the builder was given it, if it was.
    pub(crate) axis_given: Option<Vector3<f64>>,
    pub(crate) solution_tolerance: f64,
}

impl Scenario<PointMassAircraft, 6, 3> {
    /// The paper's Table 1, with every value it left out fixed as in
    /// `docs/scenario-duan2013.md`: five identical point-mass aircraft at
    /// 200 m/s, level, heading along +x, from x = (-12, -10, 5, 20, 20) km,
    /// y = (10, 30, 50, 30, 10) km, z = (2, 4, 6, 8, 10) km into a V around
    /// UAV 3 with slots x = (-20, -10, 0, -10, -20) km, y = (20, 10, 0, -10,
    /// -20) km at one altitude; D_safe = 5 km, D_comm = 45 km; 10 intervals of
    /// 1 to 60 s, 20 RK4 sub-steps each; a solution has an RMS slot error of
    /// at most 100 m.
    ///
    /// ```
    /// use hpsoga::formation::Scenario;
    /// let s = Scenario::duan2013();
    /// assert_eq!(s.vehicle_count(), 5);
    /// assert_eq!(s.centre(), 2);
    /// assert_eq!(s.decision_length(), 151);
    /// ```
    pub fn duan2013() -> Self {
        let km = 1000.0;
        let x0 = [-12.0, -10.0, 5.0, 20.0, 20.0];
        let y0 = [10.0, 30.0, 50.0, 30.0, 10.0];
        let z0 = [2.0, 4.0, 6.0, 8.0, 10.0];
        let sx = [-20.0, -10.0, 0.0, -10.0, -20.0];
        let sy = [20.0, 10.0, 0.0, -10.0, -20.0];
        let aircraft = PointMassAircraft::default();
        let mut b = Scenario::builder();
        for i in 0..5 {
            b = b.vehicle(
                aircraft,
                SVector::from([200.0, 0.0, 0.0, x0[i] * km, y0[i] * km, z0[i] * km]),
                Vector3::new(sx[i] * km, sy[i] * km, 0.0),
            );
        }
        b.name("duan2013")
            .centre(2)
            .build()
            .unwrap_or_else(|e| unreachable!("the reference scenario is valid: {e}"))
    }
}

impl<V: Vehicle<S, C>, const S: usize, const C: usize> Scenario<V, S, C> {
    /// A builder with the reference scenario's distances, intervals and
    /// tolerance, and no vehicles.
    pub fn builder() -> ScenarioBuilder<V, S, C> {
        ScenarioBuilder::default()
    }

    /// The scenario's name, for reports and files (`"unnamed"` unless the
    /// builder set one).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of vehicles N.
    pub fn vehicle_count(&self) -> usize {
        self.vehicles.len()
    }

    /// The vehicle models.
    pub fn vehicles(&self) -> &[V] {
        &self.vehicles
    }

    /// Initial states.
    pub fn initial_states(&self) -> &[SVector<f64, S>] {
        &self.initial
    }

    /// Index of the centre vehicle m, from 0 (messages and files number
    /// vehicles from 1, as the paper does): the first formation's, where
    /// there are several ([`centres`](Self::centres)).
    pub fn centre(&self) -> usize {
        self.centre
    }

    /// Each formation's centre, from 0: one entry for one formation.
    ///
    /// ```
    /// use hpsoga::formation::Scenario;
    /// assert_eq!(Scenario::duan2013().centres(), [2]);
    /// ```
    pub fn centres(&self) -> &[usize] {
        &self.plan.centres
    }

    /// The formation each vehicle ends in, from 0 (all 0 for one
    /// formation).
    pub fn formations(&self) -> &[usize] {
        &self.plan.formation_of
    }

    /// Each vehicle's slot relative to the centre, m.
    pub fn slots(&self) -> &[Vector3<f64>] {
        &self.slots
    }

    /// The frame the slots are given in.
    pub fn slot_frame(&self) -> SlotFrame {
        self.slot_frame
    }

    /// How the vehicles take the slots: the slot listed with each
    /// (type 1, the default) or any slot of its own type (type 2).
    ///
    /// ```
    /// use hpsoga::formation::{Scenario, SlotAssignment};
    /// assert_eq!(Scenario::duan2013().slot_assignment(), SlotAssignment::Listed);
    /// ```
    pub fn slot_assignment(&self) -> SlotAssignment {
        self.slot_assignment
    }

    /// Each vehicle's type, in order; empty when the scenario gives none
    /// (every vehicle and slot then of one type).
    ///
    /// ```
    /// use hpsoga::formation::{Scenario, SlotAssignment};
    /// let s = Scenario::duan2013().into_builder()
    ///     .slot_assignment(SlotAssignment::ByType)
    ///     .vehicle_types(["lead", "wing", "lead", "wing", "wing"])
    ///     .slot_types(["lead", "wing", "lead", "wing", "wing"])
    ///     .build()?;
    /// assert_eq!(s.vehicle_types()[2], "lead");
    /// assert!(Scenario::duan2013().vehicle_types().is_empty());
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    pub fn vehicle_types(&self) -> &[String] {
        &self.vehicle_types
    }

    /// Each slot's type, in the order of [`slots`](Self::slots); empty
    /// when the scenario gives none.
    pub fn slot_types(&self) -> &[String] {
        &self.slot_types
    }

    /// The builder that makes this scenario, to change some values and
    /// build it again (every check runs again).
    ///
    /// ```
    /// use hpsoga::formation::Scenario;
    /// let wide = Scenario::duan2013().into_builder().safety_distance(4000.0).build()?;
    /// assert_eq!(wide.safety_distance(), 4000.0);
    /// assert_eq!(wide.slots(), Scenario::duan2013().slots());
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    pub fn into_builder(self) -> ScenarioBuilder<V, S, C> {
        ScenarioBuilder::from(self)
    }

    /// The no-fly zones, in order (none by default).
    pub fn no_fly_zones(&self) -> &[NoFlyZone] {
        &self.zones
    }

    /// Safety distance D_safe, m.
    pub fn safety_distance(&self) -> f64 {
        self.safety_distance
    }

    /// Communication distance D_comm, m.
    pub fn communication_distance(&self) -> f64 {
        self.communication_distance
    }

    /// Number of control intervals n_p.
    pub fn intervals(&self) -> usize {
        self.intervals
    }

    /// RK4 sub-steps per interval.
    pub fn substeps(&self) -> usize {
        self.substeps
    }

    /// Range of the interval length dt_p, s.
    pub fn interval_length_range(&self) -> (f64, f64) {
        self.interval_length
    }

    /// The terminal alignment asked for.
    pub fn alignment(&self) -> &Alignment {
        &self.alignment
    }

    /// Unit vector along which the formation points (horizontal): from the
    /// mean of the other slots to the centre, unless set.
    pub fn axis(&self) -> Vector3<f64> {
        self.axis
    }

    /// Largest RMS slot error of a solution, m.
    pub fn solution_tolerance(&self) -> f64 {
        self.solution_tolerance
    }

    /// Length of the decision vector of eq. (21).
    pub fn decision_length(&self) -> usize {
        self.vehicles.len() * self.intervals * C + 1
    }
}
