//! Assess a decision vector on the reference scenario.
//!
//! ```sh
//! cargo run --release --example assess -- FILE
//! ```
//!
//! FILE holds JSON: either an array of 151 numbers (the decision vector of
//! eq. 21: for UAV 1..5, for interval 1..10, thrust in N, load factor, bank
//! in rad; then dt_p in s) or an object with such an array under the key
//! `decision` (a `solution.json` written by the `paper_reconfiguration`
//! example is one). Prints one JSON object on stdout. A file that is not
//! such a vector is refused on stderr, naming the entry, with exit status 2.

use std::process::ExitCode;

use hpsoga::formation::{FormationProblem, Scenario};
use serde_json::Value;

#[path = "shared/assessment_json.rs"]
mod assessment_json;
use assessment_json::assessment_json;

fn refuse(msg: impl std::fmt::Display) -> ExitCode {
    eprintln!("assess: {msg}");
    ExitCode::from(2)
}

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let (Some(path), None) = (args.next(), args.next()) else {
        return refuse("usage: assess FILE");
    };
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) => return refuse(format!("cannot read {path}: {e}")),
    };
    let value: Value = match serde_json::from_str(&text) {
        Ok(v) => v,
        Err(e) => return refuse(format!("{path} is not JSON: {e}")),
    };
    let array = match &value {
        Value::Array(a) => a,
        Value::Object(o) => match o.get("decision") {
            Some(Value::Array(a)) => a,
            Some(_) => return refuse("\"decision\" is not an array"),
            None => return refuse("the object has no key \"decision\""),
        },
        _ => return refuse("expected an array of numbers or an object with \"decision\""),
    };
    let problem = match FormationProblem::new(Scenario::duan2013()) {
        Ok(p) => p,
        Err(e) => return refuse(e),
    };
    let expected = problem.layout().len();
    if array.len() != expected {
        return refuse(format!(
            "the decision has {} entries, expected {expected}",
            array.len()
        ));
    }
    let mut x = Vec::with_capacity(expected);
    for (i, v) in array.iter().enumerate() {
        match v.as_f64() {
            Some(f) => x.push(f),
            None => return refuse(format!("entry {i} is not a number: {v}")),
        }
    }
    // Names the entry that is NaN (impossible in JSON, but a number too
    // large for f64 parses as infinity) or out of bounds.
    let a = match problem.assess(&x) {
        Ok(a) => a,
        Err(e) => return refuse(e),
    };
    let out = assessment_json(&a);
    println!("{out}");
    ExitCode::SUCCESS
}
