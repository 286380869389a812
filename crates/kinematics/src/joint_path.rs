//! The joint path q(λ) of a 3R arm whose tool follows a path, held normal to it, with q′ and q″.

use crate::analytic::{Arm3R, Branch, Frame3R, SINGULAR_SIN};
use crate::angle::unwrap_near;
use crate::arm::PlanarArm;
use crate::error::KinematicsError;
use pacer_geometry::{
    discrete, GeometryError, PathPoints, PathSample, Representation, Side, SmoothPath, Span, Vec2,
};

/// The joint-space view of the path at one λ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointState {
    /// Arc length, metres.
    pub lambda: f64,
    /// Joint angles (unwrapped along the path).
    pub q: [f64; 3],
    /// q′ = dq/dλ, rad/m.
    pub dq: [f64; 3],
    /// q″ = d²q/dλ², rad/m².
    pub d2q: [f64; 3],
    /// Task rate x′ = dx/dλ = (t_x, t_y, θ′) that `dq` realises (J q′ = x′).
    pub task_rate: [f64; 3],
    /// Tool tip target on the path.
    pub point: Vec2,
    /// Tool direction (the chosen normal).
    pub normal: Vec2,
    /// Distance of the wrist from the base.
    pub wrist_radius: f64,
}

/// A joint that moves between two samples far more than its rates at both ends allow
/// (0.5 rad, and four times what q′ explains) has passed a singularity between them, where the
/// samples did not land on it: the wrist through the base, for one.
fn jumps_between_samples(states: &[JointState]) -> Result<(), KinematicsError> {
    for (k, w) in states.windows(2).enumerate() {
        let h = w[1].lambda - w[0].lambda;
        for i in 0..3 {
            let moved = (w[1].q[i] - w[0].q[i]).abs();
            let allowed = 4.0 * w[0].dq[i].abs().max(w[1].dq[i].abs()) * h + 0.05;
            if moved > 0.5 && moved > allowed {
                return Err(KinematicsError::SingularPath {
                    first_index: k,
                    last_index: k + 1,
                    count: 2,
                    lambda_start: w[0].lambda,
                    lambda_end: w[1].lambda,
                    worst_wrist_radius: w[0].wrist_radius.min(w[1].wrist_radius),
                });
            }
        }
    }
    Ok(())
}

/// A knot of the smooth curve inside the span, where q″ jumps: the joint state from both sides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KnotState {
    /// Interval k holding the knot (λ_k < λ ≤ λ_{k+1}).
    pub interval: usize,
    /// Fraction of that interval, in (0, 1].
    pub fraction: f64,
    /// Limit from before the knot.
    pub before: JointState,
    /// Limit from after the knot.
    pub after: JointState,
}

/// How the path is evaluated between and at samples.
#[derive(Debug, Clone, PartialEq)]
enum Model {
    Smooth(SmoothPath, Vec<KnotState>),
    /// The course method: q is linear in λ between samples, q′ the forward difference.
    Discrete,
}

/// q(λ), q′(λ), q″(λ) at the samples of a path, and at any λ in between.
///
/// Built by [`JointPath::smooth`] (analytic derivatives: q′ = J⁻¹x′, q″ = J⁻¹(x″ − J̇q′)) or
/// [`JointPath::discrete`] (the course method: forward differences of the sampled q).
#[derive(Debug, Clone, PartialEq)]
pub struct JointPath {
    arm: Arm3R,
    side: Side,
    branch: Branch,
    span: Span,
    model: Model,
    states: Vec<JointState>,
}

impl JointPath {
    /// Traces `curve` over `span` at `samples` uniform values of λ.
    ///
    /// # Errors
    /// [`KinematicsError::NeedsThreeLinks`]; geometry errors for the span or sample count;
    /// [`KinematicsError::UnreachablePath`] / [`KinematicsError::SingularPath`] naming the
    /// offending samples.
    pub fn smooth(
        arm: &PlanarArm,
        curve: SmoothPath,
        span: Span,
        samples: usize,
        side: Side,
        branch: Branch,
    ) -> Result<Self, KinematicsError> {
        let arm3 = Arm3R::try_from(arm)?;
        // Two passes: the arc-length inversion is a chain from sample to sample, the IK is not;
        // kept apart, the second pass runs at full throughput.
        let geometry = curve.sample_uniform(span, samples)?;
        let mut states: Vec<JointState> = Vec::with_capacity(samples);
        let mut faults = Faults::default();
        for (k, g) in geometry.iter().enumerate() {
            match smooth_state(&arm3, g, side, branch) {
                Ok(mut s) => {
                    if let Some(prev) = states.last() {
                        unwrap_after(&mut s.q, prev);
                    }
                    states.push(s);
                }
                Err(fault) => faults.add(k, g.lambda, fault),
            }
        }
        faults.into_result(&arm3)?;
        jumps_between_samples(&states)?;
        let span = Span::new(states[0].lambda, states[states.len() - 1].lambda)?;
        let knots = knot_states(&arm3, &curve, &states, side, branch)?;
        Ok(Self {
            arm: arm3,
            side,
            branch,
            span,
            model: Model::Smooth(curve, knots),
            states,
        })
    }

    /// Traces the polyline by the course method: one sample per segment start within `span`
    /// (all of them when `None`), q′ and q″ by forward differences (the last sample reusing the
    /// last difference), x′ = J q′.
    ///
    /// # Errors
    /// As [`Self::smooth`].
    pub fn discrete(
        arm: &PlanarArm,
        points: &PathPoints,
        span: Option<Span>,
        side: Side,
        branch: Branch,
    ) -> Result<Self, KinematicsError> {
        let arm3 = Arm3R::try_from(arm)?;
        let geometry = match span {
            Some(span) => discrete::course_samples_in(points, span)?,
            None => discrete::course_samples(points)?,
        };
        let mut frames: Vec<Frame3R> = Vec::with_capacity(geometry.len());
        let mut faults = Faults::default();
        for (k, g) in geometry.iter().enumerate() {
            match arm3.frame(g.point, g.normal(side), branch) {
                Ok(mut f) if f.sin_q2.abs() >= SINGULAR_SIN => {
                    if let Some(prev) = frames.last() {
                        for i in [0, 2] {
                            f.q[i] = unwrap_near(f.q[i], prev.q[i]);
                        }
                    }
                    frames.push(f);
                }
                Ok(f) => faults.add(k, g.lambda, Fault::Singular(f.wrist_radius)),
                Err(e) => faults.add(k, g.lambda, Fault::from_error(e)),
            }
        }
        faults.into_result(&arm3)?;
        let lambda: Vec<f64> = geometry.iter().map(|g| g.lambda).collect();
        let dq = forward_differences(&lambda, &frames.iter().map(|f| f.q).collect::<Vec<_>>());
        let d2q = forward_differences(&lambda, &dq);
        let states = geometry
            .iter()
            .zip(&frames)
            .enumerate()
            .map(|(k, (g, f))| JointState {
                lambda: g.lambda,
                q: f.q,
                dq: dq[k],
                d2q: d2q[k],
                task_rate: arm3.jacobian_times(f, dq[k]),
                point: g.point,
                normal: g.normal(side),
                wrist_radius: f.wrist_radius,
            })
            .collect();
        let span = Span::new(lambda[0], lambda[lambda.len() - 1])?;
        Ok(Self {
            arm: arm3,
            side,
            branch,
            span,
            model: Model::Discrete,
            states,
        })
    }

    /// The samples.
    pub fn states(&self) -> &[JointState] {
        &self.states
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.states.len()
    }

    /// Never true: a joint path has at least 2 samples.
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    /// The range of λ covered (first to last sample).
    pub fn span(&self) -> Span {
        self.span
    }

    /// Which representation produced it.
    pub fn representation(&self) -> Representation {
        match self.model {
            Model::Smooth(..) => Representation::Smooth,
            Model::Discrete => Representation::Discrete,
        }
    }

    /// Normal side of the tool.
    pub fn side(&self) -> Side {
        self.side
    }

    /// IK branch.
    pub fn branch(&self) -> Branch {
        self.branch
    }

    /// The arm.
    pub fn arm(&self) -> Arm3R {
        self.arm
    }

    /// The joint-space view at any λ in the span (see [`Self::state_in_interval`]).
    ///
    /// # Errors
    /// [`GeometryError::LambdaOutsidePath`] outside the span; reach/singularity errors where
    /// the curve leaves the arm's workspace between samples.
    pub fn state_at(&self, lambda: f64) -> Result<JointState, KinematicsError> {
        let slack = 1e-9 * self.span.end.abs().max(1.0);
        if !(lambda >= self.span.start - slack && lambda <= self.span.end + slack) {
            return Err(GeometryError::LambdaOutsidePath {
                lambda,
                length: self.span.end,
            }
            .into());
        }
        let k = self.interval_of(lambda);
        let (a, b) = (self.states[k].lambda, self.states[k + 1].lambda);
        self.state_in_interval(k, ((lambda - a) / (b - a)).clamp(0.0, 1.0))
    }

    /// The joint-space view at fraction `s` ∈ [0, 1] of interval k = [λ_k, λ_{k+1}]. For the
    /// smooth representation this is the exact IK of the curve (unwrapped next to sample k);
    /// for the discrete one q is linear over the interval and q′, q″ are the interval's
    /// forward differences, at both of its ends (so `s = 1` gives the left limit at λ_{k+1}).
    /// At a knot of the curve, q″ is the limit from the piece that follows it.
    ///
    /// # Errors
    /// [`KinematicsError::IntervalOutOfRange`] for `k ≥ N − 1` or `s` outside [0, 1];
    /// reach/singularity errors where the curve leaves the arm's workspace between samples.
    pub fn state_in_interval(&self, k: usize, s: f64) -> Result<JointState, KinematicsError> {
        self.state_in_interval_toward(k, s, s)
    }

    /// As [`Self::state_in_interval`], evaluated on the curve piece that holds fraction
    /// `toward` of the interval: at a knot, `toward < s` gives q″ from before the knot and
    /// `toward > s` from after it.
    ///
    /// # Errors
    /// As [`Self::state_in_interval`].
    pub fn state_in_interval_toward(
        &self,
        k: usize,
        s: f64,
        toward: f64,
    ) -> Result<JointState, KinematicsError> {
        let intervals = self.states.len() - 1;
        if k >= intervals || !(0.0..=1.0).contains(&s) {
            return Err(KinematicsError::IntervalOutOfRange {
                index: k,
                fraction: s,
                intervals,
            });
        }
        let (base, next) = (&self.states[k], &self.states[k + 1]);
        let h = next.lambda - base.lambda;
        let lambda = base.lambda + s * h;
        match &self.model {
            Model::Smooth(curve, _) => {
                if s == 0.0 && toward >= 0.0 {
                    return Ok(*base);
                }
                let g = curve.eval_toward(lambda, base.lambda + toward * h)?;
                let mut st = smooth_state(&self.arm, &g, self.side, self.branch)
                    .map_err(|fault| Faults::single(k, lambda, fault).error(&self.arm))?;
                unwrap_after(&mut st.q, base);
                Ok(st)
            }
            Model::Discrete => {
                let d = lambda - base.lambda;
                let mix = |a: Vec2, b: Vec2| [a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])];
                Ok(JointState {
                    lambda,
                    q: [0, 1, 2].map(|i| base.q[i] + d * base.dq[i]),
                    point: mix(base.point, next.point),
                    ..*base
                })
            }
        }
    }

    /// The curve's knots inside interval k (λ_k < λ ≤ λ_{k+1}), with the joint state on both
    /// sides: there q″ jumps and q′ has a kink. Empty for the discrete representation (and for
    /// an interval index out of range).
    pub fn knots_in(&self, k: usize) -> &[KnotState] {
        let Model::Smooth(_, knots) = &self.model else {
            return &[];
        };
        let from = knots.partition_point(|kn| kn.interval < k);
        let to = knots.partition_point(|kn| kn.interval <= k);
        &knots[from..to]
    }

    /// The curve of the smooth representation (`None` for the discrete one).
    pub fn curve(&self) -> Option<&SmoothPath> {
        match &self.model {
            Model::Smooth(curve, _) => Some(curve),
            Model::Discrete => None,
        }
    }

    /// Every curve knot inside the span, in order of λ (none for the discrete representation).
    pub fn knots(&self) -> &[KnotState] {
        match &self.model {
            Model::Smooth(_, knots) => knots,
            Model::Discrete => &[],
        }
    }

    /// Number of curve knots inside the span (0 for the discrete representation).
    pub fn knots_in_count(&self) -> usize {
        match &self.model {
            Model::Smooth(_, knots) => knots.len(),
            Model::Discrete => 0,
        }
    }

    /// Index k of the interval [λ_k, λ_{k+1}] holding `lambda` (the last interval for the end).
    pub fn interval_of(&self, lambda: f64) -> usize {
        let n = self.states.len();
        (self.states.partition_point(|s| s.lambda <= lambda).max(1) - 1).min(n - 2)
    }
}

/// Both-sided joint states at the knots strictly inside the sampled span.
fn knot_states(
    arm: &Arm3R,
    curve: &SmoothPath,
    states: &[JointState],
    side: Side,
    branch: Branch,
) -> Result<Vec<KnotState>, KinematicsError> {
    let arc = curve.knot_lambdas();
    let (first, last) = (states[0].lambda, states[states.len() - 1].lambda);
    let eps = 1e-12 * last.abs().max(1.0);
    let mut out = Vec::new();
    for j in 1..arc.len() - 1 {
        let lambda = arc[j];
        if lambda <= first + eps || lambda >= last - eps {
            continue;
        }
        let k =
            (states.partition_point(|s| s.lambda < lambda - eps).max(1) - 1).min(states.len() - 2);
        let at = |toward: f64| -> Result<JointState, KinematicsError> {
            let g = curve.eval_toward(lambda, toward)?;
            let mut st = smooth_state(arm, &g, side, branch)
                .map_err(|fault| Faults::single(k, lambda, fault).error(arm))?;
            unwrap_after(&mut st.q, &states[k]);
            Ok(st)
        };
        let (base, next) = (states[k].lambda, states[k + 1].lambda);
        out.push(KnotState {
            interval: k,
            fraction: ((lambda - base) / (next - base)).clamp(0.0, 1.0),
            before: at(0.5 * (arc[j - 1] + lambda))?,
            after: at(0.5 * (lambda + arc[j + 1]))?,
        });
    }
    Ok(out)
}

/// Joint state of a smooth-path sample: q′ = J⁻¹x′ and q″ = J⁻¹(x″ − J̇q′) in closed form.
#[inline]
fn smooth_state(
    arm: &Arm3R,
    g: &PathSample,
    side: Side,
    branch: Branch,
) -> Result<JointState, Fault> {
    let normal = g.normal(side);
    let f = arm
        .frame(g.point, normal, branch)
        .map_err(Fault::from_error)?;
    let kappa = g.curvature;
    let x1 = [g.tangent[0], g.tangent[1], kappa];
    let dq = arm
        .solve_jacobian(&f, x1)
        .ok_or(Fault::Singular(f.wrist_radius))?;
    let l = arm.links();
    let rates = [dq[0], dq[0] + dq[1], kappa];
    // x″ = (κ n_L, κ′) with n_L = (−t_y, t_x); subtract J̇q′ = −Σ l_k φ′_k² e_k.
    let mut x2 = [-kappa * g.tangent[1], kappa * g.tangent[0], g.dcurvature];
    for k in 0..3 {
        x2[0] += l[k] * rates[k] * rates[k] * f.links[k][0];
        x2[1] += l[k] * rates[k] * rates[k] * f.links[k][1];
    }
    let d2q = arm
        .solve_jacobian(&f, x2)
        .ok_or(Fault::Singular(f.wrist_radius))?;
    Ok(JointState {
        lambda: g.lambda,
        q: f.q,
        dq,
        d2q,
        task_rate: x1,
        point: g.point,
        normal,
        wrist_radius: f.wrist_radius,
    })
}

#[inline]
fn unwrap_after(q: &mut [f64; 3], prev: &JointState) {
    for i in [0, 2] {
        q[i] = unwrap_near(q[i], prev.q[i]);
    }
}

fn forward_differences(lambda: &[f64], values: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let n = values.len();
    (0..n)
        .map(|k| {
            let j = k.min(n - 2);
            let h = lambda[j + 1] - lambda[j];
            [0, 1, 2].map(|i| (values[j + 1][i] - values[j][i]) / h)
        })
        .collect()
}

/// Why one sample failed.
#[derive(Debug, Clone, Copy)]
enum Fault {
    OutOfReach(f64),
    Singular(f64),
}

impl Fault {
    fn from_error(e: KinematicsError) -> Self {
        match e {
            KinematicsError::OutOfReach { wrist_radius, .. } => Fault::OutOfReach(wrist_radius),
            _ => Fault::OutOfReach(f64::NAN),
        }
    }
}

/// Failed samples, gathered so the error names all of them at once.
#[derive(Default)]
struct Faults {
    reach: Vec<(usize, f64, f64)>,
    singular: Vec<(usize, f64, f64)>,
}

impl Faults {
    fn add(&mut self, k: usize, lambda: f64, fault: Fault) {
        match fault {
            Fault::OutOfReach(r) => self.reach.push((k, lambda, r)),
            Fault::Singular(r) => self.singular.push((k, lambda, r)),
        }
    }

    fn single(k: usize, lambda: f64, fault: Fault) -> Self {
        let mut faults = Self::default();
        faults.add(k, lambda, fault);
        faults
    }

    fn into_result(self, arm: &Arm3R) -> Result<(), KinematicsError> {
        match self.reach.is_empty() && self.singular.is_empty() {
            true => Ok(()),
            false => Err(self.error(arm)),
        }
    }

    /// The error for the gathered faults (reach first); call only when there are some.
    fn error(self, arm: &Arm3R) -> KinematicsError {
        let [l1, l2, _] = arm.links();
        let (min_reach, max_reach) = ((l1 - l2).abs(), l1 + l2);
        if let (Some(first), Some(last)) = (self.reach.first(), self.reach.last()) {
            let outside = |r: f64| (r - max_reach).max(min_reach - r);
            let worst = self.reach.iter().map(|s| s.2).fold(f64::NAN, |a, r| {
                if a.is_nan() || outside(r) > outside(a) {
                    r
                } else {
                    a
                }
            });
            return KinematicsError::UnreachablePath {
                first_index: first.0,
                last_index: last.0,
                count: self.reach.len(),
                lambda_start: first.1,
                lambda_end: last.1,
                worst_wrist_radius: worst,
                min_reach,
                max_reach,
            };
        }
        let first = self
            .singular
            .first()
            .copied()
            .unwrap_or((0, f64::NAN, f64::NAN));
        let last = self.singular.last().copied().unwrap_or(first);
        {
            KinematicsError::SingularPath {
                first_index: first.0,
                last_index: last.0,
                count: self.singular.len(),
                lambda_start: first.1,
                lambda_end: last.1,
                worst_wrist_radius: first.2,
            }
        }
    }
}
