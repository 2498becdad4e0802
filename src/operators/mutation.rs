//! Mutation: the paper's acceleration mutation and polynomial mutation,
//! the [`MutationOperator`] trait a genetic step calls, and [`Mutation`],
//! the crate's two as values of it.

use std::any::Any;
use std::fmt;
use std::sync::Arc;

use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::engine::SearchRng;
use crate::error::{Error, Result, check_non_negative, check_probability};
use crate::problem::Bounds;
use crate::slot::{Family, Recorded, Slot};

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
    polynomial_moves(x, lower, upper, eta, (eta, 0.0), rate, rng);
}

/// Polynomial mutation of each coordinate with probability `rate`, its
/// move drawn with index `jump.0` with probability `jump.1` and with `eta`
/// otherwise: what both [`Mutation::Polynomial`] (`jump.1 = 0`) and
/// [`Mutation::PolynomialWithJumps`] do.
fn polynomial_moves<R: Rng + ?Sized>(
    x: &mut [f64],
    lower: &[f64],
    upper: &[f64],
    eta: f64,
    (jump_eta, jump_probability): (f64, f64),
    rate: f64,
    rng: &mut R,
) {
    use rand::RngExt;
    for ((v, &lo), &hi) in x.iter_mut().zip(lower).zip(upper) {
        if rng.random::<f64>() >= rate {
            continue;
        }
        // No draw for the jump at probability 0, so that the stream (and
        // the run) of a mutation without jumps is plain polynomial's.
        let jump = jump_probability > 0.0 && rng.random::<f64>() < jump_probability;
        let index = if jump { jump_eta } else { eta };
        polynomial_step(v, lo, hi, index, rng.random());
    }
}

/// Moves `v` inside `[lo, hi]` by Deb's bounded polynomial distribution of
/// index `eta`, for the uniform draw `u`.
fn polynomial_step(v: &mut f64, lo: f64, hi: f64, eta: f64, u: f64) {
    let power = 1.0 / (eta + 1.0);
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

/// Which mutation the genetic step applies to a child.
///
/// ```
/// use hpsoga::operators::{Mutation, MutationOperator};
/// assert!(Mutation::polynomial(20.0).validate().is_ok());
/// assert!(Mutation::polynomial_with_jumps(20.0).validate().is_ok());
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
    /// Polynomial mutation that now and then takes a long step: each
    /// coordinate chosen to mutate draws its move with index `jump_eta`
    /// (a wide distribution) with probability `jump_probability`, and with
    /// `eta` otherwise. A population that has agreed on a coordinate can
    /// then still cross to a basin far from it, which moves of index 20
    /// alone almost never do (a move of 2/3 of the range has probability
    /// about 1e-10; with index 1 it is 1/9). The idea is that of the
    /// long-tailed mutations of fast evolutionary programming (Yao, Liu and
    /// Lin, 1999) and of the heavy-tailed mutation of Doerr et al. (2017).
    PolynomialWithJumps {
        /// Distribution index of the usual moves (> 0).
        eta: f64,
        /// Distribution index of the long moves (> 0; 1 by default).
        jump_eta: f64,
        /// Probability that a mutating coordinate takes a long move (in
        /// [0, 1]; 0.05 by default).
        jump_probability: f64,
        /// Probability that a coordinate mutates; `None` is 1 / dimension.
        rate: Option<f64>,
    },
}

impl Mutation {
    /// Polynomial mutation of index `eta` at the usual rate, 1 / dimension.
    #[must_use]
    pub fn polynomial(eta: f64) -> Self {
        Mutation::Polynomial { eta, rate: None }
    }

    /// Polynomial mutation of index `eta` at the rate 1 / dimension, with
    /// one move in 20 of index 1 instead ([`Mutation::PolynomialWithJumps`];
    /// the default of [`Ga`](crate::Ga)).
    ///
    /// ```
    /// use hpsoga::operators::Mutation;
    /// assert_eq!(
    ///     Mutation::polynomial_with_jumps(20.0),
    ///     Mutation::PolynomialWithJumps { eta: 20.0, jump_eta: 1.0, jump_probability: 0.05, rate: None }
    /// );
    /// ```
    #[must_use]
    pub fn polynomial_with_jumps(eta: f64) -> Self {
        Mutation::PolynomialWithJumps {
            eta,
            jump_eta: 1.0,
            jump_probability: 0.05,
            rate: None,
        }
    }

    fn check(&self) -> Result<()> {
        match *self {
            Mutation::Acceleration(m) => {
                check_non_negative("rho", m.rho())?;
                check_non_negative("beta", m.beta())
            }
            Mutation::Polynomial { eta, rate } => {
                check_index("polynomial mutation eta", eta)?;
                check_rate(rate)
            }
            Mutation::PolynomialWithJumps {
                eta,
                jump_eta,
                jump_probability,
                rate,
            } => {
                check_index("polynomial mutation eta", eta)?;
                check_index("polynomial mutation jump_eta", jump_eta)?;
                check_probability("polynomial mutation jump_probability", jump_probability)?;
                check_rate(rate)
            }
        }
    }
}

fn check_index(name: &'static str, eta: f64) -> Result<()> {
    if eta.is_finite() && eta > 0.0 {
        Ok(())
    } else {
        Err(Error::setting(name, eta, "a finite value > 0"))
    }
}

fn check_rate(rate: Option<f64>) -> Result<()> {
    rate.map_or(Ok(()), |r| check_probability("polynomial mutation rate", r))
}

impl From<AccelerationMutation> for Mutation {
    fn from(m: AccelerationMutation) -> Self {
        Mutation::Acceleration(m)
    }
}

/// One child about to mutate: what a [`MutationOperator`] is handed.
#[derive(Debug)]
#[non_exhaustive]
pub struct Mutant<'a> {
    /// The child, inside the bounds. What the operator leaves outside them
    /// is repaired after it by the step's repair (a NaN goes to the
    /// midpoint).
    pub child: &'a mut [f64],
    /// The best point so far (the target of the paper's mutation).
    pub best: &'a [f64],
    /// The child's step memory, inherited from the parent it is closest
    /// to (zeros until [`remember`](MutationOperator::remember) writes
    /// one).
    pub memory: &'a [f64],
    /// Where the operator writes what
    /// [`remember`](MutationOperator::remember) needs once the child is
    /// evaluated (the paper's random move `d`).
    pub delta: &'a mut [f64],
    /// The problem's box.
    pub bounds: &'a Bounds,
}

/// A mutation: how a genetic step changes a child chosen for it.
///
/// [`Mutation`] is the crate's two; a mutation of one's own is a type
/// implementing this trait, set with
/// [`GeneticStep::mutation`](crate::GeneticStep::mutation). A mutation
/// may keep a step memory per individual, as the paper's does: it reads
/// [`Mutant::memory`] and writes [`Mutant::delta`], and
/// [`remember`](Self::remember) updates the memory once the child is
/// evaluated. It draws only from `rng`, the run's stream.
///
/// ```
/// use hpsoga::operators::{Mutant, MutationOperator};
/// use hpsoga::{Ga, GeneticStep, Optimizer, SearchRng, Termination, testfns::Sphere};
/// use rand::RngExt;
///
/// /// Nudges one coordinate by up to 1 % of its interval either way (the
/// /// step repairs what leaves the box).
/// #[derive(Debug)]
/// struct Nudge;
///
/// impl MutationOperator for Nudge {
///     fn mutate(&self, m: Mutant<'_>, rng: &mut SearchRng) {
///         let j = rng.random_range(0..m.child.len());
///         let width = m.bounds.upper()[j] - m.bounds.lower()[j];
///         m.child[j] += 0.01 * width * (2.0 * rng.random::<f64>() - 1.0);
///     }
/// }
///
/// let ga = Ga::new().genetic(GeneticStep::deb().mutation(Nudge));
/// let report = ga.minimize(&Sphere::new(4)?, &Termination::new().max_evaluations(5_000), 3)?;
/// assert!(report.best.objective < 1e-2);
/// # Ok::<(), hpsoga::Error>(())
/// ```
pub trait MutationOperator: Any + fmt::Debug + Send + Sync {
    /// Mutates `mutant.child` in place.
    fn mutate(&self, mutant: Mutant<'_>, rng: &mut SearchRng);

    /// After the mutated child is evaluated: updates its step memory from
    /// the `delta` that [`mutate`](Self::mutate) wrote, knowing whether
    /// the child beat its parent. Nothing by default.
    fn remember(&self, memory: &mut [f64], delta: &[f64], improved: bool) {
        let _ = (memory, delta, improved);
    }

    /// Checks the operator's settings; called before a run's first
    /// evaluation.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] naming the first bad value.
    fn validate(&self) -> Result<()> {
        Ok(())
    }

    /// What identifies the operator's settings (in a checkpoint, in a
    /// comparison of two steps); the `Debug` form by default.
    fn description(&self) -> String {
        format!("{self:?}")
    }
}

impl MutationOperator for Mutation {
    fn mutate(&self, m: Mutant<'_>, rng: &mut SearchRng) {
        match *self {
            Mutation::Acceleration(a) => a.mutate(m.child, m.best, m.memory, m.delta, rng),
            Mutation::Polynomial { eta, rate } => {
                let rate = rate.unwrap_or(1.0 / m.child.len() as f64);
                let (lo, hi) = (m.bounds.lower(), m.bounds.upper());
                polynomial_mutation(m.child, lo, hi, eta, rate, rng);
            }
            Mutation::PolynomialWithJumps {
                eta,
                jump_eta,
                jump_probability,
                rate,
            } => {
                let rate = rate.unwrap_or(1.0 / m.child.len() as f64);
                let (lo, hi) = (m.bounds.lower(), m.bounds.upper());
                polynomial_moves(
                    m.child,
                    lo,
                    hi,
                    eta,
                    (jump_eta, jump_probability),
                    rate,
                    rng,
                );
            }
        }
    }

    fn remember(&self, memory: &mut [f64], delta: &[f64], improved: bool) {
        if let Mutation::Acceleration(a) = self {
            a.update_memory(memory, delta, improved);
        }
    }

    /// # Errors
    /// [`Error::InvalidSetting`] naming the bad value.
    ///
    /// ```
    /// use hpsoga::operators::{Mutation, MutationOperator};
    /// assert!(Mutation::polynomial(20.0).validate().is_ok());
    /// assert!(Mutation::Polynomial { eta: -1.0, rate: None }.validate().is_err());
    /// ```
    fn validate(&self) -> Result<()> {
        self.check()
    }
}

/// The paper's mutation on its own is [`Mutation::Acceleration`].
impl MutationOperator for AccelerationMutation {
    fn mutate(&self, m: Mutant<'_>, rng: &mut SearchRng) {
        Mutation::Acceleration(*self).mutate(m, rng);
    }
    fn remember(&self, memory: &mut [f64], delta: &[f64], improved: bool) {
        self.update_memory(memory, delta, improved);
    }
    fn validate(&self) -> Result<()> {
        Mutation::Acceleration(*self).check()
    }
    fn description(&self) -> String {
        format!("{:?}", Mutation::Acceleration(*self))
    }
}

/// The family of mutations, for [`Slot`]: an [`AccelerationMutation`] set
/// on its own is the crate's [`Mutation::Acceleration`].
#[derive(Debug)]
pub(crate) struct MutationFamily;

impl Family for MutationFamily {
    type Dyn = dyn MutationOperator;
    type Own = Mutation;
    fn description(op: &Self::Dyn) -> String {
        op.description()
    }
    fn own(op: &Self::Dyn) -> Option<Mutation> {
        let any: &dyn Any = op;
        any.downcast_ref::<Mutation>().copied().or_else(|| {
            any.downcast_ref::<AccelerationMutation>()
                .map(|&a| a.into())
        })
    }
    fn from_own(own: Mutation) -> Arc<Self::Dyn> {
        Arc::new(own)
    }
    fn recorded(description: String) -> Arc<Self::Dyn> {
        Arc::new(Recorded {
            family: "mutation",
            description,
        })
    }
}

/// The mutation a genetic step holds.
pub(crate) type MutationBox = Slot<MutationFamily>;

/// A mutation read back from a file leaves the child as it is if it is
/// ever run (it is not: it refuses to validate).
impl MutationOperator for Recorded {
    fn mutate(&self, _: Mutant<'_>, _: &mut SearchRng) {}
    fn validate(&self) -> Result<()> {
        Err(self.refusal())
    }
    fn description(&self) -> String {
        self.description.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use rand::SeedableRng;

    /// Mutates `x` once with `m` on `bounds`, drawing from `rng`.
    fn mutate(m: &Mutation, x: &mut [f64], bounds: &Bounds, rng: &mut SearchRng) {
        let n = x.len();
        let (best, memory, mut delta) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mutant = Mutant {
            child: x,
            best: &best,
            memory: &memory,
            delta: &mut delta,
            bounds,
        };
        m.mutate(mutant, rng);
    }

    proptest! {
        /// Every child stays in the box, and without jumps the mutation
        /// is `Polynomial` draw for draw.
        #[test]
        fn jumps_keep_the_box_and_probability_zero_is_polynomial(
            start in prop::collection::vec(0.0f64..=1.0, 1..8),
            width in 1e-6f64..1e6,
            eta in 0.5f64..100.0,
            jump_eta in 0.1f64..100.0,
            jump_probability in 0.0f64..=1.0,
            rate in prop::option::of(0.0f64..=1.0),
            seed in any::<u64>(),
        ) {
            let n = start.len();
            let bounds = Bounds::new(vec![-width; n], vec![width; n]).unwrap();
            let x0: Vec<f64> = start.iter().map(|s| (2.0 * s - 1.0) * width).collect();
            let jumps = Mutation::PolynomialWithJumps { eta, jump_eta, jump_probability, rate };
            let mut x = x0.clone();
            mutate(&jumps, &mut x, &bounds, &mut SearchRng::seed_from_u64(seed));
            prop_assert!(x.iter().all(|v| (-width..=width).contains(v)), "{x:?}");

            let none = Mutation::PolynomialWithJumps { eta, jump_eta, jump_probability: 0.0, rate };
            let (mut a, mut b) = (x0.clone(), x0);
            mutate(&none, &mut a, &bounds, &mut SearchRng::seed_from_u64(seed));
            mutate(&Mutation::Polynomial { eta, rate }, &mut b, &bounds, &mut SearchRng::seed_from_u64(seed));
            prop_assert_eq!(a, b);
        }
    }

    /// How often a coordinate at the middle of [0, 1] moves by more than
    /// 0.3, against the bounded polynomial distribution's own figure: from
    /// the middle, index eta moves down that far when its draw u <
    /// (0.7^(eta + 1) - 0.5^(eta + 1)) / (2 (1 - 0.5^(eta + 1))), and up as
    /// often: 2 (0.49 - 0.25) / 1.5 = 0.32 for eta = 1, 5.6e-4 for eta = 20.
    #[test]
    fn long_moves_come_as_often_as_the_jump_index_gives() {
        let bounds = Bounds::new(vec![0.0], vec![1.0]).unwrap();
        let mut rng = SearchRng::seed_from_u64(11);
        let mut long_share = |m: Mutation| {
            let n = 40_000;
            let long = (0..n)
                .filter(|_| {
                    let mut x = [0.5];
                    mutate(&m, &mut x, &bounds, &mut rng);
                    (x[0] - 0.5).abs() > 0.3
                })
                .count();
            long as f64 / n as f64
        };
        let half = Mutation::PolynomialWithJumps {
            eta: 20.0,
            jump_eta: 1.0,
            jump_probability: 0.5,
            rate: Some(1.0),
        };
        // 0.5 * 0.32 + 0.5 * 5.6e-4, and the binomial spread is 0.0018.
        let share = long_share(half);
        assert!((share - 0.1603).abs() < 0.01, "{share}");
        let plain = long_share(Mutation::Polynomial {
            eta: 20.0,
            rate: Some(1.0),
        });
        assert!(plain < 2e-3, "{plain}");
        // The default's one move in 20: 0.05 * 0.32 + 0.95 * 5.6e-4.
        let Mutation::PolynomialWithJumps {
            eta,
            jump_eta,
            jump_probability,
            ..
        } = Mutation::polynomial_with_jumps(20.0)
        else {
            unreachable!()
        };
        let default = long_share(Mutation::PolynomialWithJumps {
            eta,
            jump_eta,
            jump_probability,
            rate: Some(1.0),
        });
        assert!((default - 0.0165).abs() < 0.003, "{default}");
    }

    #[test]
    fn bad_jump_settings_are_refused_by_name() {
        let base = Mutation::polynomial_with_jumps(20.0);
        let Mutation::PolynomialWithJumps { eta, rate, .. } = base else {
            unreachable!()
        };
        for (jump_eta, jump_probability, name) in [
            (0.0, 0.05, "jump_eta"),
            (f64::NAN, 0.05, "jump_eta"),
            (1.0, 1.5, "jump_probability"),
            (1.0, f64::NAN, "jump_probability"),
        ] {
            let m = Mutation::PolynomialWithJumps {
                eta,
                jump_eta,
                jump_probability,
                rate,
            };
            let e = m.validate().unwrap_err().to_string();
            assert!(e.contains(name), "{e}");
        }
    }
}
