//! Crossover: the paper's arithmetic crossover and two others as
//! functions over slices, the [`CrossoverOperator`] trait a genetic step
//! calls, and [`Crossover`], the crate's three as values of it.

use std::any::Any;
use std::fmt;

use rand::RngExt;

use crate::engine::SearchRng;
use crate::error::Result;
use crate::problem::Bounds;
use crate::slot::{Recorded, Slot};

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

/// Simulated binary crossover, SBX (Deb and Agrawal 1995), in the bounded
/// form of NSGA-II and pymoo: each coordinate is crossed with probability
/// 1/2; a crossed pair of values spreads around its mean by a factor drawn
/// from a polynomial distribution of index `eta` (large `eta`: children
/// near their parents; small: far), truncated so that both children stay
/// inside `[lower, upper]`; the two children then swap that coordinate with
/// probability 1/2.
///
/// Unlike [`arithmetic_crossover`], children can lie outside the segment
/// between their parents, so a population does not only contract: the
/// spread of a pair is kept on average. `u` holds three uniform draws in
/// [0, 1) per coordinate (whether to cross it, the spread, the swap), in
/// that order coordinate after coordinate. Parents must lie in the bounds;
/// the children do, exactly.
///
/// ```
/// use hpsoga::operators::simulated_binary_crossover;
/// let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
/// // Coordinate 0 is crossed (first draw < 1/2), coordinate 1 is not.
/// let u = [0.1, 0.5, 0.9, 0.7, 0.5, 0.9];
/// simulated_binary_crossover(&[1.0, 1.0], &[3.0, 3.0], &[0.0; 2], &[10.0; 2], 15.0, &u, &mut a, &mut b);
/// // A spread draw of 1/2 gives a spread factor of about 1: children near
/// // the parents (the truncation at the bounds moves them by 5e-7).
/// assert!((a[0] - 1.0).abs() < 1e-5 && (b[0] - 3.0).abs() < 1e-5);
/// assert_eq!((a[1], b[1]), (1.0, 3.0));
/// ```
#[allow(clippy::too_many_arguments)]
pub fn simulated_binary_crossover(
    parent1: &[f64],
    parent2: &[f64],
    lower: &[f64],
    upper: &[f64],
    eta: f64,
    u: &[f64],
    child1: &mut [f64],
    child2: &mut [f64],
) {
    let power = 1.0 / (eta + 1.0);
    // Beyond this beta, beta^-(eta + 1) < 2^-55 and 2 - it rounds to 2
    // exactly: the power need not be computed (most pairs lie far from the
    // bounds relative to their distance), and the result is the same bits.
    let negligible = 2f64.powf(55.0 / (eta + 1.0));
    for j in 0..parent1.len() {
        let (a, b) = (parent1[j], parent2[j]);
        let (lo, hi) = (lower[j], upper[j]);
        let (cross, spread, swap) = (u[3 * j], u[3 * j + 1], u[3 * j + 2]);
        let (y1, y2) = if a <= b { (a, b) } else { (b, a) };
        // Equal values (to rounding) have no spread to scale.
        if cross >= 0.5 || y2 - y1 <= 1e-14 * (1.0 + y1.abs().max(y2.abs())) {
            child1[j] = a;
            child2[j] = b;
            continue;
        }
        let d = y2 - y1;
        // The spread factor's distribution, truncated at each bound.
        let betaq = |distance_to_bound: f64| {
            let beta = 1.0 + 2.0 * distance_to_bound / d;
            let alpha = if beta > negligible {
                2.0
            } else {
                2.0 - beta.powf(-(eta + 1.0))
            };
            if spread <= 1.0 / alpha {
                (spread * alpha).powf(power)
            } else {
                (1.0 / (2.0 - spread * alpha)).powf(power)
            }
        };
        // Near f64::MAX the sum overflows; the difference never does (the
        // box's width is finite).
        let mid = match 0.5 * (y1 + y2) {
            m if m.is_finite() => m,
            _ => y1 + 0.5 * d,
        };
        let c1 = (mid - 0.5 * betaq(y1 - lo) * d).clamp(lo, hi);
        let c2 = (mid + 0.5 * betaq(hi - y2) * d).clamp(lo, hi);
        let (c1, c2) = if c1.is_finite() && c2.is_finite() {
            (c1, c2)
        } else {
            (y1, y2)
        };
        if swap < 0.5 {
            child1[j] = c2;
            child2[j] = c1;
        } else {
            child1[j] = c1;
            child2[j] = c2;
        }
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
    /// Simulated binary crossover (see [`simulated_binary_crossover`]).
    SimulatedBinary {
        /// Distribution index (> 0; 15 in pymoo, 10 to 20 in NSGA-II).
        eta: f64,
    },
}

/// Two parents crossed into two children: what a [`CrossoverOperator`] is
/// handed.
#[derive(Debug)]
#[non_exhaustive]
pub struct CrossoverPair<'a> {
    /// The two parents, inside the bounds.
    pub parents: [&'a [f64]; 2],
    /// Where the two children go (each of the parents' length).
    pub children: [&'a mut [f64]; 2],
    /// The problem's box. Children outside it are repaired after the
    /// operator by the step's repair (a NaN goes to the midpoint), so an
    /// operator may leave it; inside, they are taken as they are.
    pub bounds: &'a Bounds,
    /// A buffer the step keeps between calls, for draws or work space, so
    /// that crossing allocates nothing once it has grown.
    pub scratch: &'a mut Vec<f64>,
}

/// A crossover: how a genetic step makes two children from two parents.
///
/// [`Crossover`] is the crate's three; a crossover of one's own is a type
/// implementing this trait, set with
/// [`GeneticStep::crossover`](crate::GeneticStep::crossover). It draws
/// only from `rng`, the run's stream, so a seed gives the same run on any
/// number of threads.
///
/// ```
/// use hpsoga::operators::{CrossoverOperator, CrossoverPair};
/// use hpsoga::{Ga, GeneticStep, Optimizer, SearchRng, Termination, testfns::Sphere};
/// use rand::RngExt;
///
/// /// Uniform crossover: each coordinate from either parent, with even odds.
/// #[derive(Debug)]
/// struct Uniform;
///
/// impl CrossoverOperator for Uniform {
///     fn cross(&self, pair: CrossoverPair<'_>, rng: &mut SearchRng) {
///         let [a, b] = pair.parents;
///         let [c, d] = pair.children;
///         for j in 0..a.len() {
///             let swap = rng.random::<bool>();
///             (c[j], d[j]) = if swap { (b[j], a[j]) } else { (a[j], b[j]) };
///         }
///     }
/// }
///
/// let ga = Ga::new().genetic(GeneticStep::deb().crossover(Uniform));
/// let report = ga.minimize(&Sphere::new(4)?, &Termination::new().max_evaluations(5_000), 3)?;
/// assert!(report.best.objective < 1e-2);
/// # Ok::<(), hpsoga::Error>(())
/// ```
pub trait CrossoverOperator: Any + fmt::Debug + Send + Sync {
    /// Writes two children of `pair.parents` into `pair.children`.
    fn cross(&self, pair: CrossoverPair<'_>, rng: &mut SearchRng);

    /// Checks the operator's settings; called before a run's first
    /// evaluation.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`](crate::Error::InvalidSetting) naming the
    /// first bad value.
    fn validate(&self) -> Result<()> {
        Ok(())
    }

    /// What identifies the operator's settings (in a checkpoint, in a
    /// comparison of two steps); the `Debug` form by default.
    fn description(&self) -> String {
        format!("{self:?}")
    }
}

impl CrossoverOperator for Crossover {
    fn cross(&self, pair: CrossoverPair<'_>, rng: &mut SearchRng) {
        let [pa, pb] = pair.parents;
        let [c0, c1] = pair.children;
        let dim = pa.len();
        match *self {
            Crossover::Arithmetic => {
                arithmetic_crossover(pa, pb, rng.random::<f64>(), c0, c1);
            }
            Crossover::Blend { alpha } => {
                pair.scratch.clear();
                pair.scratch
                    .extend((0..2 * dim).map(|_| rng.random::<f64>()));
                blend_crossover(pa, pb, alpha, pair.scratch, c0, c1);
            }
            Crossover::SimulatedBinary { eta } => {
                pair.scratch.clear();
                pair.scratch
                    .extend((0..3 * dim).map(|_| rng.random::<f64>()));
                let (lo, hi) = (pair.bounds.lower(), pair.bounds.upper());
                simulated_binary_crossover(pa, pb, lo, hi, eta, pair.scratch, c0, c1);
            }
        }
    }

    fn validate(&self) -> Result<()> {
        match *self {
            Crossover::Arithmetic => Ok(()),
            Crossover::Blend { alpha } => crate::error::check_non_negative("blend alpha", alpha),
            Crossover::SimulatedBinary { eta } => {
                crate::error::check_positive("simulated binary crossover eta", eta)
            }
        }
    }
}

crate::slot::family!(
    CrossoverFamily,
    dyn CrossoverOperator,
    Crossover,
    "crossover"
);

/// The crossover a genetic step holds.
pub(crate) type CrossoverBox = Slot<CrossoverFamily>;

/// A crossover read back from a file leaves children as copies of their
/// parents if it is ever run (it is not: it refuses to validate).
impl CrossoverOperator for Recorded {
    fn cross(&self, pair: CrossoverPair<'_>, _: &mut SearchRng) {
        let [a, b] = pair.parents;
        let [c, d] = pair.children;
        c.copy_from_slice(a);
        d.copy_from_slice(b);
    }
    fn validate(&self) -> Result<()> {
        Err(self.refusal())
    }
    fn description(&self) -> String {
        self.description.clone()
    }
}
