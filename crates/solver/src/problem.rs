//! The profile problem on a grid: the limits as linear inequalities on each interval's end
//! values of b = λ̇², computed once and shared by every strategy.

use crate::error::SolveError;
use crate::limits::Limits;
use pacer_geometry::Representation;
use pacer_kinematics::{JointPath, JointState};

/// One inequality of interval k on its end values: `start`·b_k + `end`·b_{k+1} ≤ 1.
///
/// Inside an interval λ̈ = a_k = (b_{k+1} − b_k)/(2Δλ_k) is constant and b is linear in λ, so
/// at fraction s both limits are linear in (b_k, b_{k+1}):
/// * velocity, |q′_i| λ̇ ≤ v̄_i: c·((1−s) b_k + s b_{k+1}) ≤ 1 with c = max_i (q′_i/v̄_i)²;
/// * acceleration, |q′_i λ̈ + q″_i λ̇²| ≤ ā_i: ±[(−q′_i/(2Δλ) + q″_i(1−s)) b_k
///   + (q′_i/(2Δλ) + q″_i s) b_{k+1}] / ā_i ≤ 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// Coefficient of b_k.
    pub start: f64,
    /// Coefficient of b_{k+1}.
    pub end: f64,
}

/// The grid, the limits, and every inequality a strategy must respect.
///
/// Each interval is cut at the curve's knots (where q″ jumps and q′ has a kink). On each piece
/// the velocity limit b ≤ W = min_i v̄_i²/q′_i² is imposed at both ends with W lowered by its
/// largest dip below the chord (W modelled from the cubic Hermite interpolant of q′ through
/// the piece's ends, with one-sided q″), so that the linear b stays below W over the whole
/// piece: conservative by O(Δλ²), and converging from the feasible side. The acceleration
/// limit is imposed at every cut with the one-sided q′, q″ of the piece on each side. For the discrete representation q′, q″ are the interval's
/// forward differences, constant over it.
#[derive(Debug, Clone)]
pub struct Problem<'a> {
    path: &'a JointPath,
    limits: Limits,
    lambda: Vec<f64>,
    sample_coeff: Vec<f64>,
    active: Vec<usize>,
    rows: Vec<Row>,
    offsets: Vec<usize>,
}

impl<'a> Problem<'a> {
    /// Poses the problem for `path` under `limits`.
    ///
    /// # Errors
    /// [`SolveError::LimitCount`] when the limits are not one per joint.
    pub fn new(path: &'a JointPath, limits: &Limits) -> Result<Self, SolveError> {
        limits.for_joints(3)?;
        let vmax = &limits.vmax;
        let states = path.states();
        let lambda: Vec<f64> = states.iter().map(|s| s.lambda).collect();
        let (sample_coeff, active) = sample_coefficients(path, vmax);
        let intervals = states.len() - 1;
        let discrete = path.representation() == Representation::Discrete;
        let per = if limits.amax.is_some() { 14 } else { 2 };
        let mut rows = Vec::with_capacity(intervals * per + 4 * path.knots_in_count());
        let mut offsets = Vec::with_capacity(intervals + 1);
        offsets.push(0);
        let mut cuts: Vec<(f64, &JointState, &JointState)> = Vec::new();
        for k in 0..intervals {
            let h = lambda[k + 1] - lambda[k];
            cut_points(path, k, &mut cuts);
            // Velocity: b(λ) ≤ W(λ) = min_i v̄_i²/q′_i(λ)² on each piece. b is linear, so it
            // suffices that b ≤ W − δ at both ends of a segment, δ the largest dip of W below
            // its chord there (W from the cubic Hermite model of q′ on the piece): conservative
            // by O(Δλ²). Where W bends strongly the piece is halved until the dips are small.
            for w in cuts.windows(2) {
                let (sa, _, a) = w[0];
                let (sb, b, _) = w[1];
                if discrete {
                    let c = sample_coeff[k];
                    rows.push(Row { start: c, end: 0.0 });
                    rows.push(Row { start: 0.0, end: c });
                    continue;
                }
                let model = VelocityModel {
                    a,
                    b,
                    len: (sb - sa) * h,
                    vmax,
                };
                model.rows(0.0, 1.0, 0, &mut |t, allowed| {
                    let s = sa + t * (sb - sa);
                    let c = 1.0 / allowed;
                    rows.push(Row {
                        start: c * (1.0 - s),
                        end: c * s,
                    });
                });
            }
            // Acceleration: at every cut, with the one-sided values of each side.
            if let Some(amax) = &limits.amax {
                for (j, &(s, before, after)) in cuts.iter().enumerate() {
                    let both = [before, after];
                    let sides: &[&JointState] = match j {
                        0 => &both[1..],
                        _ if j == cuts.len() - 1 => &both[..1],
                        _ => &both,
                    };
                    for st in sides {
                        for i in 0..3 {
                            let start = (-st.dq[i] / (2.0 * h) + st.d2q[i] * (1.0 - s)) / amax[i];
                            let end = (st.dq[i] / (2.0 * h) + st.d2q[i] * s) / amax[i];
                            rows.push(Row { start, end });
                            rows.push(Row {
                                start: -start,
                                end: -end,
                            });
                        }
                    }
                }
            }
            offsets.push(rows.len());
        }
        Ok(Self {
            path,
            limits: limits.clone(),
            lambda,
            sample_coeff,
            active,
            rows,
            offsets,
        })
    }

    /// The joint path.
    pub fn path(&self) -> &'a JointPath {
        self.path
    }

    /// The limits.
    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// λ_k of the samples.
    pub fn lambda(&self) -> &[f64] {
        &self.lambda
    }

    /// Number of samples N.
    pub fn len(&self) -> usize {
        self.lambda.len()
    }

    /// Never true (at least 2 samples).
    pub fn is_empty(&self) -> bool {
        self.lambda.is_empty()
    }

    /// c_k = max_i (q′_i/v̄_i)² at each sample.
    pub fn sample_coefficients(&self) -> &[f64] {
        &self.sample_coeff
    }

    /// The joint (0-based) that sets c_k at each sample.
    pub fn active_joints(&self) -> &[usize] {
        &self.active
    }

    /// Pointwise velocity bound on λ̇ at sample k: min_i v̄_i/|q′_i| (infinite where q′ = 0).
    pub fn bound(&self, k: usize) -> f64 {
        1.0 / self.sample_coeff[k].sqrt()
    }

    /// The inequalities of interval k.
    pub fn rows(&self, k: usize) -> &[Row] {
        &self.rows[self.offsets[k]..self.offsets[k + 1]]
    }

    /// Total number of inequalities.
    pub fn row_count(&self) -> usize {
        self.rows.len()
    }
}

/// The cuts of interval k: (fraction, state before, state after), from s = 0 to s = 1, with
/// the curve's knots in between (a knot at s = 1 gives the before-state there).
fn cut_points<'p>(
    path: &'p JointPath,
    k: usize,
    cuts: &mut Vec<(f64, &'p JointState, &'p JointState)>,
) {
    let states = path.states();
    cuts.clear();
    cuts.push((0.0, &states[k], &states[k]));
    let mut end = (1.0, &states[k + 1], &states[k + 1]);
    for knot in path.knots_in(k) {
        if knot.fraction >= 1.0 - 1e-12 {
            end.1 = &knot.before;
        } else {
            cuts.push((knot.fraction, &knot.before, &knot.after));
        }
    }
    cuts.push(end);
    // The discrete representation's q′, q″ are the interval's, at both of its ends.
    if path.representation() == Representation::Discrete {
        cuts[1].1 = &states[k];
    }
}

/// Points per segment at which the velocity model looks for the dip of W below its chord.
const DIP_POINTS: usize = 5;

/// Halvings of a piece allowed while W bends too much for one chord.
const MAX_HALVINGS: u32 = 6;

/// A dip above this fraction of W at the segment's ends asks for a halving.
const DIP_FRACTION: f64 = 0.02;

/// The velocity bound W = min_i v̄_i²/q′_i² on one piece, q′_i modelled by the cubic Hermite
/// interpolant of its end values and one-sided slopes q″_i.
struct VelocityModel<'v> {
    a: &'v JointState,
    b: &'v JointState,
    len: f64,
    vmax: &'v [f64],
}

impl VelocityModel<'_> {
    fn bound(&self, t: f64) -> f64 {
        let (a, b) = (self.a, self.b);
        let dq = [0, 1, 2].map(|i| hermite(a.dq[i], a.d2q[i], b.dq[i], b.d2q[i], self.len, t));
        1.0 / rate_coefficient(&dq, self.vmax).0
    }

    /// Emits (t, allowed b) at the ends of segments of [t0, t1] such that a linear b below
    /// the allowed values stays below W over each segment.
    fn rows(&self, t0: f64, t1: f64, depth: u32, emit: &mut impl FnMut(f64, f64)) {
        let (w0, w1) = (self.bound(t0), self.bound(t1));
        let mut dip: f64 = 0.0;
        for j in 1..DIP_POINTS {
            let f = j as f64 / DIP_POINTS as f64;
            let chord = w0 + f * (w1 - w0);
            dip = dip.max(chord - self.bound(t0 + f * (t1 - t0)));
        }
        let small = w0.min(w1);
        if dip > DIP_FRACTION * small && depth < MAX_HALVINGS {
            let mid = 0.5 * (t0 + t1);
            self.rows(t0, mid, depth + 1, emit);
            self.rows(mid, t1, depth + 1, emit);
            return;
        }
        for (t, w) in [(t0, w0), (t1, w1)] {
            let allowed = (w - dip).max(1e-9 * small);
            if allowed.is_finite() {
                emit(t, allowed);
            }
        }
    }
}

/// The cubic Hermite interpolant at fraction `t` of a piece of length `len`, with values
/// `f0`, `f1` and slopes `d0`, `d1` at its ends.
fn hermite(f0: f64, d0: f64, f1: f64, d1: f64, len: f64, t: f64) -> f64 {
    let (m0, m1) = (d0 * len, d1 * len);
    let c = 3.0 * (f1 - f0) - 2.0 * m0 - m1;
    let d = 2.0 * (f0 - f1) + m0 + m1;
    f0 + t * (m0 + t * (c + t * d))
}

/// c_k = max_i (q′_i/v̄_i)² at every sample and the joint attaining it: the ratio bound is
/// λ̇*_k = 1/√c_k = min_i v̄_i/|q′_i|. `vmax` holds one limit per joint.
pub fn sample_coefficients(path: &JointPath, vmax: &[f64]) -> (Vec<f64>, Vec<usize>) {
    path.states()
        .iter()
        .map(|s| rate_coefficient(&s.dq, vmax))
        .unzip()
}

/// max_i (dq_i / v̄_i)² and the joint attaining it.
#[inline]
pub(crate) fn rate_coefficient(dq: &[f64; 3], vmax: &[f64]) -> (f64, usize) {
    let mut best = (0.0, 0);
    for i in 0..3 {
        let r = dq[i] / vmax[i];
        let c = r * r;
        if c > best.0 {
            best = (c, i);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::hermite;

    #[test]
    fn hermite_reproduces_a_cubic() {
        let f = |x: f64| 1.0 + 3.0 * x - 3.0 * x * x + 0.5 * x * x * x;
        let df = |x: f64| 3.0 - 6.0 * x + 1.5 * x * x;
        for j in 0..=10 {
            let t = j as f64 / 10.0;
            let h = hermite(f(0.5), df(0.5), f(2.5), df(2.5), 2.0, t);
            assert!((h - f(0.5 + 2.0 * t)).abs() < 1e-13);
        }
    }
}
