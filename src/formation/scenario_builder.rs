//! [`ScenarioBuilder`]: a [`Scenario`] assembled value by value, each
//! checked when it is built; also the form a scenario takes in a file.

use nalgebra::{SVector, Vector3};

use crate::error::{Error, Result, check_positive};

use super::assignment::SlotAssignment;
use super::formations::Given;
use super::scenario::{
    Alignment, MAX_DISTANCE, MAX_INTERVALS, MAX_STEPS, MAX_SUBSTEPS, MAX_VEHICLES, Scenario,
    SlotFrame,
};
use super::vehicle::Vehicle;
use super::zones::NoFlyZone;

/// Builds a [`Scenario`], checking every value.
///
/// ```
/// use hpsoga::formation::{PointMassAircraft, Scenario};
/// use nalgebra::{SVector, Vector3};
///
/// let a = PointMassAircraft::default();
/// let at = |x: f64, y: f64| SVector::from([200.0, 0.0, 0.0, x, y, 3000.0]);
/// let pair = Scenario::builder()
///     .vehicle(a, at(0.0, 0.0), Vector3::zeros())
///     .vehicle(a, at(0.0, 20e3), Vector3::new(-10e3, 10e3, 0.0))
///     .centre(0)
///     .build()?;
/// assert_eq!(pair.vehicle_count(), 2);
///
/// let err = Scenario::builder()
///     .vehicle(a, at(0.0, 0.0), Vector3::zeros())
///     .vehicle(a, at(0.0, 20e3), Vector3::new(-1e3, 0.0, 0.0))
///     .centre(0)
///     .build()
///     .unwrap_err();
/// assert!(err.to_string().contains("vehicles 1 and 2"));
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ScenarioBuilder<V, const S: usize, const C: usize> {
    name: String,
    vehicles: Vec<V>,
    #[cfg_attr(feature = "serde", serde(rename = "initial_states"))]
    initial: Vec<SVector<f64, S>>,
    slots: Vec<Vector3<f64>>,
    slot_frame: SlotFrame,
    #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "is_listed"))]
    slot_assignment: SlotAssignment,
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Vec::is_empty")
    )]
    vehicle_types: Vec<String>,
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Vec::is_empty")
    )]
    slot_types: Vec<String>,
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Vec::is_empty")
    )]
    no_fly_zones: Vec<NoFlyZone>,
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Vec::is_empty")
    )]
    formations: Vec<usize>,
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Vec::is_empty")
    )]
    centres: Vec<usize>,
    centre: usize,
    safety_distance: f64,
    communication_distance: f64,
    /// Whether the distances are the defaults, for an error that says so.
    #[cfg_attr(feature = "serde", serde(skip))]
    default_distances: (bool, bool),
    intervals: usize,
    substeps: usize,
    interval_length: (f64, f64),
    alignment: Alignment,
    axis: Option<Vector3<f64>>,
    solution_tolerance: f64,
}

impl<V, const S: usize, const C: usize> Default for ScenarioBuilder<V, S, C> {
    fn default() -> Self {
        ScenarioBuilder {
            name: "unnamed".to_string(),
            vehicles: Vec::new(),
            initial: Vec::new(),
            slots: Vec::new(),
            slot_frame: SlotFrame::World,
            slot_assignment: SlotAssignment::Listed,
            vehicle_types: Vec::new(),
            slot_types: Vec::new(),
            no_fly_zones: Vec::new(),
            formations: Vec::new(),
            centres: Vec::new(),
            centre: 0,
            safety_distance: DEFAULT_SAFETY_DISTANCE,
            communication_distance: DEFAULT_COMMUNICATION_DISTANCE,
            default_distances: (true, true),
            intervals: 10,
            substeps: 20,
            interval_length: (1.0, 60.0),
            alignment: Alignment::default(),
            axis: None,
            solution_tolerance: 100.0,
        }
    }
}

#[cfg(feature = "serde")]
fn is_listed(a: &SlotAssignment) -> bool {
    *a == SlotAssignment::Listed
}

/// The builder's D_safe, m: aircraft scale (the reference scenario's 5 km).
/// Vehicles of another size set their own with
/// [`ScenarioBuilder::safety_distance`].
pub const DEFAULT_SAFETY_DISTANCE: f64 = 5000.0;

/// The builder's D_comm, m: aircraft scale (the reference scenario's 45 km).
pub const DEFAULT_COMMUNICATION_DISTANCE: f64 = 45000.0;

impl<V: Vehicle<S, C>, const S: usize, const C: usize> ScenarioBuilder<V, S, C> {
    /// The scenario's name, for reports and files (default `"unnamed"`).
    #[must_use]
    pub fn name(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }

    /// The frame the slots are given in (default [`SlotFrame::World`]).
    #[must_use]
    pub fn slot_frame(mut self, frame: SlotFrame) -> Self {
        self.slot_frame = frame;
        self
    }

    /// How the vehicles take the slots (default [`SlotAssignment::Listed`],
    /// each the slot listed with it).
    ///
    /// ```
    /// use hpsoga::formation::{Scenario, SlotAssignment};
    /// let s = Scenario::duan2013().into_builder().slot_assignment(SlotAssignment::ByType).build()?;
    /// assert_eq!(s.slot_assignment(), SlotAssignment::ByType);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    #[must_use]
    pub fn slot_assignment(mut self, assignment: SlotAssignment) -> Self {
        self.slot_assignment = assignment;
        self
    }

    /// Each vehicle's type, in the order they were added (default none:
    /// every vehicle and slot of one type). A scenario that types its
    /// vehicles types its slots too ([`slot_types`](Self::slot_types)),
    /// with as many slots of each type as vehicles.
    ///
    /// ```
    /// use hpsoga::formation::{Scenario, SlotAssignment};
    /// // Slot 2 is of a type no vehicle has.
    /// let err = Scenario::duan2013().into_builder()
    ///     .slot_assignment(SlotAssignment::ByType)
    ///     .vehicle_types(["a"; 5])
    ///     .slot_types(["a", "b", "a", "a", "a"])
    ///     .build()
    ///     .unwrap_err();
    /// assert!(err.to_string().contains("slot 2's type \"b\""));
    /// ```
    #[must_use]
    pub fn vehicle_types<T: Into<String>>(mut self, types: impl IntoIterator<Item = T>) -> Self {
        self.vehicle_types = types.into_iter().map(Into::into).collect();
        self
    }

    /// Each slot's type, in the order of the vehicles the slots were
    /// listed with (default none).
    #[must_use]
    pub fn slot_types<T: Into<String>>(mut self, types: impl IntoIterator<Item = T>) -> Self {
        self.slot_types = types.into_iter().map(Into::into).collect();
        self
    }

    /// Adds a no-fly zone, which no vehicle may enter at any sub-step
    /// node (see [`NoFlyZone`]).
    ///
    /// ```
    /// use hpsoga::formation::{NoFlyZone, Scenario};
    /// use nalgebra::Vector3;
    ///
    /// let tower = NoFlyZone::cylinder([30e3, 30e3], 5e3, (-1e3, 20e3))?;
    /// let s = Scenario::duan2013().into_builder().no_fly_zone(tower).build()?;
    /// assert_eq!(s.no_fly_zones(), [tower]);
    ///
    /// // UAV 4 starts at (20, 30, 8) km.
    /// let over = NoFlyZone::sphere(Vector3::new(20e3, 31e3, 8e3), 2e3)?;
    /// let err = Scenario::duan2013().into_builder().no_fly_zone(over).build().unwrap_err();
    /// assert!(err.to_string().contains("vehicle 4 starts inside no-fly zone 1"));
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    #[must_use]
    pub fn no_fly_zone(mut self, zone: NoFlyZone) -> Self {
        self.no_fly_zones.push(zone);
        self
    }

    /// Adds a vehicle with its initial state and its slot relative to the
    /// centre (m; the centre's own slot is zero).
    #[must_use]
    pub fn vehicle(mut self, model: V, initial: SVector<f64, S>, slot: Vector3<f64>) -> Self {
        self.vehicles.push(model);
        self.initial.push(initial);
        self.slots.push(slot);
        self
    }

    /// Replaces every slot, in the order of the vehicles (the same count:
    /// [`build`](Self::build) refuses another), keeping every other value.
    ///
    /// ```
    /// use hpsoga::formation::Scenario;
    /// use nalgebra::Vector3;
    /// let s = Scenario::duan2013();
    /// let mirrored: Vec<_> = s.slots().iter().map(|p| Vector3::new(p.x, -p.y, p.z)).collect();
    /// let m = s.clone().into_builder().slots(mirrored).build()?;
    /// assert_eq!(m.slots()[0].y, -s.slots()[0].y);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    #[must_use]
    pub fn slots(mut self, slots: impl IntoIterator<Item = Vector3<f64>>) -> Self {
        self.slots = slots.into_iter().collect();
        self
    }

    /// Index of the centre vehicle, from 0 (default 0, the first added):
    /// the one formation's centre, which every slot is relative to.
    #[must_use]
    pub fn centre(mut self, index: usize) -> Self {
        self.centre = index;
        self.centres.clear();
        self
    }

    /// Several formations: the one each vehicle ends in (numbered from 0,
    /// without gaps; default all in one), its slot relative to that
    /// formation's centre ([`centres`](Self::centres)). Safety and
    /// communication distances hold between every pair, whatever their
    /// formations.
    ///
    /// ```
    /// use hpsoga::formation::Scenario;
    /// // The reference fleet as two formations: UAVs 1 to 3 around UAV 3,
    /// // UAVs 4 and 5 around UAV 4.
    /// let s = Scenario::duan2013().into_builder()
    ///     .formations([0, 0, 0, 1, 1])
    ///     .centres([2, 3])
    ///     .slots([[-20e3, 20e3, 0.0], [-10e3, 10e3, 0.0], [0.0; 3], [0.0; 3], [-10e3, -10e3, 0.0]]
    ///         .map(nalgebra::Vector3::from))
    ///     .build()?;
    /// assert_eq!(s.centres(), [2, 3]);
    /// assert_eq!(s.formations(), [0, 0, 0, 1, 1]);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    #[must_use]
    pub fn formations(mut self, formation_of: impl IntoIterator<Item = usize>) -> Self {
        self.formations = formation_of.into_iter().collect();
        self
    }

    /// Each formation's centre, from 0, in the order of the formations
    /// (see [`formations`](Self::formations)); the first is also
    /// [`Scenario::centre`].
    #[must_use]
    pub fn centres(mut self, centres: impl IntoIterator<Item = usize>) -> Self {
        self.centres = centres.into_iter().collect();
        if let Some(&c) = self.centres.first() {
            self.centre = c;
        }
        self
    }

    /// D_safe, m (default [`DEFAULT_SAFETY_DISTANCE`], 5 km: aircraft
    /// scale).
    #[must_use]
    pub fn safety_distance(mut self, d: f64) -> Self {
        self.safety_distance = d;
        self.default_distances.0 = false;
        self
    }

    /// D_comm, m (default [`DEFAULT_COMMUNICATION_DISTANCE`], 45 km:
    /// aircraft scale).
    #[must_use]
    pub fn communication_distance(mut self, d: f64) -> Self {
        self.communication_distance = d;
        self.default_distances.1 = false;
        self
    }

    /// Number of control intervals n_p (default 10; at most
    /// [`MAX_INTERVALS`]).
    #[must_use]
    pub fn intervals(mut self, n: usize) -> Self {
        self.intervals = n;
        self
    }

    /// RK4 sub-steps per interval (default 20; at most [`MAX_SUBSTEPS`],
    /// and intervals x sub-steps at most [`MAX_STEPS`]).
    #[must_use]
    pub fn substeps(mut self, n: usize) -> Self {
        self.substeps = n;
        self
    }

    /// Range of the interval length dt_p, s (default 1 to 60).
    #[must_use]
    pub fn interval_length(mut self, lower: f64, upper: f64) -> Self {
        self.interval_length = (lower, upper);
        self
    }

    /// Terminal alignment (default off).
    #[must_use]
    pub fn alignment(mut self, alignment: Alignment) -> Self {
        self.alignment = alignment;
        self
    }

    /// The horizontal direction the formation points along, for
    /// [`Alignment::along_axis`] (default: from the mean of the other
    /// slots towards the centre).
    #[must_use]
    pub fn axis(mut self, axis: Vector3<f64>) -> Self {
        self.axis = Some(axis);
        self
    }

    /// Largest RMS slot error of a solution, m (default 100).
    #[must_use]
    pub fn solution_tolerance(mut self, metres: f64) -> Self {
        self.solution_tolerance = metres;
        self
    }

    /// Checks everything and builds the scenario.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] naming the bad value, vehicles numbered
    /// from 1: fewer than 2 or more than [`MAX_VEHICLES`] vehicles, a
    /// centre out of range or with a non-zero slot, D_safe not below
    /// D_comm, a non-finite initial state or one outside the envelope, a
    /// target formation whose slots break D_safe or D_comm (saying so when
    /// a distance is the aircraft-scale default), zero intervals or
    /// sub-steps or more than [`MAX_INTERVALS`], [`MAX_SUBSTEPS`] or
    /// [`MAX_STEPS`], a bad interval length range, tolerance or axis, or
    /// an axis alignment with slots in the heading frame; types that do
    /// not fit (see [`vehicle_types`](Self::vehicle_types): a list of the
    /// wrong length, an empty name, a slot of a type no vehicle has, a
    /// type with more vehicles than slots or fewer, the centre's slot of
    /// another type, or under [`SlotAssignment::Listed`] a vehicle listed
    /// with a slot of another type).
    pub fn build(self) -> Result<Scenario<V, S, C>> {
        let n = self.vehicles.len();
        // Only a deserialised builder or `slots` can get these out of step.
        if self.initial.len() != n || self.slots.len() != n {
            return Err(Error::setting(
                "scenario",
                format!(
                    "{n} vehicles, {} initial states, {} slots",
                    self.initial.len(),
                    self.slots.len()
                ),
                "one initial state and one slot per vehicle",
            ));
        }
        if n < 2 {
            return Err(Error::setting("vehicles", n, "at least 2 vehicles"));
        }
        if n > MAX_VEHICLES {
            return Err(Error::setting("vehicles", n, "at most MAX_VEHICLES (64)"));
        }
        let one = [self.centre];
        let centres: &[usize] = if self.centres.is_empty() {
            &one
        } else if self.centres[0] != self.centre {
            // Only a deserialised builder can get these out of step.
            return Err(Error::setting(
                "centre",
                format!("{} with centres {:?}", self.centre, self.centres),
                "the first formation's centre",
            ));
        } else {
            &self.centres
        };
        let plan = Given {
            slots: &self.slots,
            formations: &self.formations,
            centres,
            vehicle_types: &self.vehicle_types,
            slot_types: &self.slot_types,
            assignment: self.slot_assignment,
        }
        .plan()?;
        if plan.centres.len() > 1 && !self.alignment.is_off() {
            return Err(Error::setting(
                "alignment",
                "set, with several formations",
                "no terminal alignment with several formations (it is measured against one centre)",
            ));
        }
        check_positive("safety_distance", self.safety_distance)?;
        check_positive("communication_distance", self.communication_distance)?;
        if self.communication_distance > MAX_DISTANCE {
            return Err(Error::setting(
                "communication_distance",
                format!("{:?} m", self.communication_distance),
                "at most MAX_DISTANCE (1e9 m)",
            ));
        }
        if self.safety_distance >= self.communication_distance {
            return Err(Error::setting(
                "safety_distance",
                self.safety_distance,
                "below communication_distance",
            ));
        }
        if !(1..=MAX_INTERVALS).contains(&self.intervals) {
            return Err(Error::setting(
                "intervals",
                self.intervals,
                "from 1 to MAX_INTERVALS (1000)",
            ));
        }
        if !(1..=MAX_SUBSTEPS).contains(&self.substeps) {
            return Err(Error::setting(
                "substeps",
                self.substeps,
                "from 1 to MAX_SUBSTEPS (1000)",
            ));
        }
        if self.intervals * self.substeps > MAX_STEPS {
            return Err(Error::setting(
                "intervals x substeps",
                format!("{} x {}", self.intervals, self.substeps),
                "at most MAX_STEPS (100000) sub-steps in all",
            ));
        }
        if self.slot_frame == SlotFrame::Heading && self.alignment.along_axis.is_some() {
            return Err(Error::setting(
                "alignment.along_axis",
                "set",
                "no axis alignment with SlotFrame::Heading, whose V points along the heading by construction",
            ));
        }
        let (lo, hi) = self.interval_length;
        if !(lo.is_finite() && hi.is_finite() && 0.0 < lo && lo < hi) {
            return Err(Error::setting(
                "interval_length",
                format!("{lo}..{hi}"),
                "a finite range with 0 < lower < upper",
            ));
        }
        check_positive("solution_tolerance", self.solution_tolerance)?;
        self.alignment.validate()?;
        for (i, (model, x)) in self.vehicles.iter().zip(&self.initial).enumerate() {
            if let Some((k, v)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(Error::setting(
                    "initial state",
                    format!("vehicle {}, component {k} = {v}", i + 1),
                    "finite values",
                ));
            }
            let reach = model.position(x).amax();
            if reach > MAX_DISTANCE {
                return Err(Error::setting(
                    "initial state",
                    format!("vehicle {}: a position coordinate of {reach:?} m", i + 1),
                    "positions within MAX_DISTANCE (1e9 m) of the origin",
                ));
            }
            let outside = model.envelope_violation(x);
            if outside > 0.0 || !model.is_integrable(x) {
                return Err(Error::setting(
                    "initial state",
                    format!("vehicle {}: {:?}", i + 1, x.as_slice()),
                    "a state inside the vehicle's envelope",
                ));
            }
        }
        for (i, s) in self.slots.iter().enumerate() {
            if !s.iter().all(|v| v.is_finite() && v.abs() <= MAX_DISTANCE) {
                return Err(Error::setting(
                    "slot",
                    format!("vehicle {}: {:?}", i + 1, s.as_slice()),
                    "finite values within MAX_DISTANCE (1e9 m)",
                ));
            }
        }
        for i in 0..n {
            // Slots of different formations are relative to different
            // centres: only a formation's own are checked against each other.
            for j in (i + 1..n).filter(|&j| plan.formation_of[j] == plan.formation_of[i]) {
                let d = (self.slots[i] - self.slots[j]).norm();
                let (too_close, too_far) =
                    (d < self.safety_distance, d > self.communication_distance);
                if too_close || too_far {
                    let default = match (too_close, self.default_distances) {
                        (true, (true, _)) => {
                            " (D_safe is the builder's aircraft-scale default, 5000 m: set safety_distance for smaller vehicles)"
                        }
                        (false, (_, true)) => {
                            " (D_comm is the builder's aircraft-scale default, 45000 m: set communication_distance)"
                        }
                        _ => "",
                    };
                    return Err(Error::setting(
                        "slot distance",
                        format!(
                            "{d} m between the slots of vehicles {} and {}{default}",
                            i + 1,
                            j + 1
                        ),
                        "a target formation with D_safe <= every slot distance <= D_comm",
                    ));
                }
            }
        }
        for (z, zone) in self.no_fly_zones.iter().enumerate() {
            zone.validate().map_err(|e| match e {
                Error::InvalidSetting {
                    name,
                    value,
                    expected,
                } => Error::InvalidSetting {
                    name,
                    value: format!("zone {}: {value}", z + 1),
                    expected,
                },
                e => e,
            })?;
            for (i, (model, x)) in self.vehicles.iter().zip(&self.initial).enumerate() {
                let depth = zone.depth(&model.position(x));
                if depth >= 0.0 {
                    return Err(Error::setting(
                        "no-fly zone",
                        format!(
                            "vehicle {} starts inside no-fly zone {} ({depth:.1} m from its surface)",
                            i + 1,
                            z + 1
                        ),
                        "every start outside every zone",
                    ));
                }
            }
        }
        let axis = match self.axis {
            Some(a) => a,
            None => {
                let others = self
                    .slots
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| *i != self.centre)
                    .fold(Vector3::zeros(), |acc, (_, s)| acc + s)
                    / (n - 1) as f64;
                -others
            }
        };
        let horizontal = Vector3::new(axis.x, axis.y, 0.0);
        let norm = horizontal.norm();
        if !(norm.is_finite() && norm > 0.0) && self.alignment.along_axis.is_some() {
            return Err(Error::setting(
                "axis",
                format!("{:?}", axis.as_slice()),
                "a direction with a horizontal part (set one with .axis())",
            ));
        }
        let axis = if norm.is_finite() && norm > 0.0 {
            horizontal / norm
        } else {
            Vector3::x()
        };
        Ok(Scenario {
            name: self.name,
            vehicles: self.vehicles,
            initial: self.initial,
            centre: self.centre,
            slots: self.slots,
            slot_frame: self.slot_frame,
            slot_assignment: self.slot_assignment,
            vehicle_types: self.vehicle_types,
            slot_types: self.slot_types,
            plan,
            zones: self.no_fly_zones,
            safety_distance: self.safety_distance,
            communication_distance: self.communication_distance,
            intervals: self.intervals,
            substeps: self.substeps,
            interval_length: self.interval_length,
            alignment: self.alignment,
            axis,
            axis_given: self.axis,
            solution_tolerance: self.solution_tolerance,
        })
    }
}

/// A scenario is made by this builder, and can be changed through it.
impl<V, const S: usize, const C: usize> From<Scenario<V, S, C>> for ScenarioBuilder<V, S, C> {
    fn from(s: Scenario<V, S, C>) -> Self {
        ScenarioBuilder {
            name: s.name,
            vehicles: s.vehicles,
            initial: s.initial,
            slots: s.slots,
            slot_frame: s.slot_frame,
            slot_assignment: s.slot_assignment,
            vehicle_types: s.vehicle_types,
            slot_types: s.slot_types,
            no_fly_zones: s.zones,
            formations: if s.plan.centres.len() > 1 {
                s.plan.formation_of.clone()
            } else {
                Vec::new()
            },
            centres: if s.plan.centres.len() > 1 {
                s.plan.centres.clone()
            } else {
                Vec::new()
            },
            centre: s.centre,
            safety_distance: s.safety_distance,
            communication_distance: s.communication_distance,
            default_distances: (false, false),
            intervals: s.intervals,
            substeps: s.substeps,
            interval_length: s.interval_length,
            alignment: s.alignment,
            axis: s.axis_given,
            solution_tolerance: s.solution_tolerance,
        }
    }
}

/// A scenario deserialises through its builder, and its checks.
#[cfg(feature = "serde")]
impl<V: Vehicle<S, C>, const S: usize, const C: usize> TryFrom<ScenarioBuilder<V, S, C>>
    for Scenario<V, S, C>
{
    type Error = Error;
    fn try_from(b: ScenarioBuilder<V, S, C>) -> Result<Self> {
        b.build()
    }
}
