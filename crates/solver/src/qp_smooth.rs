//! Minimum time traded for a smoother λ̈: the SOCP's objective plus a weight on the changes of
//! λ̈ between intervals.

use crate::clarabel_io::{ClarabelSettings, ExactPasses};
use crate::error::SolveError;
use crate::problem::Problem;
use crate::profile::{self, RawProfile};
use crate::socp;
use crate::strategy::Strategy;

const NAME: &str = "qp-smooth";

/// The time budget [`QpSmooth::default`] uses: at most 0.05 % of the minimum time given up.
pub const DEFAULT_TIME_BUDGET: f64 = 5e-4;

/// How [`QpSmooth`] weighs the roughness S = Σ_k (a_{k+1} − a_k)² against the time T.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SmoothWeight {
    /// The weight W itself, s/(m/s²)²: the objective is T + W·S.
    Fixed(f64),
    /// The share c of the minimum time T* that may be given up: W = c·T*/S*, where S* is the
    /// minimum-time profile's roughness. The smooth profile then takes at most (1 + c)·T*,
    /// up to the solvers' tolerances: it minimises T + W·S, so T + W·S ≤ T* + W·S* = T* + c·T*,
    /// and S ≥ 0. Unlike a fixed W, whose units tie it to the problem's speeds and
    /// accelerations, a budget means the same on every path, arm and limit. The time given
    /// up is usually well below the budget: on the S path (ā ∈ {1, 5} rad/s², both branches,
    /// N = 1000 and 10 000), the default budget's 0.05 % gave up 0.004–0.007 %, for a Σ(Δλ̈)²
    /// 1.2 to 3.6 times smaller.
    TimeBudget(f64),
}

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
/// profile's notes, the time given up and the roughness Σ(Δλ̈)² gained. By default the
/// weight is set from a time budget ([`SmoothWeight::TimeBudget`], [`DEFAULT_TIME_BUDGET`]).
#[derive(Debug, Clone, PartialEq)]
pub struct QpSmooth {
    /// Solver settings, for both of its solves (tolerances [`SMOOTH_TOLERANCE`] by default).
    pub settings: ClarabelSettings,
    weight: SmoothWeight,
}

impl Default for QpSmooth {
    fn default() -> Self {
        Self {
            settings: ClarabelSettings {
                tol_gap: SMOOTH_TOLERANCE,
                tol_feas: SMOOTH_TOLERANCE,
                ..ClarabelSettings::default()
            },
            weight: SmoothWeight::TimeBudget(DEFAULT_TIME_BUDGET),
        }
    }
}

impl QpSmooth {
    /// The strategy with weight W on Σ(Δλ̈)², in s/(m/s²)².
    ///
    /// # Errors
    /// [`SolveError::BadSmoothWeight`] for a weight that is negative or not finite.
    pub fn new(weight: f64) -> Result<Self, SolveError> {
        Self::weighed(SmoothWeight::Fixed(weight))
    }

    /// The strategy that gives up at most the share `budget` of the minimum time
    /// ([`SmoothWeight::TimeBudget`]; 0.01 is 1 %).
    ///
    /// # Errors
    /// [`SolveError::BadSmoothBudget`] for a budget that is negative or not finite.
    pub fn within(budget: f64) -> Result<Self, SolveError> {
        Self::weighed(SmoothWeight::TimeBudget(budget))
    }

    /// The strategy with `weight`, once its value is checked to be finite and non-negative.
    fn weighed(weight: SmoothWeight) -> Result<Self, SolveError> {
        let (value, bad) = match weight {
            SmoothWeight::Fixed(value) => (value, SolveError::BadSmoothWeight { value }),
            SmoothWeight::TimeBudget(value) => (value, SolveError::BadSmoothBudget { value }),
        };
        if !(value >= 0.0 && value.is_finite()) {
            return Err(bad);
        }
        Ok(Self {
            weight,
            ..Self::default()
        })
    }

    /// How the roughness is weighed.
    pub fn weight(&self) -> SmoothWeight {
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
        let lambda = problem.lambda();
        let (t_min, r_min) = time_and_roughness(lambda, &fastest.lambda_dot);
        let (weight, label) = match self.weight {
            SmoothWeight::Fixed(w) => (w, format!("W = {w} s/(m/s²)²")),
            SmoothWeight::TimeBudget(c) => {
                let w = c * t_min / r_min;
                (
                    w,
                    format!(
                        "W = {w:.3e} s/(m/s²)², from a time budget of {} %",
                        100.0 * c
                    ),
                )
            }
        };
        // A budget with nothing to smooth: λ̈ the same on every interval, up to what the
        // solvers' tolerance of about 1e-8 on b leaves in the λ̈ read from it (an error
        // of up to 1e-8 · max b / min Δλ per interval). W would be infinite or only weigh
        // that noise, so the smoothing QP is the minimum-time problem, posed as it (and
        // saved, if asked).
        let noise = SOLVER_NOISE * max_b(&fastest.lambda_dot) / min_step(lambda);
        let nothing = !weight.is_finite() || r_min <= (lambda.len() as f64) * noise * noise;
        let weight = if nothing { 0.0 } else { weight };
        let mut smooth = socp::solve(problem, &exact, &self.settings, NAME, weight)?;
        if nothing {
            smooth.notes.push(format!(
                "qp-smooth: the minimum-time profile's λ̈ is the same on every interval, so \
                 there is nothing to smooth; its time is {t_min:.6} s"
            ));
        } else {
            let (t, r) = time_and_roughness(lambda, &smooth.lambda_dot);
            smooth.notes.push(format!(
                "qp-smooth ({label}) gives up {:.6} s ({:+.3} %) against the minimum time \
                 {t_min:.6} s, for Σ(Δλ̈)² {r:.4e} instead of {r_min:.4e} (m/s²)²",
                t - t_min,
                100.0 * (t - t_min) / t_min,
            ));
        }
        if let (Some(a), Some(b)) = (smooth.iterations, fastest.iterations) {
            smooth.iterations = Some(a + b);
        }
        Ok(smooth)
    }
}

/// The relative error on b that the solvers' tolerances leave: below it, a change of λ̈
/// between intervals is not told apart from rounding, and a time budget finds nothing to
/// smooth.
const SOLVER_NOISE: f64 = 1e-8;

/// The largest λ̇², m²/s².
fn max_b(lambda_dot: &[f64]) -> f64 {
    lambda_dot.iter().fold(0.0, |m: f64, v| m.max(v * v))
}

/// The shortest interval, m.
fn min_step(lambda: &[f64]) -> f64 {
    lambda
        .windows(2)
        .fold(f64::INFINITY, |m: f64, w| m.min(w[1] - w[0]))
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
