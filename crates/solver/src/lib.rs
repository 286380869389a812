//! Path-speed profiles for pacer.
//!
//! A [`Problem`] holds a joint path and its limits; a [`Strategy`] turns it into a [`Profile`]
//! (λ_k, λ̇_k, λ̈_k, times, duration, status, iterations, wall time) that is re-checked against
//! the limits at and between the samples. [`trajectory`] samples a profile in time and writes
//! the `pacer-trajectory/1` file.
//!
//! ```
//! use pacer_geometry::{PathPoints, Side, SmoothPath};
//! use pacer_kinematics::{Branch, JointPath, PlanarArm};
//! use pacer_solver::{Limits, Problem, StrategyKind};
//!
//! let points = PathPoints::new(vec![[2.0, -0.5], [2.2, 0.0], [2.1, 0.5], [1.9, 1.0]])?;
//! let curve = SmoothPath::fit(&points)?;
//! let span = curve.course_span();
//! let path = JointPath::smooth(&PlanarArm::course_arm(), curve, span, 200, Side::Right, Branch::ElbowUp)?;
//! let limits = Limits::uniform(3, 1.0)?;
//! let problem = Problem::new(&path, &limits)?;
//! let ratio = StrategyKind::Ratio.build().solve(&problem)?;
//! let whole = StrategyKind::LpWhole.build().solve(&problem)?;
//! assert!(whole.duration >= ratio.duration);
//! assert!(whole.check.between_samples <= 1.0 + 1e-3);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

mod barrier;
mod boundary;
mod clarabel_io;
mod error;
pub mod joint_trajectory;
mod limits;
mod lp_per_sample;
mod lp_whole;
mod polygon;
mod problem;
mod profile;
mod qp_smooth;
mod ratio;
mod reachability;
pub mod replay;
#[cfg(test)]
mod seeded;
mod socp;
mod strategy;
#[cfg(test)]
mod traced;
pub mod trajectory;
pub mod validate;

pub use barrier::BarrierMinTime;
pub use clarabel_io::{
    ClarabelSettings, KktMethod, Refinement, FAER_FROM_VARIABLES, GAP_TOLERANCE, KEEP_GAP,
};
pub use error::{SolveError, CHECKED_LIMIT_VALUES, LIMIT_VALUES};
pub use limits::Limits;
pub use lp_per_sample::LpPerSample;
pub use lp_whole::LpWhole;
pub use problem::{
    sample_coefficients, Problem, Row, ACCEL_EXCESS, MAX_EXACT_STATES, MAX_PATH_SPEED, MODEL_ERROR,
};
pub use profile::{
    finish, recheck, LimitCheck, Profile, RawProfile, SolveStatus, Worst, RECHECK_POINTS,
};
pub use qp_smooth::{QpSmooth, SmoothWeight, DEFAULT_TIME_BUDGET, SMOOTH_TOLERANCE};
pub use ratio::Ratio;
pub use reachability::{ControllableSet, Reachability};
pub use socp::SocpMinTime;
pub use strategy::{Strategy, StrategyKind};
