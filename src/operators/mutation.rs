use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::error::{Error, Result, check_non_negative, check_probability};

/// The adaptive acceleration mutation of the paper's eqs. (27)-(28).
///
/// Each individual carries a step memory `s` (one value per coordinate). A
/// mutation moves it towards the generation's best `b` by a random
/// fraction and adds its remembered step:
///
/// ```text
/// d_i     = (b_i - x_i) |N(0, 1)|          one normal draw per coordinate
/// x_i    <- x_i + beta d_i + rho s_i        (27)
/// s_i    <- beta acc d_i + rho s_i          acc = 1 if the mutant is better (28)
/// ```
///
/// so a direction that paid off is taken again, faster. The paper gives
/// two settings: `rho = 0.6, beta = 0.4` (Section V,
/// [`section_v`](Self::section_v), the default) and `rho = 1, beta = 0.2`
/// (Section VI, [`section_vi`](Self::section_vi)). Its text calls rho the
/// learning speed and beta the inertia, the reverse of their roles in
/// eq. (27); the equation is what is implemented.
///
/// ```
/// use hpsoga::operators::AccelerationMutation;
/// use rand::SeedableRng;
///
/// let m = AccelerationMutation::section_v();
/// let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(0);
/// let mut x = [0.0, 0.0];
/// let mut d = [0.0; 2];
/// m.mutate(&mut x, &[1.0, -1.0], &[0.0, 0.0], &mut d, &mut rng);
/// // With no memory, each coordinate moves towards the best.
/// assert!(x[0] >= 0.0 && x[1] <= 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AccelerationMutation {
    rho: f64,
    beta: f64,
}

impl Default for AccelerationMutation {
    fn default() -> Self {
        Self::section_v()
    }
}

impl AccelerationMutation {
    /// A mutation with weight `rho` on the step memory and `beta` on the
    /// move towards the best.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`](crate::Error::InvalidSetting) for a
    /// negative or non-finite `rho` or `beta`.
    pub fn new(rho: f64, beta: f64) -> Result<Self> {
        check_non_negative("rho", rho)?;
        check_non_negative("beta", beta)?;
        Ok(AccelerationMutation { rho, beta })
    }

    /// `rho = 0.6, beta = 0.4`, the values of the paper's Section V.
    pub fn section_v() -> Self {
        AccelerationMutation {
            rho: 0.6,
            beta: 0.4,
        }
    }

    /// `rho = 1, beta = 0.2`, the values of the paper's Section VI.
    pub fn section_vi() -> Self {
        AccelerationMutation {
            rho: 1.0,
            beta: 0.2,
        }
    }

    /// The weight on the step memory.
    pub fn rho(&self) -> f64 {
        self.rho
    }

    /// The weight on the move towards the best.
    pub fn beta(&self) -> f64 {
        self.beta
    }

    /// Applies eq. (27) to `x` in place and writes the random moves `d`
    /// into `delta` for [`update_memory`](Self::update_memory). The result
    /// is not repaired: the caller brings it back inside its bounds.
    pub fn mutate<R: Rng + ?Sized>(
        &self,
        x: &mut [f64],
        best: &[f64],
        memory: &[f64],
        delta: &mut [f64],
        rng: &mut R,
    ) {
        for (((xi, &bi), &si), di) in x.iter_mut().zip(best).zip(memory).zip(delta) {
            let n: f64 = StandardNormal.sample(rng);
            *di = (bi - *xi) * n.abs();
            *xi += self.beta * *di + self.rho * si;
        }
    }

    /// The memory update of eqs. (27)-(28): `s <- beta acc d + rho s`, with
    /// `acc = 1` when the mutant was better than its parent.
    pub fn update_memory(&self, memory: &mut [f64], delta: &[f64], improved: bool) {
        let acc = if improved { self.beta } else { 0.0 };
        for (si, &di) in memory.iter_mut().zip(delta) {
            *si = acc * di + self.rho * *si;
        }
    }
}

/// Polynomial mutation (Deb and Goyal 1996), in the bounded form of NSGA-II
/// and pymoo: each coordinate mutates with probability `rate`; a mutated
/// coordinate moves by a fraction of its range drawn from a polynomial
/// distribution of index `eta` (large `eta`: small moves), truncated so
/// that it stays inside `[lower, upper]`.
///
/// Unlike the [`AccelerationMutation`], it does not move towards the best:
/// it keeps exploring around each individual, which a population needs on
/// a multimodal problem.
///
/// ```
/// use hpsoga::operators::polynomial_mutation;
/// use rand::SeedableRng;
///
/// let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(1);
/// let mut x = [0.5, 0.5, 0.5];
/// polynomial_mutation(&mut x, &[0.0; 3], &[1.0; 3], 20.0, 1.0, &mut rng);
/// assert!(x.iter().all(|v| (0.0..=1.0).contains(v)));
/// assert!(x.iter().any(|&v| v != 0.5));
/// ```
pub fn polynomial_mutation<R: Rng + ?Sized>(
    x: &mut [f64],
    lower: &[f64],
    upper: &[f64],
    eta: f64,
    rate: f64,
    rng: &mut R,
) {
    use rand::RngExt;
    let power = 1.0 / (eta + 1.0);
    for ((v, &lo), &hi) in x.iter_mut().zip(lower).zip(upper) {
        if rng.random::<f64>() >= rate {
            continue;
        }
        let u: f64 = rng.random();
        let width = hi - lo;
        let y = *v;
        let deltaq = if u < 0.5 {
            let xy = 1.0 - (y - lo) / width;
            let val = 2.0 * u + (1.0 - 2.0 * u) * xy.powf(eta + 1.0);
            val.powf(power) - 1.0
        } else {
            let xy = 1.0 - (hi - y) / width;
            let val = 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * xy.powf(eta + 1.0);
            1.0 - val.powf(power)
        };
        let moved = (y + deltaq * width).clamp(lo, hi);
        if moved.is_finite() {
            *v = moved;
        }
    }
}

/// Which mutation the genetic step applies to a child.
///
/// ```
/// use hpsoga::operators::Mutation;
/// assert!(Mutation::polynomial(20.0).validate().is_ok());
/// assert!(Mutation::Polynomial { eta: -1.0, rate: None }.validate().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Mutation {
    /// The paper's adaptive acceleration mutation towards the best
    /// (eqs. 27-28).
    Acceleration(AccelerationMutation),
    /// Polynomial mutation (see [`polynomial_mutation`]).
    Polynomial {
        /// Distribution index (> 0; 20 in pymoo and NSGA-II).
        eta: f64,
        /// Probability that a coordinate mutates; `None` is 1 / dimension,
        /// the usual choice (one coordinate per child on average).
        rate: Option<f64>,
    },
}

impl Mutation {
    /// Polynomial mutation of index `eta` at the usual rate, 1 / dimension.
    pub fn polynomial(eta: f64) -> Self {
        Mutation::Polynomial { eta, rate: None }
    }

    /// Checks the mutation's values.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] naming the bad value.
    pub fn validate(&self) -> Result<()> {
        match *self {
            Mutation::Acceleration(m) => {
                check_non_negative("rho", m.rho())?;
                check_non_negative("beta", m.beta())
            }
            Mutation::Polynomial { eta, rate } => {
                if !(eta.is_finite() && eta > 0.0) {
                    return Err(Error::setting(
                        "polynomial mutation eta",
                        eta,
                        "a finite value > 0",
                    ));
                }
                match rate {
                    Some(r) => check_probability("polynomial mutation rate", r),
                    None => Ok(()),
                }
            }
        }
    }
}

impl From<AccelerationMutation> for Mutation {
    fn from(m: AccelerationMutation) -> Self {
        Mutation::Acceleration(m)
    }
}
