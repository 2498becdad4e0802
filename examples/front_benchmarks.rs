//! NSGA-II on ZDT1-4, ZDT6, DTLZ1 and DTLZ2 over seeds, beside pymoo's
//! NSGA-II on the same problems, budget and seeds: a Markdown table of
//! hypervolume, IGD and IGD+.
//!
//! ```sh
//! /tmp/peers/bin/python benches/reference/peers_front.py > /tmp/fronts-pymoo.json
//! cargo run --release --example front_benchmarks -- --peers /tmp/fronts-pymoo.json
//! cargo run --release --example front_benchmarks -- --problems ZDT4 --evals 50000
//! ```
//!
//! Both libraries are measured by this crate's indicators on their final
//! non-dominated population (what pymoo returns as `res.F`), from the same
//! reference points (1.1 times each front's nadir: (1.1, 1.1) for ZDT,
//! 0.55 and 1.1 in each objective for DTLZ1 and DTLZ2; points beyond it
//! left out, as pymoo does) and against the same reference fronts (1,000
//! points evenly spaced along each ZDT front, the 496 points of the
//! 30-partition simplex lattice for DTLZ). pymoo's own hypervolume of its
//! fronts is compared with the crate's, as a check of the indicator.
//! Seeds run side by side on rayon's threads, each run on one thread.

use std::process::ExitCode;
use std::time::Instant;

#[path = "shared/median.rs"]
mod median;
use median::median;

use clap::Parser;
use hpsoga::multi::{
    FrontIslands, FrontMigration, FrontOptions, FrontRun, Hypervolume, MultiProblem, Nsga2, Nsga3,
    Truncation, igd, igd_plus,
};
use hpsoga::testfns::{Dtlz, Zdt};
use hpsoga::{NoObserver, Parallelism, Termination};
use rayon::prelude::*;

#[derive(Parser)]
#[command(about = "NSGA-II on the ZDT and DTLZ problems, beside pymoo")]
struct Args {
    /// Evaluations a run.
    #[arg(long, default_value_t = 25_000)]
    evals: u64,
    /// Seeds 1 to this.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..))]
    seeds: u64,
    /// Population.
    #[arg(long, default_value_t = 100)]
    population: usize,
    /// Comma-separated problems (ZDT1, ..., DTLZ2); all by default.
    #[arg(long, value_delimiter = ',')]
    problems: Vec<String>,
    /// pymoo's fronts, as written by benches/reference/peers_front.py.
    #[arg(long)]
    peers: Option<std::path::PathBuf>,
    /// NSGA-II on this many islands (`FrontIslands`: the population and
    /// the budget split between them, 4 members migrating along a ring
    /// every 10 iterations); 1: one run.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..64))]
    islands: u64,
    /// NSGA-III instead of NSGA-II (its population set by its directions).
    #[arg(long)]
    nsga3: bool,
    /// How NSGA-II cuts its last front.
    #[arg(long, value_enum, default_value_t = Cut::Neighbours)]
    truncation: Cut,
}

/// `Truncation`, as the command line names it.
#[derive(Clone, Copy, clap::ValueEnum)]
enum Cut {
    /// Deb et al. 2002: one crowding-distance cut.
    Crowding,
    /// Kukkonen and Deb 2006: drop the most crowded, recompute, again.
    Pruning,
    /// Kukkonen and Deb 2006: by the distances to the M nearest neighbours.
    Neighbours,
}

impl From<Cut> for Truncation {
    fn from(cut: Cut) -> Truncation {
        match cut {
            Cut::Crowding => Truncation::Crowding,
            Cut::Pruning => Truncation::Pruning,
            Cut::Neighbours => Truncation::Neighbours,
        }
    }
}

struct Case {
    name: String,
    problem: Box<dyn MultiProblem>,
    reference_point: Vec<f64>,
    reference_front: Vec<f64>,
}

fn cases() -> Vec<Case> {
    let mut out: Vec<Case> = Zdt::all()
        .into_iter()
        .map(|z| Case {
            name: z.name(),
            reference_point: vec![1.1, 1.1],
            reference_front: z.pareto_front(1000),
            problem: Box::new(z),
        })
        .collect();
    for (number, nadir) in [(1u8, 0.5), (2, 1.0)] {
        let d = Dtlz::new(number, 3).expect("DTLZ1 and DTLZ2 in 3 objectives exist");
        out.push(Case {
            name: d.name(),
            reference_point: vec![1.1 * nadir; 3],
            reference_front: d.pareto_front(30),
            problem: Box::new(d),
        });
    }
    out
}

/// Hypervolume, IGD and IGD+ of one front.
fn score(case: &Case, front: &[f64]) -> Result<[f64; 3], hpsoga::Error> {
    let m = case.reference_point.len();
    let hv = Hypervolume::new(case.reference_point.clone())?.compute_bounded(front);
    Ok([
        hv,
        igd(front, &case.reference_front, m)?,
        igd_plus(front, &case.reference_front, m)?,
    ])
}

fn summary(values: &mut [f64], digits: usize) -> String {
    values.sort_by(f64::total_cmp);
    format!(
        "{:.digits$} ({:.digits$}-{:.digits$})",
        median(values),
        values[0],
        values[values.len() - 1]
    )
}

fn column(rows: &[[f64; 3]], k: usize) -> Vec<f64> {
    rows.iter().map(|r| r[k]).collect()
}

fn run() -> Result<(), String> {
    let args = Args::parse();
    let peers: Option<serde_json::Value> = match &args.peers {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            Some(serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?)
        }
        None => None,
    };
    let chosen: Vec<Case> = cases()
        .into_iter()
        .filter(|c| {
            args.problems.is_empty()
                || args
                    .problems
                    .iter()
                    .any(|p| p.eq_ignore_ascii_case(&c.name))
        })
        .collect();
    if chosen.is_empty() {
        return Err(format!(
            "no problem is named {:?}: the problems are ZDT1, ZDT2, ZDT3, ZDT4, ZDT6, DTLZ1 and DTLZ2",
            args.problems
        ));
    }
    let engine = if args.nsga3 {
        "NSGA-III (Das-Dennis directions, 100 members in two objectives, 92 in three)".to_string()
    } else {
        format!(
            "NSGA-II ({:?} truncation), population {}",
            Truncation::from(args.truncation),
            args.population
        )
    };
    println!(
        "{engine}, {} evaluations, seeds 1-{}: median (smallest-largest)\n",
        args.evals, args.seeds
    );
    println!(
        "| problem | hypervolume, hpsoga | hypervolume, pymoo | IGD, hpsoga | IGD, pymoo | IGD+, hpsoga | IGD+, pymoo | front points | evaluations/s |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    let mut indicator_gap = 0.0f64;
    let mut better = 0;
    for case in &chosen {
        let start = Instant::now();
        let runs: Vec<Result<(Vec<f64>, f64), hpsoga::Error>> = (1..=args.seeds)
            .into_par_iter()
            .map(|seed| {
                let options =
                    FrontOptions::new(Termination::new().max_evaluations(args.evals), seed)
                        .parallelism(Parallelism::Serial);
                let (bounds, m) = (case.problem.bounds(), case.problem.objective_count());
                let report = if args.nsga3 {
                    // Das-Dennis directions: 99 partitions in two
                    // objectives (100), 12 in three (91, 92 members).
                    let engine = Nsga3::new(m, if m == 2 { 99 } else { 12 })?;
                    FrontRun::new(engine, bounds, m, options)?
                        .run(case.problem.as_ref(), &mut NoObserver)?
                } else if args.islands > 1 {
                    // The population split over the islands, the budget
                    // too; the final front is the islands' together.
                    let engine = Nsga2::new()
                        .population(args.population / args.islands as usize)
                        .truncation(args.truncation.into());
                    let each = FrontOptions::new(
                        Termination::new().max_evaluations(args.evals / args.islands),
                        seed,
                    );
                    let mut islands = FrontIslands::new(
                        vec![engine; args.islands as usize],
                        case.problem.as_ref(),
                        each,
                        FrontMigration::new(10, 4)?,
                    )?;
                    let report = islands.run(case.problem.as_ref())?;
                    let mut all = report.islands[0].population.clone();
                    for island in &report.islands[1..] {
                        let p = &island.population;
                        for i in 0..p.len() {
                            all.push(p.point(i), p.objectives_of(i), p.violations()[i]);
                        }
                    }
                    let mut first = report.islands[0].clone();
                    first.population = all;
                    first
                } else {
                    let engine = Nsga2::new()
                        .population(args.population)
                        .truncation(args.truncation.into());
                    FrontRun::new(engine, bounds, m, options)?
                        .run(case.problem.as_ref(), &mut NoObserver)?
                };
                let front = report.population.nondominated();
                Ok((front.objectives().to_vec(), front.len() as f64))
            })
            .collect();
        let wall = start.elapsed().as_secs_f64();
        let mut ours = Vec::new();
        let mut sizes = Vec::new();
        for r in runs {
            let (front, size) = r.map_err(|e| e.to_string())?;
            ours.push(score(case, &front).map_err(|e| e.to_string())?);
            sizes.push(size);
        }
        let mut theirs = Vec::new();
        if let Some(entry) = peers.as_ref().and_then(|p| p["problems"].get(&case.name)) {
            let fronts = entry["fronts"].as_array().ok_or("peers file: no fronts")?;
            for (k, f) in fronts.iter().enumerate() {
                let flat: Vec<f64> = f
                    .as_array()
                    .into_iter()
                    .flatten()
                    .flat_map(|row| {
                        row.as_array()
                            .into_iter()
                            .flatten()
                            .filter_map(|v| v.as_f64())
                    })
                    .collect();
                let s = score(case, &flat).map_err(|e| e.to_string())?;
                if let Some(hv) = entry["pymoo_hypervolume"][k].as_f64() {
                    indicator_gap = indicator_gap.max((hv - s[0]).abs());
                }
                theirs.push(s);
            }
        }
        let peer = |k: usize, digits: usize| {
            if theirs.is_empty() {
                "-".to_string()
            } else {
                summary(&mut column(&theirs, k), digits)
            }
        };
        if !theirs.is_empty() {
            let mut a = column(&ours, 0);
            let mut b = column(&theirs, 0);
            a.sort_by(f64::total_cmp);
            b.sort_by(f64::total_cmp);
            if median(&a) >= median(&b) {
                better += 1;
            }
        }
        println!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {:.0} |",
            case.name,
            summary(&mut column(&ours, 0), 4),
            peer(0, 4),
            summary(&mut column(&ours, 1), 4),
            peer(1, 4),
            summary(&mut column(&ours, 2), 4),
            peer(2, 4),
            median(&{
                sizes.sort_by(f64::total_cmp);
                sizes
            }),
            (args.evals * args.seeds) as f64 / wall,
        );
    }
    if peers.is_some() {
        println!(
            "\nhpsoga's median hypervolume at least pymoo's on {better} of {} problems; \
             the crate's hypervolume of pymoo's fronts within {indicator_gap:.1e} of pymoo's own.",
            chosen.len()
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("front_benchmarks: {e}");
            ExitCode::from(2)
        }
    }
}
