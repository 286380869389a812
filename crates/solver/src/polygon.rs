//! The polygon of one interval in (b_k, b_{k+1}) and the rows that shape it: the others are
//! implied and can be left out of a solver's problem.

/// Relative margin by which a row must hold at every vertex to count as implied.
const MARGIN: f64 = 1e-9;

/// A row that touches the polygon along less than this fraction of its size only shaves a
/// sliver off it; left out if the polygon without it still holds it within [`SLIVER_SLACK`].
const SLIVER_EDGE: f64 = 1e-6;

/// Relative amount by which a left-out sliver row may fail at a vertex of the polygon of the
/// rows kept.
pub(crate) const SLIVER_SLACK: f64 = 1e-7;

/// A convex polygon, as its vertices in order. Cut only by half-planes a·x + b·y ≤ 1 from a
/// box at the origin, it always holds the origin.
#[derive(Debug, Clone, Default)]
pub(crate) struct Polygon {
    vertices: Vec<[f64; 2]>,
    scratch: Vec<[f64; 2]>,
}

impl Polygon {
    /// Resets to the box [0, x_max] × [0, y_max].
    pub(crate) fn reset_box(&mut self, x_max: f64, y_max: f64) {
        self.vertices.clear();
        self.vertices
            .extend([[0.0, 0.0], [x_max, 0.0], [x_max, y_max], [0.0, y_max]]);
    }

    /// Cuts the polygon with a·x + b·y ≤ 1 (Sutherland–Hodgman on one edge).
    pub(crate) fn clip(&mut self, a: f64, b: f64) {
        let side = |v: [f64; 2]| a * v[0] + b * v[1] - 1.0;
        self.scratch.clear();
        let n = self.vertices.len();
        for i in 0..n {
            let (p, q) = (self.vertices[i], self.vertices[(i + 1) % n]);
            let (sp, sq) = (side(p), side(q));
            if sp <= 0.0 {
                self.scratch.push(p);
            }
            if (sp < 0.0 && sq > 0.0) || (sp > 0.0 && sq < 0.0) {
                let t = sp / (sp - sq);
                self.scratch
                    .push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
            }
        }
        std::mem::swap(&mut self.vertices, &mut self.scratch);
    }

    /// Whether a·x + b·y ≤ 1 holds with a margin at every vertex (so it is implied by the
    /// constraints that cut the polygon).
    pub(crate) fn implies(&self, a: f64, b: f64) -> bool {
        self.vertices.iter().all(|v| {
            let (ax, by) = (a * v[0], b * v[1]);
            ax + by <= 1.0 - MARGIN * (1.0 + ax.abs() + by.abs())
        })
    }
}

impl Polygon {
    /// Length of the edge along which a·x + b·y = 1 touches the polygon (0 when it touches
    /// at a vertex or not at all).
    pub(crate) fn tight_extent(&self, a: f64, b: f64) -> f64 {
        let tight = |v: &&[f64; 2]| {
            let (ax, by) = (a * v[0], b * v[1]);
            (ax + by - 1.0).abs() <= MARGIN * (1.0 + ax.abs() + by.abs())
        };
        let on: Vec<&[f64; 2]> = self.vertices.iter().filter(tight).collect();
        let mut extent: f64 = 0.0;
        for (i, p) in on.iter().enumerate() {
            for q in &on[i + 1..] {
                extent = extent.max((p[0] - q[0]).hypot(p[1] - q[1]));
            }
        }
        extent
    }

    /// Size of the polygon: the longer side of its bounding box.
    pub(crate) fn size(&self) -> f64 {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for v in &self.vertices {
            for c in 0..2 {
                lo[c] = lo[c].min(v[c]);
                hi[c] = hi[c].max(v[c]);
            }
        }
        (hi[0] - lo[0]).max(hi[1] - lo[1]).max(0.0)
    }

    /// Whether a·x + b·y ≤ 1 + `slack`·(1 + |a·x| + |b·y|) at every vertex.
    pub(crate) fn holds_within(&self, a: f64, b: f64, slack: f64) -> bool {
        self.vertices.iter().all(|v| {
            let (ax, by) = (a * v[0], b * v[1]);
            ax + by <= 1.0 + slack * (1.0 + ax.abs() + by.abs())
        })
    }

    /// Whether a row touching along `extent` is a sliver of this polygon.
    pub(crate) fn is_sliver(&self, extent: f64) -> bool {
        extent < SLIVER_EDGE * self.size()
    }
}

#[cfg(test)]
mod tests {
    use super::Polygon;

    #[test]
    fn clipping_the_unit_square_keeps_the_shaping_rows() {
        let mut p = Polygon::default();
        p.reset_box(1.0, 1.0);
        p.clip(1.0, 1.0); // x + y ≤ 1
        assert_eq!(p.vertices.len(), 3);
        p.clip(2.0, 0.0); // x ≤ 1/2
        assert_eq!(p.vertices.len(), 4); // (0,0), (½,0), (½,½), (0,1)
        p.clip(-4.0, -4.0); // x + y ≥ −1/4: cuts nothing
        assert_eq!(p.vertices.len(), 4);
        assert!(!p.implies(1.0, 1.0) && !p.implies(2.0, 0.0)); // both shape it
        assert!(p.implies(-4.0, -4.0));
        assert!(p.implies(0.9, 0.9)); // 0.9x + 0.9y ≤ 1 holds with room
        assert!(!p.implies(0.0, 1.0)); // y ≤ 1 is tight at (0, 1)
                                       // x + y ≤ 1 touches along the edge from (½, ½) to (0, 1); y ≤ 1 only at (0, 1).
        assert!((p.tight_extent(1.0, 1.0) - 0.5f64.hypot(0.5)).abs() < 1e-12);
        assert_eq!(p.tight_extent(0.0, 1.0), 0.0);
        assert!(p.is_sliver(0.0) && !p.is_sliver(0.1));
        assert!(p.holds_within(0.0, 1.0, 0.0) && !p.holds_within(0.0, 1.1, 1e-7));
    }
}
