//! The cubic Hermite model of each joint's q′ on one piece, from its end values and one-sided
//! slopes q″.

use pacer_kinematics::JointState;

/// A piece's cubic Hermite model of q′ by its third derivative: L³·q⁗ per joint (q⁗ is constant
/// on the piece), and L.
pub(super) type Fourth<const N: usize> = ([f64; N], f64);

/// Joint i's [`AccelModel`] on a piece from `a` to `b`, `len` long.
#[inline(always)]
pub(super) fn joint_model<const N: usize>(
    a: &JointState,
    b: &JointState,
    i: usize,
    len: f64,
) -> AccelModel {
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
pub(super) fn model_fourth<const N: usize>(a: &JointState, b: &JointState, len: f64) -> Fourth<N> {
    (
        std::array::from_fn(|i| joint_model::<N>(a, b, i, len).fourth()),
        len,
    )
}

/// Σ_j basis_j · ends_j: a Hermite model (or its slope) at a point from its four end terms.
#[inline(always)]
pub(super) fn combine(basis: &[f64; 4], ends: &[f64; 4]) -> f64 {
    basis[0] * ends[0] + basis[1] * ends[1] + basis[2] * ends[2] + basis[3] * ends[3]
}

/// The cubic Hermite basis at fraction t, in the order of [`VelocityModel::ends`](super::velocity::VelocityModel::ends).
#[inline(always)]
pub(super) fn hermite_basis(t: f64) -> [f64; 4] {
    let (t2, t3) = (t * t, t * t * t);
    [
        2.0 * t3 - 3.0 * t2 + 1.0,
        t3 - 2.0 * t2 + t,
        3.0 * t2 - 2.0 * t3,
        t3 - t2,
    ]
}

/// Joint i's q′ on one piece as the cubic Hermite interpolant of its end values q′ and
/// one-sided slopes q″, in the piece's fraction t ∈ [0, 1].
pub(super) struct AccelModel {
    /// p(t) = q′: values and slopes × length at both ends.
    f0: f64,
    m0: f64,
    f1: f64,
    m1: f64,
}

impl AccelModel {
    /// The model in powers of t: q′ = c₀ + c₁t + c₂t² + c₃t³.
    #[inline(always)]
    pub(super) fn cubic(&self) -> Cubic {
        Cubic::hermite(&[self.f0, self.m0, self.f1, self.m1])
    }

    /// (bend, jerk) = (len²·max|q‴|, len³·|q⁗|) over the piece, q‴ and q⁗ from the cubic
    /// Hermite model (q‴ is linear on it, largest at an end). Where q̈_i = q′_i λ̈ + q″_i λ̇²
    /// with λ̈ constant and λ̇² linear in λ, |λ̈| ≤ A and λ̇² ≤ B, len² times a bound on
    /// |d²q̈_i/dλ²| = |5 q‴ λ̈ + q⁗ λ̇²| is 5·A·bend + B·jerk/len, and a row spacing of len/m
    /// leaves at most that/(8m²) between rows.
    #[inline(always)]
    pub(super) fn excess_terms(&self) -> (f64, f64) {
        let d = self.f0 - self.f1;
        // len²·q‴ at the ends, p″(0) and p″(1).
        let p2_0 = -6.0 * d - 4.0 * self.m0 - 2.0 * self.m1;
        let p2_1 = 6.0 * d + 2.0 * self.m0 + 4.0 * self.m1;
        (p2_0.abs().max(p2_1.abs()), self.fourth().abs())
    }

    /// len³·q⁗ = p‴, constant on the piece.
    #[inline(always)]
    pub(super) fn fourth(&self) -> f64 {
        12.0 * (self.f0 - self.f1) + 6.0 * (self.m0 + self.m1)
    }
}

/// A cubic in powers of the piece's fraction t, c₀ + c₁t + c₂t² + c₃t³.
pub(super) struct Cubic([f64; 4]);

impl Cubic {
    /// The cubic Hermite interpolant of `ends` = [value, slope × length] at t = 0, then at
    /// t = 1 (the order of [`hermite_basis`]'s terms), in powers of t.
    #[inline(always)]
    pub(super) fn hermite(ends: &[f64; 4]) -> Self {
        let [f0, m0, f1, m1] = *ends;
        let d = f1 - f0;
        Self([f0, m0, 3.0 * d - 2.0 * m0 - m1, -2.0 * d + m0 + m1])
    }

    /// Its value at fraction t.
    #[inline(always)]
    pub(super) fn value(&self, t: f64) -> f64 {
        let [c0, c1, c2, c3] = self.0;
        ((c3 * t + c2) * t + c1) * t + c0
    }

    /// The fractions strictly inside (t0, t1) where its slope c₁ + 2c₂t + 3c₃t² vanishes (the
    /// roots by the stable formula; none where the slope has no real root).
    pub(super) fn peaks(&self, t0: f64, t1: f64) -> impl Iterator<Item = f64> {
        let [_, c1, c2, c3] = self.0;
        let (a, b, c) = (3.0 * c3, 2.0 * c2, c1);
        let disc = b * b - 4.0 * a * c;
        let roots = if disc < 0.0 {
            [f64::NAN; 2]
        } else {
            let q = -0.5 * (b + b.signum() * disc.sqrt());
            [q / a, c / q]
        };
        roots.into_iter().filter(move |&t| t > t0 && t < t1)
    }

    /// (q′, q″) at fraction t, for a piece 1/`inv_len` long.
    #[inline(always)]
    pub(super) fn at(&self, t: f64, inv_len: f64) -> (f64, f64) {
        let [_, c1, c2, c3] = self.0;
        let slope = (3.0 * c3 * t + 2.0 * c2) * t + c1;
        (self.value(t), slope * inv_len)
    }
}

#[cfg(test)]
mod tests {
    use super::{hermite_basis, AccelModel, Cubic};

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
    fn the_peaks_are_where_the_slope_changes_sign() {
        // Random cubics: every sign change of the slope on a fine scan of (0, 1) brackets one
        // of the peaks found, and the slope vanishes there.
        let mut seeded = crate::seeded::Seeded::new(0x5851_f42d_4c95_7f2d);
        for _ in 0..500 {
            let ends = std::array::from_fn(|_| seeded.uniform(-2.0, 2.0));
            let cubic = Cubic::hermite(&ends);
            let peaks: Vec<f64> = cubic.peaks(0.0, 1.0).collect();
            let slope = |t: f64| cubic.at(t, 1.0).1;
            let scan = 2000;
            let changes: Vec<(f64, f64)> = (0..scan)
                .map(|j| {
                    (
                        f64::from(j) / f64::from(scan),
                        f64::from(j + 1) / f64::from(scan),
                    )
                })
                .filter(|&(a, b)| slope(a) * slope(b) < 0.0)
                .collect();
            assert_eq!(changes.len(), peaks.len(), "{ends:?}: {peaks:?}");
            for (a, b) in changes {
                let t = peaks.iter().copied().find(|t| (a..=b).contains(t));
                let t = t.unwrap_or_else(|| panic!("{ends:?}: no peak in {a}..{b}: {peaks:?}"));
                assert!(slope(t).abs() < 1e-9, "{ends:?}: slope {} at {t}", slope(t));
            }
        }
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
}
