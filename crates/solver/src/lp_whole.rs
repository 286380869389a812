//! One LP over the whole grid: the largest profile that respects the limits over every
//! whole interval.

use crate::boundary::fixed_speeds;
use crate::clarabel_io::{self, ClarabelSettings, ExactPasses, Outcome, Triplets};
use crate::error::SolveError;
use crate::polygon::Polygon;
use crate::problem::Problem;
use crate::profile::RawProfile;
use crate::strategy::{same_sign_note, Strategy};
use clarabel::algebra::CscMatrix;
use clarabel::solver::SupportedConeT;

const NAME: &str = "lp-whole";

/// How near (relative) the solver's profile must come to a row to meet it: Clarabel's
/// optimum is within its tolerances of the rows it meets, and is then held to them.
const MEETS: f64 = 1e-6;

/// Maximise Σ_k b_k (b = λ̇²) subject to every cap and row of the [`Problem`] (velocity and
/// acceleration limits over whole intervals), b ≥ 0, and the boundary speeds.
///
/// Where every row that the optimum meets couples b_k and b_{k+1} with opposite signs, the
/// optimum is the pointwise-largest feasible profile, hence the minimum time. Where it meets
/// one that couples them with the same sign ([`Problem::same_sign_rows_met`]), the largest
/// sum may trade a low speed at one sample for higher ones at others, and take much longer
/// than the minimum: [`Strategy::solve`] notes where. On a tight sine (amplitude 0.21 m,
/// wavelength 0.32 m) at N = 200 it took 338 times the minimum time.
#[derive(Debug, Clone, Default)]
pub struct LpWhole {
    /// Solver settings.
    pub settings: ClarabelSettings,
}

impl Strategy for LpWhole {
    fn name(&self) -> &'static str {
        NAME
    }

    fn executable(&self) -> bool {
        true
    }

    fn review(&self, problem: &Problem<'_>, lambda_dot: &[f64]) -> Vec<String> {
        same_sign_note(NAME, "the largest sum of b_k", problem, lambda_dot, MEETS)
    }

    fn speeds(&self, problem: &Problem<'_>) -> Result<RawProfile, SolveError> {
        let n = problem.len();
        let fixed = fixed_speeds(problem)?;
        let exact = ExactPasses::of(problem);
        // In b = s·b̃ (see Scales).
        let s = exact.scales.b;
        let rows = problem.row_count();
        let mut a = Triplets::with_capacity(4 * rows + 2 * n + 2);
        let mut b = Vec::with_capacity(2 * rows + 2 * n + 2);
        for &(k, speed) in &fixed {
            a.push(b.len(), k, 1.0);
            b.push(speed * speed / s);
        }
        let zero_rows = b.len();
        let (mut polygon, mut halves) = (Polygon::default(), Vec::new());
        for k in 0..n - 1 {
            problem.essential_halves(k, &mut polygon, &mut halves);
            for &(start, end) in &halves {
                if start != 0.0 || end != 0.0 {
                    let r = b.len();
                    a.push(r, k, start * s);
                    a.push(r, k + 1, end * s);
                    b.push(1.0);
                }
            }
        }
        for k in 0..n {
            a.push(b.len(), k, -1.0);
            b.push(0.0);
            let cap = problem.solver_cap(k);
            if cap.is_finite() {
                a.push(b.len(), k, 1.0);
                b.push(cap / s);
            }
        }
        let m = b.len();
        let a: CscMatrix<f64> = a.into_csc(m, n);
        let p = CscMatrix::<f64>::zeros((n, n));
        let q = vec![-1.0 / n as f64; n];
        let cones = [
            SupportedConeT::ZeroConeT(zero_rows),
            SupportedConeT::NonnegativeConeT(m - zero_rows),
        ];
        let run = clarabel_io::run(NAME, &self.settings, (&p, &q, &a, &b), &cones)?;
        match run.outcome {
            Outcome::Usable(status) => {
                let solved: Vec<f64> = run.x.iter().map(|b| (b * s).max(0.0).sqrt()).collect();
                // The fixed boundary speeds, held to solver tolerance here, come back exactly.
                let (lambda_dot, notes) = exact.held_to_the_rows(problem, &solved);
                Ok(RawProfile {
                    lambda_dot,
                    status,
                    iterations: Some(u64::from(run.iterations)),
                    notes,
                })
            }
            Outcome::Infeasible => Err(exact.infeasible(NAME, run.iterations)),
        }
    }
}
