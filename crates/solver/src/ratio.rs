//! The closed-form ratio bound λ̇*(λ) = min_i v̄_i/|q′_i(λ)|.

use crate::boundary::boundary_speed;
use crate::error::SolveError;
use crate::problem::Problem;
use crate::profile::{RawProfile, SolveStatus};
use crate::strategy::Strategy;

/// The report's bound, at each sample: the velocity-only optimum at the samples. It holds only
/// at the samples: between them q′ changes and the executed profile can exceed the limits.
#[derive(Debug, Clone, Copy, Default)]
pub struct Ratio;

impl Strategy for Ratio {
    fn name(&self) -> &'static str {
        "ratio"
    }

    fn executable(&self) -> bool {
        false
    }

    fn speeds(&self, problem: &Problem<'_>) -> Result<RawProfile, SolveError> {
        let n = problem.len();
        let mut v: Vec<f64> = (0..n).map(|k| problem.bound(k)).collect();
        if let Some(k) = v.iter().position(|b| !b.is_finite()) {
            return Err(SolveError::Infeasible {
                index: k,
                lambda: problem.lambda()[k],
                reason: "q′ = 0: the path speed is unbounded by velocity limits".into(),
            });
        }
        for (which, k, speed) in [
            ("start", 0, problem.limits().start_speed),
            ("end", n - 1, problem.limits().end_speed),
        ] {
            if let Some(speed) = speed {
                v[k] = boundary_speed(problem, which, k, speed)?;
            }
        }
        Ok(RawProfile {
            lambda_dot: v,
            status: SolveStatus::ClosedForm,
            iterations: None,
            notes: Vec::new(),
        })
    }
}
