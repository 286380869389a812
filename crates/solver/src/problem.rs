//! The velocity-limited profile problem on a grid: everything a strategy needs, computed once.

use crate::error::SolveError;
use crate::limits::Limits;
use pacer_geometry::Representation;
use pacer_kinematics::JointPath;
use rayon::prelude::*;

/// Settings of problem construction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProblemSettings {
    /// Uniformly spaced points per interval, besides its ends (and the curve's knots, always
    /// included), that cut it into the pieces over which whole-interval constraints are
    /// imposed on the smooth representation. Default 3.
    pub interior_checks: usize,
}

impl Default for ProblemSettings {
    fn default() -> Self {
        Self { interior_checks: 3 }
    }
}

/// One point of an interval where the whole-interval velocity constraint is imposed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckPoint {
    /// Fraction s ∈ [0, 1] of the interval.
    pub fraction: f64,
    /// Upper estimate of c(λ) = max_i (q′_i(λ)/v̄_i)² over the pieces of the interval next to
    /// this point.
    pub coefficient: f64,
}

/// The grid, the limits and the joint-rate coefficients of the velocity constraints.
///
/// With b = λ̇², the limit |q′_i(λ)| λ̇ ≤ v̄_i reads c(λ) b ≤ 1 with c(λ) = max_i (q′_i(λ)/v̄_i)².
/// At sample k the pointwise bound is λ̇ ≤ 1/√c_k. Inside interval k (constant λ̈, so b is
/// linear in λ) the constraint must hold at every λ. Each interval is cut at uniform fractions
/// and at the curve's knots (where q′ has kinks); on each piece the maximum of |q′_i| is
/// estimated from the quadratic through its ends and midpoint, and the piece's largest c is
/// imposed at both its ends, where a linear b is largest. For the discrete representation q′ is
/// the interval's forward difference and constant over it: the two ends are exact.
#[derive(Debug, Clone)]
pub struct Problem<'a> {
    path: &'a JointPath,
    limits: Limits,
    lambda: Vec<f64>,
    sample_coeff: Vec<f64>,
    active: Vec<usize>,
    checks: Vec<Vec<CheckPoint>>,
}

impl<'a> Problem<'a> {
    /// Poses the problem for `path` under `limits`.
    ///
    /// # Errors
    /// [`SolveError::LimitCount`]; kinematics errors where the path leaves the arm's workspace
    /// between samples.
    pub fn new(
        path: &'a JointPath,
        limits: &Limits,
        settings: &ProblemSettings,
    ) -> Result<Self, SolveError> {
        limits.for_joints(3)?;
        let vmax = &limits.vmax;
        let states = path.states();
        let lambda: Vec<f64> = states.iter().map(|s| s.lambda).collect();
        let (sample_coeff, active) = sample_coefficients(path, vmax);
        let intervals = states.len() - 1;
        let checks: Vec<Vec<CheckPoint>> = match path.representation() {
            Representation::Discrete => (0..intervals)
                .map(|k| {
                    [0.0, 1.0]
                        .map(|fraction| CheckPoint {
                            fraction,
                            coefficient: sample_coeff[k],
                        })
                        .to_vec()
                })
                .collect(),
            Representation::Smooth => (0..intervals)
                .into_par_iter()
                .map(|k| interval_checks(path, vmax, k, settings.interior_checks))
                .collect::<Result<_, _>>()?,
        };
        Ok(Self {
            path,
            limits: limits.clone(),
            lambda,
            sample_coeff,
            active,
            checks,
        })
    }

    /// The joint path.
    pub fn path(&self) -> &'a JointPath {
        self.path
    }

    /// The limits.
    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// λ_k of the samples.
    pub fn lambda(&self) -> &[f64] {
        &self.lambda
    }

    /// Number of samples N.
    pub fn len(&self) -> usize {
        self.lambda.len()
    }

    /// Never true (at least 2 samples).
    pub fn is_empty(&self) -> bool {
        self.lambda.is_empty()
    }

    /// c_k = max_i (q′_i/v̄_i)² at each sample.
    pub fn sample_coefficients(&self) -> &[f64] {
        &self.sample_coeff
    }

    /// The joint (0-based) that sets c_k at each sample.
    pub fn active_joints(&self) -> &[usize] {
        &self.active
    }

    /// Pointwise bound on λ̇ at sample k: min_i v̄_i/|q′_i| (infinite where q′ = 0).
    pub fn bound(&self, k: usize) -> f64 {
        1.0 / self.sample_coeff[k].sqrt()
    }

    /// The whole-interval constraint points of interval k (first at s = 0, last at s = 1).
    pub fn checks(&self, k: usize) -> &[CheckPoint] {
        &self.checks[k]
    }
}

/// Constraint points of one smooth interval: the cuts, each with the largest c of the pieces
/// next to it.
fn interval_checks(
    path: &JointPath,
    vmax: &[f64],
    k: usize,
    interior: usize,
) -> Result<Vec<CheckPoint>, SolveError> {
    let mut cuts: Vec<f64> = (0..=interior + 1)
        .map(|j| j as f64 / (interior + 1) as f64)
        .chain(path.knot_fractions(k))
        .collect();
    cuts.sort_by(f64::total_cmp);
    cuts.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let dq = |s: f64| path.state_in_interval(k, s).map(|st| st.dq);
    let mut ends = vec![dq(cuts[0])?];
    let mut piece_max = Vec::with_capacity(cuts.len() - 1);
    for w in cuts.windows(2) {
        let (a, b) = (ends[ends.len() - 1], dq(w[1])?);
        let m = dq(0.5 * (w[0] + w[1]))?;
        let c = (0..3)
            .map(|i| (quadratic_abs_max(a[i], m[i], b[i]) / vmax[i]).powi(2))
            .fold(0.0, f64::max);
        piece_max.push(c);
        ends.push(b);
    }
    Ok(cuts
        .iter()
        .enumerate()
        .map(|(j, &fraction)| {
            let left = j.checked_sub(1).map_or(0.0, |p| piece_max[p]);
            let right = piece_max.get(j).copied().unwrap_or(0.0);
            CheckPoint {
                fraction,
                coefficient: left.max(right),
            }
        })
        .collect())
}

/// Largest |Q| on [0, 1] of the quadratic with Q(0) = a, Q(½) = m, Q(1) = b.
fn quadratic_abs_max(a: f64, m: f64, b: f64) -> f64 {
    // Q(s) = a + β s + γ s², γ = 2(a + b − 2m), β = b − a − γ.
    let gamma = 2.0 * (a + b - 2.0 * m);
    let beta = b - a - gamma;
    let mut best = a.abs().max(b.abs()).max(m.abs());
    if gamma != 0.0 {
        let s = -beta / (2.0 * gamma);
        if s > 0.0 && s < 1.0 {
            best = best.max((a + beta * s + gamma * s * s).abs());
        }
    }
    best
}

/// c_k = max_i (q′_i/v̄_i)² at every sample and the joint attaining it: the ratio bound is
/// λ̇*_k = 1/√c_k = min_i v̄_i/|q′_i|. `vmax` holds one limit per joint.
pub fn sample_coefficients(path: &JointPath, vmax: &[f64]) -> (Vec<f64>, Vec<usize>) {
    path.states()
        .iter()
        .map(|s| rate_coefficient(&s.dq, vmax))
        .unzip()
}

/// max_i (dq_i / v̄_i)² and the joint attaining it.
#[inline]
pub(crate) fn rate_coefficient(dq: &[f64; 3], vmax: &[f64]) -> (f64, usize) {
    let mut best = (0.0, 0);
    for i in 0..3 {
        let r = dq[i] / vmax[i];
        let c = r * r;
        if c > best.0 {
            best = (c, i);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::quadratic_abs_max;

    #[test]
    fn quadratic_maximum_is_found_inside_and_at_the_ends() {
        // Q(s) = 1 − 4(s − 0.3)²: peak 1 at s = 0.3.
        let q = |s: f64| 1.0 - 4.0 * (s - 0.3) * (s - 0.3);
        assert!((quadratic_abs_max(q(0.0), q(0.5), q(1.0)) - 1.0).abs() < 1e-14);
        assert_eq!(quadratic_abs_max(1.0, 2.0, 3.0), 3.0);
        assert_eq!(quadratic_abs_max(-4.0, -1.0, 0.5), 4.0);
    }
}
