//! Iterative inverse kinematics for any number of links.

use crate::angle::wrap;
use crate::arm::{PlanarArm, Pose};
use crate::error::KinematicsError;
use nalgebra::{DMatrix, DVector, Vector3};

/// Which iteration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IterativeMethod {
    /// The report's method: gradient descent on ½‖f(q) − x_d‖², step q ← q − α Jᵀ e, with
    /// α chosen by backtracking (Armijo) so every step decreases the cost.
    GradientDescent,
    /// Damped Gauss–Newton (Levenberg–Marquardt): (JᵀJ + μI) δ = −Jᵀe, μ adapted per step.
    LevenbergMarquardt,
}

impl IterativeMethod {
    /// The name used in tables and errors.
    pub fn name(self) -> &'static str {
        match self {
            IterativeMethod::GradientDescent => "gradient-descent",
            IterativeMethod::LevenbergMarquardt => "levenberg-marquardt",
        }
    }
}

/// Settings of the iterative solvers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IterativeSettings {
    /// Stop when ‖f(q) − x_d‖ (position in m and angle in rad together) is below this.
    /// Default 1e-10.
    pub tolerance: f64,
    /// Iteration limit for Levenberg–Marquardt. Default 100.
    pub max_iterations_lm: usize,
    /// Iteration limit for gradient descent, which converges linearly. Default 50 000.
    pub max_iterations_gd: usize,
    /// Initial damping μ of Levenberg–Marquardt. Default 1e-3.
    pub initial_damping: f64,
}

impl Default for IterativeSettings {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_iterations_lm: 100,
            max_iterations_gd: 50_000,
            initial_damping: 1e-3,
        }
    }
}

/// A converged iterative solution.
#[derive(Debug, Clone, PartialEq)]
pub struct IterativeSolution {
    /// Joint angles (not wrapped: they stay near the seed).
    pub q: Vec<f64>,
    /// Iterations used.
    pub iterations: usize,
    /// Final residual ‖f(q) − x_d‖.
    pub residual: f64,
}

fn residual(arm: &PlanarArm, q: &[f64], target: &Pose) -> Result<Vector3<f64>, KinematicsError> {
    let p = arm.forward(q)?;
    Ok(Vector3::new(
        p.x - target.x,
        p.y - target.y,
        wrap(p.theta - target.theta),
    ))
}

/// Solves f(q) = `target` from `seed` with `method`.
///
/// # Errors
/// [`KinematicsError::NotConverged`] with the iterations and final residual;
/// [`KinematicsError::WrongJointCount`] / [`KinematicsError::NonFinite`] for a bad seed or pose.
pub fn solve(
    arm: &PlanarArm,
    target: &Pose,
    seed: &[f64],
    method: IterativeMethod,
    settings: &IterativeSettings,
) -> Result<IterativeSolution, KinematicsError> {
    for (what, value) in [("x", target.x), ("y", target.y), ("theta", target.theta)] {
        if !value.is_finite() {
            return Err(KinematicsError::NonFinite { what, value });
        }
    }
    let n = arm.joints();
    let mut q = DVector::from_column_slice(seed);
    let mut e = residual(arm, q.as_slice(), target)?;
    let mut cost = 0.5 * e.norm_squared();
    let mut mu = settings.initial_damping;
    let max = match method {
        IterativeMethod::GradientDescent => settings.max_iterations_gd,
        IterativeMethod::LevenbergMarquardt => settings.max_iterations_lm,
    };
    let mut step_len = 1.0;
    for iteration in 0..max {
        if e.norm() <= settings.tolerance {
            return Ok(IterativeSolution {
                q: q.as_slice().to_vec(),
                iterations: iteration,
                residual: e.norm(),
            });
        }
        let j = arm.jacobian(q.as_slice())?;
        let gradient = j.transpose() * e;
        match method {
            IterativeMethod::GradientDescent => {
                // Armijo backtracking from a step a little longer than the last accepted one.
                let g2 = gradient.norm_squared();
                let mut alpha = step_len * 2.0;
                loop {
                    let trial = &q - &gradient * alpha;
                    let et = residual(arm, trial.as_slice(), target)?;
                    let ct = 0.5 * et.norm_squared();
                    if ct <= cost - 1e-4 * alpha * g2 || alpha < 1e-12 {
                        q = trial;
                        e = et;
                        cost = ct;
                        step_len = alpha;
                        break;
                    }
                    alpha *= 0.5;
                }
            }
            IterativeMethod::LevenbergMarquardt => {
                let jtj = j.transpose() * &j;
                loop {
                    let damped = &jtj + DMatrix::<f64>::identity(n, n) * mu;
                    let Some(chol) = damped.cholesky() else {
                        mu *= 10.0;
                        continue;
                    };
                    let delta = chol.solve(&(-&gradient));
                    let trial = &q + &delta;
                    let et = residual(arm, trial.as_slice(), target)?;
                    let ct = 0.5 * et.norm_squared();
                    if ct < cost {
                        q = trial;
                        e = et;
                        cost = ct;
                        mu = (mu / 3.0).max(1e-12);
                        break;
                    }
                    mu *= 4.0;
                    if mu > 1e12 {
                        return Err(KinematicsError::NotConverged {
                            method: method.name(),
                            iterations: iteration,
                            residual: e.norm(),
                        });
                    }
                }
            }
        }
    }
    if e.norm() <= settings.tolerance {
        return Ok(IterativeSolution {
            q: q.as_slice().to_vec(),
            iterations: max,
            residual: e.norm(),
        });
    }
    Err(KinematicsError::NotConverged {
        method: method.name(),
        iterations: max,
        residual: e.norm(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_methods_reach_a_reachable_pose() {
        let arm = PlanarArm::course_arm();
        let target = arm.forward(&[0.4, -1.0, 0.9]).unwrap();
        for method in [
            IterativeMethod::LevenbergMarquardt,
            IterativeMethod::GradientDescent,
        ] {
            let s = solve(
                &arm,
                &target,
                &[0.2, -0.6, 0.5],
                method,
                &IterativeSettings::default(),
            )
            .unwrap();
            let back = arm.forward(&s.q).unwrap();
            assert!((back.x - target.x).abs() < 1e-9 && (back.y - target.y).abs() < 1e-9);
            assert!(s.residual <= 1e-10);
        }
    }

    #[test]
    fn levenberg_marquardt_is_fast_and_works_for_redundant_arms() {
        let arm = PlanarArm::new(vec![1.0, 0.8, 0.6, 0.4, 0.3]).unwrap();
        let target = arm.forward(&[0.1, 0.5, -0.4, 0.9, -0.3]).unwrap();
        let s = solve(
            &arm,
            &target,
            &[0.0; 5],
            IterativeMethod::LevenbergMarquardt,
            &IterativeSettings::default(),
        )
        .unwrap();
        assert!(s.iterations < 30, "{} iterations", s.iterations);
    }

    #[test]
    fn unreachable_pose_does_not_converge() {
        let arm = PlanarArm::course_arm();
        let target = Pose {
            x: 9.0,
            y: 0.0,
            theta: 0.0,
        };
        let err = solve(
            &arm,
            &target,
            &[0.1, 0.1, 0.1],
            IterativeMethod::LevenbergMarquardt,
            &IterativeSettings::default(),
        );
        assert!(matches!(err, Err(KinematicsError::NotConverged { .. })));
    }
}
