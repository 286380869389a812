//! The velocity bound W between the samples: its model on a piece and the rows that keep a
//! linear b below it.

use super::hermite::{combine, hermite_basis, Cubic};
use pacer_kinematics::JointState;

/// Halvings of a piece allowed while W bends too much for one chord.
const MAX_HALVINGS: u32 = 6;

/// A dip above this fraction of W at the segment's ends asks for a halving.
const DIP_FRACTION: f64 = 0.02;

/// The velocity bound W = min_i v̄_i²/q′_i² on one piece, q′_i/v̄_i modelled by the cubic
/// Hermite interpolant of its end values and one-sided slopes q″_i/v̄_i.
pub(super) struct VelocityModel<const N: usize> {
    /// Per joint: value and slope × length at the start, value and slope × length at the end.
    ends: [[f64; 4]; N],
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

impl<const N: usize> VelocityModel<N> {
    pub(super) fn new(a: &JointState, b: &JointState, len: f64, inv_v: &[f64; N]) -> Self {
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
    pub(super) fn bound(&self, t: f64) -> f64 {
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
    pub(super) fn emit_rows(&self, w0: f64, w1: f64, emit: &mut impl FnMut(f64, f64)) {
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
            // A bump, W above both ends inside (a joint's q′ passes near zero, and W may be
            // unbounded there): the parabolas miss a dip beyond it, so W is also looked at
            // where each q′_i/v̄_i peaks.
            if w[1..4].iter().any(|b| b.w > w0.max(w1)) {
                for t in self
                    .ends
                    .iter()
                    .flat_map(|e| Cubic::hermite(e).peaks(t0, t1))
                {
                    dip = dip.max(chord((t - t0) / (t1 - t0)) - self.bound(t));
                }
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
        if dip > DIP_FRACTION * small {
            // Halved MAX_HALVINGS times and W still far from its chord: W is steep and bends
            // hard here (as where every q′_i passes near zero), and the ends' W less the dip
            // can fall orders of magnitude below W anywhere on the segment. The flat line at
            // W's least value on the segment is then the better row where it allows more at
            // the tighter end.
            let floor = self.floor(t0, t1);
            if (w0 - dip).min(w1 - dip) < (1.0 - DIP_FRACTION) * floor && floor.is_finite() {
                emit(t0, floor);
                emit(t1, floor);
                return;
            }
        }
        for (t, w) in [(t0, w0), (t1, w1)] {
            let allowed = (w - dip).max(1e-9 * small);
            if allowed.is_finite() {
                emit(t, allowed);
            }
        }
    }

    /// The least W on [t0, t1]: 1/max_i (q′_i/v̄_i)² over the segment, from each joint's
    /// cubic at the ends and where it peaks inside (exact, not sampled).
    fn floor(&self, t0: f64, t1: f64) -> f64 {
        let mut top: f64 = 0.0;
        for e in &self.ends {
            let cubic = Cubic::hermite(e);
            let value = |t: f64| cubic.value(t).abs();
            top = top.max(value(t0)).max(value(t1));
            for t in cubic.peaks(t0, t1) {
                top = top.max(value(t));
            }
        }
        1.0 / (top * top)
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

#[cfg(test)]
mod tests {
    use super::VelocityModel;
    use crate::seeded::Seeded;

    /// Each pair of (t, allowed b) that `emit_rows` gives for the whole piece, looked at
    /// `steps` + 1 times along its segment: how far its chord rises above W (relative), W's
    /// least value there, and the allowed b at its tighter end.
    fn emitted_chords(model: &VelocityModel<2>, steps: u32) -> Vec<(f64, f64, f64)> {
        let mut emitted = Vec::new();
        model.emit_rows(model.bound(0.0), model.bound(1.0), &mut |t, allowed| {
            emitted.push((t, allowed));
        });
        emitted
            .chunks(2)
            .map(|pair| {
                let [(t0, a0), (t1, a1)] = [pair[0], pair[1]];
                let (mut above, mut least) = (f64::NEG_INFINITY, f64::INFINITY);
                for j in 0..=steps {
                    let f = f64::from(j) / f64::from(steps);
                    let w = model.bound(t0 + f * (t1 - t0));
                    above = above.max((a0 + f * (a1 - a0)) / w - 1.0);
                    least = least.min(w);
                }
                (above, least, a0.min(a1))
            })
            .collect()
    }

    #[test]
    fn a_linear_b_below_the_emitted_rows_stays_below_the_bound() {
        // Random models of two joints' q′/v̄ on a piece (values and slopes at both ends), so
        // that the joint bounding W may change inside it: on every segment the rows cover, the
        // chord of the allowed values stays below W = 1/max_i (q′_i/v̄_i)², looked at densely.
        // With the dip taken at the quarter points alone (as until 2026-12-20), 706 of these
        // 2000 models broke W, by up to 17 %; now the worst is 3.7e-5 above it.
        let mut seeded = Seeded::new(0x9e37_79b9_7f4a_7c15);
        let mut uniform = |lo: f64, hi: f64| seeded.uniform(lo, hi);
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
            for (above, _, _) in emitted_chords(&VelocityModel::<2> { ends }, 200) {
                worst = worst.max(above);
            }
        }
        assert!(worst <= 1e-4, "{worst}");
    }

    #[test]
    fn where_every_joint_passes_near_zero_the_rows_stay_near_the_least_bound() {
        // Random models of two joints whose q′/v̄ both pass through zero inside the piece, near
        // the same point: W = 1/max_i (q′_i/v̄_i)² is steep and convex there and stays far
        // from its chords after every halving. Each emitted pair must keep a linear b below W
        // and allow, at its tighter end, nearly the least W on its segment. The ends' W less
        // the dip allowed as little as 1e-9 of it (on a fuzz case, a velocity row held b at
        // 1e-4 of W over an interval where every q′ changed sign, and its optimum at N = 121
        // was 4.6 times the one at N = 481); and where the quarter points saw only the bump
        // around a zero of q′, the parabolas missed the dip beyond it, and a chord of these
        // models rose to 31 times W.
        let mut seeded = Seeded::new(0x2545_f491_4f6c_dd1d);
        let mut uniform = |lo: f64, hi: f64| seeded.uniform(lo, hi);
        let (mut worst_above, mut worst_share): (f64, f64) = (0.0, f64::INFINITY);
        for _ in 0..500 {
            let (r0, r1, m0, m1) = (
                uniform(-1.0, -0.1),
                uniform(0.1, 1.0),
                uniform(0.0, 2.0),
                uniform(0.0, 2.0),
            );
            let (scale, shift) = (uniform(0.5, 2.0), uniform(-0.01, 0.01));
            let ends = [
                [r0, m0, r1, m1],
                [
                    scale * r0 + shift,
                    scale * m0,
                    scale * r1 + shift,
                    scale * m1,
                ],
            ];
            for (above, least, tighter) in emitted_chords(&VelocityModel::<2> { ends }, 400) {
                worst_above = worst_above.max(above);
                worst_share = worst_share.min(tighter / least);
            }
        }
        assert!(worst_above <= 1e-4, "{worst_above}");
        assert!(worst_share >= 0.9, "{worst_share}");
    }
}
