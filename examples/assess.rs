//! Assess a decision vector on the reference scenario, or on a scenario
//! file's.
//!
//! ```sh
//! cargo run --release --example assess -- FILE [SCENARIO.toml]
//! ```
//!
//! FILE holds JSON: either an array of numbers (the decision vector of
//! eq. 21: for each UAV, for each interval, thrust in N, load factor, bank
//! in rad; then dt_p in s) or a `solution.json` (`hpsoga::study::Solution`,
//! as the `paper_reconfiguration` example writes it), whose values a JSON
//! reader rounded by a few units in the last place onto a bound are read as
//! the bound. Prints one JSON object on stdout: the crate's assessment (RK4
//! at the scenario's sub-steps), and under `dopri5` the same measures from
//! an independent re-simulation with the adaptive Dormand-Prince
//! integrator at tolerances near machine precision, sampled ten times as
//! finely, so that a solution can be confirmed without trusting the
//! simulation that found it. Under a slot assignment by type, both measure
//! the terminal error under the slots the decision takes (printed as
//! `assigned_slots`, numbered from 1; a solution file's record of them must
//! agree). A re-simulation that fails (a flight that
//! leaves the model's domain, as random decisions do) is reported there as
//! a failed check, with why. The exit status is 0 when both say the
//! decision is a solution, 1 when either does not. A file that is not such
//! a vector is refused on stderr, naming the entry, with exit status 2.

use std::path::Path;
use std::process::ExitCode;

use hpsoga::files::{MAX_INPUT_BYTES, read_text};
use hpsoga::formation::{FormationProblem, PointMassAircraft, Scenario, SlotAssignment, Vehicle};
use hpsoga::integrate::Dopri5;
use hpsoga::study::Solution;
use nalgebra::{SVector, Vector3};
use serde_json::{Value, json};

fn refuse(msg: impl std::fmt::Display) -> ExitCode {
    eprintln!("assess: {msg}");
    ExitCode::from(2)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (path, scenario) = match args.as_slice() {
        [p] => (p, None),
        [p, s] => (p, Some(s)),
        _ => return refuse("usage: assess FILE [SCENARIO.toml]"),
    };
    let scenario = match scenario {
        None => Scenario::duan2013(),
        Some(s) => match read_text(Path::new(s), MAX_INPUT_BYTES)
            .and_then(|t| Scenario::from_toml_str(&t))
        {
            Ok(sc) => sc,
            Err(e) => return refuse(format!("{s}: {e}")),
        },
    };
    let problem = match FormationProblem::new(scenario) {
        Ok(p) => p,
        Err(e) => return refuse(e),
    };
    let text = match read_text(Path::new(path), MAX_INPUT_BYTES) {
        Ok(t) => t,
        Err(e) => return refuse(e),
    };
    // The slots a solution file says its vehicles take, numbered from 1.
    let mut recorded: Option<Vec<usize>> = None;
    let x = match serde_json::from_str::<Value>(&text) {
        Err(e) => return refuse(format!("{path} is not JSON: {e}")),
        Ok(Value::Array(_)) => match serde_json::from_str::<Vec<f64>>(&text) {
            Ok(x) => x,
            Err(e) => return refuse(format!("{path}: not an array of numbers: {e}")),
        },
        Ok(_) => match Solution::from_json_str(&text).and_then(|s| {
            recorded = s.assigned_slots.clone();
            s.decision_in(&problem)
        }) {
            Ok(x) => x,
            Err(e) => return refuse(format!("{path}: {e}")),
        },
    };
    // Names the entry that is out of bounds or of a wrong count.
    let a = match problem.assess(&x) {
        Ok(a) => a,
        Err(e) => return refuse(e),
    };
    // The slots the crate's simulation assigns; a file's record must agree.
    let slots = match problem.assigned_slots(&x) {
        Ok(s) => s,
        Err(e) => return refuse(e),
    };
    if let Some(r) = &recorded {
        let ours: Vec<usize> = slots.iter().map(|s| s + 1).collect();
        if *r != ours {
            return refuse(format!(
                "{path}: assigned_slots {r:?}, but the decision takes slots {ours:?}"
            ));
        }
    }
    let mut out = json!(a);
    if problem.scenario().slot_assignment() != SlotAssignment::Listed {
        out["assigned_slots"] = json!(slots.iter().map(|s| s + 1).collect::<Vec<_>>());
    }
    // A valid decision is always assessed: a re-simulation that cannot
    // fly it is a failed independent check, not malformed input.
    let check = resimulate(&problem, &x, &slots).unwrap_or_else(|e| {
        json!({
            "is_solution": false,
            "failed": format!("the Dopri5 re-simulation failed: {e}"),
        })
    });
    let confirmed = a.is_solution && check["is_solution"] == json!(true);
    out["dopri5"] = check;
    println!("{out}");
    if confirmed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

/// Samples per control interval in the re-simulation (RK4 has 20 nodes).
const SAMPLES: usize = 200;

/// Every vehicle flown again with Dopri5 (rtol 1e-11), sampled `SAMPLES`
/// times per interval by its continuous extension: the terminal slot error,
/// the pair distances, the envelope and the no-fly zones at every sample,
/// and whether that makes
/// a solution under the scenario's own limits. Vehicle `i` is measured
/// against slot `slots[i]`.
fn resimulate(
    problem: &FormationProblem<PointMassAircraft, 6, 3>,
    x: &[f64],
    slots: &[usize],
) -> Result<Value, hpsoga::Error> {
    let sc = problem.scenario();
    let layout = problem.layout();
    let dt = x[layout.interval_length_index()];
    let times: Vec<f64> = (1..=SAMPLES)
        .map(|k| dt * k as f64 / SAMPLES as f64)
        .collect();
    let dp = Dopri5::with_tolerances(vec![1e-11], vec![1e-9, 1e-11, 1e-11, 1e-7, 1e-7, 1e-7])?;
    // positions[sample][vehicle], the initial one first.
    let n = sc.vehicle_count();
    let mut positions = vec![Vec::with_capacity(n); layout.intervals() * SAMPLES + 1];
    let (mut min_speed, mut max_speed, mut max_gamma) = (f64::INFINITY, 0.0f64, 0.0f64);
    let mut envelope_ok = true;
    for (i, aircraft) in sc.vehicles().iter().enumerate() {
        let mut s: SVector<f64, 6> = sc.initial_states()[i];
        positions[0].push(aircraft.position(&s));
        for k in 0..layout.intervals() {
            let j = layout.index(i, k, 0);
            let u = aircraft.prepare(&SVector::<f64, 3>::new(x[j], x[j + 1], x[j + 2]));
            let rhs = |t: f64, s: &SVector<f64, 6>| aircraft.derivative(t, s, &u);
            let (samples, _) = dp.integrate_dense(&rhs, 0.0, &s, &times)?;
            for (m, state) in samples.iter().enumerate() {
                positions[1 + k * SAMPLES + m].push(aircraft.position(state));
                min_speed = min_speed.min(state[0]);
                max_speed = max_speed.max(state[0]);
                max_gamma = max_gamma.max(state[1].abs());
                envelope_ok &= aircraft.envelope_violation(state) == 0.0;
            }
            s = samples[SAMPLES - 1];
        }
    }
    let (mut min_pair, mut max_pair) = (f64::INFINITY, 0.0f64);
    let mut clearance = f64::INFINITY;
    for p in &positions {
        for at in p {
            for zone in sc.no_fly_zones() {
                clearance = clearance.min(-zone.depth(at));
            }
        }
        for a in 0..n {
            for b in a + 1..n {
                let d = (p[a] - p[b]).norm();
                min_pair = min_pair.min(d);
                max_pair = max_pair.max(d);
            }
        }
    }
    let end = &positions[positions.len() - 1];
    // Each slot relative to its own formation's centre.
    let centre = |i: usize| -> Vector3<f64> { end[sc.centres()[sc.formations()[i]]] };
    let squared: f64 = (0..n)
        .map(|i| ((end[i] - centre(i)) - sc.slots()[slots[i]]).norm_squared())
        .sum();
    let rms = (squared / n as f64).sqrt();
    let is_solution = rms <= sc.solution_tolerance()
        && min_pair >= sc.safety_distance()
        && max_pair <= sc.communication_distance()
        && envelope_ok
        && clearance >= 0.0;
    let mut out = json!({
        "samples_per_interval": SAMPLES,
        "rms_slot_error_m": rms,
        "min_pair_distance_m": min_pair,
        "max_pair_distance_m": max_pair,
        "min_speed_mps": min_speed,
        "max_speed_mps": max_speed,
        "max_abs_flight_path_rad": max_gamma,
        "is_solution": is_solution,
    });
    if !sc.no_fly_zones().is_empty() {
        out["min_zone_clearance_m"] = json!(clearance);
    }
    Ok(out)
}
