//! Planar paths for pacer.
//!
//! A path is a sequence of validated points ([`PathPoints`], read from JSON or built in code).
//! Two representations turn it into samples along the arc length λ:
//!
//! * [`discrete::course_samples`], the course method: one sample per segment start, λ the
//!   cumulative chord length;
//! * [`SmoothPath`], a C² not-a-knot cubic through every point, with true arc length and
//!   analytic tangent, curvature κ and dκ/dλ at any λ.
//!
//! ```
//! use pacer_geometry::{PathPoints, SmoothPath, Side};
//!
//! let points = PathPoints::from_json_str(r#"{"x": [0, 1, 2, 3], "y": [0, 0.5, 0.5, 0]}"#)?;
//! let curve = SmoothPath::fit(&points)?;
//! let samples = curve.sample_uniform(curve.course_span(), 50)?;
//! let n = samples[0].normal(Side::Right);
//! assert!((n[0] * samples[0].tangent[0] + n[1] * samples[0].tangent[1]).abs() < 1e-15);
//! # Ok::<(), pacer_geometry::GeometryError>(())
//! ```
#![warn(missing_docs)]

pub mod discrete;
mod error;
mod generate;
mod json;
mod points;
mod sample;
mod smooth;
pub mod spline;
mod vec2;

pub use error::{Axis, GeometryError};
pub use generate::{PathGen, DEFAULT_GENERATED_POINTS};
pub use json::{from_json_object, json_message, object_list, JsonError};
pub use points::{PathPoints, MAX_COORDINATE, REVERSAL_COS};
pub use sample::{PathSample, Representation, Span};
pub use smooth::{
    Grid, Sampling, SmoothPath, Smoothing, UniformSamples, ARC_TOL, KNOT_AT_SAMPLE,
    SMOOTH_MIN_POINTS,
};
pub use vec2::{Side, Vec2, REL_EPS};
