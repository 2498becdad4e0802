//! Dormand-Prince 5(4) on two classic reference problems, at three
//! tolerances: one markdown table on stdout.
//!
//! ```sh
//! cargo run --release --example ode_reference
//! ```
//!
//! - Arenstorf orbit (Hairer, Norsett and Wanner, Solving ODEs I, II.0): the
//!   restricted three-body problem over one period; the final error is the
//!   distance from the starting point in the (position, velocity) space.
//! - Van der Pol with mu = 1 from (2, 0) over [0, 20]; the final error is the
//!   distance from a run at rtol = atol = 1e-12.

use hpsoga::integrate::Dopri5;
use hpsoga::integrate::reference::{Arenstorf, VanDerPol};
use nalgebra::Vector2;

fn main() -> Result<(), hpsoga::Error> {
    println!("problem | rtol | accepted | rejected | fevals | final_error");
    println!("---|---|---|---|---|---");
    let y0 = Arenstorf::START;
    let van_der_pol = VanDerPol { mu: 1.0 };
    let v0 = Vector2::new(2.0, 0.0);
    let reference = Dopri5::new(1e-12, 1e-12)?
        .integrate(&van_der_pol, 0.0, &v0, 20.0)?
        .state;
    for tol in [1e-3, 1e-6, 1e-9] {
        let s = Dopri5::new(tol, tol)?.integrate(&Arenstorf, 0.0, &y0, Arenstorf::PERIOD)?;
        println!(
            "arenstorf | {tol:.0e} | {} | {} | {} | {:.3e}",
            s.accepted,
            s.rejected,
            s.evaluations,
            (s.state - y0).norm()
        );
    }
    for tol in [1e-3, 1e-6, 1e-9] {
        let s = Dopri5::new(tol, tol)?.integrate(&van_der_pol, 0.0, &v0, 20.0)?;
        println!(
            "van_der_pol | {tol:.0e} | {} | {} | {} | {:.3e}",
            s.accepted,
            s.rejected,
            s.evaluations,
            (s.state - reference).norm()
        );
    }
    Ok(())
}
