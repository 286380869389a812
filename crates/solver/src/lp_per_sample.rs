//! The report's Jacobian method, posed right: one LP per sample in (λ̇, q̇).

use crate::boundary::boundary_speed;
use crate::clarabel_io::{self, ClarabelSettings, Outcome, Triplets};
use crate::error::SolveError;
use crate::problem::Problem;
use crate::profile::{RawProfile, SolveStatus};
use crate::strategy::Strategy;
use clarabel::algebra::CscMatrix;
use clarabel::solver::SupportedConeT;
use rayon::prelude::*;

const NAME: &str = "lp-per-sample";

/// At each sample: maximise λ̇ over (λ̇, q̇) subject to J q̇ = x′ λ̇ and −v̄ ≤ q̇ ≤ v̄, with
/// Clarabel, in parallel over the samples. For a non-redundant arm the equality fixes
/// q̇ = q′ λ̇, so the optimum is the ratio bound; the seed report's LP optimised the wrong
/// quantity and came out "over-constrained".
#[derive(Debug, Clone, Default)]
pub struct LpPerSample {
    /// Solver settings.
    pub settings: ClarabelSettings,
}

impl Strategy for LpPerSample {
    fn name(&self) -> &'static str {
        NAME
    }

    fn executable(&self) -> bool {
        false
    }

    fn speeds(&self, problem: &Problem<'_>) -> Result<RawProfile, SolveError> {
        let n = problem.len();
        if self.settings.save_problem.is_some() {
            return Err(SolveError::NoSolverProblem { strategy: NAME });
        }
        let limits = problem.limits();
        let fixed = |k: usize| -> Result<Option<f64>, SolveError> {
            let (which, speed) = match k {
                0 => ("start", limits.start_speed),
                _ if k == n - 1 => ("end", limits.end_speed),
                _ => return Ok(None),
            };
            speed
                .map(|s| boundary_speed(problem, which, k, s))
                .transpose()
        };
        let results: Result<Vec<(f64, SolveStatus, u32)>, SolveError> = (0..n)
            .into_par_iter()
            .map(|k| self.solve_sample(problem, k, fixed(k)?))
            .collect();
        let results = results?;
        let status = if results.iter().all(|r| r.1 == SolveStatus::Solved) {
            SolveStatus::Solved
        } else {
            SolveStatus::AlmostSolved
        };
        Ok(RawProfile {
            lambda_dot: results.iter().map(|r| r.0).collect(),
            status,
            iterations: Some(results.iter().map(|r| u64::from(r.2)).sum()),
            notes: Vec::new(),
        })
    }
}

impl LpPerSample {
    fn solve_sample(
        &self,
        problem: &Problem<'_>,
        k: usize,
        fixed_speed: Option<f64>,
    ) -> Result<(f64, SolveStatus, u32), SolveError> {
        let path = problem.path();
        let state = &path.states()[k];
        let n = path.joints();
        let j = path.arm().jacobian(&state.q)?;
        let vmax = &problem.limits().vmax;
        // In units of the largest limit where it is below 1 (λ̇ = s·λ̃, q̇ = s·q̃): Clarabel's
        // tolerances are absolute below unit size, and with v̄ = 1e-9 rad/s its λ̇ was 27 %
        // off the ratio bound. The equality is homogeneous, so only the bounds change.
        let s = vmax.iter().copied().fold(0.0, f64::max).min(1.0);
        // x = (λ̃, q̃₁, …, q̃ₙ); rows: J q̃ − x′ λ̃ = 0 [, λ̃ = fixed/s], q̃ ≤ v̄/s, −q̃ ≤ v̄/s,
        // −λ̃ ≤ 0.
        let zero_rows = 3 + usize::from(fixed_speed.is_some());
        let m = zero_rows + 2 * n + 1;
        let mut a = Triplets::with_capacity(6 * n + 5);
        let mut b = vec![0.0; m];
        for r in 0..3 {
            a.push(r, 0, -state.task_rate[r]);
            for i in 0..n {
                a.push(r, i + 1, j[(r, i)]);
            }
        }
        if let Some(speed) = fixed_speed {
            a.push(3, 0, 1.0);
            b[3] = speed / s;
        }
        for i in 0..n {
            a.push(zero_rows + i, i + 1, 1.0);
            b[zero_rows + i] = vmax[i] / s;
            a.push(zero_rows + n + i, i + 1, -1.0);
            b[zero_rows + n + i] = vmax[i] / s;
        }
        a.push(zero_rows + 2 * n, 0, -1.0);
        let a: CscMatrix<f64> = a.into_csc(m, n + 1);
        let p = CscMatrix::<f64>::zeros((n + 1, n + 1));
        let mut c = vec![0.0; n + 1];
        c[0] = -1.0;
        let cones = [
            SupportedConeT::ZeroConeT(zero_rows),
            SupportedConeT::NonnegativeConeT(2 * n + 1),
        ];
        let run = clarabel_io::run(NAME, &self.settings, (&p, &c, &a, &b), &cones)?;
        match run.outcome {
            // A fixed boundary speed holds to solver tolerance; report it exactly.
            Outcome::Usable(status) => Ok((
                fixed_speed.unwrap_or(run.x[0].max(0.0) * s),
                status,
                run.iterations,
            )),
            Outcome::Infeasible => Err(SolveError::Infeasible {
                index: k,
                lambda: state.lambda,
                reason: "no joint velocity within the limits realises the path speed".into(),
            }),
        }
    }
}
