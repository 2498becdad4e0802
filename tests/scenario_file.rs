//! The scenario-file reader of the `paper_reconfiguration` example, and the
//! reference scenario the repository ships as a file.

#[path = "../examples/paper_reconfiguration/scenario_file.rs"]
mod scenario_file;

use hpsoga::formation::Scenario;

#[test]
fn the_shipped_file_is_the_reference_scenario() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/duan2013.toml"
    ))
    .unwrap();
    let (name, scenario) = scenario_file::parse(&text).unwrap();
    assert_eq!(name, "duan2013");
    assert_eq!(scenario, Scenario::duan2013());
}

#[test]
fn an_empty_file_is_the_reference_scenario_and_fields_override_it() {
    assert_eq!(scenario_file::parse("").unwrap().1, Scenario::duan2013());
    let (_, s) = scenario_file::parse("safety_distance_km = 4.5\nintervals = 12\n").unwrap();
    assert_eq!(s.safety_distance(), 4500.0);
    assert_eq!(s.intervals(), 12);
    assert_eq!(s.slots(), Scenario::duan2013().slots());
}

#[test]
fn bad_files_are_refused_naming_the_field_and_line() {
    let cases = [
        ("safety_distance_km = \"five\"\n", "line 1"),
        ("name = \"x\"\nsafety_distanc_km = 5\n", "safety_distanc_km"),
        ("safety_distance_km = 50\n", "safety_distance"),
        ("centre = 0\n", "centre"),
        ("centre = 9\n", "centre"),
        ("[aircraft]\nmass_kg = -1\n", "mass"),
        (
            "[[uav]]\nposition_km = [0, 0, 1]\nslot_km = [0, 0, 0]\n",
            "vehicles",
        ),
        (
            "[[uav]]\nposition_km = [0, 0]\nslot_km = [0, 0, 0]\n",
            "line 2",
        ),
        ("[alignment]\nlevel_rad = -0.1\n", "level tolerance"),
    ];
    for (text, needle) in cases {
        let err = scenario_file::parse(text).unwrap_err();
        assert!(err.contains(needle), "{text:?}: {err}");
    }
}
