//! What one evaluation of the reference scenario costs, one decision at a
//! time and in batches of SIMD lanes, on one thread.
//!
//! ```sh
//! cargo run --release --example formation_throughput
//! cargo run --release --example formation_throughput -- --simd avx2 --seconds 5
//! cargo run --release --example formation_throughput -- --all-simd
//! ```
//!
//! The decisions fly the whole manoeuvre (10 intervals of 20 RK4 steps for
//! 5 aircraft: 4,000 right-hand sides each), so that no evaluation ends
//! early. The table's `batch` rows evaluate a population of 64 through
//! `Problem::evaluate_batch`, as the engines do.

use std::hint::black_box;
use std::time::{Duration, Instant};

use clap::Parser;
use hpsoga::formation::{FormationProblem, Scenario};
use hpsoga::lanes::Simd;
use hpsoga::{Evaluation, EvaluationResult, Problem};

#[path = "shared/flights.rs"]
mod flights;

#[derive(Parser)]
#[command(about = "Evaluations per second of the reference scenario, single and batched")]
struct Args {
    /// Instruction set of the batch rows: portable, avx2 or avx512
    /// (default: the fastest this CPU has).
    #[arg(long)]
    simd: Option<Simd>,
    /// One batch row per instruction set this CPU has.
    #[arg(long)]
    all_simd: bool,
    /// Seconds all rows run for together.
    #[arg(long, default_value_t = 2.0)]
    seconds: f64,
    /// Write the scenario, the decisions and their evaluations to this
    /// file, for an implementation elsewhere to check itself against and
    /// time (`benches/reference/formation.c`).
    #[arg(long)]
    dump: Option<std::path::PathBuf>,
}

const POPULATION: usize = 64;

fn main() -> Result<(), hpsoga::Error> {
    let args = Args::parse();
    if !(args.seconds.is_finite() && args.seconds > 0.0) {
        eprintln!("error: --seconds must be positive, got {}", args.seconds);
        std::process::exit(2);
    }
    let base = FormationProblem::new(Scenario::duan2013())?;
    let points = flights::full_flights(&base, POPULATION, 1);
    let dim = base.dimension();
    let budget = Duration::from_secs_f64(args.seconds);

    // Every decision flies to the end; single and batch agree bit for bit.
    let singles: Vec<Evaluation> = points
        .chunks(dim)
        .map(|x| base.evaluate(x))
        .collect::<Result<_, _>>()
        .expect("the reference scenario evaluates");
    let stopped = points
        .chunks(dim)
        .filter(|x| {
            base.assess(x)
                .map(|a| a.violations.aborted_at.is_some())
                .unwrap_or(true)
        })
        .count();

    if let Some(path) = &args.dump
        && let Err(e) = std::fs::write(path, dump(&base, &points, &singles))
    {
        eprintln!("error: cannot write {}: {e}", path.display());
        std::process::exit(1);
    }

    let levels = if args.all_simd {
        Simd::available()
    } else {
        vec![args.simd.unwrap_or_else(Simd::detected)]
    };
    let mut problems = Vec::new();
    for &simd in &levels {
        let problem = FormationProblem::new(Scenario::duan2013())?.with_simd(simd)?;
        let mut out: Vec<EvaluationResult> = vec![Ok(Evaluation::WORST); POPULATION];
        problem.evaluate_batch(&points, &mut out);
        let same = out
            .iter()
            .zip(&singles)
            .all(|(b, s)| b.as_ref().is_ok_and(|b| same_bits(b, s)));
        assert!(same, "batch ({simd}) and single evaluations differ");
        problems.push((simd, problem, out));
    }

    // The rows take turns, a round at a time, so that a change in the
    // machine's load (it is shared) falls on all of them alike; each row
    // reports its median round and the spread of the middle half.
    let rounds = ROUNDS;
    let mut single = Vec::with_capacity(rounds);
    let mut batch: Vec<Vec<(usize, f64)>> = vec![Vec::with_capacity(rounds); problems.len()];
    let per_round = budget / (rounds as u32 * (1 + problems.len() as u32));
    for _ in 0..rounds {
        single.push(time_for(per_round, || {
            for x in points.chunks(dim) {
                black_box(base.evaluate(black_box(x)).ok());
            }
            POPULATION
        }));
        for ((_, problem, out), times) in problems.iter_mut().zip(&mut batch) {
            times.push(time_for(per_round, || {
                problem.evaluate_batch(black_box(&points), out);
                POPULATION
            }));
        }
    }
    println!("cpu: fastest instruction set {}", Simd::detected());
    println!(
        "decisions: {POPULATION}, {stopped} stopping early; one thread; median of {rounds} interleaved rounds (interquartile range)"
    );
    println!("mode | evaluations | us_per_eval | evals_per_s");
    print_row("single", &mut single);
    for ((simd, _, _), times) in problems.iter().zip(&mut batch) {
        let label = if args.all_simd {
            format!("batch-{simd}")
        } else {
            "batch".to_owned()
        };
        print_row(&label, times);
    }
    Ok(())
}

/// The text `benches/reference/formation.c` reads: the scenario's sizes and
/// constants, each aircraft's initial state and slot, then each decision
/// with the objective and violation this crate gives it.
fn dump(
    problem: &hpsoga::formation::AircraftFormation,
    points: &[f64],
    evaluations: &[Evaluation],
) -> String {
    use std::fmt::Write;
    let sc = problem.scenario();
    let p = sc.vehicles()[0].params();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{} {} {} {} {:e} {:e} {:e}",
        sc.vehicle_count(),
        sc.intervals(),
        sc.substeps(),
        sc.centre(),
        sc.safety_distance(),
        sc.communication_distance(),
        sc.solution_tolerance()
    );
    let _ = writeln!(
        s,
        "{:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e}",
        p.gravity,
        p.mass,
        p.wing_area,
        p.air_density,
        p.zero_lift_drag,
        p.induced_drag,
        p.speed.0,
        p.speed.1,
        p.max_flight_path
    );
    for (x0, slot) in sc.initial_states().iter().zip(sc.slots()) {
        let values: Vec<String> = x0
            .iter()
            .chain(slot.iter())
            .map(|v| format!("{v:e}"))
            .collect();
        let _ = writeln!(s, "{}", values.join(" "));
    }
    let _ = writeln!(s, "{}", evaluations.len());
    for (x, e) in points.chunks(problem.dimension()).zip(evaluations) {
        let values: Vec<String> = x
            .iter()
            .chain([&e.objective, &e.violation])
            .map(|v| format!("{v:e}"))
            .collect();
        let _ = writeln!(s, "{}", values.join(" "));
    }
    s
}

fn same_bits(a: &Evaluation, b: &Evaluation) -> bool {
    a.objective.to_bits() == b.objective.to_bits() && a.violation.to_bits() == b.violation.to_bits()
}

/// Rounds per row.
const ROUNDS: usize = 15;

/// Runs `f` (which returns how many evaluations it did) until `budget` has
/// passed, after one warm-up call; returns the evaluations and seconds.
fn time_for(budget: Duration, mut f: impl FnMut() -> usize) -> (usize, f64) {
    f();
    let start = Instant::now();
    let mut n = 0;
    while start.elapsed() < budget {
        n += f();
    }
    (n, start.elapsed().as_secs_f64())
}

/// Prints a row: all evaluations, and the median and interquartile range
/// of the rounds' microseconds per evaluation.
fn print_row(mode: &str, rounds: &mut [(usize, f64)]) {
    let evaluations: usize = rounds.iter().map(|r| r.0).sum();
    let mut per: Vec<f64> = rounds.iter().map(|&(n, s)| s / n as f64 * 1e6).collect();
    per.sort_by(f64::total_cmp);
    let q = |f: f64| per[((per.len() - 1) as f64 * f).round() as usize];
    println!(
        "{mode} | {evaluations} | {:.2} ({:.2}-{:.2}) | {:.0}",
        q(0.5),
        q(0.25),
        q(0.75),
        1e6 / q(0.5)
    );
}
