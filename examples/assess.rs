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
//! an independent re-simulation (`FormationProblem::recheck`: the adaptive
//! Dormand-Prince integrator at tolerances near machine precision, sampled
//! ten times as finely), so that a solution can be confirmed without
//! trusting the simulation that found it. Under a slot assignment by type, both measure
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
use hpsoga::formation::{FormationProblem, RecheckSettings, Scenario, SlotAssignment};
use hpsoga::study::Solution;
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
    let check = match problem.recheck(&x, &RecheckSettings::default()) {
        Ok(c) => json!(c),
        Err(e) => json!({
            "is_solution": false,
            "failed": format!("the Dopri5 re-simulation failed: {e}"),
        }),
    };
    let confirmed = a.is_solution && check["is_solution"] == json!(true);
    out["dopri5"] = check;
    println!("{out}");
    if confirmed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}
