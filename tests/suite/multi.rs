//! Multi-objective search: dominance, sorting, crowding and indicators
//! against brute-force definitions, the archive's invariants, NSGA-II's
//! contracts (bounds, determinism, resume, bad input) and its fronts on
//! problems whose Pareto fronts are known.

use hpsoga::multi::{
    FrontOptions, FrontRun, Hypervolume, MultiProblem, MultiResult, Nsga2, OneObjective, Scored,
    Truncation, constrained_dominates, crowding_distances, igd, igd_plus, nondominated_ranks,
};
use hpsoga::testfns::{Dtlz, Sphere, Zdt};
use hpsoga::{Bounds, Control, Error, EvaluationFailure, NoObserver, Parallelism, Termination};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

/// Ranks by the definition: peel off, again and again, the rows no
/// remaining row dominates.
fn peeled_ranks(f: &[f64], m: usize, v: &[f64]) -> Vec<usize> {
    let n = v.len();
    let mut ranks = vec![usize::MAX; n];
    let mut rank = 0;
    while ranks.contains(&usize::MAX) {
        let left: Vec<usize> = (0..n).filter(|&i| ranks[i] == usize::MAX).collect();
        let front: Vec<usize> = left
            .iter()
            .copied()
            .filter(|&i| {
                !left.iter().any(|&j| {
                    constrained_dominates(
                        (&f[j * m..(j + 1) * m], v[j]),
                        (&f[i * m..(i + 1) * m], v[i]),
                    )
                })
            })
            .collect();
        for i in front {
            ranks[i] = rank;
        }
        rank += 1;
    }
    ranks
}

/// The hypervolume by inclusion and exclusion over every subset of the
/// points: the union of their boxes, exactly, for a few points.
fn inclusion_exclusion(points: &[Vec<f64>], reference: &[f64]) -> f64 {
    let n = points.len();
    let mut total = 0.0;
    for mask in 1u32..(1 << n) {
        let members: Vec<&Vec<f64>> = (0..n)
            .filter(|i| mask >> i & 1 == 1)
            .map(|i| &points[i])
            .collect();
        let volume: f64 = (0..reference.len())
            .map(|k| reference[k] - members.iter().map(|p| p[k]).fold(f64::MIN, f64::max))
            .product();
        total += if members.len() % 2 == 1 {
            volume
        } else {
            -volume
        };
    }
    total
}

/// Rows on a coarse grid (ties in every objective are common), a few of
/// them infeasible.
fn rows(m: usize) -> impl Strategy<Value = (Vec<f64>, Vec<f64>)> {
    (1usize..40).prop_flat_map(move |n| {
        (
            prop::collection::vec((0u8..6).prop_map(f64::from), n * m),
            prop::collection::vec(
                prop_oneof![4 => Just(0.0), 1 => (1u8..3).prop_map(f64::from)],
                n,
            ),
        )
    })
}

proptest! {
    #[test]
    fn sorting_gives_the_ranks_of_the_definition(
        (m, (f, v)) in (2usize..5).prop_flat_map(|m| rows(m).prop_map(move |r| (m, r)))
    ) {
        let mut ranks = vec![0; v.len()];
        let fronts = nondominated_ranks(&f, m, &v, &mut ranks);
        let expected = peeled_ranks(&f, m, &v);
        prop_assert_eq!(&ranks, &expected);
        prop_assert_eq!(fronts, expected.iter().max().unwrap() + 1);
    }

    #[test]
    fn crowding_marks_the_extremes_and_is_never_negative((f, _) in rows(2)) {
        let n = f.len() / 2;
        let members: Vec<usize> = (0..n).collect();
        let mut d = vec![0.0; n];
        crowding_distances(&f, 2, &members, &mut d);
        prop_assert!(d.iter().all(|x| *x >= 0.0));
        for k in 0..2 {
            let low = (0..n).map(|i| f[2 * i + k]).fold(f64::INFINITY, f64::min);
            // Some row at the least value of each objective is a boundary.
            prop_assert!((0..n).any(|i| f[2 * i + k] == low && d[i] == f64::INFINITY));
        }
    }

    #[test]
    fn hypervolume_is_the_union_of_the_boxes(
        m in 2usize..4,
        raw in prop::collection::vec(prop::collection::vec(0.0f64..1.0, 3), 1..7),
    ) {
        let points: Vec<Vec<f64>> = raw.iter().map(|p| p[..m].to_vec()).collect();
        let reference = vec![1.0; m];
        let flat: Vec<f64> = points.iter().flatten().copied().collect();
        let hv = Hypervolume::new(reference.clone()).unwrap().compute(&flat).unwrap();
        let exact = inclusion_exclusion(&points, &reference);
        prop_assert!((hv - exact).abs() <= 1e-12, "{} against {}", hv, exact);
    }

    #[test]
    fn igd_plus_is_at_most_igd(
        front in prop::collection::vec(0.0f64..2.0, 2..20),
        reference in prop::collection::vec(0.0f64..2.0, 2..20),
    ) {
        let (front, reference) = (&front[..front.len() / 2 * 2], &reference[..reference.len() / 2 * 2]);
        let plus = igd_plus(front, reference, 2).unwrap();
        let plain = igd(front, reference, 2).unwrap();
        prop_assert!(plus >= 0.0 && plus <= plain + 1e-15);
    }

    /// The archive holds no row another dominates, and every row offered
    /// is dominated by, or equal to, one it holds.
    #[test]
    fn the_archive_keeps_exactly_the_nondominated_rows((f, v) in rows(2)) {
        let bounds = Bounds::uniform(1, 0.0, 100.0).unwrap();
        let options = FrontOptions::new(Termination::new().max_iterations(1), 1);
        let n = v.len();
        let mut run = FrontRun::new(Nsga2::new().population(n.max(4)), &bounds, 2, options).unwrap();
        let asked = run.ask().len();
        let mut f = f.clone();
        let mut v = v.clone();
        f.resize(2 * asked, 9.0);
        v.resize(asked, 0.0);
        run.tell(&f, &v).unwrap();
        let archive = run.archive();
        for i in 0..archive.len() {
            for j in 0..archive.len() {
                prop_assert!(!constrained_dominates(
                    (archive.objectives_of(j), archive.violations()[j]),
                    (archive.objectives_of(i), archive.violations()[i])
                ));
            }
        }
        for r in 0..asked {
            let row = (&f[2 * r..2 * r + 2], v[r]);
            let covered = (0..archive.len()).any(|i| {
                let a = (archive.objectives_of(i), archive.violations()[i]);
                constrained_dominates(a, row) || (a.0 == row.0 && a.1 == row.1)
            });
            prop_assert!(covered);
        }
    }

    /// Every candidate NSGA-II and NSGA-III ask for lies inside the
    /// bounds, whatever they are.
    #[test]
    fn front_engines_keep_every_candidate_inside_the_bounds(
        corners in prop::collection::vec((-1e6f64..1e6, 1e-9f64..1e6), 1..5),
        seed in any::<u64>(),
    ) {
        let lower: Vec<f64> = corners.iter().map(|c| c.0).collect();
        let upper: Vec<f64> = corners.iter().map(|c| c.0 + c.1).collect();
        let bounds = Bounds::new(lower, upper).unwrap();
        inside(FrontRun::new(Nsga2::new().population(10), &bounds, 2, options(seed)).unwrap(), &bounds)?;
        let nsga3 = hpsoga::multi::Nsga3::new(2, 9).unwrap();
        inside(FrontRun::new(nsga3, &bounds, 2, options(seed)).unwrap(), &bounds)?;
    }
}

fn options(seed: u64) -> FrontOptions {
    FrontOptions::new(Termination::new().max_iterations(5), seed)
}

/// Runs `run` by hand on (x0, -x0^2), checking each candidate.
fn inside<E: hpsoga::multi::FrontEngine>(
    mut run: FrontRun<E>,
    bounds: &Bounds,
) -> Result<(), proptest::test_runner::TestCaseError> {
    while !run.is_finished() {
        let x = run.ask().to_vec();
        prop_assert!(x.chunks(bounds.dimension()).all(|r| bounds.contains(r)));
        let f: Vec<f64> = x
            .chunks(bounds.dimension())
            .flat_map(|r| [r[0], -r[0] * r[0]])
            .collect();
        run.tell(&f, &vec![0.0; f.len() / 2]).unwrap();
    }
    Ok(())
}

#[test]
fn hypervolume_of_a_sampled_front_approaches_the_integral_from_below() {
    // ZDT1's front, f2 = 1 - sqrt(f1): 1.1^2 - 1/3 from (1.1, 1.1).
    let exact = 1.21 - 1.0 / 3.0;
    let hv = Hypervolume::new(vec![1.1, 1.1]).unwrap();
    let sampled = hv
        .compute(&Zdt::new(1).unwrap().pareto_front(2000))
        .unwrap();
    assert!(sampled < exact && exact - sampled < 1e-3, "{sampled}");
    // DTLZ2's front, the unit sphere's octant: 1.1^3 - pi/6.
    let exact = 1.331 - std::f64::consts::PI / 6.0;
    let hv = Hypervolume::new(vec![1.1; 3]).unwrap();
    let sampled = hv
        .compute(&Dtlz::new(2, 3).unwrap().pareto_front(40))
        .unwrap();
    assert!(sampled < exact && exact - sampled < 0.02, "{sampled}");
}

#[test]
fn indicators_refuse_bad_input_by_name() {
    assert!(Hypervolume::new(vec![1.0]).is_err());
    assert!(Hypervolume::new(vec![1.0, f64::NAN]).is_err());
    let hv = Hypervolume::new(vec![1.0, 1.0]).unwrap();
    let e = hv.compute(&[0.5, 2.0]).unwrap_err().to_string();
    assert!(e.contains("row 0"), "{e}");
    assert!(matches!(
        hv.compute(&[0.5, 0.5, 0.1]),
        Err(Error::LengthMismatch { .. })
    ));
    assert!(matches!(
        hv.compute(&[0.5, f64::NAN]),
        Err(Error::NonFiniteInput { .. })
    ));
    assert!(igd(&[], &[0.0, 1.0], 2).is_err());
    assert!(igd(&[0.0, 1.0], &[0.0, 1.0], 0).is_err());
    assert_eq!(
        igd(&[0.0, 1.0, 1.0, 0.0], &[0.0, 1.0, 1.0, 0.0], 2).unwrap(),
        0.0
    );
}

#[test]
fn the_test_problems_have_their_fronts_on_their_pareto_sets() {
    for zdt in Zdt::all() {
        let mut x = zdt.bounds().lower().to_vec();
        x.iter_mut().skip(1).for_each(|v| *v = 0.0);
        for f1 in [0.0, 0.1, 0.5, 0.9, 1.0] {
            x[0] = f1;
            let mut f = [0.0; 2];
            zdt.evaluate(&x, &mut f).unwrap();
            let expected = match zdt.number() {
                2 => 1.0 - f[0] * f[0],
                3 => 1.0 - f[0].sqrt() - f[0] * (10.0 * std::f64::consts::PI * f[0]).sin(),
                6 => 1.0 - f[0] * f[0],
                _ => 1.0 - f[0].sqrt(),
            };
            assert!((f[1] - expected).abs() < 1e-12, "{} at {f1}", zdt.name());
        }
    }
    for (number, law) in [(1u8, 1usize), (2, 2)] {
        let dtlz = Dtlz::new(number, 3).unwrap();
        for (a, b) in [(0.0, 0.0), (0.3, 0.7), (1.0, 0.2)] {
            let mut x = vec![0.5; dtlz.dimension()];
            x[0] = a;
            x[1] = b;
            let mut f = [0.0; 3];
            dtlz.evaluate(&x, &mut f).unwrap();
            let sum: f64 = f.iter().map(|v| v.powi(law as i32)).sum();
            let expected = if number == 1 { 0.5 } else { 1.0 };
            assert!((sum - expected).abs() < 1e-12, "{} {sum}", dtlz.name());
        }
        let front = dtlz.pareto_front(6);
        assert_eq!(front.len() / 3, 28);
    }
}

fn zdt_run(problem: &Zdt, parallelism: Parallelism, seed: u64) -> hpsoga::multi::FrontReport {
    let options =
        FrontOptions::new(Termination::new().max_evaluations(3_050), seed).parallelism(parallelism);
    let mut run = FrontRun::new(Nsga2::new().population(50), problem.bounds(), 2, options).unwrap();
    run.run(problem, &mut NoObserver).unwrap()
}

#[test]
fn a_seed_gives_the_same_front_on_any_number_of_threads_and_by_hand() {
    let zdt3 = Zdt::new(3).unwrap();
    let serial = zdt_run(&zdt3, Parallelism::Serial, 5);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let threaded = pool.install(|| zdt_run(&zdt3, Parallelism::Parallel, 5));
    assert_eq!(serial.archive, threaded.archive);
    assert_eq!(serial.population, threaded.population);
    assert_eq!(serial.history, threaded.history);
    // The budget's last batch is cut to what is left.
    assert_eq!(serial.evaluations, 3_050);

    let options = FrontOptions::new(Termination::new().max_evaluations(3_050), 5);
    let mut run = FrontRun::new(Nsga2::new().population(50), zdt3.bounds(), 2, options).unwrap();
    while !run.is_finished() {
        let (f, v) = zdt3.evaluate_rows(run.ask());
        run.tell(&f, &v).unwrap();
    }
    assert_eq!(run.report().archive, serial.archive);
    assert_ne!(
        zdt_run(&zdt3, Parallelism::Serial, 6).archive,
        serial.archive
    );
}

#[test]
fn a_resumed_run_ends_where_an_uninterrupted_one_does() {
    let dtlz2 = Dtlz::new(2, 3).unwrap();
    let options = FrontOptions::new(Termination::new().max_iterations(40), 9);
    let engine = Nsga2::new().population(24);
    let new = || FrontRun::new(engine.clone(), dtlz2.bounds(), 3, options.clone()).unwrap();
    let whole = new().run(&dtlz2, &mut NoObserver).unwrap();

    let dir = std::env::temp_dir().join(format!("hpsoga-front-{}", std::process::id()));
    let path = dir.join("nsga2.ckpt");
    let mut first = new();
    let mut calls = 0;
    let mut stop_at_13 = |_: &hpsoga::multi::FrontProgress| {
        calls += 1;
        if calls == 13 {
            Control::Stop
        } else {
            Control::Continue
        }
    };
    // An observer's stop is not resumable, so stop by hand instead.
    for _ in 0..13 {
        let (f, v) = dtlz2.evaluate_rows(first.ask());
        first.tell(&f, &v).unwrap();
    }
    first.save(&path).unwrap();
    let mut resumed = FrontRun::resume(engine.clone(), dtlz2.bounds(), 3, &options, &path).unwrap();
    let resumed = resumed.run(&dtlz2, &mut NoObserver).unwrap();
    assert_eq!(resumed.archive, whole.archive);
    assert_eq!(resumed.population, whole.population);
    assert_eq!(resumed.history, whole.history);

    // Other settings, seed or objective count are refused by name.
    let bytes = first.to_checkpoint_bytes().unwrap();
    let other = FrontRun::from_checkpoint_bytes(
        Nsga2::new().population(26),
        dtlz2.bounds(),
        3,
        &options,
        &bytes,
    );
    assert!(other.unwrap_err().to_string().contains("engine settings"));
    let reseeded = FrontOptions::new(Termination::new().max_iterations(40), 10);
    let other =
        FrontRun::from_checkpoint_bytes(engine.clone(), dtlz2.bounds(), 3, &reseeded, &bytes);
    assert!(other.unwrap_err().to_string().contains("seeds"));
    assert!(
        FrontRun::from_checkpoint_bytes(engine.clone(), dtlz2.bounds(), 2, &options, &bytes)
            .is_err()
    );
    assert!(
        FrontRun::from_checkpoint_bytes(engine.clone(), dtlz2.bounds(), 3, &options, &bytes[..40])
            .is_err()
    );

    // The observer's stop ends the run there.
    let mut stopped = new();
    let report = stopped.run(&dtlz2, &mut stop_at_13).unwrap();
    assert_eq!(report.iterations, 12);
    assert_eq!(report.stop_reason, Some(hpsoga::StopReason::ObserverStop));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn nsga2_finds_the_known_fronts() {
    // ZDT1 and ZDT2 at 20,000 evaluations, DTLZ2 at 30,000: close to the
    // front by IGD, below its exact hypervolume and near it.
    for (number, exact_hv) in [(1u8, 1.21 - 1.0 / 3.0), (2, 1.21 - 2.0 / 3.0)] {
        let zdt = Zdt::new(number).unwrap();
        let report = FrontRun::minimize(
            Nsga2::new(),
            &zdt,
            Termination::new().max_evaluations(20_000),
            3,
        )
        .unwrap();
        let front = report.population.nondominated();
        assert!(front.len() >= 90, "{} points", front.len());
        assert!(igd(front.objectives(), &zdt.pareto_front(1000), 2).unwrap() < 0.01);
        let hv = Hypervolume::new(vec![1.1, 1.1])
            .unwrap()
            .compute_bounded(front.objectives());
        assert!(hv < exact_hv && exact_hv - hv < 0.01, "{hv}");
    }
    let dtlz2 = Dtlz::new(2, 3).unwrap();
    let report = FrontRun::minimize(
        Nsga2::new(),
        &dtlz2,
        Termination::new().max_evaluations(30_000),
        3,
    )
    .unwrap();
    let front = report.population.nondominated();
    // Every point lies on or outside the unit sphere (g >= 0); NSGA-II's
    // known weakness in three objectives leaves them a little outside.
    let mut radii: Vec<f64> = front
        .objectives()
        .chunks(3)
        .map(|f| f.iter().map(|v| v * v).sum::<f64>().sqrt())
        .collect();
    radii.sort_by(f64::total_cmp);
    assert!(
        radii[0] >= 1.0 - 1e-12 && radii[radii.len() / 2] < 1.02,
        "{radii:?}"
    );
    assert!(igd(front.objectives(), &dtlz2.pareto_front(12), 3).unwrap() < 0.1);
}

/// Srinivas and Deb's constrained problem (SRN): the constraint cuts the
/// unconstrained front, and every point of the archive must satisfy it.
struct Srn(Bounds);

impl MultiProblem for Srn {
    fn bounds(&self) -> &Bounds {
        &self.0
    }
    fn objective_count(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64], f: &mut [f64]) -> MultiResult {
        f[0] = 2.0 + (x[0] - 2.0).powi(2) + (x[1] - 1.0).powi(2);
        f[1] = 9.0 * x[0] - (x[1] - 1.0).powi(2);
        let g1 = x[0] * x[0] + x[1] * x[1] - 225.0;
        let g2 = x[0] - 3.0 * x[1] + 10.0;
        Ok(g1.max(0.0) + g2.max(0.0))
    }
}

#[test]
fn constrained_fronts_are_feasible_and_failures_never_enter_them() {
    let srn = Srn(Bounds::uniform(2, -20.0, 20.0).unwrap());
    let report = FrontRun::minimize(
        Nsga2::new(),
        &srn,
        Termination::new().max_evaluations(10_000),
        2,
    )
    .unwrap();
    assert!(report.archive.len() > 100);
    for x in report.archive.points().chunks(2) {
        assert!(x[0] * x[0] + x[1] * x[1] <= 225.0 && x[0] - 3.0 * x[1] + 10.0 <= 0.0);
    }

    /// ZDT1 that fails, or gives NaN, on half of its box.
    struct Broken(Zdt);
    impl MultiProblem for Broken {
        fn bounds(&self) -> &Bounds {
            self.0.bounds()
        }
        fn objective_count(&self) -> usize {
            2
        }
        fn evaluate(&self, x: &[f64], f: &mut [f64]) -> MultiResult {
            self.0.evaluate(x, f)?;
            if x[1] > 0.75 {
                return Err(EvaluationFailure::new("diverged"));
            }
            if x[1] > 0.5 {
                f[1] = f64::NAN;
            }
            Ok(0.0)
        }
    }
    let broken = Broken(Zdt::new(1).unwrap());
    let report = FrontRun::minimize(
        Nsga2::new().population(20),
        &broken,
        Termination::new().max_evaluations(2_000),
        4,
    )
    .unwrap();
    assert!(report.invalid_evaluations > 0);
    assert!(report.archive.objectives().iter().all(|v| v.is_finite()));
    // The report, infinite values of failed members included, reads back
    // from JSON as it was.
    let json = serde_json::to_string(&report).unwrap();
    let read: hpsoga::multi::FrontReport = serde_json::from_str(&json).unwrap();
    assert_eq!(read, report);
    assert!(report.archive.points().chunks(30).all(|x| x[1] <= 0.5));
}

#[test]
fn bad_settings_and_bad_tells_are_refused_by_name() {
    let bounds = Bounds::uniform(2, 0.0, 1.0).unwrap();
    let t = Termination::new().max_iterations(3);
    let err = |engine: Nsga2, m: usize, t: Termination| {
        FrontRun::new(engine, &bounds, m, FrontOptions::new(t, 1))
            .unwrap_err()
            .to_string()
    };
    assert!(err(Nsga2::new(), 0, t).contains("objective"));
    assert!(err(Nsga2::new().population(3), 2, t).contains("population"));
    assert!(err(Nsga2::new().crossover_probability(1.5), 2, t).contains("crossover_probability"));
    assert!(err(Nsga2::new().mutation_eta(f64::NAN), 2, t).contains("mutation_eta"));
    assert!(
        err(
            Nsga2::new(),
            2,
            Termination::new().max_iterations(3).target(0.0)
        )
        .contains("target")
    );
    assert!(
        err(Nsga2::new(), 2, Termination::new().stall_iterations(3)).contains("max_iterations")
    );

    let mut run = FrontRun::new(
        Nsga2::new().population(4),
        &bounds,
        2,
        FrontOptions::new(t, 1),
    )
    .unwrap();
    assert!(matches!(
        run.tell(&[0.0; 8], &[0.0; 4]),
        Err(Error::OutOfOrder(_))
    ));
    let _ = run.ask();
    assert!(matches!(
        run.tell(&[0.0; 6], &[0.0; 4]),
        Err(Error::LengthMismatch {
            what: "objectives",
            ..
        })
    ));
    assert!(matches!(
        run.tell(&[0.0; 8], &[0.0; 3]),
        Err(Error::LengthMismatch {
            what: "violations",
            ..
        })
    ));
    assert!(run.tell(&[0.0; 8], &[0.0; 4]).is_ok());

    // A problem of another objective count than the run's.
    let zdt1 = Zdt::new(1).unwrap();
    let mut run = FrontRun::new(Nsga2::new(), zdt1.bounds(), 3, FrontOptions::new(t, 1)).unwrap();
    assert!(run.run(&zdt1, &mut NoObserver).is_err());
}

#[test]
fn a_single_objective_problem_runs_through_one_objective() {
    let sphere = OneObjective(Sphere::new(3).unwrap());
    let report = FrontRun::minimize(
        Nsga2::new().population(40),
        &sphere,
        Termination::new().max_evaluations(8_000),
        1,
    )
    .unwrap();
    // One objective: the archive is the single best point found.
    assert_eq!(report.archive.len(), 1);
    assert!(report.archive.objectives()[0] < 1e-3);
    // No member of the last population is better than the archive's point.
    let best: f64 = report
        .population
        .objectives()
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    assert!(report.archive.objectives()[0] <= best);
    let _: &Scored = &report.archive;
}

proptest! {
    /// However it cuts the last front, NSGA-II keeps the population's size
    /// and the front's two extremes.
    #[test]
    fn every_truncation_keeps_the_extremes_of_the_front(
        f1 in prop::collection::btree_set(0u32..10_000, 20),
        seed in any::<u64>(),
        truncation in prop_oneof![Just(Truncation::Crowding), Just(Truncation::Pruning), Just(Truncation::Neighbours)],
    ) {
        // Twenty points on the line f2 = 1 - f1: none dominates another.
        let f1: Vec<f64> = f1.into_iter().map(|v| f64::from(v) / 10_000.0).collect();
        let bounds = Bounds::uniform(1, 0.0, 1.0).unwrap();
        let options = FrontOptions::new(Termination::new().max_iterations(1), seed);
        let mut run = FrontRun::new(Nsga2::new().population(10).truncation(truncation), &bounds, 2, options).unwrap();
        for half in f1.chunks(10) {
            assert_eq!(run.ask().len(), 10);
            let f: Vec<f64> = half.iter().flat_map(|&a| [a, 1.0 - a]).collect();
            run.tell(&f, &[0.0; 10]).unwrap();
        }
        let population = run.population();
        prop_assert_eq!(population.len(), 10);
        let kept: Vec<f64> = population.objectives().chunks(2).map(|r| r[0]).collect();
        prop_assert!(kept.contains(&f1[0]) && kept.contains(&f1[19]), "{:?}", kept);
    }
}

/// The formation problem's two objectives: the time is the decision's
/// interval length times the interval count (eq. 17), the effort and the
/// violation are the formation problem's own, and a batch (in SIMD lanes)
/// gives each decision the bits it gets alone.
#[test]
fn the_time_effort_front_reads_the_formation_problem() {
    use hpsoga::formation::{FormationProblem, MinimumEffort, Scenario};
    use hpsoga::study::TimeEffortFront;
    use hpsoga::{Problem, SearchRng};
    use rand::{RngExt, SeedableRng};

    let front = TimeEffortFront::new(FormationProblem::new(Scenario::duan2013()).unwrap()).unwrap();
    let effort = FormationProblem::new(Scenario::duan2013())
        .unwrap()
        .with_objective(MinimumEffort)
        .unwrap();
    let bounds = front.bounds().clone();
    let mut rng = SearchRng::seed_from_u64(3);
    let points: Vec<f64> = (0..9)
        .flat_map(|_| {
            bounds
                .lower()
                .iter()
                .zip(bounds.upper())
                .map(|(lo, hi)| lo + (hi - lo) * rng.random::<f64>())
                .collect::<Vec<_>>()
        })
        .collect();
    let (f, v) = front.evaluate_rows(&points);
    for (i, x) in points.chunks(bounds.dimension()).enumerate() {
        assert_eq!(f[2 * i], 10.0 * x[x.len() - 1]);
        let e = effort.evaluate(x).unwrap();
        assert_eq!((f[2 * i + 1], v[i]), (e.objective, e.violation));
        let mut alone = [0.0; 2];
        assert_eq!(front.evaluate(x, &mut alone), Ok(v[i]));
        assert_eq!(alone, [f[2 * i], f[2 * i + 1]]);
    }
    assert_ne!(front.fingerprint(), Problem::fingerprint(front.problem()));
}

#[test]
fn nsga3_spreads_dtlz_fronts_and_keeps_the_run_contracts() {
    use hpsoga::multi::Nsga3;
    // DTLZ2 at 20,000 evaluations: near the unit sphere and evenly along
    // the directions, by IGD against the lattice.
    let dtlz2 = Dtlz::new(2, 3).unwrap();
    let report = FrontRun::minimize(
        Nsga3::new(3, 12).unwrap(),
        &dtlz2,
        Termination::new().max_evaluations(20_000),
        4,
    )
    .unwrap();
    let front = report.population.nondominated();
    assert_eq!(report.population.len(), 92);
    assert!(igd(front.objectives(), &dtlz2.pareto_front(30), 3).unwrap() < 0.06);

    // The same front on two threads, and after a resume.
    let options = |p| FrontOptions::new(Termination::new().max_iterations(30), 2).parallelism(p);
    let engine = Nsga3::new(3, 6).unwrap();
    let serial = FrontRun::new(
        engine.clone(),
        dtlz2.bounds(),
        3,
        options(Parallelism::Serial),
    )
    .unwrap()
    .run(&dtlz2, &mut NoObserver)
    .unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let threaded = pool.install(|| {
        FrontRun::new(
            engine.clone(),
            dtlz2.bounds(),
            3,
            options(Parallelism::Parallel),
        )
        .unwrap()
        .run(&dtlz2, &mut NoObserver)
        .unwrap()
    });
    assert_eq!(serial.population, threaded.population);
    let mut half = FrontRun::new(
        engine.clone(),
        dtlz2.bounds(),
        3,
        options(Parallelism::Serial),
    )
    .unwrap();
    for _ in 0..11 {
        let (f, v) = dtlz2.evaluate_rows(half.ask());
        half.tell(&f, &v).unwrap();
    }
    let bytes = half.to_checkpoint_bytes().unwrap();
    let mut resumed = FrontRun::from_checkpoint_bytes(
        engine.clone(),
        dtlz2.bounds(),
        3,
        &options(Parallelism::Serial),
        &bytes,
    )
    .unwrap();
    assert_eq!(
        resumed.run(&dtlz2, &mut NoObserver).unwrap().population,
        serial.population
    );

    // Directions of another objective count, or bad ones, are refused.
    let zdt1 = Zdt::new(1).unwrap();
    let e = FrontRun::new(engine, zdt1.bounds(), 2, options(Parallelism::Serial))
        .unwrap_err()
        .to_string();
    assert!(e.contains("directions"), "{e}");
    assert!(Nsga3::with_directions(2, vec![1.0, -1.0]).is_err());
    assert!(Nsga3::with_directions(2, vec![0.0, 0.0]).is_err());
    assert!(Nsga3::with_directions(2, vec![0.5, 0.5, 1.0]).is_err());
    assert!(
        Nsga3::new(3, 1_000)
            .unwrap_err()
            .to_string()
            .contains("100,000")
    );

    // Constraints: every archived point of SRN feasible.
    let srn = Srn(Bounds::uniform(2, -20.0, 20.0).unwrap());
    let report = FrontRun::minimize(
        Nsga3::new(2, 49).unwrap(),
        &srn,
        Termination::new().max_evaluations(5_000),
        2,
    )
    .unwrap();
    assert!(!report.archive.is_empty());
    assert!(report.archive.violations().iter().all(|v| *v == 0.0));
}

#[test]
fn front_islands_are_the_same_on_any_number_of_threads_and_exchange_members() {
    use hpsoga::multi::{FrontIslands, FrontMigration, Nsga3};
    let zdt1 = Zdt::new(1).unwrap();
    let options = FrontOptions::new(Termination::new().max_iterations(25), 11);
    let engines = vec![Nsga2::new().population(20); 4];
    let run = |migration: FrontMigration| {
        FrontIslands::new(engines.clone(), &zdt1, options.clone(), migration)
            .unwrap()
            .run(&zdt1)
            .unwrap()
    };
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let two = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let migrating = FrontMigration::new(5, 3).unwrap();
    let a = one.install(|| run(migrating));
    let b = two.install(|| run(migrating));
    assert_eq!(a, b);
    // Without migrants each island is the run of its own seed alone.
    let alone = run(FrontMigration::new(5, 0).unwrap());
    let islands = FrontIslands::new(
        engines.clone(),
        &zdt1,
        options.clone(),
        FrontMigration::new(5, 0).unwrap(),
    )
    .unwrap();
    for (island, report) in islands.runs().iter().zip(&alone.islands) {
        let own = FrontOptions::new(Termination::new().max_iterations(25), island.options().seed);
        let single = FrontRun::minimize(
            Nsga2::new().population(20),
            &zdt1,
            own.termination,
            own.seed,
        )
        .unwrap();
        assert_eq!(single.population, report.population);
    }
    // Migration changes what the islands find; the union archive holds no
    // point another dominates.
    assert_ne!(a.islands[1].population, alone.islands[1].population);
    let front = &a.archive;
    for i in 0..front.len() {
        assert!(
            !(0..front.len())
                .any(|j| hpsoga::multi::dominates(front.objectives_of(j), front.objectives_of(i)))
        );
    }
    // NSGA-III islands too; bad settings are refused by name.
    let dtlz2 = Dtlz::new(2, 3).unwrap();
    let three = FrontIslands::new(
        vec![Nsga3::new(3, 4).unwrap(); 2],
        &dtlz2,
        options.clone(),
        migrating,
    )
    .unwrap()
    .run(&dtlz2)
    .unwrap();
    assert_eq!(three.islands.len(), 2);
    let err = |e: hpsoga::Error| e.to_string();
    assert!(
        err(FrontIslands::new(Vec::<Nsga2>::new(), &zdt1, options.clone(), migrating).unwrap_err())
            .contains("islands")
    );
    assert!(
        err(FrontIslands::new(
            engines.clone(),
            &zdt1,
            options.clone(),
            FrontMigration::new(5, 21).unwrap()
        )
        .unwrap_err())
        .contains("migrants")
    );
    assert!(FrontMigration::new(0, 3).is_err());
}

/// `payload` behind a front checkpoint's header with its true checksum:
/// what a forged file looks like.
fn front_checkpoint(payload: &[u8]) -> Vec<u8> {
    let mut bytes = b"HPSOGA-F".to_vec();
    bytes.extend_from_slice(&7u32.to_le_bytes());
    bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    let checksum = payload.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    bytes.extend_from_slice(&checksum.to_le_bytes());
    bytes.extend_from_slice(payload);
    bytes
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// A forged front checkpoint (any bytes changed in a real payload,
    /// its checksum made to match) is refused or resumes into a run that
    /// goes to its end: it never panics, never evaluates outside the
    /// bounds.
    #[test]
    fn forged_front_checkpoints_never_panic(
        flips in prop::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..6),
        nsga3 in any::<bool>(),
    ) {
        let zdt1 = Zdt::new(1).unwrap();
        let options = FrontOptions::new(Termination::new().max_iterations(6), 3);
        fn forge<E>(engine: E, zdt1: &Zdt, options: &FrontOptions, flips: &[(prop::sample::Index, u8)]) -> Result<(), TestCaseError>
        where
            E: hpsoga::multi::FrontEngine + serde::Serialize + serde::de::DeserializeOwned + PartialEq + std::fmt::Debug + Clone,
            E::State: serde::Serialize + serde::de::DeserializeOwned,
        {
            let mut run = FrontRun::new(engine.clone(), zdt1.bounds(), 2, options.clone()).unwrap();
            for _ in 0..3 {
                let (f, v) = zdt1.evaluate_rows(run.ask());
                run.tell(&f, &v).unwrap();
            }
            let bytes = run.to_checkpoint_bytes().unwrap();
            let mut payload = bytes[28..].to_vec();
            for (at, value) in flips {
                let i = at.index(payload.len());
                payload[i] = *value;
            }
            let read = FrontRun::from_checkpoint_bytes(engine, zdt1.bounds(), 2, options, &front_checkpoint(&payload));
            if let Ok(mut resumed) = read {
                while !resumed.is_finished() {
                    let x = resumed.ask().to_vec();
                    prop_assert!(x.chunks(30).all(|r| zdt1.bounds().contains(r)));
                    let (f, v) = zdt1.evaluate_rows(&x);
                    resumed.tell(&f, &v).unwrap();
                }
            }
            Ok(())
        }
        if nsga3 {
            forge(hpsoga::multi::Nsga3::new(2, 7).unwrap(), &zdt1, &options, &flips)?;
        } else {
            forge(Nsga2::new().population(8), &zdt1, &options, &flips)?;
        }
    }
}

#[test]
fn a_bounded_archive_stays_within_twice_its_capacity_and_non_dominated() {
    let dtlz2 = Dtlz::new(2, 3).unwrap();
    let options =
        FrontOptions::new(Termination::new().max_evaluations(12_000), 6).archive_capacity(60);
    let mut run = FrontRun::new(Nsga2::new(), dtlz2.bounds(), 3, options.clone()).unwrap();
    let mut largest = 0;
    let mut watch = |p: &hpsoga::multi::FrontProgress| {
        largest = largest.max(p.archive.len());
        Control::Continue
    };
    let report = run.run(&dtlz2, &mut watch).unwrap();
    assert!(largest <= 120 && report.archive.len() >= 60, "{largest}");
    let a = &report.archive;
    for i in 0..a.len() {
        assert!(
            !(0..a.len()).any(|j| hpsoga::multi::dominates(a.objectives_of(j), a.objectives_of(i)))
        );
    }
    // Unbounded, the same run keeps every non-dominated point: more.
    let unbounded = FrontRun::minimize(
        Nsga2::new(),
        &dtlz2,
        Termination::new().max_evaluations(12_000),
        6,
    )
    .unwrap();
    assert!(unbounded.archive.len() > 120);
    // A resume must keep the capacity.
    let mut half = FrontRun::new(Nsga2::new(), dtlz2.bounds(), 3, options.clone()).unwrap();
    let (f, v) = dtlz2.evaluate_rows(half.ask());
    half.tell(&f, &v).unwrap();
    let bytes = half.to_checkpoint_bytes().unwrap();
    let other = FrontOptions::new(Termination::new().max_evaluations(12_000), 6);
    let e = FrontRun::from_checkpoint_bytes(Nsga2::new(), dtlz2.bounds(), 3, &other, &bytes)
        .unwrap_err();
    assert!(e.to_string().contains("archive capacities"), "{e}");
    assert!(FrontRun::new(Nsga2::new(), dtlz2.bounds(), 3, options.archive_capacity(0)).is_err());
}

#[test]
fn the_time_of_a_decision_of_another_length_is_refused() {
    use hpsoga::formation::{FormationProblem, Scenario};
    use hpsoga::study::TimeEffortFront;
    let front = TimeEffortFront::new(FormationProblem::new(Scenario::duan2013()).unwrap()).unwrap();
    let e = front.terminal_time(&[1.0; 3]).unwrap_err().to_string();
    assert!(e.contains("decision") && e.contains("151"), "{e}");
    let mut x = vec![0.0; 151];
    x[150] = 12.5;
    assert_eq!(front.terminal_time(&x).unwrap(), 125.0);
}
