//! Evenly spread points on the unit simplex.

/// The simplex-lattice design of Das and Dennis (1998): every point of
/// `m` non-negative coordinates that are multiples of `1 / partitions`
/// and sum to 1, row after row; `C(partitions + m - 1, m - 1)` of them.
/// The reference directions of NSGA-III and MOEA/D, and (scaled) the
/// reference fronts of DTLZ1 and DTLZ2. The count grows fast (12
/// partitions: 91 points in 3 objectives, 1,820 in 5):
/// [`Nsga3::new`](super::Nsga3::new) refuses more than 100,000 before it
/// builds them.
///
/// ```
/// use hpsoga::multi::simplex_lattice;
/// let p = simplex_lattice(3, 2);
/// assert_eq!(p.len() / 3, 6);
/// assert!(p.chunks(3).all(|r| (r.iter().sum::<f64>() - 1.0).abs() < 1e-15));
/// assert_eq!(&p[..3], &[0.0, 0.0, 1.0]);
/// ```
pub fn simplex_lattice(m: usize, partitions: usize) -> Vec<f64> {
    let mut out = Vec::new();
    if m == 0 {
        return out;
    }
    let mut counts = vec![0usize; m];
    fill(&mut counts, 0, partitions, partitions, &mut out);
    out
}

fn fill(counts: &mut [usize], at: usize, left: usize, partitions: usize, out: &mut Vec<f64>) {
    if at + 1 == counts.len() {
        counts[at] = left;
        let h = partitions.max(1) as f64;
        out.extend(counts.iter().map(|&c| c as f64 / h));
        return;
    }
    for c in 0..=left {
        counts[at] = c;
        fill(counts, at + 1, left - c, partitions, out);
    }
}
