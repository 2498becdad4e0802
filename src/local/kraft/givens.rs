//! NNLS's Givens rotations when a column leaves its positive set, applied
//! column by column.
//!
//! The translation computes a rotation from one column of the positive
//! set, applies it to rows `j - 1` and `j` of every column of the matrix,
//! and only then computes the next, from the next column of the set. In
//! column-major storage that reads a cache line per column per rotation.
//! [`Givens`] applies each rotation at once only to the columns of the
//! set that define them (what the next rotation depends on), and to the
//! others all rotations in turn, while their rows are in cache. Each
//! element goes through the same operations in the same order as in the
//! translation, so every value keeps its bits.

use core::ffi::c_int;

/// Columns rotated side by side: a column's rotations form one chain
/// (each reads a row the one before wrote), and this many independent
/// chains hide the latency of a rotation's multiply and add.
const LOCKSTEP: usize = 16;

/// The rotations of one removal from NNLS's positive set: rotation `k`
/// (from 0) acts on rows `first + k - 1` and `first + k` of every column.
/// Rows and columns are counted from 1, and element `(r, c)` lies at
/// `a.offset(r + c * lda)`, as in the translation.
pub(super) struct Givens {
    a: *mut f64,
    lda: c_int,
    columns: c_int,
    first: c_int,
    /// `(c, s)` of each rotation so far.
    rotations: Vec<(f64, f64)>,
    /// The columns that define the rotations, which take each one as it
    /// comes.
    defining: Vec<c_int>,
    /// Whether each column (index from 1) is one of them.
    is_defining: Vec<bool>,
}

impl Givens {
    /// No rotations yet, for the `columns` columns of `a`, the first to act
    /// on rows `first - 1` and `first`, defined by the `defining` columns
    /// in turn.
    pub(super) fn new(
        a: *mut f64,
        lda: c_int,
        columns: c_int,
        first: c_int,
        defining: Vec<c_int>,
    ) -> Self {
        let mut is_defining = vec![false; columns.max(0) as usize + 1];
        for &col in &defining {
            is_defining[col as usize] = true;
        }
        Givens {
            a,
            lda,
            columns,
            first,
            rotations: Vec::with_capacity(defining.len()),
            defining,
            is_defining,
        }
    }

    /// Records the next rotation, `(c, s)`, and applies it to the
    /// defining columns other than `by`, the one that defined it (whose
    /// two rows the caller set to the rotation's result).
    ///
    /// # Safety
    /// The defining columns are columns of the matrix, and it has the two
    /// rows the rotation acts on.
    pub(super) unsafe fn push(&mut self, by: c_int, c: f64, s: f64) {
        let row = (self.first + self.rotations.len() as c_int) as isize;
        self.rotations.push((c, s));
        for &col in self.defining.iter().filter(|&&col| col != by) {
            let column = self.a.wrapping_offset((col * self.lda) as isize);
            // SAFETY: the caller's promises.
            unsafe { rotate(column, row, c, s) };
        }
    }

    /// Applies every rotation, in order, to each column that does not
    /// define one, `LOCKSTEP` columns at a time.
    ///
    /// # Safety
    /// Every column has the rows the rotations act on.
    pub(super) unsafe fn finish(self) {
        if self.rotations.is_empty() {
            return;
        }
        let mut group = [core::ptr::null_mut(); LOCKSTEP];
        let mut filled = 0;
        for col in (1..=self.columns).filter(|&col| !self.is_defining[col as usize]) {
            group[filled] = self.a.wrapping_offset((col * self.lda) as isize);
            filled += 1;
            if filled == LOCKSTEP {
                // SAFETY: the caller's promises.
                unsafe { self.rotate_all(&group) };
                filled = 0;
            }
        }
        // SAFETY: as above.
        unsafe { self.rotate_all(&group[..filled]) };
    }

    /// Every rotation on each of `columns`, rotation by rotation.
    ///
    /// # Safety
    /// As [`finish`](Self::finish), for each of `columns`.
    unsafe fn rotate_all(&self, columns: &[*mut f64]) {
        for (k, &(c, s)) in self.rotations.iter().enumerate() {
            let row = (self.first + k as c_int) as isize;
            for &column in columns {
                // SAFETY: the caller's promises.
                unsafe { rotate(column, row, c, s) };
            }
        }
    }
}

/// Rows `row - 1` and `row` of `column` rotated as `dsrot_` rotates them.
///
/// # Safety
/// `column` (offset as the translation offsets a column) has both rows.
#[inline(always)]
unsafe fn rotate(column: *mut f64, row: isize, c: f64, s: f64) {
    // SAFETY: the caller's promises.
    unsafe {
        let (px, py) = (column.offset(row - 1), column.offset(row));
        let (x, y) = (*px, *py);
        *px = c * x + s * y;
        *py = c * y - s * x;
    }
}
