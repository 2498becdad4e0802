//! What a reconfiguration minimises: time (eq. 17), control effort,
//! energy, or a weighted sum of time and effort (the paper's conclusion
//! names time, effort and both), or an objective of one's own on the
//! decision and the simulated nodes.

use crate::error::{Error, Result, check_non_negative};

/// The simulated nodes of one decision, as an objective sees them: every
/// sub-step node's time, and each vehicle's state, control and power
/// there.
///
/// Minimum fuel for a thrust-specific fuel consumption `c` (kg/(N s)) is a
/// few lines on it:
///
/// ```
/// use hpsoga::Problem;
/// use hpsoga::formation::{FormationProblem, Objective, ObjectiveInputs, PointMassAircraft, Scenario};
///
/// struct MinimumFuel { c: f64 }
///
/// impl Objective for MinimumFuel {
///     fn value(&self, inputs: &ObjectiveInputs<'_>) -> f64 {
///         let Some(nodes) = inputs.nodes else { return f64::NAN };
///         (0..nodes.len() - 1)
///             .flat_map(|k| (0..nodes.vehicles()).map(move |i| (k, i)))
///             .map(|(k, i)| {
///                 let thrust = nodes.control(k, i).map_or(f64::NAN, |u| u[0]);
///                 self.c * thrust * (nodes.time(k + 1) - nodes.time(k))
///             })
///             .sum()
///     }
///     fn name(&self) -> &str { "minimum fuel" }
///     fn needs_nodes(&self) -> bool { true }
/// }
///
/// let problem = FormationProblem::new(Scenario::duan2013())?
///     .with_objective(MinimumFuel { c: 2e-5 })?;
/// let drag = PointMassAircraft::default().level_flight_drag(200.0);
/// let mut x: Vec<f64> = [drag, 1.0, 0.0].iter().copied().cycle().take(150).collect();
/// x.push(10.0);
/// let fuel = problem.evaluate(&x).unwrap().objective;
/// // Five aircraft at constant thrust for 100 s.
/// assert!((fuel - 5.0 * 2e-5 * drag * 100.0).abs() < 1e-9 * fuel);
/// # Ok::<(), hpsoga::Error>(())
/// ```
pub trait Nodes {
    /// Number of nodes (intervals x sub-steps + 1 for a full flight; fewer
    /// if the simulation stopped early).
    fn len(&self) -> usize;
    /// Whether there is no node (never, for a simulated decision).
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Number of vehicles.
    fn vehicles(&self) -> usize;
    /// The time of a node, s.
    fn time(&self, node: usize) -> f64;
    /// A vehicle's state at a node (`None` past the last of either).
    fn state(&self, node: usize, vehicle: usize) -> Option<&[f64]>;
    /// The control a vehicle applies from a node on.
    fn control(&self, node: usize, vehicle: usize) -> Option<&[f64]>;
    /// A vehicle's power ([`Vehicle::power`](super::Vehicle::power)), W,
    /// at the start and at the end of the sub-step from node `step` to
    /// node `step + 1`, both under the control applied over that sub-step
    /// (at an interval's end the control changes, and the power jumps).
    /// `None` past the last sub-step, or for a vehicle without a power.
    fn step_power(&self, step: usize, vehicle: usize) -> Option<(f64, f64)>;
}

/// What an objective sees of one simulated reconfiguration.
#[derive(Clone, Copy)]
pub struct ObjectiveInputs<'a> {
    /// Terminal time `T = n_p dt_p`, s.
    pub terminal_time: f64,
    /// Control effort: the time integral of the squared normalised controls
    /// summed over vehicles and controls, s, integrated as the simulation
    /// runs. Each control is divided by the largest magnitude its bounds
    /// allow, so full thrust for one second costs 1 and zero bank costs
    /// nothing.
    pub control_effort: f64,
    /// The decision vector.
    pub decision: &'a [f64],
    /// Every node of the simulation, for an objective whose
    /// [`needs_nodes`](Objective::needs_nodes) says so; `None` otherwise.
    pub nodes: Option<&'a dyn Nodes>,
}

impl std::fmt::Debug for ObjectiveInputs<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ObjectiveInputs")
            .field("terminal_time", &self.terminal_time)
            .field("control_effort", &self.control_effort)
            .field("decision", &self.decision)
            .field("nodes", &self.nodes.map(|n| n.len()))
            .finish()
    }
}

impl<'a> ObjectiveInputs<'a> {
    /// Inputs without nodes, for testing an objective of one's own.
    pub fn new(terminal_time: f64, control_effort: f64, decision: &'a [f64]) -> Self {
        ObjectiveInputs {
            terminal_time,
            control_effort,
            decision,
            nodes: None,
        }
    }
}

/// An objective of the formation problem (lower is better).
///
/// An objective of one's own reads what it needs of [`ObjectiveInputs`]:
/// the terminal time and effort always, the decision always, and every
/// simulated node when [`needs_nodes`](Objective::needs_nodes) is true.
/// Reading the nodes costs one more simulation of the decision (recorded
/// node by node) per evaluation.
///
/// ```
/// use hpsoga::formation::{MinimumTime, Objective, ObjectiveInputs};
/// let inputs = ObjectiveInputs::new(120.0, 30.0, &[]);
/// assert_eq!(MinimumTime.value(&inputs), 120.0);
/// ```
pub trait Objective: Send + Sync {
    /// The value to minimise.
    fn value(&self, inputs: &ObjectiveInputs<'_>) -> f64;

    /// A short name, for reports.
    fn name(&self) -> &str;

    /// Whether [`value`](Objective::value) reads
    /// [`ObjectiveInputs::nodes`] (default false).
    fn needs_nodes(&self) -> bool {
        false
    }

    /// Whether it reads [`Nodes::step_power`], which a vehicle model may not
    /// have: a problem refuses such an objective for a vehicle without one
    /// (default false).
    fn needs_power(&self) -> bool {
        false
    }

    /// `Some((a, b))` when the objective is exactly
    /// `a * terminal_time + b * control_effort`: then the problem knows its
    /// gradient and offers exact derivatives
    /// ([`Problem::derivatives`](crate::Problem::derivatives)) to a local
    /// solver. `None` (the default) for any other objective, whose local
    /// stage takes forward differences.
    fn time_effort_weights(&self) -> Option<(f64, f64)> {
        None
    }
}

/// Minimum time, eq. (17): `J = n_p dt_p`. The default.
#[derive(Debug, Clone, Copy, Default)]
pub struct MinimumTime;

impl Objective for MinimumTime {
    fn value(&self, inputs: &ObjectiveInputs<'_>) -> f64 {
        inputs.terminal_time
    }
    fn name(&self) -> &str {
        "minimum time"
    }
    fn time_effort_weights(&self) -> Option<(f64, f64)> {
        Some((1.0, 0.0))
    }
}

/// Minimum control effort: the integral of the squared normalised controls
/// (see [`ObjectiveInputs::control_effort`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct MinimumEffort;

impl Objective for MinimumEffort {
    fn value(&self, inputs: &ObjectiveInputs<'_>) -> f64 {
        inputs.control_effort
    }
    fn time_effort_weights(&self) -> Option<(f64, f64)> {
        Some((0.0, 1.0))
    }
    fn name(&self) -> &str {
        "minimum effort"
    }
}

/// `time_weight T + effort_weight E`: time and effort traded off.
///
/// ```
/// use hpsoga::formation::{Objective, ObjectiveInputs, TimeAndEffort};
/// let j = TimeAndEffort::new(1.0, 0.5)?;
/// let inputs = ObjectiveInputs::new(100.0, 40.0, &[]);
/// assert_eq!(j.value(&inputs), 120.0);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, Copy)]
pub struct TimeAndEffort {
    time_weight: f64,
    effort_weight: f64,
}

impl TimeAndEffort {
    /// The weighted sum with the given weights.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for a negative or non-finite weight, or
    /// both weights zero.
    pub fn new(time_weight: f64, effort_weight: f64) -> Result<Self> {
        check_non_negative("time_weight", time_weight)?;
        check_non_negative("effort_weight", effort_weight)?;
        if time_weight == 0.0 && effort_weight == 0.0 {
            return Err(Error::setting(
                "time_weight + effort_weight",
                0.0,
                "at least one positive weight",
            ));
        }
        Ok(TimeAndEffort {
            time_weight,
            effort_weight,
        })
    }
}

impl Objective for TimeAndEffort {
    fn value(&self, inputs: &ObjectiveInputs<'_>) -> f64 {
        self.time_weight * inputs.terminal_time + self.effort_weight * inputs.control_effort
    }
    fn time_effort_weights(&self) -> Option<(f64, f64)> {
        Some((self.time_weight, self.effort_weight))
    }
    fn name(&self) -> &str {
        "time and effort"
    }
}

/// Minimum energy: the propulsive energy of the fleet, the time integral
/// of every vehicle's [power](super::Vehicle::power) (thrust times speed
/// for the point-mass aircraft), J, by the trapezoidal rule over the
/// sub-step nodes. Needs a vehicle model with a power.
///
/// ```
/// use hpsoga::formation::{FormationProblem, MinimumEnergy, PointMassAircraft, Scenario};
/// use hpsoga::Problem;
///
/// let problem = FormationProblem::new(Scenario::duan2013())?.with_objective(MinimumEnergy)?;
/// // Level flight at 200 m/s for 100 s: each aircraft's thrust equals its
/// // drag, so the energy is 5 x drag x 200 m/s x 100 s.
/// let drag = PointMassAircraft::default().level_flight_drag(200.0);
/// let mut x: Vec<f64> = [drag, 1.0, 0.0].iter().copied().cycle().take(150).collect();
/// x.push(10.0);
/// let energy = problem.evaluate(&x).unwrap().objective;
/// let expected = 5.0 * drag * 200.0 * 100.0;
/// assert!((energy - expected).abs() < 1e-9 * expected);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, Copy, Default)]
pub struct MinimumEnergy;

impl Objective for MinimumEnergy {
    fn value(&self, inputs: &ObjectiveInputs<'_>) -> f64 {
        let Some(nodes) = inputs.nodes else {
            return f64::NAN;
        };
        let mut energy = 0.0;
        for k in 0..nodes.len().saturating_sub(1) {
            let dt = nodes.time(k + 1) - nodes.time(k);
            for i in 0..nodes.vehicles() {
                let (start, end) = nodes.step_power(k, i).unwrap_or((f64::NAN, f64::NAN));
                energy += 0.5 * (start + end) * dt;
            }
        }
        energy
    }
    fn name(&self) -> &str {
        "minimum energy"
    }
    fn needs_nodes(&self) -> bool {
        true
    }
    fn needs_power(&self) -> bool {
        true
    }
}
