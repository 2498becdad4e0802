//! The integrators' costs: one RK4 step of a 6-state system (the point-mass
//! aircraft of the formation problem, with a fixed control), and Dopri5
//! over one period of the Arenstorf orbit at rtol = atol = 1e-6.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use hpsoga::integrate::reference::Arenstorf;
use hpsoga::integrate::{Dopri5, Rk4};
use nalgebra::Vector6;

/// The point-mass equations (29)-(34) with thrust, load factor and bank
/// held constant.
fn aircraft(_t: f64, s: &Vector6<f64>) -> Vector6<f64> {
    const G: f64 = 9.80665;
    const W: f64 = 5000.0 * G;
    const S: f64 = 20.0;
    let (thrust, n, phi): (f64, f64, f64) = (9000.0, 1.1, 0.3);
    let (v, gamma, chi) = (s[0], s[1], s[2]);
    let q = 0.5 * v * v;
    let drag = q * S * 0.02 + 0.1 * (n * W) * (n * W) / (q * S);
    Vector6::new(
        G * ((thrust - drag) / W - gamma.sin()),
        G / v * (n * phi.cos() - gamma.cos()),
        G * n * phi.sin() / (v * gamma.cos()),
        v * gamma.cos() * chi.cos(),
        v * gamma.cos() * chi.sin(),
        -v * gamma.sin(),
    )
}

fn integrators(c: &mut Criterion) {
    let s0 = Vector6::new(200.0, 0.0, 0.0, 0.0, 0.0, 2000.0);
    c.bench_function("rk4_step_aircraft6", |b| {
        b.iter(|| Rk4::step(&aircraft, black_box(0.0), black_box(&s0), black_box(0.5)))
    });
    let dp = Dopri5::new(1e-6, 1e-6).unwrap();
    c.bench_function("dopri5_arenstorf_period_1e-6", |b| {
        b.iter(|| {
            dp.integrate(
                &Arenstorf,
                0.0,
                black_box(&Arenstorf::START),
                Arenstorf::PERIOD,
            )
            .unwrap()
        })
    });
}

criterion_group!(benches, integrators);
criterion_main!(benches);
