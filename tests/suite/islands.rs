//! The island model: one result whatever runs the islands, migration as
//! documented, refusals before the first evaluation on every rank, and
//! checkpoints that resume on another transport.

use std::sync::{Arc, Barrier, Mutex};

use hpsoga::islands::{
    Archipelago, ArchipelagoReport, InProcess, Migration, MigrationTopology, Transport,
};
use hpsoga::testfns::{Rastrigin, Sphere};
use hpsoga::{
    AnyEngine, Checkpointing, Cmaes, Context, Control, De, Engine, Error, Evaluation, Ga, Hpsoga,
    Lshade, NoObserver, Optimizer, Parallelism, Population, PopulationView, Problem, Progress, Pso,
    Run, RunOptions, Termination,
};

/// Ranks as threads of this process, meeting at a barrier for every
/// collective: the MPI transport's contract without MPI.
struct ThreadRank {
    rank: usize,
    ranks: usize,
    shared: Arc<(Barrier, Mutex<Vec<Vec<u8>>>)>,
}

impl ThreadRank {
    fn exchange(&self, mine: Vec<u8>) -> Vec<Vec<u8>> {
        let (barrier, slots) = &*self.shared;
        slots.lock().unwrap()[self.rank] = mine;
        barrier.wait();
        let all = slots.lock().unwrap().clone();
        barrier.wait();
        all
    }
}

impl Transport for ThreadRank {
    fn rank(&self) -> usize {
        self.rank
    }
    fn ranks(&self) -> usize {
        self.ranks
    }
    fn all_gather(&self, mine: &[f64]) -> hpsoga::Result<Vec<f64>> {
        let bytes = mine.iter().flat_map(|v| v.to_le_bytes()).collect();
        Ok(self
            .exchange(bytes)
            .concat()
            .chunks_exact(8)
            .map(|b| f64::from_le_bytes(b.try_into().unwrap()))
            .collect())
    }
    fn any(&self, flag: bool) -> hpsoga::Result<bool> {
        Ok(self
            .exchange(vec![u8::from(flag)])
            .iter()
            .any(|b| b[0] == 1))
    }
    fn gather_bytes(&self, mine: &[u8]) -> hpsoga::Result<Option<Vec<Vec<u8>>>> {
        let all = self.exchange(mine.to_vec());
        Ok((self.rank == 0).then_some(all))
    }
    fn broadcast_bytes(&self, bytes: &[u8]) -> hpsoga::Result<Vec<u8>> {
        let mine = if self.rank == 0 {
            bytes.to_vec()
        } else {
            Vec::new()
        };
        Ok(self.exchange(mine).swap_remove(0))
    }
}

/// `work` on each of `ranks` thread-ranks, their results in rank order.
fn on_ranks<T: Send>(
    ranks: usize,
    work: impl Fn(&ThreadRank) -> hpsoga::Result<T> + Sync,
) -> Vec<hpsoga::Result<T>> {
    let shared = Arc::new((Barrier::new(ranks), Mutex::new(vec![Vec::new(); ranks])));
    std::thread::scope(|s| {
        let handles: Vec<_> = (0..ranks)
            .map(|rank| {
                let t = ThreadRank {
                    rank,
                    ranks,
                    shared: shared.clone(),
                };
                let work = &work;
                s.spawn(move || work(&t))
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    })
}

fn mixed(population: usize) -> Vec<AnyEngine> {
    vec![
        Pso::new().population(population).into(),
        De::new().population(population).into(),
        Hpsoga::new().population(population).into(),
        Ga::new().population(population).into(),
    ]
}

/// The engines beyond the four of `mixed`, whose population sizes vary
/// over a run (L-SHADE's shrinks, CMA-ES's restarts change it).
fn newer() -> Vec<AnyEngine> {
    vec![Lshade::jso(6).population(14).into(), Cmaes::new(6).into()]
}

/// Six engines, the shrinking and restarting ones among them, exchange
/// migrants with the same outcome on one thread, many, and two ranks.
#[test]
fn engines_of_varying_populations_give_one_report_anywhere() {
    let problem = Rastrigin::new(6).unwrap();
    let build = |parallelism| {
        let options =
            RunOptions::new(Termination::new().max_evaluations(6_000), 13).parallelism(parallelism);
        let engines: Vec<AnyEngine> = mixed(12).into_iter().chain(newer()).collect();
        Archipelago::new(
            engines,
            MigrationTopology::Ring,
            Migration::new(5, 2).unwrap(),
            options,
        )
        .unwrap()
    };
    let serial = build(Parallelism::Serial)
        .minimize(&problem, &mut NoObserver)
        .unwrap();
    let threads = build(Parallelism::Parallel)
        .minimize(&problem, &mut NoObserver)
        .unwrap();
    assert!(serial.same_outcome(&threads));
    assert!(serial.migrations > 0);
    let islands = build(Parallelism::Parallel);
    for report in on_ranks(2, |t| islands.minimize_on(&problem, &mut NoObserver, t)) {
        assert!(serial.same_outcome(&report.unwrap()));
    }
}

fn archipelago(topology: MigrationTopology, parallelism: Parallelism) -> Archipelago<AnyEngine> {
    let options =
        RunOptions::new(Termination::new().max_iterations(60), 11).parallelism(parallelism);
    Archipelago::new(mixed(12), topology, Migration::new(7, 2).unwrap(), options).unwrap()
}

#[test]
fn one_seed_gives_one_report_on_one_thread_many_threads_and_ranks() {
    let problem = Rastrigin::new(6).unwrap();
    for topology in [
        MigrationTopology::Ring,
        MigrationTopology::Full,
        MigrationTopology::RandomRegular { degree: 2 },
    ] {
        let serial = archipelago(topology, Parallelism::Serial)
            .minimize(&problem, &mut NoObserver)
            .unwrap();
        let threads = archipelago(topology, Parallelism::Parallel)
            .minimize(&problem, &mut NoObserver)
            .unwrap();
        assert!(serial.same_outcome(&threads), "{topology:?}");
        for ranks in [2, 4] {
            let islands = archipelago(topology, Parallelism::Parallel);
            for report in on_ranks(ranks, |t| islands.minimize_on(&problem, &mut NoObserver, t)) {
                assert!(
                    serial.same_outcome(&report.unwrap()),
                    "{topology:?} on {ranks} ranks"
                );
            }
        }
        // 60 iterations, an exchange every 7: 9 exchanges (the ninth at the
        // end, which migrates no more), 8 migrations.
        assert_eq!(serial.migrations, 8);
        assert_eq!(serial.history.len(), 9);
        // The GA re-evaluates none of its 2 elites.
        let spent: Vec<u64> = serial.islands.iter().map(|s| s.evaluations).collect();
        assert_eq!(spent, vec![12 * 61, 12 * 61, 12 * 61, 12 + 10 * 60]);
        assert_eq!(serial.evaluations, spent.iter().sum::<u64>());
        assert!(serial.islands.iter().any(|s| s.migrants_taken > 0));
    }
}

/// The best of all islands is the best of their summaries, and the history
/// never gets worse.
#[test]
fn the_report_is_the_best_of_the_islands() {
    let problem = Rastrigin::new(6).unwrap();
    let r = archipelago(MigrationTopology::Ring, Parallelism::Auto)
        .minimize(&problem, &mut NoObserver)
        .unwrap();
    let best = r
        .islands
        .iter()
        .map(|s| s.best.objective)
        .fold(f64::INFINITY, f64::min);
    assert_eq!(r.best.objective, best);
    assert_eq!(r.islands[r.best_island].best, r.best);
    assert_eq!(problem.evaluate(&r.best_point).unwrap(), r.best);
    let h: Vec<f64> = r.history.iter().map(|h| h.best.objective).collect();
    assert!(h.windows(2).all(|w| w[1] <= w[0]), "{h:?}");
    assert_eq!(
        r.evaluations,
        r.islands.iter().map(|s| s.evaluations).sum::<u64>()
    );
}

/// An island of each engine, alone (no migration), is exactly that engine's
/// own run with the island's seed.
#[test]
fn a_lone_island_is_its_engines_run() {
    let problem = Sphere::new(4).unwrap();
    let options = RunOptions::new(Termination::new().max_iterations(30), 5);
    for engine in mixed(10).into_iter().chain(newer()) {
        let islands = Archipelago::new(
            vec![engine.clone()],
            MigrationTopology::Ring,
            Migration::new(4, 1).unwrap(),
            options.clone(),
        )
        .unwrap();
        let report = islands.minimize(&problem, &mut NoObserver).unwrap();
        let alone = engine
            .minimize_with(&problem, &islands.island_options(0), &mut NoObserver)
            .unwrap();
        assert_eq!(report.best_point, alone.best_point, "{}", engine.name());
        assert_eq!(report.evaluations, alone.evaluations);
        assert_eq!(report.migrations, 0);
    }
}

fn sphere_run(engine: Pso) -> (Sphere, Run<Pso>) {
    let sphere = Sphere::new(2).unwrap();
    let mut run = Run::new(
        engine,
        sphere.bounds(),
        RunOptions::new(Termination::new().max_iterations(100), 3),
    )
    .unwrap();
    let results: Vec<_> = run.ask().chunks(2).map(|x| sphere.evaluate(x)).collect();
    run.tell(&results).unwrap();
    (sphere, run)
}

fn migrants(points: Vec<f64>, values: &[f64]) -> Population {
    let e = values.iter().map(|&v| Evaluation::feasible(v)).collect();
    Population::with_evaluations(2, points, e).unwrap()
}

/// The best migrant meets the worst member, the second best the second
/// worst; each goes in only if strictly better.
#[test]
fn migrants_replace_the_worst_members_only_when_better() {
    let (_, mut run) = sphere_run(Pso::new().population(5));
    let before = run.emigrants(5);
    let worst = before.evaluations()[4].objective;
    let second = before.evaluations()[3].objective;
    // One migrant better than everything, one between the second worst and
    // the worst... which meets the second worst and loses.
    let between = (worst + second) / 2.0;
    let m = migrants(vec![0.0, 0.0, 1.0, 1.0], &[0.0, between]);
    assert_eq!(run.immigrate(&m).unwrap(), 1);
    let after = run.emigrants(5);
    assert_eq!(after.evaluations()[0].objective, 0.0);
    assert_eq!(run.best_point(), &[0.0, 0.0]);
    let values: Vec<f64> = after.evaluations().iter().map(|e| e.objective).collect();
    assert!(
        !values.contains(&worst),
        "the worst member is gone: {values:?}"
    );
    assert!(values.contains(&second));
    assert!(!values.contains(&between));
    // No evaluation was spent.
    assert_eq!(run.evaluations(), 5);
}

/// An engine of one's own that keeps no population memory.
#[derive(Debug, Clone)]
struct Fixed;

impl Engine for Fixed {
    type State = (Vec<f64>, Vec<Evaluation>);
    fn name(&self) -> &str {
        "fixed"
    }
    fn validate(&self, _: &Termination) -> hpsoga::Result<()> {
        Ok(())
    }
    fn population_size(&self) -> usize {
        2
    }
    fn start(&self, _: &mut Context<'_>, initial: &Population) -> Self::State {
        (initial.points().to_vec(), initial.evaluations().to_vec())
    }
    fn ask(&self, _: &mut Self::State, _: &mut Context<'_>) {}
    fn candidates<'s>(&self, s: &'s Self::State) -> &'s [f64] {
        &s.0
    }
    fn tell(&self, s: &mut Self::State, _: &mut Context<'_>, e: &[Evaluation]) {
        s.1.copy_from_slice(e);
    }
    fn population<'s>(&self, s: &'s Self::State) -> PopulationView<'s> {
        PopulationView::new(2, &s.0, &s.1)
    }
}

#[test]
fn immigration_out_of_order_or_out_of_bounds_is_refused_and_changes_nothing() {
    let sphere = Sphere::new(2).unwrap();
    let good = migrants(vec![0.0, 0.0], &[0.0]);
    let mut fresh = Run::new(
        Pso::new().population(4),
        sphere.bounds(),
        RunOptions::new(Termination::new().max_iterations(3), 1),
    )
    .unwrap();
    assert!(matches!(fresh.immigrate(&good), Err(Error::OutOfOrder(_))));

    let (_, mut run) = sphere_run(Pso::new().population(4));
    let before = run.report();
    let _ = run.ask();
    assert!(matches!(run.immigrate(&good), Err(Error::OutOfOrder(_))));
    let results: Vec<_> = run.ask().chunks(2).map(|x| sphere.evaluate(x)).collect();
    run.tell(&results).unwrap();
    let outside = migrants(vec![0.0, 1e9], &[0.0]);
    assert!(matches!(
        run.immigrate(&outside),
        Err(Error::OutOfBounds { .. })
    ));
    let unevaluated = Population::from_points(2, vec![0.0, 0.0]).unwrap();
    assert!(matches!(
        run.immigrate(&unevaluated),
        Err(Error::InvalidSetting { .. })
    ));
    assert!(run.best().objective >= before.best.objective.min(run.best().objective));
    assert_ne!(run.best_point(), &[0.0, 0.0]);

    let mut own = Run::new(
        Fixed,
        sphere.bounds(),
        RunOptions::new(Termination::new().max_iterations(3), 1),
    )
    .unwrap();
    let results: Vec<_> = own.ask().chunks(2).map(|x| sphere.evaluate(x)).collect();
    own.tell(&results).unwrap();
    let e = own.immigrate(&good).unwrap_err();
    assert!(e.to_string().contains("fixed"), "{e}");
}

#[test]
fn settings_that_do_not_fit_are_refused_before_any_evaluation() {
    let options = || RunOptions::new(Termination::new().max_iterations(10), 1);
    let m = Migration::new(5, 2).unwrap();
    let refuse = |r: hpsoga::Result<Archipelago<AnyEngine>>, word: &str| {
        let e = r.unwrap_err().to_string();
        assert!(e.contains(word), "{e}");
    };
    refuse(
        Archipelago::new(Vec::new(), MigrationTopology::Ring, m, options()),
        "islands = 0",
    );
    refuse(
        Archipelago::new(
            mixed(10),
            MigrationTopology::RandomRegular { degree: 1 },
            m,
            options(),
        ),
        "cut off",
    );
    refuse(
        Archipelago::new(
            mixed(10),
            MigrationTopology::RandomRegular { degree: 4 },
            m,
            options(),
        ),
        "degree = 4",
    );
    refuse(
        Archipelago::new(
            mixed(4),
            MigrationTopology::Ring,
            Migration::new(5, 5).unwrap(),
            options(),
        ),
        "5 migrants into a population of 4",
    );
    refuse(
        Archipelago::new(
            mixed(10),
            MigrationTopology::Ring,
            m,
            options().initial_population(Population::from_points(1, vec![0.0]).unwrap()),
        ),
        "initial_population",
    );
    let e = Archipelago::new(vec![Fixed, Fixed], MigrationTopology::Ring, m, options())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("islands[0] (fixed): does not take migrants"),
        "{e}"
    );
    // One island of its own needs no migrants.
    assert!(Archipelago::new(vec![Fixed], MigrationTopology::Ring, m, options()).is_ok());

    // Four islands do not share out over three ranks: refused on every
    // rank, and none waits for the others.
    let islands = Archipelago::new(mixed(10), MigrationTopology::Ring, m, options()).unwrap();
    let problem = Sphere::new(2).unwrap();
    for r in on_ranks(3, |t| islands.minimize_on(&problem, &mut NoObserver, t)) {
        let e = r.unwrap_err().to_string();
        assert!(e.contains("3 ranks for 4 islands"), "{e}");
    }
}

/// A rank handed another problem (one it could not even start islands
/// for) ends the run on every rank with one error that names the rank and
/// what differs, rather than failing alone and leaving the others waiting.
#[test]
fn a_rank_with_another_problem_fails_every_rank() {
    let islands = Archipelago::new(
        mixed(100),
        MigrationTopology::Ring,
        Migration::default(),
        RunOptions::new(Termination::new().max_iterations(10), 1),
    )
    .unwrap();
    let small = Sphere::new(2).unwrap();
    // 100 points of this dimension pass MAX_POPULATION_VALUES.
    let huge = Sphere::new(1_400_000).unwrap();
    let results = on_ranks(2, |t| {
        let problem: &dyn Problem = if t.rank() == 1 { &huge } else { &small };
        islands.minimize_on(problem, &mut NoObserver, t)
    });
    for r in &results {
        match r {
            Err(Error::RanksDisagree { rank: 1, part }) => assert_eq!(part, "problem bounds"),
            other => panic!("{other:?}"),
        }
    }
    // The same too-large problem on every rank: each refuses it itself.
    let results = on_ranks(2, |t| islands.minimize_on(&huge, &mut NoObserver, t));
    for r in &results {
        let e = r.as_ref().unwrap_err().to_string();
        assert!(e.contains("population"), "{e}");
    }
}

/// The observer sees every exchange; when it stops, the run stops on every
/// rank at the same exchange.
#[test]
fn an_observer_stop_ends_every_rank_at_the_same_exchange() {
    let problem = Rastrigin::new(4).unwrap();
    let islands = archipelago(MigrationTopology::Ring, Parallelism::Serial);
    let reports = on_ranks(2, |t| {
        let mut seen = 0;
        let mut observer = |p: &Progress| {
            seen += 1;
            assert_eq!(p.population.len(), 4 * 2);
            // Only rank 1 asks to stop.
            if t.rank() == 1 && seen == 3 {
                Control::Stop
            } else {
                Control::Continue
            }
        };
        islands.minimize_on(&problem, &mut observer, t)
    });
    for r in reports {
        let r = r.unwrap();
        assert_eq!(r.stop_reason, Some(hpsoga::StopReason::ObserverStop));
        assert_eq!(r.history.len(), 3);
        assert_eq!(r.migrations, 2);
    }
}

fn temp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("hpsoga-islands-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A run checkpointed on threads and cut after four exchanges resumes on
/// two ranks to the report of the uninterrupted run, and the other way
/// round.
#[test]
fn a_checkpoint_resumes_to_the_same_bits_on_another_transport() {
    let problem = Rastrigin::new(5).unwrap();
    let islands = archipelago(MigrationTopology::Full, Parallelism::Auto);
    let whole = islands.minimize(&problem, &mut NoObserver).unwrap();
    for (write_ranks, read_ranks) in [(1, 2), (2, 1), (4, 2)] {
        let dir = temp(&format!("{write_ranks}-{read_ranks}"));
        let path = dir.join("islands.ckpt");
        let snapshot = dir.join("after-3.ckpt");
        let every = Checkpointing::every(1, &path).unwrap();
        // The observer runs before the exchange's checkpoint: at the fourth
        // exchange the file holds the third.
        let written = on_ranks(write_ranks, |t| {
            let mut count = 0;
            let mut observer = |_: &Progress| {
                count += 1;
                if count == 4 && t.rank() == 0 {
                    std::fs::copy(&path, &snapshot).unwrap();
                }
                Control::Continue
            };
            islands.minimize_checkpointed(&problem, &mut observer, t, &every)
        });
        for r in written {
            assert!(whole.same_outcome(&r.unwrap()));
        }
        std::fs::rename(&snapshot, &path).unwrap();
        let resumed = on_ranks(read_ranks, |t| {
            islands.minimize_checkpointed(&problem, &mut NoObserver, t, &every)
        });
        for r in resumed {
            let r: ArchipelagoReport = r.unwrap();
            assert!(
                whole.same_outcome(&r),
                "{write_ranks} -> {read_ranks} ranks"
            );
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn a_checkpoint_of_another_archipelago_or_an_unwritable_one_is_refused_on_every_rank() {
    let problem = Rastrigin::new(5).unwrap();
    let dir = temp("other");
    let path = dir.join("islands.ckpt");
    let every = Checkpointing::every(2, &path).unwrap();
    archipelago(MigrationTopology::Full, Parallelism::Auto)
        .minimize_checkpointed(&problem, &mut NoObserver, &InProcess, &every)
        .unwrap();
    let ring = archipelago(MigrationTopology::Ring, Parallelism::Auto);
    for r in on_ranks(2, |t| {
        ring.minimize_checkpointed(&problem, &mut NoObserver, t, &every)
    }) {
        let e = r.unwrap_err().to_string();
        assert!(e.contains("another archipelago"), "{e}");
    }
    std::fs::write(&path, b"HPSOGA-I garbage").unwrap();
    for r in on_ranks(2, |t| {
        ring.minimize_checkpointed(&problem, &mut NoObserver, t, &every)
    }) {
        assert!(r.is_err());
    }
    // Only rank 0 writes; when it cannot (no folder can be made in /proc),
    // every rank ends with the error.
    let nowhere = Checkpointing::every(1, "/proc/self/hpsoga-none/islands.ckpt").unwrap();
    let results = on_ranks(2, |t| {
        ring.minimize_checkpointed(&problem, &mut NoObserver, t, &nowhere)
    });
    assert!(
        matches!(results[0], Err(Error::File { .. })),
        "{:?}",
        results[0]
    );
    let e = results[1].as_ref().unwrap_err().to_string();
    assert!(e.contains("rank 0"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The pooled local stage refines the archipelago's best with what every
/// island left of its budget, is the same on every rank, and beats every
/// island's engine; each island's own stage spends only its own share.
#[test]
fn a_pooled_local_stage_spends_what_the_islands_left_and_agrees_on_every_rank() {
    use hpsoga::LocalSearch;
    use hpsoga::islands::LocalPlacement;
    let problem = hpsoga::testfns::Rosenbrock::new(8).unwrap();
    let options =
        RunOptions::new(Termination::new().max_evaluations(4_000), 3).stage(LocalSearch::new());
    let islands = Archipelago::new(
        vec![De::new().population(20); 4],
        MigrationTopology::Ring,
        Migration::new(10, 2).unwrap(),
        options,
    )
    .unwrap();
    assert_eq!(islands.placement(), LocalPlacement::Pooled);
    let pooled = islands.minimize(&problem, &mut NoObserver).unwrap();
    let local = pooled.local.as_ref().unwrap();
    // Each engine stops at 60 % of its 4,000: 2,400 each.
    assert_eq!(local.engine_evaluations, 4 * 2_400);
    assert!(local.evaluations > 0 && local.evaluations <= 4 * 1_600);
    assert_eq!(
        pooled.evaluations,
        local.engine_evaluations + local.evaluations
    );
    let engines_best =
        (pooled.islands.iter().map(|s| s.best.objective)).fold(f64::INFINITY, f64::min);
    assert!(
        pooled.best.objective < engines_best.min(1e-6),
        "{} from {engines_best}",
        pooled.best.objective
    );
    assert_eq!(problem.evaluate(&pooled.best_point).unwrap(), pooled.best);
    assert_eq!(
        pooled.history.last().unwrap().evaluations,
        pooled.evaluations
    );
    for r in on_ranks(2, |t| islands.minimize_on(&problem, &mut NoObserver, t)) {
        assert!(pooled.same_outcome(&r.unwrap()));
    }

    // Checkpointed, and read back from the finished checkpoint on two ranks.
    let dir = temp("pooled");
    let every = Checkpointing::every(3, dir.join("islands.ckpt")).unwrap();
    let saved = islands
        .minimize_checkpointed(&problem, &mut NoObserver, &InProcess, &every)
        .unwrap();
    assert!(pooled.same_outcome(&saved));
    for r in on_ranks(2, |t| {
        islands.minimize_checkpointed(&problem, &mut NoObserver, t, &every)
    }) {
        assert!(pooled.same_outcome(&r.unwrap()));
    }
    let _ = std::fs::remove_dir_all(&dir);

    let each = islands
        .clone()
        .local_placement(LocalPlacement::EachIsland)
        .minimize(&problem, &mut NoObserver)
        .unwrap();
    assert!(each.local.is_none());
    assert!(
        each.islands
            .iter()
            .all(|s| s.evaluations > 2_400 && s.evaluations <= 4_000)
    );
    assert_eq!(
        each.evaluations,
        each.islands.iter().map(|s| s.evaluations).sum::<u64>()
    );
}

/// A topology of one's own is checked before any evaluation: a list per
/// island, of other islands, none twice; a good one is used as given
/// (sorted) and compares by its description.
#[test]
fn a_users_topology_is_checked_and_used() {
    use hpsoga::islands::MigrationGraph;
    #[derive(Debug)]
    struct Lists(Vec<Vec<usize>>);
    impl MigrationGraph for Lists {
        fn senders(&self, _: usize, _: u64) -> hpsoga::Result<Vec<Vec<usize>>> {
            Ok(self.0.clone())
        }
    }
    let options = || RunOptions::new(Termination::new().max_iterations(10), 1);
    let m = Migration::new(5, 2).unwrap();
    let build = |lists: Vec<Vec<usize>>| Archipelago::new(mixed(10), Lists(lists), m, options());
    for (lists, word) in [
        (vec![vec![1]; 3], "3 sender lists for 4 islands"),
        (
            vec![vec![1], vec![1], vec![0], vec![0]],
            "island 1 of 4 receiving from island 1",
        ),
        (
            vec![vec![1], vec![4], vec![0], vec![0]],
            "receiving from island 4",
        ),
        (
            vec![vec![1, 2, 1], vec![0], vec![0], vec![0]],
            "receiving twice",
        ),
    ] {
        let e = build(lists).unwrap_err().to_string();
        assert!(e.contains(word), "{e}");
    }
    let islands = build(vec![vec![3, 1], vec![0], vec![0], vec![2]]).unwrap();
    assert_eq!(islands.senders()[0], vec![1, 3]);
    assert_eq!(
        islands.topology().description(),
        "Lists([[3, 1], [0], [0], [2]])"
    );
    let report = islands
        .minimize(&Sphere::new(3).unwrap(), &mut NoObserver)
        .unwrap();
    assert!(report.migrations > 0);
}

/// Ranks started with another seed, population, number of islands or
/// problem are refused on every rank with the same error, naming the
/// first rank and setting that differ, before any evaluation.
#[test]
fn ranks_started_with_other_settings_are_refused_on_every_rank_naming_the_setting() {
    let problem = Rastrigin::new(4).unwrap();
    let make = |islands: usize, population: usize, seed: u64| {
        let options = RunOptions::new(Termination::new().max_iterations(20), seed);
        let engines = vec![AnyEngine::from(Pso::new().population(population)); islands];
        Archipelago::new(
            engines,
            MigrationTopology::Ring,
            Migration::new(5, 1).unwrap(),
            options,
        )
        .unwrap()
    };
    let base = make(4, 8, 1);
    let cases: [(Archipelago<AnyEngine>, &str); 3] = [
        (make(4, 8, 2), "seed"),
        (make(4, 9, 1), "engine of island 0"),
        (make(2, 8, 1), "number of islands"),
    ];
    for (other, part) in &cases {
        let results = on_ranks(2, |t| {
            let mine = if t.rank() == 1 { other } else { &base };
            mine.minimize_on(&problem, &mut NoObserver, t)
        });
        for r in results {
            match r {
                Err(Error::RanksDisagree { rank: 1, part: p }) => assert_eq!(&p, part),
                other => panic!("expected a refusal naming {part}, got {other:?}"),
            }
        }
    }
    // Another problem of the same bounds on rank 1.
    let sphere = Sphere::new(4).unwrap();
    let results = on_ranks(2, |t| {
        let p: &dyn Problem = if t.rank() == 1 { &sphere } else { &problem };
        base.minimize_on(p, &mut NoObserver, t)
    });
    for r in results {
        assert!(
            matches!(&r, Err(Error::RanksDisagree { part, .. }) if part == "problem kind"),
            "{r:?}"
        );
    }
    // The same settings run.
    for r in on_ranks(2, |t| base.minimize_on(&problem, &mut NoObserver, t)) {
        assert!(r.is_ok());
    }
}
