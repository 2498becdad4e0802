//! Derivatives a problem offers: the sparsity pattern's rules, and the
//! checker against central differences, on problems whose derivatives are
//! known in closed form.

use hpsoga::{
    Bounds, ConstraintCounts, Error, Evaluation, EvaluationFailure, EvaluationResult, Problem,
    Sparsity, check_derivatives,
};
use proptest::prelude::*;

/// f = x0^2 x1 + sin(x2), g0 = x0 x1 - 1, g1 = exp(x2) - 2 (g1 ignores x0
/// and x1: a sparse pattern), with a switch that makes one entry wrong
/// and one that leaves an entry out of the pattern.
struct Smooth {
    bounds: Bounds,
    wrong: bool,
    missing: bool,
    infinite: bool,
}

impl Smooth {
    fn new() -> Self {
        Smooth {
            bounds: Bounds::uniform(3, -2.0, 2.0).unwrap(),
            wrong: false,
            missing: false,
            infinite: false,
        }
    }
}

impl Problem for Smooth {
    fn bounds(&self) -> &Bounds {
        &self.bounds
    }
    fn evaluate(&self, x: &[f64]) -> EvaluationResult {
        Ok(Evaluation::feasible(x[0] * x[0] * x[1] + x[2].sin()))
    }
    fn constraint_counts(&self) -> ConstraintCounts {
        ConstraintCounts::new(2, 0)
    }
    fn constraints(
        &self,
        x: &[f64],
        g: &mut [f64],
        _: &mut [f64],
    ) -> Result<(), EvaluationFailure> {
        g[0] = x[0] * x[1] - 1.0;
        g[1] = x[2].exp() - 2.0;
        Ok(())
    }
    fn derivative_pattern(&self) -> Option<Sparsity> {
        let mut entries = vec![(0, 0), (0, 1), (1, 2)];
        if self.missing {
            entries.remove(1);
        }
        Some(Sparsity::new(2, 3, entries).unwrap())
    }
    fn derivatives(
        &self,
        x: &[f64],
        grad: &mut [f64],
        jac: &mut [f64],
    ) -> Result<(), EvaluationFailure> {
        grad[0] = 2.0 * x[0] * x[1];
        grad[1] = x[0] * x[0];
        grad[2] = x[2].cos();
        let mut entries = vec![x[1], x[0], x[2].exp()];
        if self.wrong {
            entries[2] *= 1.5;
        }
        if self.missing {
            entries.remove(1);
        }
        if self.infinite {
            entries[0] = f64::INFINITY;
        }
        jac.copy_from_slice(&entries);
        Ok(())
    }
}

#[test]
fn exact_derivatives_pass_the_check_to_rounding() {
    let p = Smooth::new();
    for x in [[0.3, -0.7, 0.2], [1.9, 1.2, -1.5], [-2.0, 2.0, 2.0]] {
        let c = check_derivatives(&p, &x, None).unwrap();
        assert!(c.worst_error() < 1e-7, "{x:?}: {:?}", c.worst());
        assert_eq!(c.entries, 3 * 3);
        assert_eq!(c.evaluations, 7);
        // The entries the pattern leaves out are zero to rounding.
        assert!(c.outside_pattern.unwrap().estimate.abs() < 1e-9);
    }
}

#[test]
fn the_check_names_a_wrong_entry_and_an_entry_missing_from_the_pattern() {
    let x = [0.3, -0.7, 0.2];
    let wrong = Smooth {
        wrong: true,
        ..Smooth::new()
    };
    let worst = check_derivatives(&wrong, &x, None)
        .unwrap()
        .worst()
        .unwrap();
    assert_eq!((worst.row, worst.column), (Some(1), 2));
    // exp(0.2) against 1.5 exp(0.2): a third of the larger.
    assert!((worst.error - 1.0 / 3.0).abs() < 1e-6, "{worst:?}");

    let missing = Smooth {
        missing: true,
        ..Smooth::new()
    };
    let c = check_derivatives(&missing, &x, None).unwrap();
    let out = c.outside_pattern.unwrap();
    assert_eq!((out.row, out.column, out.given), (Some(0), 1, 0.0));
    assert!((out.estimate - 0.3).abs() < 1e-8, "{out:?}");
}

#[test]
fn bad_derivatives_and_bad_calls_are_errors_that_name_the_value() {
    let x = [0.3, -0.7, 0.2];
    let infinite = Smooth {
        infinite: true,
        ..Smooth::new()
    };
    let e = check_derivatives(&infinite, &x, None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("Jacobian entry = (0, 0) = inf"), "{e}");
    let p = Smooth::new();
    let e = check_derivatives(&p, &[0.0; 2], None).unwrap_err();
    assert!(
        matches!(
            e,
            Error::LengthMismatch {
                actual: 2,
                expected: 3,
                ..
            }
        ),
        "{e}"
    );
    let e = check_derivatives(&p, &[3.0, 0.0, 0.0], None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("inside the problem's bounds"), "{e}");
    let e = check_derivatives(&p, &x, Some(-1.0))
        .unwrap_err()
        .to_string();
    assert!(e.contains("step = -1"), "{e}");
    // A problem with no derivatives says so.
    let sphere = hpsoga::testfns::Sphere::new(3).unwrap();
    let e = check_derivatives(&sphere, &x, None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("derivative_pattern is Some"), "{e}");
    assert!(sphere.derivatives(&x, &mut [0.0; 3], &mut []).is_err());
}

/// A pattern of the wrong shape for its problem is refused.
#[test]
fn a_pattern_that_does_not_fit_the_problem_is_refused() {
    struct Misfit(Smooth);
    impl Problem for Misfit {
        fn bounds(&self) -> &Bounds {
            self.0.bounds()
        }
        fn evaluate(&self, x: &[f64]) -> EvaluationResult {
            self.0.evaluate(x)
        }
        fn constraint_counts(&self) -> ConstraintCounts {
            self.0.constraint_counts()
        }
        fn derivative_pattern(&self) -> Option<Sparsity> {
            Some(Sparsity::dense(3, 3))
        }
    }
    let e = check_derivatives(&Misfit(Smooth::new()), &[0.0; 3], None)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("3 x 3 for 2 constraints and 3 coordinates"),
        "{e}"
    );
}

proptest! {
    /// `Sparsity::new` accepts exactly the sorted, distinct, in-range
    /// entries; rows and offsets partition them; a scatter puts every
    /// value at its entry and zeros elsewhere.
    #[test]
    fn sparsity_keeps_its_entries_in_order(
        rows in 0usize..6, columns in 1usize..6,
        raw in proptest::collection::vec((0usize..7, 0usize..7), 0..20),
    ) {
        let sorted_in_range = raw.windows(2).all(|w| w[0] < w[1])
            && raw.iter().all(|&(r, c)| r < rows && c < columns);
        match Sparsity::new(rows, columns, raw.clone()) {
            Ok(p) => {
                prop_assert!(sorted_in_range);
                prop_assert_eq!(p.entries(), &raw[..]);
                let mut seen = 0;
                for r in 0..rows {
                    prop_assert_eq!(p.row_offset(r), seen);
                    prop_assert!(p.row(r).iter().all(|&(rr, _)| rr == r));
                    seen += p.row(r).len();
                }
                prop_assert_eq!(seen, p.len());
                let values: Vec<f64> = (0..p.len()).map(|k| k as f64 + 1.0).collect();
                let mut dense = vec![-1.0; rows * columns];
                p.scatter(&values, &mut dense);
                for (k, &(r, c)) in raw.iter().enumerate() {
                    prop_assert_eq!(dense[r * columns + c], k as f64 + 1.0);
                }
                prop_assert_eq!(dense.iter().filter(|&&v| v != 0.0).count(), raw.len());
            }
            Err(_) => prop_assert!(!sorted_in_range),
        }
    }
}
