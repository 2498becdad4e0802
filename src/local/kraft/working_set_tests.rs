//! The working set's subproblem against `lsq_` on every row: the same
//! verdict, the same step and the same multipliers, to rounding.

use std::os::raw::c_int;

use proptest::prelude::*;

use super::{WorkingSet, lsq_on};

/// One subproblem as SLSQP hands it to `lsq_`: the packed factors of a
/// positive definite matrix, a gradient, `meq` equality and some
/// inequality rows `a x + b (= or >=) 0`, bounds on the step.
#[derive(Debug, Clone)]
struct Subproblem {
    n: usize,
    meq: usize,
    /// Packed `L D L'` by columns: each column's diagonal `d`, then the
    /// column of `L` below it.
    factors: Vec<f64>,
    gradient: Vec<f64>,
    /// Row-major, `meq` equality rows first.
    rows: Vec<Vec<f64>>,
    values: Vec<f64>,
    lower: Vec<f64>,
    upper: Vec<f64>,
}

#[derive(Debug, PartialEq)]
struct Answer {
    mode: c_int,
    step: Vec<f64>,
    multipliers: Vec<f64>,
}

impl Subproblem {
    fn solve(&self, working: Option<&mut WorkingSet>) -> Answer {
        let n = self.n;
        let m = self.rows.len();
        let la = m.max(1);
        let mut a = vec![0.0; la * (n + 1)];
        for (i, row) in self.rows.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                a[i + j * la] = *v;
            }
        }
        let mut l = self.factors.clone();
        let mut g = self.gradient.clone();
        let mut b = self.values.clone();
        let mut x = vec![0.0; n];
        let mut y = vec![0.0; m + 2 * n];
        let mut w = vec![0.0; 4 * (n + 2) * (n + 2) + 4 * (m + 2 * n + 2) * (n + 3) + 100];
        let mut jw = vec![0 as c_int; 4 * (m + 2 * n) + 100];
        let (mut m_, mut meq, mut n_) = (m as c_int, self.meq as c_int, n as c_int);
        let mut nl = (n * (n + 1) / 2 + 1) as c_int;
        let mut la_ = la as c_int;
        let mut mode: c_int = 0;
        // SAFETY: every array has the size `lsq_` reads and writes.
        unsafe {
            lsq_on(
                working,
                &raw mut m_,
                &raw mut meq,
                &raw mut n_,
                &raw mut nl,
                &raw mut la_,
                l.as_mut_ptr(),
                g.as_mut_ptr(),
                a.as_mut_ptr(),
                b.as_mut_ptr(),
                self.lower.as_ptr(),
                self.upper.as_ptr(),
                x.as_mut_ptr(),
                y.as_mut_ptr(),
                w.as_mut_ptr(),
                jw.as_mut_ptr(),
                &raw mut mode,
            );
        }
        Answer {
            mode,
            step: x,
            multipliers: y,
        }
    }
}

fn subproblem() -> impl Strategy<Value = Subproblem> {
    (2usize..12, 0usize..3, 0usize..40).prop_flat_map(|(n, meq, mineq)| {
        let meq = meq.min(n - 1);
        let packed = n * (n + 1) / 2;
        (
            prop::collection::vec(-0.5f64..0.5, packed),
            prop::collection::vec(0.2f64..3.0, n),
            prop::collection::vec(-2.0f64..2.0, n),
            prop::collection::vec(prop::collection::vec(-1.0f64..1.0, n), meq + mineq),
            prop::collection::vec(-0.3f64..1.0, meq + mineq),
            prop::collection::vec((0.01f64..1.0, 0.01f64..1.0, 0u8..8), n),
        )
            .prop_map(move |(below, diagonal, gradient, rows, values, widths)| {
                // Column i: its diagonal, then n - 1 - i entries below it.
                let mut factors = Vec::with_capacity(packed + 1);
                let mut k = 0;
                for (i, d) in diagonal.iter().enumerate() {
                    factors.push(*d);
                    factors.extend_from_slice(&below[k..k + n - 1 - i]);
                    k += n - i;
                }
                factors.push(0.0);
                let infinite =
                    |v: f64, flag: bool| if flag { v.signum() * f64::INFINITY } else { v };
                Subproblem {
                    n,
                    meq,
                    factors,
                    gradient,
                    rows,
                    values,
                    // Some bounds infinite, as a problem's may be.
                    lower: widths
                        .iter()
                        .map(|&(l, _, f)| infinite(-l, f == 0))
                        .collect(),
                    upper: widths
                        .iter()
                        .map(|&(_, u, f)| infinite(u, f == 1))
                        .collect(),
                }
            })
    })
}

fn close(a: &[f64], b: &[f64], tolerance: f64) -> bool {
    let scale = a.iter().chain(b).fold(1.0f64, |s, v| s.max(v.abs()));
    a.iter()
        .zip(b)
        .all(|(x, y)| (x - y).abs() <= tolerance * scale)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn the_working_set_solves_the_full_subproblem(p in subproblem()) {
        let full = p.solve(None);
        let mut ws = WorkingSet::default();
        let working = p.solve(Some(&mut ws));
        prop_assert_eq!(working.mode, full.mode);
        if full.mode == 1 {
            prop_assert!(close(&working.step, &full.step, 1e-8), "{:?}\n{:?}", working.step, full.step);
            prop_assert!(
                close(&working.multipliers, &full.multipliers, 1e-6),
                "{:?}\n{:?}", working.multipliers, full.multipliers
            );
            // Bounds hold, as `lsq_`'s clamp makes them.
            for ((x, l), u) in working.step.iter().zip(&p.lower).zip(&p.upper) {
                prop_assert!(*l <= *x && *x <= *u);
            }
        }
        // Again, now with the rows that bound remembered from the first.
        let again = p.solve(Some(&mut ws));
        prop_assert_eq!(again.mode, full.mode);
        if full.mode == 1 {
            prop_assert!(close(&again.step, &full.step, 1e-8));
        }
    }
}

/// Rows far from binding at the start are left out of the first solve;
/// a step that breaks one brings it back.
#[test]
fn a_broken_row_left_out_joins_the_set() {
    // The model 0.5 |d|^2 - 2 d0 in the box [-1, 1]^2, under
    // d0 + d1 + 0.5 >= 0 and 0.9 - d0 >= 0: both rows and every bound hold
    // with more than `NEAR` to spare at d = 0, so the first solve carries
    // none and steps to (2, 0), which breaks the second row and d0's
    // upper bound; the second solve binds the row at (0.9, 0).
    let p = Subproblem {
        n: 2,
        meq: 0,
        factors: vec![1.0, 0.0, 1.0, 0.0],
        gradient: vec![-2.0, 0.0],
        rows: vec![vec![1.0, 1.0], vec![-1.0, 0.0]],
        values: vec![0.5, 0.9],
        lower: vec![-1.0, -1.0],
        upper: vec![1.0, 1.0],
    };
    let mut ws = WorkingSet::default();
    let answer = p.solve(Some(&mut ws));
    assert_eq!(answer.mode, 1);
    assert!((answer.step[0] - 0.9).abs() < 1e-12, "{:?}", answer.step);
    assert!(answer.step[1].abs() < 1e-12, "{:?}", answer.step);
    assert!(answer.multipliers[1] > 0.0, "{:?}", answer.multipliers);
    assert_eq!(answer.multipliers[0], 0.0);
    assert_eq!(ws.solves, 2);
    assert_eq!(p.solve(None), answer);
}
