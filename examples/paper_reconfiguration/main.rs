//! The paper's experiment (Section VI): HPSOGA against PSO (and a GA) on the
//! reference scenario, with the figures the paper shows, and statistics
//! over many seeds that it does not give. A command line over the
//! library's `Preset`, `SeedStudy`, `Solution` and `ResultSet`.
//!
//! ```sh
//! cargo run --release --example paper_reconfiguration                # one seed, figures in results/
//! cargo run --release --example paper_reconfiguration -- --seeds 20  # statistics over 20 seeds
//! cargo run --release --example paper_reconfiguration -- --checkpoint-every 10 [--resume]
//! ```
//!
//! Progress goes to stderr, the tables to stdout, files under `--out`.

mod figures;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use hpsoga::files::ResultSet;
use hpsoga::formation::{AircraftFormation, MinimumEffort, MinimumEnergy, Scenario, TimeAndEffort};
use hpsoga::study::{Algorithm, Preset, SeedStudy, Solution};
use hpsoga::{Checkpointing, Control, Error, Problem, Progress, Report};
use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use rayon::prelude::*;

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
    /// `memetic` (tuned engines, then a local solver: the settings that
    /// solve best in seconds), `basins` (the local stage on exact
    /// derivatives, carried across the aircraft's turn reflections: within
    /// 1 % of the optimum in most seeds, in a minute), `tuned` (without the
    /// local solver) or `paper` (Section VI's settings, literally).
    #[arg(long, default_value = "memetic")]
    preset: String,
    /// How evaluations compare: `penalty` (eq. 22) or `feasibility` (Deb's
    /// rules); default the preset's.
    #[arg(long)]
    ranking: Option<String>,
    /// Replace the preset's local stage: none, slsqp or cobyla.
    #[arg(long)]
    local: Option<String>,
    /// The local stage's share of the budget, in (0, 1) (the preset's: 0.4).
    #[arg(long)]
    local_share: Option<f64>,
    /// Screen the local stage's constraints: those that hold by more than
    /// this slack at a start reach the solver as one, their maximum (0 for
    /// none; the preset's otherwise).
    #[arg(long)]
    screen: Option<f64>,
    /// SLSQP's gradients from the problem's exact derivatives, each call
    /// counted as this many evaluations (about 5 measured); without it,
    /// forward differences.
    #[arg(long, value_name = "COST")]
    exact_derivatives: Option<u64>,
    /// Carry the local stage across the aircraft's turn reflections
    /// (`Preset::turn_reflections`): on or off (the preset's otherwise).
    #[arg(long, value_parser = ["on", "off"])]
    turn_reflections: Option<String>,
    /// The local stage's margin: it asks the solver for `g + margin <= 0`
    /// on each (scaled) constraint row (the preset's: 1e-3).
    #[arg(long)]
    margin: Option<f64>,
    /// HPSOGA as the paper has it with the preset's settings, or the
    /// library's default hybrid with the preset's population.
    #[arg(long, default_value = "paper", value_parser = ["paper", "library"])]
    hybrid: String,
    /// A scenario file (docs/scenario-format.md) instead of the reference one.
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Override the preset's iteration count.
    #[arg(long)]
    iterations: Option<usize>,
    /// Override the preset's population.
    #[arg(long)]
    population: Option<usize>,
    /// Checkpoint each algorithm every K iterations, to OUT/<algorithm>/checkpoint.bin.
    #[arg(long, value_name = "K")]
    checkpoint_every: Option<usize>,
    /// Continue each algorithm from its checkpoint (give the same other flags).
    #[arg(long)]
    resume: bool,
    /// What is minimised: `time` (eq. 17, the paper's), `effort` (the
    /// control effort), `energy` (the fleet's propulsive energy) or
    /// `time-effort` (T + w effort, w from --effort-weight).
    #[arg(long, default_value = "time", value_parser = ["time", "effort", "energy", "time-effort"])]
    objective: String,
    /// The weight w of the effort in `--objective time-effort`, s per unit
    /// of effort.
    #[arg(long, default_value_t = 1.0)]
    effort_weight: f64,
    /// Algorithms, comma-separated: HPSOGA, PSO, GA, DE (the preset's
    /// settings), L-SHADE, jSO, CMA-ES (their papers' for the problem's
    /// dimension).
    #[arg(long, value_delimiter = ',', default_value = "HPSOGA,PSO,GA")]
    algorithms: Vec<String>,
}

fn main() -> ExitCode {
    let args = Args::parse();
    let fail = |e: Error, code: u8| {
        eprintln!("paper_reconfiguration: {e}");
        ExitCode::from(code)
    };
    let setup = match setup(&args) {
        Ok(s) => s,
        Err(e) => return fail(e, 2),
    };
    if let Err(e) = check_resume(&args, &setup) {
        return fail(e, 2);
    }
    // The folder is ours from before the first evaluation to the last
    // file: a second run into it is refused here, naming this one.
    let mut set = match ResultSet::begin(&args.out) {
        Ok(set) => set,
        Err(e @ Error::FolderInUse { .. }) => return fail(e, 2),
        Err(e) => return fail(e, 1),
    };
    for line in set.ignored() {
        eprintln!("paper_reconfiguration: warning: {line}");
    }
    println!("{} (--preset paper|tuned|memetic|basins)", setup.preset);
    let done = match args.seeds {
        Some(k) => seeds(&args, &setup, k, &mut set),
        None => single(&args, &setup, &mut set),
    };
    match done.and_then(|()| set.finish()) {
        Ok(()) => {
            eprintln!("wrote {}", args.out.display());
            ExitCode::SUCCESS
        }
        Err(
            e @ (Error::InvalidSetting { .. }
            | Error::Checkpoint { .. }
            | Error::OtherProblem { .. }),
        ) => fail(e, 2),
        Err(e) => fail(e, 1),
    }
}

/// The checkpoint of `algorithm` under `--out`.
fn checkpoint_path(args: &Args, algorithm: Algorithm) -> PathBuf {
    (args.out)
        .join(algorithm.name().to_lowercase())
        .join("checkpoint.bin")
}

/// `--resume` continues at least one algorithm, and each from a file that
/// is there: a dangling link or a folder in a checkpoint's place is
/// refused, not taken for "no checkpoint yet".
fn check_resume(args: &Args, s: &Setup) -> Result<(), Error> {
    if !args.resume {
        return Ok(());
    }
    let mut found = 0;
    for &a in &s.algorithms {
        let path = checkpoint_path(args, a);
        match (std::fs::symlink_metadata(&path), std::fs::metadata(&path)) {
            (Err(_), _) => eprintln!(
                "paper_reconfiguration: no checkpoint of {} yet at {}: it starts from the beginning",
                a.name(),
                path.display()
            ),
            (Ok(_), Ok(m)) if m.is_file() => found += 1,
            (Ok(_), _) => {
                return Err(Error::Checkpoint {
                    path: path.display().to_string(),
                    reason: "not a regular file (a dangling link or a folder?)".into(),
                });
            }
        }
    }
    if found == 0 {
        return Err(Error::setting(
            "--resume",
            args.out.display(),
            "a folder holding a checkpoint of at least one algorithm (none found: run without --resume to start)",
        ));
    }
    Ok(())
}

struct Setup {
    preset: Preset,
    problem: AircraftFormation,
    algorithms: Vec<Algorithm>,
}

/// Every flag and file checked, before anything is written.
fn setup(args: &Args) -> Result<Setup, Error> {
    let mut preset = Preset::by_name(&args.preset)?;
    preset.iterations = args.iterations.unwrap_or(preset.iterations);
    preset.population = args.population.unwrap_or(preset.population);
    preset.library_hybrid = args.hybrid == "library";
    if let Some(solver) = args.local.as_deref() {
        let solver = (solver != "none").then(|| solver.parse()).transpose()?;
        preset = preset.with_local(solver);
    }
    if let Some(share) = args.local_share {
        preset.local = preset.local.map(|l| l.budget_share(share));
        preset.local.as_ref().map_or(Ok(()), |l| l.validate())?;
    }
    if let Some(cost) = args.exact_derivatives {
        preset.local = preset.local.map(|l| l.exact_derivatives(Some(cost)));
        preset.local.as_ref().map_or(Ok(()), |l| l.validate())?;
    }
    if let Some(on) = args.turn_reflections.as_deref() {
        preset.turn_reflections = on == "on";
    }
    if let Some(margin) = args.margin {
        preset.local = preset.local.map(|l| l.margin(margin));
        preset.local.as_ref().map_or(Ok(()), |l| l.validate())?;
    }
    if let Some(slack) = args.screen {
        let slack = (slack != 0.0).then_some(slack);
        preset.local = preset.local.map(|l| l.screen(slack));
        preset.local.as_ref().map_or(Ok(()), |l| l.validate())?;
    }
    if let Some(r) = &args.ranking {
        preset.ranking = r.parse()?;
    }
    preset.budget()?;
    let scenario = match &args.scenario {
        None => Scenario::duan2013(),
        Some(path) => Scenario::from_toml_file(path)?,
    };
    let mut algorithms: Vec<Algorithm> = args
        .algorithms
        .iter()
        .map(|a| a.parse())
        .collect::<Result<_, _>>()?;
    algorithms.sort();
    algorithms.dedup();
    if let Some(k) = args.seeds {
        SeedStudy::check_seeds(args.seed, k)?;
    }
    if args.seeds.is_some() && (args.checkpoint_every.is_some() || args.resume) {
        return Err(Error::setting(
            "--seeds",
            "with --checkpoint-every or --resume",
            "--seeds alone: a seed study runs without checkpoints (checkpoint single runs)",
        ));
    }
    if let Some(k) = args.checkpoint_every {
        let _ = Checkpointing::every(k, "checkpoint.bin")?;
    }
    let problem = preset.problem(scenario)?;
    let problem = match args.objective.as_str() {
        "effort" => problem.with_objective(MinimumEffort)?,
        "energy" => problem.with_objective(MinimumEnergy)?,
        "time-effort" => problem.with_objective(TimeAndEffort::new(1.0, args.effort_weight)?)?,
        _ => problem,
    };
    Ok(Setup {
        preset,
        problem,
        algorithms,
    })
}

fn single(args: &Args, s: &Setup, set: &mut ResultSet) -> Result<(), Error> {
    // The algorithms run side by side: the local stage's solver is serial,
    // so one run alone leaves a core idle. Each result is the one its seed
    // gives on any number of threads.
    let bars = MultiProgress::new();
    let runs: Vec<(Solution, Report)> = (s.algorithms.par_iter())
        .map(|&a| {
            let template = "{prefix:>7} [{bar:30}] {pos}/{len} it  {msg}";
            let bar = bars.add(progress(s.preset.iterations as u64, template));
            bar.set_prefix(a.name());
            let mut observer = |p: &Progress| {
                bar.set_position(p.iteration as u64);
                bar.set_message(format!("best {:.4e}", p.best.penalized()));
                Control::Continue
            };
            let path = checkpoint_path(args, a);
            let every = (args.checkpoint_every)
                .map(|k| Checkpointing::every(k, &path))
                .transpose()?;
            let resume = args.resume.then_some(path.as_path());
            let (seed, problem) = (args.seed, &s.problem);
            let report = s.preset.solve_checkpointed(
                a,
                problem,
                seed,
                &mut observer,
                every.as_ref(),
                resume,
            )?;
            bar.finish();
            let mut solution = Solution::new(problem, a.name(), seed, &report)?;
            solution.settings = s.preset.record();
            Ok((solution, report))
        })
        .collect::<Result<_, Error>>()?;
    print!(
        "{}",
        Solution::table(&runs.iter().map(|r| r.0.clone()).collect::<Vec<_>>())
    );
    {
        // What each solution costs by every measure, whichever was minimised.
        let energy = s
            .preset
            .problem(s.problem.scenario().clone())?
            .with_objective(MinimumEnergy)?;
        for (sol, _) in &runs {
            let joules = energy
                .evaluate(&sol.decision)
                .map_or(f64::NAN, |e| e.objective);
            println!(
                "{}: {} objective {:.6e}; T = {:.2} s, control effort {:.3} s, energy {:.1} MJ",
                sol.algorithm,
                s.problem.objective().name(),
                sol.assessment.evaluation.objective,
                sol.assessment.terminal_time_s,
                sol.assessment.control_effort,
                joules * 1e-6
            );
        }
    }
    let curves: Vec<(String, Vec<f64>)> = runs
        .iter()
        .map(|(sol, r)| (sol.algorithm.clone(), r.best_values().collect()))
        .collect();
    let convergence = figures::convergence(&curves)?;
    set.write("convergence.svg", convergence.as_bytes())?;
    let sc = s.problem.scenario();
    for (sol, _) in &runs {
        let dir = sol.algorithm.to_lowercase();
        let json = sol.to_json_string()?;
        set.write(&format!("{dir}/solution.json"), json.as_bytes())?;
        let traj = s.problem.simulate(&sol.decision)?;
        // Slots numbered from 1, as the solution file records them.
        let slots = sol.assigned_slots.as_deref();
        let csv = match slots {
            Some(s) => {
                let from_0: Vec<usize> = s.iter().map(|v| v - 1).collect();
                traj.to_csv_with_slots(&sc.vehicles()[0], &from_0)?
            }
            None => traj.to_csv(&sc.vehicles()[0]),
        };
        set.write(&format!("{dir}/trajectory.csv"), csv.as_bytes())?;
        set.write(&format!("{dir}/convergence.svg"), convergence.as_bytes())?;
        let d = (sc.safety_distance(), sc.communication_distance());
        for (file, svg) in
            figures::solution_figures(&sol.algorithm, &traj, slots, sc.no_fly_zones(), d.0, d.1)?
        {
            set.write(&format!("{dir}/{file}"), svg.as_bytes())?;
        }
    }
    Ok(())
}

fn progress(len: u64, template: &str) -> ProgressBar {
    let style = ProgressStyle::with_template(template).expect("a valid template");
    ProgressBar::new(len).with_style(style.progress_chars("=> "))
}

fn seeds(args: &Args, s: &Setup, k: u64, set: &mut ResultSet) -> Result<(), Error> {
    let total = k.saturating_mul(s.algorithms.len() as u64);
    let bar = progress(
        total,
        "runs [{bar:30}] {pos}/{len}  {elapsed} elapsed, {eta} to go",
    );
    let study = SeedStudy::run(&s.problem, &s.preset, &s.algorithms, args.seed, k, |_| {
        bar.inc(1)
    })?;
    bar.finish();
    print!("{}", study.table());
    if let Some(c) = &study.hpsoga_vs_pso {
        println!("\n{c}");
    }
    let record = serde_json::json!({
        "scenario": s.problem.scenario().name(),
        "settings": s.preset.record(),
        "study": study,
    });
    let text = serde_json::to_string_pretty(&record).map_err(|e| Error::Format {
        what: "statistics",
        reason: e.to_string(),
    })?;
    set.write("statistics.json", (text + "\n").as_bytes())?;
    let samples: Vec<(String, Vec<f64>)> = (s.algorithms.iter())
        .map(|&a| (a.name().to_string(), study.objectives(a)))
        .collect();
    let boxplot = figures::boxplot(&samples)?;
    set.write("objectives_boxplot.svg", boxplot.as_bytes())?;
    Ok(())
}
