//! The caps and rows of each interval: the velocity rows from the W model of each piece, the
//! acceleration rows at the cuts, and the rows inside pieces where q̈ could bend past ā.

use super::cuts::Cut;
use super::hermite::{joint_model, AccelModel};
use super::velocity::VelocityModel;
use super::Row;
use pacer_kinematics::JointState;

/// What the rows of every interval are built from.
pub(super) struct Env<'s, const N: usize> {
    pub(super) states: &'s [JointState],
    /// W_k = 1/c_k, the velocity bound on b at each sample.
    pub(super) sample_w: &'s [f64],
    pub(super) inv_v: [f64; N],
    pub(super) inv_a: Option<[f64; N]>,
    pub(super) discrete: bool,
}

/// The bound on b = λ̇² over an interval that the checks inside its pieces take where the
/// velocity caps at its samples are loose: the largest b that the acceleration rows at its
/// two ends (its first and last cut) allow there, infinite with velocity limits alone. b is
/// linear over the interval, so it stays below this bound over all of it. Where the velocity
/// limits are loose, this is far below the velocity bound, and what keeps the checks inside
/// the interval from cutting it into rows it does not need. Computed at its first use, at
/// most once per interval. The rows inside the pieces also take `top`, where lower: the
/// relaxed problem's feasible tops, where set-up has computed them (`relaxed.rs`).
pub(super) struct RowsBound {
    value: Option<f64>,
    top: f64,
}

impl RowsBound {
    /// The bound of an interval whose b no profile takes above `top`.
    pub(super) fn below(top: f64) -> Self {
        Self { value: None, top }
    }

    /// The bound for the rows inside the pieces: the end rows' bound, no more than the top.
    pub(super) fn get<const N: usize>(&mut self, env: &Env<'_, N>, cuts: &[Cut<'_>]) -> f64 {
        let rows = self.of_end_rows(env, cuts);
        if self.top < rows {
            self.top
        } else {
            rows
        }
    }

    /// The end rows' bound alone, which the model check takes.
    pub(super) fn of_end_rows<const N: usize>(
        &mut self,
        env: &Env<'_, N>,
        cuts: &[Cut<'_>],
    ) -> f64 {
        *self.value.get_or_insert_with(|| {
            env.inv_a.as_ref().map_or(f64::INFINITY, |inv_a| {
                let (first, last) = (cuts[0].after, cuts[cuts.len() - 1].before);
                accel_speed_bound(first, inv_a).max(accel_speed_bound(last, inv_a))
            })
        })
    }
}

/// The caps and rows of interval k (`h` long) from its `cuts`.
pub(super) fn interval_rows<const N: usize>(
    env: &Env<'_, N>,
    k: usize,
    h: f64,
    cuts: &[Cut<'_>],
    rows_bound: &mut RowsBound,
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
                    // A row that allows more than the acceleration rows at the interval's
                    // ends is implied by them.
                    if allowed >= rows_bound.get(env, cuts) {
                        return;
                    }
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
        cut_rows(inv_a, inv_2h, cuts, rows);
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
                // b is linear over the interval, so within the piece it is at most the
                // larger of the velocity caps at the samples.
                let mut bmax = caps[k].max(caps[k + 1]);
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
                let models: [AccelModel; N] =
                    std::array::from_fn(|i| joint_model::<N>(a, b, i, len));
                // The excess (5·amax_path·bend + bmax·jerk/len)/ā_i against
                // 8·ACCEL_EXCESS, multiplied through by best·len: no division on the
                // common path, where no row is added. |λ̈| ≤ amax_path = num/best.
                let limit = 8.0 * ACCEL_EXCESS * best * len;
                let terms: [(f64, f64); N] = std::array::from_fn(|i| models[i].excess_terms());
                let excess_under = |bmax: f64| -> (f64, [f64; N]) {
                    let num = 1.0 + a_d2q[jb].abs() * bmax * inv_a[jb];
                    let excess = std::array::from_fn(|i| {
                        let (bend, jerk) = terms[i];
                        (5.0 * num * bend * len + bmax * jerk * best) * inv_a[i]
                    });
                    (num, excess)
                };
                let within = |excess: &[f64; N]| best > 0.0 && excess.iter().all(|&x| x <= limit);
                let (mut num, mut excess) = excess_under(bmax);
                if within(&excess) {
                    continue;
                }
                let bound = rows_bound.get(env, cuts);
                if bound < bmax {
                    bmax = bound;
                    (num, excess) = excess_under(bmax);
                    if within(&excess) {
                        continue;
                    }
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

/// The acceleration rows of an interval at its `cuts`, with the one-sided q′, q″ of each
/// side (`inv_a` = 1/ā_i, `inv_2h` = 1/(2Δλ)): N at its first and last cut, 2N at each cut
/// between.
#[inline(always)]
pub(super) fn cut_rows<const N: usize>(
    inv_a: &[f64; N],
    inv_2h: f64,
    cuts: &[Cut<'_>],
    rows: &mut Vec<Row>,
) {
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
}

/// The largest b = λ̇² that the acceleration rows of `state` allow for some λ̈:
/// |q′_i λ̈ + q″_i b| ≤ ā_i for every joint i (`inv_a` = 1/ā_i, one per joint). For each b
/// those are intervals of λ̈, which meet if and only if every two of them meet (Helly's
/// theorem in one dimension), so the bound is the least over the pairs of joints of
/// (|u_i| + |u_j|)/|w_i u_j − w_j u_i|, with u = q′/ā and w = q″/ā, and 1/|w_i| for a joint
/// with q′_i = 0. Infinite where no pair bounds b.
#[inline]
pub(super) fn accel_speed_bound(state: &JointState, inv_a: &[f64]) -> f64 {
    let n = inv_a.len();
    let (dq, d2q) = (&state.dq[..n], &state.d2q[..n]);
    let mut bound = f64::INFINITY;
    for i in 0..n {
        let (ui, wi) = (dq[i] * inv_a[i], d2q[i] * inv_a[i]);
        // Plain comparisons (no NaN here), one instruction each, unlike `f64::min`.
        if ui == 0.0 && wi != 0.0 {
            let b = 1.0 / wi.abs();
            bound = if b < bound { b } else { bound };
        }
        for j in i + 1..n {
            let (uj, wj) = (dq[j] * inv_a[j], d2q[j] * inv_a[j]);
            let cross = (wi * uj - wj * ui).abs();
            if cross > 0.0 {
                let b = (ui.abs() + uj.abs()) / cross;
                bound = if b < bound { b } else { bound };
            }
        }
    }
    bound
}

/// Relative excess of an acceleration limit that the rows may leave between two of their
/// points δλ apart, by the bound δλ²/8·|d²q̈/dλ²|/ā with q‴, q⁗ from the piece's cubic Hermite
/// model of q′, λ̇² bounded by the velocity caps or, where lower, by the acceleration rows at
/// the interval's ends, and |λ̈| by the acceleration limits there.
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

#[cfg(test)]
mod tests {
    use super::{accel_speed_bound, split_count, MAX_ACCEL_SPLITS};
    use crate::seeded::Seeded;
    use pacer_kinematics::{JointState, Joints};

    /// Whether some λ̈ meets |q′_i λ̈ + q″_i b| ≤ ā_i for every joint: the intersection of
    /// each joint's interval of λ̈, taken directly.
    fn some_acceleration_fits(dq: &[f64], d2q: &[f64], amax: &[f64], b: f64) -> bool {
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for i in 0..dq.len() {
            let (p, c) = (dq[i], d2q[i] * b);
            if p == 0.0 {
                if c.abs() > amax[i] {
                    return false;
                }
                continue;
            }
            let (a, z) = ((-amax[i] - c) / p, (amax[i] - c) / p);
            lo = lo.max(a.min(z));
            hi = hi.min(a.max(z));
        }
        lo <= hi
    }

    #[test]
    fn the_bound_of_the_acceleration_rows_is_where_no_acceleration_fits_any_more() {
        // Random 3- and 6-joint states (some q′_i zero): just below the bound some λ̈ meets
        // every joint's limit, just above it none does.
        let mut seeded = Seeded::new(0x2545_f491_4f6c_dd1d);
        let mut uniform = |lo: f64, hi: f64| seeded.uniform(lo, hi);
        let mut bounded = 0;
        for case in 0..4000 {
            let n = if case % 2 == 0 { 3 } else { 6 };
            let dq: Vec<f64> = (0..n)
                .map(|i| {
                    if case % 7 == i {
                        0.0
                    } else {
                        uniform(-3.0, 3.0)
                    }
                })
                .collect();
            let d2q: Vec<f64> = (0..n).map(|_| uniform(-10.0, 10.0)).collect();
            let amax: Vec<f64> = (0..n).map(|_| uniform(0.1, 5.0)).collect();
            let inv_a: Vec<f64> = amax.iter().map(|a| 1.0 / a).collect();
            let mut state = JointState {
                lambda: 0.0,
                q: Joints::zeros(n),
                dq: Joints::zeros(n),
                d2q: Joints::zeros(n),
                task_rate: [0.0; 3],
                point: [0.0; 2],
                normal: [1.0, 0.0],
                wrist_radius: 1.0,
            };
            state.dq.copy_from_slice(&dq);
            state.d2q.copy_from_slice(&d2q);
            let bound = accel_speed_bound(&state, &inv_a);
            assert!(bound > 0.0, "case {case}");
            if bound.is_finite() {
                bounded += 1;
                let fits = |b| some_acceleration_fits(&dq, &d2q, &amax, b);
                assert!(fits(bound * (1.0 - 1e-9)), "case {case}: below {bound}");
                assert!(!fits(bound * (1.0 + 1e-6)), "case {case}: above {bound}");
            }
        }
        assert!(bounded > 3900, "{bounded}");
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
}
