//! `--seeds K`: every algorithm on K seeds, and what the paper's single
//! run cannot show: success rates, spreads, and a significance test.

use hpsoga::formation::Assessment;
use hpsoga::stats::{mann_whitney_u, median};
use serde_json::{Value, json};

/// The outcome of one algorithm on one seed.
#[derive(Debug, Clone, Copy)]
pub struct SeedResult {
    pub seed: u64,
    pub assessment: Assessment,
    pub wall_s: f64,
}

impl SeedResult {
    fn objective(&self) -> f64 {
        self.assessment.evaluation.penalized()
    }
}

pub struct Summary {
    pub algorithm: String,
    pub runs: usize,
    pub successes: usize,
    pub t_median: f64,
    pub t_min: f64,
    pub t_max: f64,
    pub rms_median: f64,
    pub objective_median: f64,
    pub wall_median: f64,
}

pub fn summarise(algorithm: &str, results: &[SeedResult]) -> Summary {
    let ok: Vec<f64> = results
        .iter()
        .filter(|r| r.assessment.is_solution)
        .map(|r| r.assessment.terminal_time_s)
        .collect();
    let rms: Vec<f64> = results
        .iter()
        .map(|r| r.assessment.rms_slot_error_m)
        .collect();
    let obj: Vec<f64> = results.iter().map(SeedResult::objective).collect();
    let wall: Vec<f64> = results.iter().map(|r| r.wall_s).collect();
    Summary {
        algorithm: algorithm.to_string(),
        runs: results.len(),
        successes: ok.len(),
        t_median: median(&ok),
        t_min: ok.iter().copied().fold(f64::NAN, f64::min),
        t_max: ok.iter().copied().fold(f64::NAN, f64::max),
        rms_median: median(&rms),
        objective_median: median(&obj),
        wall_median: median(&wall),
    }
}

pub fn table(summaries: &[Summary]) -> String {
    let mut s = String::from(
        "| algorithm | solutions | median T (s) | min T (s) | max T (s) | median RMS error (m) | median final objective | median wall (s) |\n|---|---|---|---|---|---|---|---|\n",
    );
    for m in summaries {
        s += &format!(
            "| {} | {}/{} | {:.2} | {:.2} | {:.2} | {:.1} | {:.4e} | {:.1} |\n",
            m.algorithm,
            m.successes,
            m.runs,
            m.t_median,
            m.t_min,
            m.t_max,
            m.rms_median,
            m.objective_median,
            m.wall_median
        );
    }
    s
}

/// The two-sided Mann-Whitney U test of HPSOGA against PSO on the final
/// penalised objective, as a sentence and as JSON.
pub fn compare(a_name: &str, a: &[SeedResult], b_name: &str, b: &[SeedResult]) -> (String, Value) {
    let xa: Vec<f64> = a.iter().map(SeedResult::objective).collect();
    let xb: Vec<f64> = b.iter().map(SeedResult::objective).collect();
    match mann_whitney_u(&xa, &xb) {
        Ok(t) => (
            format!(
                "Mann-Whitney U, {a_name} against {b_name} on the final objective: U = {}, z = {:.3}, two-sided p = {:.3e} ({} of {} pairs favour {a_name})",
                t.u,
                t.z,
                t.p_value,
                xa.len() * xb.len() - t.u.round() as usize,
                xa.len() * xb.len()
            ),
            json!({"a": a_name, "b": b_name, "u": t.u, "z": t.z, "p_value": t.p_value}),
        ),
        Err(e) => (format!("no test: {e}"), Value::Null),
    }
}

pub fn to_json(summary: &Summary, results: &[SeedResult]) -> Value {
    let nan_null = |v: f64| if v.is_finite() { json!(v) } else { Value::Null };
    json!({
        "algorithm": summary.algorithm,
        "runs": summary.runs,
        "solutions": summary.successes,
        "success_rate": summary.successes as f64 / summary.runs.max(1) as f64,
        "terminal_time_s": {
            "median": nan_null(summary.t_median),
            "min": nan_null(summary.t_min),
            "max": nan_null(summary.t_max),
        },
        "median_rms_slot_error_m": nan_null(summary.rms_median),
        "median_final_objective": nan_null(summary.objective_median),
        "seeds": results.iter().map(|r| json!({
            "seed": r.seed,
            "is_solution": r.assessment.is_solution,
            "terminal_time_s": r.assessment.terminal_time_s,
            "rms_slot_error_m": r.assessment.rms_slot_error_m,
            "objective": r.assessment.evaluation.objective,
            "violation": r.assessment.evaluation.violation,
            "wall_s": r.wall_s,
        })).collect::<Vec<_>>(),
    })
}
