//! Vehicle models the integration tests share.

use hpsoga::formation::Vehicle;
use hpsoga::lanes::Real;
use nalgebra::{SVector, Vector3};

/// A point carried by a wind that strengthens with time, `w(t) = 0.5 t`
/// along +x, plus its commanded velocity: the dynamics read the time.
#[derive(Debug, Clone, Copy)]
pub struct Drifter;

pub const GUST: f64 = 0.5;

impl Vehicle<3, 3> for Drifter {
    type Control<T: Real> = SVector<T, 3>;
    fn control_bounds(&self) -> ([f64; 3], [f64; 3]) {
        ([-5.0; 3], [5.0; 3])
    }
    fn prepare<T: Real>(&self, u: &SVector<T, 3>) -> SVector<T, 3> {
        *u
    }
    fn derivative<T: Real>(&self, t: T, _s: &SVector<T, 3>, u: &SVector<T, 3>) -> SVector<T, 3> {
        SVector::from([u[0] + t * GUST, u[1], u[2]])
    }
    fn envelope_violation<T: Real>(&self, _s: &SVector<T, 3>) -> T {
        T::splat(0.0)
    }
    fn position<T: Real>(&self, s: &SVector<T, 3>) -> Vector3<T> {
        *s
    }
    fn velocity(&self, _s: &SVector<f64, 3>, u: &SVector<f64, 3>) -> Vector3<f64> {
        *u
    }
}
