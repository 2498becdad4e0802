//! Classic reference problems for checking and timing integrators.

use nalgebra::{Vector2, Vector4};

use super::OdeSystem;

/// The Arenstorf orbit: the restricted three-body problem (a satellite
/// around the earth and moon, in the frame rotating with them) on a
/// periodic orbit (Hairer, Norsett and Wanner, Solving ODEs I, II.0).
/// State `(y1, y2, y1', y2')`.
///
/// Its close passes by the earth make it a stiff test of step-size
/// control: a fixed step needs tens of thousands of steps, an adaptive one
/// a few hundred.
///
/// ```
/// use hpsoga::integrate::{Dopri5, reference::Arenstorf};
/// let s = Dopri5::new(1e-10, 1e-10)?.integrate(&Arenstorf, 0.0, &Arenstorf::START, Arenstorf::PERIOD)?;
/// assert!((s.state - Arenstorf::START).norm() < 1e-4);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, Copy, Default)]
pub struct Arenstorf;

impl Arenstorf {
    /// The moon's share of the total mass.
    pub const MU: f64 = 0.012277471;
    /// The orbit's period, as Hairer, Norsett and Wanner give it (rounded to
    /// `f64`: 17.0652165601579625588917206249).
    #[allow(clippy::excessive_precision)]
    pub const PERIOD: f64 = 17.065_216_560_157_962_558_891_720_624_9;
    /// The start of the periodic orbit (the last digits, like the period's,
    /// are the book's: -2.00158510637908252240537862224).
    #[allow(clippy::excessive_precision)]
    pub const START: Vector4<f64> =
        Vector4::new(0.994, 0.0, 0.0, -2.001_585_106_379_082_522_405_378_622_24);
}

impl OdeSystem<f64, 4> for Arenstorf {
    fn derivative(&self, _t: f64, y: &Vector4<f64>) -> Vector4<f64> {
        let mu = Self::MU;
        let mu1 = 1.0 - mu;
        let d1 = ((y[0] + mu).powi(2) + y[1].powi(2)).powf(1.5);
        let d2 = ((y[0] - mu1).powi(2) + y[1].powi(2)).powf(1.5);
        Vector4::new(
            y[2],
            y[3],
            y[0] + 2.0 * y[3] - mu1 * (y[0] + mu) / d1 - mu * (y[0] - mu1) / d2,
            y[1] - 2.0 * y[2] - mu1 * y[1] / d1 - mu * y[1] / d2,
        )
    }
}

/// The Van der Pol oscillator `x'' = mu (1 - x^2) x' - x`, as the system
/// `(x, x')`. Mildly nonlinear at `mu = 1`, stiff for large `mu`.
///
/// ```
/// use hpsoga::integrate::{OdeSystem, reference::VanDerPol};
/// use nalgebra::Vector2;
/// let d = VanDerPol { mu: 1.0 }.derivative(0.0, &Vector2::new(2.0, 0.0));
/// assert_eq!(d, Vector2::new(0.0, -2.0));
/// ```
#[derive(Debug, Clone, Copy)]
pub struct VanDerPol {
    /// The damping parameter.
    pub mu: f64,
}

impl OdeSystem<f64, 2> for VanDerPol {
    fn derivative(&self, _t: f64, y: &Vector2<f64>) -> Vector2<f64> {
        Vector2::new(y[1], self.mu * (1.0 - y[0] * y[0]) * y[1] - y[0])
    }
}
