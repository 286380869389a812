//! The profile problem on a grid: the limits as linear inequalities on each interval's end
//! values of b = λ̇², computed once and shared by every strategy.

use crate::error::SolveError;
use crate::limits::Limits;
use crate::polygon::Polygon;
use pacer_geometry::Representation;
use pacer_kinematics::{JointPath, JointState, KnotState};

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
/// piece is first cut at exact joint states. For the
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
}

impl<'a> Problem<'a> {
    /// Poses the problem for `path` under `limits`.
    ///
    /// # Errors
    /// [`SolveError::LimitCount`] when the limits are not one per joint;
    /// [`SolveError::SpeedOutOfRange`] at the first sample where the velocity limits allow a
    /// path speed above [`MAX_PATH_SPEED`]; [`SolveError::Kinematics`] when an exact joint
    /// state inside an interval cannot be found.
    pub fn new(path: &'a JointPath, limits: &Limits) -> Result<Self, SolveError> {
        limits.for_joints(path.joints())?;
        limits.check()?;
        check_zero_limits(path, limits)?;
        // Set-up is the hot part of the fast strategies: specialised per joint count, so the
        // per-joint loops are unrolled.
        match path.joints() {
            3 => Self::build::<3>(path, limits),
            4 => Self::build::<4>(path, limits),
            5 => Self::build::<5>(path, limits),
            6 => Self::build::<6>(path, limits),
            7 => Self::build::<7>(path, limits),
            8 => Self::build::<8>(path, limits),
            n => Err(SolveError::LimitCount {
                expected: n,
                got: limits.vmax.len(),
            }),
        }
    }

    fn build<const N: usize>(path: &'a JointPath, limits: &Limits) -> Result<Self, SolveError> {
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
        for k in 0..intervals {
            let h = lambda[k + 1] - lambda[k];
            let from = next_knot;
            while next_knot < knots.len() && knots[next_knot].interval == k {
                next_knot += 1;
            }
            cut_points(states, k, &knots[from..next_knot], discrete, &mut cuts);
            if discrete {
                interval_rows(&env, k, h, &cuts, &mut caps, &mut rows);
            } else {
                let refine = model_check(&env, path, k, h, &cuts, &mut carry, &knots[next_knot..])?;
                if refine.is_empty() {
                    interval_rows(&env, k, h, &cuts, &mut caps, &mut rows);
                } else {
                    let extra = exact_states(path, k, &cuts, &refine)?;
                    let refined = with_exact_cuts(&cuts, &extra);
                    interval_rows(&env, k, h, &refined, &mut caps, &mut rows);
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
    /// Every strategy imposes b_k ≤ cap(k) besides the [`rows`](Self::rows).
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
    pub(crate) fn essential_halves(
        &self,
        k: usize,
        polygon: &mut Polygon,
        out: &mut Vec<(f64, f64)>,
    ) {
        out.clear();
        let halves = || self.rows(k).iter().flat_map(Row::halves);
        polygon.reset_box(self.cap(k).min(BOX), self.cap(k + 1).min(BOX));
        for (a, b) in halves() {
            polygon.clip(a, b);
        }
        out.extend(halves().filter(|&(a, b)| !polygon.implies(a, b)));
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

/// What the rows of every interval are built from.
struct Env<'s, const N: usize> {
    states: &'s [JointState],
    /// W_k = 1/c_k, the velocity bound on b at each sample.
    sample_w: &'s [f64],
    inv_v: [f64; N],
    inv_a: Option<[f64; N]>,
    discrete: bool,
}

/// The caps and rows of interval k (`h` long) from its `cuts`.
fn interval_rows<const N: usize>(
    env: &Env<'_, N>,
    k: usize,
    h: f64,
    cuts: &[Cut<'_>],
    caps: &mut [f64],
    rows: &mut Vec<Row>,
) {
    if env.discrete {
        // q′ is the interval's forward difference, constant over it.
        let allowed = env.sample_w[k];
        caps[k] = caps[k].min(allowed);
        caps[k + 1] = caps[k + 1].min(allowed);
    } else {
        // Velocity: b(λ) ≤ W(λ) = min_i v̄_i²/q′_i(λ)² on each piece. b is linear, so
        // it suffices that b ≤ W − δ at both ends of a segment, δ the largest dip of W
        // below its chord there (W from the cubic Hermite model of q′ on the piece):
        // conservative by O(Δλ²). Where W bends strongly the piece is halved. At the
        // samples themselves the bound is a cap on b_k.
        let last = cuts.len() - 2;
        for (j, w) in cuts.windows(2).enumerate() {
            let (a, b) = (w[0].after, w[1].before);
            let (sa, sb) = (w[0].fraction, w[1].fraction);
            let model = VelocityModel::new(a, b, (sb - sa) * h, &env.inv_v);
            // At a sample, W is 1/c_k, known already.
            let at_sample = |st: &JointState, i: usize| {
                std::ptr::eq(st, &env.states[i]).then_some(env.sample_w[i])
            };
            let w0 = at_sample(a, k).unwrap_or_else(|| model.bound(0.0));
            let w1 = at_sample(b, k + 1).unwrap_or_else(|| model.bound(1.0));
            model.emit_rows(w0, w1, &mut |t, allowed| {
                if t == 0.0 && j == 0 {
                    caps[k] = caps[k].min(allowed);
                } else if t == 1.0 && j == last {
                    caps[k + 1] = caps[k + 1].min(allowed);
                } else {
                    let s = sa + t * (sb - sa);
                    let c = 1.0 / allowed;
                    rows.push(Row {
                        start: c * (1.0 - s),
                        end: c * s,
                    });
                }
            });
        }
    }
    // Acceleration: at every cut, with the one-sided values of each side.
    if let Some(inv_a) = &env.inv_a {
        let inv_2h = 0.5 / h;
        let last = cuts.len() - 1;
        for (j, cut) in cuts.iter().enumerate() {
            let both = [cut.before, cut.after];
            let sides: &[&JointState] = match j {
                0 => &both[1..],
                _ if j == last => &both[..1],
                _ => &both,
            };
            let s = cut.fraction;
            for st in sides {
                let (dq, d2q) = (st.dq.head::<N>(), st.d2q.head::<N>());
                let side: [Row; N] =
                    std::array::from_fn(|i| Row::acceleration(dq[i], d2q[i], s, inv_2h, inv_a[i]));
                rows.extend_from_slice(&side);
            }
        }
        // Between the cuts of a smooth path q̈_i bends with q′ and q″
        // (d²q̈_i/dλ² = 5q‴λ̈ + q⁗λ̇²) and may pass its values at rows δλ apart by
        // δλ²/8 of that. Pieces where this could pass ACCEL_EXCESS get rows at evenly
        // spaced points inside, from the cubic Hermite model of q′.
        if !env.discrete {
            for w in cuts.windows(2) {
                let (a, b) = (w[0].after, w[1].before);
                let (sa, sb) = (w[0].fraction, w[1].fraction);
                let len = (sb - sa) * h;
                if len <= 0.0 {
                    continue;
                }
                let bmax = caps[k].max(caps[k + 1]);
                // |λ̈| is bounded by the row at the piece's start of the joint with the
                // largest |q′_j|/ā_j there: |q′_j λ̈ + q″_j b| ≤ ā_j (one division).
                let (a_dq, a_d2q) = (a.dq.head::<N>(), a.d2q.head::<N>());
                let (mut best, mut jb) = (0.0, 0);
                for j in 0..N {
                    let r = a_dq[j].abs() * inv_a[j];
                    if r > best {
                        (best, jb) = (r, j);
                    }
                }
                // |λ̈| ≤ amax_path = num/best.
                let num = 1.0 + a_d2q[jb].abs() * bmax * inv_a[jb];
                let models: [AccelModel; N] =
                    std::array::from_fn(|i| joint_model::<N>(a, b, i, len));
                // The excess (5·amax_path·bend + bmax·jerk/len)/ā_i against
                // 8·ACCEL_EXCESS, multiplied through by best·len: no division on the
                // common path, where no row is added.
                let limit = 8.0 * ACCEL_EXCESS * best * len;
                let terms: [(f64, f64); N] = std::array::from_fn(|i| models[i].excess_terms());
                let excess: [f64; N] = std::array::from_fn(|i| {
                    let (bend, jerk) = terms[i];
                    (5.0 * num * bend * len + bmax * jerk * best) * inv_a[i]
                });
                if best > 0.0 && excess.iter().all(|&x| x <= limit) {
                    continue;
                }
                let (inv_best, inv_len) = (1.0 / best, 1.0 / len);
                for (i, model) in models.iter().enumerate() {
                    let pieces = if best > 0.0 && excess[i] <= limit {
                        continue;
                    } else if best > 0.0 && excess[i] <= 4.0 * limit {
                        // Two sub-pieces leave a quarter of the excess: the common case, with
                        // no division or square root.
                        2
                    } else {
                        let (bend, jerk) = terms[i];
                        // The excess over 8·ACCEL_EXCESS (a NaN bound splits as far as
                        // allowed).
                        let e = (5.0 * num * inv_best * bend + bmax * jerk * inv_len)
                            * inv_a[i]
                            * INV_EXCESS_8;
                        if e <= 1.0 {
                            continue;
                        }
                        split_count(e.sqrt())
                    };
                    let (cubic, step) = (model.cubic(), SPLIT_STEPS[pieces]);
                    for j in 1..pieces {
                        let t = j as f64 * step;
                        let s = sa + t * (sb - sa);
                        let (dq, d2q) = cubic.at(t, inv_len);
                        rows.push(Row::acceleration(dq, d2q, s, inv_2h, inv_a[i]));
                    }
                }
            }
        }
    }
}

/// Relative error (of v̄_i and ā_i) the cubic Hermite model of q′ may leave in the velocity
/// bound and the acceleration rows built from it inside a piece. Where the estimate is larger,
/// the piece is cut into sub-pieces at exact joint states.
pub const MODEL_ERROR: f64 = 1e-4;

/// Most sub-pieces a piece is cut into at exact joint states.
const MAX_EXACT_SPLITS: usize = 16;

/// A piece's cubic Hermite model of q′ by its third derivative: L³·q⁗ per joint (q⁗ is constant
/// on the piece), and L.
type Fourth<const N: usize> = ([f64; N], f64);

/// Joint i's [`AccelModel`] on a piece from `a` to `b`, `len` long.
#[inline(always)]
fn joint_model<const N: usize>(a: &JointState, b: &JointState, i: usize, len: f64) -> AccelModel {
    let (a_dq, a_d2q) = (a.dq.head::<N>(), a.d2q.head::<N>());
    let (b_dq, b_d2q) = (b.dq.head::<N>(), b.d2q.head::<N>());
    AccelModel {
        f0: a_dq[i],
        m0: a_d2q[i] * len,
        f1: b_dq[i],
        m1: b_d2q[i] * len,
    }
}

/// The [`Fourth`] of a piece from `a` to `b`, `len` long.
#[inline(always)]
fn model_fourth<const N: usize>(a: &JointState, b: &JointState, len: f64) -> Fourth<N> {
    (
        std::array::from_fn(|i| joint_model::<N>(a, b, i, len).fourth()),
        len,
    )
}

/// What [`model_check`] carries from one interval to the next: the last piece of the interval
/// and the first of the next, where the one runs on into the other (no knot at the sample
/// between).
#[derive(Clone, Copy)]
struct Carry<const N: usize> {
    last: Option<Fourth<N>>,
    next_first: Option<Fourth<N>>,
}

impl<const N: usize> Carry<N> {
    const NONE: Self = Self {
        last: None,
        next_first: None,
    };
}

/// The first piece of interval `k1`, from sample k1 to the first knot in the interval or to
/// its end (as [`cut_points`] cuts it); `later_knots` starts at the knots of interval k1.
fn first_piece<const N: usize>(
    states: &[JointState],
    later_knots: &[KnotState],
    k1: usize,
) -> Fourth<N> {
    let h = states[k1 + 1].lambda - states[k1].lambda;
    let (end, fraction) = match later_knots.first() {
        Some(knot) if knot.interval == k1 && knot.fraction < 1.0 - 1e-12 => {
            (&knot.before, knot.fraction)
        }
        Some(knot) if knot.interval == k1 => (&knot.before, 1.0),
        _ => (&states[k1 + 1], 1.0),
    };
    model_fourth(&states[k1], end, fraction * h)
}

/// 1/384 and 1/249: the cubic Hermite model's largest errors on q′ and q″ are q⁽⁵⁾L⁴/384 and
/// q⁽⁵⁾L³/249 (the latter rounded down from 24·6√3 = 249.4).
const INV_384: f64 = 1.0 / 384.0;
const INV_249: f64 = 1.0 / 249.0;

/// The pieces of interval k (as indices of its `cuts`' windows) where the cubic Hermite model
/// of q′ may put the velocity bound or the acceleration rows off by more than
/// [`MODEL_ERROR`], each with the number of sub-pieces it needs.
///
/// On a piece of length L the model's error is q⁽⁵⁾/24 · (tL)²((1 − t)L)², at most
/// q⁽⁵⁾L⁴/384 on q′ (at the midpoint) and q⁽⁵⁾L³/249 on q″. q⁽⁵⁾ is estimated from the jump
/// of the model's q⁗ to a neighbouring piece across a sample that is not a knot: the two
/// models' q⁗ at their common end are off by ±q⁽⁵⁾L/2 each, so the jump is q⁽⁵⁾(L + L′)/2.
/// A piece without such a neighbour (knots or path ends on both sides) is compared with the
/// exact joint state at its midpoint. The estimate is doubled (q⁽⁵⁾ varies along the piece),
/// and turned into a bound on each limit with λ̇² ≤ B, the larger velocity bound at the
/// interval's samples, and |λ̈| ≤ (1 + B·max_j |q″_j|/ā_j)/max_j |q′_j|/ā_j from the
/// acceleration rows at the piece's start. The error falls at least as L³: a piece over the limit is
/// cut into ⌈∛(estimate/MODEL_ERROR)⌉ sub-pieces, at most [`MAX_EXACT_SPLITS`].
///
/// `carry` brings interval k − 1's pieces in and takes interval k's out; `later_knots`
/// starts at interval k + 1's knots.
///
/// # Errors
/// [`SolveError::Kinematics`] when the exact state at a midpoint cannot be found.
fn model_check<const N: usize>(
    env: &Env<'_, N>,
    path: &JointPath,
    k: usize,
    h: f64,
    cuts: &[Cut<'_>],
    carry: &mut Carry<N>,
    later_knots: &[KnotState],
) -> Result<Vec<(usize, usize)>, SolveError> {
    let states = env.states;
    let pieces = cuts.len() - 1;
    // The last piece runs on into interval k + 1 unless a knot sits at sample k + 1.
    let runs_on = std::ptr::eq(cuts[pieces].before, &states[k + 1]) && k + 2 < states.len();
    let Carry {
        last: left,
        next_first: own_first,
    } = std::mem::replace(carry, Carry::NONE);
    let b_max = env.sample_w[k].max(env.sample_w[k + 1]);
    let root_b = b_max.sqrt();
    let mut out = Vec::new();
    for j in 0..pieces {
        let (a, b) = (cuts[j].after, cuts[j + 1].before);
        let len = (cuts[j + 1].fraction - cuts[j].fraction) * h;
        if len <= 0.0 {
            continue;
        }
        let piece = match own_first {
            Some(first) if j == 0 && left.is_some() => first,
            _ => model_fourth::<N>(a, b, len),
        };
        let mut neighbours: [Option<Fourth<N>>; 2] = [None, None];
        if j == 0 {
            neighbours[0] = left;
        }
        if j + 1 == pieces && runs_on {
            let next = first_piece::<N>(states, later_knots, k + 1);
            neighbours[1] = Some(next);
            *carry = Carry {
                last: Some(piece),
                next_first: Some(next),
            };
        }
        let (weights, best) = error_weights(env, a, len, b_max, root_b);
        let rate: [f64; N] = if neighbours.iter().any(Option::is_some) {
            // Within the limit, multiplied through by the lengths: no division on the
            // common path.
            let within = neighbours
                .iter()
                .flatten()
                .all(|other| within_limit(&piece, other, &weights, best));
            if within {
                continue;
            }
            jump_rates(&piece, &neighbours)
        } else {
            let mid = 0.5 * (cuts[j].fraction + cuts[j + 1].fraction);
            let exact = path.state_in_interval(k, mid)?;
            let (inv_len, scale) = (1.0 / len, 2.0 * 384.0 / (len * len * len * len));
            std::array::from_fn(|i| {
                let (model, _) = joint_model::<N>(a, b, i, len).cubic().at(0.5, inv_len);
                (exact.dq[i] - model).abs() * scale
            })
        };
        // The largest error; NaN (an unbounded speed) counts as too large.
        let mut worst: f64 = 0.0;
        for i in 0..N {
            let e = rate[i] * weights[i] / best;
            if e.is_nan() && rate[i] != 0.0 {
                worst = f64::INFINITY;
            } else if e > worst {
                worst = e;
            }
        }
        if worst > MODEL_ERROR {
            let split = if worst.is_finite() {
                ((worst / MODEL_ERROR).cbrt().ceil() as usize).clamp(2, MAX_EXACT_SPLITS)
            } else {
                MAX_EXACT_SPLITS
            };
            out.push((j, split));
        }
    }
    Ok(out)
}

/// Per joint, the relative error (of v̄_i or ā_i, whichever is larger) per unit of 2·q⁽⁵⁾ on a
/// piece `len` long starting at `a`, times `best`; and `best` (the largest |q′_j|/ā_j there, or
/// 1 with velocity limits alone). The velocity ratio's error is L⁴/384·√B/v̄_i, the
/// acceleration's (|λ̈|·L⁴/384 + B·L³/249)/ā_i, with λ̇² ≤ `b_max` = B (`root_b` = √B) and
/// |λ̈| ≤ (1 + B·max_j |q″_j|/ā_j)/best, from the acceleration rows at the piece's start
/// (plain maxima, no branch on which joint sets them).
#[inline(always)]
fn error_weights<const N: usize>(
    env: &Env<'_, N>,
    a: &JointState,
    len: f64,
    b_max: f64,
    root_b: f64,
) -> ([f64; N], f64) {
    let l3 = len * len * len;
    let l4 = l3 * len;
    let velocity = l4 * INV_384 * root_b;
    match &env.inv_a {
        Some(inv_a) => {
            let (a_dq, a_d2q) = (a.dq.head::<N>(), a.d2q.head::<N>());
            let (mut best, mut bend) = (0.0_f64, 0.0_f64);
            for j in 0..N {
                best = best.max(a_dq[j].abs() * inv_a[j]);
                bend = bend.max(a_d2q[j].abs() * inv_a[j]);
            }
            let num = 1.0 + bend * b_max;
            let accel = num * l4 * INV_384 + best * b_max * l3 * INV_249;
            let weights =
                std::array::from_fn(|i| (velocity * env.inv_v[i] * best).max(accel * inv_a[i]));
            (weights, best)
        }
        None => (std::array::from_fn(|i| velocity * env.inv_v[i]), 1.0),
    }
}

/// Whether the error estimated from the jump between `piece` and `other` is within
/// [`MODEL_ERROR`] on every joint, given [`error_weights`]: 2·q⁽⁵⁾ = 4|q⁗ − q⁗′|/(L + L′),
/// tested multiplied through by L³L′³(L + L′)·best. An underflow or NaN is not within.
#[inline(always)]
fn within_limit<const N: usize>(
    piece: &Fourth<N>,
    other: &Fourth<N>,
    weights: &[f64; N],
    best: f64,
) -> bool {
    let ((p, l), (q, m)) = (piece, other);
    let (l3, m3) = (l * l * l, m * m * m);
    let limit = MODEL_ERROR * best * l3 * m3 * (l + m);
    (0..N).all(|i| 4.0 * (p[i] * m3 - q[i] * l3).abs() * weights[i] <= limit)
}

/// 2·q⁽⁵⁾ per joint from the jumps of q⁗ to the `neighbours` there are (the larger).
fn jump_rates<const N: usize>(piece: &Fourth<N>, neighbours: &[Option<Fourth<N>>; 2]) -> [f64; N] {
    let (p, l) = piece;
    let mut rate = [0.0_f64; N];
    for (q, m) in neighbours.iter().flatten() {
        let (inv_l3, inv_m3) = (1.0 / (l * l * l), 1.0 / (m * m * m));
        let scale = 4.0 / (l + m);
        for i in 0..N {
            let r = (p[i] * inv_l3 - q[i] * inv_m3).abs() * scale;
            rate[i] = if r > rate[i] { r } else { rate[i] };
        }
    }
    rate
}

/// The exact joint states at which the pieces `refine` lists (index, sub-pieces) are cut, with
/// the piece each belongs to and its fraction of interval k, in order.
///
/// # Errors
/// [`SolveError::Kinematics`] when a state cannot be found.
fn exact_states(
    path: &JointPath,
    k: usize,
    cuts: &[Cut<'_>],
    refine: &[(usize, usize)],
) -> Result<Vec<(usize, f64, JointState)>, SolveError> {
    let mut out = Vec::new();
    for &(j, pieces) in refine {
        let (sa, sb) = (cuts[j].fraction, cuts[j + 1].fraction);
        for m in 1..pieces {
            let s = sa + (sb - sa) * m as f64 / pieces as f64;
            out.push((j, s, path.state_in_interval(k, s)?));
        }
    }
    Ok(out)
}

/// `cuts` with the exact states of [`exact_states`] as further cuts (one state on both sides).
fn with_exact_cuts<'c>(cuts: &[Cut<'c>], extra: &'c [(usize, f64, JointState)]) -> Vec<Cut<'c>> {
    let mut out = Vec::with_capacity(cuts.len() + extra.len());
    let mut rest = extra.iter().peekable();
    for (j, cut) in cuts.iter().enumerate() {
        out.push(*cut);
        while let Some((_, fraction, state)) = rest.next_if(|e| e.0 == j) {
            out.push(Cut {
                fraction: *fraction,
                before: state,
                after: state,
            });
        }
    }
    out
}

/// A cut of an interval at `fraction`: the joint state from before and from after it.
#[derive(Clone, Copy)]
struct Cut<'p> {
    fraction: f64,
    before: &'p JointState,
    after: &'p JointState,
}

/// The cuts of interval k, from s = 0 to s = 1 with the curve's `knots` in the interval in
/// between (a knot at s = 1 gives the before-state there).
fn cut_points<'p>(
    states: &'p [JointState],
    k: usize,
    knots: &'p [KnotState],
    discrete: bool,
    cuts: &mut Vec<Cut<'p>>,
) {
    cuts.clear();
    let at = |fraction, st| Cut {
        fraction,
        before: st,
        after: st,
    };
    cuts.push(at(0.0, &states[k]));
    let mut end = at(1.0, &states[k + 1]);
    for knot in knots {
        if knot.fraction >= 1.0 - 1e-12 {
            end.before = &knot.before;
        } else {
            cuts.push(Cut {
                fraction: knot.fraction,
                before: &knot.before,
                after: &knot.after,
            });
        }
    }
    // The discrete representation's q′, q″ are the interval's, at both of its ends.
    if discrete {
        end.before = &states[k];
    }
    cuts.push(end);
}

/// Stands for an infinite cap in [`Problem::essential_halves`].
const BOX: f64 = 1e12;

/// Relative excess of an acceleration limit that the rows may leave between two of their
/// points δλ apart, by the bound δλ²/8·|d²q̈/dλ²|/ā with q‴, q⁗ from the piece's cubic Hermite
/// model of q′, λ̇² bounded by the velocity caps and |λ̈| by the acceleration limits there.
pub const ACCEL_EXCESS: f64 = 5e-4;

/// Most sub-pieces a piece is split into for the acceleration rows.
const MAX_ACCEL_SPLITS: usize = 16;

/// 1/(8·[`ACCEL_EXCESS`]): the excess bound is compared against 8·ACCEL_EXCESS.
const INV_EXCESS_8: f64 = 1.0 / (8.0 * ACCEL_EXCESS);

/// 1/m for a piece split into m sub-pieces (index 0 unused).
const SPLIT_STEPS: [f64; MAX_ACCEL_SPLITS + 1] = {
    let mut steps = [0.0; MAX_ACCEL_SPLITS + 1];
    let mut m = 1;
    while m <= MAX_ACCEL_SPLITS {
        steps[m] = 1.0 / m as f64;
        m += 1;
    }
    steps
};

/// ⌈x⌉ sub-pieces, at most [`MAX_ACCEL_SPLITS`] (and that many for a NaN x), without a call
/// to libm's `ceil`.
#[inline(always)]
fn split_count(x: f64) -> usize {
    if x.is_nan() || x >= MAX_ACCEL_SPLITS as f64 {
        return MAX_ACCEL_SPLITS;
    }
    let whole = x as usize;
    whole + usize::from((whole as f64) < x)
}

/// Joint i's q′ on one piece as the cubic Hermite interpolant of its end values q′ and
/// one-sided slopes q″, in the piece's fraction t ∈ [0, 1].
struct AccelModel {
    /// p(t) = q′: values and slopes × length at both ends.
    f0: f64,
    m0: f64,
    f1: f64,
    m1: f64,
}

impl AccelModel {
    /// The model in powers of t: q′ = c₀ + c₁t + c₂t² + c₃t³.
    #[inline(always)]
    fn cubic(&self) -> Cubic {
        let d = self.f1 - self.f0;
        Cubic([
            self.f0,
            self.m0,
            3.0 * d - 2.0 * self.m0 - self.m1,
            -2.0 * d + self.m0 + self.m1,
        ])
    }

    /// (bend, jerk) = (len²·max|q‴|, len³·|q⁗|) over the piece, q‴ and q⁗ from the cubic
    /// Hermite model (q‴ is linear on it, largest at an end). Where q̈_i = q′_i λ̈ + q″_i λ̇²
    /// with λ̈ constant and λ̇² linear in λ, |λ̈| ≤ A and λ̇² ≤ B, len² times a bound on
    /// |d²q̈_i/dλ²| = |5 q‴ λ̈ + q⁗ λ̇²| is 5·A·bend + B·jerk/len, and a row spacing of len/m
    /// leaves at most that/(8m²) between rows.
    #[inline(always)]
    fn excess_terms(&self) -> (f64, f64) {
        let d = self.f0 - self.f1;
        // len²·q‴ at the ends, p″(0) and p″(1).
        let p2_0 = -6.0 * d - 4.0 * self.m0 - 2.0 * self.m1;
        let p2_1 = 6.0 * d + 2.0 * self.m0 + 4.0 * self.m1;
        (p2_0.abs().max(p2_1.abs()), self.fourth().abs())
    }

    /// len³·q⁗ = p‴, constant on the piece.
    #[inline(always)]
    fn fourth(&self) -> f64 {
        12.0 * (self.f0 - self.f1) + 6.0 * (self.m0 + self.m1)
    }
}

/// A cubic in powers of the piece's fraction t, c₀ + c₁t + c₂t² + c₃t³.
struct Cubic([f64; 4]);

impl Cubic {
    /// (q′, q″) at fraction t, for a piece 1/`inv_len` long.
    #[inline(always)]
    fn at(&self, t: f64, inv_len: f64) -> (f64, f64) {
        let [c0, c1, c2, c3] = self.0;
        let value = ((c3 * t + c2) * t + c1) * t + c0;
        let slope = (3.0 * c3 * t + 2.0 * c2) * t + c1;
        (value, slope * inv_len)
    }
}

/// Halvings of a piece allowed while W bends too much for one chord.
const MAX_HALVINGS: u32 = 6;

/// A dip above this fraction of W at the segment's ends asks for a halving.
const DIP_FRACTION: f64 = 0.02;

/// The velocity bound W = min_i v̄_i²/q′_i² on one piece, q′_i/v̄_i modelled by the cubic
/// Hermite interpolant of its end values and one-sided slopes q″_i/v̄_i.
struct VelocityModel<const N: usize> {
    /// Per joint: value and slope × length at the start, value and slope × length at the end.
    ends: [[f64; 4]; N],
}

/// Σ_j basis_j · ends_j: a Hermite model (or its slope) at a point from its four end terms.
#[inline(always)]
fn combine(basis: &[f64; 4], ends: &[f64; 4]) -> f64 {
    basis[0] * ends[0] + basis[1] * ends[1] + basis[2] * ends[2] + basis[3] * ends[3]
}

/// W at a point of a piece, and the joint that bounds it there.
#[derive(Clone, Copy)]
struct Bound {
    w: f64,
    joint: usize,
}

/// The largest of `r` and its index, the first where several tie: plain comparisons (no NaN
/// here), one instruction each, unlike `f64::max`.
#[inline(always)]
fn largest<const N: usize>(r: &[f64; N]) -> (f64, usize) {
    let (mut m, mut index) = (r[0], 0);
    for (i, &v) in r.iter().enumerate().skip(1) {
        (m, index) = if v > m { (v, i) } else { (m, index) };
    }
    (m, index)
}

/// The cubic Hermite basis at fraction t, in the order of [`VelocityModel::ends`].
#[inline(always)]
fn hermite_basis(t: f64) -> [f64; 4] {
    let (t2, t3) = (t * t, t * t * t);
    [
        2.0 * t3 - 3.0 * t2 + 1.0,
        t3 - 2.0 * t2 + t,
        3.0 * t2 - 2.0 * t3,
        t3 - t2,
    ]
}

impl<const N: usize> VelocityModel<N> {
    fn new(a: &JointState, b: &JointState, len: f64, inv_v: &[f64; N]) -> Self {
        let (a_dq, a_d2q) = (a.dq.head::<N>(), a.d2q.head::<N>());
        let (b_dq, b_d2q) = (b.dq.head::<N>(), b.d2q.head::<N>());
        let ends = std::array::from_fn(|i| {
            let s = inv_v[i];
            [
                a_dq[i] * s,
                a_d2q[i] * s * len,
                b_dq[i] * s,
                b_d2q[i] * s * len,
            ]
        });
        Self { ends }
    }

    /// W at fraction t: the reciprocal of max_i (q′_i/v̄_i)².
    #[inline(always)]
    fn bound(&self, t: f64) -> f64 {
        self.bound_by(t).w
    }

    /// W at fraction t and the joint that bounds it there.
    #[inline(always)]
    fn bound_by(&self, t: f64) -> Bound {
        let h = hermite_basis(t);
        let (m, joint) = largest(&self.ends.map(|e| {
            let v = combine(&h, &e);
            v * v
        }));
        Bound { w: 1.0 / m, joint }
    }

    /// W_i = 1/(q′_i/v̄_i)² of each joint at fraction t (W is their minimum).
    fn bounds(&self, t: f64) -> [f64; N] {
        let h = hermite_basis(t);
        self.ends.map(|e| {
            let v = combine(&h, &e);
            1.0 / (v * v)
        })
    }

    /// dW_i/dt of joint i at fraction t: −2 r′/r³ for r = q′_i/v̄_i.
    fn slope(&self, i: usize, t: f64) -> f64 {
        let e = &self.ends[i];
        // At the piece's ends, its values and slopes themselves (most segments are whole pieces).
        if t == 0.0 {
            return -2.0 * e[1] / (e[0] * e[0] * e[0]);
        }
        if t == 1.0 {
            return -2.0 * e[3] / (e[2] * e[2] * e[2]);
        }
        let h = hermite_basis(t);
        let t2 = t * t;
        let dh = [
            6.0 * t2 - 6.0 * t,
            3.0 * t2 - 4.0 * t + 1.0,
            6.0 * t - 6.0 * t2,
            3.0 * t2 - 2.0 * t,
        ];
        let (v, dv) = (combine(&h, e), combine(&dh, e));
        -2.0 * dv / (v * v * v)
    }

    /// Emits (t, allowed b) at the ends of segments of [0, 1] (where W is `w0` and `w1`) such
    /// that a linear b below the allowed values stays below W over each segment.
    fn emit_rows(&self, w0: f64, w1: f64, emit: &mut impl FnMut(f64, f64)) {
        let w = [
            self.end_bound(0, w0),
            self.bound_by(0.25),
            self.bound_by(0.5),
            self.bound_by(0.75),
            self.end_bound(2, w1),
        ];
        self.rows(0.0, 1.0, (w0, w1), w, 0, emit);
    }

    /// W = `w` at the piece's start (`value` 0) or end (`value` 2, the index of the end's
    /// q′_i/v̄_i in [`Self::ends`]), and the joint that bounds it there: the largest
    /// (q′_i/v̄_i)², as [`Self::bound_by`] finds it, without its division.
    #[inline(always)]
    fn end_bound(&self, value: usize, w: f64) -> Bound {
        let (_, joint) = largest(&self.ends.map(|e| e[value] * e[value]));
        Bound { w, joint }
    }

    /// As [`emit_rows`](Self::emit_rows) on [t0, t1], given W at its ends, `ends`, and W and
    /// the joint bounding it at the ends and quarter points, `w`. The dip of W below its chord
    /// is looked for at the quarter points; where it is small, also at the top of the parabola
    /// through the largest and its neighbours, and at each end, through the end's value and
    /// slope and its neighbour (see [`Self::joint_top`]). Where the joint that bounds W is not
    /// the same at all five points, W has kinks there: then each joint's own W_i, smooth, is
    /// looked at so, at the eighth points. A halving reuses the eighth points as its quarter
    /// points. The quarter points alone (until 2026-12-20) could miss the top by a third of
    /// the dip where W bends unevenly, as where the bounding joint changes inside the segment:
    /// a 6-link arm's file broke v̄ by 0.18 % between samples so.
    fn rows(
        &self,
        t0: f64,
        t1: f64,
        ends: (f64, f64),
        w: [Bound; 5],
        depth: u32,
        emit: &mut impl FnMut(f64, f64),
    ) {
        let (w0, w1) = ends;
        let chord = |f: f64| w0 + f * (w1 - w0);
        let d: [f64; 5] = std::array::from_fn(|j| match j {
            0 | 4 => 0.0,
            _ => chord(0.25 * j as f64) - w[j].w,
        });
        let mut dip: f64 = d[1].max(d[2]).max(d[3]).max(0.0);
        let small = w0.min(w1);
        let halve = |dip: f64| dip > DIP_FRACTION * small && depth < MAX_HALVINGS;
        let q = 0.125 * (t1 - t0);
        let at = |j: f64| self.bound_by(t0 + j * q);
        if !halve(dip) && w0.is_finite() && w1.is_finite() {
            let joint = w[0].joint;
            let top = if w.iter().all(|b| b.joint == joint) {
                self.joint_top(joint, &d, (t0, t1), ends)
            } else {
                // Kinks: each joint on its own, at the eighth points.
                let all = [0, 1, 2, 3, 4, 5, 6, 7, 8].map(|j| self.bounds(t0 + j as f64 * q));
                let mut top: Option<(f64, f64)> = None;
                for i in 0..N {
                    let d: [f64; 9] = std::array::from_fn(|j| chord(0.125 * j as f64) - all[j][i]);
                    dip = dip.max(d[1..8].iter().fold(0.0, |m: f64, &v| m.max(v)));
                    if let Some(t) = self.joint_top(i, &d, (t0, t1), ends) {
                        top = match top {
                            Some(best) if best.0 >= t.0 => Some(best),
                            _ => Some(t),
                        };
                    }
                }
                top
            };
            // W's own dip at the top, where the top is a dip at all (below the chord).
            if let Some((value, f)) = top.filter(|&(value, _)| value > 0.0) {
                dip = dip
                    .max(value)
                    .max(chord(f) - self.bound(t0 + f * (t1 - t0)));
            }
        }
        if halve(dip) {
            let mid = 0.5 * (t0 + t1);
            let left = [w[0], at(1.0), w[1], at(3.0), w[2]];
            let right = [w[2], at(5.0), w[3], at(7.0), w[4]];
            self.rows(t0, mid, (w0, w[2].w), left, depth + 1, emit);
            self.rows(mid, t1, (w[2].w, w1), right, depth + 1, emit);
            return;
        }
        for (t, w) in [(t0, w0), (t1, w1)] {
            let allowed = (w - dip).max(1e-9 * small);
            if allowed.is_finite() {
                emit(t, allowed);
            }
        }
    }

    /// The top (dip, fraction of the segment) of joint i's dip below the chord from W = `w0` at
    /// t0 to `w1` at t1, from its dips `d` at evenly spaced points (ends included): the higher of
    /// the top of the parabola through the largest inner dip and its neighbours, and at each
    /// end the top of the parabola through the end's dip and slope and the neighbour (both
    /// ends: they tie where the joint bounds W at both). `None` where no parabola has a top.
    #[inline]
    fn joint_top(
        &self,
        i: usize,
        d: &[f64],
        (t0, t1): (f64, f64),
        (w0, w1): (f64, f64),
    ) -> Option<(f64, f64)> {
        let last = d.len() - 1;
        let step = 1.0 / last as f64;
        let mut j = 1;
        for m in 2..last {
            if d[m] > d[j] {
                j = m;
            }
        }
        let (mut top, mut at) = (f64::NEG_INFINITY, 0.0);
        let (dl, dc, dr) = (d[j - 1], d[j], d[j + 1]);
        let curve = dl - 2.0 * dc + dr;
        if curve < 0.0 {
            let u = (0.5 * (dl - dr) / curve).clamp(-1.0, 1.0);
            top = dc + 0.5 * (dr - dl) * u + 0.5 * curve * u * u;
            at = step * (j as f64 + u);
        }
        // At an end, where W_i falls away from the chord there.
        for (end, next, sign) in [(0, 1, 1.0), (last, last - 1, -1.0)] {
            let f_end = step * end as f64;
            let slope = sign * ((w1 - w0) - self.slope(i, t0 + f_end * (t1 - t0)) * (t1 - t0));
            let c = (d[next] - d[end] - step * slope) / (step * step);
            if slope > 0.0 && c < 0.0 {
                let g = (-slope / (2.0 * c)).min(step);
                let value = d[end] + slope * g + c * g * g;
                if value > top {
                    (top, at) = (value, f_end + sign * g);
                }
            }
        }
        top.is_finite().then_some((top, at))
    }
}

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
    use super::{
        hermite_basis, model_fourth, split_count, AccelModel, VelocityModel, MAX_ACCEL_SPLITS,
    };
    use pacer_kinematics::{JointState, Joints};

    /// A one-joint state with q′ = `dq`, q″ = `d2q` (the rest unused here).
    fn state(dq: f64, d2q: f64) -> JointState {
        JointState {
            lambda: 0.0,
            q: Joints::from_fn(1, |_| 0.0),
            dq: Joints::from_fn(1, |_| dq),
            d2q: Joints::from_fn(1, |_| d2q),
            task_rate: [0.0; 3],
            point: [0.0; 2],
            normal: [1.0, 0.0],
            wrist_radius: 1.0,
        }
    }

    #[test]
    fn the_jump_of_the_model_fourth_derivative_measures_the_fifth() {
        // q′ = f(λ) a quartic: f⁽⁴⁾ = q⁽⁵⁾ = 24·c4 everywhere. Two pieces [0, L] and [L, L + M]
        // meeting at L: their cubic Hermite models' q⁗ differ by q⁽⁵⁾(L + M)/2, and the model's
        // q′ at the midpoint of a piece is off by q⁽⁵⁾L⁴/384: the closed forms model_check uses.
        let c = [0.3, -1.1, 0.7, 2.0, 1.7];
        let f = |x: f64| c[0] + x * (c[1] + x * (c[2] + x * (c[3] + x * c[4])));
        let df = |x: f64| c[1] + x * (2.0 * c[2] + x * (3.0 * c[3] + x * 4.0 * c[4]));
        let fifth = 24.0 * c[4];
        let (l, m) = (0.3, 0.5);
        let at = |x: f64| state(f(x), df(x));
        let (p, pl) = model_fourth::<1>(&at(0.0), &at(l), l);
        let (q, qm) = model_fourth::<1>(&at(l), &at(l + m), m);
        let jump = q[0] / (qm * qm * qm) - p[0] / (pl * pl * pl);
        assert!((jump - fifth * (l + m) / 2.0).abs() < 1e-9, "{jump}");
        let (a, b) = (at(0.0), at(l));
        let model = 0.5 * (a.dq[0] + b.dq[0]) + 0.125 * l * (a.d2q[0] - b.d2q[0]);
        let error = f(0.5 * l) - model;
        assert!(
            (error.abs() - fifth * l.powi(4) / 384.0).abs() < 1e-12,
            "{error}"
        );
    }

    #[test]
    fn the_power_form_is_the_hermite_model() {
        let model = AccelModel {
            f0: 0.7,
            m0: -1.3,
            f1: -0.4,
            m1: 2.1,
        };
        let (cubic, len) = (model.cubic(), 0.25);
        let ends = [model.f0, model.m0, model.f1, model.m1];
        for j in 0..=20 {
            let t = j as f64 / 20.0;
            let b = hermite_basis(t);
            let value: f64 = (0..4).map(|i| b[i] * ends[i]).sum();
            // The basis' derivatives in t, then d/dλ = (d/dt)/len.
            let db = [
                6.0 * t * t - 6.0 * t,
                3.0 * t * t - 4.0 * t + 1.0,
                6.0 * t - 6.0 * t * t,
                3.0 * t * t - 2.0 * t,
            ];
            let slope: f64 = (0..4).map(|i| db[i] * ends[i]).sum::<f64>() / len;
            let (v, s) = cubic.at(t, 1.0 / len);
            assert!((v - value).abs() < 1e-14, "t = {t}: {v} against {value}");
            assert!((s - slope).abs() < 1e-13, "t = {t}: {s} against {slope}");
        }
    }

    #[test]
    fn split_counts_round_up_and_saturate() {
        assert_eq!(split_count(0.3), 1);
        assert_eq!(split_count(1.0), 1);
        assert_eq!(split_count(1.0 + 1e-12), 2);
        assert_eq!(split_count(15.5), 16);
        assert_eq!(split_count(1e9), MAX_ACCEL_SPLITS);
        assert_eq!(split_count(f64::NAN), MAX_ACCEL_SPLITS);
        assert_eq!(split_count(f64::INFINITY), MAX_ACCEL_SPLITS);
    }

    #[test]
    fn hermite_basis_reproduces_a_cubic() {
        let f = |x: f64| 1.0 + 3.0 * x - 3.0 * x * x + 0.5 * x * x * x;
        let df = |x: f64| 3.0 - 6.0 * x + 1.5 * x * x;
        let (x0, len) = (0.5, 2.0);
        let ends = [f(x0), df(x0) * len, f(x0 + len), df(x0 + len) * len];
        for j in 0..=10 {
            let t = j as f64 / 10.0;
            let b = hermite_basis(t);
            let h: f64 = (0..4).map(|i| b[i] * ends[i]).sum();
            assert!((h - f(x0 + len * t)).abs() < 1e-13);
        }
    }

    #[test]
    fn a_linear_b_below_the_emitted_rows_stays_below_the_bound() {
        // Random models of two joints' q′/v̄ on a piece (values and slopes at both ends), so
        // that the joint bounding W may change inside it: on every segment the rows cover, the
        // chord of the allowed values stays below W = 1/max_i (q′_i/v̄_i)², looked at densely.
        // With the dip taken at the quarter points alone (as until 2026-12-20), 706 of these
        // 2000 models broke W, by up to 17 %; now the worst is 3.7e-5 above it.
        let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut uniform = |lo: f64, hi: f64| {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            lo + (hi - lo) * ((seed >> 11) as f64 / (1u64 << 53) as f64)
        };
        let mut worst: f64 = 0.0;
        for _ in 0..2000 {
            let ends = std::array::from_fn(|_| {
                [
                    uniform(0.2, 1.0),
                    uniform(-1.5, 1.5),
                    uniform(0.2, 1.0),
                    uniform(-1.5, 1.5),
                ]
            });
            let model = VelocityModel::<2> { ends };
            let mut emitted = Vec::new();
            model.emit_rows(model.bound(0.0), model.bound(1.0), &mut |t, allowed| {
                emitted.push((t, allowed));
            });
            for pair in emitted.chunks(2) {
                let [(t0, a0), (t1, a1)] = [pair[0], pair[1]];
                for j in 0..=200 {
                    let f = f64::from(j) / 200.0;
                    let w = model.bound(t0 + f * (t1 - t0));
                    worst = worst.max((a0 + f * (a1 - a0)) / w - 1.0);
                }
            }
        }
        assert!(worst <= 1e-4, "{worst}");
    }
}
