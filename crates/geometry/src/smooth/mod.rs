//! A C² curve through the points, reparameterised by true arc length.

mod arc;

use crate::error::GeometryError;
use crate::points::PathPoints;
use crate::sample::{PathSample, Span};
use crate::spline::CubicSpline;
pub use arc::ARC_TOL;

/// Points a smooth path needs: a not-a-knot cubic is defined from 4 points on.
pub const SMOOTH_MIN_POINTS: usize = 4;

/// How far past the end of a piece, relative to the curve's length (at least 1 m),
/// [`SmoothPath::eval_toward`] still takes λ to be on that end: a few ulps.
const KNOT_ROUNDING: f64 = 8.0 * f64::EPSILON;

/// Bisections of log α in [`SmoothPath::fit_within`] (the bracket spans 24 decades).
const BISECTIONS: usize = 60;

/// How a smoothing fit ([`SmoothPath::fit_within`]) came out.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Smoothing {
    /// The tolerance asked for, metres.
    pub tolerance: f64,
    /// The roughness weight α chosen, m³ (0: the tolerance is too tight to smooth at all,
    /// and the curve interpolates).
    pub weight: f64,
    /// The largest distance from a point to the curve at its parameter, metres.
    pub worst_deviation: f64,
}

/// The chord-length parameter of the points, checked for enough points.
fn chord_knots(points: &PathPoints) -> Result<Vec<f64>, GeometryError> {
    let p = points.points();
    if p.len() < SMOOTH_MIN_POINTS {
        return Err(GeometryError::TooFewPoints {
            needed: SMOOTH_MIN_POINTS,
            got: p.len(),
        });
    }
    let mut knots = Vec::with_capacity(p.len());
    knots.push(0.0);
    for w in p.windows(2) {
        let last = knots[knots.len() - 1];
        knots.push(last + (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]));
    }
    Ok(knots)
}

/// The smooth representation: x(u), y(u) not-a-knot cubic splines in the chord-length
/// parameter u, with arc length λ(u) by composite Gauss–Legendre quadrature per piece, inverted by
/// safeguarded Newton iteration. Tangent, curvature and dκ/dλ are analytic at any λ.
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothPath {
    x: CubicSpline,
    y: CubicSpline,
    /// Arc length at each knot (λ of point p_i).
    arc: Vec<f64>,
    /// Per piece, where it takes more than one Gauss–Legendre panel (none on well-sampled
    /// paths), the arc from its start to the start of each of its equal panels and to its end;
    /// empty for one panel.
    panel_arcs: Vec<Vec<f64>>,
    /// How the points were smoothed first, if they were ([`SmoothPath::fit_within`]).
    smoothing: Option<Smoothing>,
}

/// Shortest interval [`SmoothPath::sample_grid`] leaves when it moves a sample onto a knot, as
/// a fraction of the uniform step.
const MIN_GRID_GAP: f64 = 0.25;

/// How near a sample a knot of the curve is taken to be on it, relative to the end of the span
/// (at least 1 m): the rounding of λ_k = start + k·Δλ, which can land a sample an ulp to either
/// side of a knot it falls on (a generated line or arc whose point count fits the sample count).
/// The grids put such a sample on the knot exactly ([`Grid::Uniform`]), and the joint path
/// (pacer-kinematics) takes such a knot to be at the sample.
pub const KNOT_AT_SAMPLE: f64 = 1e-12;

/// Where the samples of a smooth path fall.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Grid {
    /// Uniform in λ ([`SmoothPath::sample_uniform`]): the grid of velocity limits alone.
    /// There q′ is continuous (the curve is C²), so nothing asks for samples elsewhere, and the
    /// ratio bound and every strategy are evaluated at N uniform values of λ. A sample that
    /// falls on a knot up to rounding ([`KNOT_AT_SAMPLE`]) is put on it exactly, so that it
    /// holds the limit from the piece that follows, as on [`Grid::Knots`].
    Uniform,
    /// Uniform in λ, with the sample nearest each knot moved onto it
    /// ([`SmoothPath::sample_grid`]): the grid of acceleration limits, where q″ jumps at the
    /// knots and λ̈ must be free to change there for the durations to converge.
    Knots,
}

impl std::str::FromStr for Grid {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "uniform" => Ok(Grid::Uniform),
            "knots" => Ok(Grid::Knots),
            _ => Err(format!("unknown grid '{s}' (expected uniform or knots)")),
        }
    }
}

/// Where a smooth path is traced: `samples` values of λ over `span`, on `grid`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sampling {
    /// The range of λ.
    pub span: Span,
    /// How many samples, at least 2.
    pub samples: usize,
    /// Where they fall.
    pub grid: Grid,
}

impl SmoothPath {
    /// Fits the curve through every point.
    ///
    /// # Errors
    /// [`GeometryError::TooFewPoints`] for fewer than [`SMOOTH_MIN_POINTS`],
    /// [`GeometryError::DegenerateFit`] for a spacing the fit cannot handle.
    pub fn fit(points: &PathPoints) -> Result<Self, GeometryError> {
        let knots = chord_knots(points)?;
        let p = points.points();
        let xs: Vec<f64> = p.iter().map(|q| q[0]).collect();
        let ys: Vec<f64> = p.iter().map(|q| q[1]).collect();
        let x = CubicSpline::not_a_knot(&knots, &xs)?;
        let y = CubicSpline::not_a_knot(&knots, &ys)?;
        Self::from_splines(&knots, x, y)
    }

    /// Fits a smooth curve that passes within `tolerance` metres of every point. Measured
    /// points carry rounding or noise, and a curve that interpolates them turns it into jumps
    /// of dκ/dλ at every knot. Here the points are first moved by the cubic smoothing splines
    /// x(u), y(u) in their chord-length parameter ([`CubicSpline::smoothing`]) with the
    /// largest roughness weight α that keeps every point within the tolerance (bisection on
    /// log α); the curve is then the not-a-knot interpolant of the moved points, as in
    /// [`Self::fit`], so its ends are not forced to zero curvature.
    ///
    /// # Errors
    /// [`GeometryError::BadSmoothing`] for a tolerance that is not positive and finite; as
    /// [`Self::fit`] otherwise.
    pub fn fit_within(
        points: &PathPoints,
        tolerance: f64,
    ) -> Result<(Self, Smoothing), GeometryError> {
        if !(tolerance > 0.0 && tolerance.is_finite()) {
            return Err(GeometryError::BadSmoothing { value: tolerance });
        }
        let knots = chord_knots(points)?;
        let p = points.points();
        let xs: Vec<f64> = p.iter().map(|q| q[0]).collect();
        let ys: Vec<f64> = p.iter().map(|q| q[1]).collect();
        let fit = |alpha: f64| -> Result<(Vec<f64>, Vec<f64>, f64), GeometryError> {
            let (_, gx) = CubicSpline::smoothing(&knots, &xs, alpha)?;
            let (_, gy) = CubicSpline::smoothing(&knots, &ys, alpha)?;
            let worst = (0..p.len())
                .map(|i| (gx[i] - xs[i]).hypot(gy[i] - ys[i]))
                .fold(0.0, f64::max);
            Ok((gx, gy, worst))
        };
        // α has units of length³; bracket it around the mean knot spacing cubed.
        let scale = (knots[knots.len() - 1] / (knots.len() - 1) as f64).powi(3);
        let (mut lo, mut hi) = ((1e-12 * scale).ln(), (1e12 * scale).ln());
        let mut best = fit(lo.exp())?;
        if best.2 > tolerance {
            // Even a near-interpolating fit misses (the tolerance is below rounding): the
            // interpolating curve is the closest there is.
            let report = Smoothing {
                tolerance,
                weight: 0.0,
                worst_deviation: 0.0,
            };
            let mut path = Self::fit(points)?;
            path.smoothing = Some(report);
            return Ok((path, report));
        }
        let mut best_alpha = lo.exp();
        for _ in 0..BISECTIONS {
            let mid = 0.5 * (lo + hi);
            let trial = fit(mid.exp())?;
            if trial.2 <= tolerance {
                (lo, best, best_alpha) = (mid, trial, mid.exp());
            } else {
                hi = mid;
            }
        }
        let (gx, gy, worst_deviation) = best;
        let x = CubicSpline::not_a_knot(&knots, &gx)?;
        let y = CubicSpline::not_a_knot(&knots, &gy)?;
        let report = Smoothing {
            tolerance,
            weight: best_alpha,
            worst_deviation,
        };
        let mut path = Self::from_splines(&knots, x, y)?;
        path.smoothing = Some(report);
        Ok((path, report))
    }

    /// The path of two splines on the chord-length knots, with its arc length per piece.
    fn from_splines(knots: &[f64], x: CubicSpline, y: CubicSpline) -> Result<Self, GeometryError> {
        let n = knots.len();
        let mut path = Self {
            x,
            y,
            arc: Vec::with_capacity(n),
            panel_arcs: Vec::with_capacity(n),
            smoothing: None,
        };
        path.arc.push(0.0);
        for i in 0..n - 1 {
            let table = path.choose_panels(i)?;
            path.panel_arcs.push(table);
            let h = knots[i + 1] - knots[i];
            let last = path.arc[i];
            let piece = path.arc_within(i, h);
            path.arc.push(last + piece);
        }
        Ok(path)
    }

    /// How the points were smoothed before the fit; `None` for [`Self::fit`].
    pub fn smoothing(&self) -> Option<Smoothing> {
        self.smoothing
    }

    /// Total arc length L.
    pub fn length(&self) -> f64 {
        self.arc[self.arc.len() - 1]
    }

    /// Arc length λ of each input point p_i.
    pub fn knot_lambdas(&self) -> &[f64] {
        &self.arc
    }

    /// The span that covers the same points as the course samples: from p_0 to p_{M−2}.
    ///
    /// The discrete representation has no sample at p_{M−1}, and a smooth curve through the
    /// last point can leave an arm's reach right there (the S-letter path does, shortly before
    /// p_100), so this, not the whole curve, is the default span.
    pub fn course_span(&self) -> Span {
        Span {
            start: 0.0,
            end: self.arc[self.arc.len() - 2],
        }
    }

    /// The geometry at arc length `lambda`. At a knot this is the limit from the piece that
    /// follows it (see [`Self::eval_toward`] for the other side).
    ///
    /// # Errors
    /// [`GeometryError::LambdaOutsidePath`] outside `[0, L]` (rounding is clamped).
    pub fn eval(&self, lambda: f64) -> Result<PathSample, GeometryError> {
        self.eval_toward(lambda, lambda)
    }

    /// The geometry at `lambda` evaluated on the polynomial piece that holds `toward`: at a
    /// knot, `toward` below it gives the limit from before the knot (where dκ/dλ jumps, the
    /// two differ). `lambda` outside that piece by more than a few ulps of the length is evaluated
    /// on the piece that holds it; within them, at the piece's end (a λ computed as
    /// λ_k + s·Δλ can land an ulp past a knot it is meant to be on).
    ///
    /// # Errors
    /// [`GeometryError::LambdaOutsidePath`] outside `[0, L]` (rounding is clamped).
    pub fn eval_toward(&self, lambda: f64, toward: f64) -> Result<PathSample, GeometryError> {
        let length = self.length();
        let slack = 1e-9 * length.max(1.0);
        if !(lambda >= -slack && lambda <= length + slack) {
            return Err(GeometryError::LambdaOutsidePath { lambda, length });
        }
        let lambda = lambda.clamp(0.0, length);
        let mut i = self.piece_of(toward.clamp(0.0, length));
        let rounding = KNOT_ROUNDING * length.max(1.0);
        if lambda < self.arc[i] - rounding || lambda > self.arc[i + 1] + rounding {
            i = self.piece_of(lambda);
        }
        let along = (lambda - self.arc[i]).clamp(0.0, self.arc[i + 1] - self.arc[i]);
        let h = self.knot(i + 1) - self.knot(i);
        let guess = h * along / (self.arc[i + 1] - self.arc[i]);
        let s = self.invert_arc(i, along, guess);
        Ok(self.sample_at(i, s, lambda))
    }

    /// `n ≥ 2` samples at uniform λ over `span` (first and last at its ends).
    ///
    /// # Errors
    /// [`GeometryError::TooFewSamples`], [`GeometryError::SpanOutsidePath`].
    pub fn sample_uniform(&self, span: Span, n: usize) -> Result<Vec<PathSample>, GeometryError> {
        Ok(self.uniform(span, n)?.collect())
    }

    /// The grid a joint path is traced on: `n ≥ 2` samples over `span`, uniform in λ except
    /// that the sample nearest each knot strictly inside the span is moved onto the knot.
    ///
    /// dκ/dλ jumps at a knot, and so does q″ of an arm that traces the curve, and with it the
    /// joint accelerations q̈ = q′λ̈ + q″λ̇². On a grid with constant λ̈ per interval, an
    /// interval that holds a knot must meet the acceleration limits on both of its sides with
    /// one λ̈, which caps λ̇ at the knot by an amount that does not shrink as the grid is
    /// refined. With the knot a sample, λ̈ may change there, as the continuous optimum's does.
    /// A sample at a knot holds the limit from the piece that follows it (as [`Self::eval`]).
    ///
    /// A knot is left inside its interval when its nearest sample is an end of the span or
    /// already moved onto another knot, or when moving it would leave an interval shorter
    /// than a quarter of the uniform step (knots closer together than the samples).
    ///
    /// # Errors
    /// As [`Self::sample_uniform`].
    pub fn sample_grid(&self, span: Span, n: usize) -> Result<Vec<PathSample>, GeometryError> {
        let mut samples = self.sample_uniform(span, n)?;
        let span = span.within(self.length())?;
        let min_gap = MIN_GRID_GAP * span.length() / (n - 1) as f64;
        let mut last_moved = None;
        // Knots ascend, so the nearest samples do too.
        for (knot, i) in self.knots_by_inner_sample(span, n) {
            if last_moved == Some(i) {
                continue;
            }
            if knot - samples[i - 1].lambda < min_gap || samples[i + 1].lambda - knot < min_gap {
                continue;
            }
            samples[i] = self.eval(knot)?;
            last_moved = Some(i);
        }
        Ok(samples)
    }

    /// Each knot strictly inside `span` (within the curve) with the index of the nearest of `n`
    /// samples uniform over it, where that is not an end of the span: the knots the grids may
    /// put a sample on.
    fn knots_by_inner_sample(
        &self,
        span: Span,
        n: usize,
    ) -> impl Iterator<Item = (f64, usize)> + '_ {
        let step = span.length() / (n - 1) as f64;
        self.arc[1..self.arc.len() - 1]
            .iter()
            .filter(move |&&knot| knot > span.start && knot < span.end)
            .map(move |&knot| (knot, ((knot - span.start) / step).round() as usize))
            .filter(move |&(_, i)| i > 0 && i < n - 1)
    }

    /// The samples of `sampling`: [`Self::sample_uniform`] or [`Self::sample_grid`], by its grid.
    ///
    /// # Errors
    /// As [`Self::sample_uniform`].
    pub fn sample_on(&self, sampling: Sampling) -> Result<Vec<PathSample>, GeometryError> {
        let Sampling {
            span,
            samples,
            grid,
        } = sampling;
        match grid {
            Grid::Uniform => {
                let mut uniform = self.sample_uniform(span, samples)?;
                self.onto_knots_at_samples(span, &mut uniform)?;
                Ok(uniform)
            }
            Grid::Knots => self.sample_grid(span, samples),
        }
    }

    /// Puts each sample of a uniform grid over `span` that lies on a knot strictly inside it up
    /// to [`KNOT_AT_SAMPLE`] exactly on the knot. Otherwise a sample an ulp before a knot
    /// would hold q″ from the piece before it, where the interval that starts there needs the
    /// one after it, and the knot would lie past the interval that holds it.
    fn onto_knots_at_samples(
        &self,
        span: Span,
        samples: &mut [PathSample],
    ) -> Result<(), GeometryError> {
        let span = span.within(self.length())?;
        let near = KNOT_AT_SAMPLE * span.end.abs().max(1.0);
        for (knot, i) in self.knots_by_inner_sample(span, samples.len()) {
            if (samples[i].lambda - knot).abs() <= near {
                samples[i] = self.eval(knot)?;
            }
        }
        Ok(())
    }

    /// The geometry at each of `lambdas`, which must strictly increase, at least two: a grid
    /// given by its values (as a trajectory file records it). At a knot, the limit from the
    /// piece that follows it (as [`Self::eval`]).
    ///
    /// # Errors
    /// [`GeometryError::TooFewSamples`]; [`GeometryError::SamplesNotIncreasing`] at the first
    /// value that is not above the one before it (or is not finite);
    /// [`GeometryError::LambdaOutsidePath`].
    pub fn sample_at_lambdas(&self, lambdas: &[f64]) -> Result<Vec<PathSample>, GeometryError> {
        if lambdas.len() < 2 {
            return Err(GeometryError::TooFewSamples { got: lambdas.len() });
        }
        let mut previous = f64::NEG_INFINITY;
        for (index, &lambda) in lambdas.iter().enumerate() {
            if !(lambda.is_finite() && lambda > previous) {
                return Err(GeometryError::SamplesNotIncreasing { index, lambda });
            }
            previous = lambda;
        }
        lambdas.iter().map(|&lambda| self.eval(lambda)).collect()
    }

    /// The samples of [`Self::sample_uniform`] one at a time, without a buffer: each is
    /// predicted from the previous one and refined by Newton's method.
    ///
    /// # Errors
    /// [`GeometryError::TooFewSamples`], [`GeometryError::SpanOutsidePath`].
    pub fn uniform(&self, span: Span, n: usize) -> Result<UniformSamples<'_>, GeometryError> {
        if n < 2 {
            return Err(GeometryError::TooFewSamples { got: n });
        }
        let span = span.within(self.length())?;
        let piece = self.piece_of(span.start);
        let s = self.invert_arc(piece, span.start - self.arc[piece], 0.0);
        Ok(UniformSamples {
            path: self,
            span,
            n,
            k: 0,
            piece,
            s,
            step: span.length() / (n - 1) as f64,
        })
    }

    /// The piece holding `lambda` (clamped to the first and last).
    #[inline]
    fn piece_of(&self, lambda: f64) -> usize {
        (self.arc.partition_point(|&a| a <= lambda).max(1) - 1).min(self.arc.len() - 2)
    }

    #[inline]
    fn knot(&self, i: usize) -> f64 {
        self.x.knots()[i]
    }

    /// Analytic geometry at local coordinate `s` of piece `i`, labelled with `lambda`.
    #[inline]
    fn sample_at(&self, i: usize, s: f64, lambda: f64) -> PathSample {
        let [x0, x1, x2, x3] = self.x.derivatives(i, s);
        let [y0, y1, y2, y3] = self.y.derivatives(i, s);
        let v2 = x1 * x1 + y1 * y1;
        let v = v2.sqrt();
        let cross = x1 * y2 - y1 * x2;
        let cross_rate = x1 * y3 - y1 * x3;
        let dot = x1 * x2 + y1 * y2;
        let v3 = v2 * v;
        PathSample {
            lambda,
            point: [x0, y0],
            tangent: [x1 / v, y1 / v],
            curvature: cross / v3,
            dcurvature: cross_rate / (v3 * v) - 3.0 * cross * dot / (v3 * v3),
        }
    }
}

/// Iterator over uniform samples of a [`SmoothPath`], from [`SmoothPath::uniform`].
#[derive(Debug, Clone)]
pub struct UniformSamples<'a> {
    path: &'a SmoothPath,
    span: Span,
    n: usize,
    k: usize,
    piece: usize,
    s: f64,
    step: f64,
}

impl Iterator for UniformSamples<'_> {
    type Item = PathSample;

    #[inline]
    fn next(&mut self) -> Option<PathSample> {
        let (k, n, p) = (self.k, self.n, self.path);
        if k >= n {
            return None;
        }
        self.k += 1;
        let lambda = match k {
            0 => return Some(p.sample_at(self.piece, self.s, self.span.start)),
            _ if k == n - 1 => self.span.end,
            _ => self.span.start + self.step * k as f64,
        };
        // Predict from the previous sample, then walk pieces if needed.
        let mut guess = p.predict(self.piece, self.s, self.step);
        let last_piece = p.arc.len() - 2;
        while self.piece < last_piece && lambda > p.arc[self.piece + 1] {
            guess -= p.knot(self.piece + 1) - p.knot(self.piece);
            self.piece += 1;
        }
        let i = self.piece;
        let h = p.knot(i + 1) - p.knot(i);
        if !(0.0..=h).contains(&guess) {
            guess = h * (lambda - p.arc[i]) / (p.arc[i + 1] - p.arc[i]);
        }
        self.s = p.invert_arc(i, lambda - p.arc[i], guess);
        Some(p.sample_at(i, self.s, lambda))
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = self.n - self.k;
        (left, Some(left))
    }
}

impl ExactSizeIterator for UniformSamples<'_> {}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn arc_points(radius: f64, sweep: f64, n: usize) -> PathPoints {
        PathPoints::new(
            (0..n)
                .map(|k| {
                    let a = sweep * k as f64 / (n - 1) as f64;
                    [radius * a.cos(), radius * a.sin()]
                })
                .collect(),
        )
        .unwrap()
    }

    #[test]
    fn circle_has_its_length_and_curvature() {
        let path = SmoothPath::fit(&arc_points(2.0, PI, 41)).unwrap();
        assert!(
            (path.length() - 2.0 * PI).abs() < 1e-5,
            "L = {}",
            path.length()
        );
        for s in path
            .sample_uniform(Span::new(0.5, 5.5).unwrap(), 50)
            .unwrap()
        {
            assert!((s.curvature - 0.5).abs() < 5e-4, "kappa = {}", s.curvature);
            assert!(s.dcurvature.abs() < 2e-2, "dkappa = {}", s.dcurvature);
            let a = s.lambda / 2.0;
            assert!((s.point[0] - 2.0 * a.cos()).abs() < 1e-5);
            assert!((s.tangent[0] + a.sin()).abs() < 1e-5);
        }
    }

    #[test]
    fn the_grid_puts_a_sample_on_every_knot_it_resolves() {
        let pts = PathPoints::new(vec![
            [0.0, 0.0],
            [1.0, 0.3],
            [1.5, 1.2],
            [1.2, 2.0],
            [1.25, 2.1],
            [2.0, 2.6],
            [3.0, 2.4],
        ])
        .unwrap();
        let path = SmoothPath::fit(&pts).unwrap();
        let knots = path.knot_lambdas().to_vec();
        let span = Span::new(0.2, knots[6]).unwrap();
        let on_knot = |g: &[PathSample], knot: f64| g.iter().any(|s| s.lambda == knot);
        for n in [4, 12, 50, 400] {
            let uniform = path.sample_uniform(span, n).unwrap();
            let grid = path.sample_grid(span, n).unwrap();
            assert_eq!(grid.len(), n);
            assert_eq!(grid[0].lambda, uniform[0].lambda);
            assert_eq!(grid[n - 1].lambda, uniform[n - 1].lambda);
            let step = span.length() / (n - 1) as f64;
            for (k, (g, u)) in grid.iter().zip(&uniform).enumerate() {
                // Each sample is the uniform one or a knot within half a step of it, and at
                // a knot it is the limit from the piece that follows.
                if g.lambda != u.lambda {
                    assert!(knots.contains(&g.lambda), "N = {n}, sample {k}");
                    assert!((g.lambda - u.lambda).abs() <= 0.5 * step + 1e-12);
                    let after = path.eval_toward(g.lambda, g.lambda + 1e-9).unwrap();
                    assert_eq!(g.dcurvature, after.dcurvature);
                }
                if k > 0 {
                    assert!(g.lambda - grid[k - 1].lambda >= MIN_GRID_GAP * step - 1e-12);
                }
            }
            // Knots 1–3 and 5 are far apart: from 12 samples on each is a sample. Knot 4 is
            // 0.11 after knot 3: at 12 samples (a step of 0.45) moving one onto it would leave
            // an interval under a quarter step, at 50 it does not.
            if n >= 12 {
                for j in [1, 2, 3, 5] {
                    assert!(on_knot(&grid, knots[j]), "N = {n}, knot {j}");
                }
            }
            assert_eq!(on_knot(&grid, knots[4]), n >= 50, "N = {n}, knot 4");
            // The end of the span is a knot, and stays the last sample.
            assert!(!on_knot(&grid[..n - 1], knots[6]));
        }
    }

    #[test]
    fn a_grid_given_by_its_lambda_is_evaluated_there_and_checked() {
        let path = SmoothPath::fit(&arc_points(2.0, PI, 41)).unwrap();
        let knot = path.knot_lambdas()[3];
        let samples = path.sample_at_lambdas(&[0.0, 0.3, knot, 3.0]).unwrap();
        assert_eq!(samples.len(), 4);
        assert_eq!(samples[2].lambda, knot);
        assert_eq!(samples[2].dcurvature, path.eval(knot).unwrap().dcurvature);
        assert!(matches!(
            path.sample_at_lambdas(&[1.0]),
            Err(GeometryError::TooFewSamples { got: 1 })
        ));
        assert!(matches!(
            path.sample_at_lambdas(&[0.0, 1.0, 1.0]),
            Err(GeometryError::SamplesNotIncreasing { index: 2, .. })
        ));
        assert!(matches!(
            path.sample_at_lambdas(&[0.0, f64::NAN]),
            Err(GeometryError::SamplesNotIncreasing { index: 1, .. })
        ));
        assert!(matches!(
            path.sample_at_lambdas(&[0.0, 100.0]),
            Err(GeometryError::LambdaOutsidePath { .. })
        ));
    }

    #[test]
    fn uniform_sampling_matches_pointwise_evaluation_and_is_arc_length() {
        let pts = PathPoints::new(vec![
            [0.0, 0.0],
            [1.0, 0.3],
            [1.5, 1.2],
            [1.2, 2.0],
            [2.0, 2.6],
            [3.0, 2.4],
        ])
        .unwrap();
        let path = SmoothPath::fit(&pts).unwrap();
        let span = Span::new(0.0, path.length()).unwrap();
        let samples = path.sample_uniform(span, 400).unwrap();
        for s in &samples {
            let e = path.eval(s.lambda).unwrap();
            assert!((e.point[0] - s.point[0]).abs() < 1e-12);
            assert!(
                (e.point[1] - s.point[1]).abs() < 1e-12,
                "{} {:e}",
                s.lambda,
                e.point[1] - s.point[1]
            );
        }
        // Chords between close samples approach the arc-length step.
        let step = path.length() / 399.0;
        for w in samples.windows(2) {
            let chord = (w[1].point[0] - w[0].point[0]).hypot(w[1].point[1] - w[0].point[1]);
            assert!((chord - step).abs() < 1e-4 * step);
        }
        for (k, p) in pts.points().iter().enumerate() {
            let e = path.eval(path.knot_lambdas()[k]).unwrap();
            assert!((e.point[0] - p[0]).abs() < 1e-12 && (e.point[1] - p[1]).abs() < 1e-12);
        }
    }

    #[test]
    fn curvature_derivatives_match_finite_differences() {
        let path = SmoothPath::fit(&arc_points(1.0, 2.0, 9).scaled(1.3).unwrap()).unwrap();
        let h = 1e-5;
        for j in 1..20 {
            // Away from the knots, where dκ/dλ of a C² cubic jumps.
            let l = path.length() * (j as f64 + 0.37) / 20.5;
            let (a, b, c) = (
                path.eval(l - h).unwrap(),
                path.eval(l).unwrap(),
                path.eval(l + h).unwrap(),
            );
            let dk = (c.curvature - a.curvature) / (2.0 * h);
            assert!(
                (dk - b.dcurvature).abs() < 1e-5 * (1.0 + dk.abs()),
                "at {l}: {dk} vs {}",
                b.dcurvature
            );
            let turn = c.tangent[1].atan2(c.tangent[0]) - a.tangent[1].atan2(a.tangent[0]);
            assert!((turn / (2.0 * h) - b.curvature).abs() < 1e-6);
            let dx = (c.point[0] - a.point[0]) / (2.0 * h);
            assert!((dx - b.tangent[0]).abs() < 1e-8);
        }
    }

    /// A curve through five zig-zag points: dκ/dλ jumps at its middle knots.
    fn wavy() -> SmoothPath {
        let pts = PathPoints::new(vec![
            [0.0, 0.0],
            [1.0, 0.4],
            [2.0, 0.1],
            [3.0, 0.9],
            [4.0, 0.2],
        ])
        .unwrap();
        SmoothPath::fit(&pts).unwrap()
    }

    #[test]
    fn one_sided_evaluation_at_a_knot() {
        let path = wavy();
        let knot = path.knot_lambdas()[2];
        let (below, above) = (
            path.eval_toward(knot, knot - 0.1).unwrap(),
            path.eval_toward(knot, knot + 0.1).unwrap(),
        );
        assert!((below.point[0] - above.point[0]).abs() < 1e-12);
        assert!(
            (below.curvature - above.curvature).abs() < 1e-10,
            "C² curve"
        );
        let h = 1e-6;
        let left = (below.curvature - path.eval(knot - h).unwrap().curvature) / h;
        let right = (path.eval(knot + h).unwrap().curvature - above.curvature) / h;
        assert!((left - below.dcurvature).abs() < 1e-3 * (1.0 + left.abs()));
        assert!((right - above.dcurvature).abs() < 1e-3 * (1.0 + right.abs()));
        assert!(
            (left - right).abs() > 1e-2,
            "dκ/dλ jumps at a knot of this path"
        );
    }

    /// A λ that rounding put an ulp or a few past a knot (as λ_k + 1·Δλ can land past
    /// λ_{k+1}) still takes the side `toward` asks for; one further off takes its own piece.
    #[test]
    fn one_sided_evaluation_holds_an_ulp_past_the_knot() {
        let path = wavy();
        let mut jumps = 0;
        for &knot in &path.knot_lambdas()[1..path.knot_lambdas().len() - 1] {
            let before = path.eval_toward(knot, knot - 0.1).unwrap().dcurvature;
            let after = path.eval_toward(knot, knot + 0.1).unwrap().dcurvature;
            // (Not-a-knot ends: no jump at the first and last inner knots.)
            if (before - after).abs() < 1e-2 {
                continue;
            }
            jumps += 1;
            let (past, short) = (knot.next_up().next_up(), knot.next_down().next_down());
            let from_before = path.eval_toward(past, knot - 0.1).unwrap();
            let from_after = path.eval_toward(short, knot + 0.1).unwrap();
            assert_eq!(from_before.lambda, past);
            assert!((from_before.dcurvature - before).abs() < 1e-9 * (1.0 + before.abs()));
            assert!((from_after.dcurvature - after).abs() < 1e-9 * (1.0 + after.abs()));
            // A micrometre past the knot is on the next piece, whatever `toward` says.
            let beyond = path
                .eval_toward(knot + 1e-6, knot - 0.1)
                .unwrap()
                .dcurvature;
            assert!((beyond - after).abs() < 1e-3 * (1.0 + after.abs()));
        }
        assert!(jumps > 0, "dκ/dλ jumps at an inner knot of this path");
    }

    #[test]
    fn out_of_range_is_an_error() {
        let path = SmoothPath::fit(&arc_points(1.0, 1.0, 5)).unwrap();
        assert!(matches!(
            path.eval(-0.1),
            Err(GeometryError::LambdaOutsidePath { .. })
        ));
        assert!(matches!(
            path.eval(f64::NAN),
            Err(GeometryError::LambdaOutsidePath { .. })
        ));
        assert!(path.sample_uniform(path.course_span(), 1).is_err());
    }

    /// |jump of dκ/dλ| at each inner knot.
    fn dkappa_jumps(path: &SmoothPath) -> Vec<f64> {
        let knots = path.knot_lambdas();
        knots[1..knots.len() - 1]
            .iter()
            .map(|&l| {
                let before = path.eval_toward(l, l - 1e-7).unwrap().dcurvature;
                let after = path.eval_toward(l, l + 1e-7).unwrap().dcurvature;
                (after - before).abs()
            })
            .collect()
    }

    #[test]
    fn smoothing_stays_within_the_tolerance_and_calms_dkappa() {
        // An arc rounded to 4 decimals, as the S-letter data are.
        let round = |v: f64| (v * 1e4).round() / 1e4;
        let exact = arc_points(2.0, 1.5, 60);
        let rounded = PathPoints::new(
            exact
                .points()
                .iter()
                .map(|p| [round(p[0]), round(p[1])])
                .collect(),
        )
        .unwrap();
        let interpolating = SmoothPath::fit(&rounded).unwrap();
        let (smooth, report) = SmoothPath::fit_within(&rounded, 3e-4).unwrap();
        assert!(report.worst_deviation <= 3e-4 && report.worst_deviation > 1e-4);
        assert!(report.weight > 0.0);
        // Every point is within the tolerance of the curve.
        for (p, &l) in rounded.points().iter().zip(smooth.knot_lambdas()) {
            let q = smooth.eval(l).unwrap().point;
            let dist = (q[0] - p[0]).hypot(q[1] - p[1]);
            assert!(dist <= 3e-4 * (1.0 + 1e-9), "{dist}");
        }
        // Inside, the jumps of dκ/dλ fall tenfold; near the ends, where the smoothing is
        // one-sided, they stay below the interpolating curve's worst.
        let (rough, calm) = (dkappa_jumps(&interpolating), dkappa_jumps(&smooth));
        let rms = |j: &[f64]| (j.iter().map(|v| v * v).sum::<f64>() / j.len() as f64).sqrt();
        let inner = 3..rough.len() - 3;
        assert!(rms(&calm[inner.clone()]) < 0.1 * rms(&rough[inner]));
        let worst = |j: &[f64]| j.iter().copied().fold(0.0, f64::max);
        assert!(worst(&calm) < worst(&rough));
        // And away from the natural ends, the curvature is the circle's.
        let mid = smooth.eval(0.5 * smooth.length()).unwrap();
        assert!((mid.curvature - 0.5).abs() < 1e-2, "{}", mid.curvature);
    }

    #[test]
    fn smoothing_tolerance_must_be_positive_and_finite() {
        let points = arc_points(2.0, 1.0, 10);
        for bad in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                SmoothPath::fit_within(&points, bad),
                Err(GeometryError::BadSmoothing { .. })
            ));
        }
    }

    /// The project's `data/near_cusp_sine.json`: a steep sine of 29 points rounded to 4
    /// decimals (a fuzz case), where in the first piece |r′| falls to 0.0019 from 1.25, a
    /// near-cusp that turns the tangent round within a fraction of a millimetre.
    fn near_cusp() -> PathPoints {
        PathPoints::from_json_str(include_str!("../../../../data/near_cusp_sine.json")).unwrap()
    }

    /// ∫ₐᵇ |r′| du over piece `i` by adaptive Simpson, to 1e-17 per panel: a rule of its
    /// own against the Gauss–Legendre panels.
    fn simpson_arc(path: &SmoothPath, i: usize, a: f64, b: f64) -> f64 {
        let speed = |s: f64| path.x.slope(i, s).hypot(path.y.slope(i, s));
        /// Simpson on [a, b] with f at a, b and the midpoint, and `whole` its estimate.
        fn step(
            f: &dyn Fn(f64) -> f64,
            (a, fa): (f64, f64),
            (b, fb): (f64, f64),
            fm: f64,
            whole: f64,
            depth: u32,
        ) -> f64 {
            let m = 0.5 * (a + b);
            let (flm, frm) = (f(0.5 * (a + m)), f(0.5 * (m + b)));
            let left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
            let right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
            if depth > 40 || (left + right - whole).abs() < 1e-17 {
                return left + right + (left + right - whole) / 15.0;
            }
            step(f, (a, fa), (m, fm), flm, left, depth + 1)
                + step(f, (m, fm), (b, fb), frm, right, depth + 1)
        }
        let (fa, fm, fb) = (speed(a), speed(0.5 * (a + b)), speed(b));
        let whole = (b - a) / 6.0 * (fa + 4.0 * fm + fb);
        step(&speed, (a, fa), (b, fb), fm, whole, 0)
    }

    #[test]
    fn the_arc_length_holds_through_a_near_cusp() {
        let path = SmoothPath::fit(&near_cusp()).unwrap();
        // 256 panels, the most before, left the first piece 1.8e-9 m long, and the arc to a
        // point inside it off by amounts that changed with the point.
        assert!(path.panels(0) > 256, "{}", path.panels(0));
        let h = path.knot(1) - path.knot(0);
        for k in 0..=40 {
            let s = h * f64::from(k) / 40.0;
            let (ours, reference) = (path.arc_within(0, s), simpson_arc(&path, 0, 0.0, s));
            assert!(
                (ours - reference).abs() < 1e-13,
                "s = {s}: {ours} vs {reference}"
            );
        }
        let next = path.knot(2) - path.knot(1);
        assert!((path.arc_within(1, next) - simpson_arc(&path, 1, 0.0, next)).abs() < 1e-14);
    }
}
