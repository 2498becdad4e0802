//! A decision vector written to JSON by the examples reads back bit for
//! bit: `assess` must accept the `solution.json` that
//! `paper_reconfiguration` writes, bounds included (serde_json's default
//! float parser is off by one unit in the last place on some values, such
//! as pi / 3; the `float_roundtrip` feature makes it exact).

use hpsoga::Problem;
use hpsoga::formation::{FormationProblem, Scenario};

#[test]
fn decision_vectors_round_trip_through_json_exactly() {
    let problem = FormationProblem::new(Scenario::duan2013()).unwrap();
    let b = problem.bounds();
    let mut values: Vec<f64> = b.lower().iter().chain(b.upper()).copied().collect();
    // And values across the range, with many digits.
    values.extend((1..200).map(|i| (i as f64 * 0.7182818).sin() * 24516.625));
    let text = serde_json::to_string(&values).unwrap();
    let back: Vec<f64> = serde_json::from_str(&text).unwrap();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&back), bits(&values));
    assert!(problem.check_decision(&back[151..302]).is_ok());
}
