//! Several formations in one scenario: each vehicle's slot error measured
//! from its own formation's centre (checked against the simulated end
//! positions), with slot assignment by type within each formation, exact
//! derivatives, bad formations refused by name, and the file form.

use hpsoga::Problem;
use hpsoga::formation::{
    AircraftFormation, FormationProblem, PointMassAircraft, Scenario, ScenarioBuilder,
    SlotAssignment, SlotFrame,
};
use nalgebra::Vector3;

use crate::common::{assert_exact, climbing_flights, flights};

/// The reference fleet as two formations: UAVs 1 to 3 in a line around
/// UAV 3, UAVs 4 and 5 around UAV 4.
fn two() -> ScenarioBuilder<PointMassAircraft, 6, 3> {
    let km = 1e3;
    Scenario::duan2013()
        .into_builder()
        .formations([0, 0, 0, 1, 1])
        .centres([2, 3])
        .slots(
            [
                [-20.0, 20.0, 0.0],
                [-10.0, 10.0, 0.0],
                [0.0; 3],
                [0.0; 3],
                [-10.0, -10.0, 0.0],
            ]
            .map(|s| Vector3::from(s) * km),
        )
}

/// Sum of squared slot errors from the trajectory's last node, each slot
/// `slot_of[i]` relative to `centre_of[i]`, in the world's frame.
fn g1(problem: &AircraftFormation, x: &[f64], centre_of: &[usize], slot_of: &[usize]) -> f64 {
    let t = problem.simulate(x).unwrap();
    let end = |i: usize| {
        let s = t.state(t.len() - 1, i).unwrap();
        Vector3::new(s[3], s[4], s[5])
    };
    let slots = problem.scenario().slots();
    (0..slots.len())
        .map(|i| (end(i) - end(centre_of[i]) - slots[slot_of[i]]).norm_squared())
        .sum()
}

#[test]
fn each_slot_is_measured_from_its_own_formations_centre() {
    let problem = FormationProblem::new(two().build().unwrap()).unwrap();
    assert_eq!(problem.scenario().centres(), [2, 3]);
    let rows = flights::full_flights(&problem, 8, 2);
    for x in rows.chunks(problem.dimension()) {
        let rms = (g1(&problem, x, &[2, 2, 2, 3, 3], &[0, 1, 2, 3, 4]) / 5.0).sqrt();
        let a = problem.assess(x).unwrap();
        assert!(
            (a.rms_slot_error_m - rms).abs() <= 1e-9 * rms,
            "{} against {rms}",
            a.rms_slot_error_m
        );
    }
    // In the heading frame each formation's slots turn with its own
    // centre's heading at T (chi, the state's third component).
    let heading =
        FormationProblem::new(two().slot_frame(SlotFrame::Heading).build().unwrap()).unwrap();
    for x in rows.chunks(heading.dimension()) {
        let t = heading.simulate(x).unwrap();
        let end = |i: usize| *t.state(t.len() - 1, i).unwrap();
        let slots = heading.scenario().slots();
        let centre_of = [2, 2, 2, 3, 3];
        let g1: f64 = (0..5)
            .map(|i| {
                let (c, s) = (end(centre_of[i]), slots[i]);
                let (sin, cos) = c[2].sin_cos();
                let target = Vector3::new(cos * s.x - sin * s.y, sin * s.x + cos * s.y, s.z);
                let p = |v: nalgebra::SVector<f64, 6>| Vector3::new(v[3], v[4], v[5]);
                (p(end(i)) - p(c) - target).norm_squared()
            })
            .sum();
        let rms = (g1 / 5.0).sqrt();
        let a = heading.assess(x).unwrap();
        assert!(
            (a.rms_slot_error_m - rms).abs() <= 1e-7 * rms,
            "{} against {rms}",
            a.rms_slot_error_m
        );
    }
}

#[test]
fn slots_are_assigned_within_each_formation() {
    let problem = FormationProblem::new(
        two()
            .slot_assignment(SlotAssignment::ByType)
            .build()
            .unwrap(),
    )
    .unwrap();
    let rows = flights::full_flights(&problem, 12, 6);
    let mut swapped = 0;
    for x in rows.chunks(problem.dimension()) {
        let slots = problem.assigned_slots(x).unwrap();
        // UAVs 1 and 2 may exchange slots 1 and 2; the centres and UAV 5
        // keep theirs (formation 2 has one slot besides its centre).
        assert!(
            [vec![0, 1, 2, 3, 4], vec![1, 0, 2, 3, 4]].contains(&slots),
            "{slots:?}"
        );
        swapped += usize::from(slots[0] == 1);
        let best = [[0, 1, 2, 3, 4], [1, 0, 2, 3, 4]]
            .map(|s| g1(&problem, x, &[2, 2, 2, 3, 3], &s))
            .into_iter()
            .fold(f64::INFINITY, f64::min);
        let a = problem.assess(x).unwrap();
        let rms = (best / 5.0).sqrt();
        assert!((a.rms_slot_error_m - rms).abs() <= 1e-9 * rms);
    }
    assert!(swapped > 0, "no decision took the other assignment");
}

#[test]
fn derivatives_are_exact_with_several_formations() {
    let problem = FormationProblem::new(two().build().unwrap()).unwrap();
    let rows = climbing_flights(&problem, 2, 13);
    for x in rows.chunks(problem.dimension()) {
        assert_exact(&problem, x);
    }
}

#[test]
fn bad_formations_are_refused_by_name() {
    let err = |b: ScenarioBuilder<PointMassAircraft, 6, 3>| b.build().unwrap_err().to_string();
    let e = err(two().formations([0, 0, 2, 2, 2]).centres([2, 3]));
    assert!(e.contains("formation 2 has no vehicle"), "{e}");
    let e = err(two().centres([2]));
    assert!(e.contains("1 centres for 2 formations"), "{e}");
    let e = err(two().centres([2, 1]));
    assert!(
        e.contains("vehicle 2 as the centre of formation 2, but it is in formation 1"),
        "{e}"
    );
    let e = err(two().formations([0, 0, 0, 1, usize::MAX]));
    assert!(e.contains("vehicle 5 in formation"), "{e}");
    let e = err(two().formations([0, 0, 0, 1]));
    assert!(e.contains("4 entries for 5 vehicles"), "{e}");
    let e = err(two().centres([2, 4]));
    assert!(e.contains("centre slot") && e.contains("vehicle 5"), "{e}");
    let e = err(two().alignment(hpsoga::formation::Alignment::fly_on()));
    assert!(e.contains("several formations"), "{e}");
    // By type, each formation needs as many slots of a type as vehicles:
    // here the counts agree over the fleet, not within formation 1.
    let e = err(two()
        .slot_assignment(SlotAssignment::ByType)
        .vehicle_types(["a", "b", "x", "y", "a"])
        .slot_types(["a", "a", "x", "y", "b"]));
    assert!(
        e.contains("\"a\" in formation 1: 1 vehicles but 2 slots"),
        "{e}"
    );
}

#[test]
fn formations_have_a_file_form_that_reads_back() {
    let sc = two().build().unwrap();
    let text = sc.to_toml_string().unwrap();
    assert!(text.contains("centres = [3, 4]"), "{text}");
    assert!(text.contains("formation = 2"), "{text}");
    assert_eq!(Scenario::from_toml_str(&text).unwrap(), sc);
    let both = text.replace("centres = [3, 4]", "centre = 3\ncentres = [3, 4]");
    let e = Scenario::from_toml_str(&both).unwrap_err().to_string();
    assert!(
        e.contains("centre (one formation) or centres (several), not both"),
        "{e}"
    );
    let missing = text.replacen("formation = 1\n", "", 1);
    let e = Scenario::from_toml_str(&missing).unwrap_err().to_string();
    assert!(e.contains("uav 1: formation is missing"), "{e}");
}

#[test]
fn generated_fleets_start_and_end_within_the_distances() {
    for n in [2, 3, 5, 10, 20, 40, 64] {
        let s = Scenario::line_to_wedge(n).unwrap();
        let (safe, comm) = (s.safety_distance(), s.communication_distance());
        let start = |i: usize| {
            let x = s.initial_states()[i];
            Vector3::new(x[3], x[4], x[5])
        };
        for i in 0..n {
            // Each keeps its side and its lateral place: no paths cross.
            assert_eq!(s.slots()[i].y, start(i).y - start(s.centre()).y);
            for j in i + 1..n {
                let d = (start(i) - start(j)).norm();
                assert!(d >= safe && d <= comm, "{n}: start {i}-{j} at {d} m");
            }
        }
    }
    assert!(Scenario::line_to_wedge(65).is_err());
}
