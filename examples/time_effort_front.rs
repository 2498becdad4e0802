//! The reference scenario's front of terminal time against control effort
//! (the paper's "shortest time and minimum energy integrated control
//! problem"), by the epsilon-constraint method: the minimum-time manoeuvre
//! first, then the least effort with the time bounded, for a rising
//! sweep of bounds, each solve started from the last one's manoeuvre, and
//! from each weighted-sum solution with its own time as the bound.
//! Every point is flown again by the independent re-simulation; the
//! weighted-sum solutions (`formation::TimeAndEffort`) are set beside the
//! front.
//!
//! ```sh
//! cargo run --release --example time_effort_front                       # results/front.json, docs/figures/front/front.svg
//! cargo run --release --example time_effort_front -- --points 8 --weights 1
//! ```
//!
//! A time bound `T <= b` is the interval length's upper bound `b / n_p`
//! (eq. 17), so each bounded solve is the same formation problem with a
//! narrower box, minimising `MinimumEffort` with the default preset's local
//! stage (SLSQP) from the previous manoeuvre.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Parser;
use hpsoga::formation::{
    FormationProblem, MinimumEffort, PointMassAircraft, RecheckSettings, Scenario, ScenarioBuilder,
    TimeAndEffort,
};
use hpsoga::multi::{MultiProblem, Scored};
use hpsoga::study::{Algorithm, Preset, TimeEffortFront};
use hpsoga::{
    De, Error, LocalSearch, NoObserver, Optimizer, Population, Ranking, RunOptions, Termination,
};
use plotters::prelude::*;

#[derive(Parser)]
#[command(about = "The reference scenario's time-effort front, by the epsilon-constraint method")]
struct Args {
    /// Seed of the minimum-time solve and of every bounded one.
    #[arg(long, default_value_t = 2013)]
    seed: u64,
    /// The engine of the minimum-time solve (and of the weighted sums):
    /// hpsoga, pso, ga, de, l-shade, jso or cma-es.
    #[arg(long, default_value = "hpsoga")]
    algorithm: String,
    /// Time bounds in the sweep, from the minimum time up.
    #[arg(long, default_value_t = 28, value_parser = clap::value_parser!(u64).range(2..))]
    points: u64,
    /// The last bound, as a multiple of the minimum time.
    #[arg(long, default_value_t = 1.63)]
    last: f64,
    /// Evaluations of each bounded solve.
    #[arg(long, default_value_t = 30_000)]
    evals: u64,
    /// Effort weights (s of time per s of effort) of the weighted-sum
    /// solves set beside the front; none to skip them.
    #[arg(long, value_delimiter = ',', default_value = "0.25,1,4")]
    weights: Vec<f64>,
    /// A generated fleet of this many aircraft (`Scenario::line_to_wedge`)
    /// instead of the reference scenario (0).
    #[arg(long, default_value_t = 0)]
    fleet: usize,
    /// Let the local stage use the problem's exact derivatives, each call
    /// counted as this many evaluations (what larger fleets need).
    #[arg(long)]
    exact_derivatives: Option<u64>,
    /// Where the front's JSON goes.
    #[arg(long, default_value = "results/front.json")]
    out: PathBuf,
    /// Where the figure goes.
    #[arg(long, default_value = "docs/figures/front/front.svg")]
    figure: PathBuf,
}

type Aircraft = FormationProblem<PointMassAircraft, 6, 3>;

/// A point of the table: the decision, its time and effort, whether the
/// re-simulation found it a solution.
#[derive(serde::Serialize)]
struct Point {
    label: String,
    /// The bound on the time it was solved under, s (its own time for the
    /// minimum-time and weighted-sum solves).
    bound_s: f64,
    terminal_time_s: f64,
    control_effort_s: f64,
    verified: bool,
    rms_slot_error_m: f64,
    /// The model's own violation (0: a solution under the RK4 nodes).
    violation: f64,
    /// The assessment on the RK4 nodes.
    assessment: hpsoga::formation::Assessment,
    /// The independent re-simulation.
    recheck: hpsoga::formation::Recheck,
    decision: Vec<f64>,
}

fn measure(
    front: &TimeEffortFront<PointMassAircraft, 6, 3>,
    label: String,
    x: &[f64],
) -> Result<Point, Error> {
    let mut f = [0.0; 2];
    let violation = front
        .evaluate(x, &mut f)
        .map_err(|e| Error::setting("decision", e.to_string(), "a decision that can be flown"))?;
    let check = front.problem().recheck(x, &RecheckSettings::default())?;
    let assessment = front.problem().assess(x)?;
    Ok(Point {
        label,
        bound_s: f[0],
        terminal_time_s: f[0],
        control_effort_s: f[1],
        verified: violation == 0.0 && check.is_solution,
        rms_slot_error_m: check.rms_slot_error_m,
        violation,
        assessment,
        recheck: check,
        decision: x.to_vec(),
    })
}

/// The scenario: the reference one, or `Scenario::line_to_wedge(fleet)`.
fn scenario(fleet: usize) -> Result<Scenario<PointMassAircraft, 6, 3>, Error> {
    if fleet == 0 {
        Ok(Scenario::duan2013())
    } else {
        Scenario::line_to_wedge(fleet)
    }
}

/// The scenario with each interval at most `longest_interval` long, s:
/// the time bounded by `n_p` times it (eq. 17).
fn bounded(preset: &Preset, fleet: usize, longest_interval: f64) -> Result<Aircraft, Error> {
    let scenario = scenario(fleet)?;
    let (lower, _) = scenario.interval_length_range();
    let scenario = ScenarioBuilder::from(scenario)
        .interval_length(lower, longest_interval)
        .build()?;
    // One metre inside the slot tolerance, so that the manoeuvre the RK4
    // nodes put at the limit is not a few centimetres over it when the
    // re-simulation flies it with Dormand-Prince.
    let metres = scenario.solution_tolerance() - 1.0;
    preset
        .problem(scenario)?
        .with_terminal_tolerance(metres)?
        .with_objective(MinimumEffort)
}

fn run() -> Result<(), Error> {
    let args = Args::parse();
    let algorithm: Algorithm = args.algorithm.parse()?;
    let preset = Preset::memetic();
    let front = TimeEffortFront::new(preset.problem(scenario(args.fleet)?)?)?;

    // The minimum-time manoeuvre: the default command's solve.
    let fastest = preset.solve(
        algorithm,
        &preset.problem(scenario(args.fleet)?)?,
        args.seed,
        &mut NoObserver,
    )?;
    if !fastest.best.is_feasible() {
        return Err(Error::setting(
            "seed",
            args.seed,
            "a seed whose minimum-time solve is a solution",
        ));
    }
    let mut x = fastest.best_point.clone();
    let t_min = front.terminal_time(&x)?;
    let mut points = vec![measure(&front, "minimum time".into(), &x)?];

    // Least effort with T <= bound, by the local stage from `start`.
    let intervals = scenario(args.fleet)?.intervals() as f64;
    let least_effort = |longest_interval: f64, start: &[f64]| -> Result<Option<Vec<f64>>, Error> {
        let problem = bounded(&preset, args.fleet, longest_interval)?;
        let options = RunOptions::new(Termination::new().max_evaluations(args.evals), args.seed)
            .ranking(Ranking::Feasibility)
            .initial_population(Population::from_points(start.len(), start.to_vec())?)
            .stage(
                LocalSearch::new()
                    .budget_share(0.95)
                    .starts(1)
                    .exact_derivatives(args.exact_derivatives),
            );
        let report = De::new()
            .population(4)
            .minimize_with(&problem, &options, &mut NoObserver)?;
        Ok(report.best.is_feasible().then_some(report.best_point))
    };
    let effort = |x: &[f64]| -> f64 {
        let mut f = [0.0; 2];
        front.evaluate(x, &mut f).map_or(f64::INFINITY, |_| f[1])
    };

    // The weighted sums, each a full solve of the default preset, and each
    // refined with its own time as the bound.
    let mut weighted = Vec::new();
    // Each refined sum's bound, manoeuvre and effort.
    let mut basins: Vec<(f64, Vec<f64>, f64)> = Vec::new();
    for &w in &args.weights {
        let problem = preset
            .problem(scenario(args.fleet)?)?
            .with_objective(TimeAndEffort::new(1.0, w)?)?;
        let report = preset.solve(algorithm, &problem, args.seed, &mut NoObserver)?;
        let point = measure(&front, format!("T + {w} effort"), &report.best_point)?;
        let bound = point.terminal_time_s;
        let start = point.decision.clone();
        weighted.push(point);
        // Its own interval length as the bound: no refined time above its.
        if let Some(refined) = least_effort(start[start.len() - 1], &start)? {
            let point = measure(
                &front,
                format!("T <= {bound:.2} s, from T + {w} effort"),
                &refined,
            )?;
            basins.push((bound, refined, point.control_effort_s));
            points.push(point);
        }
    }

    // The sweep: least effort with T <= b, from the last bound's manoeuvre
    // and from the least-effort weighted-sum manoeuvre that the bound
    // admits (a sum may have found a better basin than the continuation).
    for k in 1..args.points {
        let bound = t_min * (1.0 + (args.last - 1.0) * k as f64 / (args.points - 1) as f64);
        let longest = bound / intervals;
        let mut best = least_effort(longest, &x)?;
        let best_effort = best.as_deref().map(effort);
        let basin = basins
            .iter()
            .filter(|(t, ..)| *t <= bound)
            .min_by(|a, b| a.2.total_cmp(&b.2));
        if let Some((_, start, start_effort)) = basin
            && *start_effort < best_effort.unwrap_or_else(|| effort(&x))
            && let Some(other) = least_effort(longest, start)?
            && effort(&other) < best_effort.unwrap_or(f64::INFINITY)
        {
            best = Some(other);
        }
        if let Some(better) = best {
            x = better;
        }
        let mut point = measure(&front, format!("T <= {bound:.2} s"), &x)?;
        point.bound_s = bound;
        points.push(point);
    }
    points.sort_by(|a, b| a.bound_s.total_cmp(&b.bound_s));

    // The front: the verified points, the weighted sums' among them, that
    // no other verified point dominates.
    // A bound the last manoeuvre already met leaves it where it was: one
    // copy of each point.
    let mut candidates: Vec<&Point> = Vec::new();
    for p in points.iter().chain(&weighted).filter(|p| p.verified) {
        if !candidates.iter().any(|q| q.decision == p.decision) {
            candidates.push(p);
        }
    }
    let mut kept = Scored::new(1, 2);
    for (i, p) in candidates.iter().enumerate() {
        kept.push(&[i as f64], &[p.terminal_time_s, p.control_effort_s], 0.0);
    }
    let kept = kept.nondominated();
    let mut on_front: Vec<&Point> = kept
        .points()
        .iter()
        .map(|&i| candidates[i as usize])
        .collect();
    on_front.sort_by(|a, b| a.terminal_time_s.total_cmp(&b.terminal_time_s));

    println!("| point | T (s) | control effort (s) | verified | RMS slot error (m) |");
    println!("|---|---|---|---|---|");
    for p in points.iter().chain(&weighted) {
        println!(
            "| {} | {:.2} | {:.1} | {} | {:.1} |",
            p.label,
            p.terminal_time_s,
            p.control_effort_s,
            if p.verified { "yes" } else { "no" },
            p.rms_slot_error_m
        );
    }
    let within = on_front
        .iter()
        .filter(|p| p.terminal_time_s <= 1.01 * t_min)
        .count();
    println!(
        "\n{} verified points on the front, {} of them within 1 % of the minimum time {:.2} s",
        on_front.len(),
        within,
        t_min
    );
    for w in &weighted {
        let by = on_front.iter().find(|p| {
            !std::ptr::eq(**p, w)
                && p.terminal_time_s <= w.terminal_time_s
                && p.control_effort_s <= w.control_effort_s
        });
        let on = on_front.iter().any(|p| std::ptr::eq(*p, w));
        match (by, on) {
            (Some(p), _) => println!(
                "{}: dominated or equalled by {} ({:.2} s, {:.1} s)",
                w.label, p.label, p.terminal_time_s, p.control_effort_s
            ),
            (None, true) => println!("{}: on the front itself", w.label),
            (None, false) => println!(
                "{}: not a re-simulated solution, and above no front point",
                w.label
            ),
        }
    }

    let json = serde_json::json!({
        "scenario": if args.fleet == 0 { "duan2013".to_string() } else { format!("line_to_wedge({})", args.fleet) },
        "seed": args.seed,
        "minimum_time_s": t_min,
        "front": on_front,
        "sweep": points,
        "weighted_sums": weighted,
    });
    let text = serde_json::to_string_pretty(&json)
        .map_err(|e| Error::setting("front", e.to_string(), "JSON"))?;
    write(&args.out, &text)?;
    write(&args.figure, &figure(&on_front, &weighted)?)?;
    println!("wrote {} and {}", args.out.display(), args.figure.display());
    Ok(())
}

/// `text` to `path` atomically (the crate's `files::write_atomic`), its
/// folder made first.
fn write(path: &Path, text: &str) -> Result<(), Error> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Error::file(dir, "create", e))?;
    }
    hpsoga::files::write_atomic(path, text.as_bytes())
}

/// The front (line and points) and the weighted-sum points, as SVG.
fn figure(front: &[&Point], weighted: &[Point]) -> Result<String, Error> {
    let fail = |e: String| Error::setting("figure", e, "an SVG that plotters can draw");
    let all: Vec<(f64, f64)> = front
        .iter()
        .map(|p| (p.terminal_time_s, p.control_effort_s))
        .chain(
            weighted
                .iter()
                .map(|p| (p.terminal_time_s, p.control_effort_s)),
        )
        .collect();
    let (t0, t1) = all
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.0), b.max(p.0))
        });
    let (e0, e1) = all
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.1), b.max(p.1))
        });
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (800, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "Reference scenario: terminal time against control effort",
                ("sans-serif", 20),
            )
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d((t0 - 3.0)..(t1 + 3.0), (e0 * 0.9)..(e1 * 1.05))
            .map_err(|e| fail(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc("terminal time T (s)")
            .y_desc("control effort (s)")
            .draw()
            .map_err(|e| fail(e.to_string()))?;
        let line: Vec<(f64, f64)> = front
            .iter()
            .map(|p| (p.terminal_time_s, p.control_effort_s))
            .collect();
        chart
            .draw_series(LineSeries::new(line.clone(), BLUE.stroke_width(2)))
            .map_err(|e| fail(e.to_string()))?
            .label("front (epsilon-constraint, re-simulated)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE.stroke_width(2)));
        chart
            .draw_series(line.iter().map(|&p| Circle::new(p, 4, BLUE.filled())))
            .map_err(|e| fail(e.to_string()))?;
        chart
            .draw_series(weighted.iter().map(|p| {
                TriangleMarker::new((p.terminal_time_s, p.control_effort_s), 7, RED.filled())
            }))
            .map_err(|e| fail(e.to_string()))?
            .label("weighted sums T + w effort")
            .legend(|(x, y)| TriangleMarker::new((x + 10, y), 6, RED.filled()));
        chart
            .configure_series_labels()
            .background_style(WHITE)
            .border_style(BLACK)
            .draw()
            .map_err(|e| fail(e.to_string()))?;
        root.present().map_err(|e| fail(e.to_string()))?;
    }
    Ok(out)
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("time_effort_front: {e}");
            ExitCode::from(2)
        }
    }
}
