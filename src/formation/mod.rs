//! The multi-vehicle formation-reconfiguration problem of the paper's
//! Sections III, IV and VI, for any vehicle model.
//!
//! - [`Vehicle`]: a vehicle model; [`PointMassAircraft`] is the paper's,
//!   eqs. (29)-(34).
//! - [`DecisionLayout`] and [`ControlSchedule`]: the control
//!   parameterisation (CPTD) of eqs. (14)-(21), piecewise-constant controls
//!   over `n_p` intervals of one free length, and the flat decision vector.
//! - [`Scenario`]: vehicles, initial states, the target formation and the
//!   distance constraints; [`Scenario::duan2013`] is the paper's Table 1.
//!   Each vehicle takes its listed slot (type 1) or any slot of its type
//!   ([`SlotAssignment`], type 2); [`NoFlyZone`]s are regions none may
//!   enter.
//! - [`FormationProblem`]: a [`Problem`](crate::Problem) whose evaluation
//!   simulates the fleet and weighs its violations (eq. 22), eight
//!   decisions at a time in SIMD lanes when the engines hand it a
//!   population, with
//!   [`assess`](FormationProblem::assess) and
//!   [`simulate`](FormationProblem::simulate) for reports and plots.
//! - [`Objective`]: minimum time (eq. 17), minimum effort, both, minimum
//!   energy, or one of your own on the decision and every simulated node
//!   ([`Nodes`]).
//! - [`Trajectory`]: a decision flown node by node, and its CSV form.
//! - With the `serde` feature: scenario files in TOML
//!   (`Scenario::from_toml_str`).
//!
//! The studies made on it (named engine settings, seed studies, solution
//! files) are in [`study`](crate::study): this module knows no engine.
//!
//! ```
//! use hpsoga::{Hpsoga, Optimizer, Termination};
//! use hpsoga::formation::{FormationProblem, Scenario};
//!
//! let problem = FormationProblem::new(Scenario::duan2013())?;
//! let report = Hpsoga::new()
//!     .population(20)
//!     .minimize(&problem, &Termination::new().max_iterations(3), 1)?;
//! let assessment = problem.assess(&report.best_point)?;
//! assert!(assessment.terminal_time_s >= 10.0 && assessment.terminal_time_s <= 600.0);
//! # Ok::<(), hpsoga::Error>(())
//! ```

mod assessment;
mod assignment;
mod batch;
mod cptd;
mod derivatives;
mod dispatch;
#[cfg(feature = "serde")]
mod file_values;
mod fleets;
mod formations;
mod measures;
mod neighbours;
mod objective;
mod problem;
mod recheck;
mod reflections;
mod scenario;
mod scenario_builder;
#[cfg(feature = "serde")]
mod scenario_file;
mod simulate;
mod trajectory;
mod vehicle;
#[cfg(feature = "serde")]
mod zone_file;
mod zones;

pub use assessment::{
    ABORT_VIOLATION, Assessment, ConstraintLayout, PathMeasure, Penalties, Violations,
};
pub use assignment::SlotAssignment;
pub use cptd::{ControlSchedule, DecisionLayout};
pub use derivatives::DIRECTIONS;
pub use objective::{
    MinimumEffort, MinimumEnergy, MinimumTime, Nodes, Objective, ObjectiveInputs, TimeAndEffort,
};
pub use problem::{AircraftFormation, FormationProblem, MAX_BATCH_STATES};
pub use recheck::{Recheck, RecheckSettings};
pub use scenario::{
    Alignment, MAX_DISTANCE, MAX_INTERVALS, MAX_STEPS, MAX_SUBSTEPS, MAX_VEHICLES,
    RelativeAlignment, Scenario, SlotFrame,
};
pub use scenario_builder::{
    DEFAULT_COMMUNICATION_DISTANCE, DEFAULT_SAFETY_DISTANCE, ScenarioBuilder,
};
pub use trajectory::Trajectory;
pub use vehicle::{AircraftControl, AircraftParams, PointMassAircraft, Vehicle};
pub use zones::NoFlyZone;
