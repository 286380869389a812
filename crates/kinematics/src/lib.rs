//! Planar arms for pacer: forward kinematics, the Jacobian, joint limits and the arm file,
//! inverse kinematics (closed form for 3 links, two ways; iterative for any number), and the
//! joint path q(λ) of a tool held normal to a path, with its derivatives q′ and q″ (closed
//! form for 3 links, the minimum-norm flow for more).
//!
//! Conventions: joint angles are relative (φ_k = q_1 + … + q_k), the task vector is
//! (x, y, θ) with θ = φ_n, and the Jacobian is 3×n with rows (x, y, θ).
//!
//! ```
//! use pacer_kinematics::{Arm3R, Branch, PlanarArm};
//!
//! let arm = PlanarArm::course_arm();
//! let pose = arm.forward(&[0.4, -1.0, 0.3])?;
//! let q = Arm3R::try_from(&arm)?.ik_geometric(&pose, Branch::ElbowUp)?;
//! assert!((q[1] + 1.0).abs() < 1e-12);
//! # Ok::<(), pacer_kinematics::KinematicsError>(())
//! ```
//!
//! An arm of more than 3 links, read from its JSON description, traces a path along the
//! minimum-norm flow q′ = J⁺x′ (see [`JointPath::smooth_on`]):
//!
//! ```
//! use pacer_geometry::{Grid, PathPoints, Sampling, Side, SmoothPath};
//! use pacer_kinematics::{ArmFile, Branch, JointPath};
//!
//! let file = ArmFile::from_json_str(
//!     r#"{"links": [1.2, 1.0, 0.8, 0.5], "joint_limits": [[-7, 7], [-3, 3], [-7, 7], [-7, 7]]}"#,
//! )?;
//! let points = PathPoints::new(vec![[2.0, -0.5], [2.2, 0.0], [2.1, 0.5], [1.9, 1.0]])?;
//! let curve = SmoothPath::fit(&points)?;
//! let sampling = Sampling { span: curve.course_span(), samples: 100, grid: Grid::Uniform };
//! let path = JointPath::smooth_on(
//!     &file.arm, curve, sampling, Side::Right, Branch::ElbowUp, file.seed.as_deref(),
//! )?;
//! assert!(path.is_redundant() && path.states()[0].q.len() == 4);
//! // The tool stays on the path: FK of every sample is its point.
//! for s in path.states() {
//!     let pose = file.arm.forward(&s.q)?;
//!     assert!((pose.x - s.point[0]).hypot(pose.y - s.point[1]) < 1e-10);
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

mod analytic;
pub mod angle;
mod arm;
mod arm_file;
mod error;
pub mod iterative;
mod joint_path;
mod joints;
pub mod roundtrip;

pub use analytic::{Arm3R, Branch, Frame3R, SINGULAR_SIN};
pub use arm::{JointRange, PlanarArm, Pose};
pub use arm_file::ArmFile;
pub use error::KinematicsError;
pub use iterative::{IterativeMethod, IterativeSettings, IterativeSolution};
pub use joint_path::{JointPath, JointState, KnotState};
pub use joints::{Joints, MAX_JOINTS};
