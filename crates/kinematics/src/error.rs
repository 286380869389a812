//! Errors of arm construction, inverse kinematics and joint paths.

use pacer_geometry::GeometryError;
use std::fmt;

/// Everything that can go wrong in the kinematics crate.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum KinematicsError {
    /// A link length that is not positive and finite.
    BadLink {
        /// Index of the link (0-based).
        index: usize,
        /// Its length.
        value: f64,
    },
    /// An arm needs at least 2 links.
    TooFewLinks {
        /// Links given.
        got: usize,
    },
    /// More links than joint states hold inline.
    TooManyLinks {
        /// Links given.
        got: usize,
        /// The most allowed ([`crate::MAX_JOINTS`]).
        max: usize,
    },
    /// A joint range whose ends are not finite or not in order.
    BadJointRange {
        /// Joint (0-based).
        joint: usize,
        /// Lower end given.
        lower: f64,
        /// Upper end given.
        upper: f64,
    },
    /// A path that leaves a joint's range.
    JointLimit {
        /// Joint (0-based).
        joint: usize,
        /// First sample outside the range.
        index: usize,
        /// λ of that sample.
        lambda: f64,
        /// q_i there.
        value: f64,
        /// The range.
        lower: f64,
        /// The range.
        upper: f64,
    },
    /// An arm description that is not valid JSON or has fields of the wrong type.
    ArmJson {
        /// Line of the problem (1-based; 0 when unknown).
        line: usize,
        /// Column of the problem.
        column: usize,
        /// What serde said.
        message: String,
    },
    /// A seed configuration given for a 3-link arm, whose closed form takes the branch instead.
    SeedNotUsed {
        /// Links of the arm.
        links: usize,
    },
    /// Holding the tool along a path fixes three task coordinates, which takes at least 3 links.
    PathNeedsThreeLinks {
        /// Links of the arm.
        got: usize,
    },
    /// The operation is defined for 3-link arms only (the analytic 3R solutions).
    NeedsThreeLinks {
        /// Links of the arm given.
        got: usize,
    },
    /// A joint vector of the wrong length.
    WrongJointCount {
        /// Joints of the arm.
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// A pose or joint value that is NaN or infinite.
    NonFinite {
        /// What it is.
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// The wrist of a pose is out of the reach of the first two links.
    OutOfReach {
        /// |w|, metres.
        wrist_radius: f64,
        /// Smallest reachable wrist radius |l₁ − l₂|.
        min_reach: f64,
        /// Largest reachable wrist radius l₁ + l₂.
        max_reach: f64,
    },
    /// An iterative IK did not reach its tolerance.
    NotConverged {
        /// The method.
        method: &'static str,
        /// Iterations run.
        iterations: usize,
        /// Final residual ‖f(q) − x_d‖.
        residual: f64,
    },
    /// Samples of a path whose wrist is out of reach.
    UnreachablePath {
        /// First offending sample.
        first_index: usize,
        /// Last offending sample.
        last_index: usize,
        /// Number of offending samples.
        count: usize,
        /// λ of the first offending sample.
        lambda_start: f64,
        /// λ of the last offending sample.
        lambda_end: f64,
        /// Wrist radius farthest outside the reach.
        worst_wrist_radius: f64,
        /// Smallest reachable wrist radius.
        min_reach: f64,
        /// Largest reachable wrist radius.
        max_reach: f64,
    },
    /// Samples of a path where the Jacobian is singular (|sin q₂| below tolerance).
    SingularPath {
        /// First offending sample.
        first_index: usize,
        /// Last offending sample.
        last_index: usize,
        /// Number of offending samples.
        count: usize,
        /// λ of the first offending sample.
        lambda_start: f64,
        /// λ of the last offending sample.
        lambda_end: f64,
        /// Wrist radius at the worst sample.
        worst_wrist_radius: f64,
    },
    /// An interval index or fraction outside the joint path.
    IntervalOutOfRange {
        /// Interval asked for.
        index: usize,
        /// Fraction asked for.
        fraction: f64,
        /// Intervals the path has.
        intervals: usize,
    },
    /// The path itself is invalid.
    Geometry(GeometryError),
}

impl fmt::Display for KinematicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            KinematicsError::BadLink { index, value } => {
                // 1-based, as joints are in every message.
                write!(
                    f,
                    "link {} has length {value}; lengths must be positive and finite",
                    index + 1
                )
            }
            KinematicsError::TooFewLinks { got } => {
                write!(f, "an arm needs at least 2 links, got {got}")
            }
            KinematicsError::TooManyLinks { got, max } => {
                write!(f, "an arm has at most {max} links here, got {got}")
            }
            KinematicsError::BadJointRange {
                joint,
                lower,
                upper,
            } => write!(
                f,
                "joint {} range [{lower}, {upper}] rad: ends must be finite, lower below upper",
                joint + 1
            ),
            KinematicsError::JointLimit {
                joint,
                index,
                lambda,
                value,
                lower,
                upper,
            } => write!(
                f,
                "joint {} leaves its range [{lower}, {upper}] rad at sample {index} \
                 (lambda = {lambda:.4} m): q = {value:.4} rad",
                joint + 1
            ),
            KinematicsError::ArmJson {
                line,
                column,
                message,
            } => write!(f, "invalid arm JSON at line {line}, column {column}: {message}"),
            KinematicsError::SeedNotUsed { links } => write!(
                f,
                "a seed configuration is for redundant arms (more than 3 links); this arm has \
                 {links}, whose closed-form IK takes --branch instead"
            ),
            KinematicsError::PathNeedsThreeLinks { got } => write!(
                f,
                "holding the tool normal to a path fixes x, y and the tool angle, which takes at \
                 least 3 links; the arm has {got}"
            ),
            KinematicsError::NeedsThreeLinks { got } => {
                write!(f, "this needs a 3-link arm, the arm has {got} links")
            }
            KinematicsError::WrongJointCount { expected, got } => {
                write!(f, "expected {expected} joint values, got {got}")
            }
            KinematicsError::NonFinite { what, value } => write!(f, "{what} = {value} is not finite"),
            KinematicsError::OutOfReach {
                wrist_radius,
                min_reach,
                max_reach,
            } => write!(
                f,
                "wrist radius {wrist_radius:.6} m is outside the reach [{min_reach:.6}, {max_reach:.6}] m"
            ),
            KinematicsError::NotConverged {
                method,
                iterations,
                residual,
            } => write!(
                f,
                "{method} IK did not converge: residual {residual:.3e} after {iterations} iterations"
            ),
            KinematicsError::UnreachablePath {
                first_index,
                last_index,
                count,
                lambda_start,
                lambda_end,
                worst_wrist_radius,
                min_reach,
                max_reach,
            } => write!(
                f,
                "path out of reach at {count} samples ({first_index}..={last_index}, \
                 lambda {lambda_start:.4}..{lambda_end:.4} m): wrist radius up to \
                 {worst_wrist_radius:.4} m, reach is [{min_reach:.4}, {max_reach:.4}] m"
            ),
            KinematicsError::SingularPath {
                first_index,
                last_index,
                count,
                lambda_start,
                lambda_end,
                worst_wrist_radius,
            } => write!(
                f,
                "path passes a singularity at {count} samples ({first_index}..={last_index}, \
                 lambda {lambda_start:.4}..{lambda_end:.4} m; wrist radius {worst_wrist_radius:.6} m)"
            ),
            KinematicsError::IntervalOutOfRange {
                index,
                fraction,
                intervals,
            } => write!(
                f,
                "interval {index} at fraction {fraction} is outside the joint path ({intervals} intervals)"
            ),
            KinematicsError::Geometry(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for KinematicsError {}

impl From<GeometryError> for KinematicsError {
    fn from(e: GeometryError) -> Self {
        KinematicsError::Geometry(e)
    }
}
