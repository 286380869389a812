//! The facade's error: any error of the crates below, or of files.

use pacer_geometry::GeometryError;
use pacer_kinematics::KinematicsError;
use pacer_solver::SolveError;
use std::fmt;

/// Everything that can go wrong in a pacer run.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum PacerError {
    /// The path.
    Geometry(GeometryError),
    /// The arm or its inverse kinematics.
    Kinematics(KinematicsError),
    /// The profile problem or its solution.
    Solve(SolveError),
    /// A file could not be read or written.
    Io {
        /// The file.
        path: String,
        /// What the system said.
        message: String,
    },
    /// A request that does not make sense (for example `--samples` with the discrete
    /// representation).
    Usage(String),
}

impl fmt::Display for PacerError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PacerError::Geometry(e) => e.fmt(f),
            PacerError::Kinematics(e) => e.fmt(f),
            PacerError::Solve(e) => e.fmt(f),
            PacerError::Io { path, message } => write!(f, "{path}: {message}"),
            PacerError::Usage(message) => f.write_str(message),
        }
    }
}

impl std::error::Error for PacerError {}

impl From<GeometryError> for PacerError {
    fn from(e: GeometryError) -> Self {
        PacerError::Geometry(e)
    }
}

impl From<KinematicsError> for PacerError {
    fn from(e: KinematicsError) -> Self {
        match e {
            KinematicsError::Geometry(g) => PacerError::Geometry(g),
            other => PacerError::Kinematics(other),
        }
    }
}

impl From<SolveError> for PacerError {
    fn from(e: SolveError) -> Self {
        match e {
            SolveError::Kinematics(k) => k.into(),
            other => PacerError::Solve(other),
        }
    }
}
