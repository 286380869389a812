//! The planar n-link arm: forward kinematics and the Jacobian.

use crate::error::KinematicsError;
use crate::joints::MAX_JOINTS;
use nalgebra::Matrix3xX;
use pacer_geometry::Vec2;
use serde::{Deserialize, Serialize};

/// Tool pose: tip position and tool angle θ = φ_n (absolute angle of the last link).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Tip x, metres.
    pub x: f64,
    /// Tip y, metres.
    pub y: f64,
    /// Tool angle, radians.
    pub theta: f64,
}

impl Pose {
    /// The task vector (x, y, θ).
    pub fn to_array(self) -> [f64; 3] {
        [self.x, self.y, self.theta]
    }
}

/// The range a joint may take, radians (relative angle q_i).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct JointRange {
    /// Smallest allowed q_i.
    pub lower: f64,
    /// Largest allowed q_i.
    pub upper: f64,
}

impl JointRange {
    /// Whether `q` lies in the range (ends included).
    pub fn contains(&self, q: f64) -> bool {
        (self.lower..=self.upper).contains(&q)
    }

    /// How far `q` lies outside the range, radians (0 inside it).
    pub fn excess(&self, q: f64) -> f64 {
        (self.lower - q).max(q - self.upper).max(0.0)
    }
}

/// A planar serial arm with revolute joints, base at the origin, and optional joint position
/// limits.
///
/// Joint angles are relative: φ_k = q_1 + … + q_k is the absolute angle of link k and the tip is
/// p = Σ_k l_k (cos φ_k, sin φ_k).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanarArm {
    links: Vec<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    joint_limits: Option<Vec<JointRange>>,
}

impl PlanarArm {
    /// An arm with the given link lengths, metres.
    ///
    /// # Errors
    /// [`KinematicsError::TooFewLinks`] for fewer than 2 links,
    /// [`KinematicsError::TooManyLinks`] for more than [`MAX_JOINTS`],
    /// [`KinematicsError::BadLink`] for a length that is not positive and finite.
    pub fn new(links: Vec<f64>) -> Result<Self, KinematicsError> {
        if links.len() < 2 {
            return Err(KinematicsError::TooFewLinks { got: links.len() });
        }
        if links.len() > MAX_JOINTS {
            return Err(KinematicsError::TooManyLinks {
                got: links.len(),
                max: MAX_JOINTS,
            });
        }
        if let Some((index, &value)) = links
            .iter()
            .enumerate()
            .find(|(_, l)| !(l.is_finite() && **l > 0.0))
        {
            return Err(KinematicsError::BadLink { index, value });
        }
        Ok(Self {
            links,
            joint_limits: None,
        })
    }

    /// The same arm with joint position limits, one range per joint.
    ///
    /// # Errors
    /// [`KinematicsError::WrongJointCount`] for a count other than the joints;
    /// [`KinematicsError::BadJointRange`] for an end that is not finite or a range with
    /// `lower ≥ upper`.
    pub fn with_joint_limits(mut self, limits: Vec<JointRange>) -> Result<Self, KinematicsError> {
        if limits.len() != self.links.len() {
            return Err(KinematicsError::WrongJointCount {
                expected: self.links.len(),
                got: limits.len(),
            });
        }
        if let Some((joint, r)) = limits
            .iter()
            .enumerate()
            .find(|(_, r)| !(r.lower.is_finite() && r.upper.is_finite() && r.lower < r.upper))
        {
            return Err(KinematicsError::BadJointRange {
                joint,
                lower: r.lower,
                upper: r.upper,
            });
        }
        self.joint_limits = Some(limits);
        Ok(self)
    }

    /// Joint position limits, if the arm has any.
    pub fn joint_limits(&self) -> Option<&[JointRange]> {
        self.joint_limits.as_deref()
    }

    /// The report's arm: links (1.5, 1.5, 0.5) m.
    pub fn course_arm() -> Self {
        Self {
            links: vec![1.5, 1.5, 0.5],
            joint_limits: None,
        }
    }

    /// Smallest and largest distance from the base that the wrist (the joint of the last link)
    /// can have: the reach of the first n − 1 links.
    pub fn wrist_reach(&self) -> (f64, f64) {
        let inner = &self.links[..self.links.len() - 1];
        let sum: f64 = inner.iter().sum();
        let longest = inner.iter().copied().fold(0.0, f64::max);
        ((2.0 * longest - sum).max(0.0), sum)
    }

    /// Link lengths.
    pub fn links(&self) -> &[f64] {
        &self.links
    }

    /// Number of joints n.
    pub fn joints(&self) -> usize {
        self.links.len()
    }

    /// The same arm with every link scaled by `factor`.
    ///
    /// # Errors
    /// [`KinematicsError::BadLink`] when a scaled length is not positive and finite.
    pub fn scaled(&self, factor: f64) -> Result<Self, KinematicsError> {
        let mut arm = Self::new(self.links.iter().map(|l| l * factor).collect())?;
        arm.joint_limits.clone_from(&self.joint_limits);
        Ok(arm)
    }

    fn check(&self, q: &[f64]) -> Result<(), KinematicsError> {
        if q.len() != self.links.len() {
            return Err(KinematicsError::WrongJointCount {
                expected: self.links.len(),
                got: q.len(),
            });
        }
        if let Some(&value) = q.iter().find(|v| !v.is_finite()) {
            return Err(KinematicsError::NonFinite {
                what: "joint angle",
                value,
            });
        }
        Ok(())
    }

    /// Positions of the base, every joint and the tip: n + 1 points, o_1 = origin first.
    ///
    /// # Errors
    /// [`KinematicsError::WrongJointCount`], [`KinematicsError::NonFinite`].
    pub fn joint_positions(&self, q: &[f64]) -> Result<Vec<Vec2>, KinematicsError> {
        self.check(q)?;
        let mut out = Vec::with_capacity(q.len() + 1);
        let (mut phi, mut p) = (0.0, [0.0, 0.0]);
        out.push(p);
        for (qi, l) in q.iter().zip(&self.links) {
            phi += qi;
            p = [p[0] + l * phi.cos(), p[1] + l * phi.sin()];
            out.push(p);
        }
        Ok(out)
    }

    /// Forward kinematics: the tool pose, θ the sum of the joint angles (not wrapped).
    ///
    /// # Errors
    /// As [`Self::joint_positions`].
    pub fn forward(&self, q: &[f64]) -> Result<Pose, KinematicsError> {
        let points = self.joint_positions(q)?;
        let tip = points[points.len() - 1];
        Ok(Pose {
            x: tip[0],
            y: tip[1],
            theta: q.iter().sum(),
        })
    }

    /// The 3×n Jacobian of (x, y, θ): column i is (e_z × (p − o_i), 1).
    ///
    /// # Errors
    /// As [`Self::joint_positions`].
    pub fn jacobian(&self, q: &[f64]) -> Result<Matrix3xX<f64>, KinematicsError> {
        let points = self.joint_positions(q)?;
        let tip = points[points.len() - 1];
        Ok(Matrix3xX::from_fn(q.len(), |row, i| match row {
            0 => -(tip[1] - points[i][1]),
            1 => tip[0] - points[i][0],
            _ => 1.0,
        }))
    }

    /// dJ/dλ · q′ for a motion with joint rates `dq` (the term of q″ = J⁻¹(x″ − J̇q′)):
    /// (−Σ_k l_k φ′_k² (cos φ_k, sin φ_k), 0), with φ′_k = q′_1 + … + q′_k.
    ///
    /// # Errors
    /// As [`Self::joint_positions`], and for `dq` of the wrong length.
    pub fn jacobian_rate_times(&self, q: &[f64], dq: &[f64]) -> Result<[f64; 3], KinematicsError> {
        self.check(q)?;
        self.check(dq)?;
        let (mut phi, mut rate) = (0.0, 0.0);
        let mut out = [0.0; 3];
        for ((qi, dqi), l) in q.iter().zip(dq).zip(&self.links) {
            phi += qi;
            rate += dqi;
            out[0] -= l * rate * rate * phi.cos();
            out[1] -= l * rate * rate * phi.sin();
        }
        Ok(out)
    }

    /// Largest distance from the base the tip can have.
    pub fn reach(&self) -> f64 {
        self.links.iter().sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forward_kinematics_of_the_zero_configuration_and_a_right_angle() {
        let arm = PlanarArm::course_arm();
        let p = arm.forward(&[0.0, 0.0, 0.0]).unwrap();
        assert_eq!((p.x, p.y, p.theta), (3.5, 0.0, 0.0));
        let p = arm
            .forward(&[
                std::f64::consts::FRAC_PI_2,
                0.0,
                -std::f64::consts::FRAC_PI_2,
            ])
            .unwrap();
        assert!((p.x - 0.5).abs() < 1e-15 && (p.y - 3.0).abs() < 1e-15 && p.theta.abs() < 1e-15);
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let arm = PlanarArm::new(vec![1.2, 0.7, 0.4, 0.3]).unwrap();
        let q = [0.3, -1.1, 0.8, 2.0];
        let j = arm.jacobian(&q).unwrap();
        let h = 1e-6;
        for i in 0..4 {
            let (mut a, mut b) = (q, q);
            a[i] -= h;
            b[i] += h;
            let (fa, fb) = (
                arm.forward(&a).unwrap().to_array(),
                arm.forward(&b).unwrap().to_array(),
            );
            for r in 0..3 {
                assert!(((fb[r] - fa[r]) / (2.0 * h) - j[(r, i)]).abs() < 1e-8);
            }
        }
    }

    #[test]
    fn jacobian_rate_matches_finite_differences() {
        let arm = PlanarArm::course_arm();
        let (q, dq) = ([0.4, -0.9, 1.3], [0.7, -0.2, 1.1]);
        let h = 1e-6;
        let at = |t: f64| {
            let qt: Vec<f64> = q.iter().zip(&dq).map(|(a, b)| a + t * b).collect();
            arm.jacobian(&qt).unwrap() * nalgebra::DVector::from_column_slice(&dq)
        };
        let fd = (at(h) - at(-h)) / (2.0 * h);
        let rate = arm.jacobian_rate_times(&q, &dq).unwrap();
        for r in 0..3 {
            assert!((fd[r] - rate[r]).abs() < 1e-8);
        }
    }

    #[test]
    fn bad_arms_are_errors() {
        assert_eq!(
            PlanarArm::new(vec![1.0]),
            Err(KinematicsError::TooFewLinks { got: 1 })
        );
        assert_eq!(
            PlanarArm::new(vec![1.0, -2.0]),
            Err(KinematicsError::BadLink {
                index: 1,
                value: -2.0
            })
        );
        assert!(PlanarArm::new(vec![1.0, f64::INFINITY]).is_err());
        assert!(PlanarArm::course_arm().forward(&[0.0, 1.0]).is_err());
        assert!(PlanarArm::course_arm()
            .forward(&[0.0, f64::NAN, 0.0])
            .is_err());
    }
}
