//! Validated path points, read from JSON or built in code, and their rigid transforms.

use crate::error::{Axis, GeometryError};
use crate::json::from_json_object;
use crate::vec2::{norm, sub, Vec2, REL_EPS};
use serde::Deserialize;

/// The points p_0 … p_{M−1} of a planar path, traversed in order.
///
/// Every coordinate is finite and no two consecutive points coincide; this is checked once, when
/// the value is built, so every representation built from it can rely on it.
#[derive(Debug, Clone, PartialEq)]
pub struct PathPoints {
    points: Vec<Vec2>,
}

/// Largest coordinate accepted, metres: a planar arm's path lies within a few metres, and far
/// beyond this the curve fit loses every digit.
pub const MAX_COORDINATE: f64 = 1e6;

/// cos of the largest turn accepted between consecutive segments (170°): beyond it the path
/// doubles back on itself.
pub const REVERSAL_COS: f64 = -0.984_807_753_012_208; // cos 170°

/// The two accepted JSON shapes: `{"x": [...], "y": [...]}` or `{"points": [[x, y], ...]}`.
/// Other keys (`description`, `units`, …) are ignored.
const SHAPES: &str = "{\"x\": [...], \"y\": [...]} or {\"points\": [[x, y], ...]}";

/// A path file as read, in one of the [`SHAPES`].
#[derive(Deserialize)]
struct PathFile {
    x: Option<Vec<f64>>,
    y: Option<Vec<f64>>,
    points: Option<Vec<[f64; 2]>>,
}

impl PathPoints {
    /// Validates points given in code.
    ///
    /// # Errors
    /// [`GeometryError::NonFinite`] for a NaN or infinite coordinate,
    /// [`GeometryError::HugeCoordinate`] beyond ±[`MAX_COORDINATE`] metres,
    /// [`GeometryError::DuplicatePoint`] for two consecutive equal points,
    /// [`GeometryError::Reversal`] where the path turns back by more than 170° (a cusp),
    /// [`GeometryError::TooFewPoints`] for fewer than 2 points.
    pub fn new(points: Vec<Vec2>) -> Result<Self, GeometryError> {
        if points.len() < 2 {
            return Err(GeometryError::TooFewPoints {
                needed: 2,
                got: points.len(),
            });
        }
        for (index, p) in points.iter().enumerate() {
            for (axis, value) in [(Axis::X, p[0]), (Axis::Y, p[1])] {
                if !value.is_finite() {
                    return Err(GeometryError::NonFinite { index, axis, value });
                }
                if value.abs() > MAX_COORDINATE {
                    return Err(GeometryError::HugeCoordinate { index, axis, value });
                }
            }
        }
        let scale = points.iter().map(|p| norm(*p)).fold(1.0, f64::max);
        for (k, pair) in points.windows(2).enumerate() {
            if norm(sub(pair[1], pair[0])) <= REL_EPS * scale {
                return Err(GeometryError::DuplicatePoint { index: k + 1 });
            }
        }
        // A path that turns back on itself (a cusp) has no tangent there: the tool normal
        // would flip by half a turn in no time.
        for (k, w) in points.windows(3).enumerate() {
            let (a, b) = (sub(w[1], w[0]), sub(w[2], w[1]));
            let cos = (a[0] * b[0] + a[1] * b[1]) / (norm(a) * norm(b));
            if cos < REVERSAL_COS {
                return Err(GeometryError::Reversal {
                    index: k + 1,
                    degrees: cos.clamp(-1.0, 1.0).acos().to_degrees(),
                });
            }
        }
        Ok(Self { points })
    }

    /// Builds from separate coordinate arrays.
    ///
    /// # Errors
    /// [`GeometryError::LengthMismatch`] when the arrays differ in length, then as [`Self::new`].
    pub fn from_xy(x: &[f64], y: &[f64]) -> Result<Self, GeometryError> {
        if x.len() != y.len() {
            return Err(GeometryError::LengthMismatch {
                x: x.len(),
                y: y.len(),
            });
        }
        Self::new(x.iter().zip(y).map(|(&a, &b)| [a, b]).collect())
    }

    /// Parses a path file: `{"x": [...], "y": [...]}` or `{"points": [[x, y], ...]}`.
    ///
    /// # Errors
    /// [`GeometryError::Json`] with line and column for malformed JSON or a wrong shape, then as
    /// [`Self::from_xy`] / [`Self::new`].
    pub fn from_json_str(text: &str) -> Result<Self, GeometryError> {
        let file: PathFile = from_json_object(text, SHAPES).map_err(GeometryError::from)?;
        let shape_error = |message: &str| GeometryError::Json {
            line: 0,
            column: 0,
            message: message.to_string(),
        };
        match (file.x, file.y, file.points) {
            (Some(x), Some(y), None) => Self::from_xy(&x, &y),
            (None, None, Some(points)) => Self::new(points),
            (Some(_), Some(_), Some(_)) => Err(shape_error(
                "give either \"x\"/\"y\" or \"points\", not both",
            )),
            _ => Err(shape_error(&format!("expected {SHAPES}"))),
        }
    }

    /// The points.
    pub fn points(&self) -> &[Vec2] {
        &self.points
    }

    /// Number of points M.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Always false: a valid path has at least two points.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The path moved by `(dx, dy)`.
    ///
    /// # Errors
    /// [`GeometryError::BadTransform`] for a non-finite offset.
    pub fn translated(&self, dx: f64, dy: f64) -> Result<Self, GeometryError> {
        for (parameter, value) in [("dx", dx), ("dy", dy)] {
            if !value.is_finite() {
                return Err(GeometryError::BadTransform { parameter, value });
            }
        }
        Self::new(self.points.iter().map(|p| [p[0] + dx, p[1] + dy]).collect())
    }

    /// The path scaled by `factor` about the origin (the arm's base).
    ///
    /// # Errors
    /// [`GeometryError::BadTransform`] unless `factor` is finite and positive.
    pub fn scaled(&self, factor: f64) -> Result<Self, GeometryError> {
        if !(factor.is_finite() && factor > 0.0) {
            return Err(GeometryError::BadTransform {
                parameter: "scale",
                value: factor,
            });
        }
        Self::new(
            self.points
                .iter()
                .map(|p| [p[0] * factor, p[1] * factor])
                .collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_json_shapes_read_the_same_points() {
        let a = PathPoints::from_json_str(r#"{"x": [0, 1, 2], "y": [0, 0, 1]}"#).unwrap();
        let b = PathPoints::from_json_str(r#"{"points": [[0, 0], [1, 0], [2, 1]]}"#).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.len(), 3);
    }

    #[test]
    fn malformed_json_reports_line_and_column() {
        let err = PathPoints::from_json_str("{\"x\": [0, 1,\n ]}").unwrap_err();
        match err {
            GeometryError::Json { line, column, .. } => {
                assert_eq!(line, 2);
                assert!(column > 0);
            }
            other => panic!("unexpected {other:?}"),
        }
    }

    #[test]
    fn wrong_shape_and_mismatch_are_errors() {
        assert!(matches!(
            PathPoints::from_json_str(r#"{"x": [0, 1]}"#),
            Err(GeometryError::Json { .. })
        ));
        // A bare list of points, or of x and y, names the shapes (serde alone said
        // "expected struct PathFile with 3 elements").
        for text in ["[[0, 0], [1, 0], [2, 1]]", "[[0, 1, 2], [0, 0, 1]]"] {
            assert_eq!(
                PathPoints::from_json_str(text).unwrap_err().to_string(),
                "invalid path JSON at line 1, column 1: invalid type: sequence, expected \
                 {\"x\": [...], \"y\": [...]} or {\"points\": [[x, y], ...]}"
            );
        }
        assert_eq!(
            PathPoints::from_json_str(r#"{"x": [0, 1, 2], "y": [0, 1]}"#),
            Err(GeometryError::LengthMismatch { x: 3, y: 2 })
        );
    }

    #[test]
    fn non_finite_and_duplicates_name_the_index() {
        assert_eq!(
            PathPoints::new(vec![[0.0, 0.0], [1.0, f64::NAN]])
                .unwrap_err()
                .to_string(),
            "point 1: y = NaN is not a finite number"
        );
        assert_eq!(
            PathPoints::new(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 0.0]]),
            Err(GeometryError::DuplicatePoint { index: 2 })
        );
        assert_eq!(
            PathPoints::new(vec![[0.0, 0.0]]),
            Err(GeometryError::TooFewPoints { needed: 2, got: 1 })
        );
    }

    #[test]
    fn transforms_move_and_scale() {
        let p = PathPoints::new(vec![[1.0, 2.0], [3.0, 4.0]]).unwrap();
        assert_eq!(
            p.translated(1.0, -1.0).unwrap().points(),
            &[[2.0, 1.0], [4.0, 3.0]]
        );
        assert_eq!(p.scaled(2.0).unwrap().points(), &[[2.0, 4.0], [6.0, 8.0]]);
        assert!(p.scaled(0.0).is_err());
        assert!(p.translated(f64::INFINITY, 0.0).is_err());
    }
}
