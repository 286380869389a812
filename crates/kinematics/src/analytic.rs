//! Closed-form inverse kinematics of the planar 3R arm, two ways, and its closed-form
//! Jacobian solve.

use crate::angle::wrap;
use crate::arm::{PlanarArm, Pose};
use crate::error::KinematicsError;
use pacer_geometry::Vec2;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// |sin q₂| below this is treated as a singular Jacobian (the arm stretched or folded).
pub const SINGULAR_SIN: f64 = 1e-9;

/// Rounding allowance on cos q₂ before a wrist counts as out of reach.
const COS_SLACK: f64 = 1e-12;

/// Which of the two solutions of the 3R arm.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Branch {
    /// q₂ = −acos(c₂): the elbow lies left of the directed line shoulder → wrist.
    #[default]
    ElbowUp,
    /// q₂ = +acos(c₂).
    ElbowDown,
}

impl Branch {
    /// Both branches, elbow-up first.
    pub const BOTH: [Branch; 2] = [Branch::ElbowUp, Branch::ElbowDown];

    /// −1 for elbow-up, +1 for elbow-down: the sign of q₂.
    #[inline]
    pub fn sign(self) -> f64 {
        match self {
            Branch::ElbowUp => -1.0,
            Branch::ElbowDown => 1.0,
        }
    }

    /// The name the CLI and files use.
    pub fn name(self) -> &'static str {
        match self {
            Branch::ElbowUp => "elbow-up",
            Branch::ElbowDown => "elbow-down",
        }
    }
}

impl std::str::FromStr for Branch {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "elbow-up" => Ok(Branch::ElbowUp),
            "elbow-down" => Ok(Branch::ElbowDown),
            _ => Err(format!(
                "unknown branch '{s}' (expected elbow-up or elbow-down)"
            )),
        }
    }
}

/// The 3-link arm, for the closed-form operations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arm3R {
    l: [f64; 3],
}

/// One IK solution with the link directions it implies (used for fast Jacobian solves).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame3R {
    /// Joint angles, q₁ and q₃ in (−π, π], q₂ in [−π, π].
    pub q: [f64; 3],
    /// Unit direction of each link (cos φ_k, sin φ_k).
    pub links: [Vec2; 3],
    /// Distance of the wrist from the base.
    pub wrist_radius: f64,
    /// sin q₂ (det J = l₁ l₂ sin q₂).
    pub sin_q2: f64,
}

impl TryFrom<&PlanarArm> for Arm3R {
    type Error = KinematicsError;

    fn try_from(arm: &PlanarArm) -> Result<Self, KinematicsError> {
        match arm.links() {
            &[a, b, c] => Ok(Self { l: [a, b, c] }),
            other => Err(KinematicsError::NeedsThreeLinks { got: other.len() }),
        }
    }
}

impl Arm3R {
    /// Link lengths.
    pub fn links(&self) -> [f64; 3] {
        self.l
    }

    /// Wrist w = p − l₃ (cos θ, sin θ).
    #[inline]
    fn wrist(&self, pose: &Pose) -> Result<Vec2, KinematicsError> {
        for (what, value) in [("x", pose.x), ("y", pose.y), ("theta", pose.theta)] {
            if !value.is_finite() {
                return Err(KinematicsError::NonFinite { what, value });
            }
        }
        Ok([
            pose.x - self.l[2] * pose.theta.cos(),
            pose.y - self.l[2] * pose.theta.sin(),
        ])
    }

    fn out_of_reach(&self, r: f64) -> KinematicsError {
        KinematicsError::OutOfReach {
            wrist_radius: r,
            min_reach: (self.l[0] - self.l[1]).abs(),
            max_reach: self.l[0] + self.l[1],
        }
    }

    /// cos q₂ from the wrist radius, checked against the reach.
    #[inline]
    fn cos_q2(&self, r2: f64) -> Option<f64> {
        let [l1, l2, _] = self.l;
        let c2 = (r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
        (c2.abs() <= 1.0 + COS_SLACK).then(|| c2.clamp(-1.0, 1.0))
    }

    /// The report's algebraic solution: c₂ = (|w|² − l₁² − l₂²)/(2 l₁ l₂), q₂ = ∓acos c₂,
    /// q₁ = atan2(w) − atan2(l₂ sin q₂, l₁ + l₂ cos q₂), q₃ = θ − q₁ − q₂.
    ///
    /// # Errors
    /// [`KinematicsError::OutOfReach`], [`KinematicsError::NonFinite`].
    pub fn ik_algebraic(&self, pose: &Pose, branch: Branch) -> Result<[f64; 3], KinematicsError> {
        let w = self.wrist(pose)?;
        let r2 = w[0] * w[0] + w[1] * w[1];
        let c2 = self
            .cos_q2(r2)
            .ok_or_else(|| self.out_of_reach(r2.sqrt()))?;
        let [l1, l2, _] = self.l;
        let q2 = branch.sign() * c2.acos();
        let q1 = w[1].atan2(w[0]) - (l2 * q2.sin()).atan2(l1 + l2 * q2.cos());
        Ok([wrap(q1), q2, wrap(pose.theta - q1 - q2)])
    }

    /// The report's geometric solution: the law of cosines gives the interior elbow angle β and
    /// q₂ = ∓(π − β); q₁ solves the planar rotation subproblem that turns the shoulder→wrist
    /// vector of the zero-q₁ arm, l₁ x̂ + l₂ R(q₂) x̂, onto w; q₃ = θ − q₁ − q₂.
    ///
    /// # Errors
    /// [`KinematicsError::OutOfReach`], [`KinematicsError::NonFinite`].
    pub fn ik_geometric(&self, pose: &Pose, branch: Branch) -> Result<[f64; 3], KinematicsError> {
        let w = self.wrist(pose)?;
        let [l1, l2, _] = self.l;
        let r = w[0].hypot(w[1]);
        let cos_beta = (l1 * l1 + l2 * l2 - r * r) / (2.0 * l1 * l2);
        if cos_beta.abs() > 1.0 + COS_SLACK {
            return Err(self.out_of_reach(r));
        }
        let beta = cos_beta.clamp(-1.0, 1.0).acos();
        let q2 = branch.sign() * (PI - beta);
        let v = [l1 + l2 * q2.cos(), l2 * q2.sin()];
        let q1 = rotation_between(v, w);
        Ok([q1, q2, wrap(pose.theta - q1 - q2)])
    }

    /// Both solutions (elbow-up, elbow-down) by the algebraic method.
    ///
    /// # Errors
    /// As [`Self::ik_algebraic`].
    pub fn ik_both(&self, pose: &Pose) -> Result<[[f64; 3]; 2], KinematicsError> {
        Ok([
            self.ik_algebraic(pose, Branch::ElbowUp)?,
            self.ik_algebraic(pose, Branch::ElbowDown)?,
        ])
    }

    /// The solution for a tip `point` and tool direction `normal` (a unit vector, so no
    /// trigonometry is spent on θ), with the link directions: the hot path of joint paths.
    ///
    /// # Errors
    /// [`KinematicsError::OutOfReach`] with the wrist radius.
    #[inline]
    pub fn frame(
        &self,
        point: Vec2,
        normal: Vec2,
        branch: Branch,
    ) -> Result<Frame3R, KinematicsError> {
        let [l1, l2, l3] = self.l;
        let w = [point[0] - l3 * normal[0], point[1] - l3 * normal[1]];
        let r2 = w[0] * w[0] + w[1] * w[1];
        let r = r2.sqrt();
        let c2 = self.cos_q2(r2).ok_or_else(|| self.out_of_reach(r))?;
        let s2 = branch.sign() * (1.0 - c2 * c2).max(0.0).sqrt();
        let (a, b) = (l1 + l2 * c2, l2 * s2);
        // Link 1 is w/|w| turned by −atan2(b, a); |(a, b)| = |w| = r. At r = 0 (only when
        // l₁ = l₂) the shoulder angle is arbitrary: take the x axis.
        let e1 = if r2 > 0.0 {
            [(w[0] * a + w[1] * b) / r2, (w[1] * a - w[0] * b) / r2]
        } else {
            [1.0, 0.0]
        };
        let e2 = [e1[0] * c2 - e1[1] * s2, e1[0] * s2 + e1[1] * c2];
        // q₃ is the angle from link 2 to the tool direction.
        let q3 =
            (e2[0] * normal[1] - e2[1] * normal[0]).atan2(e2[0] * normal[0] + e2[1] * normal[1]);
        Ok(Frame3R {
            q: [e1[1].atan2(e1[0]), s2.atan2(c2), q3],
            links: [e1, e2, normal],
            wrist_radius: r,
            sin_q2: s2,
        })
    }

    /// Solves J(q) r = v in closed form for the configuration of `frame`: the wrist rate
    /// (v_x, v_y) − l₃ v_θ e₃^⊥ gives (r₁, r₂) from the 2R Jacobian, r₃ = v_θ − r₁ − r₂.
    /// `None` at a singular configuration.
    #[inline]
    pub fn solve_jacobian(&self, frame: &Frame3R, v: [f64; 3]) -> Option<[f64; 3]> {
        if frame.sin_q2.abs() < SINGULAR_SIN {
            return None;
        }
        let [l1, l2, l3] = self.l;
        let [e1, e2, e3] = frame.links;
        let wx = v[0] + l3 * v[2] * e3[1];
        let wy = v[1] - l3 * v[2] * e3[0];
        // Wrist Jacobian columns: c1 = l1 e1⊥ + l2 e2⊥, c2 = l2 e2⊥, e⊥ = (−e_y, e_x).
        let (a11, a21) = (-(l1 * e1[1] + l2 * e2[1]), l1 * e1[0] + l2 * e2[0]);
        let (a12, a22) = (-l2 * e2[1], l2 * e2[0]);
        let inv_det = 1.0 / (a11 * a22 - a12 * a21);
        let r1 = (wx * a22 - a12 * wy) * inv_det;
        let r2 = (a11 * wy - a21 * wx) * inv_det;
        Some([r1, r2, v[2] - r1 - r2])
    }

    /// The 3×3 Jacobian at `q`, row-major (rows x, y, θ).
    pub fn jacobian(&self, q: [f64; 3]) -> [[f64; 3]; 3] {
        let mut phi = 0.0;
        let mut o = [[0.0; 2]; 4];
        for k in 0..3 {
            phi += q[k];
            o[k + 1] = [
                o[k][0] + self.l[k] * phi.cos(),
                o[k][1] + self.l[k] * phi.sin(),
            ];
        }
        let tip = o[3];
        let mut j = [[0.0; 3]; 3];
        for i in 0..3 {
            j[0][i] = -(tip[1] - o[i][1]);
            j[1][i] = tip[0] - o[i][0];
            j[2][i] = 1.0;
        }
        j
    }

    /// J(q) r in closed form for the configuration of `frame`:
    /// ṗ = Σ_k l_k φ̇_k e_k^⊥ with φ̇_k = r₁ + … + r_k, θ̇ = r₁ + r₂ + r₃.
    #[inline]
    pub fn jacobian_times(&self, frame: &Frame3R, r: [f64; 3]) -> [f64; 3] {
        let mut out = [0.0, 0.0, r[0] + r[1] + r[2]];
        let mut rate = 0.0;
        for k in 0..3 {
            rate += r[k];
            let e = frame.links[k];
            out[0] -= self.l[k] * rate * e[1];
            out[1] += self.l[k] * rate * e[0];
        }
        out
    }
}

/// The angle that rotates `a` onto the direction of `b` (planar subproblem 1).
fn rotation_between(a: Vec2, b: Vec2) -> f64 {
    (a[0] * b[1] - a[1] * b[0]).atan2(a[0] * b[0] + a[1] * b[1])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn course() -> Arm3R {
        Arm3R::try_from(&PlanarArm::course_arm()).unwrap()
    }

    #[test]
    fn both_methods_invert_forward_kinematics() {
        let arm = PlanarArm::course_arm();
        let a = course();
        for q in [[0.3, -1.2, 0.5], [2.0, 0.7, -2.5], [-1.0, 2.9, 0.1]] {
            let pose = arm.forward(&q).unwrap();
            let branch = if q[1] < 0.0 {
                Branch::ElbowUp
            } else {
                Branch::ElbowDown
            };
            for got in [
                a.ik_algebraic(&pose, branch).unwrap(),
                a.ik_geometric(&pose, branch).unwrap(),
            ] {
                for i in 0..3 {
                    assert!(wrap(got[i] - q[i]).abs() < 1e-12, "{got:?} vs {q:?}");
                }
            }
        }
    }

    #[test]
    fn elbow_up_puts_the_elbow_left_of_shoulder_to_wrist() {
        let a = course();
        let arm = PlanarArm::course_arm();
        let pose = Pose {
            x: 2.0,
            y: 1.0,
            theta: 0.3,
        };
        let q = a.ik_algebraic(&pose, Branch::ElbowUp).unwrap();
        let pts = arm.joint_positions(&q).unwrap();
        let (elbow, wrist) = (pts[1], pts[2]);
        assert!(wrist[0] * elbow[1] - wrist[1] * elbow[0] > 0.0);
        assert!(q[1] < 0.0);
    }

    #[test]
    fn out_of_reach_carries_the_radius() {
        let err = course().ik_geometric(
            &Pose {
                x: 4.0,
                y: 0.0,
                theta: 0.0,
            },
            Branch::ElbowUp,
        );
        assert_eq!(
            err,
            Err(KinematicsError::OutOfReach {
                wrist_radius: 3.5,
                min_reach: 0.0,
                max_reach: 3.0
            })
        );
        assert!(course()
            .ik_algebraic(
                &Pose {
                    x: f64::NAN,
                    y: 0.0,
                    theta: 0.0
                },
                Branch::ElbowUp
            )
            .is_err());
    }

    #[test]
    fn frame_matches_ik_and_the_jacobian_solve_matches_nalgebra() {
        let arm = PlanarArm::course_arm();
        let a = course();
        let theta: f64 = -0.8;
        let normal = [theta.cos(), theta.sin()];
        for branch in Branch::BOTH {
            let f = a.frame([2.1, 0.9], normal, branch).unwrap();
            let q = a
                .ik_algebraic(
                    &Pose {
                        x: 2.1,
                        y: 0.9,
                        theta,
                    },
                    branch,
                )
                .unwrap();
            for i in 0..3 {
                assert!(wrap(f.q[i] - q[i]).abs() < 1e-13);
            }
            let v = [0.3, -0.7, 1.9];
            let r = a.solve_jacobian(&f, v).unwrap();
            let j = arm.jacobian(&f.q).unwrap();
            let j3 = a.jacobian(f.q);
            let jr = a.jacobian_times(&f, r);
            for row in 0..3 {
                assert!((jr[row] - v[row]).abs() < 1e-12);
                for col in 0..3 {
                    assert!((j3[row][col] - j[(row, col)]).abs() < 1e-14);
                }
            }
            let back = j * nalgebra::Vector3::from(r);
            for k in 0..3 {
                assert!((back[k] - v[k]).abs() < 1e-12);
            }
        }
    }
}
