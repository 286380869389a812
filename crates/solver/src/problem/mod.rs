//! The profile problem on a grid: the limits as linear inequalities on each interval's end
//! values of b = λ̇², computed once and shared by every strategy.

mod cuts;
mod hermite;
mod model_check;
mod relaxed;
mod rows;
mod velocity;

use crate::error::SolveError;
use crate::limits::Limits;
use crate::polygon::Polygon;
use cuts::{cut_points, interval_ends, Cut};
use model_check::{exact_states, model_check, with_exact_cuts, Carry};
use pacer_geometry::Representation;
use pacer_kinematics::{JointPath, JointState};
use relaxed::{Tops, INSIDE_ROWS};
use rows::{accel_speed_bound, interval_rows, Env, RowsBound};

pub use model_check::{MAX_EXACT_STATES, MODEL_ERROR};
pub use rows::ACCEL_EXCESS;

/// The budgets of posing a problem.
#[derive(Debug, Clone, Copy)]
struct Posing {
    /// Most exact joint states in a piece ([`MAX_EXACT_STATES`]).
    max_states: usize,
    /// Rows inside the pieces, per row at the samples, past which the bound on b inside each
    /// interval takes the relaxed problem's tops as well (`relaxed.rs`, [`INSIDE_ROWS`]).
    inside_rows: usize,
}

impl Posing {
    const DEFAULT: Self = Self {
        max_states: MAX_EXACT_STATES,
        inside_rows: INSIDE_ROWS,
    };
}

/// One inequality of interval k on its end values: −1 ≤ `start`·b_k + `end`·b_{k+1} ≤ 1.
///
/// Inside an interval λ̈ = a_k = (b_{k+1} − b_k)/(2Δλ_k) is constant and b is linear in λ, so
/// at fraction s both limits are linear in (b_k, b_{k+1}):
/// * acceleration, |q′_i λ̈ + q″_i λ̇²| ≤ ā_i: |(−q′_i/(2Δλ) + q″_i(1−s)) b_k
///   + (q′_i/(2Δλ) + q″_i s) b_{k+1}| / ā_i ≤ 1;
/// * velocity, |q′_i| λ̇ ≤ v̄_i: c·((1−s) b_k + s b_{k+1}) ≤ 1 with c = max_i (q′_i/v̄_i)²,
///   only at cuts inside the interval (at its ends it is a [`Problem::cap`]). Both of its
///   coefficients are positive, so with b ≥ 0 its lower bound −1 holds anyway.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// Coefficient of b_k.
    pub start: f64,
    /// Coefficient of b_{k+1}.
    pub end: f64,
}

impl Row {
    /// Joint i's acceleration row at fraction `s` of an interval, from its q′ (`dq`) and q″
    /// (`d2q`) there, 1/(2Δλ) and 1/ā_i: (q″(1 − s) − q′/(2Δλ))/ā_i on b_k,
    /// (q″s + q′/(2Δλ))/ā_i on b_{k+1}.
    #[inline(always)]
    fn acceleration(dq: f64, d2q: f64, s: f64, inv_2h: f64, inv_a: f64) -> Self {
        let rate = dq * inv_2h;
        Self {
            start: (d2q * (1.0 - s) - rate) * inv_a,
            end: (d2q * s + rate) * inv_a,
        }
    }

    /// The row as two one-sided inequalities (start, end): start·b_k + end·b_{k+1} ≤ 1.
    pub fn halves(&self) -> [(f64, f64); 2] {
        [(self.start, self.end), (-self.start, -self.end)]
    }
}

/// The grid, the limits, and every inequality a strategy must respect: a cap on each b_k and
/// rows on each interval's (b_k, b_{k+1}).
///
/// The joint path's grid puts a sample on each of the curve's knots (where q″ jumps) that it
/// resolves, so that λ̈ may change there; q′ and q″ at such a sample are one-sided, each
/// interval taking those of its own side. An interval that still holds a knot (on a grid
/// about as coarse as the knots) is cut there into pieces, each with its own one-sided
/// values. On each piece the velocity limit b ≤ W = min_i v̄_i²/q′_i² is imposed at both ends with W lowered by its
/// largest dip below the chord (W modelled from the cubic Hermite interpolant of q′ through
/// the piece's ends, with one-sided q″), so that the linear b stays below W over the whole
/// piece: conservative by O(Δλ²), and converging from the feasible side. The acceleration
/// limit is imposed at every cut with the one-sided q′, q″ of the piece on each side, and at
/// evenly spaced points inside each piece where the rows could bend past the cuts by more than
/// [`ACCEL_EXCESS`] (q′, q″ there from the cubic Hermite model of q′). Where that model may
/// itself be off by more than [`MODEL_ERROR`] of a limit (long pieces on coarse grids), the
/// piece is first cut at exact joint states. Where the rows inside the pieces come to
/// outnumber those at the samples, the bound on λ̇² they are built with also takes the
/// feasible tops of the problem relaxed to the rows at the cuts (`relaxed.rs`). For the
/// discrete representation q′, q″ are the interval's forward differences, constant over it.
#[derive(Debug, Clone)]
pub struct Problem<'a> {
    path: &'a JointPath,
    limits: Limits,
    lambda: Vec<f64>,
    sample_coeff: Vec<f64>,
    active: Vec<usize>,
    caps: Vec<f64>,
    rows: Vec<Row>,
    offsets: Vec<usize>,
    /// 1/ā_i per joint; empty with velocity limits alone.
    inv_amax: Vec<f64>,
}

impl<'a> Problem<'a> {
    /// Poses the problem for `path` under `limits`.
    ///
    /// # Errors
    /// [`SolveError::LimitCount`] when the limits are not one per joint;
    /// [`SolveError::SpeedOutOfRange`] at the first sample where the velocity limits allow a
    /// path speed above [`MAX_PATH_SPEED`]; [`SolveError::Kinematics`] when an exact joint
    /// state inside an interval cannot be found; [`SolveError::Unresolved`] where a piece of
    /// an interval needs more than [`MAX_EXACT_STATES`] of them.
    pub fn new(path: &'a JointPath, limits: &Limits) -> Result<Self, SolveError> {
        Self::pose(path, limits, Posing::DEFAULT)
    }

    /// [`Problem::new`] with the budgets of `posing`.
    fn pose(path: &'a JointPath, limits: &Limits, posing: Posing) -> Result<Self, SolveError> {
        limits.for_joints(path.joints())?;
        limits.check()?;
        check_zero_limits(path, limits)?;
        // Set-up is the hot part of the fast strategies: specialised per joint count, so the
        // per-joint loops are unrolled.
        match path.joints() {
            3 => Self::build::<3>(path, limits, posing),
            4 => Self::build::<4>(path, limits, posing),
            5 => Self::build::<5>(path, limits, posing),
            6 => Self::build::<6>(path, limits, posing),
            7 => Self::build::<7>(path, limits, posing),
            8 => Self::build::<8>(path, limits, posing),
            n => Err(SolveError::LimitCount {
                expected: n,
                got: limits.vmax.len(),
            }),
        }
    }

    fn build<const N: usize>(
        path: &'a JointPath,
        limits: &Limits,
        posing: Posing,
    ) -> Result<Self, SolveError> {
        let max_states = posing.max_states;
        let inv_v: [f64; N] = std::array::from_fn(|i| 1.0 / limits.vmax[i]);
        let inv_a = limits
            .amax
            .as_ref()
            .map(|amax| -> [f64; N] { std::array::from_fn(|i| 1.0 / amax[i]) });
        let states = path.states();
        let lambda: Vec<f64> = states.iter().map(|s| s.lambda).collect();
        let (sample_coeff, active) = sample_coefficients(path, &limits.vmax);
        // Every sample below the threshold, not only the first: one where no q′_i moves is
        // in range, and a later one may not be.
        for (k, _) in sample_coeff
            .iter()
            .enumerate()
            .filter(|(_, &c)| c < MIN_SAMPLE_COEFF)
        {
            speed_in_range::<N>(&states[k], &limits.vmax).map_err(|bound| {
                SolveError::SpeedOutOfRange {
                    index: k,
                    lambda: lambda[k],
                    bound,
                }
            })?;
        }
        // W_k = 1/c_k, the velocity bound on b at each sample.
        let sample_w: Vec<f64> = sample_coeff.iter().map(|c| 1.0 / c).collect();
        let intervals = states.len() - 1;
        let discrete = path.representation() == Representation::Discrete;
        let knots = path.knots();
        let per = if inv_a.is_some() { 3 * N } else { 0 };
        let mut rows = Vec::with_capacity(intervals * per + 8 * knots.len());
        let mut offsets = Vec::with_capacity(intervals + 1);
        offsets.push(0);
        let mut cuts: Vec<Cut<'_>> = Vec::with_capacity(8);
        let mut caps = vec![f64::INFINITY; states.len()];
        let env = Env {
            states,
            sample_w: &sample_w,
            inv_v,
            inv_a,
            discrete,
        };
        let mut carry = Carry::NONE;
        let mut next_knot = 0;
        // The relaxed problem's tops, computed once the rows inside the pieces pass the budget
        // (see relaxed.rs), and the rows at the cuts so far.
        let mut tops = Tops::NotYet;
        let budget = if discrete || inv_a.is_none() {
            usize::MAX
        } else {
            posing.inside_rows.saturating_mul(2 * N * intervals)
        };
        let mut at_cuts = 0;
        for k in 0..intervals {
            let h = lambda[k + 1] - lambda[k];
            let from = next_knot;
            while next_knot < knots.len() && knots[next_knot].interval == k {
                next_knot += 1;
            }
            cut_points(states, k, &knots[from..next_knot], discrete, &mut cuts);
            // The model check takes the bound of the end rows alone (see relaxed.rs).
            let mut bound = RowsBound::below(tops.over(k));
            let extra = if discrete {
                Vec::new()
            } else {
                let later = &knots[next_knot..];
                let (refine, b_max) =
                    model_check(&env, path, k, &cuts, &mut carry, later, &mut bound)?;
                if refine.is_empty() {
                    Vec::new()
                } else {
                    exact_states(&env, path, k, &cuts, &refine, b_max, max_states)?
                }
            };
            let refined = (!extra.is_empty()).then(|| with_exact_cuts(&cuts, &extra));
            let pieces = refined.as_deref().unwrap_or(&cuts);
            let before = (rows.len(), caps[k], caps[k + 1]);
            interval_rows(&env, k, h, pieces, &mut bound, &mut caps, &mut rows);
            if inv_a.is_some() {
                at_cuts += N * (2 * pieces.len() - 2);
            }
            if rows.len().saturating_sub(at_cuts) > budget && matches!(tops, Tops::NotYet) {
                tops = Tops::relaxed(&env, path, limits, &lambda, &sample_coeff, &active);
                if let Tops::Relaxed(_) = tops {
                    // This interval's rows again, with the tighter bound.
                    rows.truncate(before.0);
                    (caps[k], caps[k + 1]) = (before.1, before.2);
                    let mut bound = RowsBound::below(tops.over(k));
                    interval_rows(&env, k, h, pieces, &mut bound, &mut caps, &mut rows);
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
            caps,
            rows,
            offsets,
            inv_amax: inv_a.map_or_else(Vec::new, |inv_a| inv_a.to_vec()),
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

    /// The largest b_k the velocity limits allow at sample k in the discretised problem: the
    /// pointwise bound squared, lowered by the dip of W between samples (infinite where q′ = 0).
    /// Every strategy imposes b_k ≤ cap(k) besides the [`rows`](Self::rows) (the solver-backed
    /// ones leave it out where the acceleration rows imply it, see `solver_cap`).
    pub fn cap(&self, k: usize) -> f64 {
        self.caps[k]
    }

    /// The inequalities of interval k, besides the caps.
    pub fn rows(&self, k: usize) -> &[Row] {
        &self.rows[self.offsets[k]..self.offsets[k + 1]]
    }

    /// The one-sided halves (start, end) of interval k's rows that shape its polygon in
    /// (b_k, b_{k+1}) within the box of the caps, into `out`; the others are implied by them
    /// and the caps. The solver-backed strategies pose only these: many of the acceleration
    /// rows are nearly parallel, and leaving the implied ones out makes a smaller and better
    /// conditioned problem. (The polygon is never empty: every row holds at b = 0.)
    ///
    /// The box is bounded by the acceleration rows too ([`rows_box`](Self::rows_box)): a
    /// polygon clipped in the box of the velocity caps alone, where those are orders of
    /// magnitude above the profile, rounds away rows that matter at the profile's scale.
    /// (With v̄ = 1e4 rad/s on the S path, `barrier-min-time` then broke a row left out by
    /// 3.8e-6.)
    pub(crate) fn essential_halves(
        &self,
        k: usize,
        polygon: &mut Polygon,
        out: &mut Vec<(f64, f64)>,
    ) {
        out.clear();
        let halves = || self.rows(k).iter().flat_map(Row::halves);
        let (x, y) = self.rows_box(k);
        polygon.reset_box(x, y);
        for (a, b) in halves() {
            polygon.clip(a, b);
        }
        out.extend(halves().filter(|&(a, b)| !polygon.implies(a, b)));
    }

    /// The cap on b_k that the solver-backed strategies pose (`lp-whole`, `socp-min-time`,
    /// `qp-smooth`, `barrier-min-time`): [`cap`](Self::cap), or infinite where it is more than
    /// [`FAR_CAP`] times what the acceleration rows of interval k at sample k (of the last
    /// interval, at the last sample) allow, [`accel_speed_bound`]. Those rows imply it there,
    /// and where the velocity limits are loose the caps lie orders of magnitude above them:
    /// posing them only sets a bad scale (on the S path at v̄ = 1e3 rad/s, ā = 1e-3 rad/s²,
    /// Clarabel found the SOCP dual infeasible after one iteration).
    pub(crate) fn solver_cap(&self, k: usize) -> f64 {
        let last = self.len() - 1;
        let bound = if k < last {
            self.rows_bounds(k).0
        } else {
            self.rows_bounds(last - 1).1
        };
        unless_far(self.cap(k), bound)
    }

    /// The largest b that the acceleration rows of interval k allow at its start and at its
    /// end, by [`accel_speed_bound`]; infinite with velocity limits alone.
    fn rows_bounds(&self, k: usize) -> (f64, f64) {
        if self.inv_amax.is_empty() {
            return (f64::INFINITY, f64::INFINITY);
        }
        let knots = self.path.knots();
        let from = knots.partition_point(|knot| knot.interval < k);
        let to = knots.partition_point(|knot| knot.interval <= k);
        let discrete = self.path.representation() == Representation::Discrete;
        let (start, end) = interval_ends(self.path.states(), k, &knots[from..to], discrete);
        (
            accel_speed_bound(start, &self.inv_amax),
            accel_speed_bound(end, &self.inv_amax),
        )
    }

    /// The box of interval k's polygon in (b_k, b_{k+1}) for
    /// [`essential_halves`](Self::essential_halves): the [`solver_cap`](Self::solver_cap)s,
    /// at most [`BOX`], lowered to [`BOX_ROOM`] times what the interval's own acceleration
    /// rows allow at each end. The box is not posed, only the rows it keeps are. It holds the
    /// interval's polygon (its rows, the posed caps and b ≥ 0), so each edge of that polygon is
    /// a row tight at two of its vertices and kept, a posed cap, or b ≥ 0: the rows left out
    /// are implied by those.
    fn rows_box(&self, k: usize) -> (f64, f64) {
        let (start, end) = self.rows_bounds(k);
        // Sample k is never the last, so its solver cap comes from this interval's start.
        let x = unless_far(self.cap(k), start).min(BOX_ROOM * start);
        let y = self.solver_cap(k + 1).min(BOX_ROOM * end);
        (x.min(BOX), y.min(BOX))
    }

    /// Total number of inequalities (a two-sided row counts once).
    pub fn row_count(&self) -> usize {
        self.rows.len()
    }

    /// Where the profile `b` (b_k = λ̇_k²) meets a row that couples b_k and b_{k+1} with the
    /// same sign, within `slack` (relative) of it: the number of such intervals and the first,
    /// or `None`. There a larger b_k leaves a smaller b_{k+1}, so neither the largest b at each
    /// sample in turn (`reachability`'s greedy pass) nor the largest Σ b_k (`lp-whole`) is
    /// sure to be the minimum time. Such rows are the velocity rows inside a piece (b is
    /// linear between the samples, W bends) and, on a coarse grid, acceleration rows with
    /// |q″|·2Δλ > |q′|.
    pub fn same_sign_rows_met(&self, b: &[f64], slack: f64) -> Option<(usize, usize)> {
        let (mut count, mut first) = (0, None);
        for (k, pair) in b.windows(2).enumerate().take(self.len().saturating_sub(1)) {
            let (x, y) = (pair[0], pair[1]);
            let met = self.rows(k).iter().any(|row| {
                row.start * row.end > 0.0 && (row.start * x + row.end * y).abs() >= 1.0 - slack
            });
            if met {
                count += 1;
                first.get_or_insert(k);
            }
        }
        first.map(|k| (count, k))
    }
}

/// The largest path speed pacer solves for, m/s: b = λ̇² stays below 1e10, a hundred times
/// under the 1e12 that stands for an unbounded b where the rows that shape each interval are
/// picked. Beyond it the strategies no longer tell a large speed from an unbounded one. On the
/// S path with velocity limits alone (N = 300):
/// - at v̄ = 1e6 rad/s (b up to 1e14), `barrier-min-time` broke the velocity limit by 0.7 %;
/// - at 1e7 it broke it by 20 %;
/// - at 1e15 `reachability` called the speed unbounded, and `socp-min-time` returned a profile
///   1e12 times too slow.
pub const MAX_PATH_SPEED: f64 = 1e5;

const _: () = assert!(MAX_PATH_SPEED * MAX_PATH_SPEED <= BOX / 100.0);

/// c_k below which the pointwise bound 1/√c_k passes [`MAX_PATH_SPEED`].
const MIN_SAMPLE_COEFF: f64 = 1.0 / (MAX_PATH_SPEED * MAX_PATH_SPEED);

/// At a sample whose c_k is below [`MIN_SAMPLE_COEFF`]: `Err` with the pointwise bound
/// min_i v̄_i/|q′_i| (taken without squares, which may have underflowed) where some q′_i is
/// not zero; `Ok` where every q′_i is (a speed that no velocity limit bounds, which the
/// strategies report as such).
fn speed_in_range<const N: usize>(state: &JointState, vmax: &[f64]) -> Result<(), f64> {
    let dq = state.dq.head::<N>();
    let bound = (0..N)
        .filter(|&i| dq[i] != 0.0)
        .map(|i| vmax[i] / dq[i].abs())
        .fold(f64::INFINITY, f64::min);
    if bound.is_finite() {
        Err(bound)
    } else {
        Ok(())
    }
}

/// Stands for an infinite cap in [`Problem::essential_halves`].
const BOX: f64 = 1e12;

/// A cap more than this many times above the bound of the acceleration rows at its sample is
/// left out by [`Problem::solver_cap`]. Nearer caps, implied or not, stay: they help Clarabel's
/// path on fine grids (on the S path at N = 30 000, ā = 1 rad/s², `socp-min-time` ends
/// `Solved` in 40 iterations with them, `AlmostSolved` in 36 without). Far ones only set a
/// scale: left in from about 1e8 times above on, `socp-min-time` needed more iterations, and
/// at v̄ = 1e4 rad/s, ā = 1e-3 rad/s² ended `AlmostSolved` (N = 1000).
const FAR_CAP: f64 = 1e3;

/// `cap`, or infinite where it is more than [`FAR_CAP`] times the acceleration rows' `bound`
/// (the rule of [`Problem::solver_cap`]).
fn unless_far(cap: f64, bound: f64) -> f64 {
    if cap > FAR_CAP * bound {
        f64::INFINITY
    } else {
        cap
    }
}

/// How far above the bound of the acceleration rows the box of [`Problem::rows_box`] stays:
/// room for that bound's rounding, so that the rows meeting at it stay inside the box.
const BOX_ROOM: f64 = 1.0 + 1e-6;

/// c_k = max_i (q′_i/v̄_i)² at every sample and the joint attaining it: the ratio bound is
/// λ̇*_k = 1/√c_k = min_i v̄_i/|q′_i|. `vmax` holds one limit per joint.
pub fn sample_coefficients(path: &JointPath, vmax: &[f64]) -> (Vec<f64>, Vec<usize>) {
    let inv_v: Vec<f64> = vmax.iter().map(|v| 1.0 / v).collect();
    path.states()
        .iter()
        .map(|s| rate_coefficient(&s.dq, &inv_v))
        .unzip()
}

/// max_i (dq_i / v̄_i)² and the joint attaining it, given `inv_vmax` = 1/v̄_i (a product, not
/// a division, per joint).
#[inline]
pub(crate) fn rate_coefficient(dq: &[f64], inv_vmax: &[f64]) -> (f64, usize) {
    let mut best = (0.0, 0);
    for i in 0..dq.len() {
        let r = dq[i] * inv_vmax[i];
        let c = r * r;
        if c > best.0 {
            best = (c, i);
        }
    }
    best
}

/// A zero limit holds its joint still (a zero ā from rest too: its velocity cannot leave
/// zero), which the path allows only until it first moves that joint: the first sample where
/// q′_i ≠ 0 is where feasibility is lost. From a moving or free start a zero ā would keep the
/// joint's starting velocity instead, which is not posed.
///
/// # Errors
/// [`SolveError::Infeasible`] at that sample; [`SolveError::ZeroAccelerationInMotion`].
fn check_zero_limits(path: &JointPath, limits: &Limits) -> Result<(), SolveError> {
    let from_rest = limits.start_speed == Some(0.0);
    let zero_a = |i: usize| limits.amax.as_ref().is_some_and(|a| a[i] == 0.0);
    for i in 0..path.joints() {
        let which = if limits.vmax[i] == 0.0 {
            "velocity"
        } else if zero_a(i) {
            if !from_rest {
                return Err(SolveError::ZeroAccelerationInMotion { joint: i });
            }
            "acceleration"
        } else {
            continue;
        };
        let states = path.states();
        let (index, reason) = match states.iter().position(|s| s.dq[i] != 0.0) {
            Some(k) => (
                k,
                format!(
                    "joint {} has a zero {which} limit, and the path moves it here (dq/dlambda \
                     = {:.6} rad/m)",
                    i + 1,
                    states[k].dq[i]
                ),
            ),
            // Still at every sample, it may turn between them: that is not posed.
            None => (
                0,
                format!(
                    "joint {} has a zero {which} limit; the path holds it still at every sample, \
                     but pacer poses zero limits only as infeasible where the joint moves",
                    i + 1
                ),
            ),
        };
        return Err(SolveError::Infeasible {
            index,
            lambda: states[index].lambda,
            reason,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{Posing, Problem};
    use crate::traced::traced;
    use crate::{Limits, SolveError};
    use pacer_geometry::Side;
    use pacer_kinematics::Branch;

    #[test]
    fn a_piece_that_needs_more_exact_states_than_allowed_is_unresolved() {
        // The coarse sine on which joint 1 swings inside the first interval (the CLI's
        // `a_swing_inside_an_interval_is_cut_until_its_model_holds`): posed as usual, its
        // first interval takes exact states; allowed fewer, posing fails and names the piece.
        let path = traced(
            "sine:0.375,0.358,1.339,0.170,0.320,31",
            &[1.437, 1.474, 0.458],
            20,
            Side::Right,
            Branch::ElbowDown,
        );
        let limits = Limits::new(vec![2.459, 4.686, 2.851], Some(0.0), Some(0.0))
            .unwrap()
            .with_amax(vec![9.108, 4.824, 4.326])
            .unwrap();
        let lambda: Vec<f64> = path.states().iter().map(|s| s.lambda).collect();
        let posed = Problem::new(&path, &limits).unwrap();
        // It takes between 128 and 256 exact states there.
        for cap in [1024, 256] {
            let p = Problem::pose(
                &path,
                &limits,
                Posing {
                    max_states: cap,
                    ..Posing::DEFAULT
                },
            )
            .unwrap();
            assert_eq!(p.row_count(), posed.row_count(), "cap {cap}");
        }
        for cap in [128, 16, 1] {
            let e = Problem::pose(
                &path,
                &limits,
                Posing {
                    max_states: cap,
                    ..Posing::DEFAULT
                },
            )
            .unwrap_err();
            let SolveError::Unresolved {
                index,
                from,
                to,
                states,
            } = e
            else {
                panic!("cap {cap}: {e}");
            };
            assert_eq!((index, states), (0, cap));
            assert!(
                lambda[0] <= from && from < to && to <= lambda[1],
                "cap {cap}: {from}..{to}"
            );
            assert!(e.to_string().contains("cusp"), "{e}");
        }
    }

    #[test]
    fn very_unequal_acceleration_limits_bound_b_inside_intervals_by_the_relaxed_tops() {
        // The S path at N = 1000, v̄ = 1000 rad/s and ā = (1000, 1000, 0.1) rad/s²: joints 1
        // and 2 allow a λ̈ that cancels joint 3's q″b at a sample, so the rows at each
        // interval's ends bound b far above any profile's, and the bend check fills the
        // pieces with rows they do not need.
        use crate::{StrategyKind, ACCEL_EXCESS, MODEL_ERROR};
        let path = crate::traced::s_path(Branch::ElbowUp, 1000);
        let limits = Limits::new(vec![1000.0; 3], Some(0.0), Some(0.0))
            .unwrap()
            .with_amax(vec![1000.0, 1000.0, 0.1])
            .unwrap();
        let pose = |inside_rows| {
            let posing = Posing {
                inside_rows,
                ..Posing::DEFAULT
            };
            Problem::pose(&path, &limits, posing).unwrap()
        };
        let (never, at_once, posed) = (
            pose(usize::MAX),
            pose(0),
            Problem::new(&path, &limits).unwrap(),
        );
        // 99 868 rows without the relaxed tops, 36 394 with them.
        assert!(
            2 * posed.row_count() < never.row_count(),
            "{} against {}",
            posed.row_count(),
            never.row_count()
        );
        assert!(at_once.row_count() <= posed.row_count());
        // The same optimum within what the rows allow between the cuts, and within the limits.
        let barrier =
            |problem: &Problem<'_>| StrategyKind::BarrierMinTime.build().solve(problem).unwrap();
        let reference = barrier(&never);
        for problem in [&at_once, &posed] {
            let p = barrier(problem);
            assert!(
                (p.duration - reference.duration).abs() <= 1e-6 * reference.duration,
                "{} against {}",
                p.duration,
                reference.duration
            );
            assert!(
                p.check.worst() <= 1.0 + ACCEL_EXCESS + MODEL_ERROR,
                "{:?}",
                p.check
            );
        }
    }
}
