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
    /// An exact finite algorithm (no iterative solver, no tolerance).
    Exact,
    /// Clarabel reported `Solved` (every sub-problem, for per-sample strategies).
    Solved,
    /// Clarabel reported `AlmostSolved` (reduced accuracy) for at least one sub-problem.
    AlmostSolved,
}

impl SolveStatus {
    /// The name files and tables use.
    pub fn name(self) -> &'static str {
        match self {
            SolveStatus::ClosedForm => "closed-form",
            SolveStatus::Exact => "exact",
            SolveStatus::Solved => "solved",
            SolveStatus::AlmostSolved => "almost-solved",
        }
    }
}

/// The worst ratio of one kind of limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Worst {
    /// Worst |value| / limit.
    pub ratio: f64,
    /// λ where it is attained, metres.
    pub lambda: f64,
    /// Joint (0-based) that attains it.
    pub joint: usize,
}

/// The worst limit ratios of a profile: joint velocity |q̇_i| / v̄_i and, where acceleration
/// limits are given, joint acceleration |q̈_i| / ā_i.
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
    /// Worst |q̈_i| / ā_i at and between the samples (same points as the velocity check),
    /// when acceleration limits are given.
    pub acceleration: Option<Worst>,
}

impl LimitCheck {
    /// The worst ratio of any limit.
    pub fn worst(&self) -> f64 {
        self.between_samples
            .max(self.acceleration.map_or(0.0, |a| a.ratio))
    }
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
    /// What the strategy had to say about its result.
    pub notes: Vec<String>,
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
    /// What the strategy has to say about its result (for the file's header).
    pub notes: Vec<String>,
}

/// Derives times and λ̈ from λ̇, and re-checks the limits.
///
/// # Errors
/// [`SolveError::SpeedCount`] and [`SolveError::BadSpeed`] for speeds that are not one finite,
/// non-negative λ̇ per sample (a strategy written outside pacer can return them);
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
    if v.len() != n {
        return Err(SolveError::SpeedCount {
            strategy: strategy.to_string(),
            expected: n,
            got: v.len(),
        });
    }
    if let Some(index) = v.iter().position(|s| !(s.is_finite() && *s >= 0.0)) {
        return Err(SolveError::BadSpeed {
            strategy: strategy.to_string(),
            index,
            value: v[index],
        });
    }
    let mut time = Vec::with_capacity(n);
    time.push(0.0);
    let mut lambda_ddot = Vec::with_capacity(n);
    for k in 0..n - 1 {
        let h = lambda[k + 1] - lambda[k];
        let sum = v[k] + v[k + 1];
        if sum <= 0.0 {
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
        notes: raw.notes,
    })
}

/// The duration Σ 2Δλ_k/(λ̇_k + λ̇_{k+1}) of a profile with constant λ̈ on each interval
/// (infinite where it rests at both ends of an interval).
pub(crate) fn duration(lambda: &[f64], lambda_dot: &[f64]) -> f64 {
    lambda
        .windows(2)
        .zip(lambda_dot.windows(2))
        .map(|(l, v)| 2.0 * (l[1] - l[0]) / (v[0] + v[1]))
        .sum()
}

/// Re-evaluates |q̇_i|/v̄_i (and |q̈_i|/ā_i) at the samples and densely inside every
/// interval, from the joint path itself (not from the rows any strategy was given), with
/// λ̇ following the constant-λ̈ interpolation.
///
/// # Errors
/// Kinematics errors where the joint path cannot be evaluated.
pub fn recheck(problem: &Problem<'_>, lambda_dot: &[f64]) -> Result<LimitCheck, SolveError> {
    let path = problem.path();
    let limits = problem.limits();
    let inv_v: Vec<f64> = limits.vmax.iter().map(|v| 1.0 / v).collect();
    let amax = limits.amax.as_deref();
    let states = path.states();
    let lambda = problem.lambda();
    let at_samples = states
        .iter()
        .zip(lambda_dot)
        .map(|(s, v)| rate_coefficient(&s.dq, &inv_v).0.sqrt() * v)
        .fold(0.0, f64::max);
    let none = Worst {
        ratio: 0.0,
        lambda: 0.0,
        joint: 0,
    };
    let better = |a: Worst, b: Worst| if b.ratio > a.ratio { b } else { a };
    let (velocity, acceleration) = (0..lambda.len() - 1)
        .into_par_iter()
        .map(|k| -> Result<(Worst, Worst), SolveError> {
            let h = lambda[k + 1] - lambda[k];
            let (b0, b1) = (lambda_dot[k].powi(2), lambda_dot[k + 1].powi(2));
            let accel = (b1 - b0) / (2.0 * h);
            let (mut v_worst, mut a_worst) = (none, none);
            for j in 0..=RECHECK_POINTS + 1 {
                let s = j as f64 / (RECHECK_POINTS + 1) as f64;
                // Evaluate on the curve piece inside the interval at its two ends.
                let st = path.state_in_interval_toward(k, s, s.clamp(1e-9, 1.0 - 1e-9))?;
                let b = (b0 + s * (b1 - b0)).max(0.0);
                let at = lambda[k] + s * h;
                let (c, joint) = rate_coefficient(&st.dq, &inv_v);
                v_worst = better(
                    v_worst,
                    Worst {
                        ratio: c.sqrt() * b.sqrt(),
                        lambda: at,
                        joint,
                    },
                );
                if let Some(amax) = amax {
                    for i in 0..st.dq.len() {
                        let ratio = (st.dq[i] * accel + st.d2q[i] * b).abs() / amax[i];
                        a_worst = better(
                            a_worst,
                            Worst {
                                ratio,
                                lambda: at,
                                joint: i,
                            },
                        );
                    }
                }
            }
            Ok((v_worst, a_worst))
        })
        .try_reduce(
            || (none, none),
            |x, y| Ok((better(x.0, y.0), better(x.1, y.1))),
        )?;
    Ok(LimitCheck {
        at_samples,
        between_samples: velocity.ratio.max(at_samples),
        lambda: velocity.lambda,
        joint: velocity.joint,
        acceleration: amax.map(|_| acceleration),
    })
}
