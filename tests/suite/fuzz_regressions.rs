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

/// A genuine checkpoint payload of engine `which` (the harness's
/// numbering) after `told` iterations, on the harness's problem.
fn genuine_payload(which: u8, told: usize) -> Vec<u8> {
    use hpsoga::Problem;
    let (sphere, options) = checks::checkpoint_problem();
    let mut run =
        hpsoga::Run::new(checks::checkpoint_engine(which), sphere.bounds(), options).unwrap();
    for _ in 0..told {
        let results: Vec<_> = run.ask().chunks(3).map(|x| sphere.evaluate(x)).collect();
        run.tell(&results).unwrap();
    }
    // The header is 28 bytes: magic, format, length, checksum.
    run.to_checkpoint_bytes().unwrap()[28..].to_vec()
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(200))]

    /// A genuine checkpoint of any engine with bytes changed and its
    /// checksum forged to match: refused, or a run inside the box; never
    /// a panic.
    #[test]
    fn forged_checkpoints_of_every_engine_never_panic(
        which in 0u8..6,
        told in 1usize..6,
        flips in proptest::collection::vec(
            (proptest::prelude::any::<usize>(), proptest::prelude::any::<u8>()),
            0..4,
        ),
    ) {
        let mut payload = genuine_payload(which, told);
        for (at, value) in flips {
            let i = at % payload.len();
            payload[i] = value;
        }
        let mut data = vec![which];
        data.extend(payload);
        let outcome = std::panic::catch_unwind(|| checks::checkpoint(&data));
        proptest::prop_assert!(outcome.is_ok());
    }
}

/// The harness's header is the crate's: an untouched payload resumes for
/// every engine, so the forged ones above reach the engines' state checks.
#[test]
fn the_harness_header_resumes_a_genuine_payload() {
    use hpsoga::Problem;
    for which in 0u8..6 {
        let bytes = checks::checkpoint_file(&genuine_payload(which, 3));
        let (sphere, options) = checks::checkpoint_problem();
        let engine = checks::checkpoint_engine(which);
        let run = hpsoga::Run::from_checkpoint_bytes(engine, sphere.bounds(), &options, &bytes);
        assert!(run.is_ok(), "engine {which}: {:?}", run.err());
    }
}
