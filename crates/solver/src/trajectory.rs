//! The `pacer-trajectory/1` file: a profile sampled in time, shaped like ROS
//! `trajectory_msgs/JointTrajectory`, with pacer's per-sample view and a header.

use crate::error::SolveError;
use crate::limits::Limits;
use crate::problem::Problem;
use crate::profile::{LimitCheck, Profile, SolveStatus};
use pacer_geometry::{Representation, Side, Smoothing, Span};
use pacer_kinematics::{Branch, JointPath, JointRange, JointState, KnotState};
use serde::{Deserialize, Serialize};

/// The format tag written into every file.
pub const FORMAT: &str = "pacer-trajectory/1";

/// Most time points a file may hold (a guard against a tiny `dt` on a slow profile).
pub const MAX_POINTS: usize = 10_000_000;

/// A trajectory file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrajectoryFile {
    /// Always [`FORMAT`].
    pub format: String,
    /// What produced it.
    pub header: Header,
    /// `joint1`, `joint2`, …
    pub joint_names: Vec<String>,
    /// Time samples every `dt` and the end point, or (with [`PointTimes::Samples`]) every
    /// sample's time and even steps of at most `dt` between them.
    pub points: Vec<TrajectoryPoint>,
    /// The path-parameter view, one entry per grid sample.
    pub samples: Samples,
}

/// Provenance and results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// Always [`FORMAT`] (also at the top level).
    pub format: String,
    /// Link lengths, metres.
    pub arm: ArmHeader,
    /// Limits the profile was computed for.
    pub limits: Limits,
    /// IK branch.
    pub branch: Branch,
    /// Side of the tool normal.
    pub normal: Side,
    /// Path representation.
    pub representation: Representation,
    /// Strategy name.
    pub strategy: String,
    /// Whether the strategy is meant to hold the limits over whole intervals; `false` for the
    /// pointwise bounds (`ratio`, `lp-per-sample`), whose violation between samples is in
    /// `velocity_check`.
    pub executable: bool,
    /// Where the path came from (a file name, or a description).
    pub path_source: String,
    /// Range of λ covered, metres.
    pub span: Span,
    /// Grid samples.
    pub sample_count: usize,
    /// Total time, seconds.
    pub duration: f64,
    /// Time step of `points`, seconds (the largest step, with [`PointTimes::Samples`]).
    pub dt: f64,
    /// Where the points fall in time; files written before this field are
    /// [`PointTimes::Uniform`].
    #[serde(default)]
    pub point_times: PointTimes,
    /// How the profile was obtained.
    pub status: SolveStatus,
    /// Solver iterations, where a solver ran.
    pub iterations: Option<u64>,
    /// Wall time of the strategy, seconds.
    pub runtime_s: f64,
    /// Worst |q̇_i|/v̄_i at and between the samples.
    pub velocity_check: LimitCheck,
    /// Anything a reader should know (for example why the span ends where it does).
    pub notes: Vec<String>,
    /// How the path points were smoothed before the fit (`--smoothing`), if they were.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub smoothing: Option<Smoothing>,
    /// The validator's report on this file ([`crate::validate::validate`]), when it was run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub validation: Option<crate::validate::ValidationReport>,
}

/// The arm of a header.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ArmHeader {
    /// Link lengths, metres.
    pub links: Vec<f64>,
    /// Joint position limits, radians, when the arm has them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint_limits: Option<Vec<JointRange>>,
    /// For a redundant arm (more than 3 links): the first configuration of the path, from which
    /// the minimum-norm flow was traced (a re-trace seeded with it gives the same path).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<Vec<f64>>,
}

/// One time sample, as in ROS `JointTrajectoryPoint` (time as float seconds).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrajectoryPoint {
    /// Seconds from the start.
    pub time_from_start: f64,
    /// q, rad.
    pub positions: Vec<f64>,
    /// q̇, rad/s.
    pub velocities: Vec<f64>,
    /// q̈, rad/s².
    pub accelerations: Vec<f64>,
}

/// The per-sample view.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Samples {
    /// λ_k, metres.
    pub lambda: Vec<f64>,
    /// q_k, rad, one value per joint.
    pub q: Vec<Vec<f64>>,
    /// q′_k, rad/m.
    pub dq_dlambda: Vec<Vec<f64>>,
    /// q″_k, rad/m².
    pub d2q_dlambda2: Vec<Vec<f64>>,
    /// Pointwise bound min_i v̄_i/|q′_i|, m/s.
    pub bound: Vec<f64>,
    /// Joint (1-based) that sets the bound.
    pub active_joint: Vec<usize>,
    /// λ̇_k, m/s.
    pub lambda_dot: Vec<f64>,
    /// λ̈ of the interval starting at k, m/s².
    pub lambda_ddot: Vec<f64>,
    /// t_k, seconds.
    pub time: Vec<f64>,
    /// The knots of the curve strictly inside the span, where q″ jumps, with both sides'
    /// values (smooth representation, and for a redundant arm the sharp turns of its flow too;
    /// none for the course method): what a model of the joint path from the samples alone
    /// needs to split intervals there. Files written without it read as having none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub knots: Vec<KnotSample>,
}

/// A knot of the curve in a file's samples block.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KnotSample {
    /// Interval k holding the knot (λ_k < λ ≤ λ_{k+1}; λ = λ_{k+1} for a knot on a sample).
    pub interval: usize,
    /// λ of the knot, metres.
    pub lambda: f64,
    /// q there, rad.
    pub q: Vec<f64>,
    /// q′ there, rad/m (continuous across the knot).
    pub dq_dlambda: Vec<f64>,
    /// q″ from before the knot, rad/m².
    pub d2q_before: Vec<f64>,
    /// q″ from after it, rad/m² (a sample on the knot carries this one).
    pub d2q_after: Vec<f64>,
}

/// Where a file's points fall in time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PointTimes {
    /// Every `dt` seconds from 0, and the end.
    #[default]
    Uniform,
    /// Every sample's time, where λ̈ and q″ may jump, every time the path crosses a knot of
    /// the curve inside an interval (where q″ jumps; on grids too coarse to put a sample on
    /// each knot), and between two of these even steps of at most `dt`. A controller that
    /// interpolates the points with cubics through positions and velocities then never spans a
    /// jump of q̈, and holds ā up to its interpolation error, which falls with `dt` (see the
    /// README, "what a controller runs between the points"). A point on a sample or a knot
    /// carries the accelerations of the segment it opens: the interval that starts there, the
    /// piece of the curve after the knot.
    Samples,
}

impl std::str::FromStr for PointTimes {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "uniform" => Ok(PointTimes::Uniform),
            "samples" => Ok(PointTimes::Samples),
            _ => Err(format!(
                "unknown point times '{s}' (expected uniform or samples)"
            )),
        }
    }
}

/// What the caller says about the run, for the header.
#[derive(Debug, Clone, PartialEq)]
pub struct RunInfo {
    /// Where the path came from.
    pub path_source: String,
    /// Time step of `points`, seconds.
    pub dt: f64,
    /// Where the points fall in time.
    pub point_times: PointTimes,
    /// Whether the strategy is executable ([`crate::Strategy::executable`]).
    pub executable: bool,
    /// Notes for the header.
    pub notes: Vec<String>,
}

/// Samples `profile` every `info.dt` seconds (plus the end point), or at the times
/// `info.point_times` asks for, and assembles the file. Inside interval k λ̈ is constant:
/// λ(τ) = λ_k + λ̇_k τ + ½ λ̈_k τ², and q, q̇ = q′λ̇, q̈ = q′λ̈ + q″λ̇² come from the joint
/// path at that λ (at a sample, with the values of the interval that starts there).
///
/// # Errors
/// [`SolveError::BadTimeStep`] for a `dt` that is not positive and finite or that would give
/// more than [`MAX_POINTS`] points; kinematics errors from evaluating the joint path.
pub fn build(
    problem: &Problem<'_>,
    profile: &Profile,
    info: &RunInfo,
) -> Result<TrajectoryFile, SolveError> {
    let path = problem.path();
    let dt = info.dt;
    if !(dt.is_finite() && dt > 0.0) || profile.duration / dt > MAX_POINTS as f64 {
        return Err(SolveError::BadTimeStep {
            value: dt,
            duration: profile.duration,
        });
    }
    let times = match info.point_times {
        PointTimes::Uniform => uniform_times(profile.duration, dt)
            .into_iter()
            .map(PointTime::At)
            .collect(),
        PointTimes::Samples => sample_times(path, profile, dt),
    };
    if times.len() > MAX_POINTS {
        return Err(SolveError::BadTimeStep {
            value: dt,
            duration: profile.duration,
        });
    }
    let points = times
        .iter()
        .map(|&t| match t {
            PointTime::At(t) => point_at(path, profile, t),
            PointTime::Knot { time, knot } => Ok(knot_point(profile, knot, time)),
        })
        .collect::<Result<Vec<_>, _>>()?;
    let states = path.states();
    let header = Header {
        format: FORMAT.to_string(),
        arm: ArmHeader {
            links: path.arm().links().to_vec(),
            joint_limits: path.arm().joint_limits().map(<[JointRange]>::to_vec),
            seed: path.is_redundant().then(|| states[0].q.to_vec()),
        },
        limits: problem.limits().clone(),
        branch: path.branch(),
        normal: path.side(),
        representation: path.representation(),
        strategy: profile.strategy.clone(),
        executable: info.executable,
        path_source: info.path_source.clone(),
        span: path.span(),
        sample_count: states.len(),
        duration: profile.duration,
        dt,
        point_times: info.point_times,
        status: profile.status,
        iterations: profile.iterations,
        runtime_s: profile.runtime_s,
        velocity_check: profile.check,
        notes: info.notes.iter().chain(&profile.notes).cloned().collect(),
        smoothing: path.curve().and_then(|c| c.smoothing()),
        validation: None,
    };
    Ok(TrajectoryFile {
        format: FORMAT.to_string(),
        header,
        joint_names: (1..=path.joints()).map(|i| format!("joint{i}")).collect(),
        points,
        samples: Samples {
            lambda: profile.lambda.clone(),
            q: states.iter().map(|s| s.q.to_vec()).collect(),
            dq_dlambda: states.iter().map(|s| s.dq.to_vec()).collect(),
            d2q_dlambda2: states.iter().map(|s| s.d2q.to_vec()).collect(),
            bound: (0..states.len()).map(|k| problem.bound(k)).collect(),
            active_joint: problem.active_joints().iter().map(|j| j + 1).collect(),
            lambda_dot: profile.lambda_dot.clone(),
            lambda_ddot: profile.lambda_ddot.clone(),
            time: profile.time.clone(),
            knots: path
                .knots()
                .iter()
                .map(|knot| KnotSample {
                    interval: knot.interval,
                    lambda: knot.after.lambda,
                    q: knot.after.q.to_vec(),
                    dq_dlambda: knot.after.dq.to_vec(),
                    d2q_before: knot.before.d2q.to_vec(),
                    d2q_after: knot.after.d2q.to_vec(),
                })
                .collect(),
        },
    })
}

/// 0, `dt`, 2`dt`, … and the end, `duration` (which replaces a last step within 1e-9 of it).
fn uniform_times(duration: f64, dt: f64) -> Vec<f64> {
    let count = (duration / dt).floor() as usize;
    let mut times: Vec<f64> = (0..=count).map(|j| j as f64 * dt).collect();
    if duration - times[times.len() - 1] > 1e-9 * dt {
        times.push(duration);
    } else if let Some(last) = times.last_mut() {
        *last = duration;
    }
    times
}

/// Shortest time between a knot's point and the samples or knots around it, as a fraction of
/// the interval's time: closer, the knot is taken to be on them.
const KNOT_TIME_GAP: f64 = 1e-6;

/// When a trajectory point falls.
#[derive(Debug, Clone, Copy)]
enum PointTime<'a> {
    /// At this time of the profile.
    At(f64),
    /// Where the profile crosses a knot of the curve inside an interval, at this time.
    Knot { time: f64, knot: &'a KnotState },
}

impl PointTime<'_> {
    /// The point's time.
    fn time(&self) -> f64 {
        match *self {
            PointTime::At(t) | PointTime::Knot { time: t, .. } => t,
        }
    }
}

/// Every sample time and every time the profile crosses a knot of the curve inside an
/// interval (both places where q̈ may jump), and between two of them the fewest even steps of
/// at most `dt`.
fn sample_times<'a>(path: &'a JointPath, profile: &Profile, dt: f64) -> Vec<PointTime<'a>> {
    let (time, lambda, speed) = (&profile.time, &profile.lambda, &profile.lambda_dot);
    let mut times = Vec::new();
    let mut breaks: Vec<PointTime<'a>> = Vec::new();
    for k in 0..time.len() - 1 {
        breaks.clear();
        breaks.push(PointTime::At(time[k]));
        let (b0, b1) = (speed[k] * speed[k], speed[k + 1] * speed[k + 1]);
        // Knots at the samples themselves (to rounding) are there already: a break a rounding
        // away from another would leave a segment too short to interpolate.
        let gap = KNOT_TIME_GAP * (time[k + 1] - time[k]);
        for knot in path.knots_in(k) {
            // λ̈ is constant over the interval, so b is linear in λ and the time to a point
            // Δ into it is 2Δ/(λ̇_k + λ̇ there).
            let delta = knot.fraction * (lambda[k + 1] - lambda[k]);
            let there = (b0 + knot.fraction * (b1 - b0)).max(0.0).sqrt();
            let t = time[k] + 2.0 * delta / (speed[k] + there);
            if t > breaks[breaks.len() - 1].time() + gap && t < time[k + 1] - gap {
                breaks.push(PointTime::Knot { time: t, knot });
            }
        }
        breaks.push(PointTime::At(time[k + 1]));
        for w in breaks.windows(2) {
            let (from, to) = (w[0].time(), w[1].time());
            let span = to - from;
            let steps = (span / dt).ceil().max(1.0) as usize;
            times.push(w[0]);
            times.extend((1..steps).map(|j| PointTime::At(from + span * j as f64 / steps as f64)));
        }
    }
    times.extend(time.last().map(|&t| PointTime::At(t)));
    times
}

/// The point where the profile crosses `knot`, at `time`: the knot's state from the piece of
/// the curve that follows it, where q″ jumps, as at the samples (the segment that starts here
/// is the one that piece shapes). Evaluating the curve at the λ that `time` maps back to
/// would take either side, by rounding.
fn knot_point(profile: &Profile, knot: &KnotState, time: f64) -> TrajectoryPoint {
    let k = knot.interval;
    let (b0, b1) = (
        profile.lambda_dot[k].powi(2),
        profile.lambda_dot[k + 1].powi(2),
    );
    let speed = (b0 + knot.fraction * (b1 - b0)).max(0.0).sqrt();
    joint_point(&knot.after, time, speed, profile.lambda_ddot[k])
}

/// The point at `time` of a path state passed at path speed `speed` with λ̈ = `a`.
fn joint_point(state: &JointState, time: f64, speed: f64, a: f64) -> TrajectoryPoint {
    // `+ 0.0` writes a zero as 0.0, not as the -0.0 that q′·0 gives where q′ < 0 (at rest).
    TrajectoryPoint {
        time_from_start: time,
        positions: state.q.to_vec(),
        velocities: state.dq.iter().map(|d| d * speed + 0.0).collect(),
        accelerations: (0..state.dq.len())
            .map(|i| state.dq[i] * a + state.d2q[i] * speed * speed + 0.0)
            .collect(),
    }
}

/// The joint state at time `t` of the constant-λ̈ interpolation of `profile`.
fn point_at(path: &JointPath, profile: &Profile, t: f64) -> Result<TrajectoryPoint, SolveError> {
    let n = profile.time.len();
    let k = (profile.time.partition_point(|&tk| tk <= t).max(1) - 1).min(n - 2);
    let tau = (t - profile.time[k]).max(0.0);
    let (l0, l1) = (profile.lambda[k], profile.lambda[k + 1]);
    let a = profile.lambda_ddot[k];
    let v0 = profile.lambda_dot[k];
    let lambda = (l0 + v0 * tau + 0.5 * a * tau * tau).clamp(l0, l1);
    let speed = (v0 + a * tau).max(0.0);
    let state = path.state_in_interval(k, ((lambda - l0) / (l1 - l0)).clamp(0.0, 1.0))?;
    Ok(joint_point(&state, t, speed, a))
}

impl TrajectoryFile {
    /// Parses a trajectory file.
    ///
    /// # Errors
    /// [`SolveError::File`] for malformed JSON, a wrong shape or an unknown format.
    pub fn from_json_str(text: &str) -> Result<Self, SolveError> {
        let file: TrajectoryFile =
            pacer_geometry::from_json_object(text, &format!("a {FORMAT} object")).map_err(|e| {
                SolveError::File {
                    message: e.to_string(),
                }
            })?;
        if file.format != FORMAT {
            return Err(SolveError::File {
                message: format!("format '{}' is not {FORMAT}", file.format),
            });
        }
        Ok(file)
    }

    /// The file as pretty JSON.
    ///
    /// # Errors
    /// [`SolveError::File`] if serialisation fails (it does not for finite data).
    pub fn to_json_string(&self) -> Result<String, SolveError> {
        serde_json::to_string_pretty(self).map_err(|e| SolveError::File {
            message: e.to_string(),
        })
    }
}
