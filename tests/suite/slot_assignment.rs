//! Type-2 reconfiguration: slots assigned by type. The terminal error is
//! the smallest over every assignment within types (checked against all
//! permutations of the simulated end positions), the same bits in a
//! batch as alone, with exact derivatives; bad types are refused by name
//! before any evaluation; files and solutions carry the types and the
//! assignment.

use hpsoga::formation::{
    AircraftFormation, FormationProblem, PointMassAircraft, Scenario, ScenarioBuilder,
    SlotAssignment,
};
use hpsoga::study::Solution;
use hpsoga::{Evaluation, Hpsoga, Optimizer, Problem, Termination};
use nalgebra::Vector3;

use crate::common::{assert_exact, climbing_flights, flights};

type Aircraft = Scenario<PointMassAircraft, 6, 3>;

fn reference() -> ScenarioBuilder<PointMassAircraft, 6, 3> {
    Scenario::duan2013().into_builder()
}

/// Every permutation of `items`.
fn permutations(items: &[usize]) -> Vec<Vec<usize>> {
    if items.len() <= 1 {
        return vec![items.to_vec()];
    }
    let mut out = Vec::new();
    for i in 0..items.len() {
        let mut rest = items.to_vec();
        let first = rest.remove(i);
        for mut p in permutations(&rest) {
            p.insert(0, first);
            out.push(p);
        }
    }
    out
}

/// The smallest sum of squared slot errors over every assignment that
/// keeps the centre in its slot and each vehicle in a slot of its type,
/// from the trajectory's last node, and the assignment that gives it.
fn brute_force(problem: &AircraftFormation, x: &[f64]) -> (f64, Vec<usize>) {
    let sc = problem.scenario();
    let n = sc.vehicle_count();
    let t = problem.simulate(x).unwrap();
    let end: Vec<Vector3<f64>> = (0..n)
        .map(|i| {
            let s = t.state(t.len() - 1, i).unwrap();
            Vector3::new(s[3], s[4], s[5])
        })
        .collect();
    let c = sc.centre();
    let others: Vec<usize> = (0..n).filter(|&i| i != c).collect();
    let type_of = |l: &[String], i: usize| l.get(i).cloned().unwrap_or_default();
    let mut best = (f64::INFINITY, Vec::new());
    for p in permutations(&others) {
        let mut slot_of: Vec<usize> = (0..n).collect();
        for (v, s) in others.iter().zip(&p) {
            slot_of[*v] = *s;
        }
        if (0..n).any(|v| type_of(sc.vehicle_types(), v) != type_of(sc.slot_types(), slot_of[v])) {
            continue;
        }
        let g1: f64 = (0..n)
            .map(|v| (end[v] - end[c] - sc.slots()[slot_of[v]]).norm_squared())
            .sum();
        if g1 < best.0 {
            best = (g1, slot_of);
        }
    }
    best
}

fn typed(vehicles: [&str; 5], slots: [&str; 5]) -> Aircraft {
    reference()
        .slot_assignment(SlotAssignment::ByType)
        .vehicle_types(vehicles)
        .slot_types(slots)
        .build()
        .unwrap()
}

#[test]
fn the_terminal_error_is_the_smallest_over_every_assignment() {
    let scenarios = [
        reference()
            .slot_assignment(SlotAssignment::ByType)
            .build()
            .unwrap(),
        // Two types: UAVs 1 and 4 may exchange slots 1 and 4 only.
        typed(["a", "b", "c", "a", "b"], ["a", "b", "c", "a", "b"]),
    ];
    for sc in scenarios {
        let problem = FormationProblem::new(sc).unwrap();
        let n = problem.scenario().vehicle_count() as f64;
        let dim = problem.dimension();
        let rows = flights::full_flights(&problem, 12, 7);
        for x in rows.chunks(dim) {
            let (g1, slot_of) = brute_force(&problem, x);
            let a = problem.assess(x).unwrap();
            let rms = (g1 / n).sqrt();
            assert!(
                (a.rms_slot_error_m - rms).abs() <= 1e-9 * rms,
                "{} against the brute force's {rms}",
                a.rms_slot_error_m
            );
            assert_eq!(problem.assigned_slots(x).unwrap(), slot_of);
        }
    }
}

#[test]
fn types_keep_vehicles_in_their_own_slots_and_the_centre_in_its_own() {
    let problem =
        FormationProblem::new(typed(["a", "b", "c", "a", "b"], ["a", "b", "c", "a", "b"])).unwrap();
    let rows = flights::full_flights(&problem, 20, 3);
    for x in rows.chunks(problem.dimension()) {
        let slots = problem.assigned_slots(x).unwrap();
        assert_eq!(slots[2], 2);
        assert!([0, 3].contains(&slots[0]) && [0, 3].contains(&slots[3]));
        assert!([1, 4].contains(&slots[1]) && [1, 4].contains(&slots[4]));
    }
}

#[test]
fn by_type_is_never_worse_than_listed_and_listed_types_change_nothing() {
    let listed = FormationProblem::new(Scenario::duan2013()).unwrap();
    let by_type = FormationProblem::new(
        reference()
            .slot_assignment(SlotAssignment::ByType)
            .build()
            .unwrap(),
    )
    .unwrap();
    // Types that agree with the listing, under the listed assignment: the
    // same problem, bit for bit.
    let typed_listed = FormationProblem::new(
        reference()
            .vehicle_types(["x"; 5])
            .slot_types(["x"; 5])
            .build()
            .unwrap(),
    )
    .unwrap();
    let rows = flights::full_flights(&listed, 16, 11);
    for x in rows.chunks(listed.dimension()) {
        let (a, b) = (listed.assess(x).unwrap(), by_type.assess(x).unwrap());
        assert!(b.rms_slot_error_m <= a.rms_slot_error_m);
        assert_eq!(
            typed_listed.evaluate(x).unwrap(),
            listed.evaluate(x).unwrap()
        );
    }
}

#[test]
fn a_batch_gives_each_decision_its_bits_alone() {
    // Two types, listed with slots of other types.
    let problem =
        FormationProblem::new(typed(["a", "a", "c", "a", "b"], ["a", "b", "c", "a", "a"])).unwrap();
    let dim = problem.dimension();
    let rows = flights::full_flights(&problem, 19, 5);
    let width = problem.constraint_counts().total();
    let mut out = vec![Ok(Evaluation::WORST); 19];
    let mut g = vec![0.0; 19 * width];
    problem.evaluate_batch_with_constraints(&rows, &mut g, &mut out);
    let mut plain = vec![Ok(Evaluation::WORST); 19];
    problem.evaluate_batch(&rows, &mut plain);
    for (i, x) in rows.chunks(dim).enumerate() {
        let mut alone = vec![0.0; width];
        let e = problem.evaluate_with_constraints(x, &mut alone, &mut []);
        assert_eq!(out[i], e);
        assert_eq!(plain[i], e);
        let bits = |v: &[f64]| v.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&g[i * width..(i + 1) * width]), bits(&alone));
    }
}

#[test]
fn derivatives_are_exact_under_the_assignment() {
    let problem = FormationProblem::new(
        reference()
            .slot_assignment(SlotAssignment::ByType)
            .build()
            .unwrap(),
    )
    .unwrap();
    let rows = climbing_flights(&problem, 3, 17);
    for x in rows.chunks(problem.dimension()) {
        assert_exact(&problem, x);
    }
    // Not the listed assignment at every point, or the test would not
    // test the assignment.
    let moved: usize = rows
        .chunks(problem.dimension())
        .filter(|x| problem.assigned_slots(x).unwrap() != [0, 1, 2, 3, 4])
        .count();
    assert!(moved > 0, "every decision took the listed slots");
}

#[test]
fn bad_types_are_refused_by_name_before_any_evaluation() {
    let err = |b: ScenarioBuilder<PointMassAircraft, 6, 3>| b.build().unwrap_err().to_string();
    let by_type = || reference().slot_assignment(SlotAssignment::ByType);
    let e = err(by_type()
        .vehicle_types(["a", "a", "c", "a", "b"])
        .slot_types(["a", "b", "c", "a", "b"]));
    assert!(e.contains("\"a\": 3 vehicles but 2 slots"), "{e}");
    let e = err(by_type()
        .vehicle_types(["a", "a", "c", "a", "a"])
        .slot_types(["a", "a", "c", "a", "z"]));
    assert!(
        e.contains("slot 5's type \"z\", which no vehicle has"),
        "{e}"
    );
    let e = err(by_type().vehicle_types(["a"; 5]));
    assert!(
        e.contains("slot_types") && e.contains("0 names for 5 vehicles"),
        "{e}"
    );
    let e = err(by_type().vehicle_types(["a"; 4]).slot_types(["a"; 5]));
    assert!(e.contains("vehicle_types") && e.contains("4 names"), "{e}");
    let e = err(by_type()
        .vehicle_types(["a", "a", " ", "a", "a"])
        .slot_types(["a"; 5]));
    assert!(e.contains("vehicle 3's type \" \""), "{e}");
    let e = err(by_type()
        .vehicle_types(["a", "a", "b", "b", "a"])
        .slot_types(["a", "a", "a", "b", "b"]));
    assert!(e.contains("the centre, vehicle 3, of type \"b\""), "{e}");
    let e = err(reference()
        .vehicle_types(["a", "b", "a", "b", "a"])
        .slot_types(["a", "a", "a", "b", "b"]));
    assert!(
        e.contains("vehicle 2 of type \"b\" listed with a slot of type \"a\""),
        "{e}"
    );
}

#[test]
fn scenario_files_carry_the_types_the_assignment_and_the_axis() {
    let file = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/type2_scrambled.toml"
    ))
    .unwrap();
    let sc = Scenario::from_toml_str(&file).unwrap();
    assert_eq!(sc.slot_assignment(), SlotAssignment::ByType);
    assert_eq!(sc.vehicle_types().len(), 5);
    // The reference V with the slots of UAVs 1 and 5, and 2 and 4, exchanged.
    let r = Scenario::duan2013();
    for (i, j) in [(0, 4), (1, 3), (2, 2), (3, 1), (4, 0)] {
        assert_eq!(sc.slots()[i], r.slots()[j]);
        assert_eq!(sc.initial_states()[i], r.initial_states()[i]);
    }
    assert_eq!(
        Scenario::from_toml_str(&sc.to_toml_string().unwrap()).unwrap(),
        sc
    );

    // An axis set by hand now has a file form, and reads back.
    let axis = reference()
        .axis(Vector3::new(1.0, 2.0, 0.0))
        .build()
        .unwrap();
    let text = axis.to_toml_string().unwrap();
    assert!(text.contains("axis = [1.0, 2.0, 0.0]"), "{text}");
    assert_eq!(Scenario::from_toml_str(&text).unwrap(), axis);

    let missing = file.replacen("slot_type = \"aircraft\"\n", "", 1);
    let e = Scenario::from_toml_str(&missing).unwrap_err().to_string();
    assert!(e.contains("uav 1: slot_type is missing"), "{e}");
    let bad = file.replace(
        "slot_assignment = \"by_type\"",
        "slot_assignment = \"free\"",
    );
    let e = Scenario::from_toml_str(&bad).unwrap_err().to_string();
    assert!(e.contains("free") && e.contains("by_type"), "{e}");
}

#[test]
fn a_solution_records_the_slots_it_takes_and_reads_them_back() {
    let problem = FormationProblem::new(
        reference()
            .slot_assignment(SlotAssignment::ByType)
            .build()
            .unwrap(),
    )
    .unwrap();
    let report = Hpsoga::new()
        .population(10)
        .minimize(&problem, &Termination::new().max_iterations(3), 5)
        .unwrap();
    let s = Solution::new(&problem, "HPSOGA", 5, &report).unwrap();
    let taken: Vec<usize> = problem
        .assigned_slots(&report.best_point)
        .unwrap()
        .iter()
        .map(|s| s + 1)
        .collect();
    assert_eq!(s.assigned_slots.as_deref(), Some(&taken[..]));
    let back = Solution::from_json_str(&s.to_json_string().unwrap()).unwrap();
    assert_eq!(back, s);
    assert!(Solution::table(&[s]).contains("vehicle -> slot 1 -> "));

    // Listed: no record, and no key in the file.
    let listed = FormationProblem::new(Scenario::duan2013()).unwrap();
    let s = Solution::new(&listed, "HPSOGA", 5, &report).unwrap();
    assert!(s.assigned_slots.is_none());
    assert!(!s.to_json_string().unwrap().contains("assigned_slots"));
}
