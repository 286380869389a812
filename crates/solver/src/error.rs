//! Errors of the solver crate.

use pacer_kinematics::KinematicsError;
use std::fmt;

/// What a limit must be to pose a problem: a zero limit is allowed, and is infeasible wherever
/// the path moves its joint.
pub const LIMIT_VALUES: &str = "finite and not negative";

/// What a limit must be to check a trajectory against.
pub const CHECKED_LIMIT_VALUES: &str = "positive and finite to check a trajectory against";

/// Everything that can go wrong when posing or solving a profile problem.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum SolveError {
    /// A velocity or acceleration limit that is negative or not finite, or zero where a
    /// positive one is needed (to check a trajectory against).
    BadLimit {
        /// Joint index (0-based).
        joint: usize,
        /// The value given.
        value: f64,
        /// `"velocity"` or `"acceleration"`.
        which: &'static str,
        /// What the limit must be: [`LIMIT_VALUES`] or [`CHECKED_LIMIT_VALUES`].
        need: &'static str,
    },
    /// A zero acceleration limit on a path that does not start at rest: the joint would have
    /// to keep its starting velocity all along, which pacer does not solve for.
    ZeroAccelerationInMotion {
        /// Joint index (0-based).
        joint: usize,
    },
    /// Limits given for a different number of joints than the arm has.
    LimitCount {
        /// Joints of the arm.
        expected: usize,
        /// Limits given.
        got: usize,
    },
    /// Acceleration limits given for a different number of joints than the velocity limits.
    AccelerationLimitCount {
        /// Velocity limits.
        velocity: usize,
        /// Acceleration limits given.
        acceleration: usize,
    },
    /// A boundary path speed that is negative or not finite.
    BadBoundarySpeed {
        /// `"start"` or `"end"`.
        which: &'static str,
        /// The value given.
        value: f64,
    },
    /// No profile satisfies the limits; `lambda` is where feasibility is first lost.
    Infeasible {
        /// Sample index.
        index: usize,
        /// λ of that sample, metres.
        lambda: f64,
        /// Why.
        reason: String,
    },
    /// The profile stops (λ̇ = 0 at both ends of an interval) and never arrives.
    Stalls {
        /// Interval index.
        index: usize,
        /// λ at its start.
        lambda: f64,
    },
    /// `reachability`'s greedy forward pass comes to rest at both ends of an interval where the
    /// controllable sets allow speed: it rode their tops into rows that couple b_k and b_{k+1}
    /// with the same sign, where a lower speed before would have kept moving. The rows may
    /// still have a profile that arrives (`socp-min-time` and `barrier-min-time` look for
    /// the optimum).
    GreedyStalls {
        /// Interval index.
        index: usize,
        /// λ at its start.
        lambda: f64,
    },
    /// The velocity limits allow a path speed above [`crate::MAX_PATH_SPEED`] at a sample:
    /// its square, b = λ̇², leaves the range the stage LPs and the solvers handle (limits in the
    /// wrong units, most likely).
    SpeedOutOfRange {
        /// Sample index.
        index: usize,
        /// λ of that sample, metres.
        lambda: f64,
        /// The pointwise bound min_i v̄_i/|q′_i| there, m/s.
        bound: f64,
    },
    /// The joint path turns so fast between two samples that [`crate::MAX_EXACT_STATES`]
    /// exact joint states do not cut it into sub-pieces on which the cubic model of q′ holds
    /// (within ten times [`crate::MODEL_ERROR`]): a cusp of the path, say, where the tool
    /// normal swings round within micrometres of λ.
    Unresolved {
        /// Index of the interval's first sample.
        index: usize,
        /// λ where the unresolved piece starts, metres.
        from: f64,
        /// λ where it ends, metres.
        to: f64,
        /// The exact states it was allowed.
        states: usize,
    },
    /// Clarabel ended without a usable solution.
    Solver {
        /// Strategy that ran it.
        strategy: &'static str,
        /// Clarabel's status.
        status: String,
        /// Iterations run.
        iterations: u32,
    },
    /// A native solver ended without a usable solution (no strictly feasible start, or no
    /// convergence within its step limit).
    Native {
        /// Strategy that ran it.
        strategy: &'static str,
        /// What happened.
        message: String,
    },
    /// A strategy returned a number of speeds that is not the number of samples.
    SpeedCount {
        /// Strategy.
        strategy: String,
        /// Samples.
        expected: usize,
        /// Speeds returned.
        got: usize,
    },
    /// A strategy returned a speed that is negative or not finite.
    BadSpeed {
        /// Strategy.
        strategy: String,
        /// Sample index.
        index: usize,
        /// The speed, m/s.
        value: f64,
    },
    /// A `qp-smooth` weight that is negative or not finite.
    BadSmoothWeight {
        /// The weight given, s/(m/s²)².
        value: f64,
    },
    /// A `qp-smooth` time budget that is negative or not finite.
    BadSmoothBudget {
        /// The budget given, a share of the minimum time.
        value: f64,
    },
    /// Clarabel refused the problem data or settings.
    Setup {
        /// Strategy.
        strategy: &'static str,
        /// What Clarabel said.
        message: String,
    },
    /// A time step that is not positive and finite, or too small for the duration.
    BadTimeStep {
        /// The step given, seconds.
        value: f64,
        /// The profile's duration, seconds.
        duration: f64,
    },
    /// A solver problem file (see [`crate::replay`]) that cannot be written or read.
    ProblemFile {
        /// The file.
        path: std::path::PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A solver problem was asked of a strategy that hands Clarabel no single problem.
    NoSolverProblem {
        /// The strategy.
        strategy: &'static str,
    },
    /// A trajectory file that cannot be read.
    File {
        /// What is wrong.
        message: String,
    },
    /// Evaluating the joint path failed.
    Kinematics(KinematicsError),
}

impl fmt::Display for SolveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SolveError::BadLimit {
                joint,
                value,
                which,
                need,
            } => write!(
                f,
                "{which} limit of joint {} is {value}; limits must be {need}",
                joint + 1
            ),
            SolveError::ZeroAccelerationInMotion { joint } => write!(
                f,
                "acceleration limit of joint {} is 0 and the path does not start at rest: the \
                 joint would have to keep its starting velocity all along, which pacer does not \
                 solve for (start at rest, or give the joint a positive limit)",
                joint + 1
            ),
            SolveError::LimitCount { expected, got } => {
                write!(f, "{got} limits given for an arm with {expected} joints")
            }
            SolveError::AccelerationLimitCount {
                velocity,
                acceleration,
            } => write!(
                f,
                "{acceleration} acceleration limits given with {velocity} velocity limits \
                 (one of each per joint)"
            ),
            SolveError::BadBoundarySpeed { which, value } => write!(
                f,
                "{which} speed {value} must be finite and not negative"
            ),
            SolveError::Infeasible {
                index,
                lambda,
                reason,
            } => write!(f, "infeasible at sample {index} (lambda = {lambda:.6} m): {reason}"),
            SolveError::Stalls { index, lambda } => write!(
                f,
                "profile stops in interval {index} (lambda = {lambda:.6} m): zero speed at both ends"
            ),
            SolveError::GreedyStalls { index, lambda } => write!(
                f,
                "reachability's greedy pass stops at rest in interval {index} (lambda = \
                 {lambda:.6} m), where the controllable sets allow speed: it meets rows that \
                 couple b_k and b_(k+1) with the same sign; socp-min-time and barrier-min-time \
                 solve the same rows to the optimum"
            ),
            SolveError::SpeedOutOfRange {
                index,
                lambda,
                bound,
            } => write!(
                f,
                "the velocity limits allow a path speed of {bound:.3e} m/s at sample {index} \
                 (lambda = {lambda:.6} m), above the {:.0e} m/s pacer solves for (are the \
                 limits in rad/s?)",
                crate::MAX_PATH_SPEED
            ),
            SolveError::Unresolved {
                index,
                from,
                to,
                states,
            } => write!(
                f,
                "the joint path turns too fast between samples {index} and {} (lambda = \
                 {from:.6} to {to:.6} m) for {states} exact joint states to model it (does \
                 the path have a cusp there?)",
                index + 1
            ),
            SolveError::Solver {
                strategy,
                status,
                iterations,
            } => write!(f, "{strategy}: Clarabel ended with {status} after {iterations} iterations"),
            SolveError::Native { strategy, message } => write!(f, "{strategy}: {message}"),
            SolveError::SpeedCount {
                strategy,
                expected,
                got,
            } => write!(f, "{strategy} returned {got} speeds for {expected} samples"),
            SolveError::BadSpeed {
                strategy,
                index,
                value,
            } => write!(
                f,
                "{strategy} returned the speed {value} m/s at sample {index}; speeds must be \
                 finite and not negative"
            ),
            SolveError::BadSmoothWeight { value } => write!(
                f,
                "qp-smooth: smoothness weight {value} must be finite and non-negative"
            ),
            SolveError::BadSmoothBudget { value } => write!(
                f,
                "qp-smooth: time budget {value} must be finite and non-negative"
            ),
            SolveError::Setup { strategy, message } => {
                write!(f, "{strategy}: Clarabel rejected the problem: {message}")
            }
            SolveError::BadTimeStep { value, duration } => {
                // Durations of years and more in powers of ten, not in dozens of digits.
                let duration = if *duration < 1e7 {
                    format!("{duration:.3}")
                } else {
                    format!("{duration:.3e}")
                };
                write!(
                    f,
                    "time step {value} s is not usable for a {duration} s trajectory \
                     (positive, and at most {} points)",
                    crate::trajectory::MAX_POINTS
                )
            }
            SolveError::ProblemFile { path, message } => {
                write!(f, "solver problem file {}: {message}", path.display())
            }
            SolveError::NoSolverProblem { strategy } => write!(
                f,
                "{strategy} hands Clarabel no single problem to save; lp-whole, socp-min-time \
                 and qp-smooth do"
            ),
            SolveError::File { message } => write!(f, "trajectory file: {message}"),
            SolveError::Kinematics(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for SolveError {}

impl From<KinematicsError> for SolveError {
    fn from(e: KinematicsError) -> Self {
        SolveError::Kinematics(e)
    }
}
