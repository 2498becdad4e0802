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

/// Sums advanced together. Sixteen fill eight SSE2 registers (the solver
/// is built for the build's target) and leave enough for the operands,
/// on AVX2 four registers ([`column_sums_avx2`]), and on AVX-512 two,
/// two chains of additions that overlap ([`column_sums_avx512`]).
pub(super) const GROUP: usize = 16;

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
    let zeros = [0.0; GROUP];
    match level() {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: the level is the CPU's; the caller's promises.
        Simd::Avx512 => unsafe { column_sums_avx512(cols, v, 0..len, zeros) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above.
        Simd::Avx2 => unsafe { column_sums_avx2(cols, v, 0..len, zeros) },
        // SAFETY: the caller's promises.
        _ => unsafe { column_sums(cols, v, 0..len, zeros) },
    }
}

/// `start[k] + sum_i col_k[i] * v[i]` for `i` in `rows`, each column's
/// sum adding its products in the order of `i`.
///
/// # Safety
/// Each column and `v` hold the elements of `rows`.
#[inline(always)]
unsafe fn column_sums(
    cols: [*const f64; GROUP],
    v: *const f64,
    rows: std::ops::Range<usize>,
    start: [f64; GROUP],
) -> [f64; GROUP] {
    let mut sums = start;
    for i in rows {
        // SAFETY: `i` is one of `rows`, within every column and `v`.
        let vi = unsafe { *v.add(i) };
        for (sum, col) in sums.iter_mut().zip(&cols) {
            *sum += unsafe { *col.add(i) } * vi;
        }
    }
    sums
}

/// [`column_sums`] on AVX-512, with the same bits: eight rows of each
/// column are loaded at once and transposed, so that one register holds
/// one row of eight columns, and each row's products are added to the
/// eight sums in one instruction, the rows in order. Scalar loads of
/// sixteen columns, one row at a time, cost twice as long.
///
/// # Safety
/// As [`column_sums`], on a CPU with AVX-512 F.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512vl,avx512dq,avx2,avx")]
#[inline]
unsafe fn column_sums_avx512(
    cols: [*const f64; GROUP],
    v: *const f64,
    rows: std::ops::Range<usize>,
    start: [f64; GROUP],
) -> [f64; GROUP] {
    use core::arch::x86_64::{__m512d, _mm512_storeu_pd};
    use core::arch::x86_64::{_mm512_add_pd, _mm512_loadu_pd, _mm512_mul_pd, _mm512_set1_pd};
    const HALF: usize = GROUP / 2;
    let mut sums = start;
    // SAFETY (all blocks): every row read is one of `rows`, within every
    // column and `v`; `sums` holds two registers' worth.
    let mut low = unsafe { _mm512_loadu_pd(sums.as_ptr()) };
    let mut high = unsafe { _mm512_loadu_pd(sums.as_ptr().add(HALF)) };
    let mut i = rows.start;
    while i + 8 <= rows.end {
        let load = |k: usize| unsafe { _mm512_loadu_pd(cols[k].add(i)) };
        let a: [__m512d; HALF] = transpose8(std::array::from_fn(load));
        let b: [__m512d; HALF] = transpose8(std::array::from_fn(|k| load(HALF + k)));
        for r in 0..8 {
            let vi = _mm512_set1_pd(unsafe { *v.add(i + r) });
            low = _mm512_add_pd(low, _mm512_mul_pd(a[r], vi));
            high = _mm512_add_pd(high, _mm512_mul_pd(b[r], vi));
        }
        i += 8;
    }
    unsafe {
        _mm512_storeu_pd(sums.as_mut_ptr(), low);
        _mm512_storeu_pd(sums.as_mut_ptr().add(HALF), high);
        column_sums(cols, v, i..rows.end, sums)
    }
}

/// The transpose of an 8 x 8 block: row `r` of the result holds element
/// `r` of each input, in the inputs' order.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512vl,avx512dq,avx2,avx")]
#[inline]
fn transpose8(m: [core::arch::x86_64::__m512d; 8]) -> [core::arch::x86_64::__m512d; 8] {
    use core::arch::x86_64::{
        _mm512_shuffle_f64x2 as lanes, _mm512_unpackhi_pd, _mm512_unpacklo_pd,
    };
    // Pairs of elements, then 128-bit lanes: t0 holds elements 0, 2, 4, 6
    // of m0 and m1, interleaved.
    let t0 = _mm512_unpacklo_pd(m[0], m[1]);
    let t1 = _mm512_unpackhi_pd(m[0], m[1]);
    let t2 = _mm512_unpacklo_pd(m[2], m[3]);
    let t3 = _mm512_unpackhi_pd(m[2], m[3]);
    let t4 = _mm512_unpacklo_pd(m[4], m[5]);
    let t5 = _mm512_unpackhi_pd(m[4], m[5]);
    let t6 = _mm512_unpacklo_pd(m[6], m[7]);
    let t7 = _mm512_unpackhi_pd(m[6], m[7]);
    const EVEN: i32 = 0b10_00_10_00;
    const ODD: i32 = 0b11_01_11_01;
    let u0 = lanes::<EVEN>(t0, t2);
    let u1 = lanes::<ODD>(t0, t2);
    let u2 = lanes::<EVEN>(t1, t3);
    let u3 = lanes::<ODD>(t1, t3);
    let u4 = lanes::<EVEN>(t4, t6);
    let u5 = lanes::<ODD>(t4, t6);
    let u6 = lanes::<EVEN>(t5, t7);
    let u7 = lanes::<ODD>(t5, t7);
    [
        lanes::<EVEN>(u0, u4),
        lanes::<EVEN>(u2, u6),
        lanes::<EVEN>(u1, u5),
        lanes::<EVEN>(u3, u7),
        lanes::<ODD>(u0, u4),
        lanes::<ODD>(u2, u6),
        lanes::<ODD>(u1, u5),
        lanes::<ODD>(u3, u7),
    ]
}

/// [`column_sums`] on AVX2, with the same bits: four rows of four columns
/// are loaded as two halves each and interleaved, so that one register
/// holds one row of four columns, and each row's products are added to
/// four sums in one instruction, the rows in order. Scalar loads, one
/// row of sixteen columns at a time, make the loads the limit: 64 of
/// them per four rows against 32 here, and the sixteen column pointers
/// reloaded from the stack at every row.
///
/// # Safety
/// As [`column_sums`], on a CPU with AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,avx")]
#[inline]
unsafe fn column_sums_avx2(
    cols: [*const f64; GROUP],
    v: *const f64,
    rows: std::ops::Range<usize>,
    start: [f64; GROUP],
) -> [f64; GROUP] {
    use core::arch::x86_64::{__m256d, _mm256_add_pd, _mm256_loadu_pd, _mm256_loadu2_m128d};
    use core::arch::x86_64::{_mm256_mul_pd, _mm256_set1_pd, _mm256_storeu_pd};
    use core::arch::x86_64::{_mm256_unpackhi_pd, _mm256_unpacklo_pd};
    const QUARTER: usize = GROUP / 4;
    let mut sums = start;
    // SAFETY (all blocks): every row read is one of `rows`, within every
    // column and `v`; `sums` holds four registers' worth.
    let mut acc: [__m256d; QUARTER] =
        std::array::from_fn(|g| unsafe { _mm256_loadu_pd(sums.as_ptr().add(4 * g)) });
    let mut i = rows.start;
    while i + 4 <= rows.end {
        let vi: [__m256d; 4] = std::array::from_fn(|r| _mm256_set1_pd(unsafe { *v.add(i + r) }));
        for (g, sum) in acc.iter_mut().enumerate() {
            let col = |k: usize| cols[4 * g + k];
            // Rows i and i + 1 of columns 0 and 2, of 1 and 3; then rows
            // i + 2 and i + 3. Unpacking pairs them into whole rows.
            let (a, b, c, d) = unsafe {
                (
                    _mm256_loadu2_m128d(col(2).add(i), col(0).add(i)),
                    _mm256_loadu2_m128d(col(3).add(i), col(1).add(i)),
                    _mm256_loadu2_m128d(col(2).add(i + 2), col(0).add(i + 2)),
                    _mm256_loadu2_m128d(col(3).add(i + 2), col(1).add(i + 2)),
                )
            };
            let row = [
                _mm256_unpacklo_pd(a, b),
                _mm256_unpackhi_pd(a, b),
                _mm256_unpacklo_pd(c, d),
                _mm256_unpackhi_pd(c, d),
            ];
            for r in 0..4 {
                *sum = _mm256_add_pd(*sum, _mm256_mul_pd(row[r], vi[r]));
            }
        }
        i += 4;
    }
    unsafe {
        for (g, sum) in acc.iter().enumerate() {
            _mm256_storeu_pd(sums.as_mut_ptr().add(4 * g), *sum);
        }
        column_sums(cols, v, i..rows.end, sums)
    }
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
        _ => unsafe { householder::<PORTABLE>(cols, u, up, b, pivot, rest, len) },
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
    unsafe { householder::<AVX512>(cols, u, up, b, pivot, rest, len) }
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
    unsafe { householder::<AVX2>(cols, u, up, b, pivot, rest, len) }
}

/// Which sums a copy of [`householder`] takes: [`column_sums`],
/// [`column_sums_avx2`] or [`column_sums_avx512`].
const PORTABLE: u8 = 0;
#[cfg(target_arch = "x86_64")]
const AVX2: u8 = 1;
#[cfg(target_arch = "x86_64")]
const AVX512: u8 = 2;

/// What [`householder_columns`] does, inlined into each copy; `SUMS`
/// says which sums (above) it takes.
#[inline(always)]
unsafe fn householder<const SUMS: u8>(
    cols: [*mut f64; GROUP],
    u: *const f64,
    up: f64,
    b: f64,
    pivot: usize,
    rest: usize,
    len: usize,
) {
    let mut start = [0.0; GROUP];
    for (sum, col) in start.iter_mut().zip(&cols) {
        // SAFETY: `pivot` lies within the column.
        *sum = unsafe { *col.add(pivot) } * up;
    }
    let readable = cols.map(|c| c.cast_const());
    // SAFETY: `rest..rest + len` lies within every column and `u`.
    let rows = rest..rest + len;
    #[cfg(target_arch = "x86_64")]
    // SAFETY: as above; each wide level only in its own copy.
    let sums = match SUMS {
        AVX512 => unsafe { column_sums_avx512(readable, u, rows, start) },
        AVX2 => unsafe { column_sums_avx2(readable, u, rows, start) },
        _ => unsafe { column_sums(readable, u, rows, start) },
    };
    #[cfg(not(target_arch = "x86_64"))]
    // SAFETY: as above.
    let sums = unsafe { column_sums(readable, u, rows, start) };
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
/// storage they lie side by side). Does all `rows` rows: 32 at a time on
/// AVX-512, 16 on AVX2, then `GROUP` at a time, and what is left in
/// groups of 8, 4, 2 and 1 (a row left to the translation's loop reads
/// `G` across its columns, a cache line per element).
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
    // The rest (fewer than GROUP rows) in groups of 8, 4, 2 and 1.
    macro_rules! rest_in {
        ($($r:literal),*) => {$(
            if rows - done >= $r {
                unsafe { substitute_rows::<$r>(g.add(done), lg, e, le, f, h.add(done), n) };
                done += $r;
            }
        )*};
    }
    rest_in!(8, 4, 2, 1);
    done
}

/// 32 rows of [`substitute_row_groups`], compiled for AVX-512.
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

/// 16 rows of [`substitute_row_groups`], compiled for AVX2.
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

#[cfg(all(test, target_arch = "x86_64"))]
mod kernel_tests {
    use proptest::prelude::*;

    use super::*;

    proptest! {
        /// Sixteen columns at random offsets of one matrix, any range of
        /// rows (shorter than a block, whole blocks, a tail): the AVX2 and
        /// AVX-512 sums have the portable sums' bits, where the CPU has
        /// them.
        #[test]
        fn wide_column_sums_have_the_portable_bits(
            values in prop::collection::vec(-1e3f64..1e3, 64 * 40),
            offsets in prop::collection::vec(0usize..64 * 39, GROUP),
            from in 0usize..20,
            len in 0usize..40,
            start in prop::collection::vec(-1.0f64..1.0, GROUP),
        ) {
            let rows = from..(from + len).min(64);
            let cols: [*const f64; GROUP] =
                std::array::from_fn(|k| values[offsets[k]..].as_ptr());
            let v = &values[64 * 39..];
            let start: [f64; GROUP] = std::array::from_fn(|k| start[k]);
            // SAFETY (all blocks): every column has 64 elements from its
            // offset, as has `v`, and the rows stay below 64; each wide
            // kernel runs only where the CPU has its level.
            let portable = unsafe { column_sums(cols, v.as_ptr(), rows.clone(), start) };
            if Simd::Avx2.is_available() {
                let wide = unsafe { column_sums_avx2(cols, v.as_ptr(), rows.clone(), start) };
                prop_assert_eq!(portable.map(f64::to_bits), wide.map(f64::to_bits));
            }
            if Simd::Avx512.is_available() {
                let wide = unsafe { column_sums_avx512(cols, v.as_ptr(), rows, start) };
                prop_assert_eq!(portable.map(f64::to_bits), wide.map(f64::to_bits));
            }
        }
    }
}
