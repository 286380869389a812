//! Arc length along the curve: composite Gauss–Legendre quadrature per piece, and its
//! inversion by safeguarded Newton iteration.

use super::SmoothPath;
use crate::error::GeometryError;

/// Gauss–Legendre nodes and weights on [0, 1] (5 points, exact to degree 9).
const GL_NODES: [f64; 5] = [
    0.046_910_077_030_668_004,
    0.230_765_344_947_158_45,
    0.5,
    0.769_234_655_052_841_6,
    0.953_089_922_969_332,
];
const GL_WEIGHTS: [f64; 5] = [
    0.118_463_442_528_094_54,
    0.239_314_335_249_683_23,
    0.284_444_444_444_444_45,
    0.239_314_335_249_683_23,
    0.118_463_442_528_094_54,
];

/// Newton iterations allowed when inverting arc length (quadratic convergence needs 1–3).
const MAX_NEWTON: usize = 60;

/// Relative agreement of two panel counts at which a piece's arc length is accepted.
pub const QUADRATURE_TOL: f64 = 1e-15;

/// Most Gauss–Legendre panels one piece gets. A near-cusp, where |r′| falls to a thousandth
/// of its value around it within a piece, needs about 2 000 for an error of 1e-14 m in a
/// piece of 4.5 cm (`data/near_cusp_sine.json`): with at most 256 its λ was off by 1.8e-9 m,
/// and a file's tool tip travelled farther between two samples than the arc between them.
const MAX_PARTS: usize = 4096;

/// Arc-length residual, relative to the path length, at which the inversion stops.
pub const ARC_TOL: f64 = 1e-14;

impl SmoothPath {
    /// |r′(u)| at local coordinate `s` of piece `i`.
    #[inline]
    fn speed(&self, i: usize, s: f64) -> f64 {
        let (a, b) = (self.x.slope(i, s), self.y.slope(i, s));
        (a * a + b * b).sqrt()
    }

    /// Arc length of piece `i` from its start to local coordinate `s`, by composite
    /// Gauss–Legendre on the piece's panels: the arc to the start of the panel that holds `s`
    /// (from the piece's table), and one panel of 5 nodes from there to `s`. Every `s` sees the
    /// same panels, so the error of an unresolved stretch (a near-cusp) is the same offset on
    /// both sides of it, not one that changes with `s`.
    #[inline]
    pub(super) fn arc_within(&self, i: usize, s: f64) -> f64 {
        let m = self.panels(i);
        if m == 1 {
            return self.gauss(i, 0.0, s);
        }
        let w = (self.knot(i + 1) - self.knot(i)) / m as f64;
        let p = ((s / w) as usize).min(m - 1);
        let from = p as f64 * w;
        self.panel_arcs[i][p] + self.gauss(i, from, s)
    }

    /// ∫ₐᵇ |r′| du over piece `i` by one Gauss–Legendre panel.
    #[inline]
    fn gauss(&self, i: usize, a: f64, b: f64) -> f64 {
        let w = b - a;
        let mut sum = 0.0;
        for (node, weight) in GL_NODES.iter().zip(GL_WEIGHTS) {
            sum += weight * self.speed(i, a + node * w);
        }
        sum * w
    }

    /// The arc to the start of each of `parts` equal panels of piece `i`, and to its end.
    fn panel_table(&self, i: usize, parts: usize) -> Vec<f64> {
        let w = (self.knot(i + 1) - self.knot(i)) / parts as f64;
        let mut table = Vec::with_capacity(parts + 1);
        let mut sum = 0.0;
        table.push(sum);
        for p in 0..parts {
            sum += self.gauss(i, p as f64 * w, (p + 1) as f64 * w);
            table.push(sum);
        }
        table
    }

    /// The Gauss–Legendre panels of piece `i`.
    #[inline]
    pub(super) fn panels(&self, i: usize) -> usize {
        self.panel_arcs[i].len().saturating_sub(1).max(1)
    }

    /// The panels that bring piece `i`'s Gauss–Legendre arc length to [`QUADRATURE_TOL`]
    /// (doubling until two counts agree), as the piece's [`panel_table`](Self::panel_table)
    /// where it takes more than one; empty for one.
    pub(super) fn choose_panels(&self, i: usize) -> Result<Vec<f64>, GeometryError> {
        let mut parts = 1usize;
        let mut coarse = self.panel_table(i, parts);
        while parts < MAX_PARTS {
            let fine = self.panel_table(i, 2 * parts);
            if (fine[2 * parts] - coarse[parts]).abs() <= QUADRATURE_TOL * fine[2 * parts] {
                break;
            }
            parts *= 2;
            coarse = fine;
        }
        let whole = coarse[parts];
        if !(whole.is_finite() && whole > 0.0) {
            return Err(GeometryError::DegenerateFit { index: i });
        }
        if parts == 1 {
            coarse = Vec::new();
        }
        Ok(coarse)
    }

    /// Local coordinate s in piece `i` whose arc length from the piece start is `target`:
    /// Newton's method from `guess`, kept inside a shrinking bracket (bisection when a step
    /// leaves it), stopped when the arc-length residual is below [`ARC_TOL`] × L.
    pub(super) fn invert_arc(&self, i: usize, target: f64, guess: f64) -> f64 {
        let h = self.knot(i + 1) - self.knot(i);
        let tol = ARC_TOL * self.length();
        let (mut lo, mut hi) = (0.0, h);
        let mut s = guess.clamp(0.0, h);
        for _ in 0..MAX_NEWTON {
            let f = self.arc_within(i, s) - target;
            if f.abs() <= tol {
                break;
            }
            if f > 0.0 {
                hi = s;
            } else {
                lo = s;
            }
            let (v, dv) = self.speed_and_rate(i, s);
            let delta = f / v;
            let next = s - delta;
            if next > lo && next < hi {
                s = next;
                // After a Newton step δ the residual is ½ v′ δ² + O(v″ δ³). For a step this
                // small against the piece (v″ ~ v/h² for a cubic) the cubic term is negligible,
                // and when the quadratic one is far below the tolerance no check is needed.
                if delta.abs() <= 1e-6 * h && 0.5 * dv.abs() * delta * delta <= 0.25 * tol {
                    break;
                }
            } else {
                s = 0.5 * (lo + hi);
            }
        }
        s
    }

    /// v = |r′| and v′ = dv/du = r′·r″/v at local coordinate `s` of piece `i`.
    #[inline]
    fn speed_and_rate(&self, i: usize, s: f64) -> (f64, f64) {
        let [_, x1, x2, _] = self.x.derivatives(i, s);
        let [_, y1, y2, _] = self.y.derivatives(i, s);
        let v = (x1 * x1 + y1 * y1).sqrt();
        (v, (x1 * x2 + y1 * y2) / v)
    }

    /// Second-order prediction of the local coordinate one arc-length `step` after `s`:
    /// du/dλ = 1/v, d²u/dλ² = −v′/v³.
    #[inline]
    pub(super) fn predict(&self, i: usize, s: f64, step: f64) -> f64 {
        let (v, dv) = self.speed_and_rate(i, s);
        s + step / v - 0.5 * dv / (v * v * v) * step * step
    }
}
