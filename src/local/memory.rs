//! What a local solver allocates for a problem of a given size, so that a
//! stage that would exhaust the machine is refused before it starts.

use crate::error::{Error, Result};
use crate::problem::{ConstraintCounts, Problem};

use super::{LocalSearch, LocalSolver};

/// The bytes `solver` allocates for `n` variables and `counts`
/// constraints: its dense workspace and this crate's Jacobian copies,
/// computed without overflow.
pub(crate) fn solver_bytes(solver: &LocalSolver, n: usize, counts: ConstraintCounts) -> u128 {
    let (n, ineq, eq) = (
        n as u128,
        counts.inequality as u128,
        counts.equality as u128,
    );
    let m = ineq + eq;
    let values = match solver {
        // SLSQP's workspace (Kraft's LEN_W with N1 = n + 1 and
        // MINEQ = m - meq + 2 N1), NLopt's copies of the iterate and the
        // Jacobian, and this crate's dense Jacobian and its derivatives.
        LocalSolver::Slsqp => {
            let n1 = n + 1;
            let mineq = ineq + 2 * n1;
            let len_w = (3 * n1 + m) * (n1 + 1)
                + (n1 + 1).saturating_sub(eq) * (mineq + 2)
                + 2 * mineq
                + (n1 + mineq) * n1.saturating_sub(eq)
                + 2 * eq
                + n1
                + (n + 1) * n / 2
                + 2 * m
                + 3 * n
                + 3 * n1
                + 1;
            len_w + (m + 1) * (n + 1) + mineq + 3 * m * n + 4 * n
        }
        // COBYLA (NLopt's) counts each equality twice and each finite
        // bound once: m' = ineq + 2 eq + 2 n, and a workspace of
        // n (3 n + 2 m' + 11) + 4 m' + 6 values.
        LocalSolver::Cobyla { .. } => {
            let mc = ineq + 2 * eq + 2 * n;
            n * (3 * n + 2 * mc + 11) + 4 * mc + 6 + m * n
        }
        // IPOPT: its copy of the dense Jacobian with two 32-bit indices
        // per entry (two numbers' worth), a factor of the KKT matrix of
        // n + m' rows that may fill in completely, and this crate's
        // Jacobian and its derivatives.
        LocalSolver::Ipopt => {
            let mc = ineq + 2 * eq;
            let kkt = n + mc;
            2 * mc * n + kkt * kkt + 3 * m * n + 20 * n
        }
    };
    values * 8
}

/// Refuses a stage whose solver would allocate more than
/// [`LocalSearch::MAX_SOLVER_BYTES`] for `problem`, with the figure.
pub(crate) fn check(settings: &LocalSearch, problem: &dyn Problem) -> Result<()> {
    let (n, counts) = (problem.dimension(), problem.constraint_counts());
    let bytes = solver_bytes(&settings.solver, n, counts);
    if bytes > u128::from(LocalSearch::MAX_SOLVER_BYTES) {
        return Err(Error::setting(
            "local stage",
            format!(
                "{:?} on {n} variables and {} constraints, which needs {:.1} GB",
                settings.solver,
                counts.total(),
                bytes as f64 / 1e9
            ),
            "a problem whose dense solver workspace fits in LocalSearch::MAX_SOLVER_BYTES (2 GiB): fewer variables or constraints, or no local stage",
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The formation problem's size (151 variables, 351 rows) needs a few
    /// megabytes; SLSQP's workspace grows as the square of the size.
    #[test]
    fn the_estimate_grows_as_the_square_of_the_size() {
        let counts = ConstraintCounts::new(350, 1);
        let small = solver_bytes(&LocalSolver::Slsqp, 151, counts);
        assert!(small > 8 * 151 * 151 && small < 16 << 20, "{small}");
        let twice = solver_bytes(&LocalSolver::Slsqp, 302, ConstraintCounts::new(700, 2));
        let ratio = twice as f64 / small as f64;
        assert!((3.5..4.5).contains(&ratio), "{ratio}");
        // NLopt's COBYLA formula, by hand for n = 2, one inequality:
        // m' = 1 + 0 + 4 = 5; 2 (6 + 10 + 11) + 20 + 6 = 80, plus 2.
        let cobyla = LocalSolver::Cobyla { initial_step: 0.1 };
        assert_eq!(
            solver_bytes(&cobyla, 2, ConstraintCounts::new(1, 0)),
            8 * 82
        );
    }
}
