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

/// The boundary speeds that are given, as (sample index, speed), each checked against the
/// pointwise bound there.
///
/// # Errors
/// [`SolveError::Infeasible`] at the sample whose speed exceeds its bound.
pub(crate) fn fixed_speeds(problem: &Problem<'_>) -> Result<Vec<(usize, f64)>, SolveError> {
    let n = problem.len();
    let limits = problem.limits();
    [
        ("start", 0, limits.start_speed),
        ("end", n - 1, limits.end_speed),
    ]
    .into_iter()
    .filter_map(|(which, k, speed)| speed.map(|s| (which, k, s)))
    .map(|(which, k, s)| Ok((k, boundary_speed(problem, which, k, s)?)))
    .collect()
}

/// The first interval whose ends are both given and at rest, as the outcome every executable
/// strategy reports for it: the profile can never leave the first of them (no Δt_k meets
/// Δt_k · 0 ≥ 2Δλ_k).
///
/// # Errors
/// [`SolveError::Stalls`] at that interval.
pub(crate) fn check_not_held_at_rest(
    problem: &Problem<'_>,
    fixed: &[(usize, f64)],
) -> Result<(), SolveError> {
    let at_rest = |k: usize| fixed.iter().any(|&(j, s)| j == k && s == 0.0);
    match (0..problem.len() - 1).find(|&k| at_rest(k) && at_rest(k + 1)) {
        Some(k) => Err(SolveError::Stalls {
            index: k,
            lambda: problem.lambda()[k],
        }),
        None => Ok(()),
    }
}
