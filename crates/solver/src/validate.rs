//! Re-checks a trajectory file on its own, independently of the solver that wrote it.

use crate::error::SolveError;
use crate::limits::Limits;
use crate::profile::Worst;
use crate::trajectory::{KnotSample, Samples, TrajectoryFile};
use pacer_geometry::Representation;
use pacer_kinematics::{JointPath, Joints, MAX_JOINTS};
use serde::{Deserialize, Serialize};

/// Settings of [`validate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValidateSettings {
    /// Relative amount by which a limit may be exceeded before the file fails. Default 1e-3.
    pub tol: f64,
    /// Points per interval, besides its ends, at which the joint path of a pacer file is
    /// re-sampled. Default 16. (A plain joint trajectory is a polynomial between its points, and
    /// [`crate::joint_trajectory::check`] finds its extremes exactly instead.)
    pub points_per_interval: usize,
}

impl Default for ValidateSettings {
    fn default() -> Self {
        Self {
            tol: 1e-3,
            points_per_interval: 16,
        }
    }
}

/// What [`validate`] found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ValidationReport {
    /// Worst |q̇_i|/v̄_i over the written time points.
    pub velocity_at_points: Worst,
    /// Worst |q̇_i|/v̄_i re-sampled at and between the samples.
    pub velocity_between_samples: Worst,
    /// Worst |q̈_i|/ā_i over the written time points (with acceleration limits).
    pub acceleration_at_points: Option<Worst>,
    /// Worst |q̈_i|/ā_i re-sampled at and between the samples (with acceleration limits).
    pub acceleration_between_samples: Option<Worst>,
    /// Largest gap between a written position and the samples' joint path at that time, rad.
    pub position_mismatch: f64,
    /// Largest gap between a written velocity and q′λ̇ from the samples at that time, rad/s.
    pub velocity_mismatch: f64,
    /// Largest gap between a written acceleration and q′λ̈ + q″λ̇² at that time, rad/s², where
    /// q″ is known between samples: with the path re-traced, or on the course method (q″ is
    /// the interval's). At a knot of the curve, where q″ jumps, either side's value agrees.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub acceleration_mismatch: Option<f64>,
    /// Largest relative gap between a sample time and Σ 2Δλ/(λ̇_k + λ̇_{k+1}).
    pub time_mismatch: f64,
    /// Worst |q_i(t_b) − q_i(t_a)|/(v̄_i·(t_b − t_a)) between consecutive samples and between
    /// consecutive written points: a joint within its velocity limit cannot move farther, so
    /// above 1 a position jumps (by a whole turn, say) where the velocities do not show it.
    #[serde(default)]
    pub position_steps: f64,
    /// Largest relative excess of the tool-tip chord between samples over Δλ (FK of q_k): the
    /// tip cannot travel farther than the path's arc length. A chord fails when it passes Δλ
    /// by more than 1e-9·Δλ plus 1e-12 of the arm's reach (the rounding of λ and of the tip
    /// positions, which on fine grids is more than 1e-9 of Δλ).
    pub chord_excess: f64,
    /// Largest gap between the samples (λ_k, q_k) and the re-traced path's, when the path was
    /// given.
    pub pose_mismatch: Option<f64>,
    /// Largest amount by which a sample's or written point's q leaves its joint range, rad,
    /// when the header's arm has joint limits.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint_limit_excess: Option<f64>,
    /// Everything that fails, one line each; empty when the file passes.
    pub failures: Vec<String>,
}

impl ValidationReport {
    /// Whether the file passes.
    pub fn passed(&self) -> bool {
        self.failures.is_empty()
    }
}

/// (q, q′, q″) at one λ.
type JointSample = (Joints, Joints, Joints);

/// Relative excess of a tool-tip chord over Δλ that fails the file.
const CHORD_RELATIVE: f64 = 1e-9;

/// Absolute slack on each chord, as a fraction of the arm's reach: λ and the tip positions
/// are rounded at about 1e-15 of their size, which on a grid of 10⁵ samples is already 1e-9 of
/// Δλ.
const CHORD_ROUNDING: f64 = 1e-12;

/// How far (as a fraction of its interval) a written point may sit from a knot and take
/// either side's q″: the rounding of mapping the point's time back to λ.
const KNOT_FRACTION_SLACK: f64 = 1e-9;

/// The larger of two values, NaN (which never passes) kept.
fn larger_of(w: f64, r: f64) -> f64 {
    if exceeds(r, w) {
        r
    } else {
        w
    }
}

/// `value` above `limit`, or NaN (which never passes).
pub(crate) fn exceeds(value: f64, limit: f64) -> bool {
    value.is_nan() || value > limit
}

/// The joint path between samples k and k+1 at fraction s: (q, q′, q″). With the path
/// re-traced, its exact IK; from the file's samples alone, for smooth files a cubic Hermite of
/// q (slopes q′) and of q′ (slopes q″) on each piece between the samples and the knots the
/// file lists (where q″ jumps: each piece takes its own side's q″ at its ends), and for
/// discrete files q linear with the interval's q′ and q″. At s = 1 the interval's own
/// left limit.
fn joint_at(
    file: &TrajectoryFile,
    path: Option<&JointPath>,
    k: usize,
    s: f64,
) -> Result<JointSample, SolveError> {
    if let Some(path) = path {
        let st = path.state_in_interval_toward(k, s, s.clamp(1e-9, 1.0 - 1e-9))?;
        return Ok((st.q, st.dq, st.d2q));
    }
    let sm = &file.samples;
    let h = sm.lambda[k + 1] - sm.lambda[k];
    let nj = sm.q[k].len();
    let row = |v: &[f64]| Joints::from_fn(nj, |i| v[i]);
    Ok(match file.header.representation {
        Representation::Discrete => (
            Joints::from_fn(nj, |i| sm.q[k][i] + s * h * sm.dq_dlambda[k][i]),
            row(&sm.dq_dlambda[k]),
            row(&sm.d2q_dlambda2[k]),
        ),
        Representation::Smooth => {
            let (left, right) = model_piece(sm, k, s);
            let hp = right.lambda - left.lambda;
            let sp = ((sm.lambda[k] + s * h - left.lambda) / hp).clamp(0.0, 1.0);
            let cubic = |f0: f64, d0: f64, f1: f64, d1: f64| {
                let (m0, m1) = (d0 * hp, d1 * hp);
                let c = 3.0 * (f1 - f0) - 2.0 * m0 - m1;
                let d = 2.0 * (f0 - f1) + m0 + m1;
                let value = f0 + sp * (m0 + sp * (c + sp * d));
                let slope = (m0 + sp * (2.0 * c + 3.0 * d * sp)) / hp;
                (value, slope)
            };
            let mut out = (Joints::zeros(nj), Joints::zeros(nj), Joints::zeros(nj));
            for i in 0..nj {
                out.0[i] = cubic(left.q[i], left.dq[i], right.q[i], right.dq[i]).0;
                (out.1[i], out.2[i]) = cubic(left.dq[i], left.d2q[i], right.dq[i], right.d2q[i]);
            }
            out
        }
    })
}

/// One end of a piece of the samples-only model: λ, and q, q′ and the piece's own side of q″
/// there.
struct PieceEnd<'a> {
    lambda: f64,
    q: &'a [f64],
    dq: &'a [f64],
    d2q: &'a [f64],
}

/// The piece of interval k (between its samples and the listed knots inside it) that holds
/// fraction s: a knot's own λ opens the piece after it, and s = 1 is the last piece's end.
fn model_piece(sm: &Samples, k: usize, s: f64) -> (PieceEnd<'_>, PieceEnd<'_>) {
    let from = sm.knots.partition_point(|kn| kn.interval < k);
    let to = sm.knots.partition_point(|kn| kn.interval <= k);
    let mut inside = &sm.knots[from..to];
    let h = sm.lambda[k + 1] - sm.lambda[k];
    // A knot on sample k + 1 gives that end its q″ from before the knot.
    let on_end = inside
        .last()
        .filter(|kn| kn.lambda >= sm.lambda[k + 1] - KNOT_FRACTION_SLACK * h);
    if on_end.is_some() {
        inside = &inside[..inside.len() - 1];
    }
    let at = sm.lambda[k] + s * h;
    let j = if s >= 1.0 {
        inside.len()
    } else {
        inside.partition_point(|kn| kn.lambda <= at)
    };
    let left = match j {
        0 => PieceEnd {
            lambda: sm.lambda[k],
            q: &sm.q[k],
            dq: &sm.dq_dlambda[k],
            d2q: &sm.d2q_dlambda2[k],
        },
        _ => knot_end(&inside[j - 1], true),
    };
    let right = match inside.get(j) {
        Some(kn) => knot_end(kn, false),
        None => PieceEnd {
            lambda: sm.lambda[k + 1],
            q: &sm.q[k + 1],
            dq: &sm.dq_dlambda[k + 1],
            d2q: on_end.map_or(&sm.d2q_dlambda2[k + 1], |kn| &kn.d2q_before),
        },
    };
    (left, right)
}

/// A knot as the end of the piece before it (`after` false) or after it.
fn knot_end(kn: &KnotSample, after: bool) -> PieceEnd<'_> {
    PieceEnd {
        lambda: kn.lambda,
        q: &kn.q,
        dq: &kn.dq_dlambda,
        d2q: if after { &kn.d2q_after } else { &kn.d2q_before },
    }
}

/// Whether the samples block's knots are in order, each inside the interval it names (or on
/// its end sample), with a value per joint: `Err` names the first that is not.
fn check_knots(sm: &Samples, nj: usize) -> Result<(), SolveError> {
    let n = sm.lambda.len();
    for (j, kn) in sm.knots.iter().enumerate() {
        let k = kn.interval;
        let in_order = j == 0 || {
            let prev = &sm.knots[j - 1];
            (prev.interval, prev.lambda) < (k, kn.lambda)
        };
        let inside = k + 1 < n && kn.lambda > sm.lambda[k] && kn.lambda <= sm.lambda[k + 1];
        let sizes = [
            kn.q.len(),
            kn.dq_dlambda.len(),
            kn.d2q_before.len(),
            kn.d2q_after.len(),
        ];
        let finite = [&kn.q, &kn.dq_dlambda, &kn.d2q_before, &kn.d2q_after]
            .iter()
            .all(|v| v.iter().all(|x| x.is_finite()));
        if !(in_order && inside && finite && sizes.iter().all(|&m| m == nj)) {
            return Err(SolveError::File {
                message: format!(
                    "samples knot {j} (interval {k}, lambda {}) must lie in its interval after \
                     the knot before it, with {nj} finite values per joint field",
                    kn.lambda
                ),
            });
        }
    }
    Ok(())
}

/// Re-checks `file` against `limits`: joint velocities and accelerations at the written points
/// and re-sampled between the samples (constant λ̈ per interval), agreement of positions,
/// velocities and time stamps with the samples, strictly increasing time, and the tool-tip
/// travel against the arc length. With `path` (the file's path re-traced on the same grid,
/// see [`JointPath`]) the samples' q are checked against the path's IK and the re-sampling
/// uses the exact joint path; without it, a model built from the samples alone.
///
/// # Errors
/// [`SolveError::File`] for a file whose arrays do not fit together or a `path` on another
/// grid; [`SolveError::LimitCount`] for limits of the wrong length.
pub fn validate(
    file: &TrajectoryFile,
    path: Option<&JointPath>,
    limits: &Limits,
    settings: &ValidateSettings,
) -> Result<ValidationReport, SolveError> {
    let sm = &file.samples;
    let n = sm.lambda.len();
    let nj = file.header.arm.links.len();
    if !(3..=MAX_JOINTS).contains(&nj) || file.joint_names.len() != nj {
        return Err(SolveError::File {
            message: format!(
                "the header's arm has {nj} links and the file {} joint names; both must be one \
                 count in 3..={MAX_JOINTS}",
                file.joint_names.len()
            ),
        });
    }
    limits.for_joints(nj)?;
    limits.check_positive()?;
    if let Some(ranges) = &file.header.arm.joint_limits {
        if ranges.len() != nj {
            return Err(SolveError::File {
                message: format!(
                    "the header's arm has {} joint ranges for {nj} joints",
                    ranges.len()
                ),
            });
        }
    }
    let sizes = [
        sm.q.len(),
        sm.dq_dlambda.len(),
        sm.d2q_dlambda2.len(),
        sm.lambda_dot.len(),
        sm.time.len(),
    ];
    if n < 2 || sizes.iter().any(|&m| m != n) {
        return Err(SolveError::File {
            message: format!("samples arrays have lengths {n} and {sizes:?}; all must match (≥ 2)"),
        });
    }
    if let Some(k) =
        (0..n).find(|&k| !sm.lambda[k].is_finite() || (k > 0 && sm.lambda[k] <= sm.lambda[k - 1]))
    {
        return Err(SolveError::File {
            message: format!(
                "samples lambda must be finite and strictly increasing; sample {k} is {}",
                sm.lambda[k]
            ),
        });
    }
    if let Some(k) = (0..n).find(|&k| {
        sm.q[k].len() != nj || sm.dq_dlambda[k].len() != nj || sm.d2q_dlambda2[k].len() != nj
    }) {
        return Err(SolveError::File {
            message: format!("sample {k} does not have {nj} values per joint field"),
        });
    }
    check_knots(sm, nj)?;
    if let Some(p) = file.points.iter().find(|p| {
        p.positions.len() != nj || p.velocities.len() != nj || p.accelerations.len() != nj
    }) {
        return Err(SolveError::File {
            message: format!(
                "point at t = {} does not have {nj} values per field",
                p.time_from_start
            ),
        });
    }
    let tol = settings.tol;
    let mut failures = Vec::new();
    let mut pose_mismatch: f64 = 0.0;
    if let Some(path) = path {
        let states = path.states();
        if states.len() != n {
            return Err(SolveError::File {
                message: format!(
                    "the re-traced path has {} samples, the file {n}",
                    states.len()
                ),
            });
        }
        for (k, st) in states.iter().enumerate() {
            let dl = (st.lambda - sm.lambda[k]).abs();
            let dq = (0..nj)
                .map(|i| (st.q[i] - sm.q[k][i]).abs())
                .fold(0.0, f64::max);
            pose_mismatch = pose_mismatch.max(dl).max(dq);
        }
        if exceeds(pose_mismatch, 1e-9) {
            failures.push(format!(
                "samples differ from the path's inverse kinematics by up to {pose_mismatch:.2e}"
            ));
        }
        // The path is re-traced at the samples' own λ, so their ends are checked against
        // the span the header says they cover.
        let span = file.header.span;
        let (first, last) = (sm.lambda[0], sm.lambda[n - 1]);
        let off_span = (first - span.start).abs().max((last - span.end).abs());
        if exceeds(off_span, 1e-9 * span.end.abs().max(1.0)) {
            failures.push(format!(
                "the samples run over lambda {first}:{last}, the header's span is {}:{}",
                span.start, span.end
            ));
        }
    }
    let zero = Worst {
        ratio: 0.0,
        lambda: 0.0,
        joint: 0,
    };
    let worse = |w: &mut Worst, ratio: f64, lambda: f64, joint: usize| {
        if ratio > w.ratio || ratio.is_nan() {
            *w = Worst {
                ratio,
                lambda,
                joint,
            };
        }
    };
    // Time.
    for (what, times) in [
        ("sample", sm.time.clone()),
        (
            "point",
            file.points
                .iter()
                .map(|p| p.time_from_start)
                .collect::<Vec<_>>(),
        ),
    ] {
        if let Some(j) = times.windows(2).position(|w| w[1].is_nan() || w[1] <= w[0]) {
            failures.push(format!(
                "{what} times do not strictly increase at index {}",
                j + 1
            ));
        }
    }
    let mut time_mismatch: f64 = 0.0;
    let mut t = 0.0;
    for k in 0..n - 1 {
        let h = sm.lambda[k + 1] - sm.lambda[k];
        t += 2.0 * h / (sm.lambda_dot[k] + sm.lambda_dot[k + 1]);
        time_mismatch = time_mismatch.max((t - sm.time[k + 1]).abs() / t.max(1e-300));
    }
    if exceeds(time_mismatch, 1e-9) {
        failures.push(format!(
            "sample times differ from 2Δλ/(λ̇_k + λ̇_k+1) by {time_mismatch:.2e}"
        ));
    }
    // Limits between samples.
    let (mut vel, mut acc) = (zero, zero);
    for k in 0..n - 1 {
        let h = sm.lambda[k + 1] - sm.lambda[k];
        let (b0, b1) = (sm.lambda_dot[k].powi(2), sm.lambda_dot[k + 1].powi(2));
        let a = (b1 - b0) / (2.0 * h);
        let m = settings.points_per_interval + 1;
        for j in 0..=m {
            let s = j as f64 / m as f64;
            let (_, dq, d2q) = joint_at(file, path, k, s)?;
            let b = (b0 + s * (b1 - b0)).max(0.0);
            let at = sm.lambda[k] + s * h;
            for i in 0..nj {
                worse(&mut vel, dq[i].abs() * b.sqrt() / limits.vmax[i], at, i);
                if let Some(amax) = &limits.amax {
                    worse(&mut acc, (dq[i] * a + d2q[i] * b).abs() / amax[i], at, i);
                }
            }
        }
    }
    // The written points: limits, and agreement with the samples at their times.
    let (mut vel_pts, mut acc_pts) = (zero, zero);
    let (mut position_mismatch, mut velocity_mismatch): (f64, f64) = (0.0, 0.0);
    // From the samples alone, a smooth file's q″ between samples is a model blind to the
    // jumps at the knots: its accelerations are not compared.
    let known_d2q = path.is_some() || file.header.representation == Representation::Discrete;
    let (mut acceleration_mismatch, mut acceleration_scale): (f64, f64) = (0.0, 0.0);
    for p in &file.points {
        let k = (sm
            .time
            .partition_point(|&tk| tk <= p.time_from_start)
            .max(1)
            - 1)
        .min(n - 2);
        let tau = p.time_from_start - sm.time[k];
        let h = sm.lambda[k + 1] - sm.lambda[k];
        let (b0, b1) = (sm.lambda_dot[k].powi(2), sm.lambda_dot[k + 1].powi(2));
        let a = (b1 - b0) / (2.0 * h);
        let lambda = (sm.lambda[k] + sm.lambda_dot[k] * tau + 0.5 * a * tau * tau)
            .clamp(sm.lambda[k], sm.lambda[k + 1]);
        let speed = (sm.lambda_dot[k] + a * tau).max(0.0);
        let s = ((lambda - sm.lambda[k]) / h).clamp(0.0, 1.0);
        let (q, dq, d2q) = joint_at(file, path, k, s)?;
        if known_d2q {
            let gap = |d2q: &Joints| {
                (0..nj)
                    .map(|i| (p.accelerations[i] - (dq[i] * a + d2q[i] * speed * speed)).abs())
                    .fold(0.0, larger_of)
            };
            let mut worst = gap(&d2q);
            // A point on a knot (to the rounding of its time) may take either side's q″.
            let knots = path.map_or(&[][..], |path| path.knots_in(k));
            for knot in knots {
                if (knot.fraction - s).abs() <= KNOT_FRACTION_SLACK {
                    worst = worst.min(gap(&knot.before.d2q)).min(gap(&knot.after.d2q));
                }
            }
            acceleration_mismatch = larger_of(acceleration_mismatch, worst);
            acceleration_scale = p
                .accelerations
                .iter()
                .fold(acceleration_scale, |m, v| m.max(v.abs()));
        }
        for i in 0..nj {
            position_mismatch = position_mismatch.max((p.positions[i] - q[i]).abs());
            velocity_mismatch = velocity_mismatch.max((p.velocities[i] - dq[i] * speed).abs());
            worse(
                &mut vel_pts,
                p.velocities[i].abs() / limits.vmax[i],
                lambda,
                i,
            );
            if let Some(amax) = &limits.amax {
                worse(&mut acc_pts, p.accelerations[i].abs() / amax[i], lambda, i);
            }
        }
    }
    if exceeds(position_mismatch, 1e-4) {
        failures.push(format!(
            "positions differ from the samples' joint path by up to {position_mismatch:.2e} rad"
        ));
    }
    let vscale = limits.vmax.iter().fold(0.0, |a: f64, &v| a.max(v));
    let velocity_off = exceeds(velocity_mismatch, tol * vscale);
    if velocity_off {
        failures.push(format!(
            "velocities differ from q′λ̇ by up to {velocity_mismatch:.2e} rad/s"
        ));
    }
    // Against the acceleration limit where there is one, else the largest written value.
    let ascale = limits.amax.as_ref().map_or(acceleration_scale, |amax| {
        amax.iter().fold(0.0, |m, &v| m.max(v))
    });
    let acceleration_off = exceeds(acceleration_mismatch, tol * ascale);
    if acceleration_off {
        failures.push(format!(
            "accelerations differ from q′λ̈ + q″λ̇² by up to {acceleration_mismatch:.2e} rad/s²"
        ));
    }
    // Positions against the velocity limit: |Δq_i| ≤ v̄_i Δt wherever |q̇_i| ≤ v̄_i. The
    // largest ratio, NaN (which never passes) included.
    let step_ratio = |(ta, qa): (f64, &[f64]), (tb, qb): (f64, &[f64])| {
        (0..nj)
            .map(|i| (qb[i] - qa[i]).abs() / (limits.vmax[i] * (tb - ta)))
            .fold(0.0, larger_of)
    };
    let sample_steps = sm
        .time
        .windows(2)
        .zip(sm.q.windows(2))
        .map(|(t, q)| step_ratio((t[0], &q[0]), (t[1], &q[1])));
    let point_steps = file.points.windows(2).map(|w| {
        step_ratio(
            (w[0].time_from_start, &w[0].positions),
            (w[1].time_from_start, &w[1].positions),
        )
    });
    let position_steps = sample_steps.chain(point_steps).fold(0.0, larger_of);
    if exceeds(position_steps, 1.0 + tol) {
        failures.push(format!(
            "positions move between consecutive samples or points {position_steps:.4} × as far as \
             the velocity limit allows (a jump the velocities do not show)"
        ));
    }
    // Tool tip against the arc length.
    let links = &file.header.arm.links;
    let tip = |q: &[f64]| {
        let (mut phi, mut p) = (0.0, [0.0, 0.0]);
        for (qi, l) in q.iter().zip(links) {
            phi += qi;
            p = [p[0] + l * phi.cos(), p[1] + l * phi.sin()];
        }
        p
    };
    let rounding = CHORD_ROUNDING * links.iter().map(|l| l.abs()).sum::<f64>();
    let (mut chord_excess, mut chord_fails): (f64, bool) = (0.0, false);
    for k in 0..n - 1 {
        let (a, b) = (tip(&sm.q[k]), tip(&sm.q[k + 1]));
        let chord = (b[0] - a[0]).hypot(b[1] - a[1]);
        let step = sm.lambda[k + 1] - sm.lambda[k];
        chord_excess = chord_excess.max(chord / step - 1.0);
        chord_fails |= exceeds(chord - step, CHORD_RELATIVE * step + rounding);
    }
    if chord_fails {
        failures.push(format!(
            "the tool tip travels {chord_excess:.2e} farther than the arc length between samples"
        ));
    }
    // Joint position limits, at the samples and the written points.
    let joint_limit_excess = file.header.arm.joint_limits.as_ref().map(|ranges| {
        let excess = |q: &[f64]| {
            q.iter()
                .zip(ranges)
                .map(|(v, r)| r.excess(*v))
                .fold(0.0, f64::max)
        };
        sm.q.iter()
            .map(|q| excess(q))
            .chain(file.points.iter().map(|p| excess(&p.positions)))
            .fold(0.0, f64::max)
    });
    if let Some(excess) = joint_limit_excess {
        if exceeds(excess, 1e-9) {
            failures.push(format!(
                "joint positions leave their ranges by up to {excess:.2e} rad"
            ));
        }
    }
    let accel = limits
        .amax
        .as_ref()
        .map(|_| (acc_pts, acc, acceleration_off));
    for (quantity, pair) in [
        ("velocity", Some((vel_pts, vel, velocity_off))),
        ("acceleration", accel),
    ] {
        let Some((at_points, between, points_off)) = pair else {
            continue;
        };
        let (points_fail, between_fail) = (
            exceeds(at_points.ratio, 1.0 + tol),
            exceeds(between.ratio, 1.0 + tol),
        );
        let message = |w: &Worst, place: &str| {
            format!(
                "joint {quantity} {place}: {:.4} × the limit on joint {} at lambda = {:.4} m",
                w.ratio,
                w.joint + 1,
                w.lambda
            )
        };
        if points_fail {
            let mut m = message(&at_points, "at the points");
            if !between_fail && !points_off {
                // Points that agree with the joint path, and a re-check from the samples' q′
                // and q″ that holds: the path has a feature the grid does not resolve.
                m.push_str(
                    " (the re-check from the samples holds: the joint path changes there faster \
                     than the samples resolve; use more samples)",
                );
            }
            failures.push(m);
        }
        if between_fail {
            failures.push(message(&between, "between samples"));
        }
    }
    Ok(ValidationReport {
        velocity_at_points: vel_pts,
        velocity_between_samples: vel,
        acceleration_at_points: limits.amax.as_ref().map(|_| acc_pts),
        acceleration_between_samples: limits.amax.as_ref().map(|_| acc),
        position_mismatch,
        velocity_mismatch,
        acceleration_mismatch: known_d2q.then_some(acceleration_mismatch),
        time_mismatch,
        position_steps,
        chord_excess,
        pose_mismatch: path.map(|_| pose_mismatch),
        joint_limit_excess,
        failures,
    })
}
