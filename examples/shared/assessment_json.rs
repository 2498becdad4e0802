//! The JSON form of an assessment, shared by the `assess` and
//! `paper_reconfiguration` examples so that one always reads what the other
//! writes.

use hpsoga::formation::Assessment;
use serde_json::{Value, json};

/// The keys the `assess` example prints, and `solution.json` holds under
/// `assessment`.
pub fn assessment_json(a: &Assessment) -> Value {
    json!({
        "terminal_time_s": a.terminal_time_s,
        "rms_slot_error_m": a.rms_slot_error_m,
        "min_pair_distance_m": a.min_pair_distance_m,
        "max_pair_distance_m": a.max_pair_distance_m,
        "min_speed_mps": a.min_speed_mps,
        "max_speed_mps": a.max_speed_mps,
        "max_abs_flight_path_rad": a.max_abs_flight_path_rad,
        "is_solution": a.is_solution,
    })
}
