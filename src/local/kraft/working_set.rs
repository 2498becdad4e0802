//! SLSQP's quadratic subproblem on a working set of its inequality rows.
//!
//! Each SLSQP step solves a least-squares problem (the quadratic model)
//! under the linearised inequality constraints and the bounds: for the
//! formation problem 351 rows and 2 x 151 bound rows, of which a few tens
//! bind. The subproblem's cost grows with the rows it carries (its
//! least-distance solver sweeps every row at each of its iterations), and
//! most rows hold with room to spare.
//!
//! The model is strictly convex (SLSQP's quasi-Newton matrix is positive
//! definite), so its minimiser under all the rows is unique; a minimiser
//! under some of the rows that satisfies the others is therefore the
//! minimiser under all of them. This solves on the rows that bind or
//! nearly bind now, or bound at the last step, checks the others at its
//! solution and adds those it breaks, until none is broken (constraint
//! generation). The step is the full subproblem's, up to rounding and
//! the tolerance below. Rows left out get the multiplier zero, which is
//! theirs in the full subproblem: they do not bind at its solution.
//!
//! Two cases are solved again on every row, as `lsq_` solves them,
//! because Kraft's least-distance solver decides them numerically: a
//! subproblem it finds inconsistent on the working set (inconsistent on
//! some rows means inconsistent on all of them in exact arithmetic, but
//! near the edge the verdict can differ, and SLSQP then relaxes the
//! subproblem), and a solve whose step breaks a row it carried by more
//! than `LOST`.

use std::os::raw::{c_double, c_int};

use super::translated::{lsei_, lsq_, lsq_objective};

/// Rows within this of binding (in SLSQP's scaled units: the unit box and
/// the stage's scaled constraints) start in the working set.
const NEAR: f64 = 1e-2;

/// A left-out row counts as broken when the step misses it by more than
/// this, relative to one plus the size of the row's terms (SLSQP's rows
/// here are of order one near their limits).
const BROKEN: f64 = 1e-10;

/// A row carried counts as broken when the step misses it by more than
/// this: far beyond the rounding of a sound solve.
const LOST: f64 = 1e-8;

/// What the subproblem remembers from one SLSQP step to the next: which
/// rows bound at the last solution.
#[derive(Debug, Default)]
pub(crate) struct WorkingSet {
    /// Per inequality row: whether it bound (a positive multiplier).
    general: Vec<bool>,
    /// Per variable: whether its lower bound bound.
    lower: Vec<bool>,
    /// Per variable: whether its upper bound bound.
    upper: Vec<bool>,
    /// Least-distance solves; rows carried and rows there were, summed
    /// over them.
    #[cfg(test)]
    pub(super) solves: u64,
    #[cfg(test)]
    pub(super) rows_carried: u64,
    #[cfg(test)]
    pub(super) rows_offered: u64,
    #[cfg(test)]
    pub(super) audit: Option<Audit>,
}

/// Every subproblem solved again on all its rows by `lsq_`, to compare.
/// Where `lsq_` solves it (its step breaks no row), the working set must
/// too, as well (no row broken, the model `|E x - f|^2` decreased as
/// much, to rounding); where `lsq_` finds it inconsistent, the working set
/// must too, or show a step that breaks no row. Where `lsq_` returns a
/// step that breaks rows it carried (Kraft's least-distance solver does
/// on some badly scaled subproblems), there is nothing to compare.
#[cfg(test)]
#[derive(Debug, Default)]
pub(super) struct Audit {
    pub(super) compared: usize,
    pub(super) full_unreliable: usize,
    pub(super) failures: Vec<String>,
}

/// `lsq_` itself without a working set, or on `working`'s rows.
///
/// # Safety
/// The pointers are `lsq_`'s, with the sizes it reads and writes.
#[allow(clippy::too_many_arguments)]
pub(super) unsafe fn lsq_on(
    working: Option<&mut WorkingSet>,
    m: *mut c_int,
    meq: *mut c_int,
    n: *mut c_int,
    nl: *mut c_int,
    la: *mut c_int,
    l: *mut c_double,
    g: *mut c_double,
    a: *mut c_double,
    b: *mut c_double,
    xl: *const c_double,
    xu: *const c_double,
    x: *mut c_double,
    y: *mut c_double,
    w: *mut c_double,
    jw: *mut c_int,
    mode: *mut c_int,
) {
    unsafe {
        match working {
            None => lsq_(m, meq, n, nl, la, l, g, a, b, xl, xu, x, y, w, jw, mode),
            Some(ws) => ws.lsq(m, meq, n, nl, la, l, g, a, b, xl, xu, x, y, w, jw, mode),
        }
    }
}

/// The rows of one solve: inequality rows by their index among the
/// inequalities, bounds by their variable (from 0).
#[derive(Default)]
struct Rows {
    general: Vec<usize>,
    lower: Vec<usize>,
    upper: Vec<usize>,
}

impl Rows {
    fn len(&self) -> usize {
        self.general.len() + self.lower.len() + self.upper.len()
    }
}

/// Every inequality row and every finite bound.
fn all_rows(rows: &mut Rows, mineq: usize, xl: &[f64], xu: &[f64]) {
    rows.general = (0..mineq).collect();
    rows.lower = (0..xl.len()).filter(|&j| xl[j].is_finite()).collect();
    rows.upper = (0..xu.len()).filter(|&j| xu[j].is_finite()).collect();
}

impl WorkingSet {
    /// `lsq_`'s contract (the same arguments, the same outputs: the step
    /// `x`, the multipliers `y`, `mode`), on a working set of the rows.
    ///
    /// # Safety
    /// The pointers are `lsq_`'s, with the sizes it reads and writes.
    #[allow(clippy::too_many_arguments)]
    pub(super) unsafe fn lsq(
        &mut self,
        m: *mut c_int,
        meq: *mut c_int,
        n: *mut c_int,
        nl: *mut c_int,
        la: *mut c_int,
        l: *mut c_double,
        g: *mut c_double,
        a: *mut c_double,
        b: *mut c_double,
        xl: *const c_double,
        xu: *const c_double,
        x: *mut c_double,
        y: *mut c_double,
        w: *mut c_double,
        jw: *mut c_int,
        mode: *mut c_int,
    ) {
        unsafe {
            let (m_, meq_, n_, la_) = (*m as usize, *meq as usize, *n as usize, *la as usize);
            let mineq = m_ - meq_;
            // A[i][j], row i and column j from 0, column-major.
            let at = |i: usize, j: usize| *a.add(i + j * la_);
            let b = std::slice::from_raw_parts(b, m_);
            let xl = std::slice::from_raw_parts(xl, n_);
            let xu = std::slice::from_raw_parts(xu, n_);
            self.general.resize(mineq, false);
            self.lower.resize(self.lower.len().max(n_), false);
            self.upper.resize(self.upper.len().max(n_), false);
            let mut rows = Rows::default();
            let mut general_in = vec![false; mineq];
            let mut lower_in = vec![false; n_];
            let mut upper_in = vec![false; n_];
            for i in 0..mineq {
                if b[meq_ + i] <= NEAR || self.general[i] {
                    general_in[i] = true;
                    rows.general.push(i);
                }
            }
            for j in 0..n_ {
                if xl[j].is_finite() && (-xl[j] <= NEAR || self.lower[j]) {
                    lower_in[j] = true;
                    rows.lower.push(j);
                }
                if xu[j].is_finite() && (xu[j] <= NEAR || self.upper[j]) {
                    upper_in[j] = true;
                    rows.upper.push(j);
                }
            }
            let offered = mineq
                + xl.iter().filter(|v| v.is_finite()).count()
                + xu.iter().filter(|v| v.is_finite()).count();
            loop {
                #[cfg(test)]
                {
                    self.solves += 1;
                    self.rows_carried += rows.len() as u64;
                    self.rows_offered += offered as u64;
                }
                let n3 = solve(
                    &rows,
                    (m, meq, n, nl, la),
                    (l, g, a, b),
                    (xl, xu),
                    x,
                    y,
                    w,
                    jw,
                    mode,
                );
                if *mode == 4 && rows.len() < offered {
                    // Inconsistent on these rows, so on all of them; but
                    // the verdict is numerical, and SLSQP then relaxes the
                    // subproblem: it must be the full subproblem's.
                    all_rows(&mut rows, mineq, xl, xu);
                    general_in.fill(true);
                    lower_in.fill(true);
                    upper_in.fill(true);
                    continue;
                }
                if *mode != 1 {
                    #[cfg(test)]
                    self.audit(&[m, meq, n, nl, la], [l, g, a], (b, xl, xu), None, *mode);
                    return;
                }
                let x_ = std::slice::from_raw_parts_mut(x, n_);
                // The rows left out that the step breaks join the set; a
                // row carried that it breaks (beyond rounding) means the
                // least-distance solver lost its way on these rows.
                let before = rows.len();
                let mut lost = false;
                for i in 0..mineq {
                    let (mut r, mut size) = (b[meq_ + i], 1.0 + b[meq_ + i].abs());
                    for (j, xj) in x_.iter().enumerate() {
                        let t = at(meq_ + i, j) * xj;
                        r += t;
                        size += t.abs();
                    }
                    if general_in[i] {
                        lost |= r < -LOST * size;
                    } else if r < -BROKEN * size {
                        general_in[i] = true;
                        rows.general.push(i);
                    }
                }
                for j in 0..n_ {
                    let (below, above) = (xl[j] - x_[j], x_[j] - xu[j]);
                    let size = 1.0 + x_[j].abs();
                    if lower_in[j] {
                        lost |= below > LOST * size;
                    } else if xl[j].is_finite() && below > BROKEN * size {
                        lower_in[j] = true;
                        rows.lower.push(j);
                    }
                    if upper_in[j] {
                        lost |= above > LOST * size;
                    } else if xu[j].is_finite() && above > BROKEN * size {
                        upper_in[j] = true;
                        rows.upper.push(j);
                    }
                }
                if lost && rows.len() < offered {
                    // Then the subproblem is solved on every row, as
                    // `lsq_` solves it.
                    all_rows(&mut rows, mineq, xl, xu);
                    general_in.fill(true);
                    lower_in.fill(true);
                    upper_in.fill(true);
                    continue;
                }
                if rows.len() == before {
                    // `lsq_`'s last act: the step clamped to its bounds.
                    for j in 0..n_ {
                        x_[j] = x_[j].max(xl[j]).min(xu[j]);
                    }
                    #[cfg(test)]
                    self.audit(
                        &[m, meq, n, nl, la],
                        [l, g, a],
                        (b, xl, xu),
                        Some(x_),
                        *mode,
                    );
                    let y = std::slice::from_raw_parts(y, m_ + 2 * n3);
                    for (i, bound) in self.general.iter_mut().enumerate() {
                        *bound = y[meq_ + i] > 0.0;
                    }
                    for j in 0..n3 {
                        self.lower[j] = y[m_ + j] > 0.0;
                        self.upper[j] = y[m_ + n3 + j] > 0.0;
                    }
                    return;
                }
                // Keep the rows in their order, so that the same rows give
                // the same bits however they joined.
                rows.general.sort_unstable();
                rows.lower.sort_unstable();
                rows.upper.sort_unstable();
            }
        }
    }
}

#[cfg(test)]
impl WorkingSet {
    /// Solves the subproblem on every row and compares with the working
    /// set's verdict `mode` and step `x`, when auditing.
    unsafe fn audit(
        &mut self,
        &[m, meq, n, nl, la]: &[*mut c_int; 5],
        [l, g, a]: [*mut c_double; 3],
        (b, xl, xu): (&[c_double], &[c_double], &[c_double]),
        x: Option<&[c_double]>,
        mode: c_int,
    ) {
        let Some(audit) = self.audit.as_mut() else {
            return;
        };
        unsafe {
            let (m_, meq_, n_, la_) = (*m as usize, *meq as usize, *n as usize, *la as usize);
            let mut x2 = vec![0.0; n_];
            let mut y2 = vec![0.0; m_ + 2 * n_];
            let mut w2 = vec![0.0; 4 * (n_ + 2) * (n_ + 2) + 4 * (m_ + 2 * n_ + 2) * (n_ + 3)];
            let mut jw2 = vec![0 as c_int; 4 * (m_ + 2 * n_) + 8];
            let mut b2 = b.to_vec();
            let mut mode2 = 0;
            lsq_(
                m,
                meq,
                n,
                nl,
                la,
                l,
                g,
                a,
                b2.as_mut_ptr(),
                xl.as_ptr(),
                xu.as_ptr(),
                x2.as_mut_ptr(),
                y2.as_mut_ptr(),
                w2.as_mut_ptr(),
                jw2.as_mut_ptr(),
                &raw mut mode2,
            );
            // `[E f]` as `lsq_` builds it: E column-major, n x n.
            let mut ef = vec![0.0; n_ * n_ + n_];
            lsq_objective(n, nl, l, g, ef.as_mut_ptr());
            let model = |x: &[f64]| {
                (0..n_)
                    .map(|i| {
                        let r: f64 = (0..n_).map(|j| ef[i + j * n_] * x[j]).sum();
                        (r - ef[n_ * n_ + i]).powi(2)
                    })
                    .sum::<f64>()
            };
            // The worst row broken, relative to one plus the size of its
            // terms (as the working set measures it).
            let broken = |x: &[f64]| {
                let mut worst = 0.0f64;
                for (i, bi) in b.iter().enumerate() {
                    let terms = (0..n_).map(|j| *a.add(i + j * la_) * x[j]);
                    let r = bi + terms.clone().sum::<f64>();
                    let size = 1.0 + bi.abs() + terms.map(f64::abs).sum::<f64>();
                    worst = worst.max(if i < meq_ { r.abs() } else { -r } / size);
                }
                (0..n_).fold(worst, |w, j| {
                    let size = 1.0 + x[j].abs();
                    w.max((xl[j] - x[j]) / size).max((x[j] - xu[j]) / size)
                })
            };
            const ROUNDING: f64 = LOST;
            let zero = vec![0.0; n_];
            // (the working set allows its carried rows `LOST`, and its
            // clamp to the bounds moves the step as much again)
            let solved = x.filter(|x| mode == 1 && broken(x) <= 10.0 * ROUNDING);
            let failure = match mode2 {
                1 if broken(&x2) <= ROUNDING => match solved {
                    None => Some(format!(
                        "mode {mode} where the full subproblem is solved: broken {:e} against {:e}",
                        x.map_or(-1.0, &broken),
                        broken(&x2)
                    )),
                    // The change of the model from the step 0 is what the
                    // step buys; the working set's must be the full one's
                    // within 1e-6 of it, beyond rounding on a value near
                    // |f|^2.
                    Some(x)
                        if model(x) - model(&x2)
                            > 1e-6 * (model(&zero) - model(&x2)).abs()
                                + 1e-8 * (1.0 + model(&zero)) =>
                    {
                        Some(format!(
                            "model {:e} against {:e}, from {:e}",
                            model(x),
                            model(&x2),
                            model(&zero)
                        ))
                    }
                    Some(_) => None,
                },
                4 if mode != 4 && solved.is_none() => Some(format!(
                    "mode {mode} where the full subproblem is inconsistent"
                )),
                1 => {
                    audit.full_unreliable += 1;
                    None
                }
                _ => None,
            };
            audit.compared += 1;
            audit.failures.extend(failure);
        }
    }
}

/// One least-squares solve on `rows`: `lsq_`'s construction of the
/// problem for LSEI with only those rows, then LSEI; the multipliers
/// scattered back to `lsq_`'s places (zero for the rows left out).
/// Returns `n3`, the variables whose bound multipliers `y` holds.
#[allow(clippy::too_many_arguments)]
unsafe fn solve(
    rows: &Rows,
    (m, meq, n, nl, la): (*mut c_int, *mut c_int, *mut c_int, *mut c_int, *mut c_int),
    (l, g, a, b): (*mut c_double, *mut c_double, *mut c_double, &[c_double]),
    (xl, xu): (&[c_double], &[c_double]),
    x: *mut c_double,
    y: *mut c_double,
    w: *mut c_double,
    jw: *mut c_int,
    mode: *mut c_int,
) -> usize {
    unsafe {
        let (m_, meq_, n_, la_) = (*m as usize, *meq as usize, *n as usize, *la as usize);
        let at = |i: usize, j: usize| *a.add(i + j * la_);
        // `[E f]` at w[0..n * n] and w[n * n..][..n], as `lsq_` has them.
        let n3 = lsq_objective(n, nl, l, g, w) as usize;
        let ie = 0;
        let if_ = n_ * n_;
        // The equality rows C and their right-hand side d = -b.
        let ic = if_ + n_;
        for j in 0..n_ {
            for i in 0..meq_ {
                *w.add(ic + i + j * meq_) = at(i, j);
            }
        }
        let id = ic + meq_ * n_;
        for (i, v) in b[..meq_].iter().enumerate() {
            *w.add(id + i) = -v;
        }
        // The inequality rows G (column-major, `mg` rows) and h, in the
        // order: inequality rows, lower bounds, upper bounds.
        let mg = rows.len();
        let ig = id + meq_;
        let ih = ig + mg * n_;
        for j in 0..n_ {
            std::ptr::write_bytes(w.add(ig + j * mg), 0, mg);
            for (k, &i) in rows.general.iter().enumerate() {
                *w.add(ig + k + j * mg) = at(meq_ + i, j);
            }
        }
        let lower_at = rows.general.len();
        let upper_at = lower_at + rows.lower.len();
        for (k, &i) in rows.general.iter().enumerate() {
            *w.add(ih + k) = -b[meq_ + i];
        }
        for (k, &j) in rows.lower.iter().enumerate() {
            *w.add(ig + lower_at + k + j * mg) = 1.0;
            *w.add(ih + lower_at + k) = xl[j];
        }
        for (k, &j) in rows.upper.iter().enumerate() {
            *w.add(ig + upper_at + k + j * mg) = -1.0;
            *w.add(ih + upper_at + k) = -xu[j];
        }
        let iw = ih + mg;
        let mut lc = meq_.max(1) as c_int;
        let mut mg_ = mg as c_int;
        let mut lg = mg.max(1) as c_int;
        let mut xnorm = 0.0;
        lsei_(
            w.add(ic),
            w.add(id),
            w.add(ie),
            w.add(if_),
            w.add(ig),
            w.add(ih),
            &raw mut lc,
            meq,
            n,
            n,
            &raw mut lg,
            &raw mut mg_,
            n,
            x,
            &raw mut xnorm,
            w.add(iw),
            jw,
            mode,
        );
        if *mode == 1 {
            let y = std::slice::from_raw_parts_mut(y, m_ + 2 * n3);
            y.fill(0.0);
            for (i, v) in y[..meq_].iter_mut().enumerate() {
                *v = *w.add(iw + i);
            }
            let at_g = iw + meq_;
            for (k, &i) in rows.general.iter().enumerate() {
                y[meq_ + i] = *w.add(at_g + k);
            }
            for (k, &j) in rows.lower.iter().enumerate().filter(|(_, j)| **j < n3) {
                y[m_ + j] = *w.add(at_g + lower_at + k);
            }
            for (k, &j) in rows.upper.iter().enumerate().filter(|(_, j)| **j < n3) {
                y[m_ + n3 + j] = *w.add(at_g + upper_at + k);
            }
        }
        n3
    }
}

#[cfg(test)]
#[path = "working_set_tests.rs"]
mod tests;
