//! Joint paths of redundant arms (more than 3 links): the minimum-norm flow.
//!
//! The task (x, y, θ) has three coordinates and the arm n > 3 joints, so the path does not fix
//! q. pacer resolves it the way a rate controller would: q follows the minimum-norm flow
//! q′ = J⁺x′ with J⁺ = Jᵀ(JJᵀ)⁻¹, from a first configuration found by Levenberg–Marquardt.
//! The flow is integrated by RK4 with step-doubling error control, in steps of at most
//! [`STEP_FRACTION`] of the reach, split at the curve's knots; where the control has to shrink
//! the steps the flow turns sharply, and those points become cuts of the path (knots whose two
//! sides are the same state), so that the rows of a profile problem see the turn. Every
//! sample is projected back onto its exact pose by Newton steps along J⁺ (range space only, so
//! the null-space motion stays the flow's). q″ is the exact derivative of the flow:
//!
//! q″ = J⁺(x″ − J̇q′) + (I − J⁺J) J̇ᵀ y,  y = (JJᵀ)⁻¹x′  (so q′ = Jᵀy),
//!
//! from differentiating q′ = Jᵀ(JJᵀ)⁻¹x′ along the path.

use super::faults::Fault;
use super::JointState;
use crate::analytic::Branch;
use crate::arm::{PlanarArm, Pose};
use crate::error::KinematicsError;
use crate::iterative::{self, IterativeMethod, IterativeSettings};
use crate::joints::{Joints, MAX_JOINTS};
use pacer_geometry::{PathSample, Side, SmoothPath, Vec2};

/// Largest RK4 step of the flow, as a fraction of the arm's reach.
pub(super) const STEP_FRACTION: f64 = 1e-3;

/// Newton projection onto a pose: residual tolerance (m and rad) and iteration cap.
const PROJECTION_TOLERANCE: f64 = 1e-13;
const PROJECTION_ITERATIONS: usize = 10;

/// A Cholesky pivot of JJᵀ below this fraction of its largest diagonal entry: singular.
const SINGULAR_PIVOT: f64 = 1e-10;

/// Link directions, Jacobian columns and the tip and wrist of the arm at one q.
struct Frame {
    n: usize,
    /// (cos φ_k, sin φ_k).
    dirs: [Vec2; MAX_JOINTS],
    /// Column i of J: (−(p − o_i)_y, (p − o_i)_x, 1).
    cols: [[f64; 3]; MAX_JOINTS],
    tip: Vec2,
    wrist_radius: f64,
}

impl Frame {
    fn new(links: &[f64], q: &Joints) -> Self {
        let n = q.len();
        let mut dirs = [[0.0; 2]; MAX_JOINTS];
        let mut origins = [[0.0; 2]; MAX_JOINTS];
        let (mut phi, mut p) = (0.0, [0.0, 0.0]);
        for k in 0..n {
            origins[k] = p;
            phi += q[k];
            dirs[k] = [phi.cos(), phi.sin()];
            p = [p[0] + links[k] * dirs[k][0], p[1] + links[k] * dirs[k][1]];
        }
        let mut cols = [[0.0; 3]; MAX_JOINTS];
        for i in 0..n {
            cols[i] = [-(p[1] - origins[i][1]), p[0] - origins[i][0], 1.0];
        }
        let wrist = origins[n - 1];
        Self {
            n,
            dirs,
            cols,
            tip: p,
            wrist_radius: wrist[0].hypot(wrist[1]),
        }
    }

    /// The Cholesky factor of JJᵀ, `None` where J loses rank.
    fn gram(&self) -> Option<Gram> {
        let mut a = [[0.0; 3]; 3];
        for c in &self.cols[..self.n] {
            for r in 0..3 {
                for s in 0..3 {
                    a[r][s] += c[r] * c[s];
                }
            }
        }
        let scale = a[0][0].max(a[1][1]).max(a[2][2]);
        let mut l = [[0.0; 3]; 3];
        for j in 0..3 {
            let mut d = a[j][j];
            for k in 0..j {
                d -= l[j][k] * l[j][k];
            }
            if d.is_nan() || d <= SINGULAR_PIVOT * scale {
                return None;
            }
            l[j][j] = d.sqrt();
            for i in j + 1..3 {
                let mut v = a[i][j];
                for k in 0..j {
                    v -= l[i][k] * l[j][k];
                }
                l[i][j] = v / l[j][j];
            }
        }
        Some(Gram { l })
    }

    /// Jᵀ y.
    fn transpose_times(&self, y: [f64; 3]) -> Joints {
        Joints::from_fn(self.n, |i| {
            let c = self.cols[i];
            c[0] * y[0] + c[1] * y[1] + c[2] * y[2]
        })
    }

    /// J v.
    fn times(&self, v: &[f64]) -> [f64; 3] {
        let mut out = [0.0; 3];
        for (c, vi) in self.cols[..self.n].iter().zip(v) {
            for r in 0..3 {
                out[r] += c[r] * vi;
            }
        }
        out
    }

    /// The minimum-norm solution J⁺v = Jᵀ(JJᵀ)⁻¹v, and y = (JJᵀ)⁻¹v.
    fn min_norm(&self, gram: &Gram, v: [f64; 3]) -> (Joints, [f64; 3]) {
        let y = gram.solve(v);
        (self.transpose_times(y), y)
    }
}

/// Cholesky factor L of JJᵀ = LLᵀ.
struct Gram {
    l: [[f64; 3]; 3],
}

impl Gram {
    fn solve(&self, b: [f64; 3]) -> [f64; 3] {
        let l = &self.l;
        let mut z = [0.0; 3];
        for i in 0..3 {
            let mut v = b[i];
            for k in 0..i {
                v -= l[i][k] * z[k];
            }
            z[i] = v / l[i][i];
        }
        let mut x = [0.0; 3];
        for i in (0..3).rev() {
            let mut v = z[i];
            for k in i + 1..3 {
                v -= l[k][i] * x[k];
            }
            x[i] = v / l[i][i];
        }
        x
    }
}

/// The flow's rate q′ = J⁺x′ at q for the task rate x′ = (t_x, t_y, κ).
fn rate(links: &[f64], q: &Joints, x1: [f64; 3]) -> Result<Joints, Fault> {
    let f = Frame::new(links, q);
    let gram = f.gram().ok_or(Fault::Singular(f.wrist_radius))?;
    Ok(f.min_norm(&gram, x1).0)
}

/// The joint state at q on the path sample `g`: q′ and q″ of the minimum-norm flow.
fn state(arm: &PlanarArm, q: Joints, g: &PathSample, side: Side) -> Result<JointState, Fault> {
    let links = arm.links();
    let f = Frame::new(links, &q);
    let (min_reach, max_reach) = arm.wrist_reach();
    if !(min_reach..=max_reach).contains(&f.wrist_radius) {
        return Err(Fault::OutOfReach(f.wrist_radius));
    }
    let gram = f.gram().ok_or(Fault::Singular(f.wrist_radius))?;
    let x1 = [g.tangent[0], g.tangent[1], g.curvature];
    let (dq, y) = f.min_norm(&gram, x1);
    // J̇ = dJ/dλ: column i is (−Σ_{k≥i} l_k φ′_k cos φ_k, −Σ_{k≥i} l_k φ′_k sin φ_k, 0).
    let n = f.n;
    let mut rates = [0.0; MAX_JOINTS];
    let mut phi_rate = 0.0;
    for k in 0..n {
        phi_rate += dq[k];
        rates[k] = phi_rate;
    }
    let mut jdot = [[0.0; 2]; MAX_JOINTS];
    let mut suffix = [0.0, 0.0];
    for i in (0..n).rev() {
        suffix[0] -= links[i] * rates[i] * f.dirs[i][0];
        suffix[1] -= links[i] * rates[i] * f.dirs[i][1];
        jdot[i] = suffix;
    }
    let mut x2 = super::second_task_derivative(g);
    let mut z = Joints::zeros(n);
    for i in 0..n {
        x2[0] -= jdot[i][0] * dq[i];
        x2[1] -= jdot[i][1] * dq[i];
        z[i] = jdot[i][0] * y[0] + jdot[i][1] * y[1];
    }
    let (a, _) = f.min_norm(&gram, x2);
    let (w, _) = f.min_norm(&gram, f.times(&z));
    let d2q = Joints::from_fn(n, |i| a[i] + z[i] - w[i]);
    Ok(JointState {
        lambda: g.lambda,
        q,
        dq,
        d2q,
        task_rate: x1,
        point: g.point,
        normal: g.normal(side),
        wrist_radius: f.wrist_radius,
    })
}

/// The joint state on the path sample `g` from a q near it: `q` projected onto the pose there
/// ([`project`]), then [`state`].
pub(super) fn state_on_pose(
    arm: &PlanarArm,
    q: Joints,
    g: &PathSample,
    side: Side,
) -> Result<JointState, Fault> {
    let q = project(arm.links(), q, g.point, g.normal(side))?;
    state(arm, q, g, side)
}

/// Newton steps q ← q + J⁺e onto the pose (tip `point`, last link along `normal`).
fn project(links: &[f64], mut q: Joints, point: Vec2, normal: Vec2) -> Result<Joints, Fault> {
    for _ in 0..PROJECTION_ITERATIONS {
        let f = Frame::new(links, &q);
        let d = f.dirs[f.n - 1];
        let e = [
            point[0] - f.tip[0],
            point[1] - f.tip[1],
            (d[0] * normal[1] - d[1] * normal[0]).atan2(d[0] * normal[0] + d[1] * normal[1]),
        ];
        if e[0].abs().max(e[1].abs()).max(e[2].abs()) <= PROJECTION_TOLERANCE {
            return Ok(q);
        }
        let gram = f.gram().ok_or(Fault::Singular(f.wrist_radius))?;
        let (step, _) = f.min_norm(&gram, e);
        for i in 0..f.n {
            q[i] += step[i];
        }
    }
    Ok(q)
}

/// Local error the flow's integration allows per step, in radians (largest over the joints).
const FLOW_TOLERANCE: f64 = 1e-10;

/// A step the error control shrinks below this fraction of the largest step (and of the
/// stretch being integrated) marks a stretch where the flow turns faster than the samples can
/// resolve: its ends are handed back as [`Turn`]s.
const TURN_SHRINK: f64 = 0.25;

/// Most [`Turn`]s handed back from one stretch.
const MAX_TURNS: usize = 1024;

/// Smallest step, as a fraction of the reach, before the flow counts as stalled (singular).
const MIN_STEP_FRACTION: f64 = 1e-12;

/// A point inside a stretch of the flow where the error control had to shrink its steps:
/// λ and q (integrated, not yet projected onto the pose).
pub(super) type Turn = (f64, Joints);

/// Integrates the flow from `q` at λ = `from` to λ = `to` (either direction) by RK4 with
/// step-doubling error control: each step is compared with two half steps, kept (with the
/// Richardson correction) when they agree within [`FLOW_TOLERANCE`], and otherwise shrunk.
/// Steps are at most [`STEP_FRACTION`] of the reach and end at every knot in between. Where
/// the control shrinks a step below [`TURN_SHRINK`] of the largest step and of the stretch,
/// the step's end is pushed to `turns` (when given), at most [`MAX_TURNS`] of them. A
/// singular Jacobian on the way, or a step that has to shrink below [`MIN_STEP_FRACTION`] of
/// the reach (or below the rounding of λ), is an error naming sample `k`.
pub(super) fn advance(
    arm: &PlanarArm,
    curve: &SmoothPath,
    mut q: Joints,
    (from, to): (f64, f64),
    k: usize,
    mut turns: Option<&mut Vec<Turn>>,
) -> Result<Joints, KinematicsError> {
    let links = arm.links();
    let h_max = STEP_FRACTION * arm.reach();
    let h_min = MIN_STEP_FRACTION * arm.reach();
    let (lo, hi) = (from.min(to), from.max(to));
    let stretch = hi - lo;
    let turn_below = TURN_SHRINK * h_max.min(stretch);
    let mut stops: Vec<f64> = curve
        .knot_lambdas()
        .iter()
        .copied()
        .filter(|&k| k > lo && k < hi)
        .collect();
    if to < from {
        stops.reverse();
    }
    stops.push(to);
    let x1 = |lambda: f64| -> Result<[f64; 3], KinematicsError> {
        let g = curve.eval(lambda)?;
        Ok([g.tangent[0], g.tangent[1], g.curvature])
    };
    let singular = |lambda: f64, wrist_radius: f64| KinematicsError::SingularPath {
        first_index: k,
        last_index: k,
        count: 1,
        lambda_start: lambda,
        lambda_end: lambda,
        worst_wrist_radius: wrist_radius,
    };
    let at = |q: &Joints, l: f64| -> Result<Joints, KinematicsError> {
        rate(links, q, x1(l)?).map_err(|f| match f {
            Fault::Singular(r) | Fault::OutOfReach(r) => singular(l, r),
        })
    };
    let add = |q: &Joints, k: &Joints, c: f64| Joints::from_fn(q.len(), |i| q[i] + c * k[i]);
    // One RK4 step of length h from (l0, q), given the rate k1 there.
    let rk4 = |q: &Joints, k1: &Joints, l0: f64, h: f64| -> Result<Joints, KinematicsError> {
        let k2 = at(&add(q, k1, 0.5 * h), l0 + 0.5 * h)?;
        let k3 = at(&add(q, &k2, 0.5 * h), l0 + 0.5 * h)?;
        let k4 = at(&add(q, &k3, h), l0 + h)?;
        Ok(Joints::from_fn(q.len(), |i| {
            q[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        }))
    };
    let mut a = from;
    let mut size = h_max;
    let mut turn_count = 0;
    let mut start_rate: Option<Joints> = None;
    for b in stops {
        while a != b {
            // The error control's own size, before a cut to the stop.
            let shrunk = size < turn_below;
            let remaining = (b - a).abs();
            let last = size >= remaining;
            let h = if last { b - a } else { size.copysign(b - a) };
            // The rate at the step's start, kept while a step is retried from there.
            let k1 = match start_rate {
                Some(k1) => k1,
                None => at(&q, a)?,
            };
            start_rate = Some(k1);
            let whole = rk4(&q, &k1, a, h)?;
            let half = rk4(&q, &k1, a, 0.5 * h)?;
            let halves = rk4(&half, &at(&half, a + 0.5 * h)?, a + 0.5 * h, 0.5 * h)?;
            // The largest difference over the joints; a NaN one wins and counts as too large.
            let mut error: f64 = 0.0;
            for i in 0..q.len() {
                let d = (halves[i] - whole[i]).abs() / 15.0;
                if d.is_nan() || d > error {
                    error = d;
                }
            }
            let within = error <= FLOW_TOLERANCE;
            let factor = if error.is_nan() {
                0.2
            } else if error > 0.0 {
                (0.9 * (FLOW_TOLERANCE / error).powf(0.2)).clamp(0.2, 4.0)
            } else {
                4.0
            };
            if !within {
                size = h.abs() * factor.min(0.9);
                if size < h_min || size.is_nan() {
                    return Err(singular(a, Frame::new(links, &q).wrist_radius));
                }
                continue;
            }
            let next = if last { b } else { a + h };
            if next == a {
                // A step below the rounding of λ: the flow cannot be followed further.
                return Err(singular(a, Frame::new(links, &q).wrist_radius));
            }
            q = Joints::from_fn(q.len(), |i| halves[i] + (halves[i] - whole[i]) / 15.0);
            a = next;
            start_rate = None;
            // A step cut short to land on a stop says little of the error: it only shrinks
            // the size.
            size = if last && factor >= 1.0 {
                size
            } else if last {
                size.min(h.abs() * factor)
            } else {
                (h.abs() * factor).min(h_max)
            };
            if let Some(turns) = turns.as_deref_mut() {
                if shrunk && !last && turn_count < MAX_TURNS {
                    turns.push((a, q));
                    turn_count += 1;
                }
            }
        }
    }
    Ok(q)
}

/// The first configuration: Levenberg–Marquardt from `seed`, or from a default seed that
/// points the first link at the target and bends the others by the sign of `branch`.
///
/// # Errors
/// [`KinematicsError::NotConverged`]; [`KinematicsError::WrongJointCount`] for a seed of the
/// wrong length.
pub(super) fn first_configuration(
    arm: &PlanarArm,
    g: &PathSample,
    side: Side,
    branch: Branch,
    seed: Option<&[f64]>,
) -> Result<Joints, KinematicsError> {
    let n = arm.joints();
    let normal = g.normal(side);
    let theta = normal[1].atan2(normal[0]);
    let default_seed = || {
        let bend = branch.sign() * 1.2 / (n - 2) as f64;
        let mut q = vec![bend; n];
        q[0] = g.point[1].atan2(g.point[0]) - 0.6 * branch.sign();
        q[n - 1] = theta - q[..n - 1].iter().sum::<f64>();
        q
    };
    let seed = seed.map_or_else(default_seed, <[f64]>::to_vec);
    let pose = Pose {
        x: g.point[0],
        y: g.point[1],
        theta,
    };
    let solution = iterative::solve(
        arm,
        &pose,
        &seed,
        IterativeMethod::LevenbergMarquardt,
        &IterativeSettings::default(),
    )?;
    let q = Joints::from_slice(&solution.q).ok_or(KinematicsError::TooManyLinks {
        got: n,
        max: MAX_JOINTS,
    })?;
    // The LM tolerance is 1e-10; the projection takes it to the path's own precision.
    project(arm.links(), q, g.point, normal).map_err(|_| KinematicsError::NotConverged {
        method: "levenberg-marquardt",
        iterations: solution.iterations,
        residual: solution.residual,
    })
}
