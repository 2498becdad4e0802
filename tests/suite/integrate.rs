//! The integrators against closed-form solutions, measured orders and
//! classic reference problems.

use hpsoga::integrate::Error;
use hpsoga::integrate::reference::Arenstorf;
use hpsoga::integrate::{Dopri5, Rk4};
use nalgebra::{Vector1, Vector2};
use std::ops::ControlFlow;

fn decay(_t: f64, x: &Vector1<f64>) -> Vector1<f64> {
    -x
}

fn oscillator(_t: f64, x: &Vector2<f64>) -> Vector2<f64> {
    Vector2::new(x[1], -x[0])
}

/// Logistic growth x' = x (1 - x): smooth, nonlinear, with
/// x(t) = 1 / (1 + (1/x0 - 1) e^-t).
fn logistic(_t: f64, x: &Vector1<f64>) -> Vector1<f64> {
    Vector1::new(x[0] * (1.0 - x[0]))
}

fn logistic_exact(t: f64, x0: f64) -> f64 {
    1.0 / (1.0 + (1.0 / x0 - 1.0) * (-t).exp())
}

#[test]
fn exponential_decay_matches_its_closed_form() {
    let x0 = Vector1::new(2.0);
    let exact = 2.0 * (-3.0f64).exp();
    let rk4 = Rk4::new(300)
        .unwrap()
        .integrate(&decay, 0.0, &x0, 3.0)
        .unwrap();
    assert!((rk4[0] - exact).abs() < 1e-9);
    let dp = Dopri5::new(1e-10, 1e-12)
        .unwrap()
        .integrate(&decay, 0.0, &x0, 3.0)
        .unwrap();
    assert!((dp.state[0] - exact).abs() < 1e-10);
}

#[test]
fn harmonic_oscillator_matches_its_closed_form_and_keeps_its_energy() {
    let x0 = Vector2::new(1.0, 0.0);
    let t1: f64 = 10.0;
    let exact = Vector2::new(t1.cos(), -t1.sin());
    let rk4 = Rk4::new(2000)
        .unwrap()
        .integrate(&oscillator, 0.0, &x0, t1)
        .unwrap();
    assert!((rk4 - exact).norm() < 1e-10);
    let dp = Dopri5::new(1e-10, 1e-10)
        .unwrap()
        .integrate(&oscillator, 0.0, &x0, t1)
        .unwrap();
    assert!((dp.state - exact).norm() < 1e-8);
    assert!((dp.state.norm_squared() - 1.0).abs() < 1e-8);
}

/// A right-hand side that depends on t exercises the nodes c_i of the
/// tableau, which every autonomous test ignores. RK4 is Simpson's rule on a
/// pure quadrature, exact for cubics; Dormand-Prince's fifth-order weights
/// are exact for quartics. A wrong node breaks both.
#[test]
fn non_autonomous_systems_match_their_closed_forms() {
    let cubic = |t: f64, _: &Vector1<f64>| Vector1::new(3.0 * t * t);
    for steps in [1, 2, 7] {
        let x = Rk4::new(steps)
            .unwrap()
            .integrate(&cubic, 1.0, &Vector1::new(1.0), 3.0)
            .unwrap();
        assert!((x[0] - 27.0).abs() < 1e-12, "{steps} steps: {}", x[0]);
    }
    let quartic = |t: f64, _: &Vector1<f64>| Vector1::new(5.0 * t.powi(4));
    for tol in [1e-3, 1e-8] {
        let s = Dopri5::new(tol, tol)
            .unwrap()
            .integrate(&quartic, 0.0, &Vector1::new(0.0), 2.0)
            .unwrap();
        assert!(
            (s.state[0] - 32.0).abs() < 1e-11,
            "tol {tol}: {}",
            s.state[0]
        );
    }
    // x' = -2 t x, x = exp(-t^2): the state and time both matter.
    let gauss = |t: f64, x: &Vector1<f64>| Vector1::new(-2.0 * t * x[0]);
    let exact = (-4.0f64).exp();
    let x = Rk4::new(400)
        .unwrap()
        .integrate(&gauss, 0.0, &Vector1::new(1.0), 2.0)
        .unwrap();
    assert!((x[0] - exact).abs() < 1e-9);
    let s = Dopri5::new(1e-11, 1e-13)
        .unwrap()
        .integrate(&gauss, 0.0, &Vector1::new(1.0), 2.0)
        .unwrap();
    assert!((s.state[0] - exact).abs() < 1e-11);
}

/// Least-squares slope of log(error) against log(step).
fn fitted_order(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (lx, ly): (Vec<f64>, Vec<f64>) = points.iter().map(|(h, e)| (h.ln(), e.ln())).unzip();
    let mx = lx.iter().sum::<f64>() / n;
    let my = ly.iter().sum::<f64>() / n;
    let sxy: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = lx.iter().map(|x| (x - mx).powi(2)).sum();
    sxy / sxx
}

#[test]
fn rk4_global_error_shrinks_sixteenfold_per_halving() {
    let (t1, x0) = (6.0, 0.05);
    let exact = logistic_exact(t1, x0);
    let points: Vec<(f64, f64)> = [8, 16, 32, 64, 128]
        .iter()
        .map(|&n| {
            let x = Rk4::new(n)
                .unwrap()
                .integrate(&logistic, 0.0, &Vector1::new(x0), t1)
                .unwrap();
            (t1 / n as f64, (x[0] - exact).abs())
        })
        .collect();
    let order = fitted_order(&points);
    assert!(
        (order - 4.0).abs() < 0.2,
        "fitted order {order}, {points:?}"
    );
}

#[test]
fn dopri5_error_follows_the_tolerance_over_four_decades() {
    let x0 = Vector2::new(1.0, 0.0);
    let t1: f64 = 20.0;
    let exact = Vector2::new(t1.cos(), -t1.sin());
    let mut points = Vec::new();
    let mut evaluations = Vec::new();
    for k in 6..=10 {
        let tol = 10f64.powi(-k);
        let s = Dopri5::new(tol, tol)
            .unwrap()
            .integrate(&oscillator, 0.0, &x0, t1)
            .unwrap();
        let err = (s.state - exact).norm();
        // The achieved error stays within a modest factor of the tolerance.
        assert!(
            err < 20.0 * tol && err > 0.05 * tol,
            "tol {tol}: error {err}"
        );
        points.push((tol, err));
        evaluations.push(s.evaluations);
    }
    let slope = fitted_order(&points);
    assert!((slope - 1.0).abs() < 0.1, "error ~ tol^{slope}");
    // Work grows like tol^(-1/5) for a fifth-order method: 10^(4/5) = 6.3
    // times over four decades.
    let ratio = *evaluations.last().unwrap() as f64 / evaluations[0] as f64;
    assert!((4.0..9.0).contains(&ratio), "work ratio {ratio}");
}

/// The Arenstorf orbit is periodic. Its close passes by the moon amplify
/// local errors by about 1e4 over one period, so the bound is 1e5 times the
/// tolerance.
#[test]
fn arenstorf_orbit_closes_after_one_period() {
    let y0 = Arenstorf::START;
    for tol in [1e-9, 1e-11] {
        let s = Dopri5::new(tol, tol)
            .unwrap()
            .integrate(&Arenstorf, 0.0, &y0, Arenstorf::PERIOD)
            .unwrap();
        let gap = (s.state - y0).norm();
        assert!(gap < 1e5 * tol, "tol {tol}: gap {gap}");
        assert_eq!(s.t, Arenstorf::PERIOD);
    }
}

#[test]
fn dense_output_agrees_with_a_direct_integration_to_the_same_time() {
    let y0 = Arenstorf::START;
    let tol = 1e-10;
    let dp = Dopri5::new(tol, tol).unwrap();
    let times = [0.1, 1.7, 3.3, 6.0, 9.9];
    let (dense, _) = dp.integrate_dense(&Arenstorf, 0.0, &y0, &times).unwrap();
    for (t, x) in times.iter().zip(&dense) {
        let direct = dp.integrate(&Arenstorf, 0.0, &y0, *t).unwrap().state;
        // Both are within the orbit's error amplification of the truth.
        assert!(
            (x - direct).norm() < 1e4 * tol,
            "t = {t}: {}",
            (x - direct).norm()
        );
    }
    // Inside every step, the continuous extension matches a cubic exactly.
    let cubic = |t: f64, _: &Vector1<f64>| Vector1::new(3.0 * t * t);
    let grid: Vec<f64> = (1..40).map(|i| i as f64 * 0.05).collect();
    let (xs, sol) = dp
        .integrate_dense(&cubic, 0.0, &Vector1::new(0.0), &grid)
        .unwrap();
    assert!(
        sol.accepted < grid.len(),
        "dense output was used between steps"
    );
    for (t, x) in grid.iter().zip(&xs) {
        assert!((x[0] - t.powi(3)).abs() < 1e-12, "t = {t}");
    }
}

#[test]
fn backward_integration_returns_to_the_start() {
    let x0 = Vector1::new(0.3);
    let dp = Dopri5::new(1e-11, 1e-11).unwrap();
    let fwd = dp.integrate(&logistic, 0.0, &x0, 5.0).unwrap();
    assert!((fwd.state[0] - logistic_exact(5.0, 0.3)).abs() < 1e-10);
    let back = dp.integrate(&logistic, 5.0, &fwd.state, 0.0).unwrap();
    assert!((back.state[0] - 0.3).abs() < 1e-10);
    assert_eq!(back.t, 0.0);
    let rk = Rk4::new(500).unwrap();
    let f = rk.integrate(&logistic, 0.0, &x0, 5.0).unwrap();
    let b = rk.integrate(&logistic, 5.0, &f, 0.0).unwrap();
    assert!((b[0] - 0.3).abs() < 1e-10);
}

#[test]
fn both_integrators_work_in_f32() {
    let decay32 = |_t: f32, x: &Vector1<f32>| -x;
    let exact = (-1.0f32).exp();
    let x = Rk4::new(50)
        .unwrap()
        .integrate(&decay32, 0.0f32, &Vector1::new(1.0f32), 1.0)
        .unwrap();
    assert!((x[0] - exact).abs() < 1e-6);
    let s = Dopri5::new(1e-5f32, 1e-6)
        .unwrap()
        .integrate(&decay32, 0.0, &Vector1::new(1.0f32), 1.0)
        .unwrap();
    assert!((s.state[0] - exact).abs() < 1e-5);
}

#[test]
fn rk4_callback_sees_every_step_and_can_stop() {
    let mut seen = Vec::new();
    let out = Rk4::new(8)
        .unwrap()
        .integrate_with(&oscillator, 0.0, &Vector2::new(1.0, 0.0), 4.0, |t, x| {
            seen.push(t);
            if x[0] < 0.0 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        })
        .unwrap();
    // cos t first goes negative after pi / 2 = 1.57: at the step ending at 2.
    assert_eq!(seen, vec![0.5, 1.0, 1.5, 2.0]);
    assert!(out.stopped && out.t == 2.0 && out.steps == 4);
}

#[test]
fn every_bad_input_and_failure_is_a_clear_error() {
    let x0 = Vector1::new(1.0);
    assert!(matches!(
        Rk4::new(0),
        Err(Error::InvalidSetting { name: "steps", .. })
    ));
    let rk = Rk4::new(10).unwrap();
    assert!(matches!(
        rk.integrate(&decay, f64::NAN, &x0, 1.0),
        Err(Error::NonFiniteInput { what: "t0", .. })
    ));
    assert!(matches!(
        rk.integrate(&decay, 0.0, &x0, f64::INFINITY),
        Err(Error::NonFiniteInput { what: "t1", .. })
    ));
    assert!(matches!(
        rk.integrate(&decay, 0.0, &Vector1::new(f64::NAN), 1.0),
        Err(Error::NonFiniteInput {
            what: "initial state",
            index: 0,
            ..
        })
    ));
    for (r, a) in [(0.0, 1e-6), (-1.0, 1e-6), (1e-6, 0.0), (f64::NAN, 1e-6)] {
        assert!(matches!(
            Dopri5::<f64>::new(r, a),
            Err(Error::InvalidSetting { .. })
        ));
    }

    // sqrt(x) of a negative state: NaN once x crosses zero (t = 1 for
    // x' = -1 from x = 1).
    let sqrt_rhs = |_t: f64, x: &Vector1<f64>| Vector1::new(-1.0 + 0.0 * x[0].sqrt());
    match rk.integrate(&sqrt_rhs, 0.0, &x0, 2.0) {
        Err(Error::NonFiniteDerivative { t }) => assert!(t > 1.0 && t <= 2.0, "t = {t}"),
        other => panic!("expected NonFiniteDerivative, got {other:?}"),
    }
    let dp = Dopri5::new(1e-8, 1e-8).unwrap();
    match dp.integrate(&sqrt_rhs, 0.0, &x0, 2.0) {
        Err(Error::NonFiniteDerivative { t }) => assert!(t > 0.9 && t <= 2.0, "t = {t}"),
        other => panic!("expected NonFiniteDerivative, got {other:?}"),
    }

    // x' = x^2 from 1 blows up at t = 1: the step size collapses there.
    let blow_up = |_t: f64, x: &Vector1<f64>| Vector1::new(x[0] * x[0]);
    match dp.integrate(&blow_up, 0.0, &x0, 2.0) {
        Err(Error::StepSizeUnderflow { t, .. }) => assert!((t - 1.0).abs() < 1e-3, "t = {t}"),
        Err(Error::NonFiniteDerivative { t }) => assert!((t - 1.0).abs() < 1e-3, "t = {t}"),
        other => panic!("expected a failure near t = 1, got {other:?}"),
    }
    match dp.clone().min_step(1e-3).integrate(&blow_up, 0.0, &x0, 2.0) {
        Err(Error::StepSizeUnderflow { t, min_step, .. }) => {
            assert!(t < 1.0 && min_step == 1e-3, "t = {t}")
        }
        other => panic!("expected StepSizeUnderflow, got {other:?}"),
    }
    match dp
        .clone()
        .max_steps(10)
        .integrate(&oscillator, 0.0, &Vector2::new(1.0, 0.0), 100.0)
    {
        Err(Error::MaxStepsReached { t, max_steps: 10 }) => assert!(t > 0.0 && t < 100.0),
        other => panic!("expected MaxStepsReached, got {other:?}"),
    }
    for bad in [
        dp.clone().safety(1.5),
        dp.clone().step_factors(0.0, 10.0),
        dp.clone().pi_beta(0.5),
        dp.clone().max_step(-1.0),
    ] {
        assert!(matches!(
            bad.integrate(&decay, 0.0, &x0, 1.0),
            Err(Error::InvalidSetting { .. })
        ));
    }
    assert!(dp.integrate_dense(&decay, 0.0, &x0, &[0.5, 0.2]).is_err());
    assert!(dp.integrate_dense(&decay, 0.0, &x0, &[]).is_err());
}

#[test]
fn integration_errors_convert_into_the_crate_error_and_keep_their_message() {
    let e = Rk4::new(0).unwrap_err();
    let message = e.to_string();
    let crate_error: hpsoga::Error = e.clone().into();
    assert_eq!(crate_error, hpsoga::Error::Integration(e));
    assert_eq!(crate_error.to_string(), message);
}
