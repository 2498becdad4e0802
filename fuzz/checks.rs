//! What each fuzz target checks, shared by the targets (`fuzz_targets/`)
//! and by `tests/fuzz_regressions.rs`, which runs every input kept in
//! `fuzz/regressions/` under `cargo test`. Each function panics only when
//! the crate breaks a promise: a panic in the crate itself, a result out of
//! bounds, a NaN where a number was promised, a round trip that is not
//! exact.

use hpsoga::formation::{FormationProblem, PointMassAircraft, Scenario};
use hpsoga::operators::Repair;
use hpsoga::study::Solution;
use hpsoga::testfns::{Rastrigin, Sphere};
use hpsoga::{
    Bounds, Cmaes, De, Ga, GeneticStep, Hpsoga, Lshade, NoObserver, Optimizer, Problem, Pso,
    Ranking, RunOptions, SwarmMove, Termination,
};

/// Reads `data` as little-endian numbers, zero past its end.
struct Bytes<'a>(&'a [u8]);

impl Bytes<'_> {
    fn u64(&mut self) -> u64 {
        let mut b = [0u8; 8];
        let n = self.0.len().min(8);
        b[..n].copy_from_slice(&self.0[..n]);
        self.0 = &self.0[n..];
        u64::from_le_bytes(b)
    }
    fn f64(&mut self) -> f64 {
        f64::from_bits(self.u64())
    }
    fn small(&mut self, below: u64) -> usize {
        (self.u64() % below) as usize
    }
}

/// A scenario file: never a panic; one that reads holds no start, slot or
/// distance beyond `MAX_DISTANCE`, writes back and reads back equal; a
/// small one evaluates its midpoint to a finite evaluation.
pub fn scenario_toml(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(s) = Scenario::from_toml_str(text) else {
        return;
    };
    // Nothing read that a flight could not be simulated from.
    let far = |v: f64| v.is_nan() || v.abs() > hpsoga::formation::MAX_DISTANCE;
    for (x, slot) in s.initial_states().iter().zip(s.slots()) {
        assert!(!x.iter().skip(3).any(|&v| far(v)), "a start at {x:?}");
        assert!(!slot.iter().any(|&v| far(v)), "a slot at {slot:?}");
    }
    assert!(!far(s.communication_distance()));
    if let Ok(t) = s.to_toml_string() {
        assert_eq!(Scenario::from_toml_str(&t).expect("reads back"), s);
    }
    if s.intervals() * s.substeps() * s.vehicle_count() <= 20_000 {
        let problem = FormationProblem::new(s).expect("a scenario makes a problem");
        let b = problem.bounds();
        let mid: Vec<f64> = b
            .lower()
            .iter()
            .zip(b.upper())
            .map(|(l, u)| l + 0.5 * (u - l))
            .collect();
        let e = problem.evaluate(&mid).expect("the midpoint is in bounds");
        assert!(e.objective.is_finite() && e.violation.is_finite(), "{e:?}");
    }
}

/// A solution file: never a panic; one that reads writes back and reads
/// back equal, and its decision is either in the reference problem's box
/// or refused.
pub fn solution_json(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(s) = Solution::from_json_str(text) else {
        return;
    };
    if let Ok(t) = s.to_json_string() {
        assert_eq!(Solution::from_json_str(&t).expect("reads back"), s);
    }
    let problem: FormationProblem<PointMassAircraft, 6, 3> =
        FormationProblem::new(Scenario::duan2013()).expect("the reference problem");
    if let Ok(x) = s.decision_in(&problem) {
        problem
            .check_decision(&x)
            .expect("decision_in keeps the box");
    }
}

/// The repair operators on any box `Bounds` accepts: the result is finite
/// and inside it, for every value, NaN and infinities included.
pub fn repair(data: &[u8]) {
    let mut b = Bytes(data);
    let (x, lo, hi) = (b.f64(), b.f64(), b.f64());
    if Bounds::new(vec![lo], vec![hi]).is_err() {
        return;
    }
    for r in [Repair::Clamp, Repair::Reflect] {
        let y = r.apply(x, lo, hi);
        assert!(
            y.is_finite() && lo <= y && y <= hi,
            "{r:?}.apply({x}, {lo}, {hi}) = {y}"
        );
    }
}

/// An engine with settings drawn from `data`, hostile ones included, on a
/// test function: settings it refuses come back as errors; a run it
/// accepts stays within its budget and its box, and its best is finite.
pub fn engines(data: &[u8]) {
    let mut b = Bytes(data);
    let dim = 1 + b.small(8);
    let problem: Box<dyn Problem> = match b.small(2) {
        0 => Box::new(Sphere::new(dim).expect("a dimension of at least 1")),
        _ => Box::new(Rastrigin::new(dim).expect("a dimension of at least 1")),
    };
    let population = b.small(40);
    let swarm = SwarmMove::new().c1(b.f64()).c2(b.f64());
    let genetic = GeneticStep::new()
        .crossover_probability(b.f64())
        .mutation_probability(b.f64());
    let engine: Box<dyn Optimizer> = match b.small(6) {
        0 => Box::new(Pso::new().population(population).swarm(swarm)),
        1 => Box::new(Ga::new().population(population).genetic(genetic)),
        2 => Box::new(
            Hpsoga::new()
                .population(population)
                .hybrid_probability(b.f64())
                .swarm(swarm)
                .genetic(genetic),
        ),
        3 => Box::new(De::new().population(population)),
        4 => Box::new(Lshade::new(dim).population(population)),
        _ => Box::new(Cmaes::new(dim).population(population)),
    };
    let budget = b.u64() % 3000;
    let ranking = if b.small(2) == 0 {
        Ranking::Penalty
    } else {
        Ranking::Feasibility
    };
    let options =
        RunOptions::new(Termination::new().max_evaluations(budget), b.u64()).ranking(ranking);
    let Ok(report) = engine.minimize_with(problem.as_ref(), &options, &mut NoObserver) else {
        return;
    };
    assert!(
        report.evaluations <= budget,
        "{} > {budget}",
        report.evaluations
    );
    let bounds = problem.bounds();
    for (i, x) in report.best_point.iter().enumerate() {
        assert!(
            bounds.lower()[i] <= *x && *x <= bounds.upper()[i],
            "best point out of bounds"
        );
    }
    assert!(report.best.objective.is_finite(), "{:?}", report.best);
}

/// An archipelago with settings drawn from `data`, hostile ones included
/// (no island, thousands, a degree that cannot be, more migrants than
/// members): refused settings come back as errors; an accepted one stays
/// within every island's budget and the box, its best is finite and is the
/// best of its islands, and the same seed gives the same report.
pub fn islands(data: &[u8]) {
    use hpsoga::AnyEngine;
    use hpsoga::islands::{Archipelago, Migration, MigrationTopology};
    let mut b = Bytes(data);
    let dim = 1 + b.small(6);
    let problem = Rastrigin::new(dim).expect("a dimension of at least 1");
    let count = match b.small(8) {
        0 => b.small(5000),
        _ => b.small(7),
    };
    let engines: Vec<AnyEngine> = (0..count)
        .map(|_| {
            let population = b.small(12);
            match b.small(6) {
                0 => Pso::new().population(population).into(),
                1 => Ga::new().population(population).into(),
                2 => Hpsoga::new().population(population).into(),
                3 => De::new().population(population).into(),
                4 => Lshade::jso(dim).population(population).into(),
                _ => Cmaes::new(dim).population(population).into(),
            }
        })
        .collect();
    let topology = match b.small(3) {
        0 => MigrationTopology::Ring,
        1 => MigrationTopology::Full,
        _ => MigrationTopology::RandomRegular {
            degree: b.small(10),
        },
    };
    let Ok(migration) = Migration::new(b.small(12), b.small(6)) else {
        return;
    };
    let budget = b.u64() % 400;
    let options = RunOptions::new(Termination::new().max_evaluations(budget), b.u64());
    let Ok(islands) = Archipelago::new(engines, topology, migration, options) else {
        return;
    };
    let Ok(report) = islands.minimize(&problem, &mut NoObserver) else {
        return;
    };
    assert!(report.evaluations <= budget * count as u64);
    assert!(
        problem.bounds().contains(&report.best_point),
        "best out of bounds"
    );
    assert!(report.best.objective.is_finite(), "{:?}", report.best);
    let best = (report.islands.iter().map(|s| s.best.objective)).fold(f64::INFINITY, f64::min);
    assert_eq!(report.best.objective, best);
    let again = islands
        .minimize(&problem, &mut NoObserver)
        .expect("it ran once");
    assert!(
        report.same_outcome(&again),
        "the same seed gave another report"
    );
}

/// A checkpoint payload behind a header whose checksum is recomputed, as a
/// forger would: read back for one of the four engines, it is refused or
/// becomes a run that goes on to the end within its bounds, never a panic.
pub fn checkpoint(data: &[u8]) {
    let Some((&which, payload)) = data.split_first() else {
        return;
    };
    let bytes = checkpoint_file(payload);
    let (sphere, options) = checkpoint_problem();
    let Ok(mut run) = hpsoga::Run::from_checkpoint_bytes(
        checkpoint_engine(which),
        sphere.bounds(),
        &options,
        &bytes,
    ) else {
        return;
    };
    let Ok(report) = run.minimize(&sphere, &mut NoObserver) else {
        return;
    };
    if !report.best_point.is_empty() {
        assert!(
            sphere.bounds().contains(&report.best_point),
            "best out of bounds"
        );
    }
}

/// The engine the checkpoint target resumes for a first byte of `which`.
pub fn checkpoint_engine(which: u8) -> hpsoga::AnyEngine {
    match which % 6 {
        0 => Pso::new().population(6).into(),
        1 => Ga::new().population(6).into(),
        2 => Hpsoga::new().population(6).into(),
        3 => De::new().population(6).into(),
        4 => Lshade::new(3).population(6).into(),
        _ => Cmaes::new(3).population(6).into(),
    }
}

/// The problem and options the checkpoint target resumes with.
pub fn checkpoint_problem() -> (Sphere, RunOptions) {
    let sphere = Sphere::new(3).expect("a dimension of at least 1");
    (
        sphere,
        RunOptions::new(Termination::new().max_iterations(20), 4),
    )
}

/// A checkpoint file around `payload`, its header and checksum made as a
/// forger would: magic, format 8, length, FNV-1a 64.
pub fn checkpoint_file(payload: &[u8]) -> Vec<u8> {
    let mut bytes = b"HPSOGA-C".to_vec();
    bytes.extend_from_slice(&8u32.to_le_bytes());
    bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    let checksum = payload.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    bytes.extend_from_slice(&checksum.to_le_bytes());
    bytes.extend_from_slice(payload);
    bytes
}
