//! The paper's experiment (Section VI): HPSOGA against PSO (and a GA) on the
//! reference scenario, with the figures the paper shows, and statistics
//! over many seeds that it does not give.
//!
//! ```sh
//! cargo run --release --example paper_reconfiguration                # one seed, figures in results/
//! cargo run --release --example paper_reconfiguration -- --seeds 20  # statistics over 20 seeds
//! cargo run --release --example paper_reconfiguration -- --help
//! cargo run --release --example paper_reconfiguration -- --checkpoint-every 10   # killable ...
//! cargo run --release --example paper_reconfiguration -- --checkpoint-every 10 --resume  # ... and resumable
//! ```
//!
//! Progress goes to stderr, the tables to stdout, files under `--out`.

mod figures;
mod output;
mod presets;
mod scenario_file;
mod statistics;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Mutex;
use std::time::Instant;

use clap::{Parser, ValueEnum};
use hpsoga::formation::{AircraftFormation, FormationProblem, PointMassAircraft, Scenario};
use hpsoga::{
    Checkpointing, Control, Engine, NoObserver, Optimizer, Parallelism, Problem, Progress, Ranking,
    Report, Run, RunOptions, Termination,
};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::json;

use output::Run as Outcome;
use presets::Preset;
use statistics::SeedResult;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum RankingArg {
    /// The paper's penalised sum, eq. (22).
    Penalty,
    /// Deb's feasibility rules.
    Feasibility,
}

#[derive(Debug, Parser)]
#[command(
    about = "Reproduce Duan et al. (2013): HPSOGA against PSO on the formation reconfiguration of Table 1"
)]
struct Args {
    /// Seed of the single run (or the first of --seeds).
    #[arg(long, default_value_t = 2013)]
    seed: u64,
    /// Run this many seeds of each algorithm and print statistics.
    #[arg(long)]
    seeds: Option<u64>,
    /// Folder for the results.
    #[arg(long, default_value = "results")]
    out: PathBuf,
    /// How evaluations compare (default: the preset's; the penalised sum
    /// for `paper` and `tuned`, Deb's rules for `memetic`).
    #[arg(long, value_enum)]
    ranking: Option<RankingArg>,
    /// Settings: `memetic` (tuned, then a local refinement: the settings
    /// that solve best), `tuned` (the same without refinement) or `paper`
    /// (Section VI's, literally).
    #[arg(long, default_value = "memetic", value_parser = ["memetic", "tuned", "paper"])]
    preset: String,
    /// Replace the preset's local stage: none, slsqp or cobyla.
    #[arg(long, value_parser = ["none", "slsqp", "cobyla"])]
    local: Option<String>,
    /// The share of each algorithm's budget the local stage gets, in (0, 1)
    /// (the preset's: 0.4).
    #[arg(long)]
    local_share: Option<f64>,
    /// Which hybrid HPSOGA is: the paper's with the preset's settings, or
    /// the library's default (`Hpsoga::new()`, a ring, Deb's operators on
    /// the personal bests, P rising to 1) with the preset's population.
    #[arg(long, default_value = "paper", value_parser = ["paper", "library"])]
    hybrid: String,
    /// A scenario from a TOML file (docs/scenario-format.md) instead of the
    /// reference one.
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Override the preset's iteration count.
    #[arg(long)]
    iterations: Option<usize>,
    /// Override the preset's population.
    #[arg(long)]
    population: Option<usize>,
    /// Write a checkpoint of each algorithm's run every K iterations (and
    /// at its end), to OUT/<algorithm>/checkpoint.bin.
    #[arg(long, value_name = "K")]
    checkpoint_every: Option<usize>,
    /// Continue each algorithm from its checkpoint under --out (finished
    /// ones end at once with their result); give the same other flags as
    /// the interrupted run.
    #[arg(long)]
    resume: bool,
    /// Run these algorithms (comma-separated: HPSOGA, PSO, GA, DE; the
    /// paper's experiment is the first three).
    #[arg(long, value_delimiter = ',', default_value = "HPSOGA,PSO,GA")]
    algorithms: Vec<String>,
}

const ALGORITHMS: [&str; 4] = ["HPSOGA", "PSO", "GA", "DE"];

/// One algorithm's run, from its checkpoint if `--resume` finds one, with
/// checkpoints if `--checkpoint-every` asks for them.
fn checkpointed<E>(
    engine: E,
    problem: &AircraftFormation,
    options: RunOptions,
    observer: &mut dyn hpsoga::Observer,
    args: &Args,
    path: &Path,
) -> Result<Report, Failure>
where
    E: Engine + Serialize + DeserializeOwned + PartialEq + std::fmt::Debug,
    E::State: Serialize + DeserializeOwned,
{
    let input = |e: hpsoga::Error| Failure::Input(e.to_string());
    let mut run = if args.resume && path.exists() {
        Run::resume(engine, problem.bounds(), &options, path).map_err(input)?
    } else {
        Run::new(engine, problem.bounds(), options).map_err(input)?
    };
    match args.checkpoint_every {
        Some(k) => {
            let every = Checkpointing::every(k, path).map_err(input)?;
            run.minimize_checkpointed(problem, observer, &every)
                .map_err(|e| Failure::Run(e.to_string()))
        }
        None => run
            .minimize(problem, observer)
            .map_err(|e| Failure::Run(e.to_string())),
    }
}

/// The algorithms `--algorithms` names, in the table's order.
fn chosen(args: &Args) -> Result<Vec<&'static str>, Failure> {
    for name in &args.algorithms {
        if !ALGORITHMS.contains(&name.as_str()) {
            return Err(Failure::Input(format!(
                "--algorithms: unknown algorithm {name} (expected HPSOGA, PSO, GA or DE)"
            )));
        }
    }
    Ok(ALGORITHMS
        .into_iter()
        .filter(|a| args.algorithms.iter().any(|n| n == a))
        .collect())
}

fn engine(name: &str, preset: &Preset) -> Box<dyn Optimizer + Sync> {
    match name {
        "HPSOGA" => Box::new(preset.hpsoga()),
        "PSO" => Box::new(preset.pso()),
        "GA" => Box::new(preset.ga()),
        _ => Box::new(preset.de()),
    }
}

fn main() -> ExitCode {
    let args = Args::parse();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Input(msg)) => {
            eprintln!("paper_reconfiguration: {msg}");
            ExitCode::from(2)
        }
        Err(Failure::Run(msg)) => {
            eprintln!("paper_reconfiguration: {msg}");
            ExitCode::FAILURE
        }
    }
}

enum Failure {
    /// Bad input from the user: exit status 2.
    Input(String),
    /// Anything else.
    Run(String),
}

fn io(e: impl std::fmt::Display) -> Failure {
    Failure::Run(e.to_string())
}

fn load_scenario(args: &Args) -> Result<(String, Scenario<PointMassAircraft, 6, 3>), Failure> {
    match &args.scenario {
        None => Ok(("duan2013".to_string(), Scenario::duan2013())),
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| Failure::Input(format!("cannot read {}: {e}", path.display())))?;
            scenario_file::parse(&text)
                .map_err(|e| Failure::Input(format!("{}: {e}", path.display())))
        }
    }
}

fn run(args: &Args) -> Result<(), Failure> {
    let mut preset =
        Preset::by_name(&args.preset).ok_or_else(|| Failure::Input("unknown preset".into()))?;
    if let Some(n) = args.iterations {
        preset.iterations = n;
    }
    if let Some(m) = args.population {
        preset.population = m;
    }
    preset.library_hybrid = args.hybrid == "library";
    if let Some(solver) = &args.local {
        preset = preset
            .with_local(solver)
            .ok_or_else(|| Failure::Input(format!("--local: unknown solver {solver}")))?;
    }
    if let Some(share) = args.local_share {
        if !(share > 0.0 && share < 1.0) {
            return Err(Failure::Input(format!(
                "--local-share: {share} is not a share in (0, 1)"
            )));
        }
        preset.local = preset.local.map(|l| l.budget_share(share));
    }
    let ranking = match args.ranking {
        Some(RankingArg::Penalty) => Ranking::Penalty,
        Some(RankingArg::Feasibility) => Ranking::Feasibility,
        None => preset.ranking,
    };
    let (scenario_name, scenario) = load_scenario(args)?;
    let problem = FormationProblem::new(scenario)
        .and_then(|p| p.with_penalties(preset.penalties))
        .and_then(|p| p.with_terminal_tolerance(preset.terminal_tolerance))
        .map_err(|e| Failure::Input(e.to_string()))?;
    std::fs::create_dir_all(&args.out).map_err(io)?;
    let settings = preset.to_json(ranking);
    println!("{}", preset.describe());
    match args.seeds {
        Some(0) => Err(Failure::Input("--seeds must be at least 1".into())),
        Some(k) => seeds(
            args,
            &preset,
            ranking,
            &problem,
            k,
            &scenario_name,
            &settings,
        ),
        None => single(args, &preset, ranking, &problem, &scenario_name, &settings),
    }
}

fn termination(preset: &Preset) -> Termination {
    Termination::new().max_evaluations(preset.budget())
}

/// The run's options: the preset's budget and local stage.
fn options(preset: &Preset, seed: u64, ranking: Ranking, parallelism: Parallelism) -> RunOptions {
    let options = RunOptions::new(termination(preset), seed)
        .ranking(ranking)
        .parallelism(parallelism);
    match &preset.local {
        Some(local) => options.local_search(local.clone()),
        None => options,
    }
}

fn single(
    args: &Args,
    preset: &Preset,
    ranking: Ranking,
    problem: &AircraftFormation,
    scenario_name: &str,
    settings: &serde_json::Value,
) -> Result<(), Failure> {
    let start = Instant::now();
    let mut runs = Vec::new();
    for name in chosen(args)? {
        let bar = ProgressBar::new(preset.iterations as u64);
        bar.set_style(
            ProgressStyle::with_template("{prefix:>7} [{bar:30}] {pos}/{len} it  {msg}")
                .map_err(io)?
                .progress_chars("=> "),
        );
        bar.set_prefix(name);
        let t0 = Instant::now();
        let mut observer = |p: &Progress| {
            bar.set_position(p.iteration as u64);
            bar.set_message(format!(
                "best {:.4e}  {:.0} evals/s",
                p.best.penalized(),
                p.evaluations as f64 / t0.elapsed().as_secs_f64().max(1e-9)
            ));
            Control::Continue
        };
        let options = options(preset, args.seed, ranking, Parallelism::Auto);
        let dir = args.out.join(name.to_lowercase());
        std::fs::create_dir_all(&dir).map_err(io)?;
        let path = dir.join("checkpoint.bin");
        let report = match name {
            "HPSOGA" => checkpointed(
                preset.hpsoga(),
                problem,
                options,
                &mut observer,
                args,
                &path,
            ),
            "PSO" => checkpointed(preset.pso(), problem, options, &mut observer, args, &path),
            "GA" => checkpointed(preset.ga(), problem, options, &mut observer, args, &path),
            _ => checkpointed(preset.de(), problem, options, &mut observer, args, &path),
        }?;
        bar.finish();
        let assessment = problem.assess(&report.best_point).map_err(io)?;
        runs.push(Outcome {
            algorithm: name.to_string(),
            report,
            assessment,
        });
    }
    print!("{}", output::table(&runs));
    print!("{}", output::local_summary(&runs));

    let curves: Vec<(String, Vec<f64>)> = runs
        .iter()
        .map(|r| (r.algorithm.clone(), r.report.best_values().collect()))
        .collect();
    let sc = problem.scenario();
    for r in &runs {
        let dir = args.out.join(r.algorithm.to_lowercase());
        std::fs::create_dir_all(&dir).map_err(io)?;
        output::write_solution(&dir, scenario_name, args.seed, settings, r).map_err(io)?;
        let traj = problem.simulate(&r.report.best_point).map_err(io)?;
        output::write_trajectory(&dir, &traj).map_err(io)?;
        figures::convergence(&dir.join("convergence.svg"), &curves).map_err(io)?;
        figures::solution_figures(
            &dir,
            &r.algorithm,
            &traj,
            sc.safety_distance(),
            sc.communication_distance(),
        )
        .map_err(io)?;
    }
    figures::convergence(&args.out.join("convergence.svg"), &curves).map_err(io)?;
    eprintln!(
        "wrote {} in {:.1} s",
        args.out.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

fn seeds(
    args: &Args,
    preset: &Preset,
    ranking: Ranking,
    problem: &AircraftFormation,
    k: u64,
    scenario_name: &str,
    settings: &serde_json::Value,
) -> Result<(), Failure> {
    let start = Instant::now();
    let algorithms = chosen(args)?;
    let jobs: Vec<(&str, u64)> = algorithms
        .iter()
        .flat_map(|&a| (0..k).map(move |i| (a, args.seed + i)))
        .collect();
    let bar = ProgressBar::new(jobs.len() as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "runs [{bar:30}] {pos}/{len}  {elapsed} elapsed, {eta} to go  {msg}",
        )
        .map_err(io)?
        .progress_chars("=> "),
    );
    let done = Mutex::new(0usize);
    // Runs, not evaluations, go in parallel: each run is serial inside, so
    // the threads never wait on each other, and each result is the one its
    // seed gives on any machine.
    let results: Vec<Result<(&str, SeedResult), String>> = jobs
        .par_iter()
        .map(|&(name, seed)| {
            let engine = engine(name, preset);
            let options = options(preset, seed, ranking, Parallelism::Serial);
            let report = engine
                .minimize_with(problem, &options, &mut NoObserver)
                .map_err(|e| e.to_string())?;
            let assessment = problem
                .assess(&report.best_point)
                .map_err(|e| e.to_string())?;
            let mut n = done.lock().unwrap_or_else(|e| e.into_inner());
            *n += 1;
            bar.set_position(*n as u64);
            bar.set_message(format!(
                "{name} seed {seed}: {}",
                if assessment.is_solution {
                    "solution"
                } else {
                    "no solution"
                }
            ));
            Ok((
                name,
                SeedResult {
                    seed,
                    assessment,
                    wall_s: report.elapsed.as_secs_f64(),
                },
            ))
        })
        .collect();
    bar.finish();
    let results: Vec<(&str, SeedResult)> = results
        .into_iter()
        .collect::<Result<_, _>>()
        .map_err(Failure::Input)?;
    let of = |name: &str| -> Vec<SeedResult> {
        results
            .iter()
            .filter(|r| r.0 == name)
            .map(|r| r.1)
            .collect()
    };

    let summaries: Vec<_> = algorithms
        .iter()
        .map(|&a| statistics::summarise(a, &of(a)))
        .collect();
    print!("{}", statistics::table(&summaries));
    let both = algorithms.contains(&"HPSOGA") && algorithms.contains(&"PSO");
    let (sentence, test) = if both {
        statistics::compare("HPSOGA", &of("HPSOGA"), "PSO", &of("PSO"))
    } else {
        (String::new(), serde_json::Value::Null)
    };
    if both {
        println!("\n{sentence}");
    }

    let value = json!({
        "scenario": scenario_name,
        "settings": settings,
        "first_seed": args.seed,
        "seeds": k,
        "algorithms": algorithms.iter().zip(&summaries).map(|(&a, s)| statistics::to_json(s, &of(a))).collect::<Vec<_>>(),
        "mann_whitney_hpsoga_vs_pso": test,
        "wall_time_s": start.elapsed().as_secs_f64(),
    });
    let path: &Path = &args.out;
    std::fs::write(
        path.join("statistics.json"),
        serde_json::to_string_pretty(&value).map_err(io)? + "\n",
    )
    .map_err(io)?;
    let samples: Vec<(String, Vec<f64>)> = algorithms
        .iter()
        .map(|&a| {
            (
                a.to_string(),
                of(a)
                    .iter()
                    .map(|r| r.assessment.evaluation.penalized())
                    .collect(),
            )
        })
        .collect();
    figures::boxplot(&path.join("objectives_boxplot.svg"), &samples).map_err(io)?;
    eprintln!(
        "wrote {} in {:.1} s",
        path.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
