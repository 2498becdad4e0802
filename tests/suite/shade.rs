//! L-SHADE and jSO: their settings refused by name, the population
//! reduction that defines them, and what their papers report on unimodal
//! and multimodal rotated functions.

use hpsoga::testfns::{Benchmark, Rastrigin, Rosenbrock, ShiftedRotated, Sphere};
use hpsoga::{Error, Lshade, NoObserver, Optimizer, Problem, Run, RunOptions, Termination};

fn refused(engine: Lshade, termination: Termination) -> String {
    let sphere = Sphere::new(3).unwrap();
    match engine.minimize(&sphere, &termination, 1) {
        Err(Error::InvalidSetting { name, .. }) => name.to_string(),
        other => panic!("expected a refused setting, got {other:?}"),
    }
}

#[test]
fn bad_settings_are_refused_by_name() {
    let budget = Termination::new().max_evaluations(1_000);
    let base = Lshade::new(3);
    let cases = [
        (
            Lshade {
                min_population: 3,
                ..base.clone()
            },
            "min_population",
        ),
        (base.clone().population(3), "population"),
        (
            Lshade {
                memory_size: 0,
                ..base.clone()
            },
            "memory_size",
        ),
        (
            Lshade {
                memory_size: 1,
                ..Lshade::jso(3)
            },
            "memory_size",
        ),
        (
            Lshade {
                archive_rate: f64::NAN,
                ..base.clone()
            },
            "archive_rate",
        ),
        (
            Lshade {
                p_best: (0.2, 0.0),
                ..base.clone()
            },
            "p_best",
        ),
        (
            Lshade {
                initial_memory: (0.0, 0.5),
                ..base.clone()
            },
            "initial_memory",
        ),
        (
            Lshade {
                initial_memory: (0.5, 1.5),
                ..base.clone()
            },
            "initial_memory",
        ),
    ];
    for (engine, name) in cases {
        assert_eq!(refused(engine, budget), name);
    }
    // The reduction schedules over the run: a run without a limit has
    // nothing to schedule over.
    let open_ended = Termination::new().target(1e-3);
    assert_eq!(refused(base, open_ended), "termination");
}

/// The population never grows, shrinks from its first size to
/// `min_population` in step with the budget (L-SHADE's eq. for N_{G+1},
/// rounded), and every member stays in the box.
#[test]
fn the_population_shrinks_linearly_to_its_minimum() {
    let f = ShiftedRotated::new(Rastrigin::new(4).unwrap(), 2).unwrap();
    let budget = 6_000u64;
    let engine = Lshade::new(4).population(60);
    let options = RunOptions::new(Termination::new().max_evaluations(budget), 5);
    let mut run = Run::new(engine, f.bounds(), options).unwrap();
    let mut sizes = Vec::new();
    while !run.is_finished() {
        let results: Vec<_> = run.ask().chunks(4).map(|x| f.evaluate(x)).collect();
        run.tell(&results).unwrap();
        let population = run.population();
        for x in population.points().chunks(4) {
            assert!(f.bounds().contains(x), "{x:?}");
        }
        // Each generation ends with the reduction; the initial population
        // is not one.
        let spent = run.evaluations() as f64 / budget as f64;
        let planned = (60.0 + (4.0 - 60.0) * spent).round() as usize;
        if !sizes.is_empty() {
            assert_eq!(population.len(), planned.clamp(4, 60), "after {spent}");
        }
        sizes.push(population.len());
    }
    assert!(sizes.windows(2).all(|w| w[1] <= w[0]), "{sizes:?}");
    assert_eq!(sizes.last(), Some(&4));
}

/// Both papers report errors of 0 (below 1e-8) on the rotated unimodal
/// functions at 10 dimensions within 10,000 D evaluations, and L-SHADE's
/// median on the shifted rotated Rastrigin of CEC 2014 at 10-D is near
/// 2 (a couple of local minima away); jDE, the crate's other DE, is taken
/// as the baseline it must beat there.
#[test]
fn rotated_functions_are_solved_as_the_papers_report() {
    let d = 10;
    let budget = Termination::new().max_evaluations(100_000);
    for seed in 0..3 {
        let sphere = ShiftedRotated::new(Sphere::new(d).unwrap(), seed).unwrap();
        let rosenbrock = ShiftedRotated::new(Rosenbrock::new(d).unwrap(), seed).unwrap();
        for engine in [Lshade::new(d), Lshade::jso(d)] {
            for f in [&sphere as &dyn Benchmark, &rosenbrock] {
                let r = engine.minimize(f, &budget, seed).unwrap();
                let error = r.best.objective - f.minimum();
                assert!(error < 1e-8, "{} on {}: {error}", engine.name(), f.name());
            }
        }
    }
    let rastrigin = |seed| ShiftedRotated::new(Rastrigin::new(d).unwrap(), seed).unwrap();
    let median = |engine: &dyn Optimizer| {
        let mut errors: Vec<f64> = (0..5)
            .map(|seed| {
                let r = engine
                    .minimize_with(
                        &rastrigin(seed),
                        &RunOptions::new(budget, seed),
                        &mut NoObserver,
                    )
                    .unwrap();
                r.best.objective
            })
            .collect();
        errors.sort_by(f64::total_cmp);
        errors[2]
    };
    let jde = median(&hpsoga::De::new());
    for engine in [Lshade::new(d), Lshade::jso(d)] {
        let m = median(&engine);
        assert!(
            m < 4.0 && m < jde,
            "{}: {m} against jDE's {jde}",
            engine.name()
        );
    }
}
