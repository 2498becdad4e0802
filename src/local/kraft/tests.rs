//! The copy against the original: the `slsqp` crate 1.0.2, whose code
//! `translated.rs` copies, must visit the same points, bit for bit, and
//! end with the same point, value and status.

use std::cell::{Cell, RefCell};

use proptest::prelude::*;

use super::*;
use crate::lanes::Simd;

thread_local! {
    /// The instruction set this thread's kernels run on, when a test
    /// forces one.
    static FORCED: Cell<Option<Simd>> = const { Cell::new(None) };
}

/// The level a test forced on this thread, if any.
pub(super) fn forced() -> Option<Simd> {
    FORCED.with(|f| f.get())
}

/// Runs `f` with the kernels on each level this CPU has.
fn on_every_level(mut f: impl FnMut(Simd)) {
    for simd in Simd::available() {
        FORCED.with(|c| c.set(Some(simd)));
        f(simd);
        FORCED.with(|c| c.set(None));
    }
}

/// A smooth problem with coupled variables and a mix of linear and
/// quadratic inequality constraints, some violated at the start, with
/// exact gradients.
#[derive(Debug, Clone)]
struct Case {
    weights: Vec<f64>,
    centre: Vec<f64>,
    coupling: f64,
    /// `w . x <= r`
    linear: Vec<(Vec<f64>, f64)>,
    /// `|x - p|^2 <= rho`
    balls: Vec<(Vec<f64>, f64)>,
    start: Vec<f64>,
    bounds: Vec<(f64, f64)>,
}

impl Case {
    fn objective(&self, x: &[f64], g: Option<&mut [f64]>) -> f64 {
        let terms = x.iter().zip(&self.centre).zip(&self.weights);
        let mut value: f64 = terms.clone().map(|((x, c), w)| w * (x - c) * (x - c)).sum();
        for pair in x.windows(2) {
            value += self.coupling * pair[0] * pair[1] * pair[1];
        }
        if let Some(g) = g {
            for (g, ((x, c), w)) in g.iter_mut().zip(terms) {
                *g = 2.0 * w * (x - c);
            }
            for (i, pair) in x.windows(2).enumerate() {
                g[i] += self.coupling * pair[1] * pair[1];
                g[i + 1] += 2.0 * self.coupling * pair[0] * pair[1];
            }
        }
        value
    }

    fn constraint(&self, k: usize, x: &[f64], g: Option<&mut [f64]>) -> f64 {
        if let Some((w, r)) = self.linear.get(k) {
            if let Some(g) = g {
                g.copy_from_slice(w);
            }
            return w.iter().zip(x).map(|(w, x)| w * x).sum::<f64>() - r;
        }
        let (p, rho) = &self.balls[k - self.linear.len()];
        if let Some(g) = g {
            for ((g, x), p) in g.iter_mut().zip(x).zip(p) {
                *g = 2.0 * (x - p);
            }
        }
        x.iter().zip(p).map(|(x, p)| (x - p) * (x - p)).sum::<f64>() - rho
    }

    fn constraints(&self) -> usize {
        self.linear.len() + self.balls.len()
    }
}

/// What one solver did: every point it asked for, in order, as bits, and
/// how it ended.
#[derive(Debug, PartialEq)]
struct Trace {
    points: Vec<Vec<u64>>,
    end: (String, Vec<u64>, u64),
}

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

type Callback<'c> = Box<dyn Fn(&[f64], Option<&mut [f64]>, &mut ()) -> f64 + 'c>;

fn callbacks<'c>(case: &'c Case, log: &'c RefCell<Vec<Vec<u64>>>) -> Vec<Callback<'c>> {
    (0..case.constraints())
        .map(|k| {
            Box::new(move |x: &[f64], g: Option<&mut [f64]>, _: &mut ()| {
                log.borrow_mut().push(bits(x));
                case.constraint(k, x, g)
            }) as Callback<'c>
        })
        .collect()
}

type Objective<'c> = &'c dyn Fn(&[f64], Option<&mut [f64]>, &mut ()) -> f64;

/// How a solver ended: its status, point and value, as bits.
type End = (String, Vec<u64>, u64);

/// A solver's status with its last point and value, as `minimize` returns
/// it on either side.
type Outcome<S> = (S, Vec<f64>, f64);

fn ended<S: std::fmt::Debug, F: std::fmt::Debug>(outcome: Result<Outcome<S>, Outcome<F>>) -> End {
    match outcome {
        Ok((s, x, f)) => (format!("{s:?}"), bits(&x), f.to_bits()),
        Err((s, x, f)) => (format!("{s:?}"), bits(&x), f.to_bits()),
    }
}

/// Runs `solve` on `case` with callbacks that log every point asked for.
fn trace(case: &Case, solve: impl FnOnce(Objective<'_>, &[Callback<'_>]) -> End) -> Trace {
    let log = RefCell::new(Vec::new());
    let objective = |x: &[f64], g: Option<&mut [f64]>, _: &mut ()| {
        log.borrow_mut().push(bits(x));
        case.objective(x, g)
    };
    let constraints = callbacks(case, &log);
    let end = solve(&objective, &constraints);
    drop(constraints);
    Trace {
        points: log.into_inner(),
        end,
    }
}

fn copy_trace(case: &Case, evaluations: usize, ftol_rel: f64) -> Trace {
    working_trace(case, evaluations, ftol_rel, None)
}

fn working_trace(
    case: &Case,
    evaluations: usize,
    ftol_rel: f64,
    working: Option<&mut WorkingSet>,
) -> Trace {
    trace(case, |objective, constraints| {
        let tols = StopTols {
            ftol_rel,
            ..StopTols::default()
        };
        ended(minimize(
            objective,
            &case.start,
            &case.bounds,
            constraints,
            (),
            evaluations,
            Some(tols),
            working,
        ))
    })
}

fn original_trace(case: &Case, evaluations: usize, ftol_rel: f64) -> Trace {
    trace(case, |objective, constraints| {
        let tols = slsqp::StopTols {
            ftol_rel,
            ..slsqp::StopTols::default()
        };
        ended(slsqp::minimize(
            objective,
            &case.start,
            &case.bounds,
            constraints,
            (),
            evaluations,
            Some(tols),
        ))
    })
}

fn case_strategy() -> impl Strategy<Value = Case> {
    (4usize..40, 0usize..40, 0usize..12).prop_flat_map(|(n, linear, balls)| {
        let vector = move || prop::collection::vec(-1.0f64..1.0, n);
        (
            prop::collection::vec(0.1f64..10.0, n),
            vector(),
            -0.5f64..0.5,
            prop::collection::vec((vector(), -0.5f64..1.0), linear),
            prop::collection::vec((vector(), 0.2f64..2.0), balls),
            vector(),
            prop::collection::vec((0.5f64..1.5, 0.5f64..1.5), n),
        )
            .prop_map(
                |(weights, centre, coupling, linear, balls, start, widths)| {
                    let bounds: Vec<(f64, f64)> = widths.iter().map(|&(l, u)| (-l, u)).collect();
                    let start = start
                        .iter()
                        .zip(&bounds)
                        .map(|(s, &(l, u))| s.clamp(l, u))
                        .collect();
                    Case {
                        weights,
                        centre,
                        coupling,
                        linear,
                        balls,
                        start,
                        bounds,
                    }
                },
            )
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn the_copy_visits_the_originals_points_to_the_bit(case in case_strategy()) {
        let original = original_trace(&case, 300, 1e-10);
        prop_assert!(!original.points.is_empty());
        let mut result = Ok(());
        on_every_level(|simd| {
            let copy = copy_trace(&case, 300, 1e-10);
            if result.is_ok() && copy != original {
                result = Err(TestCaseError::fail(format!("{simd:?}: the copy took another path")));
            }
        });
        result?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Along whole runs, feasible or not, each subproblem the working set
    /// solves has the verdict of the same subproblem solved on every row,
    /// and a step as good.
    #[test]
    fn the_working_set_takes_the_full_subproblems_steps(case in case_strategy()) {
        let mut ws = WorkingSet::default();
        ws.audit = Some(Default::default());
        working_trace(&case, 300, 1e-10, Some(&mut ws));
        let audit = ws.audit.as_ref().unwrap();
        prop_assert!(audit.compared > 0);
        prop_assert!(audit.failures.is_empty(), "{:?}", audit);
        prop_assert!(ws.rows_carried <= ws.rows_offered);
    }
}

/// A case the size of the reference scenario's (151 variables, 351
/// constraints, every bound a row of the subproblem): the grouped loops
/// run many full groups and a remainder.
#[test]
fn the_copy_matches_the_original_at_the_reference_size() {
    let n = 151;
    let wave = |i: usize, k: usize| ((i * 7 + k * 13) % 17) as f64 / 8.0 - 1.0;
    let case = Case {
        weights: (0..n).map(|i| 1.0 + (i % 5) as f64).collect(),
        centre: (0..n).map(|i| wave(i, 1)).collect(),
        coupling: 0.2,
        linear: (0..300)
            .map(|k| ((0..n).map(|i| wave(i, k) / 4.0).collect(), 0.1))
            .collect(),
        balls: (0..51)
            .map(|k| ((0..n).map(|i| wave(i, k + 3) / 2.0).collect(), 30.0))
            .collect(),
        start: vec![0.0; n],
        bounds: vec![(-1.0, 1.0); n],
    };
    let original = original_trace(&case, 150, 1e-12);
    // Each step asks for the objective and all 351 constraints.
    assert!(
        original.points.len() > 10 * 352,
        "{}",
        original.points.len()
    );
    on_every_level(|simd| {
        let copy = copy_trace(&case, 150, 1e-12);
        assert!(copy == original, "{simd:?}: the copy took another path");
    });
}
