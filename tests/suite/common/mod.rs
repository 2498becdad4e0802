//! Vehicle models and problems the integration tests share.

/// Decisions of the reference scenario that fly the whole manoeuvre.
#[path = "../../../examples/shared/flights.rs"]
pub mod flights;

use hpsoga::formation::Vehicle;
use hpsoga::lanes::Real;
use hpsoga::{
    Bounds, ConstrainedProblem, ConstraintCounts, EvaluationFailure, VectorConstrained,
    ViolationMeasure,
};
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

/// The pressure-vessel design problem (Sandgren 1990; continuous form of
/// Coello 2000): shell and head thickness, radius, length.
pub struct PressureVessel(pub Bounds);

impl ConstrainedProblem for PressureVessel {
    fn bounds(&self) -> &Bounds {
        &self.0
    }
    fn constraint_counts(&self) -> ConstraintCounts {
        ConstraintCounts::new(4, 0)
    }
    fn objective_and_constraints(
        &self,
        x: &[f64],
        g: &mut [f64],
        _: &mut [f64],
    ) -> Result<f64, EvaluationFailure> {
        let (ts, th, r, l) = (x[0], x[1], x[2], x[3]);
        let pi = std::f64::consts::PI;
        g[0] = -ts + 0.0193 * r;
        g[1] = -th + 0.00954 * r;
        g[2] = -pi * r * r * l - 4.0 / 3.0 * pi * r.powi(3) + 1_296_000.0;
        g[3] = l - 240.0;
        Ok(0.6224 * ts * r * l + 1.7781 * th * r * r + 3.1661 * ts * ts * l + 19.84 * ts * ts * r)
    }
}

pub fn pressure_vessel() -> VectorConstrained<PressureVessel> {
    let bounds = Bounds::new(vec![0.0, 0.0, 10.0, 10.0], vec![99.0, 99.0, 200.0, 200.0]).unwrap();
    // The volume constraint is in cubic inches: scale it to a fraction of
    // the required volume, so that the four weigh alike.
    let measure = ViolationMeasure::new(ConstraintCounts::new(4, 0))
        .unwrap()
        .with_inequality_scales(vec![1.0, 1.0, 1_296_000.0, 240.0])
        .unwrap();
    VectorConstrained::with_measure(PressureVessel(bounds), measure).unwrap()
}

/// The pressure vessel's best known design cost (Coello and Montes 2002,
/// and later), with L <= 200: at (0.7782, 0.3846, 40.3196, 200).
pub const PRESSURE_VESSEL_OPTIMUM: f64 = 5885.3328;

/// The decision of a solution of the reference scenario the paper example
/// wrote (the tuned preset's HPSOGA, `docs/figures/tuned/hpsoga`).
pub fn tuned_hpsoga_decision() -> Vec<f64> {
    let text = std::fs::read_to_string("docs/figures/tuned/hpsoga/solution.json").unwrap();
    let stored: serde_json::Value = serde_json::from_str(&text).unwrap();
    stored["decision"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect()
}

/// Every entry within 1e-6 of central differences, at one of three steps.
///
/// A per-interval extreme is kinked where two nodes tie for it, and a
/// central difference whose two points straddle a tie mixes the two
/// sides; a smaller step straddles it no more. A wrong derivative is
/// wrong at every step, so the test asks for agreement at one of them.
pub fn assert_exact(problem: &dyn hpsoga::Problem, x: &[f64]) {
    let checks: Vec<_> = [None, Some(2e-6), Some(1e-6)]
        .into_iter()
        .map(|step| hpsoga::check_derivatives(problem, x, step).unwrap())
        .collect();
    let best = |f: &dyn Fn(&hpsoga::DerivativeCheck) -> f64| {
        checks.iter().map(f).fold(f64::INFINITY, f64::min)
    };
    let g = best(&|c| c.gradient.unwrap().error);
    let j = best(&|c| c.jacobian.unwrap().error);
    assert!(g < 1e-6, "gradient {:?}", checks[0].gradient);
    assert!(j < 1e-6, "Jacobian {:?}", checks[0].jacobian);
    // Outside the pattern, nothing moves: a constraint of interval k does
    // not see the controls of later intervals, nor of other vehicles.
    if let Some(o) = checks[0].outside_pattern {
        assert_eq!(o.estimate, 0.0, "outside the pattern {o:?}");
    }
}

/// `count` full flights of `problem` (see [`flights`]) climbing gently:
/// each load factor raised by 0.002 per vehicle number, off the kink of
/// |flight-path angle| at 0 where level flight keeps it.
pub fn climbing_flights(
    problem: &hpsoga::formation::AircraftFormation,
    count: usize,
    seed: u64,
) -> Vec<f64> {
    let layout = problem.layout();
    let mut rows = flights::full_flights(problem, count, seed);
    for x in rows.chunks_mut(layout.len()) {
        for v in 0..layout.vehicles() {
            for k in 0..layout.intervals() {
                x[layout.index(v, k, 1)] += 0.002 * (1 + v) as f64;
            }
        }
    }
    rows
}

/// `sum (x_i - target)^2` on a box the target lies outside of: the optimum
/// is on the box's corner, which makes the engines push against the walls.
pub struct Corner {
    pub bounds: Bounds,
    pub target: f64,
}

impl hpsoga::Problem for Corner {
    fn bounds(&self) -> &Bounds {
        &self.bounds
    }
    fn evaluate(&self, x: &[f64]) -> hpsoga::EvaluationResult {
        Ok(hpsoga::Evaluation::feasible(
            x.iter()
                .map(|v| (v - self.target) * (v - self.target))
                .sum(),
        ))
    }
}
