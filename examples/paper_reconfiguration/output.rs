//! What a run leaves behind: the table on stdout, `solution.json` and
//! `trajectory.csv`.

use std::fmt::Write as _;
use std::path::Path;

use hpsoga::Report;
use hpsoga::formation::{Assessment, Trajectory};
use serde_json::{Value, json};

#[path = "../shared/assessment_json.rs"]
mod assessment_json;
use assessment_json::assessment_json;

pub struct Run {
    pub algorithm: String,
    pub report: Report,
    pub assessment: Assessment,
}

pub fn table(runs: &[Run]) -> String {
    let mut s = String::new();
    // T against the best T among this run's solutions.
    let best_t = runs
        .iter()
        .filter(|r| r.assessment.is_solution)
        .map(|r| r.assessment.terminal_time_s)
        .fold(f64::INFINITY, f64::min);
    s.push_str("| algorithm | solution | T (s) | T / best T | RMS slot error (m) | min pair (km) | max pair (km) | speed (m/s) | max abs gamma (rad) | best point | evaluations | wall (s) |\n");
    s.push_str("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for r in runs {
        let a = &r.assessment;
        let ratio = if a.is_solution {
            format!("{:.3}", a.terminal_time_s / best_t)
        } else {
            "-".to_string()
        };
        let _ = writeln!(
            s,
            "| {} | {} | {:.2} | {} | {:.1} | {:.3} | {:.3} | {:.0} to {:.0} | {:.3} | {} | {} | {:.1} |",
            r.algorithm,
            if a.is_solution { "yes" } else { "no" },
            a.terminal_time_s,
            ratio,
            a.rms_slot_error_m,
            a.min_pair_distance_m / 1e3,
            a.max_pair_distance_m / 1e3,
            a.min_speed_mps,
            a.max_speed_mps,
            a.max_abs_flight_path_rad,
            if r.report.best.is_feasible() {
                "feasible"
            } else {
                "INFEASIBLE"
            },
            r.report.evaluations,
            r.report.elapsed.as_secs_f64()
        );
    }
    s
}

/// One line per local start: where it began and ended, what it spent and
/// why it stopped.
pub fn local_summary(runs: &[Run]) -> String {
    let mut s = String::new();
    for r in runs {
        let Some(local) = &r.report.local else {
            continue;
        };
        let _ = writeln!(
            s,
            "{}: engine {} evaluations, local stage {} in {} start(s)",
            r.algorithm,
            local.engine_evaluations,
            local.evaluations,
            local.starts.len()
        );
        for (i, start) in local.starts.iter().enumerate() {
            let _ = writeln!(
                s,
                "  start {}: {} -> {} ({} evaluations, {} steps, {})",
                i + 1,
                describe(&start.from),
                describe(&start.to),
                start.evaluations,
                start.steps,
                start.stop
            );
        }
    }
    s
}

fn describe(e: &hpsoga::Evaluation) -> String {
    if e.is_feasible() {
        format!("T = {:.2} s", e.objective)
    } else {
        format!("T = {:.2} s, violation {:.3e}", e.objective, e.violation)
    }
}

pub fn write_solution(
    dir: &Path,
    scenario: &str,
    seed: u64,
    settings: &Value,
    run: &Run,
) -> std::io::Result<()> {
    let value = json!({
        "scenario": scenario,
        "algorithm": run.algorithm,
        "seed": seed,
        "settings": settings,
        "decision": run.report.best_point,
        "assessment": assessment_json(&run.assessment),
        "evaluation": {
            "objective": run.assessment.evaluation.objective,
            "violation": run.assessment.evaluation.violation,
        },
        "evaluations": run.report.evaluations,
        "iterations": run.report.iterations,
        "local_stage": run.report.local.as_ref().map(|local| json!({
            "engine_evaluations": local.engine_evaluations,
            "evaluations": local.evaluations,
            "starts": local.starts.iter().map(|s| json!({
                "from": { "objective": s.from.objective, "violation": s.from.violation },
                "to": { "objective": s.to.objective, "violation": s.to.violation },
                "evaluations": s.evaluations,
                "steps": s.steps,
                "stop": s.stop.to_string(),
            })).collect::<Vec<_>>(),
        })),
        "wall_time_s": run.report.elapsed.as_secs_f64(),
    });
    let text = serde_json::to_string_pretty(&value).map_err(std::io::Error::other)?;
    std::fs::write(dir.join("solution.json"), text + "\n")
}

pub fn write_trajectory(dir: &Path, traj: &Trajectory<6, 3>) -> std::io::Result<()> {
    let mut s = String::from("t,uav,v,gamma,chi,x,y,z,thrust,load_factor,bank\n");
    for node in 0..traj.len() {
        for uav in 0..traj.vehicles() {
            let x = traj.state(node, uav);
            let u = traj.control(node, uav);
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{},{},{}",
                traj.times[node],
                uav + 1,
                x[0],
                x[1],
                x[2],
                x[3],
                x[4],
                x[5],
                u[0],
                u[1],
                u[2]
            );
        }
    }
    std::fs::write(dir.join("trajectory.csv"), s)
}
