//! How the formation problem and the default preset grow with the fleet:
//! `Scenario::line_to_wedge(n)` (a line abreast into a wedge) for each
//! size, solved by one engine over several seeds.
//!
//! ```sh
//! cargo run --release --example fleet_sizes                       # 5, 10, 20, 40 aircraft, 3 seeds
//! cargo run --release --example fleet_sizes -- --sizes 5,10 --seeds 10
//! ```
//!
//! Prints a Markdown table: the size of each problem, how many seeds gave a
//! solution, the median T, and the median wall time of a run. What one
//! evaluation costs at each size is measured by `cargo bench --bench
//! formation -- fleet`.

use std::time::Instant;

use clap::Parser;
use hpsoga::formation::Scenario;
use hpsoga::study::{Algorithm, Preset, Solution};
use hpsoga::{Error, NoObserver, Problem};

#[derive(Debug, Parser)]
#[command(about = "The default preset on line-abreast-to-wedge fleets of several sizes")]
struct Args {
    /// Fleet sizes, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "5,10,20,40")]
    sizes: Vec<usize>,
    /// Seeds per size, from --seed.
    #[arg(long, default_value_t = 3)]
    seeds: u64,
    /// First seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Replace the preset's local solver: slsqp, cobyla or ipopt (a build
    /// with the `ipopt` feature).
    #[arg(long)]
    local: Option<String>,
    /// The local solver's gradients from the problem's exact derivatives, each call
    /// counted as this many evaluations; without it, forward differences.
    #[arg(long, value_name = "COST")]
    exact_derivatives: Option<u64>,
    /// Engine: HPSOGA, PSO, GA or DE.
    #[arg(long, default_value = "HPSOGA")]
    algorithm: String,
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    }
}

fn main() -> Result<(), Error> {
    let args = Args::parse();
    let algorithm: Algorithm = args.algorithm.parse()?;
    let mut preset = Preset::memetic();
    if let Some(solver) = args.local.as_deref() {
        preset = preset.with_local(Some(solver.parse()?));
    }
    if let Some(cost) = args.exact_derivatives {
        preset.local = preset.local.map(|l| l.exact_derivatives(Some(cost)));
        preset.local.as_ref().map_or(Ok(()), |l| l.validate())?;
    }
    println!(
        "| aircraft | pairs | decision | constraint rows | solutions | median T (s) | T range (s) | median wall (s) |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for &n in &args.sizes {
        let problem = preset.problem(Scenario::line_to_wedge(n)?)?;
        let rows = problem.constraint_counts().total();
        let (mut times, mut walls) = (Vec::new(), Vec::new());
        for seed in args.seed..args.seed + args.seeds {
            let start = Instant::now();
            let report = preset.solve(algorithm, &problem, seed, &mut NoObserver)?;
            let wall = start.elapsed().as_secs_f64();
            let s = Solution::new(&problem, algorithm.name(), seed, &report)?;
            eprintln!(
                "{n} aircraft, seed {seed}: {} T = {:.2} s, RMS {:.1} m, {wall:.1} s",
                if s.assessment.is_solution {
                    "solution"
                } else {
                    "no solution"
                },
                s.assessment.terminal_time_s,
                s.assessment.rms_slot_error_m
            );
            walls.push(wall);
            if s.assessment.is_solution {
                times.push(s.assessment.terminal_time_s);
            }
        }
        let range = if times.is_empty() {
            "-".to_string()
        } else {
            let lo = times.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = times.iter().copied().fold(0.0, f64::max);
            format!("{lo:.2} to {hi:.2}")
        };
        println!(
            "| {n} | {} | {} | {rows} | {}/{} | {:.2} | {range} | {:.1} |",
            n * (n - 1) / 2,
            problem.dimension(),
            times.len(),
            args.seeds,
            median(times.clone()),
            median(walls)
        );
    }
    Ok(())
}
