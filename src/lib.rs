#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub use pacer_geometry as geometry;
pub use pacer_kinematics as kinematics;
pub use pacer_solver as solver;

pub mod compare;
pub mod demo;
mod error;
pub mod figures;
pub mod output;
pub mod plot;
pub mod study;
pub mod sweep;
pub mod table;

pub use error::PacerError;
pub use study::{Run, Slowest, Study};
