//! Planar arms for pacer: forward kinematics, the Jacobian, inverse kinematics (closed form
//! for 3 links, two ways; iterative for any number), and the joint path q(λ) of a tool held
//! normal to a path, with its derivatives q′ and q″.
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
