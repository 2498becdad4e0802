//! Small statistics for comparing runs over many seeds: medians and the
//! Mann-Whitney U test.

use crate::error::{Error, Result};

/// The median of the finite values (NaN when there is none).
///
/// ```
/// assert_eq!(hpsoga::stats::median(&[3.0, 1.0, 2.0]), 2.0);
/// assert_eq!(hpsoga::stats::median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
/// assert!(hpsoga::stats::median(&[]).is_nan());
/// ```
pub fn median(values: &[f64]) -> f64 {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// The result of a two-sided Mann-Whitney U test.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MannWhitney {
    /// U of the first sample: the number of pairs (a, b) with a > b, ties
    /// counting one half.
    pub u: f64,
    /// The standardised statistic (with tie and continuity corrections).
    pub z: f64,
    /// Two-sided p-value from the normal approximation.
    pub p_value: f64,
}

/// The two-sided Mann-Whitney U test of whether `a` and `b` come from the
/// same distribution, by the normal approximation with tie and continuity
/// corrections (as `scipy.stats.mannwhitneyu(..., method="asymptotic")`).
/// Adequate from about 8 values per sample.
///
/// ```
/// use hpsoga::stats::mann_whitney_u;
/// let a = [1.2, 3.4, 2.2, 5.6, 4.4, 3.3, 2.1, 6.0, 3.9, 4.1];
/// let b = [5.5, 6.1, 4.9, 7.2, 6.6, 5.0, 4.4, 8.1, 6.3, 5.9, 7.7];
/// let t = mann_whitney_u(&a, &b)?;
/// assert_eq!(t.u, 9.5);
/// assert!((t.p_value - 0.0015252610607381562).abs() < 1e-7);
/// # Ok::<(), hpsoga::Error>(())
/// ```
///
/// # Errors
/// [`Error::InvalidSetting`] for an empty sample, and
/// [`Error::NonFiniteInput`] for a NaN value (infinities rank normally).
pub fn mann_whitney_u(a: &[f64], b: &[f64]) -> Result<MannWhitney> {
    for (what, s) in [("first sample", a), ("second sample", b)] {
        if s.is_empty() {
            return Err(Error::setting(what, "[]", "at least one value"));
        }
        if let Some((index, &value)) = s.iter().enumerate().find(|(_, v)| v.is_nan()) {
            return Err(Error::NonFiniteInput { what, index, value });
        }
    }
    let (n1, n2) = (a.len() as f64, b.len() as f64);
    let mut all: Vec<(f64, bool)> = a
        .iter()
        .map(|&v| (v, true))
        .chain(b.iter().map(|&v| (v, false)))
        .collect();
    all.sort_by(|x, y| x.0.total_cmp(&y.0));
    // Mid-ranks for ties, and the tie term sum(t^3 - t).
    let mut rank_sum_a = 0.0;
    let mut ties = 0.0;
    let mut i = 0;
    while i < all.len() {
        let mut j = i;
        while j + 1 < all.len() && all[j + 1].0 == all[i].0 {
            j += 1;
        }
        let rank = (i + j) as f64 / 2.0 + 1.0;
        let t = (j - i + 1) as f64;
        ties += t * t * t - t;
        rank_sum_a += rank * all[i..=j].iter().filter(|x| x.1).count() as f64;
        i = j + 1;
    }
    let u = rank_sum_a - n1 * (n1 + 1.0) / 2.0;
    let n = n1 + n2;
    let mean = n1 * n2 / 2.0;
    let var = n1 * n2 / 12.0 * ((n + 1.0) - ties / (n * (n - 1.0)));
    if var <= 0.0 {
        // Every value equal: no evidence of a difference.
        return Ok(MannWhitney {
            u,
            z: 0.0,
            p_value: 1.0,
        });
    }
    let diff = (u - mean).abs();
    let z = ((diff - 0.5).max(0.0) / var.sqrt()).copysign(u - mean);
    let p_value = erfc(z.abs() / std::f64::consts::SQRT_2).min(1.0);
    Ok(MannWhitney { u, z, p_value })
}

/// The complementary error function, to a relative error below 1.2e-7
/// (Numerical Recipes' Chebyshev fit, `erfcc`).
fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * poly.exp();
    if x >= 0.0 { r } else { 2.0 - r }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference values from scipy.special.erfc.
    #[test]
    fn erfc_matches_reference_values() {
        for (x, want) in [
            (0.5, 0.4795001221869535),
            (2.0, 0.004677734981047266),
            (-1.0, 1.8427007929497148),
            (0.0, 1.0),
        ] {
            assert!((erfc(x) - want).abs() <= 1.2e-7 * want, "erfc({x})");
        }
    }

    /// Reference from scipy.stats.mannwhitneyu(a, b, method="asymptotic"):
    /// U = 3.5, p = 0.012999854364387305, with ties across the samples.
    #[test]
    fn mann_whitney_with_ties_matches_scipy() {
        let a = [1.0, 2.0, 2.0, 3.0, 3.0, 3.0, 4.0];
        let b = [3.0, 4.0, 4.0, 5.0, 5.0, 6.0];
        let t = mann_whitney_u(&a, &b).unwrap();
        assert_eq!(t.u, 3.5);
        assert!((t.p_value - 0.012999854364387305).abs() < 1e-7);
        // Swapping the samples mirrors U and keeps p.
        let s = mann_whitney_u(&b, &a).unwrap();
        assert_eq!(s.u, 7.0 * 6.0 - 3.5);
        assert!((s.p_value - t.p_value).abs() < 1e-12);
    }

    #[test]
    fn identical_samples_give_p_one_and_bad_input_is_refused() {
        let t = mann_whitney_u(&[1.0; 5], &[1.0; 6]).unwrap();
        assert_eq!(t.p_value, 1.0);
        assert!(mann_whitney_u(&[], &[1.0]).is_err());
        assert!(matches!(
            mann_whitney_u(&[1.0, f64::NAN], &[1.0]),
            Err(Error::NonFiniteInput { index: 1, .. })
        ));
    }
}
