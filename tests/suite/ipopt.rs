//! IPOPT as the local stage's solver: known optima reached, the run's
//! rules kept (budget, bounds, bits on any thread count), a panic carried
//! out of IPOPT's frames; refused in a build without the `ipopt` feature.

use hpsoga::{LocalSearch, LocalSolver};

/// Without the feature, a stage that asks for IPOPT is refused when it is
/// validated, naming the feature, before any evaluation.
#[cfg(not(feature = "ipopt"))]
#[test]
fn ipopt_without_the_feature_is_refused_naming_it() {
    let e = LocalSearch::new()
        .solver(LocalSolver::Ipopt)
        .validate()
        .unwrap_err()
        .to_string();
    assert!(e.contains("ipopt feature"), "{e}");
    assert_eq!("ipopt".parse::<LocalSolver>().unwrap(), LocalSolver::Ipopt);
}

#[cfg(feature = "ipopt")]
mod with_the_feature {
    use super::*;
    use crate::common::{PRESSURE_VESSEL_OPTIMUM, pressure_vessel};
    use hpsoga::{
        Bounds, ConstrainedProblem, ConstraintCounts, De, EvaluationFailure, LocalStop, NoObserver,
        Parallelism, Problem, Pso, Report, Run, RunOptions, Termination, VectorConstrained,
    };

    fn ipopt() -> LocalSearch {
        LocalSearch::new().solver(LocalSolver::Ipopt)
    }

    fn run(problem: &dyn Problem, seed: u64, budget: u64, local: LocalSearch) -> Report {
        let options =
            RunOptions::new(Termination::new().max_evaluations(budget), seed).stage(local);
        Run::new(De::new().population(10), problem.bounds(), options)
            .unwrap()
            .minimize(problem, &mut NoObserver)
            .unwrap()
    }

    /// Hock and Schittkowski's problem 71: minimise
    /// `x0 x3 (x0 + x1 + x2) + x2` on [1, 5]^4 subject to
    /// `x0 x1 x2 x3 >= 25` and a sum of squares of exactly 40.
    struct Hs71(Bounds);

    impl ConstrainedProblem for Hs71 {
        fn bounds(&self) -> &Bounds {
            &self.0
        }
        fn constraint_counts(&self) -> ConstraintCounts {
            ConstraintCounts::new(1, 1)
        }
        fn objective_and_constraints(
            &self,
            x: &[f64],
            g: &mut [f64],
            h: &mut [f64],
        ) -> Result<f64, EvaluationFailure> {
            g[0] = 25.0 - x[0] * x[1] * x[2] * x[3];
            h[0] = x.iter().map(|v| v * v).sum::<f64>() - 40.0;
            Ok(x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2])
        }
    }

    /// HS71, with its equality, has the known optimum f = 17.0140173 at
    /// (1, 4.743, 3.8211, 1.3794) (Hock and Schittkowski 1981).
    #[test]
    fn ipopt_reaches_hock_and_schittkowskis_problem_71() {
        let problem = VectorConstrained::new(Hs71(Bounds::uniform(4, 1.0, 5.0).unwrap())).unwrap();
        let local = ipopt()
            .budget_share(0.8)
            .margin(0.0)
            .equality_tolerance(1e-9);
        let report = run(&problem, 3, 4_000, local);
        assert!(report.best.is_feasible(), "{report}");
        assert!(
            (report.best.objective - 17.014_017_3).abs() < 1e-5,
            "{report}"
        );
        let x = &report.best_point;
        for (a, b) in x.iter().zip([1.0, 4.743, 3.8211, 1.3794]) {
            assert!((a - b).abs() < 1e-3, "{x:?}");
        }
        let stage = report.local.unwrap();
        assert!(
            stage.starts.iter().any(|s| s.stop == LocalStop::Converged),
            "{stage:?}"
        );
    }

    /// The pressure vessel's known optimum, 5885.3328, from every seed.
    #[test]
    fn ipopt_reaches_the_pressure_vessels_optimum() {
        let problem = pressure_vessel();
        for seed in 0..3 {
            let report = run(&problem, seed, 30_000, ipopt());
            assert!(report.best.is_feasible(), "seed {seed}: {report}");
            let gap = report.best.objective / PRESSURE_VESSEL_OPTIMUM - 1.0;
            assert!(gap.abs() < 1e-5, "seed {seed}: gap {gap:e}");
            assert!(report.evaluations <= 30_000);
        }
    }

    /// `n` coordinates, each held above 0.5 by its own row: the problem
    /// declares that pattern (row i touches coordinate i only), or not.
    struct Diagonal {
        bounds: Bounds,
        declared: bool,
    }

    impl Problem for Diagonal {
        fn bounds(&self) -> &Bounds {
            &self.bounds
        }
        fn evaluate(&self, x: &[f64]) -> hpsoga::EvaluationResult {
            let v: f64 = x.iter().map(|v| (0.25 - v * v).max(0.0)).sum();
            Ok(hpsoga::Evaluation::new(x.iter().sum(), v))
        }
        fn constraint_counts(&self) -> ConstraintCounts {
            ConstraintCounts::new(self.bounds.dimension(), 0)
        }
        fn constraints(
            &self,
            x: &[f64],
            g: &mut [f64],
            _: &mut [f64],
        ) -> Result<(), EvaluationFailure> {
            for (g, v) in g.iter_mut().zip(x) {
                *g = 0.25 - v * v;
            }
            Ok(())
        }
        fn derivative_pattern(&self) -> Option<hpsoga::Sparsity> {
            let n = self.bounds.dimension();
            self.declared
                .then(|| hpsoga::Sparsity::new(n, n, (0..n).map(|i| (i, i)).collect()).unwrap())
        }
    }

    /// IPOPT given the problem's sparsity pattern ends where it ends with
    /// the dense Jacobian: on the optimum, every coordinate at 0.5, to the
    /// accuracy of forward differences.
    #[test]
    fn a_declared_pattern_gives_the_dense_answer() {
        let end = |declared| {
            let problem = Diagonal {
                bounds: Bounds::uniform(6, 0.0, 2.0).unwrap(),
                declared,
            };
            run(&problem, 2, 6_000, ipopt().budget_share(0.8).margin(0.0))
        };
        let (sparse, dense) = (end(true), end(false));
        for report in [&sparse, &dense] {
            assert!(report.best.is_feasible(), "{report}");
            assert!((report.best.objective - 3.0).abs() < 1e-5, "{report}");
        }
        for (a, b) in sparse.best_point.iter().zip(&dense.best_point) {
            assert!((a - b).abs() < 1e-5, "{a} {b}");
        }
    }

    /// Starts side by side on threads wait for one another inside IPOPT;
    /// the report is the same to the bit on one thread and on several.
    #[test]
    fn the_same_bits_on_one_thread_and_several() {
        let problem = pressure_vessel();
        let report = |parallelism| {
            let options = RunOptions::new(Termination::new().max_evaluations(20_000), 5)
                .parallelism(parallelism)
                .stage(ipopt().starts(3));
            Run::new(Pso::new().population(12), problem.bounds(), options)
                .unwrap()
                .minimize(&problem, &mut NoObserver)
                .unwrap()
        };
        let serial = report(Parallelism::Serial);
        let parallel = report(Parallelism::Parallel);
        assert!(serial.same_outcome(&parallel), "{serial}\n{parallel}");
        assert!(serial.local.as_ref().unwrap().starts.len() >= 2);
    }

    /// A panic in the problem's code while IPOPT is calling it reaches the
    /// caller as that panic, not an abort.
    #[test]
    fn a_panic_inside_ipopt_reaches_the_caller() {
        struct Fragile(Bounds);
        impl ConstrainedProblem for Fragile {
            fn bounds(&self) -> &Bounds {
                &self.0
            }
            fn constraint_counts(&self) -> ConstraintCounts {
                ConstraintCounts::new(1, 0)
            }
            fn objective_and_constraints(
                &self,
                x: &[f64],
                g: &mut [f64],
                _: &mut [f64],
            ) -> Result<f64, EvaluationFailure> {
                // The engine's points pass; the local stage's steps near
                // the optimum at (1, 1) do not.
                if (x[0] - 1.0).abs() < 1e-3 && (x[1] - 1.0).abs() < 1e-3 {
                    panic!("fragile near the optimum");
                }
                g[0] = 2.0 - x[0] - x[1];
                Ok(x[0] * x[0] + x[1] * x[1])
            }
        }
        let problem =
            VectorConstrained::new(Fragile(Bounds::uniform(2, -3.0, 3.0).unwrap())).unwrap();
        let caught = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            run(&problem, 1, 2_000, ipopt().budget_share(0.9).margin(0.0))
        }));
        let payload = caught.expect_err("the panic reached the caller");
        let message = payload
            .downcast_ref::<&str>()
            .copied()
            .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
            .unwrap_or("");
        assert!(message.contains("fragile"), "{message}");
    }
}
