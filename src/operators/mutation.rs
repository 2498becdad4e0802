use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::error::{Result, check_non_negative};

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
