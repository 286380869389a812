//! Paths from a few numbers: straight lines, circular arcs and sine waves, so that the engine is
//! not tied to one data file. Written as `KIND:a,b,c,…` on the command line (`--path-gen`).

use crate::error::GeometryError;
use crate::points::PathPoints;
use std::f64::consts::TAU;
use std::fmt;
use std::str::FromStr;

/// Points a generated path has when the spec does not say.
pub const DEFAULT_GENERATED_POINTS: usize = 100;

/// A generated path. Every variant ends with the number of points (at least 4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PathGen {
    /// `line:x0,y0,x1,y1[,n]`: from (x0, y0) to (x1, y1), metres.
    Line {
        /// Start.
        from: [f64; 2],
        /// End.
        to: [f64; 2],
        /// Points.
        points: usize,
    },
    /// `arc:cx,cy,r,a0,a1[,n]`: centre, radius (m), start and end angle (rad, counter-clockwise
    /// when a1 > a0).
    Arc {
        /// Centre.
        centre: [f64; 2],
        /// Radius.
        radius: f64,
        /// Start angle.
        start: f64,
        /// End angle.
        end: f64,
        /// Points.
        points: usize,
    },
    /// `sine:x0,y0,length,amplitude,wavelength[,n]`: y = y0 + amplitude·sin(2π (x − x0) /
    /// wavelength) for x from x0 to x0 + length, metres.
    Sine {
        /// Start.
        origin: [f64; 2],
        /// Extent along x.
        length: f64,
        /// Amplitude.
        amplitude: f64,
        /// Wavelength.
        wavelength: f64,
        /// Points.
        points: usize,
    },
}

impl PathGen {
    /// The points.
    ///
    /// # Errors
    /// [`GeometryError::BadGenerator`] for a degenerate spec (zero length or radius,
    /// non-finite numbers, fewer than 4 points); errors of [`PathPoints::new`].
    pub fn points(&self) -> Result<PathPoints, GeometryError> {
        let bad = |message: &str| GeometryError::BadGenerator {
            spec: self.to_string(),
            message: message.into(),
        };
        let n = match *self {
            PathGen::Line { points, .. }
            | PathGen::Arc { points, .. }
            | PathGen::Sine { points, .. } => points,
        };
        if n < 4 {
            return Err(bad("needs at least 4 points"));
        }
        let at = |k: usize| k as f64 / (n - 1) as f64;
        let p: Vec<[f64; 2]> = match *self {
            PathGen::Line { from, to, .. } => {
                if (to[0] - from[0]).hypot(to[1] - from[1]) <= 0.0 {
                    return Err(bad("start and end are the same point"));
                }
                (0..n)
                    .map(|k| {
                        let t = at(k);
                        [
                            from[0] + t * (to[0] - from[0]),
                            from[1] + t * (to[1] - from[1]),
                        ]
                    })
                    .collect()
            }
            PathGen::Arc {
                centre,
                radius,
                start,
                end,
                ..
            } => {
                if radius.is_nan() || radius <= 0.0 || start == end {
                    return Err(bad("needs a positive radius and two different angles"));
                }
                (0..n)
                    .map(|k| {
                        let a = start + at(k) * (end - start);
                        [centre[0] + radius * a.cos(), centre[1] + radius * a.sin()]
                    })
                    .collect()
            }
            PathGen::Sine {
                origin,
                length,
                amplitude,
                wavelength,
                ..
            } => {
                if length.is_nan() || length <= 0.0 || wavelength.is_nan() || wavelength <= 0.0 {
                    return Err(bad("needs a positive length and wavelength"));
                }
                (0..n)
                    .map(|k| {
                        let x = at(k) * length;
                        [
                            origin[0] + x,
                            origin[1] + amplitude * (TAU * x / wavelength).sin(),
                        ]
                    })
                    .collect()
            }
        };
        PathPoints::new(p)
    }
}

impl fmt::Display for PathGen {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PathGen::Line { from, to, points } => write!(
                f,
                "line:{},{},{},{},{points}",
                from[0], from[1], to[0], to[1]
            ),
            PathGen::Arc {
                centre,
                radius,
                start,
                end,
                points,
            } => write!(
                f,
                "arc:{},{},{radius},{start},{end},{points}",
                centre[0], centre[1]
            ),
            PathGen::Sine {
                origin,
                length,
                amplitude,
                wavelength,
                points,
            } => write!(
                f,
                "sine:{},{},{length},{amplitude},{wavelength},{points}",
                origin[0], origin[1]
            ),
        }
    }
}

impl FromStr for PathGen {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let usage = "expected line:x0,y0,x1,y1[,n], arc:cx,cy,r,a0,a1[,n] or \
                     sine:x0,y0,length,amplitude,wavelength[,n]";
        let (kind, rest) = s.split_once(':').ok_or_else(|| format!("'{s}': {usage}"))?;
        let numbers: Vec<f64> = rest
            .split(',')
            .map(|v| {
                let x: f64 = v
                    .trim()
                    .parse()
                    .map_err(|_| format!("'{v}' in '{s}' is not a number"))?;
                if x.is_finite() {
                    Ok(x)
                } else {
                    Err(format!("'{v}' in '{s}' is not finite"))
                }
            })
            .collect::<Result<_, _>>()?;
        let wanted = match kind {
            "line" => 4,
            "arc" => 5,
            "sine" => 5,
            _ => return Err(format!("unknown path generator '{kind}': {usage}")),
        };
        let points = match numbers.len() {
            n if n == wanted => DEFAULT_GENERATED_POINTS,
            n if n == wanted + 1 => {
                let v = numbers[wanted];
                if v.fract() != 0.0 || !(4.0..=1e7).contains(&v) {
                    return Err(format!(
                        "point count {v} in '{s}' must be a whole number ≥ 4"
                    ));
                }
                v as usize
            }
            n => return Err(format!("'{s}' has {n} numbers: {usage}")),
        };
        let v = &numbers;
        Ok(match kind {
            "line" => PathGen::Line {
                from: [v[0], v[1]],
                to: [v[2], v[3]],
                points,
            },
            "arc" => PathGen::Arc {
                centre: [v[0], v[1]],
                radius: v[2],
                start: v[3],
                end: v[4],
                points,
            },
            _ => PathGen::Sine {
                origin: [v[0], v[1]],
                length: v[2],
                amplitude: v[3],
                wavelength: v[4],
                points,
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_round_trip_and_make_their_shapes() {
        for spec in [
            "line:2,-1,2,1",
            "arc:0,0,2.2,-0.6,0.6,40",
            "sine:1.5,0,1,0.1,0.5,80",
        ] {
            let g: PathGen = spec.parse().unwrap();
            assert_eq!(g.to_string().parse::<PathGen>().unwrap(), g);
            let p = g.points().unwrap();
            assert!(p.len() >= 40);
        }
        let arc: PathGen = "arc:1,2,0.5,0,3.0,7".parse().unwrap();
        for q in arc.points().unwrap().points() {
            assert!(((q[0] - 1.0).hypot(q[1] - 2.0) - 0.5).abs() < 1e-12);
        }
        let line = "line:0,0,3,4".parse::<PathGen>().unwrap().points().unwrap();
        assert_eq!(line.len(), DEFAULT_GENERATED_POINTS);
        assert_eq!(line.points()[99], [3.0, 4.0]);
    }

    #[test]
    fn bad_specs_are_refused_with_a_reason() {
        for spec in [
            "line:0,0,1",
            "circle:0,0,1",
            "line:0,0,1,x",
            "line:0,0,1,nan",
            "line:0,0,1,1,2",
            "line:0,0,1,1,4.5",
            "nothing",
        ] {
            assert!(spec.parse::<PathGen>().is_err(), "{spec}");
        }
        for spec in [
            "line:1,1,1,1",
            "arc:0,0,0,0,1",
            "arc:0,0,1,1,1",
            "sine:0,0,0,1,1",
        ] {
            let g: PathGen = spec.parse().unwrap();
            assert!(
                matches!(g.points(), Err(GeometryError::BadGenerator { .. })),
                "{spec}"
            );
        }
    }
}
