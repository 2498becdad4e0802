//! A run knows its problem: resumed, or handed a second problem, it goes
//! on only with the one it began with, and a refusal names what differs.

use hpsoga::formation::Scenario;
use hpsoga::study::{Algorithm, Preset};
use hpsoga::testfns::{Rastrigin, Sphere};
use hpsoga::{
    Bounds, Checkpointing, ConstrainedProblem, ConstraintCounts, Error, EvaluationFailure,
    EvaluationResult, NoObserver, Problem, Pso, Run, RunOptions, Termination, VectorConstrained,
    ViolationMeasure,
};

fn options() -> RunOptions {
    RunOptions::new(Termination::new().max_iterations(6), 5)
}

/// The part an `OtherProblem` refusal names.
fn differing(result: hpsoga::Result<hpsoga::Report>) -> String {
    match result {
        Err(Error::OtherProblem { part }) => part,
        other => panic!("expected a refusal naming the problem, got {other:?}"),
    }
}

/// Three iterations on `first`, to checkpoint bytes; resumed, then run on
/// `second`.
fn resumed_on(first: &dyn Problem, second: &dyn Problem) -> hpsoga::Result<hpsoga::Report> {
    let pso = Pso::new().population(6);
    let mut run = Run::new(pso.clone(), first.bounds(), options()).unwrap();
    for _ in 0..3 {
        let results: Vec<EvaluationResult> = (run.ask().chunks(first.dimension()))
            .map(|x| first.evaluate(x))
            .collect();
        run.tell(&results).unwrap();
    }
    // The ask/tell run has met no problem: a loop step records it.
    let mut run = Run::from_checkpoint_bytes(
        pso.clone(),
        first.bounds(),
        &options(),
        &run.to_checkpoint_bytes().unwrap(),
    )
    .unwrap();
    let mut stop_at_once = |_: &hpsoga::Progress| hpsoga::Control::Stop;
    run.minimize(first, &mut stop_at_once).unwrap();
    let bytes = run.to_checkpoint_bytes().unwrap();
    let mut resumed = Run::from_checkpoint_bytes(pso, first.bounds(), &options(), &bytes).unwrap();
    resumed.minimize(second, &mut NoObserver)
}

#[test]
fn a_checkpoint_resumed_on_another_problem_with_the_same_bounds_is_refused_naming_it() {
    let (rastrigin, sphere) = (Rastrigin::new(3).unwrap(), Sphere::new(3).unwrap());
    assert_eq!(rastrigin.bounds(), sphere.bounds());
    assert_eq!(differing(resumed_on(&rastrigin, &sphere)), "kind");
    // The same problem goes on.
    assert!(resumed_on(&rastrigin, &Rastrigin::new(3).unwrap()).is_ok());
}

/// A problem of the user's with constraints, and (optionally) no
/// fingerprint.
struct Shifted {
    bounds: Bounds,
    rows: usize,
    shift: f64,
    fingerprinted: bool,
}

impl ConstrainedProblem for Shifted {
    fn bounds(&self) -> &Bounds {
        &self.bounds
    }
    fn constraint_counts(&self) -> ConstraintCounts {
        ConstraintCounts::new(self.rows, 0)
    }
    fn objective_and_constraints(
        &self,
        x: &[f64],
        g: &mut [f64],
        _h: &mut [f64],
    ) -> Result<f64, EvaluationFailure> {
        g.fill(x[0] - 1.0);
        Ok((x[0] - self.shift).powi(2))
    }
    fn fingerprint(&self) -> Option<hpsoga::Fingerprint> {
        (self.fingerprinted)
            .then(|| hpsoga::Fingerprint::new("shifted").with_f64s("shift", &[self.shift]))
    }
}

#[test]
fn constraint_counts_fingerprints_and_measures_are_compared_and_named() {
    let bounds = Bounds::uniform(2, -3.0, 3.0).unwrap();
    let make = |rows, shift, fingerprinted| {
        VectorConstrained::new(Shifted {
            bounds: bounds.clone(),
            rows,
            shift,
            fingerprinted,
        })
        .unwrap()
    };
    // Without a fingerprint: the counts are checked, nothing else (as the
    // docs of `Problem::fingerprint` say).
    let part = differing(resumed_on(&make(1, 0.0, false), &make(2, 0.0, false)));
    assert!(part.contains("constraint counts"), "{part}");
    assert!(resumed_on(&make(1, 0.0, false), &make(1, 0.5, false)).is_ok());
    // With one: each part.
    assert_eq!(
        differing(resumed_on(&make(1, 0.0, true), &make(1, 0.5, true))),
        "shift"
    );
    assert!(differing(resumed_on(&make(1, 0.0, true), &make(1, 0.0, false))).contains("none"));
    // The measure that turns constraints into a violation is the problem's.
    let scaled = VectorConstrained::with_measure(
        Shifted {
            bounds: bounds.clone(),
            rows: 1,
            shift: 0.0,
            fingerprinted: true,
        },
        ViolationMeasure::new(ConstraintCounts::new(1, 0))
            .unwrap()
            .with_inequality_scales(vec![10.0])
            .unwrap(),
    )
    .unwrap();
    assert_eq!(
        differing(resumed_on(&make(1, 0.0, true), &scaled)),
        "violation scales"
    );
}

/// The paper example's case: a checkpoint of the reference scenario, mid-run
/// and finished, resumed after vehicle 1 was moved.
#[test]
fn a_formation_checkpoint_is_refused_on_a_moved_vehicle_mid_run_and_finished() {
    let mut preset = Preset::tuned();
    preset.iterations = 4;
    preset.population = 8;
    let reference = preset.problem(Scenario::duan2013()).unwrap();
    let text = Scenario::duan2013().to_toml_string().unwrap();
    let at = text.find("position_km = [").unwrap() + "position_km = [".len();
    let moved_text = format!(
        "{}-13.5{}",
        &text[..at],
        &text[at + text[at..].find(',').unwrap()..]
    );
    assert_ne!(moved_text, text);
    let moved = preset
        .problem(Scenario::from_toml_str(&moved_text).unwrap())
        .unwrap();
    assert_eq!(reference.bounds(), moved.bounds());

    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("pso.ckpt");
    let every = Checkpointing::every(2, &path).unwrap();
    let solve = |problem, stop: bool| {
        let mut observer = |p: &hpsoga::Progress| {
            if stop && p.iteration == 2 {
                hpsoga::Control::Stop
            } else {
                hpsoga::Control::Continue
            }
        };
        preset.solve_checkpointed(
            Algorithm::Pso,
            problem,
            9,
            &mut observer,
            Some(&every),
            Some(&path),
        )
    };
    // Mid-run: stopped after the second iteration's checkpoint.
    solve(&reference, true).unwrap();
    match solve(&moved, false) {
        Err(Error::OtherProblem { part }) => assert_eq!(part, "start of vehicle 1"),
        other => panic!("{other:?}"),
    }
    // Finished: the run ends, and its checkpoint is still of its problem.
    solve(&reference, false).unwrap();
    assert!(matches!(
        solve(&moved, false),
        Err(Error::OtherProblem { .. })
    ));
    assert!(solve(&reference, false).is_ok());
}

#[test]
fn every_part_of_the_formation_problem_is_in_its_fingerprint() {
    let preset = Preset::tuned();
    let base = preset.problem(Scenario::duan2013()).unwrap();
    let f = base.fingerprint().unwrap();
    let names: Vec<&str> = f.names().collect();
    for part in [
        "start of vehicle 5",
        "model of vehicle 1 constants",
        "slots",
        "safety and communication distances",
        "objective",
        "penalties",
        "terminal tolerance",
    ] {
        assert!(names.contains(&part), "{part} not in {names:?}");
    }
    // Another objective or tolerance is another problem.
    let other = (preset.problem(Scenario::duan2013()).unwrap())
        .with_terminal_tolerance(1.0)
        .unwrap();
    assert_eq!(
        f.first_difference(&other.fingerprint().unwrap()).as_deref(),
        Some("terminal tolerance")
    );
}

#[test]
fn an_archipelago_checkpoint_is_refused_on_another_problem() {
    use hpsoga::islands::{Archipelago, InProcess, Migration, MigrationTopology};
    let islands = Archipelago::new(
        vec![Pso::new().population(6); 2],
        MigrationTopology::Ring,
        Migration::new(2, 1).unwrap(),
        options(),
    )
    .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let every = Checkpointing::every(1, dir.path().join("islands.ckpt")).unwrap();
    let rastrigin = Rastrigin::new(3).unwrap();
    let first = islands.minimize_checkpointed(&rastrigin, &mut NoObserver, &InProcess, &every);
    let again = islands.minimize_checkpointed(&rastrigin, &mut NoObserver, &InProcess, &every);
    assert!(first.unwrap().same_outcome(&again.unwrap()));
    let sphere = Sphere::new(3).unwrap();
    let other = islands.minimize_checkpointed(&sphere, &mut NoObserver, &InProcess, &every);
    assert!(
        matches!(other, Err(Error::OtherProblem { ref part }) if part == "kind"),
        "{other:?}"
    );
}
