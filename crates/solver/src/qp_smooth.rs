//! Minimum time traded for a smoother λ̈: the SOCP's objective plus a weight on the changes of
//! λ̈ between intervals.

use crate::clarabel_io::{ClarabelSettings, ExactPasses};
use crate::error::SolveError;
use crate::problem::Problem;
use crate::profile::{self, RawProfile};
use crate::socp;
use crate::strategy::Strategy;

const NAME: &str = "qp-smooth";

/// The weight [`QpSmooth::default`] uses, s/(m/s²)².
pub const DEFAULT_SMOOTH_WEIGHT: f64 = 0.01;

/// The gap and feasibility tolerances of [`QpSmooth::default`]: Clarabel's own defaults, one
/// decade looser than the minimum-time strategies' 1e-9. The smoothing QP's primal residual
/// levels off between 1e-9 and 2e-9 on fine grids (the quadratic term on λ̈ against the
/// regularised KKT systems), so at 1e-9 Clarabel ended `AlmostSolved` on the S path at
/// N = 1000 and 10 000 with the gap already below 1e-11. Its duration is the same to 3e-8
/// relative, and the profile is held to the rows exactly afterwards in either case.
pub const SMOOTH_TOLERANCE: f64 = 1e-8;

/// Minimise Σ_k Δt_k + W Σ_k (a_{k+1} − a_k)² (a_k = λ̈ on interval k) over the constraints
/// of [`crate::SocpMinTime`]: Clarabel with a quadratic objective over the same cones. A
/// bang-bang minimum-time profile switches λ̈ abruptly; the weight W buys a gentler one for
/// some time. The strategy also solves the pure minimum-time problem and reports, in the
/// profile's notes, the time given up and the roughness Σ(Δλ̈)² gained.
#[derive(Debug, Clone, PartialEq)]
pub struct QpSmooth {
    /// Solver settings, for both of its solves (tolerances [`SMOOTH_TOLERANCE`] by default).
    pub settings: ClarabelSettings,
    weight: f64,
}

impl Default for QpSmooth {
    fn default() -> Self {
        Self {
            settings: ClarabelSettings {
                tol_gap: SMOOTH_TOLERANCE,
                tol_feas: SMOOTH_TOLERANCE,
                ..ClarabelSettings::default()
            },
            weight: DEFAULT_SMOOTH_WEIGHT,
        }
    }
}

impl QpSmooth {
    /// The strategy with weight W on Σ(Δλ̈)², in s/(m/s²)².
    ///
    /// # Errors
    /// [`SolveError::BadSmoothWeight`] for a weight that is negative or not finite.
    pub fn new(weight: f64) -> Result<Self, SolveError> {
        if !(weight >= 0.0 && weight.is_finite()) {
            return Err(SolveError::BadSmoothWeight { value: weight });
        }
        Ok(Self {
            weight,
            ..Self::default()
        })
    }

    /// The weight W.
    pub fn weight(&self) -> f64 {
        self.weight
    }
}

impl Strategy for QpSmooth {
    fn name(&self) -> &'static str {
        NAME
    }

    fn executable(&self) -> bool {
        true
    }

    fn speeds(&self, problem: &Problem<'_>) -> Result<RawProfile, SolveError> {
        let exact = ExactPasses::of(problem);
        // The minimum-time reference is not the problem a saved file should hold.
        let reference = ClarabelSettings {
            save_problem: None,
            ..self.settings.clone()
        };
        let fastest = socp::solve(problem, &exact, &reference, NAME, 0.0)?;
        let mut smooth = socp::solve(problem, &exact, &self.settings, NAME, self.weight)?;
        let lambda = problem.lambda();
        let (t_min, r_min) = time_and_roughness(lambda, &fastest.lambda_dot);
        let (t, r) = time_and_roughness(lambda, &smooth.lambda_dot);
        smooth.notes.push(format!(
            "qp-smooth (W = {} s/(m/s²)²) gives up {:.6} s ({:+.3} %) against the minimum time \
             {t_min:.6} s, for Σ(Δλ̈)² {r:.4e} instead of {r_min:.4e} (m/s²)²",
            self.weight,
            t - t_min,
            100.0 * (t - t_min) / t_min,
        ));
        if let (Some(a), Some(b)) = (smooth.iterations, fastest.iterations) {
            smooth.iterations = Some(a + b);
        }
        Ok(smooth)
    }
}

/// The duration Σ 2Δλ/(λ̇_k + λ̇_{k+1}) and the roughness Σ (a_{k+1} − a_k)² of a profile, with
/// a_k = (λ̇²_{k+1} − λ̇²_k)/(2Δλ_k).
pub(crate) fn time_and_roughness(lambda: &[f64], lambda_dot: &[f64]) -> (f64, f64) {
    let n = lambda.len();
    let accel: Vec<f64> = (0..n - 1)
        .map(|k| {
            let (v0, v1) = (lambda_dot[k], lambda_dot[k + 1]);
            (v1 * v1 - v0 * v0) / (2.0 * (lambda[k + 1] - lambda[k]))
        })
        .collect();
    let time = profile::duration(lambda, lambda_dot);
    let rough = accel.windows(2).map(|w| (w[1] - w[0]).powi(2)).sum();
    (time, rough)
}
