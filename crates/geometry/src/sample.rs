//! What a path gives at one value of λ, and ranges of λ.

use crate::error::GeometryError;
use crate::vec2::{Side, Vec2, REL_EPS};
use serde::{Deserialize, Serialize};

/// The path's geometry at one arc length λ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathSample {
    /// Arc length from p_0, metres.
    pub lambda: f64,
    /// Position, metres.
    pub point: Vec2,
    /// Unit tangent t(λ) (direction of travel).
    pub tangent: Vec2,
    /// Signed curvature κ = dφ_t/dλ, 1/m (positive turning left). Equals θ′ for either normal.
    pub curvature: f64,
    /// dκ/dλ, 1/m².
    pub dcurvature: f64,
}

impl PathSample {
    /// The unit normal on `side`.
    pub fn normal(&self, side: Side) -> Vec2 {
        side.normal(self.tangent)
    }

    /// Tool angle θ = atan2(n_y, n_x) of the normal on `side`, in (−π, π] (not unwrapped).
    pub fn tool_angle(&self, side: Side) -> f64 {
        let n = self.normal(side);
        n[1].atan2(n[0])
    }
}

/// How the path between the points is understood.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Representation {
    /// The course method: the raw polyline, one sample per segment start, chord-length λ, finite
    /// differences.
    Discrete,
    /// A C² curve through the points, true arc length, analytic derivatives (the default).
    #[default]
    Smooth,
}

impl Representation {
    /// Lower-case name, as the CLI and files spell it.
    pub fn name(self) -> &'static str {
        match self {
            Representation::Discrete => "discrete",
            Representation::Smooth => "smooth",
        }
    }
}

impl std::str::FromStr for Representation {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "smooth" => Ok(Representation::Smooth),
            "discrete" => Ok(Representation::Discrete),
            _ => Err(format!(
                "unknown representation '{s}' (expected smooth or discrete)"
            )),
        }
    }
}

/// A closed range `[start, end]` of λ.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Span {
    /// First λ, metres.
    pub start: f64,
    /// Last λ, metres.
    pub end: f64,
}

impl Span {
    /// A span, checked to be non-empty.
    ///
    /// # Errors
    /// [`GeometryError::EmptySpan`] unless `start < end`, both finite.
    pub fn new(start: f64, end: f64) -> Result<Self, GeometryError> {
        if start.is_finite() && end.is_finite() && start < end {
            Ok(Self { start, end })
        } else {
            Err(GeometryError::EmptySpan { start, end })
        }
    }

    /// Length `end − start`.
    pub fn length(&self) -> f64 {
        self.end - self.start
    }

    /// Checks that the span lies within `[0, length]` (up to rounding) and clamps it there.
    ///
    /// # Errors
    /// [`GeometryError::SpanOutsidePath`].
    pub fn within(self, length: f64) -> Result<Self, GeometryError> {
        let slack = REL_EPS * length.max(1.0) * 16.0;
        if self.start < -slack || self.end > length + slack {
            return Err(GeometryError::SpanOutsidePath {
                start: self.start,
                end: self.end,
                length,
            });
        }
        Span::new(self.start.max(0.0), self.end.min(length))
    }
}

impl std::str::FromStr for Span {
    type Err = String;

    /// Parses `A:B`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let (a, b) = s
            .split_once(':')
            .ok_or_else(|| format!("span '{s}' is not of the form START:END"))?;
        let parse = |v: &str| {
            v.trim()
                .parse::<f64>()
                .map_err(|_| format!("span '{s}': '{v}' is not a number"))
        };
        Span::new(parse(a)?, parse(b)?).map_err(|e| e.to_string())
    }
}
