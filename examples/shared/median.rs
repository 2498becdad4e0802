//! The median the benchmark examples report.

/// The median of values sorted in increasing order, infinite ones
/// included: an infeasible or failed run counts as +inf, where
/// `hpsoga::stats::median` leaves infinite values out.
pub fn median(sorted: &[f64]) -> f64 {
    let n = sorted.len();
    if n % 2 == 1 {
        sorted[n / 2]
    } else {
        0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
    }
}
