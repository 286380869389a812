//! The strategy trait and the list of strategies.

use crate::barrier::BarrierMinTime;
use crate::error::SolveError;
use crate::lp_per_sample::LpPerSample;
use crate::lp_whole::LpWhole;
use crate::problem::Problem;
use crate::profile::{finish, Profile, RawProfile};
use crate::qp_smooth::QpSmooth;
use crate::ratio::Ratio;
use crate::reachability::Reachability;
use crate::socp::SocpMinTime;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// One way of computing a path-speed profile. Every strategy runs on the same [`Problem`] and
/// its result is timed and re-checked the same way by [`Strategy::solve`].
pub trait Strategy: Send + Sync {
    /// Name, as the CLI and files spell it.
    fn name(&self) -> &'static str;

    /// Whether the profile is meant to respect the limits over every whole interval (an
    /// executable profile), rather than only at the samples.
    fn executable(&self) -> bool;

    /// λ̇ at the samples.
    ///
    /// # Errors
    /// [`SolveError::Infeasible`] and solver failures.
    fn speeds(&self, problem: &Problem<'_>) -> Result<RawProfile, SolveError>;

    /// Notes on the λ̇ that [`Self::speeds`] returned, worked out after the timed solve (none
    /// by default; [`crate::Reachability`] says where its greedy pass may have lost time).
    fn review(&self, _problem: &Problem<'_>, _lambda_dot: &[f64]) -> Vec<String> {
        Vec::new()
    }

    /// The profile, with times, λ̈, wall time and the re-check.
    ///
    /// # Errors
    /// As [`Self::speeds`], and [`SolveError::Stalls`].
    fn solve(&self, problem: &Problem<'_>) -> Result<Profile, SolveError> {
        let start = Instant::now();
        let mut raw = self.speeds(problem)?;
        let runtime = start.elapsed();
        let notes = self.review(problem, &raw.lambda_dot);
        raw.notes.extend(notes);
        finish(problem, self.name(), raw, runtime)
    }
}

/// The note of a strategy whose profile is the minimum time only where every row it meets
/// couples b_k and b_{k+1} with opposite signs (`reachability`'s greedy pass, `lp-whole`'s
/// largest Σ b_k), where the profile `lambda_dot` meets one that couples them with the same
/// sign within `slack` ([`Problem::same_sign_rows_met`]); `what` names what may lose time.
pub(crate) fn same_sign_note(
    name: &str,
    what: &str,
    problem: &Problem<'_>,
    lambda_dot: &[f64],
    slack: f64,
) -> Vec<String> {
    let b: Vec<f64> = lambda_dot.iter().map(|v| v * v).collect();
    problem
        .same_sign_rows_met(&b, slack)
        .map(|(count, k)| {
            format!(
                "{name}: at {count} interval(s), the first at lambda = {:.6} m, the profile \
                 meets a row that couples b_k and b_(k+1) with the same sign, where {what} is \
                 not guaranteed time-optimal (socp-min-time and barrier-min-time solve the \
                 same rows to the optimum)",
                problem.lambda()[k]
            )
        })
        .into_iter()
        .collect()
}

/// The strategies pacer ships.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StrategyKind {
    /// [`Ratio`]: the closed-form pointwise bound.
    Ratio,
    /// [`LpPerSample`]: one Clarabel LP per sample.
    LpPerSample,
    /// [`LpWhole`]: one Clarabel LP over the whole grid.
    LpWhole,
    /// [`Reachability`]: native controllable sets and a greedy forward pass.
    Reachability,
    /// [`SocpMinTime`]: minimum time as one Clarabel second-order cone program.
    SocpMinTime,
    /// [`QpSmooth`]: minimum time plus a weight on the changes of λ̈ (Clarabel).
    QpSmooth,
    /// [`BarrierMinTime`]: minimum time natively, by a log-barrier interior-point method.
    BarrierMinTime,
}

impl StrategyKind {
    /// Every strategy, in table order.
    pub const ALL: [StrategyKind; 7] = [
        StrategyKind::Ratio,
        StrategyKind::LpPerSample,
        StrategyKind::LpWhole,
        StrategyKind::Reachability,
        StrategyKind::SocpMinTime,
        StrategyKind::QpSmooth,
        StrategyKind::BarrierMinTime,
    ];

    /// The strategy with default settings.
    pub fn build(self) -> Box<dyn Strategy> {
        match self {
            StrategyKind::Ratio => Box::new(Ratio),
            StrategyKind::LpPerSample => Box::new(LpPerSample::default()),
            StrategyKind::LpWhole => Box::new(LpWhole::default()),
            StrategyKind::Reachability => Box::new(Reachability),
            StrategyKind::SocpMinTime => Box::new(SocpMinTime::default()),
            StrategyKind::QpSmooth => Box::new(QpSmooth::default()),
            StrategyKind::BarrierMinTime => Box::new(BarrierMinTime::default()),
        }
    }

    /// Name, as the CLI and files spell it.
    pub fn name(self) -> &'static str {
        match self {
            StrategyKind::Ratio => "ratio",
            StrategyKind::LpPerSample => "lp-per-sample",
            StrategyKind::LpWhole => "lp-whole",
            StrategyKind::Reachability => "reachability",
            StrategyKind::SocpMinTime => "socp-min-time",
            StrategyKind::QpSmooth => "qp-smooth",
            StrategyKind::BarrierMinTime => "barrier-min-time",
        }
    }
}

impl std::str::FromStr for StrategyKind {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        StrategyKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = StrategyKind::ALL.iter().map(|k| k.name()).collect();
                format!(
                    "unknown strategy '{s}' (expected one of {})",
                    names.join(", ")
                )
            })
    }
}
