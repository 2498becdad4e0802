//! The subproblem's inner products, several at once.
//!
//! Each function here does what a loop of `ddot_sl__` or `h12_` calls in
//! `translated.rs` did, one call per column or row, and gives the same
//! bits: every sum starts where the call's did and adds the same products
//! in the same order. Only independent sums are interleaved: `GROUP` of
//! them advance together, so that the processor overlaps their additions
//! instead of waiting four cycles for each one, and where they lie side by
//! side in memory (rows of a column-major matrix) the compiler packs them
//! into vector registers.
//!
//! Pointers follow the translation's convention: a matrix is column-major
//! with a leading dimension, and the callers pass pointers to the first
//! element a sum reads.

use core::ffi::c_int;

use crate::lanes::Simd;

/// Sums advanced together. Eight fill four SSE2 registers (the solver is
/// built for the build's target) and leave enough for the operands.
pub(super) const GROUP: usize = 8;

/// The instruction set the kernels that have wider copies run on: the
/// CPU's, detected once. Rust never fuses a multiplication into an
/// addition, so every copy gives the same bits.
fn level() -> Simd {
    #[cfg(test)]
    if let Some(forced) = super::tests::forced() {
        return forced;
    }
    static LEVEL: std::sync::OnceLock<Simd> = std::sync::OnceLock::new();
    *LEVEL.get_or_init(Simd::detected)
}

/// Pointers to row `row` of the `GROUP` columns listed at
/// `indx[first..first + GROUP]`, with the translation's indexing: row
/// `r` of column `j` at `a.offset(r + j * lda)`, both counted from 1
/// (NNLS's free columns, which its index array lists in no fixed order).
///
/// # Safety
/// Those entries of `indx` are readable and name columns of `a`, and
/// `row` lies within them.
#[inline]
pub(super) unsafe fn indexed_columns(
    a: *mut f64,
    lda: c_int,
    indx: *const c_int,
    first: c_int,
    row: c_int,
) -> [*mut f64; GROUP] {
    let mut cols = [core::ptr::null_mut(); GROUP];
    for (k, col) in cols.iter_mut().enumerate() {
        // SAFETY: as the caller promises.
        let j = unsafe { *indx.offset(first as isize + k as isize) };
        *col = unsafe { a.offset((row + j * lda) as isize) };
    }
    cols
}

/// `sum_i col_k[i] * v[i]` for `i` in `0..len`, for each of the `GROUP`
/// columns, each from 0 up as `ddot_sl__` sums (NNLS's dual vector, which
/// reads every column left free).
///
/// # Safety
/// Each column and `v` hold `len` readable elements.
#[inline]
pub(super) unsafe fn dot_columns(
    cols: [*const f64; GROUP],
    v: *const f64,
    len: usize,
) -> [f64; GROUP] {
    let mut sums = [0.0; GROUP];
    for i in 0..len {
        // SAFETY: `i < len`, within every column and `v`.
        let vi = unsafe { *v.add(i) };
        for (sum, col) in sums.iter_mut().zip(&cols) {
            *sum += unsafe { *col.add(i) } * vi;
        }
    }
    sums
}

/// Applies one Householder transformation, as `h12_` in mode 2 with
/// `ice = 1` and `ncv = 1` does to one column, to `GROUP` columns.
///
/// `u` is the transformation's vector and `up` its pivot part; each
/// column has its pivot element at `pivot` and the rest of the
/// transformed part at `rest .. rest + len` (offsets into the column, as
/// into `u`). `b` is `1 / (up * u[pivot])`, computed by the caller as
/// `h12_` computes it (negative, else `h12_` changes nothing).
///
/// # Safety
/// Every column and `u` hold `rest + len` elements and `pivot < rest`;
/// the columns are distinct and none is `u`.
#[inline]
pub(super) unsafe fn householder_columns(
    cols: [*mut f64; GROUP],
    u: *const f64,
    up: f64,
    b: f64,
    pivot: usize,
    rest: usize,
    len: usize,
) {
    // The update of each column, an element at a time, packs into the
    // widest registers the CPU has.
    match level() {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: the level is the CPU's, and the caller's promises
        // are this function's.
        Simd::Avx512 => unsafe { householder_avx512(cols, u, up, b, pivot, rest, len) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above.
        Simd::Avx2 => unsafe { householder_avx2(cols, u, up, b, pivot, rest, len) },
        // SAFETY: the caller's promises.
        _ => unsafe { householder(cols, u, up, b, pivot, rest, len) },
    }
}

/// [`householder_columns`] compiled for AVX-512.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512vl,avx512dq,avx2,avx")]
unsafe fn householder_avx512(
    cols: [*mut f64; GROUP],
    u: *const f64,
    up: f64,
    b: f64,
    pivot: usize,
    rest: usize,
    len: usize,
) {
    // SAFETY: the caller's promises.
    unsafe { householder(cols, u, up, b, pivot, rest, len) }
}

/// [`householder_columns`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,avx")]
unsafe fn householder_avx2(
    cols: [*mut f64; GROUP],
    u: *const f64,
    up: f64,
    b: f64,
    pivot: usize,
    rest: usize,
    len: usize,
) {
    // SAFETY: the caller's promises.
    unsafe { householder(cols, u, up, b, pivot, rest, len) }
}

/// What [`householder_columns`] does, inlined into each copy.
#[inline(always)]
unsafe fn householder(
    cols: [*mut f64; GROUP],
    u: *const f64,
    up: f64,
    b: f64,
    pivot: usize,
    rest: usize,
    len: usize,
) {
    let mut sums = [0.0; GROUP];
    for (sum, col) in sums.iter_mut().zip(&cols) {
        // SAFETY: `pivot` lies within the column.
        *sum = unsafe { *col.add(pivot) } * up;
    }
    for i in rest..rest + len {
        // SAFETY: `i < rest + len`, within every column and `u`.
        let ui = unsafe { *u.add(i) };
        for (sum, col) in sums.iter_mut().zip(&cols) {
            *sum += unsafe { *col.add(i) } * ui;
        }
    }
    for (&sum, &col) in sums.iter().zip(&cols) {
        if sum == 0.0 {
            continue;
        }
        let sm = sum * b;
        // SAFETY: as above; the columns are distinct, so each update
        // touches only its own.
        unsafe {
            *col.add(pivot) += sm * up;
            for i in rest..rest + len {
                *col.add(i) += sm * *u.add(i);
            }
        }
    }
}

/// LSI's change of variables on consecutive rows of `G`: `G := G E^-1`
/// by forward substitution, then `h -= G f`, as the translation does row
/// by row with `ddot_sl__` (the rows are independent, and in column-major
/// storage they lie side by side). Does as many of the `rows` rows as
/// fill whole groups, and returns how many: 64 at a time on AVX-512 (eight
/// registers of sums), 32 on AVX2, then `GROUP` at a time.
///
/// `g` points at `G(first, 1)`, `lg` is its leading dimension, `e` at
/// `E(1, 1)` with leading dimension `le`, `f` at `f(1)`, `h` at
/// `h(first)`; `n` columns. The caller has checked that no diagonal
/// element of `E` is below the translation's `epmach`.
///
/// # Safety
/// The pointers address matrices and vectors of those sizes, with `rows`
/// rows of `G` and elements of `h` from `first`.
#[allow(clippy::too_many_arguments)]
pub(super) unsafe fn substitute_row_groups(
    g: *mut f64,
    lg: usize,
    e: *const f64,
    le: usize,
    f: *const f64,
    h: *mut f64,
    n: usize,
    rows: usize,
) -> usize {
    let mut done = 0;
    // SAFETY (all calls): each group's rows lie within the `rows` given.
    #[cfg(target_arch = "x86_64")]
    match level() {
        Simd::Avx512 => {
            while done + 32 <= rows {
                unsafe { substitute_avx512(g.add(done), lg, e, le, f, h.add(done), n) };
                done += 32;
            }
        }
        Simd::Avx2 => {
            while done + 16 <= rows {
                unsafe { substitute_avx2(g.add(done), lg, e, le, f, h.add(done), n) };
                done += 16;
            }
        }
        _ => {}
    }
    while done + GROUP <= rows {
        unsafe { substitute_rows::<GROUP>(g.add(done), lg, e, le, f, h.add(done), n) };
        done += GROUP;
    }
    done
}

/// 64 rows of [`substitute_row_groups`], compiled for AVX-512.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512vl,avx512dq,avx2,avx")]
unsafe fn substitute_avx512(
    g: *mut f64,
    lg: usize,
    e: *const f64,
    le: usize,
    f: *const f64,
    h: *mut f64,
    n: usize,
) {
    // SAFETY: the caller's promises.
    unsafe { substitute_rows::<32>(g, lg, e, le, f, h, n) }
}

/// 32 rows of [`substitute_row_groups`], compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,avx")]
unsafe fn substitute_avx2(
    g: *mut f64,
    lg: usize,
    e: *const f64,
    le: usize,
    f: *const f64,
    h: *mut f64,
    n: usize,
) {
    // SAFETY: the caller's promises.
    unsafe { substitute_rows::<16>(g, lg, e, le, f, h, n) }
}

/// `R` rows of [`substitute_row_groups`].
#[inline(always)]
unsafe fn substitute_rows<const R: usize>(
    g: *mut f64,
    lg: usize,
    e: *const f64,
    le: usize,
    f: *const f64,
    h: *mut f64,
    n: usize,
) {
    // SAFETY (all blocks): indices stay below `n` columns of `lg` rows
    // (G, E) and `n` elements (f), and `R` elements of h.
    for j in 0..n {
        let mut sums = [0.0; R];
        for k in 0..j {
            let ekj = unsafe { *e.add(k + j * le) };
            let column = unsafe { g.add(k * lg) };
            for (l, sum) in sums.iter_mut().enumerate() {
                *sum += unsafe { *column.add(l) } * ekj;
            }
        }
        let ejj = unsafe { *e.add(j + j * le) };
        let column = unsafe { g.add(j * lg) };
        for (l, sum) in sums.iter().enumerate() {
            unsafe { *column.add(l) = (*column.add(l) - sum) / ejj };
        }
    }
    let mut sums = [0.0; R];
    for k in 0..n {
        let fk = unsafe { *f.add(k) };
        let column = unsafe { g.add(k * lg) };
        for (l, sum) in sums.iter_mut().enumerate() {
            *sum += unsafe { *column.add(l) } * fk;
        }
    }
    for (l, sum) in sums.iter().enumerate() {
        unsafe { *h.add(l) -= sum };
    }
}
