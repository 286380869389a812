//! The polygon of one interval in (b_k, b_{k+1}) and the rows that shape it: the others are
//! implied and can be left out of a solver's problem.

/// Relative margin by which a row must hold at every vertex to count as implied.
const MARGIN: f64 = 1e-9;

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
    }
}
