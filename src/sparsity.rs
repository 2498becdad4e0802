//! Where a problem's constraint Jacobian can be non-zero ([`Sparsity`]):
//! what [`Problem::derivatives`](crate::Problem::derivatives) writes the
//! entries of, in order.

use crate::error::{Error, Result};

/// Where the constraint Jacobian of a problem can be non-zero: its
/// `(row, column)` entries, row after row, each row's columns increasing.
/// Rows are the problem's constraints as
/// [`Problem::constraints`](crate::Problem::constraints) writes them (the inequalities, then the
/// equalities); columns are the decision's coordinates.
///
/// ```
/// use hpsoga::Sparsity;
///
/// // Two constraints on three coordinates: g0(x0, x1), g1(x2).
/// let p = Sparsity::new(2, 3, vec![(0, 0), (0, 1), (1, 2)])?;
/// assert_eq!(p.len(), 3);
/// assert_eq!(p.row(0), &[(0, 0), (0, 1)]);
/// assert_eq!(Sparsity::dense(2, 3).len(), 6);
/// // An entry out of range, or out of order, is refused.
/// assert!(Sparsity::new(2, 3, vec![(0, 3)]).is_err());
/// assert!(Sparsity::new(2, 3, vec![(1, 0), (0, 0)]).is_err());
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Sparsity {
    rows: usize,
    columns: usize,
    entries: Vec<(usize, usize)>,
    /// `row_start[r]..row_start[r + 1]` are row `r`'s entries.
    row_start: Vec<usize>,
}

impl Sparsity {
    /// The pattern with every entry of a `rows` x `columns` Jacobian.
    pub fn dense(rows: usize, columns: usize) -> Self {
        let entries = (0..rows)
            .flat_map(|r| (0..columns).map(move |c| (r, c)))
            .collect();
        Self::from_sorted(rows, columns, entries)
    }

    /// The pattern of `entries` in a `rows` x `columns` Jacobian.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] naming the first entry that lies outside
    /// the Jacobian, or is not after the one before it (row after row,
    /// columns increasing, none twice).
    pub fn new(rows: usize, columns: usize, entries: Vec<(usize, usize)>) -> Result<Self> {
        for (i, &(r, c)) in entries.iter().enumerate() {
            if r >= rows || c >= columns {
                return Err(Error::setting(
                    "sparsity entry",
                    format!("{i}: ({r}, {c}) in a {rows} x {columns} Jacobian"),
                    "a row and a column inside the Jacobian",
                ));
            }
            if i > 0 && entries[i - 1] >= (r, c) {
                return Err(Error::setting(
                    "sparsity entry",
                    format!("{i}: ({r}, {c}) after {:?}", entries[i - 1]),
                    "entries row after row, columns increasing, none twice",
                ));
            }
        }
        Ok(Self::from_sorted(rows, columns, entries))
    }

    fn from_sorted(rows: usize, columns: usize, entries: Vec<(usize, usize)>) -> Self {
        let mut row_start = vec![0; rows + 1];
        for &(r, _) in &entries {
            row_start[r + 1] += 1;
        }
        for r in 0..rows {
            row_start[r + 1] += row_start[r];
        }
        Sparsity {
            rows,
            columns,
            entries,
            row_start,
        }
    }

    /// Rows: the problem's constraints.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Columns: the decision's coordinates.
    pub fn columns(&self) -> usize {
        self.columns
    }

    /// Number of entries: the length of the Jacobian that
    /// [`Problem::derivatives`](crate::Problem::derivatives) writes.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether the Jacobian has no entry at all.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Every entry, row after row.
    pub fn entries(&self) -> &[(usize, usize)] {
        &self.entries
    }

    /// The entries of row `row` (empty past the last row).
    pub fn row(&self, row: usize) -> &[(usize, usize)] {
        if row >= self.rows {
            return &[];
        }
        &self.entries[self.row_start[row]..self.row_start[row + 1]]
    }

    /// The index into the Jacobian's values of the first entry of row
    /// `row` (its entries follow in order).
    pub fn row_offset(&self, row: usize) -> usize {
        self.row_start[row.min(self.rows)]
    }

    /// Writes the Jacobian `values` (in this pattern's order) into `dense`,
    /// row after row, `rows x columns` long, zeros elsewhere.
    ///
    /// ```
    /// use hpsoga::Sparsity;
    /// let p = Sparsity::new(2, 2, vec![(0, 1), (1, 0)])?;
    /// let mut dense = [9.0; 4];
    /// p.scatter(&[3.0, 4.0], &mut dense);
    /// assert_eq!(dense, [0.0, 3.0, 4.0, 0.0]);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    pub fn scatter(&self, values: &[f64], dense: &mut [f64]) {
        dense.fill(0.0);
        for (&(r, c), &v) in self.entries.iter().zip(values) {
            if let Some(slot) = dense.get_mut(r * self.columns + c) {
                *slot = v;
            }
        }
    }
}
