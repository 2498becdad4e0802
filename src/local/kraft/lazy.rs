//! NNLS's free columns, transformed only once they may enter the
//! positive set.
//!
//! The translation applies each Householder reflection and each removal's
//! Givens rotations to every free column, so that the next iteration can
//! compute every free column's dual value `w_j` from the transformed
//! columns and pick the largest. Most free columns never enter: in the
//! formation problem's subproblems (653 columns of 152 rows) the positive
//! set ends with a median of 36, after a median of 54 iterations.
//! [`LazyColumns`] leaves the other columns as they were and logs the
//! transformations instead:
//!
//! - a column that has taken none of them (a *pristine* column) gets an
//!   estimate of its dual value, `E_j . r`, where `r` is the residual in
//!   the original coordinates: the logged transformations, transposed and
//!   in reverse order, applied to the transformed right side's lower rows.
//!   In exact arithmetic this is `w_j`. One pass over the pristine columns
//!   replaces the translation's three (the sums, then each reflection's
//!   sums and updates);
//! - with a bound `delta_j` on the estimate's rounding error (far above
//!   it, see [`ESTIMATE_TOLERANCE`]), a pristine column whose estimate
//!   plus `delta_j` falls short of the largest dual value known to be
//!   reached (or cannot be positive) cannot be the one the translation
//!   picks. Any other is *caught up*: it takes every logged transformation
//!   in order, exactly as the translation would have applied them, and
//!   its dual value is then computed as the translation computes it. The
//!   columns with the next largest estimates catch up alongside
//!   ([`SPECULATE`]), since a reflection of one column is one chain of
//!   dependent additions and sixteen side by side cost little more;
//! - the scan for the largest dual value then runs over the caught-up
//!   columns only, and finds the column the translation finds.
//!
//! A caught-up column gets every later transformation as it comes, as in
//! the translation. Each element of every column that is ever read thus
//! goes through the same operations in the same order, and every value the
//! solver returns keeps its bits; what differs is only the content of the
//! columns never read, and of the dual vector's entries for them, which
//! the solver's callers do not read (`tests.rs` checks every iterate
//! against the `slsqp` crate).
//!
//! Rows and columns are counted from 1: element `(r, c)` of the matrix
//! lies at `a.offset(r + c * lda)`, as in the translation.

use core::ffi::c_int;

use super::side_by_side::{GROUP, dot_columns, householder_columns, level};
use crate::lanes::Simd;

/// `delta_j / (|E_j| |b_lower|)`, where `b_lower` is the transformed
/// right side's rows that the dual values sum over: the relative bound on
/// the estimate's error against the translation's dual value. Both are
/// sums over `m` products of values that went through at most `3 n`
/// orthogonal transformations, each backward stable, so that their errors
/// are of order `k m eps |E_j| |b_lower|`: below `1e-11` for the `k` and
/// `m` the solver meets, and at most `2.5e-16` measured on the formation
/// problem's subproblems. The bound is a thousand times the first; a
/// larger one only catches up more columns.
const ESTIMATE_TOLERANCE: f64 = 1e-8;

/// Fewer columns than this catch up one at a time; more, `GROUP` at a
/// time through the Householder kernel, padded with zero columns. A
/// reflection of one column is one chain of dependent additions, so that
/// the kernel's sixteen chains cost about as much as four alone.
const LOCKSTEP_FROM: usize = 4;

/// How many columns catch up together: those that may be picked, and
/// as many more of the largest estimates.
const SPECULATE: usize = 8;

/// One logged transformation.
enum Transform {
    /// `h12_` in mode 2 with pivot row `pivot`, rows `pivot + 1..=m`,
    /// vector `u` (1-based, as a column), pivot part `up` and `b = 1 /
    /// (up * u[pivot])`, as the translation applies it to each free
    /// column.
    Reflection {
        pivot: usize,
        u: Vec<f64>,
        up: f64,
        b: f64,
    },
    /// Givens rotations: rotation `k` (from 0) acts on rows `first + k -
    /// 1` and `first + k`.
    Rotations {
        first: usize,
        rotations: Vec<(f64, f64)>,
    },
}

/// The logged transformations and which columns took them; see the
/// [module](self) documentation.
pub(super) struct LazyColumns {
    a: *mut f64,
    lda: usize,
    m: usize,
    /// Whether column `j` (from 1) still holds its original values.
    pristine: Vec<bool>,
    /// `|E_j|` of each column, as it was.
    norms: Vec<f64>,
    /// `|b_lower|`, the norm of the transformed right side's rows that
    /// the dual values sum over, at the last [`duals`](Self::duals).
    lower_norm: f64,
    log: Vec<Transform>,
    /// Each pristine free column's estimate, by column.
    estimates: Vec<f64>,
    /// The residual in the original coordinates (1-based).
    residual: Vec<f64>,
    /// `GROUP` columns of `m` zeros, which pad a group of columns for the
    /// kernels: every sum over one is zero, so the kernels leave it be.
    zeros: Vec<f64>,
}

impl LazyColumns {
    /// Every one of the `n` columns of the `m`-row matrix `a` (leading
    /// dimension `lda`) pristine.
    ///
    /// # Safety
    /// `a` addresses a matrix of that size.
    pub(super) unsafe fn new(a: *mut f64, lda: c_int, m: c_int, n: c_int) -> Self {
        let (lda, m, n) = (lda as usize, m.max(0) as usize, n.max(0) as usize);
        let mut norms = vec![0.0; n + 1];
        for (j, norm) in norms.iter_mut().enumerate().skip(1) {
            // SAFETY: column j has m rows.
            let col = unsafe { column(a, lda, j, m) };
            *norm = col.iter().map(|v| v * v).sum::<f64>().sqrt();
        }
        LazyColumns {
            a,
            lda,
            m,
            pristine: vec![true; n + 1],
            norms,
            lower_norm: 0.0,
            log: Vec::new(),
            estimates: vec![0.0; n + 1],
            residual: vec![0.0; m + 1],
            zeros: vec![0.0; GROUP * m.max(1)],
        }
    }

    /// Whether column `j` has taken no transformation.
    pub(super) fn is_pristine(&self, j: c_int) -> bool {
        self.pristine[j as usize]
    }

    /// Row `row` of column `j`.
    fn at(&self, j: c_int, row: c_int) -> *mut f64 {
        self.a.wrapping_add(row as usize + j as usize * self.lda)
    }

    /// Row `row` of padding column `k`.
    fn zero_at(&self, k: usize, row: c_int) -> *mut f64 {
        self.zeros
            .as_ptr()
            .wrapping_add(k * self.m + row as usize - 1)
            .cast_mut()
    }

    /// Row `row` of each of `cols` in groups of `GROUP`, the last padded.
    fn groups(&self, cols: &[c_int], row: c_int) -> Vec<[*mut f64; GROUP]> {
        (cols.chunks(GROUP))
            .map(|chunk| {
                std::array::from_fn(|k| match chunk.get(k) {
                    Some(&j) => self.at(j, row),
                    None => self.zero_at(k, row),
                })
            })
            .collect()
    }

    /// Each free column's dual value for the transformed right side `b`
    /// (1-based, as the translation offsets it) from row `lower` on, into
    /// `w` (by column): the translation's for those that took the
    /// transformations, an estimate for the others.
    ///
    /// # Safety
    /// `b` and `w` have `m` and `n` elements from 1; `free` names columns
    /// of the matrix.
    pub(super) unsafe fn duals(
        &mut self,
        b: *const f64,
        lower: c_int,
        free: &[c_int],
        w: *mut f64,
    ) {
        let current: Vec<c_int> = free
            .iter()
            .copied()
            .filter(|&j| !self.is_pristine(j))
            .collect();
        // SAFETY: the caller's promises.
        unsafe { self.exact_duals(b, lower, &current, w) };
        let m = self.m;
        let r = &mut self.residual;
        r.fill(0.0);
        for (i, r) in r.iter_mut().enumerate().skip(lower.max(1) as usize) {
            // SAFETY: i lies within b.
            *r = unsafe { *b.add(i) };
        }
        self.lower_norm = r.iter().map(|v| v * v).sum::<f64>().sqrt();
        // The transformations' transposes, last first: the reflections
        // are their own, the rotations turn the other way.
        for t in self.log.iter().rev() {
            match t {
                Transform::Reflection { pivot, u, up, b } => {
                    reflect_roughly(&mut r[1..], *pivot, u, *up, *b)
                }
                Transform::Rotations { first, rotations } => {
                    for (k, &(c, s)) in rotations.iter().enumerate().rev() {
                        let row = first + k;
                        let (x, y) = (r[row - 1], r[row]);
                        r[row - 1] = c * x - s * y;
                        r[row] = s * x + c * y;
                    }
                }
            }
        }
        let pristine: Vec<c_int> = free
            .iter()
            .copied()
            .filter(|&j| self.is_pristine(j))
            .collect();
        let cols: Vec<*const f64> = pristine
            .iter()
            .map(|&j| self.at(j, 1).cast_const())
            .collect();
        let mut out = vec![0.0; cols.len()];
        estimate_columns(&cols, &self.residual[1..=m], &mut out);
        for (&j, e) in pristine.iter().zip(out) {
            self.estimates[j as usize] = e;
        }
    }

    /// The translation's dual values of `cols`, which took every
    /// transformation so far, into `w`.
    ///
    /// # Safety
    /// As [`duals`](Self::duals).
    unsafe fn exact_duals(&self, b: *const f64, lower: c_int, cols: &[c_int], w: *mut f64) {
        let len = (self.m as c_int - lower + 1).max(0) as usize;
        for (chunk, group) in cols.chunks(GROUP).zip(self.groups(cols, lower)) {
            // SAFETY: rows lower..=m of each column and of b.
            let sums =
                unsafe { dot_columns(group.map(|c| c.cast_const()), b.add(lower as usize), len) };
            for (&j, sum) in chunk.iter().zip(sums) {
                // SAFETY: j names an element of w.
                unsafe { *w.add(j as usize) = sum };
            }
        }
    }

    /// Catches up, and gives the translation's dual value to, every
    /// pristine free column whose dual value may be the largest (or
    /// positive), until no other can be: then the largest dual value
    /// among the others is the translation's.
    ///
    /// # Safety
    /// As [`duals`](Self::duals), after it, with no transformation since.
    pub(super) unsafe fn reveal(
        &mut self,
        b: *const f64,
        lower: c_int,
        free: &[c_int],
        w: *mut f64,
    ) {
        loop {
            // The largest dual value known, or a lower bound on it: a NaN
            // the translation's scan would meet makes every column a
            // candidate.
            let (mut known, mut nan) = (0.0f64, false);
            for &j in free {
                let value = if self.is_pristine(j) {
                    self.estimates[j as usize] - self.delta(j)
                } else {
                    // SAFETY: j names an element of w.
                    let wj = unsafe { *w.add(j as usize) };
                    nan |= wj.is_nan();
                    wj
                };
                known = known.max(value);
            }
            // A column that may tie with the largest known may come first
            // in the scan; one whose dual value cannot be positive cannot
            // be picked at all.
            let may_be_picked = |j: c_int| {
                let most = self.estimates[j as usize] + self.delta(j);
                nan || !(most < known || most <= 0.0)
            };
            let pristine = free.iter().copied().filter(|&j| self.is_pristine(j));
            let mut candidates: Vec<c_int> =
                pristine.clone().filter(|&j| may_be_picked(j)).collect();
            if candidates.is_empty() {
                return;
            }
            if candidates.len() < SPECULATE {
                // The columns with the next largest estimates, likely to
                // enter soon, catch up alongside: the Householder kernel
                // takes `GROUP` columns in about the time one takes alone.
                let mut next: Vec<c_int> = pristine.filter(|&j| !may_be_picked(j)).collect();
                let estimate = |j: &c_int| self.estimates[*j as usize];
                let take = (SPECULATE - candidates.len()).min(next.len());
                if take > 0 {
                    // Largest first (NaN cannot occur here: it may be picked).
                    next.select_nth_unstable_by(take - 1, |x, y| {
                        estimate(y).total_cmp(&estimate(x))
                    });
                    candidates.extend_from_slice(&next[..take]);
                }
            }
            // SAFETY: the caller's promises.
            unsafe {
                self.catch_up(&candidates);
                self.exact_duals(b, lower, &candidates, w);
            }
        }
    }

    /// The bound on column `j`'s estimate's error.
    fn delta(&self, j: c_int) -> f64 {
        ESTIMATE_TOLERANCE * self.norms[j as usize] * self.lower_norm
    }

    /// Gives the pristine columns `cols` every logged transformation, in
    /// order.
    ///
    /// # Safety
    /// The columns are distinct columns of the matrix.
    unsafe fn catch_up(&mut self, cols: &[c_int]) {
        let groups = self.groups(cols, 1);
        let m = self.m;
        for t in &self.log {
            match t {
                Transform::Reflection { pivot, u, up, b } if cols.len() >= LOCKSTEP_FROM => {
                    for group in &groups {
                        // SAFETY: every column of the group (and u) has m
                        // rows; the columns are distinct.
                        unsafe {
                            householder_columns(
                                *group,
                                u.as_ptr().add(1),
                                *up,
                                *b,
                                pivot - 1,
                                *pivot,
                                m - pivot,
                            )
                        };
                    }
                }
                Transform::Reflection { pivot, u, up, b } => {
                    for &j in cols {
                        // SAFETY: column j has m rows.
                        let col = unsafe { column_mut(self.a, self.lda, j as usize, m) };
                        reflect(col, *pivot, u, *up, *b);
                    }
                }
                Transform::Rotations { first, rotations } => {
                    for &j in cols {
                        // SAFETY: as above.
                        let col = unsafe { column_mut(self.a, self.lda, j as usize, m) };
                        for (k, &(c, s)) in rotations.iter().enumerate() {
                            let row = first + k;
                            let (x, y) = (col[row - 2], col[row - 1]);
                            col[row - 2] = c * x + s * y;
                            col[row - 1] = c * y - s * x;
                        }
                    }
                }
            }
        }
        for &j in cols {
            self.pristine[j as usize] = false;
        }
    }

    /// The reflection the translation applies to every free column after
    /// column `by` enters with pivot row `pivot`: applied to the free
    /// columns that took the transformations so far, `GROUP` at a time,
    /// and logged for the others. `b` is `1 / (up * u[pivot])`, and the
    /// caller has checked that the reflection changes something.
    ///
    /// # Safety
    /// `free` names columns of the matrix, distinct and other than `by`,
    /// whose rows `pivot + 1..=m` still hold the reflection's vector.
    pub(super) unsafe fn reflect_free(
        &mut self,
        by: c_int,
        pivot: c_int,
        up: f64,
        b: f64,
        free: &[c_int],
    ) {
        let current: Vec<c_int> = free
            .iter()
            .copied()
            .filter(|&j| !self.is_pristine(j))
            .collect();
        let m = self.m;
        let p = pivot as usize;
        let u = self.at(by, 1).cast_const();
        for group in self.groups(&current, 1) {
            // SAFETY: the caller's promises.
            unsafe { householder_columns(group, u, up, b, p - 1, p, m - p) };
        }
        // SAFETY: column `by` has m rows.
        let column = unsafe { column(self.a, self.lda, by as usize, m) };
        let mut v = vec![0.0; m + 1];
        v[1..].copy_from_slice(column);
        self.log.push(Transform::Reflection {
            pivot: p,
            u: v,
            up,
            b,
        });
    }

    /// Logs one removal's rotations, the first acting on rows `first - 1`
    /// and `first`, which the caller applied to every column but the
    /// pristine ones.
    pub(super) fn log_rotations(&mut self, first: c_int, rotations: Vec<(f64, f64)>) {
        if !rotations.is_empty() {
            self.log.push(Transform::Rotations {
                first: first as usize,
                rotations,
            });
        }
    }
}

/// Column `j`'s rows 1 to `m`, as a slice from row 1.
///
/// # Safety
/// The column exists and has `m` rows.
unsafe fn column<'a>(a: *mut f64, lda: usize, j: usize, m: usize) -> &'a [f64] {
    // SAFETY: the caller's promise.
    unsafe { std::slice::from_raw_parts(a.add(1 + j * lda), m) }
}

/// [`column`], writable.
///
/// # Safety
/// As [`column`], and nothing else refers to the column meanwhile.
unsafe fn column_mut<'a>(a: *mut f64, lda: usize, j: usize, m: usize) -> &'a mut [f64] {
    // SAFETY: the caller's promise.
    unsafe { std::slice::from_raw_parts_mut(a.add(1 + j * lda), m) }
}

/// `h12_` in mode 2 on one column `c` (`c[i - 1]` is row `i`), with the
/// same operations in the same order.
fn reflect(c: &mut [f64], pivot: usize, u: &[f64], up: f64, b: f64) {
    let m = c.len();
    let mut sm = c[pivot - 1] * up;
    for i in pivot + 1..=m {
        sm += c[i - 1] * u[i];
    }
    if sm != 0.0 {
        sm *= b;
        c[pivot - 1] += sm * up;
        for i in pivot + 1..=m {
            c[i - 1] += sm * u[i];
        }
    }
}

/// [`reflect`] with the sum in eight interleaved parts, for the
/// estimates, which need no particular order.
fn reflect_roughly(c: &mut [f64], pivot: usize, u: &[f64], up: f64, b: f64) {
    let sm = c[pivot - 1] * up + dot(&c[pivot..], &u[pivot + 1..]);
    if sm != 0.0 {
        let sm = sm * b;
        c[pivot - 1] += sm * up;
        for (c, u) in c[pivot..].iter_mut().zip(&u[pivot + 1..]) {
            *c += sm * u;
        }
    }
}

/// `cols[k] . r` into `out[k]`, on the widest registers the CPU has.
fn estimate_columns(cols: &[*const f64], r: &[f64], out: &mut [f64]) {
    match level() {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: the level is the CPU's.
        Simd::Avx512 => unsafe { estimate_avx512(cols, r, out) },
        _ => estimate_each(cols, r, out),
    }
}

/// [`estimate_columns`] compiled for AVX-512.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512vl,avx512dq,avx2,avx")]
fn estimate_avx512(cols: &[*const f64], r: &[f64], out: &mut [f64]) {
    estimate_each(cols, r, out)
}

/// What [`estimate_columns`] does, inlined into each copy.
#[inline(always)]
fn estimate_each(cols: &[*const f64], r: &[f64], out: &mut [f64]) {
    for (&col, out) in cols.iter().zip(out) {
        // SAFETY: each column has as many rows as r.
        let col = unsafe { std::slice::from_raw_parts(col, r.len()) };
        *out = dot(col, r);
    }
}

/// `a . b`, in eight interleaved partial sums.
#[inline(always)]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; 8];
    let (ac, bc) = (a.chunks_exact(8), b.chunks_exact(8));
    let tail: f64 = (ac.remainder().iter().zip(bc.remainder()))
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in ac.zip(bc) {
        for k in 0..8 {
            acc[k] += x[k] * y[k];
        }
    }
    acc.iter().sum::<f64>() + tail
}
