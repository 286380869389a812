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
        let coeffs: Vec<[f64; 4]> = (0..n - 1)
            .map(|i| {
                let hi = h[i];
                [
                    values[i],
                    delta[i] - hi * (2.0 * m[i] + m[i + 1]) / 6.0,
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
}
