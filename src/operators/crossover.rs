/// Arithmetic crossover, the paper's eqs. (25)-(26):
/// `child1 = w p1 + (1 - w) p2`, `child2 = w p2 + (1 - w) p1`, with one
/// weight `w` in `[0, 1]` for every coordinate.
///
/// Each child coordinate lies between its parents', exactly: the one unit
/// in the last place that rounding could add is clamped away, so children
/// of in-bounds parents are in bounds.
///
/// ```
/// use hpsoga::operators::arithmetic_crossover;
/// let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
/// arithmetic_crossover(&[0.0, 10.0], &[1.0, 20.0], 0.25, &mut a, &mut b);
/// assert_eq!(a, [0.75, 17.5]);
/// assert_eq!(b, [0.25, 12.5]);
/// ```
#[inline]
pub fn arithmetic_crossover(
    parent1: &[f64],
    parent2: &[f64],
    weight: f64,
    child1: &mut [f64],
    child2: &mut [f64],
) {
    let w = weight.clamp(0.0, 1.0);
    for (((&a, &b), c1), c2) in parent1.iter().zip(parent2).zip(child1).zip(child2) {
        // Written as a + (1 - w)(b - a) so that w = 1 returns a exactly.
        let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
        *c1 = (a + (1.0 - w) * (b - a)).clamp(lo, hi);
        *c2 = (b + (1.0 - w) * (a - b)).clamp(lo, hi);
    }
}

/// Blend crossover BLX-alpha (Eshelman and Schaffer 1993): each child
/// coordinate is drawn uniformly from the parents' interval widened by
/// `alpha` times its length on each side, `[lo - alpha d, hi + alpha d]`.
/// `u` holds one uniform draw in [0, 1) per coordinate and child, child 1's
/// first. The result can leave the bounds: the caller repairs it.
///
/// With `alpha = 0` the children lie between the parents, like
/// [`arithmetic_crossover`] with one weight per coordinate; `alpha = 0.5`
/// keeps the population's spread from shrinking on average, which the
/// arithmetic crossover alone cannot.
///
/// ```
/// use hpsoga::operators::blend_crossover;
/// let (mut a, mut b) = ([0.0], [0.0]);
/// blend_crossover(&[0.0], &[1.0], 0.5, &[0.0, 0.999_999], &mut a, &mut b);
/// assert_eq!(a, [-0.5]);
/// assert!((b[0] - 1.5).abs() < 1e-5);
/// ```
pub fn blend_crossover(
    parent1: &[f64],
    parent2: &[f64],
    alpha: f64,
    u: &[f64],
    child1: &mut [f64],
    child2: &mut [f64],
) {
    let n = parent1.len();
    for (j, (&a, &b)) in parent1.iter().zip(parent2).enumerate() {
        let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
        let d = hi - lo;
        let start = lo - alpha * d;
        let width = (1.0 + 2.0 * alpha) * d;
        child1[j] = start + width * u[j];
        child2[j] = start + width * u[n + j];
    }
}

/// Which crossover the genetic step uses.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Crossover {
    /// The paper's arithmetic crossover, eqs. (25)-(26): one weight per
    /// pair, children on the segment between the parents.
    #[default]
    Arithmetic,
    /// BLX-alpha, one draw per coordinate (see [`blend_crossover`]).
    Blend {
        /// Widening on each side, as a fraction of the parents' distance.
        alpha: f64,
    },
}
