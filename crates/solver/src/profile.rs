//! What a strategy returns: the path-speed profile and its diagnostics, re-checked.

use crate::error::SolveError;
use crate::problem::{rate_coefficient, Problem};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::time::Duration;

/// Points per interval at which [`recheck`] evaluates the joint path, besides the ends.
pub const RECHECK_POINTS: usize = 16;

/// How a profile was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SolveStatus {
    /// A closed form; no solver ran.
    ClosedForm,
    /// Clarabel reported `Solved` (every sub-problem, for per-sample strategies).
    Solved,
    /// Clarabel reported `AlmostSolved` (reduced accuracy) for at least one sub-problem.
    AlmostSolved,
}

/// The worst joint-velocity ratio |q̇_i| / v̄_i of a profile.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LimitCheck {
    /// Worst ratio at the samples.
    pub at_samples: f64,
    /// Worst ratio anywhere: at the samples and at [`RECHECK_POINTS`] points inside every
    /// interval, λ̇ following the constant-λ̈ interpolation and q′ the joint path's own.
    pub between_samples: f64,
    /// λ where `between_samples` is attained, metres.
    pub lambda: f64,
    /// Joint (0-based) that attains it.
    pub joint: usize,
}

/// A path-speed profile on the problem's grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Profile {
    /// Strategy name.
    pub strategy: String,
    /// λ_k, metres.
    pub lambda: Vec<f64>,
    /// λ̇_k, m/s.
    pub lambda_dot: Vec<f64>,
    /// λ̈ of the interval starting at each sample (constant per interval:
    /// (λ̇²_{k+1} − λ̇²_k)/(2Δλ_k)); the last sample repeats the last interval's value. m/s².
    pub lambda_ddot: Vec<f64>,
    /// Time at each sample, seconds, from Δt_k = 2Δλ_k/(λ̇_k + λ̇_{k+1}).
    pub time: Vec<f64>,
    /// Total time, seconds.
    pub duration: f64,
    /// How it was obtained.
    pub status: SolveStatus,
    /// Interior-point iterations (summed over sub-problems), where a solver ran.
    pub iterations: Option<u64>,
    /// Wall time of the strategy, seconds.
    pub runtime_s: f64,
    /// The re-check of the limits.
    pub check: LimitCheck,
}

/// What a strategy itself produces; [`finish`] turns it into a [`Profile`].
#[derive(Debug, Clone, PartialEq)]
pub struct RawProfile {
    /// λ̇_k.
    pub lambda_dot: Vec<f64>,
    /// Status.
    pub status: SolveStatus,
    /// Solver iterations.
    pub iterations: Option<u64>,
}

/// Derives times and λ̈ from λ̇, and re-checks the limits.
///
/// # Errors
/// [`SolveError::Stalls`] where λ̇ is zero at both ends of an interval; kinematics errors from
/// the re-check.
pub fn finish(
    problem: &Problem<'_>,
    strategy: &str,
    raw: RawProfile,
    runtime: Duration,
) -> Result<Profile, SolveError> {
    let lambda = problem.lambda().to_vec();
    let v = raw.lambda_dot;
    let n = lambda.len();
    let mut time = Vec::with_capacity(n);
    time.push(0.0);
    let mut lambda_ddot = Vec::with_capacity(n);
    for k in 0..n - 1 {
        let h = lambda[k + 1] - lambda[k];
        let sum = v[k] + v[k + 1];
        if sum.is_nan() || sum <= 0.0 {
            return Err(SolveError::Stalls {
                index: k,
                lambda: lambda[k],
            });
        }
        time.push(time[k] + 2.0 * h / sum);
        lambda_ddot.push((v[k + 1] * v[k + 1] - v[k] * v[k]) / (2.0 * h));
    }
    lambda_ddot.push(lambda_ddot[n - 2]);
    let check = recheck(problem, &v)?;
    Ok(Profile {
        strategy: strategy.to_string(),
        duration: time[n - 1],
        lambda,
        lambda_dot: v,
        lambda_ddot,
        time,
        status: raw.status,
        iterations: raw.iterations,
        runtime_s: runtime.as_secs_f64(),
        check,
    })
}

/// Re-evaluates |q̇_i|/v̄_i at the samples and densely inside every interval, from the joint
/// path itself (not from the coefficients any strategy was given).
///
/// # Errors
/// Kinematics errors where the joint path cannot be evaluated.
pub fn recheck(problem: &Problem<'_>, lambda_dot: &[f64]) -> Result<LimitCheck, SolveError> {
    let path = problem.path();
    let vmax = &problem.limits().vmax;
    let states = path.states();
    let lambda = problem.lambda();
    let at_samples = states
        .iter()
        .zip(lambda_dot)
        .map(|(s, v)| rate_coefficient(&s.dq, vmax).0.sqrt() * v)
        .fold(0.0, f64::max);
    let worst = (0..lambda.len() - 1)
        .into_par_iter()
        .map(|k| -> Result<(f64, f64, usize), SolveError> {
            let h = lambda[k + 1] - lambda[k];
            let (b0, b1) = (lambda_dot[k].powi(2), lambda_dot[k + 1].powi(2));
            let mut best = (0.0, lambda[k], 0);
            for j in 0..=RECHECK_POINTS + 1 {
                let s = j as f64 / (RECHECK_POINTS + 1) as f64;
                let st = path.state_in_interval(k, s)?;
                let speed = (b0 + s * (b1 - b0)).max(0.0).sqrt();
                let (c, joint) = rate_coefficient(&st.dq, vmax);
                let ratio = c.sqrt() * speed;
                if ratio > best.0 {
                    best = (ratio, lambda[k] + s * h, joint);
                }
            }
            Ok(best)
        })
        .try_reduce(|| (0.0, 0.0, 0), |a, b| Ok(if b.0 > a.0 { b } else { a }))?;
    Ok(LimitCheck {
        at_samples,
        between_samples: worst.0.max(at_samples),
        lambda: worst.1,
        joint: worst.2,
    })
}
