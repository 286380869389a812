//! Re-checks a plain joint trajectory, in the shape of ROS `trajectory_msgs/JointTrajectory`
//! (joint names and timed points), as a controller would run it: between its points it
//! follows the interpolation a ROS `joint_trajectory_controller` uses, a cubic through
//! positions and velocities, or a quintic where the points also carry accelerations.
//!
//! This is how a trajectory written by another tool (TOPP-RA, MoveIt's time parameterisation,
//! …) is held to the same limits as pacer's own files: a file with no pacer header has no path
//! parameter to re-trace, so only what the points themselves say is checked. These are the limits
//! at and between the points, and times that strictly increase.
//!
//! ```
//! use pacer_solver::joint_trajectory::{check, JointTrajectory};
//! use pacer_solver::validate::ValidateSettings;
//! use pacer_solver::Limits;
//!
//! // One joint along q = sin t at 0.1 s: |q̇| ≤ 1 and |q̈| ≤ 1.
//! let times: Vec<f64> = (0..=40).map(|j| 0.1 * j as f64).collect();
//! let points: Vec<_> = times
//!     .iter()
//!     .map(|t| format!(
//!         r#"{{"time_from_start": {t}, "positions": [{}], "velocities": [{}], "accelerations": [{}]}}"#,
//!         t.sin(), t.cos(), -t.sin()
//!     ))
//!     .collect();
//! let text = format!(r#"{{"joint_names": ["q1"], "points": [{}]}}"#, points.join(","));
//! let trajectory = JointTrajectory::from_json_str(&text)?;
//! let limits = Limits::new(vec![0.9], None, None)?.with_amax(vec![2.0])?;
//! let report = check(&trajectory, &limits, &ValidateSettings::default())?;
//! assert!(!report.passed()); // |q̇| reaches 1 > 0.9 at t = 0
//! assert!((report.velocity_between_points.ratio - 1.0 / 0.9).abs() < 1e-6);
//! # Ok::<(), pacer_solver::SolveError>(())
//! ```

use crate::error::SolveError;
use crate::limits::Limits;
use crate::validate::{exceeds, ValidateSettings};
use serde::{Deserialize, Serialize};

/// A point's time from the start: float seconds (pacer's files), or ROS 2's
/// `{"sec": …, "nanosec": …}`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum TimeFromStart {
    /// Seconds.
    Seconds(f64),
    /// ROS 2 `builtin_interfaces/Duration`.
    Duration {
        /// Whole seconds.
        sec: i64,
        /// Nanoseconds.
        nanosec: u32,
    },
}

impl TimeFromStart {
    /// Seconds.
    pub fn seconds(self) -> f64 {
        match self {
            TimeFromStart::Seconds(s) => s,
            TimeFromStart::Duration { sec, nanosec } => sec as f64 + f64::from(nanosec) * 1e-9,
        }
    }
}

/// One timed point.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct JointPoint {
    /// Time from the start.
    pub time_from_start: TimeFromStart,
    /// Joint positions, rad.
    pub positions: Vec<f64>,
    /// Joint velocities, rad/s.
    #[serde(default)]
    pub velocities: Vec<f64>,
    /// Joint accelerations, rad/s² (empty where the points carry none).
    #[serde(default)]
    pub accelerations: Vec<f64>,
}

/// A joint trajectory: joint names and timed points (other fields of the file are ignored).
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct JointTrajectory {
    /// One name per joint.
    pub joint_names: Vec<String>,
    /// The points, in time order.
    #[serde(deserialize_with = "point_objects")]
    pub points: Vec<JointPoint>,
}

/// What a point of the file is, for the error where one is not an object.
const POINT: &str =
    "a point {\"time_from_start\": …, \"positions\": [...], \"velocities\": [...], …}";

/// The points, each read from an object by its keys: serde alone would read a point written
/// as an array by position.
fn point_objects<'de, D: serde::Deserializer<'de>>(
    deserializer: D,
) -> Result<Vec<JointPoint>, D::Error> {
    pacer_geometry::object_list(deserializer, POINT)
}

impl From<&crate::trajectory::TrajectoryFile> for JointTrajectory {
    /// The points of a pacer file, as a controller reads them.
    fn from(file: &crate::trajectory::TrajectoryFile) -> Self {
        Self {
            joint_names: file.joint_names.clone(),
            points: file
                .points
                .iter()
                .map(|p| JointPoint {
                    time_from_start: TimeFromStart::Seconds(p.time_from_start),
                    positions: p.positions.clone(),
                    velocities: p.velocities.clone(),
                    accelerations: p.accelerations.clone(),
                })
                .collect(),
        }
    }
}

impl JointTrajectory {
    /// Reads the JSON of a joint trajectory.
    ///
    /// # Errors
    /// [`SolveError::File`] with serde's message when the text is not one.
    pub fn from_json_str(text: &str) -> Result<Self, SolveError> {
        pacer_geometry::from_json_object(
            text,
            "an object {\"joint_names\": [...], \"points\": [...]}",
        )
        .map_err(|e| SolveError::File {
            message: format!("not a joint trajectory: {e}"),
        })
    }

    /// How a controller joins the points, which [`check`] follows: quintics where they carry
    /// accelerations (as the first point says), else cubics.
    pub fn interpolation(&self) -> Interpolation {
        match self.points.first() {
            Some(p) if !p.accelerations.is_empty() => Interpolation::Quintic,
            _ => Interpolation::Cubic,
        }
    }

    /// The same points without their accelerations: what a controller that interpolates
    /// cubics through positions and velocities runs.
    pub fn without_accelerations(mut self) -> Self {
        for p in &mut self.points {
            p.accelerations.clear();
        }
        self
    }
}

/// The worst ratio of one kind of limit over time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WorstAt {
    /// Worst |value| / limit.
    pub ratio: f64,
    /// Time where it is attained, seconds.
    pub time: f64,
    /// Joint (0-based) that attains it.
    pub joint: usize,
}

/// How the points are joined.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Interpolation {
    /// Cubic in each joint, through positions and velocities.
    Cubic,
    /// Quintic in each joint, through positions, velocities and accelerations.
    Quintic,
}

impl Interpolation {
    /// The name the CLI and reports use.
    pub fn name(self) -> &'static str {
        match self {
            Interpolation::Cubic => "cubic",
            Interpolation::Quintic => "quintic",
        }
    }
}

impl std::str::FromStr for Interpolation {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "cubic" => Ok(Interpolation::Cubic),
            "quintic" => Ok(Interpolation::Quintic),
            _ => Err(format!(
                "unknown interpolation '{s}' (expected cubic or quintic)"
            )),
        }
    }
}

/// What [`check`] found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointTrajectoryReport {
    /// Joints.
    pub joints: usize,
    /// Points.
    pub points: usize,
    /// How the points are joined.
    pub interpolation: Interpolation,
    /// Worst |q̇_i|/v̄_i over the written points.
    pub velocity_at_points: WorstAt,
    /// Worst |q̇_i|/v̄_i at and between the points, on the interpolation.
    pub velocity_between_points: WorstAt,
    /// Worst |q̈_i|/ā_i over the written points (with acceleration limits, where the points
    /// carry accelerations).
    pub acceleration_at_points: Option<WorstAt>,
    /// Worst |q̈_i|/ā_i at and between the points, on the interpolation (with acceleration
    /// limits).
    pub acceleration_between_points: Option<WorstAt>,
    /// Everything that fails, one line each; empty when the trajectory passes.
    pub failures: Vec<String>,
}

impl JointTrajectoryReport {
    /// Whether the trajectory passes.
    pub fn passed(&self) -> bool {
        self.failures.is_empty()
    }
}

/// One joint on one segment of `h` seconds, as the controller interpolates it: q as a
/// polynomial in the segment's fraction s ∈ [0, 1], the quintic through positions, velocities
/// and accelerations at both ends (`Some` accelerations) or the cubic through positions and
/// velocities. Held as its first three derivatives in s, in ascending powers.
struct Segment {
    d1: Vec<f64>,
    d2: Vec<f64>,
    d3: Vec<f64>,
    h: f64,
}

impl Segment {
    fn new(h: f64, q: [f64; 2], v: [f64; 2], a: Option<[f64; 2]>) -> Self {
        let dq = q[1] - q[0];
        let (m0, m1) = (v[0] * h, v[1] * h);
        let q = match a {
            // q(s) = q0 + m0 s + c s² + d s³.
            None => [
                q[0],
                m0,
                3.0 * dq - 2.0 * m0 - m1,
                -2.0 * dq + m0 + m1,
                0.0,
                0.0,
            ],
            // q(s) = q0 + m0 s + (n0/2) s² + c3 s³ + c4 s⁴ + c5 s⁵.
            Some(a) => {
                let (n0, n1) = (a[0] * h * h, a[1] * h * h);
                [
                    q[0],
                    m0,
                    0.5 * n0,
                    10.0 * dq - 6.0 * m0 - 4.0 * m1 - 1.5 * n0 + 0.5 * n1,
                    -15.0 * dq + 8.0 * m0 + 7.0 * m1 + 1.5 * n0 - n1,
                    6.0 * dq - 3.0 * m0 - 3.0 * m1 - 0.5 * n0 + 0.5 * n1,
                ]
            }
        };
        let d1 = derivative(&q);
        let d2 = derivative(&d1);
        let d3 = derivative(&d2);
        Self { d1, d2, d3, h }
    }

    /// q̇ and q̈ at fraction s.
    fn rates(&self, s: f64) -> (f64, f64) {
        (
            horner(&self.d1, s) / self.h,
            horner(&self.d2, s) / (self.h * self.h),
        )
    }

    /// Where |q̇| and |q̈| are largest on the segment, besides its ends: the zeros of q̈ (the
    /// extremes of q̇) and of the jerk (the extremes of q̈) inside it.
    fn extremes(&self) -> Vec<f64> {
        let mut at = Vec::new();
        roots_inside(&self.d2, &mut at);
        roots_inside(&self.d3, &mut at);
        at
    }
}

/// The derivative of a polynomial in ascending powers (one coefficient fewer; none for a
/// constant).
fn derivative(c: &[f64]) -> Vec<f64> {
    (1..c.len()).map(|i| i as f64 * c[i]).collect()
}

/// p(s) for coefficients in ascending powers.
fn horner(p: &[f64], s: f64) -> f64 {
    p.iter().rev().fold(0.0, |acc, &c| acc * s + c)
}

/// The zeros of p (ascending powers) inside (0, 1), appended to `out`. Between consecutive
/// zeros of p′ (found the same way) p is monotone, and a sign change there is bisected to the
/// last bit (or 2⁻¹⁰⁰ of the piece); a breakpoint where p vanishes is a zero too. A constant p has none (one that is
/// identically zero is the same everywhere, at the ends too).
fn roots_inside(p: &[f64], out: &mut Vec<f64>) {
    let Some(degree) = p.iter().rposition(|&c| c != 0.0).filter(|&d| d > 0) else {
        return;
    };
    let p = &p[..=degree];
    let mut breaks = vec![0.0];
    roots_inside(&derivative(p), &mut breaks);
    breaks.push(1.0);
    breaks.sort_by(f64::total_cmp);
    for w in breaks.windows(2) {
        let (mut lo, mut hi) = (w[0], w[1]);
        let (flo, fhi) = (horner(p, lo), horner(p, hi));
        if flo == 0.0 {
            if lo > 0.0 {
                out.push(lo);
            }
            continue;
        }
        if fhi == 0.0 || flo.signum() == fhi.signum() {
            continue;
        }
        // 2⁻¹⁰⁰ of the piece at most: the last bit of any fraction above 2⁻⁴⁷.
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if horner(p, mid).signum() == flo.signum() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        out.push(0.5 * (lo + hi));
    }
}

/// Checks `trajectory` against `limits` (v̄, and ā where given; boundary speeds do not
/// apply): at its points, and between them on the interpolation, where each joint is a
/// polynomial in time, at the exact extremes of its q̇ and q̈ (the zeros of their
/// derivatives), with `settings.tol` of relative slack; and that its times strictly
/// increase. (`settings.points_per_interval` is for pacer's own files, whose joint path is
/// not a polynomial between its samples.)
///
/// # Errors
/// [`SolveError::File`] for fewer than 2 points, a point whose fields do not hold one value
/// per joint (velocities are needed, accelerations are optional but then on every point), or a
/// value that is not finite; [`SolveError::LimitCount`] for limits of the wrong length.
pub fn check(
    trajectory: &JointTrajectory,
    limits: &Limits,
    settings: &ValidateSettings,
) -> Result<JointTrajectoryReport, SolveError> {
    let nj = trajectory.joint_names.len();
    let points = &trajectory.points;
    let error = |message: String| SolveError::File { message };
    if nj == 0 || points.len() < 2 {
        return Err(error(format!(
            "a joint trajectory needs at least one joint and 2 points; this one has {nj} \
             joint names and {} points",
            points.len()
        )));
    }
    limits.for_joints(nj)?;
    limits.check_positive()?;
    let interpolation = trajectory.interpolation();
    let quintic = interpolation == Interpolation::Quintic;
    for (j, p) in points.iter().enumerate() {
        let fields = [
            ("positions", p.positions.len(), true),
            ("velocities", p.velocities.len(), true),
            ("accelerations", p.accelerations.len(), quintic),
        ];
        for (field, len, needed) in fields {
            if len != if needed { nj } else { 0 } {
                return Err(error(format!(
                    "point {j} has {len} {field}; every point needs {} ({nj} joints{})",
                    if needed { nj } else { 0 },
                    match field {
                        "velocities" => ", and the interpolation needs velocities",
                        "accelerations" => ", as the first point has",
                        _ => "",
                    }
                )));
            }
        }
        let t = p.time_from_start.seconds();
        let values = p
            .positions
            .iter()
            .chain(&p.velocities)
            .chain(&p.accelerations);
        if let Some(v) = std::iter::once(&t).chain(values).find(|v| !v.is_finite()) {
            return Err(error(format!("point {j} has the value {v}")));
        }
    }
    let tol = settings.tol;
    let mut failures = Vec::new();
    let zero = WorstAt {
        ratio: 0.0,
        time: 0.0,
        joint: 0,
    };
    let worse = |w: &mut WorstAt, ratio: f64, time: f64, joint: usize| {
        if ratio > w.ratio || ratio.is_nan() {
            *w = WorstAt { ratio, time, joint };
        }
    };
    let (mut vel_pts, mut acc_pts) = (zero, zero);
    for p in points {
        let t = p.time_from_start.seconds();
        for i in 0..nj {
            worse(&mut vel_pts, p.velocities[i].abs() / limits.vmax[i], t, i);
            if let (Some(amax), true) = (&limits.amax, quintic) {
                worse(&mut acc_pts, p.accelerations[i].abs() / amax[i], t, i);
            }
        }
    }
    let (mut vel, mut acc) = (zero, zero);
    for (j, w) in points.windows(2).enumerate() {
        let (t0, t1) = (
            w[0].time_from_start.seconds(),
            w[1].time_from_start.seconds(),
        );
        let h = t1 - t0;
        if h <= 0.0 {
            failures.push(format!(
                "point times do not strictly increase at index {}",
                j + 1
            ));
            continue;
        }
        for i in 0..nj {
            let q = [w[0].positions[i], w[1].positions[i]];
            let v = [w[0].velocities[i], w[1].velocities[i]];
            let a = quintic.then(|| [w[0].accelerations[i], w[1].accelerations[i]]);
            let segment = Segment::new(h, q, v, a);
            for s in [0.0, 1.0].into_iter().chain(segment.extremes()) {
                let (qd, qdd) = segment.rates(s);
                let t = t0 + s * h;
                worse(&mut vel, qd.abs() / limits.vmax[i], t, i);
                if let Some(amax) = &limits.amax {
                    worse(&mut acc, qdd.abs() / amax[i], t, i);
                }
            }
        }
    }
    let mut judge = |w: &WorstAt, what: &str, limit: &str, place: &str| {
        if exceeds(w.ratio, 1.0 + tol) {
            failures.push(format!(
                "joint {} {what} reaches {:.6} of {limit} {place} (t = {:.6} s)",
                w.joint + 1,
                w.ratio,
                w.time
            ));
        }
    };
    judge(&vel_pts, "velocity", "vmax", "at a point");
    judge(&vel, "velocity", "vmax", "between the points");
    let has_amax = limits.amax.is_some();
    if has_amax && quintic {
        judge(&acc_pts, "acceleration", "amax", "at a point");
    }
    if has_amax {
        judge(&acc, "acceleration", "amax", "between the points");
    }
    Ok(JointTrajectoryReport {
        joints: nj,
        points: points.len(),
        interpolation,
        velocity_at_points: vel_pts,
        velocity_between_points: vel,
        acceleration_at_points: (has_amax && quintic).then_some(acc_pts),
        acceleration_between_points: has_amax.then_some(acc),
        failures,
    })
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

    use super::*;

    /// Points of one joint along q(t), with q̇ and q̈ (the latter only when `quintic`).
    fn along(times: &[f64], q: impl Fn(f64) -> [f64; 3], quintic: bool) -> JointTrajectory {
        JointTrajectory {
            joint_names: vec!["q1".into()],
            points: times
                .iter()
                .map(|&t| {
                    let [p, v, a] = q(t);
                    JointPoint {
                        time_from_start: TimeFromStart::Seconds(t),
                        positions: vec![p],
                        velocities: vec![v],
                        accelerations: if quintic { vec![a] } else { vec![] },
                    }
                })
                .collect(),
        }
    }

    fn limits(vmax: f64, amax: f64) -> Limits {
        Limits::new(vec![vmax], None, None)
            .and_then(|l| l.with_amax(vec![amax]))
            .unwrap()
    }

    #[test]
    fn interpolation_names_read_back() {
        for i in [Interpolation::Cubic, Interpolation::Quintic] {
            assert_eq!(i.name().parse::<Interpolation>(), Ok(i));
        }
        let err = "linear".parse::<Interpolation>().unwrap_err();
        assert!(
            err.contains("'linear'") && err.contains("cubic or quintic"),
            "{err}"
        );
    }

    #[test]
    fn the_interpolations_reproduce_polynomials_of_their_degree() {
        // A quintic and a cubic with arbitrary coefficients, over [0.3, 1.1] s.
        let quintic = [0.4, -1.3, 0.7, 2.1, -0.9, 0.35];
        let cubic = [0.4, -1.3, 0.7, 2.1, 0.0, 0.0];
        let eval = |c: &[f64; 6], t: f64| {
            let p = c.iter().rev().fold(0.0, |acc, &ci| acc * t + ci);
            let v = (1..6).rev().fold(0.0, |acc, i| acc * t + i as f64 * c[i]);
            let a = (2..6)
                .rev()
                .fold(0.0, |acc, i| acc * t + (i * (i - 1)) as f64 * c[i]);
            [p, v, a]
        };
        let (t0, t1) = (0.3, 1.1);
        for (c, with_acc) in [(quintic, true), (cubic, false)] {
            let [q0, v0, a0] = eval(&c, t0);
            let [q1, v1, a1] = eval(&c, t1);
            for j in 0..=10 {
                let s = f64::from(j) / 10.0;
                let segment =
                    Segment::new(t1 - t0, [q0, q1], [v0, v1], with_acc.then_some([a0, a1]));
                let (v, a) = segment.rates(s);
                let [_, ve, ae] = eval(&c, t0 + s * (t1 - t0));
                assert!(
                    (v - ve).abs() < 1e-12 && (a - ae).abs() < 1e-11,
                    "{s}: {v} {ve} {a} {ae}"
                );
            }
        }
    }

    #[test]
    fn a_sine_peaking_between_the_points_is_found_there() {
        // q = sin(t + 0.05): |q̇| and |q̈| peak at 1 between points 0.1 s apart.
        let times: Vec<f64> = (0..=40).map(|j| 0.1 * f64::from(j)).collect();
        let sine = |t: f64| [(t + 0.05).sin(), (t + 0.05).cos(), -(t + 0.05).sin()];
        let report = check(
            &along(&times, sine, true),
            &limits(0.5, 0.8),
            &ValidateSettings::default(),
        )
        .unwrap();
        assert_eq!(report.interpolation, Interpolation::Quintic);
        let v = report.velocity_between_points;
        assert!((v.ratio - 2.0).abs() < 2e-5, "{v:?}");
        assert!(
            (v.time - (std::f64::consts::PI - 0.05)).abs() < 0.01,
            "{v:?}"
        );
        let a = report.acceleration_between_points.unwrap();
        assert!((a.ratio - 1.25).abs() < 2e-5, "{a:?}");
        // At the points alone the peaks are missed.
        assert!(report.velocity_at_points.ratio < 2.0 - 1e-5);
        assert_eq!(report.failures.len(), 4, "{:?}", report.failures);
        // Within the limits it passes; the cubic through the same points finds the same
        // velocity peak.
        let calm = check(
            &along(&times, sine, false),
            &limits(1.001, 1.1),
            &ValidateSettings::default(),
        )
        .unwrap();
        assert_eq!(calm.interpolation, Interpolation::Cubic);
        assert!(calm.passed(), "{:?}", calm.failures);
        assert!((calm.velocity_between_points.ratio - 1.0 / 1.001).abs() < 1e-4);
        assert_eq!(calm.acceleration_at_points, None);
    }

    #[test]
    fn a_jump_of_the_acceleration_inside_a_segment_breaks_the_limit_there() {
        // q̈ = +1 up to t = 0.5, −1 after: exact points at 0, 1 hold |q̈| ≤ 1, the quintic
        // between them cannot. In closed form it is q̈ = 1 + 3t − 15t² + 10t³, which peaks at
        // t = 1/2 − √15/10 with 1.161895, found there exactly (16 evenly spaced points
        // found it to their spacing of 1/17).
        let q = |t: f64| {
            if t <= 0.5 {
                [0.5 * t * t, t, 1.0]
            } else {
                let u = t - 0.5;
                [0.125 + 0.5 * u - 0.5 * u * u, 0.5 - u, -1.0]
            }
        };
        let report = check(
            &along(&[0.0, 1.0], q, true),
            &limits(10.0, 1.0),
            &ValidateSettings::default(),
        )
        .unwrap();
        assert_eq!(report.acceleration_at_points.unwrap().ratio, 1.0);
        let peak = report.acceleration_between_points.unwrap();
        let t = 0.5 - 15f64.sqrt() / 10.0;
        let closed = 1.0 + 3.0 * t - 15.0 * t * t + 10.0 * t * t * t;
        assert!((peak.ratio - closed).abs() < 1e-12, "{peak:?} {closed}");
        // q̈ is odd about the middle: −1.161895 at 1 − t, where the bisection left it larger.
        assert!(
            (peak.time - t).abs() < 1e-9 || (peak.time - (1.0 - t)).abs() < 1e-9,
            "{peak:?} {t}"
        );
        assert!(!report.passed());
    }

    #[test]
    fn a_peak_between_the_points_that_sampling_would_miss_is_found_exactly() {
        // From rest to rest, 0.5 rad in 1 s: the cubic's q̇ = 3s(1 − s) peaks at 0.75 in the
        // middle, and q̈ = 3 − 6s is largest at the ends. 16 evenly spaced points inside
        // found 0.747405 (their nearest is 1/34 from the middle), so a limit of 0.7485 broken
        // by 0.2 % there passed the 1e-3 tolerance; the exact peak fails it.
        let rest = |q: f64| [q, 0.0, 0.0];
        let trajectory = JointTrajectory {
            joint_names: vec!["q1".into()],
            ..along(&[0.0, 1.0], |t| rest(0.5 * t), false)
        };
        let report = check(
            &trajectory,
            &limits(0.7485, 3.0),
            &ValidateSettings::default(),
        )
        .unwrap();
        let v = report.velocity_between_points;
        assert!((v.ratio - 0.75 / 0.7485).abs() < 1e-15, "{v:?}");
        assert_eq!(v.time, 0.5);
        let a = report.acceleration_between_points.unwrap();
        assert!((a.ratio - 1.0).abs() < 1e-15, "{a:?}");
        assert_eq!(
            report.failures,
            vec!["joint 1 velocity reaches 1.002004 of vmax between the points (t = 0.500000 s)"]
        );
    }

    #[test]
    fn the_worst_rates_are_those_of_a_dense_look_at_random_segments() {
        // Random cubic and quintic segments: the largest |q̇| and |q̈| that the check reports
        // are those of 2001 evenly spaced points, each refined by a ternary search around
        // the largest of them, to 1e-12.
        let mut seeded = crate::seeded::Seeded::new(0x51ab_7e11_0c3d_9a27);
        for case in 0..400 {
            let mut u = |lo: f64, hi: f64| seeded.uniform(lo, hi);
            let h = u(0.05, 2.0);
            let (q, v) = ([u(-1.0, 1.0), u(-1.0, 1.0)], [u(-2.0, 2.0), u(-2.0, 2.0)]);
            let a = (case % 2 == 0).then(|| [u(-5.0, 5.0), u(-5.0, 5.0)]);
            let segment = Segment::new(h, q, v, a);
            let (mut vel, mut acc) = (0.0_f64, 0.0_f64);
            for s in [0.0, 1.0].into_iter().chain(segment.extremes()) {
                let (qd, qdd) = segment.rates(s);
                (vel, acc) = (vel.max(qd.abs()), acc.max(qdd.abs()));
            }
            let rate = |s: f64, which: usize| {
                let (qd, qdd) = segment.rates(s.clamp(0.0, 1.0));
                [qd, qdd][which].abs()
            };
            for (which, exact) in [(0, vel), (1, acc)] {
                let step = 1.0 / 2000.0;
                let best = (0..=2000)
                    .map(|j| f64::from(j) * step)
                    .max_by(|&x, &y| rate(x, which).total_cmp(&rate(y, which)))
                    .unwrap();
                let (mut lo, mut hi) = (best - step, best + step);
                for _ in 0..200 {
                    let (l, r) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
                    if rate(l, which) < rate(r, which) {
                        lo = l;
                    } else {
                        hi = r;
                    }
                }
                let dense = rate(best, which).max(rate(0.5 * (lo + hi), which));
                assert!(
                    (exact - dense).abs() <= 1e-12 * dense,
                    "case {case}: {exact} against {dense}"
                );
            }
        }
    }

    #[test]
    fn zeros_inside_the_unit_interval_are_found_to_the_last_bits() {
        // (s − 0.2)(s − 0.5)(s − 0.9)(s − 1.7): three zeros inside, one outside.
        let p = [0.153, -1.331, 3.45, -3.3, 1.0];
        let mut at = Vec::new();
        roots_inside(&p, &mut at);
        at.sort_by(f64::total_cmp);
        assert_eq!(at.len(), 3, "{at:?}");
        for (found, zero) in at.iter().zip([0.2, 0.5, 0.9]) {
            assert!((found - zero).abs() < 1e-14, "{at:?}");
        }
        // s(s − 0.5): the zero at the end is not inside. A linear polynomial, a constant
        // and an identically zero one.
        let mut at = Vec::new();
        roots_inside(&[0.0, -0.5, 1.0], &mut at);
        assert_eq!(at, vec![0.5]);
        at.clear();
        roots_inside(&[-0.3, 1.0], &mut at);
        roots_inside(&[2.0], &mut at);
        roots_inside(&[0.0, 0.0], &mut at);
        assert!(at.len() == 1 && (at[0] - 0.3).abs() < 1e-15, "{at:?}");
    }

    #[test]
    fn malformed_points_are_errors_and_times_that_go_back_are_failures() {
        let sine = |t: f64| [t.sin(), t.cos(), -t.sin()];
        let good = along(&[0.0, 0.1, 0.2], sine, true);
        let settings = ValidateSettings::default();
        let message = |t: &JointTrajectory| {
            check(t, &limits(2.0, 2.0), &settings)
                .unwrap_err()
                .to_string()
        };
        let mut bad = good.clone();
        bad.points[1].accelerations.clear();
        assert!(message(&bad).contains("point 1 has 0 accelerations; every point needs 1"));
        let mut bad = good.clone();
        bad.points[2].velocities.clear();
        assert!(message(&bad).contains("point 2 has 0 velocities"));
        let mut bad = good.clone();
        bad.points[0].positions[0] = f64::NAN;
        assert!(message(&bad).contains("point 0 has the value NaN"));
        let mut bad = good.clone();
        bad.points.truncate(1);
        assert!(message(&bad).contains("2 points"));
        assert!(matches!(
            check(&good, &Limits::uniform(2, 1.0).unwrap(), &settings),
            Err(SolveError::LimitCount {
                expected: 1,
                got: 2
            })
        ));
        let mut back = good;
        back.points[2].time_from_start = TimeFromStart::Seconds(0.05);
        let report = check(&back, &limits(2.0, 2.0), &settings).unwrap();
        assert_eq!(
            report.failures,
            vec!["point times do not strictly increase at index 2".to_string()]
        );
    }

    #[test]
    fn ros_2_durations_are_read_as_seconds() {
        let text = r#"{"joint_names": ["a"], "points": [
            {"time_from_start": {"sec": 0, "nanosec": 0}, "positions": [0.0], "velocities": [0.0]},
            {"time_from_start": {"sec": 1, "nanosec": 500000000}, "positions": [0.75], "velocities": [1.0]}
        ], "header": {"frame_id": ""}}"#;
        let t = JointTrajectory::from_json_str(text).unwrap();
        assert_eq!(t.points[1].time_from_start.seconds(), 1.5);
        let e = JointTrajectory::from_json_str(r#"{"points": []}"#).unwrap_err();
        assert!(e.to_string().contains("missing field `joint_names`"), "{e}");
    }

    #[test]
    fn a_point_is_an_object_and_the_file_one_too() {
        // serde alone reads [t, positions, velocities] as a point by position.
        let text = r#"{"joint_names": ["a"], "points": [
            {"time_from_start": 0, "positions": [0.0]},
            [1.0, [0.5], [0.0]]]}"#;
        let e = JointTrajectory::from_json_str(text)
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 3"), "{e}");
        assert!(
            e.contains("invalid type: sequence, expected a point {\"time_from_start\""),
            "{e}"
        );
        let e = JointTrajectory::from_json_str(r#"[["a"], []]"#).unwrap_err();
        assert!(
            e.to_string()
                .contains("line 1, column 1: invalid type: sequence, expected an object"),
            "{e}"
        );
    }
}
