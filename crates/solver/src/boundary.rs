//! Boundary speeds, checked against the bound where they apply.

use crate::error::SolveError;
use crate::problem::Problem;

/// Relative slack allowed between a requested boundary speed and the bound.
const BOUNDARY_SLACK: f64 = 1e-9;

/// `speed` if the pointwise bound at sample `k` allows it.
///
/// # Errors
/// [`SolveError::Infeasible`] at sample `k` otherwise.
pub(crate) fn boundary_speed(
    problem: &Problem<'_>,
    which: &str,
    k: usize,
    speed: f64,
) -> Result<f64, SolveError> {
    let bound = problem.bound(k);
    if speed > bound * (1.0 + BOUNDARY_SLACK) {
        return Err(SolveError::Infeasible {
            index: k,
            lambda: problem.lambda()[k],
            reason: format!("{which} speed {speed} m/s exceeds the bound {bound:.6} m/s there"),
        });
    }
    Ok(speed.min(bound))
}
