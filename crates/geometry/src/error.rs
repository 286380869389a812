//! Errors of path construction and evaluation.

use std::fmt;

/// Which coordinate of a point is meant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// The x coordinate.
    X,
    /// The y coordinate.
    Y,
}

impl fmt::Display for Axis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Axis::X => "x",
            Axis::Y => "y",
        })
    }
}

/// Everything that can be wrong with a path or a request made of it.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum GeometryError {
    /// The file is not valid JSON, or not of a path's shape.
    Json {
        /// 1-based line of the problem (0 when unknown).
        line: usize,
        /// 1-based column of the problem (0 when unknown).
        column: usize,
        /// What the parser said.
        message: String,
    },
    /// The representation needs more points than were given.
    TooFewPoints {
        /// Points the representation needs at least.
        needed: usize,
        /// Points given.
        got: usize,
    },
    /// A coordinate is NaN or infinite.
    NonFinite {
        /// Index of the point.
        index: usize,
        /// Which coordinate.
        axis: Axis,
        /// The value found.
        value: f64,
    },
    /// Two consecutive points coincide (zero-length segment).
    DuplicatePoint {
        /// Index of the second of the two points.
        index: usize,
    },
    /// The `x` and `y` arrays have different lengths.
    LengthMismatch {
        /// Length of `x`.
        x: usize,
        /// Length of `y`.
        y: usize,
    },
    /// A span `start:end` that selects nothing (start ≥ end, or not finite).
    EmptySpan {
        /// Requested start λ.
        start: f64,
        /// Requested end λ.
        end: f64,
    },
    /// A span reaching outside `[0, length]` of the path.
    SpanOutsidePath {
        /// Requested start λ.
        start: f64,
        /// Requested end λ.
        end: f64,
        /// Arc length of the path.
        length: f64,
    },
    /// A λ outside the path.
    LambdaOutsidePath {
        /// The λ asked for.
        lambda: f64,
        /// Arc length of the path.
        length: f64,
    },
    /// A transform parameter that is not usable (a non-positive or non-finite scale, a
    /// non-finite offset).
    BadTransform {
        /// Which parameter.
        parameter: &'static str,
        /// Its value.
        value: f64,
    },
    /// Fewer samples requested than a profile needs (at least 2).
    TooFewSamples {
        /// Samples requested.
        got: usize,
    },
    /// The curve fit produced non-finite coefficients (degenerate point spacing).
    DegenerateFit {
        /// Index of the first knot where it happened.
        index: usize,
    },
    /// A coordinate beyond [`crate::MAX_COORDINATE`].
    HugeCoordinate {
        /// Index of the point.
        index: usize,
        /// Which coordinate.
        axis: Axis,
        /// Its value.
        value: f64,
    },
    /// The path turns back on itself at a point (a cusp).
    Reversal {
        /// Index of the point.
        index: usize,
        /// The turn there, degrees.
        degrees: f64,
    },
    /// A path generator spec that describes no path.
    BadGenerator {
        /// The spec.
        spec: String,
        /// What is wrong.
        message: String,
    },
    /// A smoothing tolerance that is not positive and finite.
    BadSmoothing {
        /// The value given, metres.
        value: f64,
    },
    /// Sample values of λ that do not strictly increase (or are not finite).
    SamplesNotIncreasing {
        /// Index of the first sample that is not above the one before it.
        index: usize,
        /// Its λ.
        lambda: f64,
    },
}

impl fmt::Display for GeometryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GeometryError::Json {
                line,
                column,
                message,
            } => {
                write!(
                    f,
                    "invalid path JSON at line {line}, column {column}: {message}"
                )
            }
            GeometryError::TooFewPoints { needed, got } => {
                write!(
                    f,
                    "path has {got} points, this representation needs at least {needed}"
                )
            }
            GeometryError::NonFinite { index, axis, value } => {
                write!(f, "point {index}: {axis} = {value} is not a finite number")
            }
            GeometryError::DuplicatePoint { index } => write!(
                f,
                "point {index} coincides with point {} (zero-length segment)",
                index - 1
            ),
            GeometryError::LengthMismatch { x, y } => {
                write!(f, "path has {x} x values but {y} y values")
            }
            GeometryError::EmptySpan { start, end } => {
                write!(f, "span {start}:{end} is empty (start must be below end)")
            }
            GeometryError::SpanOutsidePath { start, end, length } => write!(
                f,
                "span {start}:{end} reaches outside the path (arc length 0:{length})"
            ),
            GeometryError::LambdaOutsidePath { lambda, length } => {
                write!(
                    f,
                    "lambda = {lambda} is outside the path (arc length 0:{length})"
                )
            }
            GeometryError::BadTransform { parameter, value } => {
                write!(f, "bad path transform: {parameter} = {value}")
            }
            GeometryError::TooFewSamples { got } => {
                write!(f, "{got} samples requested, at least 2 are needed")
            }
            GeometryError::HugeCoordinate { index, axis, value } => write!(
                f,
                "point {index}: {axis} = {value:e} m is beyond ±{:e} m",
                crate::MAX_COORDINATE
            ),
            GeometryError::Reversal { index, degrees } => write!(
                f,
                "path doubles back at point {index} (turns by {degrees:.1}°; a cusp has no \
                 tangent for the tool normal)"
            ),
            GeometryError::BadGenerator { spec, message } => {
                write!(f, "path generator '{spec}' {message}")
            }
            GeometryError::SamplesNotIncreasing { index, lambda } => write!(
                f,
                "sample {index} at lambda = {lambda} does not follow the one before it (the \
                 samples' lambda must strictly increase)"
            ),
            GeometryError::BadSmoothing { value } => {
                write!(
                    f,
                    "smoothing tolerance {value} m must be positive and finite"
                )
            }
            GeometryError::DegenerateFit { index } => {
                write!(
                    f,
                    "curve fit degenerate at knot {index} (check the point spacing)"
                )
            }
        }
    }
}

impl std::error::Error for GeometryError {}

impl From<crate::json::JsonError> for GeometryError {
    fn from(e: crate::json::JsonError) -> Self {
        GeometryError::Json {
            line: e.line,
            column: e.column,
            message: e.message,
        }
    }
}
