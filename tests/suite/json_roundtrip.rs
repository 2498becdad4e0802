//! A decision vector written to JSON by the examples reads back bit for
//! bit: `assess` must accept the `solution.json` that
//! `paper_reconfiguration` writes, bounds included (serde_json's default
//! float parser is off by one unit in the last place on some values, such
//! as pi / 3; the `float_roundtrip` feature makes it exact).

use hpsoga::formation::{FormationProblem, Scenario};
use hpsoga::study::{READ_SLACK_ULPS, Solution};
use hpsoga::{Error, Hpsoga, Optimizer, Problem, Termination};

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

/// A run's solution file, written and read by the library.
fn solution() -> (hpsoga::formation::AircraftFormation, Solution) {
    let problem = FormationProblem::new(Scenario::duan2013()).unwrap();
    let report = Hpsoga::new()
        .population(8)
        .minimize(&problem, &Termination::new().max_iterations(2), 3)
        .unwrap();
    let solution = Solution::new(&problem, "HPSOGA", 3, &report).unwrap();
    (problem, solution)
}

#[test]
fn a_solution_file_round_trips_exactly() {
    let (problem, mut solution) = solution();
    // Every bound, the values most easily moved out of the box.
    let b = problem.bounds();
    solution.decision = b.upper().to_vec();
    solution.decision[0] = b.lower()[0];
    let back = Solution::from_json_str(&solution.to_json_string().unwrap()).unwrap();
    assert_eq!(back, solution);
    assert_eq!(back.decision_in(&problem).unwrap(), solution.decision);
}

/// What a reader that rounds the last digit gives: every value at a bound
/// pushed outside it by up to `READ_SLACK_ULPS`, which `decision_in` puts
/// back on the bound; one more is refused, naming the entry.
#[test]
fn values_rounded_out_of_bounds_by_a_reader_are_put_back() {
    let (problem, mut solution) = solution();
    let b = problem.bounds();
    let outward = |v: f64, up: bool, k: u64| {
        (0..k).fold(v, |v, _| if up { v.next_up() } else { v.next_down() })
    };
    solution.decision = b
        .upper()
        .iter()
        .enumerate()
        .map(|(i, &u)| outward(u, true, 1 + i as u64 % READ_SLACK_ULPS))
        .collect();
    solution.decision[1] = outward(b.lower()[1], false, READ_SLACK_ULPS);
    let x = solution.decision_in(&problem).unwrap();
    assert_eq!(x[1], b.lower()[1]);
    assert_eq!(x[2..], b.upper()[2..]);
    assert!(problem.check_decision(&x).is_ok());

    solution.decision[7] = outward(b.upper()[7], true, READ_SLACK_ULPS + 1);
    match solution.decision_in(&problem) {
        Err(Error::OutOfBounds { index: 7, .. }) => {}
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_solution_file_names_what_is_wrong() {
    let (_, solution) = solution();
    let text = solution.to_json_string().unwrap();
    let cases = [
        (text.replace("\"seed\"", "\"sead\""), "sead"),
        (
            text.replace("\"algorithm\": \"HPSOGA\"", "\"algorithm\": 5"),
            "line 3",
        ),
        ("[1, 2]".to_string(), "solution file"),
    ];
    for (bad, needle) in cases {
        let err = Solution::from_json_str(&bad).unwrap_err().to_string();
        assert!(err.contains(needle), "{err}");
    }
    let mut nan = solution.clone();
    nan.decision[0] = f64::NAN;
    assert!(
        nan.to_json_string()
            .unwrap_err()
            .to_string()
            .contains("decision[0]")
    );
}

/// Every crossover of the crate reads back from JSON as itself, and the
/// JSON keeps the form it always had (the crossover alone, untagged); a
/// user's crossover is written as its description. (A checkpoint's binary
/// form is read back by the GA and HPSOGA checkpoint tests.)
#[test]
fn a_genetic_steps_crossover_round_trips_through_json() {
    use hpsoga::GeneticStep;
    use hpsoga::operators::{Crossover, CrossoverOperator, CrossoverPair};
    for c in [
        Crossover::Arithmetic,
        Crossover::Blend { alpha: 0.25 },
        Crossover::SimulatedBinary { eta: 15.0 },
    ] {
        let step = GeneticStep::new().crossover(c);
        let json = serde_json::to_value(&step).unwrap();
        assert_eq!(json["crossover"], serde_json::to_value(c).unwrap());
        let back: GeneticStep = serde_json::from_value(json).unwrap();
        assert_eq!(back, step);
        assert!(back.validate().is_ok());
    }

    #[derive(Debug)]
    struct Mine;
    impl CrossoverOperator for Mine {
        fn cross(&self, pair: CrossoverPair<'_>, _: &mut hpsoga::SearchRng) {
            let [a, b] = pair.parents;
            let [c, d] = pair.children;
            c.copy_from_slice(b);
            d.copy_from_slice(a);
        }
    }
    let step = GeneticStep::new().crossover(Mine);
    let json = serde_json::to_value(&step).unwrap();
    assert_eq!(json["crossover"], "Mine");
    let back: GeneticStep = serde_json::from_value(json).unwrap();
    // It names its settings, compares equal, and refuses to run as a
    // stand-in for the user's type.
    assert_eq!(back, step);
    let e = back.validate().unwrap_err().to_string();
    assert!(e.contains("crossover = Mine"), "{e}");
}

/// A genetic step's selection, mutation and repair read back from JSON as
/// themselves, in the form they always had; a user's is written as its
/// description and refuses to run once read back.
#[test]
fn a_genetic_steps_other_operators_round_trip_through_json() {
    use hpsoga::GeneticStep;
    use hpsoga::operators::{
        AccelerationMutation, FitnessTransform, Mutant, Mutation, MutationOperator, Repair,
        Selection,
    };
    let step = GeneticStep::new()
        .selection(Selection::Roulette(FitnessTransform::Rank))
        .mutation(AccelerationMutation::section_vi())
        .repair(Repair::Reflect);
    let json = serde_json::to_value(&step).unwrap();
    assert_eq!(json["selection"], serde_json::json!({"Roulette": "Rank"}));
    assert_eq!(
        json["mutation"],
        serde_json::to_value(Mutation::Acceleration(AccelerationMutation::section_vi())).unwrap()
    );
    assert_eq!(json["repair"], "Reflect");
    let back: GeneticStep = serde_json::from_value(json).unwrap();
    assert_eq!(back, step);
    assert!(back.validate().is_ok());

    #[derive(Debug)]
    struct Jitter {
        scale: f64,
    }
    impl MutationOperator for Jitter {
        fn mutate(&self, m: Mutant<'_>, _: &mut hpsoga::SearchRng) {
            m.child[0] += self.scale;
        }
    }
    let step = GeneticStep::new().mutation(Jitter { scale: 0.5 });
    let json = serde_json::to_value(&step).unwrap();
    assert_eq!(json["mutation"], "Jitter { scale: 0.5 }");
    let back: GeneticStep = serde_json::from_value(json).unwrap();
    assert_eq!(back, step);
    let e = back.validate().unwrap_err().to_string();
    assert!(e.contains("mutation = Jitter { scale: 0.5 }"), "{e}");
}

fn any_float() -> impl proptest::strategy::Strategy<Value = f64> {
    use proptest::prelude::*;
    prop_oneof![
        any::<f64>(),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(f64::NAN),
        Just(-0.0),
    ]
}

/// The bits of a value, with every NaN as one (JSON keeps no payload).
fn bits(v: f64) -> u64 {
    if v.is_nan() {
        f64::NAN.to_bits()
    } else {
        v.to_bits()
    }
}

proptest::proptest! {
    /// An evaluation reads back from JSON as it was, infinities and NaN
    /// included (serde_json alone writes them as null, which it cannot
    /// read back), and from the binary form bit for bit.
    #[test]
    fn an_evaluation_round_trips_whatever_its_values(
        objective in any_float(),
        violation in any_float(),
    ) {
        let e = hpsoga::Evaluation::new(objective, violation);
        let text = serde_json::to_string(&e).unwrap();
        let back: hpsoga::Evaluation = serde_json::from_str(&text).unwrap();
        proptest::prop_assert_eq!(bits(back.objective), bits(objective), "{}", text);
        proptest::prop_assert_eq!(bits(back.violation), bits(violation), "{}", text);
    }
}

/// A report whose population still holds the worst evaluation (a run
/// that evaluated nothing valid) reads back from JSON.
#[test]
fn a_report_with_the_worst_evaluation_round_trips_through_json() {
    use hpsoga::{Bounds, EvaluationFailure, EvaluationResult, Problem};
    struct Failing(Bounds);
    impl Problem for Failing {
        fn bounds(&self) -> &Bounds {
            &self.0
        }
        fn evaluate(&self, _: &[f64]) -> EvaluationResult {
            Err(EvaluationFailure::new("always"))
        }
    }
    let problem = Failing(Bounds::uniform(2, 0.0, 1.0).unwrap());
    let report = Hpsoga::new()
        .population(6)
        .minimize(&problem, &Termination::new().max_iterations(2), 1)
        .unwrap();
    assert_eq!(report.best, hpsoga::Evaluation::WORST);
    let text = serde_json::to_string(&report).unwrap();
    let back: hpsoga::Report = serde_json::from_str(&text).unwrap();
    assert!(back.same_outcome(&report), "{text}");
}

#[test]
fn hybrid_settings_without_a_mating_read_as_the_mating_they_ran_with() {
    let new = Hpsoga::new();
    let mut value = serde_json::to_value(&new).unwrap();
    let back: Hpsoga = serde_json::from_value(value.clone()).unwrap();
    assert_eq!(back, new);
    // Settings saved before the mating was a setting mated anywhere on
    // the genetic side.
    value.as_object_mut().unwrap().remove("mating").unwrap();
    let old: Hpsoga = serde_json::from_value(value).unwrap();
    assert_eq!(old.mating, hpsoga::Mating::GeneticSide);
    assert_eq!(old, new.mating(hpsoga::Mating::GeneticSide));
}
