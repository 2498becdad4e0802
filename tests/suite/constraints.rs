//! Constraint vectors: the violation measure on hand-worked cases, a
//! classic constrained design problem solved through it, and the
//! formation problem's vector agreeing with its total violation.

use hpsoga::formation::{FormationProblem, Scenario};
use hpsoga::{
    Bounds, ConstrainedProblem, ConstraintCounts, De, Hpsoga, NoObserver, Optimizer, Problem,
    Ranking, RunOptions, Termination, VectorConstrained, ViolationMeasure,
};
use rand::{RngExt, SeedableRng};

use crate::common::{
    PRESSURE_VESSEL_OPTIMUM, PressureVessel, pressure_vessel, tuned_hpsoga_decision,
};

#[test]
fn the_measure_is_the_normalised_sum_of_positive_parts() {
    let m = ViolationMeasure::new(ConstraintCounts::new(3, 2))
        .unwrap()
        .with_inequality_scales(vec![2.0, 1.0, 4.0])
        .unwrap()
        .with_equality_scales(vec![1.0, 0.5])
        .unwrap()
        .with_equality_tolerance(0.1)
        .unwrap();
    // g: 1/2 + 0 (satisfied) + 2/4; h: (0.3 - 0.1)/1 + 0 (within tolerance).
    let total = m.total(&[1.0, -3.0, 2.0], &[-0.3, 0.05]);
    assert!((total - (0.5 + 0.5 + 0.2)).abs() < 1e-15, "{total}");
    // The second equality beyond its tolerance counts twice its excess.
    let total = m.total(&[0.0, 0.0, 0.0], &[0.0, 0.35]);
    assert!((total - 0.5).abs() < 1e-15, "{total}");
    assert_eq!(m.total(&[0.0, -1.0, -1e300], &[0.1, -0.1]), 0.0);
    assert!(m.total(&[0.0, 0.0, 0.0], &[f64::NAN, 0.0]).is_nan());
    // Bad scales are named.
    let counts = ConstraintCounts::new(2, 0);
    assert!(
        ViolationMeasure::new(counts)
            .unwrap()
            .with_inequality_scales(vec![1.0])
            .is_err()
    );
    let e = ViolationMeasure::new(counts)
        .unwrap()
        .with_inequality_scales(vec![1.0, 0.0])
        .unwrap_err();
    assert!(e.to_string().contains("index 1"), "{e}");
    assert!(
        ViolationMeasure::new(counts)
            .unwrap()
            .with_equality_tolerance(-1.0)
            .is_err()
    );
}

#[test]
fn the_pressure_vessel_is_solved_feasibly_near_its_known_optimum() {
    let best_known = PRESSURE_VESSEL_OPTIMUM;
    let p = pressure_vessel();
    assert_eq!(p.constraint_counts().inequality, 4);
    for seed in 0..3 {
        let t = Termination::new().max_evaluations(60_000);
        for engine in [&Hpsoga::new() as &dyn Optimizer, &De::new()] {
            let r = engine.minimize(&p, &t, seed).unwrap();
            assert!(r.best.is_feasible(), "{} seed {seed}: {r}", engine.name());
            // No feasible design beats the optimum; jDE reaches it, the
            // hybrid's default settings come within 10 % (measured: 0.02 to
            // 7 %).
            let tolerance = if engine.name() == "DE" { 1e-4 } else { 0.1 };
            assert!(
                r.best.objective > best_known * (1.0 - 1e-6)
                    && r.best.objective < best_known * (1.0 + tolerance),
                "{} seed {seed}: {r}",
                engine.name()
            );
            // The vector the problem reports agrees with its evaluation.
            let mut g = [0.0; 4];
            p.constraints(&r.best_point, &mut g, &mut []).unwrap();
            assert!(g.iter().all(|&v| v <= 0.0), "{g:?}");
        }
    }
    // The unweighted penalised sum trades the constraints away: it ends on
    // an infeasible design cheaper than the optimum, and says so.
    let options =
        RunOptions::new(Termination::new().max_evaluations(60_000), 0).ranking(Ranking::Penalty);
    let r = Hpsoga::new()
        .minimize_with(&PressureVesselRaw, &options, &mut NoObserver)
        .unwrap();
    assert!(
        !r.best.is_feasible() && r.best.objective < best_known,
        "{r}"
    );
    assert!(r.to_string().starts_with("INFEASIBLE"));
}

/// The same problem with the raw, unscaled sum of violations.
struct PressureVesselRaw;

impl Problem for PressureVesselRaw {
    fn bounds(&self) -> &Bounds {
        pressure_vessel_bounds()
    }
    fn evaluate(&self, x: &[f64]) -> hpsoga::EvaluationResult {
        let inner = PressureVessel(pressure_vessel_bounds().clone());
        let mut g = [0.0; 4];
        let f = inner.objective_and_constraints(x, &mut g, &mut [])?;
        let v: f64 = g.iter().map(|v| v.max(0.0)).sum::<f64>() * 1e-6;
        Ok(hpsoga::Evaluation::new(f, v))
    }
}

fn pressure_vessel_bounds() -> &'static Bounds {
    static B: std::sync::OnceLock<Bounds> = std::sync::OnceLock::new();
    B.get_or_init(|| {
        Bounds::new(vec![0.0, 0.0, 10.0, 10.0], vec![99.0, 99.0, 200.0, 200.0]).unwrap()
    })
}

#[test]
fn the_formation_constraint_vector_agrees_with_the_total_violation() {
    let problem = FormationProblem::new(Scenario::duan2013()).unwrap();
    let layout = problem.constraint_layout();
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(5);
    let (lo, hi) = (problem.bounds().lower(), problem.bounds().upper());
    // Decisions around a solution of the reference scenario (one the paper
    // example wrote), some still feasible, most not: random ones across the
    // whole box mostly stall or dive before the end.
    let solution = tuned_hpsoga_decision();
    let mut g = vec![0.0; layout.len()];
    let mut checked = 0;
    let mut feasible = 0;
    for trial in 0..40 {
        let spread = if trial == 0 { 0.0 } else { 0.02 };
        let x: Vec<f64> = solution
            .iter()
            .zip(lo.iter().zip(hi))
            .map(|(&s, (&a, &b))| {
                (s + spread * (b - a) * (2.0 * rng.random::<f64>() - 1.0)).clamp(a, b)
            })
            .collect();
        let Ok(()) = problem.constraints(&x, &mut g, &mut []) else {
            continue;
        };
        checked += 1;
        let a = problem.assess(&x).unwrap();
        let v = a.violations;
        // Per pair, the worst over the intervals is the worst of the run.
        let worst = |index: &dyn Fn(usize, usize) -> usize| -> f64 {
            (0..layout.pairs())
                .map(|p| {
                    (0..layout.intervals)
                        .map(|k| g[index(p, k)])
                        .fold(f64::NEG_INFINITY, f64::max)
                        .max(0.0)
                })
                .sum()
        };
        // Entries are relative to their distance: back to metres.
        let scenario = problem.scenario();
        let safety = worst(&|p, k| layout.safety(p, k)) * scenario.safety_distance();
        let communication =
            worst(&|p, k| layout.communication(p, k)) * scenario.communication_distance();
        // One simulation for both gives what the two calls give apart.
        let mut g2 = vec![0.0; g.len()];
        let e = problem
            .evaluate_with_constraints(&x, &mut g2, &mut [])
            .unwrap();
        assert_eq!(Ok(e), problem.evaluate(&x));
        assert!(g.iter().zip(&g2).all(|(a, b)| a.to_bits() == b.to_bits()));
        assert!(
            (safety - v.safety).abs() <= 1e-9 * (1.0 + v.safety),
            "{safety} vs {}",
            v.safety
        );
        assert!((communication - v.communication).abs() <= 1e-9 * (1.0 + v.communication));
        let envelope_ok = (0..layout.vehicles).all(|i| {
            (0..layout.intervals)
                .all(|k| (0..layout.envelope_limits).all(|l| g[layout.envelope(i, k, l)] <= 0.0))
        });
        assert_eq!(envelope_ok, v.envelope == 0.0);
        assert_eq!(g[layout.terminal()] > 0.0, v.terminal > 0.0);
        let all_hold = g.iter().all(|&c| c <= 0.0);
        assert_eq!(all_hold, a.evaluation.is_feasible());
        feasible += usize::from(all_hold);
    }
    assert!(checked >= 20, "only {checked} decisions flew to the end");
    assert!(
        feasible >= 1 && feasible < checked,
        "{feasible} of {checked} feasible"
    );

    // A wrong length, or a point outside the box, is a failure, not a panic.
    let x = problem.bounds().lower().to_vec();
    assert!(problem.constraints(&x, &mut g[..3], &mut []).is_err());
    let mut outside = x.clone();
    outside[0] -= 1.0;
    assert!(problem.constraints(&outside, &mut g, &mut []).is_err());
}

/// Sizes past the documented limits are refused with an error naming
/// them, before anything of that size is allocated (an abort otherwise).
#[test]
fn constraint_counts_past_the_limit_are_refused_before_allocating() {
    for (ineq, eq) in [
        (1usize << 40, 0),
        (usize::MAX, 0),
        (0, usize::MAX),
        (usize::MAX, usize::MAX),
    ] {
        let counts = ConstraintCounts::new(ineq, eq);
        assert!(counts.check().is_err());
        let e = ViolationMeasure::new(counts).unwrap_err().to_string();
        assert!(e.contains("MAX_CONSTRAINTS"), "{e}");
        // The total saturates rather than overflowing.
        assert!(counts.total() >= ineq.max(eq));
    }
    let edge = ConstraintCounts::new(hpsoga::MAX_CONSTRAINTS, 0);
    assert!(edge.check().is_ok());
    assert!(
        ConstraintCounts::new(hpsoga::MAX_CONSTRAINTS + 1, 0)
            .check()
            .is_err()
    );
}

/// A problem whose constraint counts change after it was wrapped has
/// every later evaluation fail, naming both counts, instead of its extra
/// constraints being weighed by no scale, that is, ignored.
#[test]
fn constraint_counts_that_change_after_wrapping_are_detected() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    struct Growing(Bounds, AtomicUsize);
    impl ConstrainedProblem for Growing {
        fn bounds(&self) -> &Bounds {
            &self.0
        }
        fn constraint_counts(&self) -> ConstraintCounts {
            ConstraintCounts::new(self.1.load(Ordering::Relaxed), 0)
        }
        fn objective_and_constraints(
            &self,
            x: &[f64],
            g: &mut [f64],
            _h: &mut [f64],
        ) -> Result<f64, hpsoga::EvaluationFailure> {
            g.fill(1.0); // every constraint violated
            Ok(x[0])
        }
    }
    let p = VectorConstrained::new(Growing(
        Bounds::uniform(1, 0.0, 1.0).unwrap(),
        AtomicUsize::new(1),
    ))
    .unwrap();
    assert_eq!(p.evaluate(&[0.5]).unwrap().violation, 1.0);
    p.inner().1.store(2, Ordering::Relaxed);
    let e = p.evaluate(&[0.5]).unwrap_err().to_string();
    assert!(
        e.contains("now has 2 inequality") && e.contains("1 and 0"),
        "{e}"
    );
    let mut g = [0.0; 2];
    assert!(
        p.evaluate_with_constraints(&[0.5], &mut g, &mut [])
            .is_err()
    );
}
