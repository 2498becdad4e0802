//! What a reconfiguration minimises: time (eq. 17), control effort, or a
//! weighted sum of the two (the paper's conclusion names all three).

use crate::error::{Error, Result, check_non_negative};

/// What an objective sees of one simulated reconfiguration.
#[derive(Debug, Clone, Copy)]
pub struct ObjectiveInputs<'a> {
    /// Terminal time `T = n_p dt_p`, s.
    pub terminal_time: f64,
    /// Control effort: the time integral of the squared normalised controls
    /// summed over vehicles and controls, s. Each control is divided by the
    /// largest magnitude its bounds allow, so full thrust for one second
    /// costs 1 and zero bank costs nothing.
    pub control_effort: f64,
    /// The decision vector, for objectives of a user's own.
    pub decision: &'a [f64],
}

/// An objective of the formation problem (lower is better).
///
/// ```
/// use hpsoga::formation::{MinimumTime, Objective, ObjectiveInputs};
/// let inputs = ObjectiveInputs { terminal_time: 120.0, control_effort: 30.0, decision: &[] };
/// assert_eq!(MinimumTime.value(&inputs), 120.0);
/// ```
pub trait Objective: Send + Sync {
    /// The value to minimise.
    fn value(&self, inputs: &ObjectiveInputs<'_>) -> f64;

    /// A short name, for reports.
    fn name(&self) -> &str;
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
}

/// Minimum control effort: the integral of the squared normalised controls
/// (see [`ObjectiveInputs::control_effort`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct MinimumEffort;

impl Objective for MinimumEffort {
    fn value(&self, inputs: &ObjectiveInputs<'_>) -> f64 {
        inputs.control_effort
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
/// let inputs = ObjectiveInputs { terminal_time: 100.0, control_effort: 40.0, decision: &[] };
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
    fn name(&self) -> &str {
        "time and effort"
    }
}
