//! The report's IK validation: random configurations → FK → IK by every method → back.

use crate::analytic::{Arm3R, Branch};
use crate::angle::wrap;
use crate::arm::{PlanarArm, Pose};
use crate::error::KinematicsError;
use crate::iterative::{self, IterativeMethod, IterativeSettings};
use serde::Serialize;
use std::f64::consts::{FRAC_PI_2, PI};

/// An IK method of the round trip.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum IkMethod {
    /// [`Arm3R::ik_algebraic`].
    Algebraic,
    /// [`Arm3R::ik_geometric`].
    Geometric,
    /// [`iterative::solve`] with [`IterativeMethod::GradientDescent`].
    GradientDescent,
    /// [`iterative::solve`] with [`IterativeMethod::LevenbergMarquardt`].
    LevenbergMarquardt,
}

impl IkMethod {
    /// Every method, in table order.
    pub const ALL: [IkMethod; 4] = [
        IkMethod::Algebraic,
        IkMethod::Geometric,
        IkMethod::GradientDescent,
        IkMethod::LevenbergMarquardt,
    ];

    /// Name, as tables spell it.
    pub fn name(self) -> &'static str {
        match self {
            IkMethod::Algebraic => "algebraic",
            IkMethod::Geometric => "geometric",
            IkMethod::GradientDescent => "gradient-descent",
            IkMethod::LevenbergMarquardt => "levenberg-marquardt",
        }
    }

    /// Both solutions (elbow-up, elbow-down) for `pose`. The iterative methods start from the
    /// wrist direction with the elbow bent ∓90° (one seed per branch).
    ///
    /// # Errors
    /// Out of reach, or an iterative method that does not converge.
    pub fn solve_both(
        self,
        arm: &PlanarArm,
        pose: &Pose,
        settings: &IterativeSettings,
    ) -> Result<([[f64; 3]; 2], usize), KinematicsError> {
        let arm3 = Arm3R::try_from(arm)?;
        match self {
            IkMethod::Algebraic => Ok((arm3.ik_both(pose)?, 0)),
            IkMethod::Geometric => Ok((
                [
                    arm3.ik_geometric(pose, Branch::ElbowUp)?,
                    arm3.ik_geometric(pose, Branch::ElbowDown)?,
                ],
                0,
            )),
            IkMethod::GradientDescent | IkMethod::LevenbergMarquardt => {
                let method = if self == IkMethod::GradientDescent {
                    IterativeMethod::GradientDescent
                } else {
                    IterativeMethod::LevenbergMarquardt
                };
                let l3 = arm3.links()[2];
                let (wx, wy) = (
                    pose.x - l3 * pose.theta.cos(),
                    pose.y - l3 * pose.theta.sin(),
                );
                let mut out = [[0.0; 3]; 2];
                let mut iterations = 0;
                for (slot, branch) in Branch::BOTH.iter().enumerate() {
                    let q2 = branch.sign() * FRAC_PI_2;
                    let q1 = wy.atan2(wx) - q2 / 2.0;
                    let seed = [q1, q2, pose.theta - q1 - q2];
                    let s = iterative::solve(arm, pose, &seed, method, settings)?;
                    iterations = iterations.max(s.iterations);
                    out[slot] = [wrap(s.q[0]), wrap(s.q[1]), wrap(s.q[2])];
                }
                Ok((out, iterations))
            }
        }
    }
}

/// Worst errors of one method over all samples.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MethodReport {
    /// The method.
    pub method: IkMethod,
    /// Worst tip position error of either solution, metres.
    pub worst_position_error: f64,
    /// Worst tool angle error of either solution, rad.
    pub worst_angle_error: f64,
    /// Worst joint error of the solution that matches the original q (mod 2π), rad.
    pub worst_joint_error: f64,
    /// Samples where the original q is not one of the two solutions (joint error > 1e-6).
    pub mismatches: usize,
    /// Samples where the method failed (did not converge).
    pub failures: usize,
    /// Most iterations one solve took.
    pub max_iterations: usize,
}

/// Splitmix64: a small, seeded, reproducible generator for the validation samples.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// Seeded generator.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// Next value, uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Next angle, uniform in [−π, π): one joint of a random configuration.
    pub fn next_angle(&mut self) -> f64 {
        PI * (2.0 * self.next_f64() - 1.0)
    }
}

/// Runs the round trip for `samples` random q ∈ [−π, π]³ from `seed`.
///
/// # Errors
/// [`KinematicsError::NeedsThreeLinks`].
pub fn round_trip(
    arm: &PlanarArm,
    samples: usize,
    seed: u64,
    settings: &IterativeSettings,
) -> Result<Vec<MethodReport>, KinematicsError> {
    Arm3R::try_from(arm)?;
    let mut rng = SplitMix64::new(seed);
    let configs: Vec<[f64; 3]> = (0..samples)
        .map(|_| [0; 3].map(|_| rng.next_angle()))
        .collect();
    Ok(IkMethod::ALL
        .iter()
        .map(|&method| {
            let mut r = MethodReport {
                method,
                worst_position_error: 0.0,
                worst_angle_error: 0.0,
                worst_joint_error: 0.0,
                mismatches: 0,
                failures: 0,
                max_iterations: 0,
            };
            for q in &configs {
                let Ok(pose) = arm.forward(q) else {
                    r.failures += 1;
                    continue;
                };
                let Ok((solutions, iterations)) = method.solve_both(arm, &pose, settings) else {
                    r.failures += 1;
                    continue;
                };
                r.max_iterations = r.max_iterations.max(iterations);
                for s in &solutions {
                    let Ok(p) = arm.forward(s) else { continue };
                    r.worst_position_error = r
                        .worst_position_error
                        .max((p.x - pose.x).hypot(p.y - pose.y));
                    r.worst_angle_error = r.worst_angle_error.max(wrap(p.theta - pose.theta).abs());
                }
                let joint_error = solutions
                    .iter()
                    .map(|s| (0..3).map(|i| wrap(s[i] - q[i]).abs()).fold(0.0, f64::max))
                    .fold(f64::INFINITY, f64::min);
                r.worst_joint_error = r.worst_joint_error.max(joint_error);
                if joint_error > 1e-6 {
                    r.mismatches += 1;
                }
            }
            r
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_method_recovers_random_configurations() {
        let reports = round_trip(
            &PlanarArm::course_arm(),
            300,
            7,
            &IterativeSettings::default(),
        )
        .unwrap();
        for r in &reports {
            assert!(r.worst_position_error < 1e-9, "{r:?}");
            assert!(r.worst_angle_error < 1e-9, "{r:?}");
            match r.method {
                IkMethod::Algebraic | IkMethod::Geometric => {
                    assert_eq!((r.failures, r.mismatches), (0, 0), "{r:?}");
                    assert!(r.worst_joint_error < 1e-8, "{r:?}");
                }
                IkMethod::LevenbergMarquardt => {
                    assert_eq!(r.failures, 0, "{r:?}");
                    assert!(r.mismatches <= 3, "{r:?}");
                    assert!(r.max_iterations <= 30, "{r:?}");
                }
                // Plain gradient descent converges linearly and stalls near singular poses.
                IkMethod::GradientDescent => assert!(r.failures + r.mismatches <= 9, "{r:?}"),
            }
        }
    }

    #[test]
    fn generator_is_reproducible_and_in_range() {
        let (mut a, mut b) = (SplitMix64::new(3), SplitMix64::new(3));
        for _ in 0..1000 {
            let x = a.next_f64();
            assert_eq!(x, b.next_f64());
            assert!((0.0..1.0).contains(&x));
        }
    }
}
