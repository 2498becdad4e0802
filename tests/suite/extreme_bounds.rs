//! Every engine and stage on boxes near the limits of `f64`: every point
//! evaluated is finite and inside the box, the best is finite, and the
//! run's own checkpoint resumes (its state holds no infinity it cannot
//! read back).

use std::sync::atomic::{AtomicUsize, Ordering};

use hpsoga::Cmaes;
use hpsoga::{
    AnyEngine, BasinHopping, Bounds, De, Evaluation, EvaluationResult, Ga, Hpsoga, LocalSearch,
    Lshade, NoObserver, Problem, Pso, Reflection, ReflectionDescent, Run, RunOptions, Termination,
};

/// A smooth bowl centred at 70 % of the box, in units of its width, and a
/// count of the points asked for that were not finite or not inside.
struct Bowl {
    bounds: Bounds,
    bad: AtomicUsize,
}

impl Problem for Bowl {
    fn bounds(&self) -> &Bounds {
        &self.bounds
    }
    fn evaluate(&self, x: &[f64]) -> EvaluationResult {
        if !(x.iter().all(|v| v.is_finite()) && self.bounds.contains(x)) {
            self.bad.fetch_add(1, Ordering::Relaxed);
        }
        let f = x
            .iter()
            .zip(self.bounds.lower().iter().zip(self.bounds.upper()))
            .map(|(&v, (&lo, &hi))| {
                let w = hi - lo;
                let u = (v - lo) / w - 0.7;
                u * u
            })
            .sum();
        Ok(Evaluation::feasible(f))
    }
}

fn boxes() -> Vec<(&'static str, f64, f64)> {
    let max = f64::MAX;
    vec![
        ("[0, MAX]", 0.0, max),
        ("[MAX/2, MAX]", max / 2.0, max),
        ("[-MAX/2, MAX/2]", -max / 2.0, max / 2.0),
        ("[-MAX, -0.9 MAX]", -max, -0.9 * max),
        ("[0.999999 MAX, MAX]", 0.999_999 * max, max),
        ("[1e-300, 2e-300]", 1e-300, 2e-300),
        ("[-5e-324, 5e-324]", -5e-324, 5e-324),
    ]
}

fn engines() -> Vec<AnyEngine> {
    vec![
        AnyEngine::from(Pso::new().population(12)),
        AnyEngine::from(Ga::new().population(12)),
        AnyEngine::from(Hpsoga::new().population(12)),
        AnyEngine::from(De::new().population(12)),
        AnyEngine::from(Lshade::new(2).population(12)),
        AnyEngine::from(Cmaes::new(2)),
    ]
}

/// The stages tried after each engine: none, the local stage, basin
/// hopping around it, and descent over the reflection of the first
/// coordinate about the middle of the box `[lo, hi]`.
fn with_stage(k: usize, options: RunOptions, lo: f64, hi: f64) -> RunOptions {
    match k {
        0 => options,
        1 => options.stage(LocalSearch::new().budget_share(0.5)),
        2 => options.stage(
            BasinHopping::new(LocalSearch::new())
                .first_share(0.3)
                .hop_share(0.2),
        ),
        _ => {
            let middle = Reflection::new(vec![(0, lo / 2.0 + hi / 2.0)]).unwrap();
            options.stage(
                ReflectionDescent::new(LocalSearch::new(), vec![middle])
                    .first_share(0.3)
                    .hop_share(0.2),
            )
        }
    }
}

#[test]
fn every_engine_and_stage_keeps_to_boxes_near_the_limits_of_f64() {
    let mut failures = Vec::new();
    for (name, lo, hi) in boxes() {
        for dim in [1, 3] {
            let problem = Bowl {
                bounds: Bounds::uniform(dim, lo, hi).unwrap(),
                bad: AtomicUsize::new(0),
            };
            for engine in engines() {
                for k in 0..4 {
                    let options = with_stage(
                        k,
                        RunOptions::new(Termination::new().max_evaluations(600), 7),
                        lo,
                        hi,
                    );
                    let label = format!("{} on {name}, dimension {dim}, stage {k}", engine.name());
                    let mut run =
                        Run::new(engine.clone(), problem.bounds(), options.clone()).unwrap();
                    let report = run.minimize(&problem, &mut NoObserver).unwrap();
                    let bad = problem.bad.swap(0, Ordering::Relaxed);
                    if bad > 0 || !report.best.objective.is_finite() {
                        failures.push(format!("{label}: {bad} bad points, best {:?}", report.best));
                    }
                    // The run's own state reads back.
                    let bytes = run.to_checkpoint_bytes().unwrap();
                    let back = Run::from_checkpoint_bytes(
                        engine.clone(),
                        problem.bounds(),
                        &options,
                        &bytes,
                    );
                    if let Err(e) = back {
                        failures.push(format!("{label}: its checkpoint is refused: {e}"));
                    }
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} cases:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
