//! Scenario files (`docs/scenario-format.md`): the shipped reference file,
//! defaults, errors that name the key, exact round trips, and the heading
//! frame of the slots.

use hpsoga::formation::{FormationProblem, PointMassAircraft, Scenario, SlotFrame, Vehicle};
use hpsoga::nalgebra::{SVector, Vector3};
use proptest::prelude::*;

#[test]
fn the_shipped_file_is_the_reference_scenario() {
    let text = include_str!("../../scenarios/duan2013.toml");
    assert_eq!(Scenario::from_toml_str(text).unwrap(), Scenario::duan2013());
}

#[test]
fn an_empty_file_is_the_reference_scenario_and_fields_override_it() {
    let empty = Scenario::from_toml_str("").unwrap();
    assert_eq!(empty.name(), "unnamed");
    assert_eq!(empty.slots(), Scenario::duan2013().slots());
    assert_eq!(
        empty.initial_states(),
        Scenario::duan2013().initial_states()
    );
    let s = Scenario::from_toml_str("safety_distance_km = 4.5\nintervals = 12\n").unwrap();
    assert_eq!(s.safety_distance(), 4500.0);
    assert_eq!(s.intervals(), 12);
    let m = Scenario::from_toml_str("safety_distance_m = 4500\n").unwrap();
    assert_eq!(m.safety_distance(), 4500.0);
}

#[test]
fn bad_files_are_refused_naming_the_key_and_line() {
    let uav = |body: &str| {
        format!(
            "centre = 1\n[[uav]]\n{body}\n[[uav]]\nposition_km = [0, 20, 1]\nslot_km = [-10, 10, 0]\n"
        )
    };
    let cases = [
        ("safety_distance_km = \"five\"\n".to_string(), "line 1"),
        (
            "name = \"x\"\nsafety_distanc_km = 5\n".into(),
            "safety_distanc_km",
        ),
        ("safety_distance_km = 50\n".into(), "safety_distance"),
        (
            "safety_distance_km = 5\nsafety_distance_m = 5000\n".into(),
            "not both",
        ),
        (
            "centre = 0\n".into(),
            "centre = 0 is not one of the 5 UAVs, numbered from 1",
        ),
        ("centre = 9\n".into(), "centre"),
        ("[aircraft]\nmass_kg = -1\n".into(), "mass"),
        (
            "[aircraft]\nmass_kg = inf\n".into(),
            "aircraft.mass_kg = inf is not finite",
        ),
        (
            "intervals = 1000000000000\n".into(),
            "intervals = 1000000000000",
        ),
        ("substeps = 100000\n".into(), "substeps = 100000"),
        ("intervals = 1000\nsubsteps = 1000\n".into(), "MAX_STEPS"),
        ("intervals = -3\n".into(), "line 1"),
        (
            uav("position_km = [0, 0, 1]\nslot_km = [0, 0, 0]\nspeed_mps = nan"),
            "uav 1: speed_mps = NaN",
        ),
        (
            uav("position_km = [0, 0, nan]\nslot_km = [0, 0, 0]"),
            "uav 1: position_km[2]",
        ),
        (
            uav("slot_km = [0, 0, 0]"),
            "uav 1: position_km (or position_m) is required",
        ),
        (uav("position_km = [0, 0]\nslot_km = [0, 0, 0]"), "line 3"),
        (
            "[[uav]]\nposition_km = [0, 0, 1]\nslot_km = [0, 0, 0]\n".into(),
            "vehicles = 1 is invalid: expected at least 2",
        ),
        (
            uav("position_km = [0, 0, 1]\nslot_km = [0, 0, 0]").replace("centre = 1\n", ""),
            "the reference scenario's centre",
        ),
        (
            uav("position_km = [0, 0, 1]\nslot_km = [0, 0, 0]\nspeed_mps = 500"),
            "vehicle 1",
        ),
        ("[alignment]\nlevel_rad = -0.1\n".into(), "level tolerance"),
        ("slot_frame = \"body\"\n".into(), "slot_frame"),
        // A fixed-size array takes exactly its numbers: no more, no text.
        (
            uav("position_km = [-12, 10, 2, 999]\nslot_km = [0, 0, 0]"),
            "exactly 3 numbers",
        ),
        (
            uav("position_km = [-12, \"10\", 2]\nslot_km = [0, 0, 0]"),
            "line 3",
        ),
        (
            "interval_length_s = [1, 2, 3]\n".into(),
            "exactly 2 numbers",
        ),
        ("[aircraft]\nspeed_mps = [100, \"350\"]\n".into(), "line 2"),
        (
            "[aircraft]\nload_factor = [0, 3, 4]\n".into(),
            "exactly 2 numbers",
        ),
        // Finite, but so far that the flight cannot be simulated.
        (
            uav("position_km = [1e305, 10, 2]\nslot_km = [0, 0, 0]"),
            "uav 1: position_km[0] = 1e305",
        ),
        (
            uav("position_km = [0, 0, 1]\nslot_km = [0, -1e300, 0]"),
            "uav 1: slot_km[1] = -1e300",
        ),
        (
            "safety_distance_km = 1e306\n".into(),
            "safety_distance_km = 1e306",
        ),
    ];
    for (text, needle) in cases {
        let err = Scenario::from_toml_str(&text).unwrap_err().to_string();
        assert!(err.contains(needle), "{text:?}: {err}");
        assert!(err.starts_with("scenario file: "), "{err}");
    }
}

/// A robot-sized formation meets the builder's aircraft-scale distances,
/// and the error says which default it hit.
#[test]
fn a_small_formation_is_told_which_default_it_hit() {
    let text = "centre = 1\n[[uav]]\nposition_m = [0, 0, 1000]\nslot_m = [0, 0, 0]\n\
                [[uav]]\nposition_m = [0, 20, 1000]\nslot_m = [-2, 2, 0]\n";
    let err = Scenario::from_toml_str(text).unwrap_err().to_string();
    assert!(err.contains("vehicles 1 and 2"), "{err}");
    assert!(err.contains("aircraft-scale default"), "{err}");
    let ok = format!("safety_distance_m = 1\ncommunication_distance_m = 100\n{text}");
    assert!(Scenario::from_toml_str(&ok).is_ok());
}

#[test]
fn the_reference_scenario_round_trips_and_keeps_its_km() {
    let s = Scenario::duan2013();
    let text = s.to_toml_string().unwrap();
    assert!(text.contains("position_km = [-12.0, 10.0, 2.0]"), "{text}");
    assert_eq!(Scenario::from_toml_str(&text).unwrap(), s);
}

fn scenario_strategy() -> impl Strategy<Value = Scenario<PointMassAircraft, 6, 3>> {
    (
        prop::collection::vec((-5e4..5e4f64, -5e4..5e4f64, 500.0..9e3f64), 2..6),
        110.0..340.0f64,
        -1.0..1.0f64,
        1usize..40,
        1usize..40,
        0.5..5.0f64,
        any::<bool>(),
    )
        .prop_map(
            |(starts, speed, heading, intervals, substeps, lo, heading_frame)| {
                let a = PointMassAircraft::default();
                let mut b = Scenario::builder().name("random");
                for (i, (x, y, z)) in starts.iter().enumerate() {
                    // A line of slots 6 km apart keeps every pair inside D_safe..D_comm.
                    let slot = Vector3::new(-6e3 * i as f64, 6e3 * i as f64 / 3.0, 0.0);
                    let slot = if i == 0 {
                        Vector3::zeros()
                    } else {
                        slot * (1.0 / 1.2)
                    };
                    b = b.vehicle(a, SVector::from([speed, 0.01, heading, *x, *y, *z]), slot);
                }
                b.communication_distance(1e6)
                    .safety_distance(1e3)
                    .intervals(intervals)
                    .substeps(substeps)
                    .interval_length(lo, lo * 7.0)
                    .slot_frame(if heading_frame {
                        SlotFrame::Heading
                    } else {
                        SlotFrame::World
                    })
                    .build()
                    .unwrap()
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Whatever the values, a scenario written to TOML reads back equal to
    /// the bit, lengths in km where that is exact and in m otherwise.
    #[test]
    fn toml_round_trips_are_exact(s in scenario_strategy()) {
        let text = s.to_toml_string().unwrap();
        prop_assert_eq!(Scenario::from_toml_str(&text).unwrap(), s);
    }
}

/// With slots in the heading frame, a formation flown on another heading
/// is as good as the same formation on the world's axes: rotating the
/// whole reference scenario about z by 90 degrees leaves every
/// heading-frame measure unchanged.
#[test]
fn heading_frame_slots_turn_with_the_formation() {
    let world = Scenario::duan2013();
    let build = |turn: f64| {
        let (sin, cos) = turn.sin_cos();
        let mut b = Scenario::builder().slot_frame(SlotFrame::Heading);
        for (x, s) in world.initial_states().iter().zip(world.slots()) {
            let mut x = *x;
            let (px, py) = (x[3], x[4]);
            x[3] = cos * px - sin * py;
            x[4] = sin * px + cos * py;
            x[2] += turn;
            b = b.vehicle(PointMassAircraft::default(), x, *s);
        }
        b.centre(world.centre()).build().unwrap()
    };
    let (p0, p90) = (
        FormationProblem::new(build(0.0)).unwrap(),
        FormationProblem::new(build(std::f64::consts::FRAC_PI_2)).unwrap(),
    );
    // Level flight at constant speed, every aircraft in a gentle turn of
    // its own: the formation ends on headings the slots do not know.
    let aircraft = PointMassAircraft::default();
    let mut x = Vec::new();
    for i in 0..5 {
        for _ in 0..10 {
            let bank = 0.05 * (i as f64 - 2.0);
            let n = 1.0 / bank.cos();
            x.extend([aircraft.drag(200.0, n), n, bank]);
        }
    }
    x.push(12.0);
    let (a0, a90) = (p0.assess(&x).unwrap(), p90.assess(&x).unwrap());
    assert!(a0.violations.aborted_at.is_none() && a90.violations.aborted_at.is_none());
    let rel = (a0.rms_slot_error_m - a90.rms_slot_error_m).abs() / a0.rms_slot_error_m;
    assert!(
        rel < 1e-9,
        "{} against {}",
        a0.rms_slot_error_m,
        a90.rms_slot_error_m
    );

    // In the world frame the turned flight misses the unturned slots.
    let fixed = FormationProblem::new(world.clone())
        .unwrap()
        .assess(&x)
        .unwrap();
    let turned_world = {
        let s = build(std::f64::consts::FRAC_PI_2);
        let mut b = Scenario::builder();
        for (x, slot) in s.initial_states().iter().zip(s.slots()) {
            b = b.vehicle(PointMassAircraft::default(), *x, *slot);
        }
        FormationProblem::new(b.centre(2).build().unwrap())
            .unwrap()
            .assess(&x)
            .unwrap()
    };
    assert!((fixed.rms_slot_error_m - turned_world.rms_slot_error_m).abs() > 1.0);

    // The heading-frame error is the world-frame error of the slots turned
    // by the centre's final heading, computed here independently.
    let traj = p90.simulate(&x).unwrap();
    let last = traj.len() - 1;
    let c = world.centre();
    let centre_state = traj.state(last, c).unwrap();
    let v = aircraft.velocity(centre_state, traj.control(last, c).unwrap());
    let chi = v.y.atan2(v.x);
    let (sin, cos) = chi.sin_cos();
    let centre = aircraft.position(centre_state);
    let g1: f64 = (0..5)
        .map(|i| {
            let s = world.slots()[i];
            let target = Vector3::new(cos * s.x - sin * s.y, sin * s.x + cos * s.y, s.z);
            (aircraft.position(traj.state(last, i).unwrap()) - centre - target).norm_squared()
        })
        .sum();
    let rms = (g1 / 5.0).sqrt();
    assert!(
        (rms - a90.rms_slot_error_m).abs() <= 1e-9 * rms,
        "{rms} against {}",
        a90.rms_slot_error_m
    );
}

#[test]
fn an_axis_alignment_is_refused_in_the_heading_frame() {
    let err =
        Scenario::from_toml_str("slot_frame = \"heading\"\n[alignment]\nalong_axis_rad = 0.1\n")
            .unwrap_err()
            .to_string();
    assert!(err.contains("along_axis"), "{err}");
}

/// Any serde format holds a scenario, and reading one goes through the
/// builder's checks.
#[test]
fn a_scenario_round_trips_through_serde_and_is_checked_when_read() {
    let s = Scenario::duan2013();
    let json = serde_json::to_string(&s).unwrap();
    let back: Scenario<PointMassAircraft, 6, 3> = serde_json::from_str(&json).unwrap();
    assert_eq!(back, s);
    let tampered = json.replace("\"safety_distance\":5000.0", "\"safety_distance\":50000.0");
    assert_ne!(tampered, json);
    let err = serde_json::from_str::<Scenario<PointMassAircraft, 6, 3>>(&tampered).unwrap_err();
    assert!(err.to_string().contains("safety_distance"), "{err}");
    let bad_aircraft = json.replace("\"mass\":5000.0", "\"mass\":-1.0");
    assert_ne!(bad_aircraft, json);
    let err = serde_json::from_str::<Scenario<PointMassAircraft, 6, 3>>(&bad_aircraft).unwrap_err();
    assert!(err.to_string().contains("mass"), "{err}");
    // A record whose lists are out of step is refused, not indexed past.
    let mut value: serde_json::Value = serde_json::from_str(&json).unwrap();
    value["slots"].as_array_mut().unwrap().pop();
    let err = serde_json::from_value::<Scenario<PointMassAircraft, 6, 3>>(value).unwrap_err();
    assert!(
        err.to_string()
            .contains("5 vehicles, 5 initial states, 4 slots"),
        "{err}"
    );
}

/// Every scenario the repository ships reads, and writes back as itself.
#[test]
fn every_shipped_scenario_reads_and_round_trips() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut names = Vec::new();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let s = Scenario::from_toml_file(&path).unwrap_or_else(|e| panic!("{e}"));
            let back = Scenario::from_toml_str(&s.to_toml_string().unwrap()).unwrap();
            assert_eq!(back, s, "{}", path.display());
            names.push(s.name().to_string());
        }
    }
    names.sort();
    assert_eq!(
        names,
        [
            "duan2013",
            "line_abreast7",
            "merge_two_vs",
            "no_fly_zone",
            "split_into_two",
            "type2_scrambled"
        ]
    );
}
