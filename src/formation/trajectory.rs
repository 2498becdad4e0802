//! A simulated reconfiguration, node by node, and its CSV form.

use std::fmt::Write as _;

use nalgebra::SVector;

use super::objective::Nodes;
use super::vehicle::Vehicle;

/// A simulated reconfiguration at every sub-step node
/// ([`FormationProblem::simulate`](super::FormationProblem::simulate)).
///
/// ```
/// use hpsoga::formation::{FormationProblem, PointMassAircraft, Scenario};
///
/// let problem = FormationProblem::new(Scenario::duan2013())?;
/// // Level flight at 200 m/s, ten intervals of 10 s.
/// let level = [PointMassAircraft::default().level_flight_drag(200.0), 1.0, 0.0];
/// let mut x: Vec<f64> = level.iter().copied().cycle().take(150).collect();
/// x.push(10.0);
/// let traj = problem.simulate(&x)?;
/// assert_eq!(traj.len(), 10 * 20 + 1);
/// assert_eq!(traj.times[200], 100.0);
/// assert_eq!(traj.state(0, 0), Some(&Scenario::duan2013().initial_states()[0]));
/// assert_eq!(traj.state(0, 5), None);
/// let csv = traj.to_csv(&problem.scenario().vehicles()[0]);
/// assert!(csv.starts_with("t,vehicle,v,gamma,chi,x,y,z,thrust,load_factor,bank\n"));
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory<const S: usize, const C: usize> {
    vehicles: usize,
    /// Node times, s (the first is 0).
    pub times: Vec<f64>,
    states: Vec<SVector<f64, S>>,
    controls: Vec<SVector<f64, C>>,
    /// Where the simulation stopped, if the model went singular.
    pub aborted_at: Option<f64>,
}

impl<const S: usize, const C: usize> Trajectory<S, C> {
    pub(super) fn with_capacity(vehicles: usize, nodes: usize) -> Self {
        Trajectory {
            vehicles,
            times: Vec::with_capacity(nodes),
            states: Vec::with_capacity(nodes * vehicles),
            controls: Vec::with_capacity(nodes * vehicles),
            aborted_at: None,
        }
    }

    pub(super) fn push(
        &mut self,
        t: f64,
        states: &[SVector<f64, S>],
        controls: &[SVector<f64, C>],
    ) {
        self.times.push(t);
        self.states.extend_from_slice(states);
        self.controls.extend_from_slice(controls);
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether there is no node (never, for a simulated trajectory).
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Number of vehicles.
    pub fn vehicles(&self) -> usize {
        self.vehicles
    }

    /// The state of a vehicle (from 0) at a node, or `None` past the last
    /// of either.
    pub fn state(&self, node: usize, vehicle: usize) -> Option<&SVector<f64, S>> {
        self.index(node, vehicle).map(|i| &self.states[i])
    }

    /// The control a vehicle (from 0) applies from a node on (at the last
    /// node, the control of the last interval), or `None` past the last of
    /// either.
    pub fn control(&self, node: usize, vehicle: usize) -> Option<&SVector<f64, C>> {
        self.index(node, vehicle).map(|i| &self.controls[i])
    }

    /// The states of every vehicle at a node, or `None` past the last.
    pub fn states_at(&self, node: usize) -> Option<&[SVector<f64, S>]> {
        let start = self.index(node, 0)?;
        Some(&self.states[start..start + self.vehicles])
    }

    /// The controls of every vehicle at a node, or `None` past the last.
    pub fn controls_at(&self, node: usize) -> Option<&[SVector<f64, C>]> {
        let start = self.index(node, 0)?;
        Some(&self.controls[start..start + self.vehicles])
    }

    fn index(&self, node: usize, vehicle: usize) -> Option<usize> {
        (node < self.len() && vehicle < self.vehicles).then(|| node * self.vehicles + vehicle)
    }

    /// The trajectory as CSV: one row per node and vehicle, columns `t`,
    /// `vehicle` (numbered from 1), then the vehicle's
    /// [`state_names`](Vehicle::state_names) and
    /// [`control_names`](Vehicle::control_names) (`x0`, `x1`, ... and
    /// `u0`, `u1`, ... where a name is empty). Every number is written so
    /// that it reads back as the same `f64`.
    pub fn to_csv<V: Vehicle<S, C>>(&self, vehicle: &V) -> String {
        self.csv(vehicle, None)
    }

    /// [`to_csv`](Self::to_csv) with a column `slot` after `vehicle`: the
    /// slot each vehicle takes (`slots[v]` for vehicle `v`, from
    /// [`FormationProblem::assigned_slots`](super::FormationProblem::assigned_slots)),
    /// numbered from 1 as the vehicles are.
    ///
    /// ```
    /// use hpsoga::formation::{FormationProblem, PointMassAircraft, Scenario};
    ///
    /// let problem = FormationProblem::new(Scenario::duan2013())?;
    /// let level = [PointMassAircraft::default().level_flight_drag(200.0), 1.0, 0.0];
    /// let mut x: Vec<f64> = level.iter().copied().cycle().take(150).collect();
    /// x.push(10.0);
    /// let traj = problem.simulate(&x)?;
    /// let csv = traj.to_csv_with_slots(&problem.scenario().vehicles()[0], &[4, 3, 2, 1, 0])?;
    /// let mut rows = csv.lines();
    /// assert!(rows.next().unwrap().starts_with("t,vehicle,slot,v,"));
    /// assert!(rows.next().unwrap().starts_with("0,1,5,200,"));
    /// assert!(traj.to_csv_with_slots(&problem.scenario().vehicles()[0], &[0]).is_err());
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::LengthMismatch`](crate::Error::LengthMismatch) unless
    /// there is one slot per vehicle.
    pub fn to_csv_with_slots<V: Vehicle<S, C>>(
        &self,
        vehicle: &V,
        slots: &[usize],
    ) -> crate::Result<String> {
        if slots.len() != self.vehicles {
            return Err(crate::Error::LengthMismatch {
                what: "slots of the trajectory's vehicles",
                expected: self.vehicles,
                actual: slots.len(),
            });
        }
        Ok(self.csv(vehicle, Some(slots)))
    }

    fn csv<V: Vehicle<S, C>>(&self, vehicle: &V, slots: Option<&[usize]>) -> String {
        let mut s = String::from(if slots.is_some() {
            "t,vehicle,slot"
        } else {
            "t,vehicle"
        });
        let column = |s: &mut String, name: &str, prefix: char, k: usize| {
            if name.is_empty() {
                let _ = write!(s, ",{prefix}{k}");
            } else if name.contains([',', '"', '\n', '\r']) {
                let _ = write!(s, ",\"{}\"", name.replace('"', "\"\""));
            } else {
                let _ = write!(s, ",{name}");
            }
        };
        for (k, name) in vehicle.state_names().iter().enumerate() {
            column(&mut s, name, 'x', k);
        }
        for (k, name) in vehicle.control_names().iter().enumerate() {
            column(&mut s, name, 'u', k);
        }
        s.push('\n');
        for (node, t) in self.times.iter().enumerate() {
            for v in 0..self.vehicles {
                let i = node * self.vehicles + v;
                let _ = write!(s, "{t},{}", v + 1);
                if let Some(slots) = slots {
                    let _ = write!(s, ",{}", slots[v] + 1);
                }
                for x in self.states[i].iter().chain(self.controls[i].iter()) {
                    let _ = write!(s, ",{x}");
                }
                s.push('\n');
            }
        }
        s
    }
}

/// A trajectory with the vehicles that flew it: the [`Nodes`] an objective
/// sees.
pub(super) struct Flown<'a, V, const S: usize, const C: usize> {
    pub(super) trajectory: &'a Trajectory<S, C>,
    pub(super) vehicles: &'a [V],
}

impl<V: Vehicle<S, C>, const S: usize, const C: usize> Nodes for Flown<'_, V, S, C> {
    fn len(&self) -> usize {
        self.trajectory.len()
    }
    fn vehicles(&self) -> usize {
        self.trajectory.vehicles
    }
    fn time(&self, node: usize) -> f64 {
        self.trajectory.times.get(node).copied().unwrap_or(f64::NAN)
    }
    fn state(&self, node: usize, vehicle: usize) -> Option<&[f64]> {
        self.trajectory.state(node, vehicle).map(|s| s.as_slice())
    }
    fn control(&self, node: usize, vehicle: usize) -> Option<&[f64]> {
        self.trajectory.control(node, vehicle).map(|u| u.as_slice())
    }
    fn step_power(&self, step: usize, vehicle: usize) -> Option<(f64, f64)> {
        let model = self.vehicles.get(vehicle)?;
        let u = self.trajectory.control(step, vehicle)?;
        let start = model.power(self.trajectory.state(step, vehicle)?, u)?;
        let end = model.power(self.trajectory.state(step + 1, vehicle)?, u)?;
        Some((start, end))
    }
}
