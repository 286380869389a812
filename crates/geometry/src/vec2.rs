//! The small amount of 2-D vector arithmetic the crate needs, and its one tolerance.

/// A point or vector in the plane, metres.
pub type Vec2 = [f64; 2];

/// Relative tolerance used where geometry must decide "equal" (duplicate points, span ends).
pub const REL_EPS: f64 = 1e-12;

/// Euclidean norm.
#[inline]
pub fn norm(v: Vec2) -> f64 {
    v[0].hypot(v[1])
}

/// `a - b`.
#[inline]
pub fn sub(a: Vec2, b: Vec2) -> Vec2 {
    [a[0] - b[0], a[1] - b[1]]
}

/// Which side of the path the tool normal points to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Side {
    /// Right-hand normal n_R = (t_y, −t_x): the tangent turned clockwise.
    #[default]
    Right,
    /// Left-hand normal n_L = (−t_y, t_x): the tangent turned anticlockwise.
    Left,
}

impl Side {
    /// The unit normal on this side of the unit tangent `t`.
    #[inline]
    pub fn normal(self, t: Vec2) -> Vec2 {
        match self {
            Side::Right => [t[1], -t[0]],
            Side::Left => [-t[1], t[0]],
        }
    }

    /// Lower-case name, as the CLI and files spell it.
    pub fn name(self) -> &'static str {
        match self {
            Side::Right => "right",
            Side::Left => "left",
        }
    }
}

impl std::str::FromStr for Side {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "right" => Ok(Side::Right),
            "left" => Ok(Side::Left),
            _ => Err(format!(
                "unknown normal side '{s}' (expected right or left)"
            )),
        }
    }
}
