//! The course method: the raw polyline, sampled at the start of each segment.

use crate::error::GeometryError;
use crate::points::PathPoints;
use crate::sample::{PathSample, Span};
use crate::vec2::{norm, sub, REL_EPS};
use std::f64::consts::{PI, TAU};

/// Points a discrete path needs: two segments, so that one forward difference exists.
pub const DISCRETE_MIN_POINTS: usize = 3;

/// The course samples k = 0 … M−2: sample k sits at p_k with the tangent of segment k and
/// λ_k the cumulative chord length. p_{M−1} ends the last segment and is not a sample.
///
/// Curvature is the forward difference of the segment direction (the turn at p_{k+1} over the
/// length of segment k, the last sample reusing the last difference); dκ/dλ likewise. They are
/// informative only: the discrete joint path differentiates q itself.
///
/// # Errors
/// [`GeometryError::TooFewPoints`] for fewer than [`DISCRETE_MIN_POINTS`].
pub fn course_samples(points: &PathPoints) -> Result<Vec<PathSample>, GeometryError> {
    let p = points.points();
    if p.len() < DISCRETE_MIN_POINTS {
        return Err(GeometryError::TooFewPoints {
            needed: DISCRETE_MIN_POINTS,
            got: p.len(),
        });
    }
    let count = p.len() - 1;
    let mut samples = Vec::with_capacity(count);
    let mut lambda = 0.0;
    for k in 0..count {
        let d = sub(p[k + 1], p[k]);
        let len = norm(d);
        samples.push(PathSample {
            lambda,
            point: p[k],
            tangent: [d[0] / len, d[1] / len],
            curvature: 0.0,
            dcurvature: 0.0,
        });
        lambda += len;
    }
    forward_difference(
        &mut samples,
        |s| s.tangent[1].atan2(s.tangent[0]),
        true,
        |s, v| s.curvature = v,
    );
    forward_difference(
        &mut samples,
        |s| s.curvature,
        false,
        |s, v| s.dcurvature = v,
    );
    Ok(samples)
}

/// Course samples restricted to `span` (those with λ inside it).
///
/// # Errors
/// As [`course_samples`], [`GeometryError::SpanOutsidePath`], and
/// [`GeometryError::TooFewPoints`] when the span holds fewer than 2 samples.
pub fn course_samples_in(
    points: &PathPoints,
    span: Span,
) -> Result<Vec<PathSample>, GeometryError> {
    let all = course_samples(points)?;
    let last = all.last().map_or(0.0, |s| s.lambda);
    let span = span.within(last)?;
    let slack = REL_EPS * last.max(1.0) * 16.0;
    let kept: Vec<PathSample> = all
        .into_iter()
        .filter(|s| s.lambda >= span.start - slack && s.lambda <= span.end + slack)
        .collect();
    if kept.len() < 2 {
        return Err(GeometryError::TooFewPoints {
            needed: 2,
            got: kept.len(),
        });
    }
    Ok(kept)
}

/// Forward differences `(f(k+1) − f(k)) / Δλ_k`, the last sample reusing the previous one;
/// with `angle`, differences are wrapped into (−π, π].
fn forward_difference(
    samples: &mut [PathSample],
    f: impl Fn(&PathSample) -> f64,
    angle: bool,
    set: impl Fn(&mut PathSample, f64),
) {
    let n = samples.len();
    let diffs: Vec<f64> = samples
        .windows(2)
        .map(|w| {
            let mut d = f(&w[1]) - f(&w[0]);
            if angle {
                d = (d + PI).rem_euclid(TAU) - PI;
            }
            d / (w[1].lambda - w[0].lambda)
        })
        .collect();
    for (k, s) in samples.iter_mut().enumerate() {
        set(s, diffs[k.min(n - 2)]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn course_samples_follow_the_polyline() {
        let pts = PathPoints::new(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 2.0], [0.0, 2.0]]).unwrap();
        let s = course_samples(&pts).unwrap();
        assert_eq!(s.len(), 3);
        assert_eq!(
            s.iter().map(|s| s.lambda).collect::<Vec<_>>(),
            vec![0.0, 1.0, 3.0]
        );
        assert_eq!(s[1].tangent, [0.0, 1.0]);
        assert!((s[0].curvature - PI / 2.0).abs() < 1e-15);
        assert!((s[1].curvature - PI / 4.0).abs() < 1e-15);
        assert_eq!(s[2].curvature, s[1].curvature);
    }

    #[test]
    fn span_selects_samples_and_needs_two() {
        let pts = PathPoints::new(vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]]).unwrap();
        let s = course_samples_in(&pts, Span::new(0.5, 2.0).unwrap()).unwrap();
        assert_eq!(s.len(), 2);
        assert!(course_samples_in(&pts, Span::new(0.2, 0.8).unwrap()).is_err());
        assert!(matches!(
            course_samples_in(&pts, Span::new(0.0, 9.0).unwrap()),
            Err(GeometryError::SpanOutsidePath { .. })
        ));
        assert!(matches!(
            course_samples(&PathPoints::new(vec![[0.0, 0.0], [1.0, 0.0]]).unwrap()),
            Err(GeometryError::TooFewPoints { needed: 3, got: 2 })
        ));
    }
}
