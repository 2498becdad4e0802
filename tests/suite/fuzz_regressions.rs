//! Every input kept in `fuzz/regressions/` (crashes the fuzz targets found,
//! and hand-made hostile cases), run through the targets' own checks, so
//! that a fixed crash stays fixed without cargo-fuzz.

#[path = "../../fuzz/checks.rs"]
mod checks;

fn each(target: &str, check: fn(&[u8])) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/regressions")
        .join(target);
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let data = std::fs::read(&path).unwrap();
        let outcome = std::panic::catch_unwind(|| check(&data));
        assert!(outcome.is_ok(), "{target}: {} fails", path.display());
        count += 1;
    }
    assert!(count > 0, "no input kept for {target}");
}

#[test]
fn scenario_files() {
    each("scenario_toml", checks::scenario_toml);
}

#[test]
fn solution_files() {
    each("solution_json", checks::solution_json);
}

#[test]
fn repair() {
    each("repair", checks::repair);
}

#[test]
fn engines() {
    each("engines", checks::engines);
}

#[test]
fn islands() {
    each("islands", checks::islands);
}

#[test]
fn checkpoints() {
    each("checkpoint", checks::checkpoint);
}
