//! Checkpoints: a run stopped at any point and resumed from its checkpoint
//! ends exactly where the uninterrupted run ends; a checkpoint of another
//! run, or a damaged one, is refused with a reason that names the cause.

use hpsoga::Cmaes;
use hpsoga::testfns::Rastrigin;
use hpsoga::{
    Bounds, Checkpointing, De, Engine, Error, EvaluationResult, Ga, Hpsoga, Lshade, NoObserver,
    Problem, Pso, Ranking, Report, Run, RunOptions, Termination,
};
use proptest::prelude::*;
use serde::Serialize;
use serde::de::DeserializeOwned;

fn problem() -> Rastrigin {
    Rastrigin::new(3).unwrap()
}

fn options() -> RunOptions {
    // 8 * 16 = 128 evaluations; 100 cuts the last batches short.
    RunOptions::new(
        Termination::new().max_iterations(15).max_evaluations(100),
        21,
    )
    .ranking(Ranking::Penalty)
}

fn evaluate(problem: &dyn Problem, rows: &[f64]) -> Vec<EvaluationResult> {
    rows.chunks(problem.dimension())
        .map(|x| problem.evaluate(x))
        .collect()
}

/// Runs `told` iterations by hand (and one more ask if `mid_iteration`),
/// checkpoints to bytes, resumes from them and runs to the end.
fn interrupted<E>(engine: E, told: usize, mid_iteration: bool) -> Report
where
    E: Engine + Clone + Serialize + DeserializeOwned + PartialEq + std::fmt::Debug,
    E::State: Serialize + DeserializeOwned,
{
    let p = problem();
    let mut run = Run::new(engine.clone(), p.bounds(), options()).unwrap();
    for _ in 0..told {
        if run.is_finished() {
            break;
        }
        let results = evaluate(&p, run.ask());
        run.tell(&results).unwrap();
    }
    if mid_iteration {
        let _ = run.ask();
    }
    let bytes = run.to_checkpoint_bytes().unwrap();
    drop(run);
    let mut resumed = Run::from_checkpoint_bytes(engine, p.bounds(), &options(), &bytes).unwrap();
    resumed.minimize(&p, &mut NoObserver).unwrap()
}

fn uninterrupted<E: Engine + Clone>(engine: E) -> Report {
    let p = problem();
    Run::new(engine, p.bounds(), options())
        .unwrap()
        .minimize(&p, &mut NoObserver)
        .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn resuming_at_any_point_gives_the_uninterrupted_run(told in 0usize..18, mid in any::<bool>()) {
        let pso = Pso::new().population(8);
        prop_assert!(interrupted(pso.clone(), told, mid).same_outcome(&uninterrupted(pso)));
        let ga = Ga::new().population(8);
        prop_assert!(interrupted(ga.clone(), told, mid).same_outcome(&uninterrupted(ga)));
        let hybrid = Hpsoga::paper().population(8);
        prop_assert!(interrupted(hybrid.clone(), told, mid).same_outcome(&uninterrupted(hybrid)));
        let de = De::new().population(8);
        prop_assert!(interrupted(de.clone(), told, mid).same_outcome(&uninterrupted(de)));
        let shade = Lshade::jso(3).population(12);
        prop_assert!(interrupted(shade.clone(), told, mid).same_outcome(&uninterrupted(shade)));
        let cma = Cmaes::new(3);
        prop_assert!(interrupted(cma.clone(), told, mid).same_outcome(&uninterrupted(cma)));
    }
}

fn refusal(result: Result<Run<Pso>, Error>) -> String {
    match result {
        Err(Error::Checkpoint { reason, .. }) => reason,
        Err(other) => panic!("expected a checkpoint error, got {other}"),
        Ok(_) => panic!("a foreign checkpoint was accepted"),
    }
}

#[test]
fn a_checkpoint_of_another_run_is_refused_with_the_reason() {
    let p = problem();
    let pso = Pso::new().population(8);
    let mut run = Run::new(pso.clone(), p.bounds(), options()).unwrap();
    let results = evaluate(&p, run.ask());
    run.tell(&results).unwrap();
    let bytes = run.to_checkpoint_bytes().unwrap();
    let load = |engine: Pso, bounds: &Bounds, options: &RunOptions, bytes: &[u8]| {
        refusal(Run::from_checkpoint_bytes(engine, bounds, options, bytes))
    };

    let other_seed = RunOptions::new(*options().get_termination(), 22).ranking(Ranking::Penalty);
    assert!(load(pso.clone(), p.bounds(), &other_seed, &bytes).contains("seed"));
    let other_ranking = options().ranking(Ranking::Feasibility);
    assert!(load(pso.clone(), p.bounds(), &other_ranking, &bytes).contains("ranking"));
    let other_end =
        RunOptions::new(Termination::new().max_iterations(16), 21).ranking(Ranking::Penalty);
    assert!(load(pso.clone(), p.bounds(), &other_end, &bytes).contains("termination"));
    let other_settings = Pso::new().population(9);
    assert!(load(other_settings, p.bounds(), &options(), &bytes).contains("engine settings"));
    let other_bounds = Bounds::uniform(3, -1.0, 1.0).unwrap();
    assert!(load(pso.clone(), &other_bounds, &options(), &bytes).contains("bounds"));

    // Another engine's checkpoint.
    let ga = Ga::new().population(8);
    let mut ga_run = Run::new(ga, p.bounds(), options()).unwrap();
    let results = evaluate(&p, ga_run.ask());
    ga_run.tell(&results).unwrap();
    let ga_bytes = ga_run.to_checkpoint_bytes().unwrap();
    let reason = load(pso.clone(), p.bounds(), &options(), &ga_bytes);
    // Named, not "a varint that did not terminate" from reading a GA's
    // state as a swarm's.
    assert!(reason.contains("made by engine GA, not PSO"), "{reason}");

    // Damaged bytes: truncated at every length, one byte flipped anywhere
    // in the payload, another format version, not a checkpoint at all.
    for cut in [0, 7, 27, 28, bytes.len() / 2, bytes.len() - 1] {
        let reason = load(pso.clone(), p.bounds(), &options(), &bytes[..cut]);
        assert!(
            reason.contains("truncated") || reason.contains("not a checkpoint"),
            "cut at {cut}: {reason}"
        );
    }
    for at in [28, 40, bytes.len() - 1] {
        let mut flipped = bytes.clone();
        flipped[at] ^= 0x10;
        assert!(load(pso.clone(), p.bounds(), &options(), &flipped).contains("corrupt"));
    }
    let mut versioned = bytes.clone();
    versioned[8] = 99;
    assert!(load(pso.clone(), p.bounds(), &options(), &versioned).contains("format version"));
    assert!(load(pso, p.bounds(), &options(), b"{\"json\": true}").contains("not a checkpoint"));
}

#[test]
fn checkpoint_files_are_written_atomically_and_resume_a_finished_run_to_its_report() {
    let dir = std::env::temp_dir().join(format!("hpsoga-ckpt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("hybrid.ckpt");
    let p = problem();
    let engine = Hpsoga::new().population(8);
    let every = Checkpointing::every(4, &path).unwrap();
    let first = Run::new(engine.clone(), p.bounds(), options())
        .unwrap()
        .minimize_checkpointed(&p, &mut NoObserver, &every)
        .unwrap();
    // Only the checkpoint is left in the folder: no temporary file.
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, vec![std::ffi::OsString::from("hybrid.ckpt")]);
    // The last checkpoint is of the finished run: resuming it evaluates
    // nothing more and gives the same report.
    let mut resumed = Run::resume(engine, p.bounds(), &options(), &path).unwrap();
    assert!(resumed.is_finished());
    assert!(
        resumed
            .minimize(&p, &mut NoObserver)
            .unwrap()
            .same_outcome(&first)
    );

    let missing = Run::resume(Pso::new(), p.bounds(), &options(), &dir.join("none"));
    assert!(refusal(missing).contains("cannot read"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_run_with_a_local_stage_resumes_to_the_same_bits() {
    let p = hpsoga::testfns::Rosenbrock::new(4).unwrap();
    let options = RunOptions::new(Termination::new().max_evaluations(3_000), 8)
        .stage(hpsoga::LocalSearch::new());
    let whole = Run::new(Pso::new().population(10), p.bounds(), options.clone())
        .unwrap()
        .minimize(&p, &mut NoObserver)
        .unwrap();
    assert!(whole.local.as_ref().is_some_and(|l| l.evaluations > 0));

    // Stopped in the engine stage, resumed: the local stage follows.
    let mut run = Run::new(Pso::new().population(10), p.bounds(), options.clone()).unwrap();
    for _ in 0..30 {
        let results = evaluate(&p, run.ask());
        run.tell(&results).unwrap();
    }
    let bytes = run.to_checkpoint_bytes().unwrap();
    let mut resumed =
        Run::from_checkpoint_bytes(Pso::new().population(10), p.bounds(), &options, &bytes)
            .unwrap();
    let report = resumed.minimize(&p, &mut NoObserver).unwrap();
    assert!(report.same_outcome(&whole));

    // A finished run's checkpoint holds the local stage's report.
    let bytes = resumed.to_checkpoint_bytes().unwrap();
    let done = Run::from_checkpoint_bytes(Pso::new().population(10), p.bounds(), &options, &bytes)
        .unwrap();
    assert!(done.report().same_outcome(&whole));

    // Another stage is another run.
    let other = options.clone().stage(hpsoga::LocalSearch::new().starts(1));
    let refused = Run::from_checkpoint_bytes(Pso::new().population(10), p.bounds(), &other, &bytes);
    assert!(refusal(refused).contains("stages differ"));
}

/// A huge file is judged by its header alone: another format, a declared
/// length that is not the file's, or a length over the cap are refused
/// without reading the rest (a sparse terabyte would take hours).
#[test]
fn a_checkpoint_file_is_refused_from_its_header_before_it_is_read() {
    let dir = tempfile::tempdir().unwrap();
    let p = problem();
    let path = dir.path().join("run.ckpt");
    let mut run = Run::new(Pso::new().population(8), p.bounds(), options()).unwrap();
    let results = evaluate(&p, run.ask());
    run.tell(&results).unwrap();
    let bytes = run.to_checkpoint_bytes().unwrap();
    let resume = |path: &std::path::Path| {
        refusal(Run::resume(
            Pso::new().population(8),
            p.bounds(),
            &options(),
            path,
        ))
    };
    let sparse = |head: &[u8], len: u64| {
        std::fs::write(&path, head).unwrap();
        std::fs::OpenOptions::new()
            .write(true)
            .open(&path)
            .unwrap()
            .set_len(len)
            .unwrap();
    };
    // Zeros: not a checkpoint at all.
    sparse(&[], 1 << 40);
    assert!(
        resume(&path).contains("not a checkpoint"),
        "{}",
        resume(&path)
    );
    // A true header, then a terabyte the header does not declare.
    sparse(&bytes[..28], 1 << 40);
    assert!(resume(&path).contains("more than"), "{}", resume(&path));
    // A true header declaring a terabyte, on a file that holds less.
    let mut head = bytes[..28].to_vec();
    head[12..20].copy_from_slice(&(1u64 << 40).to_le_bytes());
    sparse(&head, 1 << 20);
    assert!(
        resume(&path).contains("truncated or padded"),
        "{}",
        resume(&path)
    );
    // The cap is the one documented, and the real checkpoint still reads.
    assert_eq!(hpsoga::checkpoint::MAX_CHECKPOINT_BYTES, 1 << 30);
    std::fs::write(&path, &bytes).unwrap();
    assert!(Run::resume(Pso::new().population(8), p.bounds(), &options(), &path).is_ok());
}

/// The temporaries that kills during checkpoint writes leave beside the
/// checkpoint are removed by the next checkpointed run; other files stay.
#[test]
fn a_checkpointed_run_sweeps_the_temporaries_of_killed_writes() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.ckpt");
    for left in [".run.ckpt.Ab3dE9.tmp", ".run.ckpt.000000.tmp"] {
        std::fs::write(dir.path().join(left), b"half a checkpoint").unwrap();
    }
    for other in [
        ".run.ckpt.toolong7.tmp",
        ".other.ckpt.Ab3dE9.tmp",
        "notes.txt",
    ] {
        std::fs::write(dir.path().join(other), b"not ours").unwrap();
    }
    let p = problem();
    let every = Checkpointing::every(4, &path).unwrap();
    Run::new(Pso::new().population(8), p.bounds(), options())
        .unwrap()
        .minimize_checkpointed(&p, &mut NoObserver, &every)
        .unwrap();
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            ".other.ckpt.Ab3dE9.tmp",
            ".run.ckpt.toolong7.tmp",
            "notes.txt",
            "run.ckpt"
        ]
    );
}

/// A dangling link where the checkpoint goes is refused, not taken for a
/// fresh start.
#[cfg(unix)]
#[test]
fn a_dangling_link_as_the_checkpoint_is_refused() {
    use hpsoga::formation::Scenario;
    use hpsoga::study::{Algorithm, Preset};
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.ckpt");
    std::os::unix::fs::symlink(dir.path().join("gone"), &path).unwrap();
    let mut preset = Preset::tuned();
    preset.iterations = 2;
    preset.population = 8;
    let problem = preset.problem(Scenario::duan2013()).unwrap();
    let result = preset.solve_checkpointed(
        Algorithm::Pso,
        &problem,
        1,
        &mut NoObserver,
        None,
        Some(&path),
    );
    assert!(
        matches!(result, Err(Error::Checkpoint { .. })),
        "{result:?}"
    );
}
