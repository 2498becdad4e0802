//! `solution.json` (`docs/solution-format.md`): a decision with what it
//! achieves, what found it and the scenario it solves.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::files::{MAX_INPUT_BYTES, read_text, write_atomic};
use crate::problem::{Bounds, Problem};
use crate::run::{LocalReport, Report};

use crate::formation::{Assessment, FormationProblem, SlotAssignment, Vehicle};

/// How far outside a bound, in units in the last place, a stored value may
/// read and still be taken as the bound: JSON readers that do not round
/// correctly (serde_json without `float_roundtrip`, some C libraries) move
/// the last digit by one.
pub const READ_SLACK_ULPS: u64 = 4;

/// One solution as `solution.json` holds it.
///
/// ```
/// use hpsoga::{Hpsoga, Optimizer, Termination};
/// use hpsoga::formation::{FormationProblem, Scenario};
/// use hpsoga::study::Solution;
///
/// let problem = FormationProblem::new(Scenario::duan2013())?;
/// let report = Hpsoga::new().population(10).minimize(&problem, &Termination::new().max_iterations(2), 7)?;
/// let solution = Solution::new(&problem, "HPSOGA", 7, &report)?;
/// let text = solution.to_json_string()?;
/// let back = Solution::from_json_str(&text)?;
/// assert_eq!(back, solution);
/// assert_eq!(back.decision_in(&problem)?, report.best_point);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Solution {
    /// The scenario's name.
    pub scenario: String,
    /// What found it (`HPSOGA`, `PSO`, ...).
    pub algorithm: String,
    /// The run's seed.
    pub seed: u64,
    /// The settings it ran with, as the writer records them (the
    /// [`Preset`](super::Preset)'s, for the paper example).
    #[serde(default)]
    pub settings: serde_json::Value,
    /// The decision vector of eq. (21): for each vehicle, for each
    /// interval, its controls; then the interval length, s.
    pub decision: Vec<f64>,
    /// What the decision achieves
    /// ([`FormationProblem::assess`]).
    pub assessment: Assessment,
    /// Under a slot assignment by type
    /// ([`SlotAssignment::ByType`](crate::formation::SlotAssignment)),
    /// the slot each vehicle takes
    /// ([`FormationProblem::assigned_slots`]), numbered from 1 as files
    /// number vehicles and slots: vehicle `i + 1` takes slot
    /// `assigned_slots[i]` of the scenario's list. `None` when each takes
    /// its listed slot.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub assigned_slots: Option<Vec<usize>>,
    /// Evaluations the run spent.
    pub evaluations: u64,
    /// Iterations it ran.
    pub iterations: usize,
    /// What its local stage did, if it had one.
    pub local_stage: Option<LocalReport>,
    /// The run's wall time, s.
    pub wall_time_s: f64,
}

fn refuse(reason: impl Into<String>) -> Error {
    Error::Format {
        what: "solution file",
        reason: reason.into(),
    }
}

impl Solution {
    /// The solution a run found on `problem`, assessed, with no settings
    /// recorded (set [`settings`](Solution::settings) to record them).
    ///
    /// # Errors
    /// As [`FormationProblem::assess`], for a best point that is not a
    /// decision of `problem`.
    pub fn new<V: Vehicle<S, C>, const S: usize, const C: usize>(
        problem: &FormationProblem<V, S, C>,
        algorithm: &str,
        seed: u64,
        report: &Report,
    ) -> Result<Self> {
        Ok(Solution {
            scenario: problem.scenario().name().to_string(),
            algorithm: algorithm.to_string(),
            seed,
            settings: serde_json::Value::Null,
            decision: report.best_point.clone(),
            assessment: problem.assess(&report.best_point)?,
            assigned_slots: assigned_slots(problem, &report.best_point)?,
            evaluations: report.evaluations,
            iterations: report.iterations,
            local_stage: report.local.clone(),
            wall_time_s: report.elapsed.as_secs_f64(),
        })
    }

    /// The best solution of an archipelago run on `problem`, assessed; its
    /// algorithm names the islands' engines (`"islands: 4 x HPSOGA"`,
    /// `"islands: HPSOGA, PSO"`), its iterations are the most any island
    /// ran.
    ///
    /// ```
    /// use hpsoga::{Hpsoga, NoObserver, RunOptions, Termination};
    /// use hpsoga::formation::{FormationProblem, Scenario};
    /// use hpsoga::study::Solution;
    /// use hpsoga::islands::{Archipelago, Migration, MigrationTopology};
    ///
    /// let problem = FormationProblem::new(Scenario::duan2013())?;
    /// let islands = Archipelago::new(vec![Hpsoga::new().population(6); 2], MigrationTopology::Ring,
    ///     Migration::new(1, 1)?, RunOptions::new(Termination::new().max_iterations(2), 3))?;
    /// let report = islands.minimize(&problem, &mut NoObserver)?;
    /// let solution = Solution::from_archipelago(&problem, 3, &report)?;
    /// assert_eq!(solution.algorithm, "islands: 2 x HPSOGA");
    /// assert_eq!(solution.decision, report.best_point);
    /// assert_eq!(solution.evaluations, 2 * 6 * 3);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn from_archipelago<V: Vehicle<S, C>, const S: usize, const C: usize>(
        problem: &FormationProblem<V, S, C>,
        seed: u64,
        report: &crate::islands::ArchipelagoReport,
    ) -> Result<Self> {
        let names: Vec<&str> = report.islands.iter().map(|i| i.engine.as_str()).collect();
        let algorithm = match names.split_first() {
            Some((first, rest)) if rest.iter().all(|n| n == first) => {
                format!("islands: {} x {first}", names.len())
            }
            _ => format!("islands: {}", names.join(", ")),
        };
        Ok(Solution {
            scenario: problem.scenario().name().to_string(),
            algorithm,
            seed,
            settings: serde_json::Value::Null,
            decision: report.best_point.clone(),
            assessment: problem.assess(&report.best_point)?,
            assigned_slots: assigned_slots(problem, &report.best_point)?,
            evaluations: report.evaluations,
            iterations: report
                .islands
                .iter()
                .map(|i| i.iterations as usize)
                .max()
                .unwrap_or(0),
            local_stage: None,
            wall_time_s: report.elapsed.as_secs_f64(),
        })
    }

    /// The solution as pretty-printed JSON, every number written so that a
    /// correctly rounding reader gets the same `f64` back.
    ///
    /// # Errors
    /// [`Error::Format`] if a value cannot be written (JSON has no NaN or
    /// infinity: a solution of a simulation that stopped early can hold
    /// one).
    pub fn to_json_string(&self) -> Result<String> {
        if let Some(i) = self.decision.iter().position(|v| !v.is_finite()) {
            return Err(refuse(format!(
                "decision[{i}] = {} is not finite",
                self.decision[i]
            )));
        }
        let text = serde_json::to_string_pretty(self).map_err(|e| refuse(e.to_string()))?;
        // JSON writes a NaN or infinite measure as null, which would not
        // read back: refuse it now rather than leave a file that cannot be
        // read.
        Self::from_json_str(&text).map_err(|_| {
            refuse("a measure of the assessment is not finite, which JSON cannot hold")
        })?;
        Ok(text + "\n")
    }

    /// A solution read from JSON.
    ///
    /// # Errors
    /// [`Error::Format`] with the line and column of a syntax error, a
    /// missing or unknown key, or a value of the wrong type.
    pub fn from_json_str(text: &str) -> Result<Self> {
        serde_json::from_str(text).map_err(|e| refuse(e.to_string()))
    }

    /// Writes the solution to `path` atomically
    /// ([`write_atomic`](crate::files::write_atomic)).
    ///
    /// # Errors
    /// As [`to_json_string`](Self::to_json_string), and [`Error::File`]
    /// naming the path.
    pub fn write(&self, path: &Path) -> Result<()> {
        write_atomic(path, self.to_json_string()?.as_bytes())
    }

    /// Reads a solution from `path` (at most
    /// [`MAX_INPUT_BYTES`](crate::files::MAX_INPUT_BYTES)).
    ///
    /// # Errors
    /// [`Error::File`] naming the path, or [`Error::Format`] prefixed with
    /// it.
    pub fn read(path: &Path) -> Result<Self> {
        let text = read_text(path, MAX_INPUT_BYTES)?;
        Self::from_json_str(&text).map_err(|e| match e {
            Error::Format { reason, .. } => refuse(format!("{}: {reason}", path.display())),
            e => e,
        })
    }

    /// The decision, checked against `problem`'s bounds, with a value at
    /// most [`READ_SLACK_ULPS`] outside a bound moved onto it: a bank angle
    /// stored at exactly its bound stays in bounds whatever JSON reader
    /// read it. Farther out is an error.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`], [`Error::NonFiniteInput`] or
    /// [`Error::OutOfBounds`] naming the entry.
    pub fn decision_in(&self, problem: &impl Problem) -> Result<Vec<f64>> {
        decision_within(&self.decision, problem.bounds())
    }
}

/// The slots `x` takes on `problem`, numbered from 1, under an
/// assignment by type; `None` under the listed one.
fn assigned_slots<V: Vehicle<S, C>, const S: usize, const C: usize>(
    problem: &FormationProblem<V, S, C>,
    x: &[f64],
) -> Result<Option<Vec<usize>>> {
    if problem.scenario().slot_assignment() == SlotAssignment::Listed {
        return Ok(None);
    }
    let slots = problem.assigned_slots(x)?;
    Ok(Some(slots.into_iter().map(|s| s + 1).collect()))
}

impl Solution {
    /// Solutions side by side as a Markdown table, one row each: whether it
    /// solves the scenario, T and T against the best T among the
    /// solutions, the RMS slot error, the pair-distance extremes (in km for
    /// fleets 10 km across or more, in m otherwise), the speed extremes,
    /// the flight-path extreme (for vehicles that climb or descend),
    /// whether the best point is feasible, the
    /// evaluations and wall time; then the slots taken, where they were
    /// assigned by type, and a line per local start.
    pub fn table(solutions: &[Solution]) -> String {
        let best = solutions
            .iter()
            .filter(|s| s.assessment.is_solution)
            .map(|s| s.assessment.terminal_time_s)
            .fold(f64::INFINITY, f64::min);
        // Columns that fit the vehicles: distances in km at aircraft scale
        // (10 km or more), in m below; no flight-path column for vehicles
        // that never leave the plane.
        let far = solutions
            .iter()
            .any(|s| s.assessment.max_pair_distance_m >= 1e4);
        let (unit, scale) = if far { ("km", 1e-3) } else { ("m", 1.0) };
        let climbs = solutions
            .iter()
            .any(|s| s.assessment.max_abs_flight_path_rad != 0.0);
        let (gamma_head, gamma_rule) = if climbs {
            (" max abs gamma (rad) |", "---|")
        } else {
            ("", "")
        };
        let mut out = format!(
            "| algorithm | solution | T (s) | T / best T | RMS slot error (m) | min pair ({unit}) | max pair ({unit}) | speed (m/s) |{gamma_head} best point | evaluations | wall (s) |\n|---|---|---|---|---|---|---|---|{gamma_rule}---|---|---|\n",
        );
        for s in solutions {
            let a = &s.assessment;
            let ratio = if a.is_solution {
                format!("{:.3}", a.terminal_time_s / best)
            } else {
                "-".to_string()
            };
            let gamma = if climbs {
                format!(" {:.3} |", a.max_abs_flight_path_rad)
            } else {
                String::new()
            };
            out += &format!(
                "| {} | {} | {:.2} | {ratio} | {:.1} | {:.3} | {:.3} | {:.0} to {:.0} |{gamma} {} | {} | {:.1} |\n",
                s.algorithm,
                if a.is_solution { "yes" } else { "no" },
                a.terminal_time_s,
                a.rms_slot_error_m,
                a.min_pair_distance_m * scale,
                a.max_pair_distance_m * scale,
                a.min_speed_mps,
                a.max_speed_mps,
                if a.evaluation.is_feasible() {
                    "feasible"
                } else {
                    "INFEASIBLE"
                },
                s.evaluations,
                s.wall_time_s
            );
        }
        for s in solutions {
            if let Some(slots) = &s.assigned_slots {
                let pairs: Vec<String> = slots
                    .iter()
                    .enumerate()
                    .map(|(v, slot)| format!("{} -> {slot}", v + 1))
                    .collect();
                out += &format!("{}: vehicle -> slot {}\n", s.algorithm, pairs.join(", "));
            }
        }
        for s in solutions {
            let Some(local) = &s.local_stage else {
                continue;
            };
            out += &format!(
                "{}: engine {} evaluations, local stage {} in {} start(s)\n",
                s.algorithm,
                local.engine_evaluations,
                local.evaluations,
                local.starts.len()
            );
            // The objective is T unless the solution's objective is not
            // its terminal time (an effort or energy objective).
            let a = &s.assessment;
            let time = a.evaluation.objective == a.terminal_time_s;
            for (i, st) in local.starts.iter().enumerate() {
                out += &format!(
                    "  start {}: {} -> {} ({} evaluations, {} steps, {} constraints, {})\n",
                    i + 1,
                    describe(&st.from, time),
                    describe(&st.to, time),
                    st.evaluations,
                    st.steps,
                    st.solver_constraints,
                    st.stop
                );
            }
        }
        out
    }
}

/// An evaluation of a formation decision in a few words: its objective
/// (as T, if `time`), and the violation when there is one.
fn describe(e: &crate::problem::Evaluation, time: bool) -> String {
    let f = if time {
        format!("T = {:.2} s", e.objective)
    } else {
        format!("objective {:.4e}", e.objective)
    };
    if e.is_feasible() {
        f
    } else {
        format!("{f}, violation {:.3e}", e.violation)
    }
}

/// `x` with values at most [`READ_SLACK_ULPS`] outside `bounds` moved onto
/// them.
pub(crate) fn decision_within(x: &[f64], bounds: &Bounds) -> Result<Vec<f64>> {
    if x.len() != bounds.dimension() {
        return Err(Error::LengthMismatch {
            what: "decision vector",
            actual: x.len(),
            expected: bounds.dimension(),
        });
    }
    x.iter()
        .zip(bounds.lower().iter().zip(bounds.upper()))
        .enumerate()
        .map(|(index, (&value, (&lower, &upper)))| {
            if !value.is_finite() {
                return Err(Error::NonFiniteInput {
                    what: "decision vector",
                    index,
                    value,
                });
            }
            if value < lower && ulps_apart(value, lower) <= READ_SLACK_ULPS {
                Ok(lower)
            } else if value > upper && ulps_apart(value, upper) <= READ_SLACK_ULPS {
                Ok(upper)
            } else if value < lower || value > upper {
                Err(Error::OutOfBounds {
                    what: "decision vector",
                    index,
                    value,
                    lower,
                    upper,
                })
            } else {
                Ok(value)
            }
        })
        .collect()
}

/// How many representable `f64` lie between `a` and `b` (finite), plus one.
fn ulps_apart(a: f64, b: f64) -> u64 {
    // Map the floats onto integers that order like them.
    let key = |v: f64| {
        let bits = v.to_bits() as i64;
        if bits < 0 { i64::MIN - bits } else { bits }
    };
    key(a).abs_diff(key(b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ulps_count_across_zero_and_between_neighbours() {
        assert_eq!(ulps_apart(1.0, 1.0f64.next_up()), 1);
        assert_eq!(ulps_apart(1.0f64.next_down(), 1.0f64.next_up()), 2);
        assert_eq!(ulps_apart(-0.0, 0.0), 0);
        assert_eq!(ulps_apart(f64::from_bits(1), -f64::from_bits(1)), 2);
    }
}
