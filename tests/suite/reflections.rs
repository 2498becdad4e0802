//! Reflections and the descent over mirrored basins: images kept inside
//! the box and undone by a second reflection, two taken at once as one
//! after the other, settings refused by name, a descent that crosses
//! basins a local solver alone cannot (by pairs where single reflections
//! lead only to worse basins), within its budget and with the same bits
//! on any number of threads.

use hpsoga::formation::{FormationProblem, PointMassAircraft, Scenario, Vehicle};
use hpsoga::study::Preset;
use hpsoga::{
    Bounds, Control, Error, Evaluation, EvaluationResult, LocalSearch, NoObserver, Parallelism,
    Problem, Pso, Reflection, ReflectionDescent, Run, RunOptions, Stage, StageInput, StageSink,
    Termination,
};
use nalgebra::{SVector, Vector3};
use proptest::prelude::*;

use crate::common::Drifter;

proptest! {
    /// Two reflections of other coordinates taken at once
    /// ([`Reflection::with`]) move a point as one after the other does, to
    /// the bit; of the same coordinate they do not combine.
    #[test]
    fn two_reflections_at_once_are_one_after_the_other(
        x in proptest::collection::vec(-3.0f64..3.0, 4),
        (ca, cb) in (-2.0f64..2.0, -2.0f64..2.0),
        (ja, jb) in (0usize..4, 0usize..4),
    ) {
        let b = Bounds::uniform(4, -3.0, 3.0).unwrap();
        let (ra, rb) = (
            Reflection::new(vec![(ja, ca)]).unwrap(),
            Reflection::new(vec![(jb, cb)]).unwrap(),
        );
        match ra.with(&rb) {
            None => prop_assert_eq!(ja, jb),
            Some(both) => {
                prop_assert_ne!(ja, jb);
                let once: Vec<u64> = both.apply(&x, &b).iter().map(|v| v.to_bits()).collect();
                let twice: Vec<u64> =
                    rb.apply(&ra.apply(&x, &b), &b).iter().map(|v| v.to_bits()).collect();
                prop_assert_eq!(once, twice);
            }
        }
    }

    /// An image lies inside the box; a coordinate not reflected does not
    /// move; and where the image needed no wall, a second reflection
    /// gives the point back.
    #[test]
    fn images_stay_in_the_box_and_reflect_back(
        x in proptest::collection::vec(-3.0f64..3.0, 4),
        centre in -2.0f64..2.0,
        which in 0usize..4,
    ) {
        let b = Bounds::uniform(4, -3.0, 3.0).unwrap();
        let r = Reflection::new(vec![(which, centre)]).unwrap();
        let y = r.apply(&x, &b);
        for (j, (&v, &u)) in y.iter().zip(&x).enumerate() {
            prop_assert!((-3.0..=3.0).contains(&v));
            if j != which {
                prop_assert_eq!(v.to_bits(), u.to_bits());
            }
        }
        let image = 2.0 * centre - x[which];
        if (-3.0..=3.0).contains(&image) {
            let back = r.apply(&y, &b);
            prop_assert!((back[which] - x[which]).abs() <= 1e-12);
        } else {
            prop_assert_eq!(y[which], image.clamp(-3.0, 3.0));
        }
    }
}

#[test]
fn bad_reflections_are_refused_by_name() {
    let name = |e: Error| e.to_string();
    assert!(name(Reflection::new(vec![]).unwrap_err()).contains("reflection"));
    assert!(name(Reflection::new(vec![(1, 0.0), (1, 2.0)]).unwrap_err()).contains("coordinate"));
    assert!(name(Reflection::new(vec![(0, f64::NAN)]).unwrap_err()).contains("centre"));
    let problem = Wells(Bounds::uniform(3, -2.0, 2.0).unwrap());
    let far = ReflectionDescent::new(
        LocalSearch::new(),
        vec![Reflection::new(vec![(7, 0.0)]).unwrap()],
    );
    let options = RunOptions::new(Termination::new().max_evaluations(2_000), 1).stage(far);
    let e = Run::new(Pso::new().population(10), problem.bounds(), options)
        .and_then(|mut run| run.minimize(&problem, &mut NoObserver))
        .unwrap_err();
    assert!(e.to_string().contains("reflection coordinate"), "{e}");
    for gain in [-0.1, 1.0, f64::NAN] {
        let e = ReflectionDescent::new(LocalSearch::new(), vec![])
            .min_gain(gain)
            .validate()
            .unwrap_err();
        assert!(e.to_string().contains("min_gain"), "{e}");
    }
    let survey = ReflectionDescent::new(LocalSearch::new(), vec![])
        .survey(LocalSearch::new().budget_share(0.0));
    assert!(
        survey
            .validate()
            .unwrap_err()
            .to_string()
            .contains("budget")
    );
    let shares = ReflectionDescent::new(LocalSearch::new(), vec![]).hop_share(0.0);
    assert!(
        shares
            .validate()
            .unwrap_err()
            .to_string()
            .contains("hop_share")
    );
}

/// Mirrored double wells in each coordinate: minima at -1 (each 0.6 above)
/// and +1 (0), the left one a trap for a local solver started there.
struct Wells(Bounds);

impl Problem for Wells {
    fn bounds(&self) -> &Bounds {
        &self.0
    }
    fn evaluate(&self, x: &[f64]) -> EvaluationResult {
        let f = x
            .iter()
            .map(|&v| (v * v - 1.0).powi(2) + 0.3 * (1.0 - v))
            .sum();
        Ok(Evaluation::feasible(f))
    }
}

/// Counts every evaluation the stage spends.
#[derive(Default)]
struct Count(u64);

impl StageSink for Count {
    fn record(&mut self, _: &[f64], _: &EvaluationResult) {
        self.0 += 1;
    }
    fn count(&mut self, _: &EvaluationResult) {
        self.0 += 1;
    }
    fn step(&mut self) -> Control {
        Control::Continue
    }
}

/// Three mirrored double wells, a start in each left well, and the
/// reflection of each coordinate about 0.
fn three_wells() -> (Wells, [f64; 3], Vec<Reflection>) {
    let mirrors = (0..3)
        .map(|j| Reflection::new(vec![(j, 0.0)]).unwrap())
        .collect();
    let problem = Wells(Bounds::uniform(3, -2.0, 2.0).unwrap());
    (problem, [-1.2, -0.9, -1.1], mirrors)
}

/// The lowest objective any start reached.
fn lowest(ends: &[hpsoga::LocalStart]) -> f64 {
    ends.iter()
        .map(|s| s.to.objective)
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn the_descent_crosses_basins_a_local_solver_stays_in() {
    let (problem, x0, mirrors) = three_wells();
    let e0 = problem.evaluate(&x0).unwrap();
    let input = StageInput::new(&problem, &x0, e0, 20_000);
    let alone = LocalSearch::new()
        .run(input, &mut Count::default())
        .unwrap();
    // Alone: every coordinate stays in its left well, 0.6 each above 0.
    assert!(
        (lowest(&alone) - 3.0 * 0.6).abs() < 0.05,
        "{}",
        lowest(&alone)
    );
    let mut spent = Count::default();
    let ends = ReflectionDescent::new(LocalSearch::new(), mirrors)
        .run(input, &mut spent)
        .unwrap();
    // Three hops, one per coordinate, reach the global minimum at 0.
    assert!(lowest(&ends) < 1e-6, "{}", lowest(&ends));
    assert!(spent.0 <= 20_000, "{}", spent.0);
    let total: u64 = ends.iter().map(|s| s.evaluations).sum();
    assert!(total + 3 * 2 <= 20_000 + 6);
}

#[test]
fn a_survey_tells_basins_apart_and_the_inner_stage_refines_the_best_end() {
    let (problem, x0, mirrors) = three_wells();
    let e0 = problem.evaluate(&x0).unwrap();
    let input = StageInput::new(&problem, &x0, e0, 20_000);
    let coarse = LocalSearch::new().tolerance(1e-2).stall(2);
    let mut spent = Count::default();
    let ends = ReflectionDescent::new(LocalSearch::new(), mirrors)
        .survey(coarse)
        .run(input, &mut spent)
        .unwrap();
    assert!(spent.0 <= 20_000, "{}", spent.0);
    // The last start is the inner stage's, from the best survey end.
    let (last, surveyed) = ends.split_last().unwrap();
    let best = surveyed
        .iter()
        .min_by(|a, b| a.to.objective.total_cmp(&b.to.objective))
        .unwrap();
    assert_eq!(last.from.objective.to_bits(), best.to.objective.to_bits());
    assert!(last.to.objective <= best.to.objective);
    assert!(last.to.objective < 1e-6, "{}", last.to.objective);
}

#[test]
fn a_sweep_that_gains_less_than_asked_ends_the_descent() {
    let (problem, x0, mirrors) = three_wells();
    let e0 = problem.evaluate(&x0).unwrap();
    let input = StageInput::new(&problem, &x0, e0, 20_000);
    let descend = |gain: f64| {
        ReflectionDescent::new(LocalSearch::new(), mirrors.clone())
            .min_gain(gain)
            .run(input, &mut Count::default())
            .unwrap()
    };
    // One flip takes 1.8 to 1.2, a third: asked for half, the descent
    // keeps that end and sweeps no more (a second sweep would reach 0.6).
    let half = descend(0.5);
    assert!(
        (lowest(&half) - 2.0 * 0.6).abs() < 0.05,
        "{}",
        lowest(&half)
    );
    // Asked for a tenth, it goes on to the minimum.
    let tenth = descend(0.1);
    assert!(lowest(&tenth) < 1e-6, "{}", lowest(&tenth));
}

/// Two coupled wells: the minimum 0 at (1, 1), a local minimum near
/// 0.4 at (-1, -1), and each single flip from there worse (near 0.6 at
/// (1, -1) and (-1, 1)), so only both flips at once improve.
struct CoupledWells(Bounds);

impl Problem for CoupledWells {
    fn bounds(&self) -> &Bounds {
        &self.0
    }
    fn evaluate(&self, x: &[f64]) -> EvaluationResult {
        let well = |v: f64| (v * v - 1.0).powi(2);
        let (a, b) = (x[0], x[1]);
        Ok(Evaluation::feasible(
            well(a) + well(b) + 0.1 * (2.0 - a - b) + 0.2 * (1.0 - a * b),
        ))
    }
}

#[test]
fn pairs_of_reflections_cross_to_a_basin_each_single_one_misses() {
    let problem = CoupledWells(Bounds::uniform(2, -2.0, 2.0).unwrap());
    let x0 = [-1.2, -0.9];
    let e0 = problem.evaluate(&x0).unwrap();
    let input = StageInput::new(&problem, &x0, e0, 20_000);
    let flips: Vec<_> = (0..2)
        .map(|j| Reflection::new(vec![(j, 0.0)]).unwrap())
        .collect();
    let best = |pairs: bool| {
        let mut spent = Count::default();
        let ends = ReflectionDescent::new(LocalSearch::new(), flips.clone())
            .pairs(pairs)
            .run(input, &mut spent)
            .unwrap();
        assert!(spent.0 <= 20_000, "{}", spent.0);
        lowest(&ends)
    };
    let (singles, pairs) = (best(false), best(true));
    // Single flips lead only to worse wells: the descent stays at (-1, -1).
    assert!(singles > 0.3 && singles < 0.5, "{singles}");
    assert!(pairs < 1e-6, "{pairs}");
}

#[test]
fn a_run_with_the_descent_gives_the_same_bits_on_any_thread_count() {
    let problem = Wells(Bounds::uniform(6, -2.0, 2.0).unwrap());
    let mirrors: Vec<_> = (0..6)
        .map(|j| Reflection::new(vec![(j, 0.0)]).unwrap())
        .collect();
    let plain = ReflectionDescent::new(LocalSearch::new().budget_share(0.6), mirrors);
    let coarse = LocalSearch::new()
        .budget_share(0.6)
        .tolerance(1e-3)
        .stall(5);
    let surveyed = plain.clone().survey(coarse).min_gain(1e-3);
    for stage in [plain, surveyed] {
        let run = |p: Parallelism| {
            let options = RunOptions::new(Termination::new().max_evaluations(6_000), 5)
                .stage(stage.clone())
                .parallelism(p);
            Run::new(Pso::new().population(12), problem.bounds(), options)
                .unwrap()
                .minimize(&problem, &mut NoObserver)
                .unwrap()
        };
        let (one, many) = (run(Parallelism::Serial), run(Parallelism::Parallel));
        assert_eq!(one.best.objective.to_bits(), many.best.objective.to_bits());
        assert_eq!(one.evaluations, many.evaluations);
        assert!(
            one.best_point
                .iter()
                .zip(&many.best_point)
                .all(|(a, b)| a.to_bits() == b.to_bits())
        );
        assert!(one.evaluations <= 6_000);
        assert!(one.best.objective < 1e-6, "{}", one.best.objective);
    }
}

#[test]
fn the_aircraft_turn_by_their_bank_and_other_vehicles_have_no_reflections() {
    let problem = FormationProblem::new(Scenario::duan2013()).unwrap();
    let reflections = problem.turn_reflections();
    assert_eq!(PointMassAircraft::MIRRORED_CONTROLS, &[(2, 0.0)]);
    assert_eq!(reflections.len(), 5);
    let layout = problem.layout();
    for (v, r) in reflections.iter().enumerate() {
        let expected: Vec<_> = (0..10).map(|j| (layout.index(v, j, 2), 0.0)).collect();
        assert_eq!(r.coordinates(), &expected[..]);
    }
    // A mirrored aircraft banks the other way by the same angle.
    let b = problem.bounds();
    let x: Vec<f64> = (0..b.dimension())
        .map(|j| 0.5 * (b.lower()[j] + b.upper()[j]) + 0.1 * (b.upper()[j] - b.lower()[j]))
        .collect();
    let y = reflections[3].apply(&x, b);
    assert_eq!(y[layout.index(3, 4, 2)], -x[layout.index(3, 4, 2)]);
    assert_eq!(y[layout.index(2, 4, 2)], x[layout.index(2, 4, 2)]);

    let drifters = Scenario::builder()
        .vehicle(Drifter, SVector::from([0.0, 0.0, 0.0]), Vector3::zeros())
        .vehicle(
            Drifter,
            SVector::from([30.0, 0.0, 0.0]),
            Vector3::new(0.0, 20.0, 0.0),
        )
        .safety_distance(5.0)
        .communication_distance(200.0)
        .build()
        .unwrap();
    assert!(
        FormationProblem::new(drifters)
            .unwrap()
            .turn_reflections()
            .is_empty()
    );
}

#[test]
fn the_preset_carries_its_stage_across_the_reflections_when_asked() {
    let mut preset = Preset::memetic();
    let problem = preset.problem(Scenario::duan2013()).unwrap();
    let stage_name = |p: &Preset| {
        p.options_for(&problem, 1)
            .unwrap()
            .get_stage()
            .map(|s| s.name().to_string())
    };
    assert_eq!(stage_name(&preset).as_deref(), Some("SLSQP"));
    preset.turn_reflections = true;
    assert_eq!(stage_name(&preset).as_deref(), Some("reflection descent"));
    preset.local = None;
    assert_eq!(stage_name(&preset), None);
}
