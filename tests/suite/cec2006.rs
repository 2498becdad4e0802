//! The CEC 2006 problems: each best known point (from the competition's
//! report) is feasible and attains the best known value under the
//! crate's definitions, which is what ties them to the report's; the
//! definitions also agreed with pygmo's `cec2006` to rounding (1.5e-14
//! relative at worst) on 200 random points per problem when they were
//! written. Problem numbers outside 1 to 13 are refused by name.

use hpsoga::testfns::Cec2006;
use hpsoga::{Error, Lshade, Optimizer, Problem, Termination};

#[test]
fn each_best_known_point_is_feasible_and_attains_the_best_known_value() {
    let all = Cec2006::all();
    assert_eq!(all.len(), 13);
    for g in all {
        let problem = Cec2006::problem(g.number()).unwrap();
        let x = g.best_known_point();
        assert_eq!(x.len(), problem.dimension(), "{}", g.name());
        assert!(problem.bounds().contains(&x), "{}", g.name());
        let e = problem.evaluate(&x).unwrap();
        // g07's point is on its constraints to the last digit the report
        // prints: 6e-14 outside.
        assert!(
            e.violation <= 1e-12,
            "{}: violation {}",
            g.name(),
            e.violation
        );
        let error = (e.objective - g.best_known()).abs();
        assert!(
            error <= 1e-9 * g.best_known().abs().max(1.0),
            "{}: {} against {}",
            g.name(),
            e.objective,
            g.best_known()
        );
    }
}

#[test]
fn numbers_outside_the_suite_are_refused_by_name() {
    for n in [0, 14, usize::MAX] {
        match Cec2006::new(n) {
            Err(Error::InvalidSetting { name, value, .. }) => {
                assert_eq!(name, "CEC 2006 problem");
                assert_eq!(value, n.to_string());
            }
            other => panic!("{n}: {other:?}"),
        }
    }
}

/// Three problems of different kinds (a bounded optimum, a thin crescent,
/// a multimodal objective), solved by jSO under Deb's rules within a tenth
/// of the competition's budget, as its table in docs/benchmarks.md says.
#[test]
fn jso_solves_three_problems_within_a_tenth_of_the_budget() {
    for n in [4, 6, 8] {
        let g = Cec2006::new(n).unwrap();
        let problem = Cec2006::problem(n).unwrap();
        let engine = Lshade::jso(problem.dimension());
        let report = engine
            .minimize(&problem, &Termination::new().max_evaluations(50_000), 1)
            .unwrap();
        assert!(report.best.is_feasible(), "{}", g.name());
        let error = report.best.objective - g.best_known();
        assert!(
            error <= 1e-4 * g.best_known().abs(),
            "{}: {error}",
            g.name()
        );
    }
}
