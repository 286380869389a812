//! One-dimensional C² cubic interpolating spline with not-a-knot ends.
//!
//! Not-a-knot (third derivative continuous at the second and the second-to-last knot) is the
//! end condition that reproduces any cubic exactly and does not force zero curvature at the
//! path's ends, as a natural spline would.

use crate::error::GeometryError;

/// Polynomial pieces `a + b s + c s² + d s³`, `s = u − knot_i`, one per interval.
#[derive(Debug, Clone, PartialEq)]
pub struct CubicSpline {
    knots: Vec<f64>,
    coeffs: Vec<[f64; 4]>,
}

impl CubicSpline {
    /// Fits the not-a-knot spline through `(knots[i], values[i])`. Knots strictly increase and
    /// there are at least 4 of them (checked by the caller, which knows the point indices).
    ///
    /// # Errors
    /// [`GeometryError::DegenerateFit`] when the spacing makes the system singular.
    pub fn not_a_knot(knots: &[f64], values: &[f64]) -> Result<Self, GeometryError> {
        let n = knots.len();
        debug_assert!(n >= 4 && values.len() == n);
        let h: Vec<f64> = knots.windows(2).map(|w| w[1] - w[0]).collect();
        let delta: Vec<f64> = (0..n - 1)
            .map(|i| (values[i + 1] - values[i]) / h[i])
            .collect();
        // Unknowns m_1 … m_{n−2}; m_0 and m_{n−1} are eliminated by the not-a-knot conditions.
        let k = n - 2;
        let mut lower = vec![0.0; k];
        let mut diag = vec![0.0; k];
        let mut upper = vec![0.0; k];
        let mut rhs = vec![0.0; k];
        for j in 0..k {
            let i = j + 1;
            lower[j] = h[i - 1];
            diag[j] = 2.0 * (h[i - 1] + h[i]);
            upper[j] = h[i];
            rhs[j] = 6.0 * (delta[i] - delta[i - 1]);
        }
        let (h0, h1) = (h[0], h[1]);
        diag[0] = (h0 + h1) * (h0 + 2.0 * h1) / h1;
        upper[0] = (h1 * h1 - h0 * h0) / h1;
        let (a, b) = (h[n - 3], h[n - 2]);
        lower[k - 1] = (a * a - b * b) / a;
        diag[k - 1] = (a + b) * (2.0 * a + b) / a;
        let inner = solve_tridiagonal(&lower, &diag, &upper, &rhs)?;
        let mut m = Vec::with_capacity(n);
        m.push(((h0 + h1) * inner[0] - h0 * inner[1]) / h1);
        m.extend_from_slice(&inner);
        m.push(((a + b) * inner[k - 1] - b * inner[k - 2]) / a);
        Self::from_second_derivatives(knots, values, &m)
    }

    /// The cubic smoothing spline (Reinsch): the g minimising
    /// Σ (values_i − g(knots_i))² + α ∫ g″(u)² du, a natural cubic spline with knots at
    /// `knots`. α → 0 interpolates; α → ∞ tends to the least-squares line. Returns the spline
    /// and its values at the knots.
    ///
    /// With Q (n × n−2) and R (n−2 × n−2) the second-difference and Gram matrices of the knots,
    /// the second derivatives γ at the inner knots solve (R + α QᵀQ) γ = Qᵀ values, and the
    /// knot values are g = values − α Q γ (Green & Silverman, §2.3).
    ///
    /// # Errors
    /// [`GeometryError::DegenerateFit`] when the spacing makes the system singular.
    pub fn smoothing(
        knots: &[f64],
        values: &[f64],
        alpha: f64,
    ) -> Result<(Self, Vec<f64>), GeometryError> {
        let n = knots.len();
        debug_assert!(n >= 4 && values.len() == n);
        let h: Vec<f64> = knots.windows(2).map(|w| w[1] - w[0]).collect();
        let k = n - 2;
        // Column j of Q (inner knot i = j + 1) has 1/h_{i−1}, −1/h_{i−1} − 1/h_i, 1/h_i in
        // rows i − 1, i, i + 1.
        let q = |j: usize| {
            let i = j + 1;
            [1.0 / h[i - 1], -1.0 / h[i - 1] - 1.0 / h[i], 1.0 / h[i]]
        };
        // The symmetric pentadiagonal R + α QᵀQ: diagonal, first and second off-diagonals.
        let mut band = vec![[0.0; 3]; k];
        let mut rhs = vec![0.0; k];
        for j in 0..k {
            let i = j + 1;
            let cj = q(j);
            band[j][0] =
                (h[i - 1] + h[i]) / 3.0 + alpha * (cj[0] * cj[0] + cj[1] * cj[1] + cj[2] * cj[2]);
            if j + 1 < k {
                let cn = q(j + 1);
                band[j][1] = h[i] / 6.0 + alpha * (cj[1] * cn[0] + cj[2] * cn[1]);
            }
            if j + 2 < k {
                band[j][2] = alpha * cj[2] * q(j + 2)[0];
            }
            rhs[j] = cj[0] * values[i - 1] + cj[1] * values[i] + cj[2] * values[i + 1];
        }
        let gamma = solve_pentadiagonal_spd(&band, &rhs)?;
        let mut fitted = values.to_vec();
        for (j, g) in gamma.iter().enumerate() {
            let cj = q(j);
            for (r, c) in cj.iter().enumerate() {
                fitted[j + r] -= alpha * c * g;
            }
        }
        let mut m = Vec::with_capacity(n);
        m.push(0.0);
        m.extend_from_slice(&gamma);
        m.push(0.0);
        Ok((Self::from_second_derivatives(knots, &fitted, &m)?, fitted))
    }

    /// The cubic spline through (knots_i, values_i) with second derivatives m_i there.
    fn from_second_derivatives(
        knots: &[f64],
        values: &[f64],
        m: &[f64],
    ) -> Result<Self, GeometryError> {
        let coeffs: Vec<[f64; 4]> = (0..knots.len() - 1)
            .map(|i| {
                let hi = knots[i + 1] - knots[i];
                let delta = (values[i + 1] - values[i]) / hi;
                [
                    values[i],
                    delta - hi * (2.0 * m[i] + m[i + 1]) / 6.0,
                    m[i] / 2.0,
                    (m[i + 1] - m[i]) / (6.0 * hi),
                ]
            })
            .collect();
        if let Some(index) = coeffs.iter().position(|c| c.iter().any(|v| !v.is_finite())) {
            return Err(GeometryError::DegenerateFit { index });
        }
        Ok(Self {
            knots: knots.to_vec(),
            coeffs,
        })
    }

    /// The knots.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// Value and first three derivatives at local coordinate `s` of interval `i`.
    #[inline]
    pub fn derivatives(&self, i: usize, s: f64) -> [f64; 4] {
        let [a, b, c, d] = self.coeffs[i];
        [
            a + s * (b + s * (c + s * d)),
            b + s * (2.0 * c + 3.0 * d * s),
            2.0 * c + 6.0 * d * s,
            6.0 * d,
        ]
    }

    /// First derivative only, at local coordinate `s` of interval `i`.
    #[inline]
    pub fn slope(&self, i: usize, s: f64) -> f64 {
        let [_, b, c, d] = self.coeffs[i];
        b + s * (2.0 * c + 3.0 * d * s)
    }

    /// Value at global parameter `u` (clamped to the knot range).
    pub fn value(&self, u: f64) -> f64 {
        let i = self.interval(u);
        self.derivatives(i, u - self.knots[i])[0]
    }

    /// Index of the interval holding `u`, clamped to the first/last.
    pub fn interval(&self, u: f64) -> usize {
        let n = self.knots.len();
        self.knots.partition_point(|&k| k <= u).clamp(1, n - 1) - 1
    }
}

/// Thomas algorithm; fails on a zero pivot.
fn solve_tridiagonal(
    lower: &[f64],
    diag: &[f64],
    upper: &[f64],
    rhs: &[f64],
) -> Result<Vec<f64>, GeometryError> {
    let n = diag.len();
    let mut c = vec![0.0; n];
    let mut d = vec![0.0; n];
    let mut pivot = diag[0];
    for i in 0..n {
        if i > 0 {
            pivot = diag[i] - lower[i] * c[i - 1];
        }
        if pivot.abs() < f64::MIN_POSITIVE || !pivot.is_finite() {
            return Err(GeometryError::DegenerateFit { index: i + 1 });
        }
        c[i] = upper[i] / pivot;
        d[i] = (rhs[i] - if i > 0 { lower[i] * d[i - 1] } else { 0.0 }) / pivot;
    }
    for i in (0..n - 1).rev() {
        d[i] -= c[i] * d[i + 1];
    }
    Ok(d)
}

/// Cholesky (LDLᵀ) solve of a symmetric positive definite pentadiagonal system, row j of the
/// band holding (A_jj, A_j,j+1, A_j,j+2); fails on a non-positive pivot.
fn solve_pentadiagonal_spd(band: &[[f64; 3]], rhs: &[f64]) -> Result<Vec<f64>, GeometryError> {
    let n = band.len();
    // L unit lower triangular with two sub-diagonals (l1, l2), D diagonal.
    let (mut d, mut l1, mut l2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for j in 0..n {
        let mut dj = band[j][0];
        if j >= 1 {
            // l1_j = (A_j,j−1 − l2_j l1_{j−1} d_{j−2}) / d_{j−1}, with l2_j computed first.
            if j >= 2 {
                l2[j] = band[j - 2][2] / d[j - 2];
            }
            let a = band[j - 1][1]
                - if j >= 2 {
                    l2[j] * l1[j - 1] * d[j - 2]
                } else {
                    0.0
                };
            l1[j] = a / d[j - 1];
            dj -= l1[j] * l1[j] * d[j - 1];
            if j >= 2 {
                dj -= l2[j] * l2[j] * d[j - 2];
            }
        }
        if !(dj > 0.0 && dj.is_finite()) {
            return Err(GeometryError::DegenerateFit { index: j + 1 });
        }
        d[j] = dj;
    }
    let mut x = rhs.to_vec();
    for j in 0..n {
        if j >= 1 {
            x[j] -= l1[j] * x[j - 1];
        }
        if j >= 2 {
            x[j] -= l2[j] * x[j - 2];
        }
    }
    for j in 0..n {
        x[j] /= d[j];
    }
    for j in (0..n).rev() {
        if j + 1 < n {
            x[j] -= l1[j + 1] * x[j + 1];
        }
        if j + 2 < n {
            x[j] -= l2[j + 2] * x[j + 2];
        }
    }
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_a_cubic_exactly_on_uneven_knots() {
        let f = |u: f64| 0.3 - 1.2 * u + 0.7 * u * u - 0.25 * u * u * u;
        let knots = [0.0, 0.4, 1.1, 1.5, 2.6, 3.0, 3.9];
        let values: Vec<f64> = knots.iter().map(|&u| f(u)).collect();
        let s = CubicSpline::not_a_knot(&knots, &values).unwrap();
        for j in 0..=100 {
            let u = 3.9 * j as f64 / 100.0;
            assert!((s.value(u) - f(u)).abs() < 1e-12, "u = {u}");
            let i = s.interval(u);
            let [_, d1, d2, d3] = s.derivatives(i, u - knots[i]);
            assert!((d1 - (-1.2 + 1.4 * u - 0.75 * u * u)).abs() < 1e-11);
            assert!((d2 - (1.4 - 1.5 * u)).abs() < 1e-11);
            assert!((d3 + 1.5).abs() < 1e-10);
        }
    }

    #[test]
    fn is_c2_at_the_knots() {
        let knots = [0.0, 1.0, 1.5, 2.5, 3.0, 4.2];
        let values = [0.0, 1.0, -0.5, 0.25, 2.0, 1.0];
        let s = CubicSpline::not_a_knot(&knots, &values).unwrap();
        for i in 1..knots.len() - 1 {
            let left = s.derivatives(i - 1, knots[i] - knots[i - 1]);
            let right = s.derivatives(i, 0.0);
            for d in 0..3 {
                assert!(
                    (left[d] - right[d]).abs() < 1e-12,
                    "knot {i}, derivative {d}"
                );
            }
            assert!((right[0] - values[i]).abs() < 1e-14);
        }
    }

    /// The smoothing spline against its definition: among natural cubic splines, its knot
    /// values minimise the penalised objective (checked by perturbing each one).
    #[test]
    fn smoothing_spline_minimises_the_penalised_objective() {
        let knots = [0.0, 0.3, 0.8, 1.0, 1.7, 2.1, 2.5, 3.2];
        let values = [0.1, 0.5, 0.2, 0.9, 0.4, 0.45, 1.2, 0.8];
        let alpha = 0.05;
        let (s, fitted) = CubicSpline::smoothing(&knots, &values, alpha).unwrap();
        // The objective of a natural cubic spline through g: Σ (y − g)² + α ∫ g″².
        let objective = |g: &[f64]| {
            let n = knots.len();
            let mut m = vec![0.0; n];
            let h: Vec<f64> = knots.windows(2).map(|w| w[1] - w[0]).collect();
            // Natural spline second derivatives through g (tridiagonal solve).
            let k = n - 2;
            let lower: Vec<f64> = (0..k).map(|j| h[j]).collect();
            let diag: Vec<f64> = (0..k).map(|j| 2.0 * (h[j] + h[j + 1])).collect();
            let upper: Vec<f64> = (0..k).map(|j| h[j + 1]).collect();
            let rhs: Vec<f64> = (0..k)
                .map(|j| 6.0 * ((g[j + 2] - g[j + 1]) / h[j + 1] - (g[j + 1] - g[j]) / h[j]))
                .collect();
            let inner = solve_tridiagonal(&lower, &diag, &upper, &rhs).unwrap();
            m[1..n - 1].copy_from_slice(&inner);
            // g″ is linear on each piece: ∫ g″² = h (m_i² + m_i m_{i+1} + m_{i+1}²)/3.
            let rough: f64 = (0..n - 1)
                .map(|i| h[i] * (m[i] * m[i] + m[i] * m[i + 1] + m[i + 1] * m[i + 1]) / 3.0)
                .sum();
            let fit: f64 = values.iter().zip(g).map(|(y, g)| (y - g) * (y - g)).sum();
            fit + alpha * rough
        };
        let best = objective(&fitted);
        // Any perturbation of the knot values raises the objective.
        for i in 0..knots.len() {
            for eps in [1e-4, -1e-4] {
                let mut g = fitted.clone();
                g[i] += eps;
                assert!(objective(&g) > best, "knot {i}, {eps}");
            }
        }
        // The spline passes through its fitted values and is natural at both ends.
        for (i, &u) in knots.iter().enumerate() {
            assert!((s.value(u) - fitted[i]).abs() < 1e-12);
        }
        assert!(s.derivatives(0, 0.0)[2].abs() < 1e-12);
        let last = knots.len() - 2;
        assert!(s.derivatives(last, knots[last + 1] - knots[last])[2].abs() < 1e-12);
    }

    #[test]
    fn smoothing_with_no_weight_interpolates_and_with_a_large_weight_fits_a_line() {
        let knots = [0.0, 1.0, 2.0, 3.5, 4.0, 5.0];
        let values = [1.0, 3.0, 2.0, 5.0, 4.0, 6.0];
        let (_, g) = CubicSpline::smoothing(&knots, &values, 1e-12).unwrap();
        for (a, b) in g.iter().zip(values) {
            assert!((a - b).abs() < 1e-9);
        }
        let (s, _) = CubicSpline::smoothing(&knots, &values, 1e9).unwrap();
        // Least-squares line through the points.
        let n = knots.len() as f64;
        let (mu, mv) = (
            knots.iter().sum::<f64>() / n,
            values.iter().sum::<f64>() / n,
        );
        let sxy: f64 = knots
            .iter()
            .zip(values)
            .map(|(u, v)| (u - mu) * (v - mv))
            .sum();
        let sxx: f64 = knots.iter().map(|u| (u - mu) * (u - mu)).sum();
        let slope = sxy / sxx;
        for &u in &knots {
            assert!(
                (s.value(u) - (mv + slope * (u - mu))).abs() < 1e-6,
                "u = {u}"
            );
        }
    }
}
