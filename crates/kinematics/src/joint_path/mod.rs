//! The joint path q(λ) of an arm whose tool follows a path, held normal to it, with q′ and q″:
//! in closed form for 3 links, along the minimum-norm flow for more ([`redundant`]).

mod closed_form;
mod faults;
mod limits;
mod redundant;

use crate::analytic::{Arm3R, Branch, Frame3R, SINGULAR_SIN};
use crate::angle::unwrap_near;
use crate::arm::PlanarArm;
use crate::error::KinematicsError;
use crate::joints::Joints;
use faults::{jumps, singular_between, Fault, Faults};
use pacer_geometry::{
    discrete, GeometryError, PathPoints, PathSample, Representation, Side, SmoothPath, Span, Vec2,
};

/// The joint-space view of the path at one λ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointState {
    /// Arc length, metres.
    pub lambda: f64,
    /// Joint angles (unwrapped along the path).
    pub q: Joints,
    /// q′ = dq/dλ, rad/m.
    pub dq: Joints,
    /// q″ = d²q/dλ², rad/m².
    pub d2q: Joints,
    /// Task rate x′ = dx/dλ = (t_x, t_y, θ′) that `dq` realises (J q′ = x′).
    pub task_rate: [f64; 3],
    /// Tool tip target on the path.
    pub point: Vec2,
    /// Tool direction (the chosen normal).
    pub normal: Vec2,
    /// Distance of the wrist (the joint of the last link) from the base.
    pub wrist_radius: f64,
}

/// A knot of the smooth curve inside the span, where q″ jumps: the joint state from both sides.
///
/// For a redundant arm the knots also hold the points where the minimum-norm flow turns sharply
/// (where the error control of its integration had to shrink the steps well below their
/// largest size): there `before` and `after` are the same state, and the knot is a cut at
/// which the rows of a profile problem see the turn.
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

/// How q is found from the tool pose.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Ik {
    /// The 3R closed form on one branch.
    ClosedForm(Arm3R),
    /// More than 3 links: the minimum-norm flow from a first configuration.
    Redundant,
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
/// Built by [`JointPath::smooth`] (analytic derivatives: q′ = J⁻¹x′, q″ = J⁻¹(x″ − J̇q′), or
/// for a redundant arm those of the minimum-norm flow q′ = J⁺x′) or [`JointPath::discrete`]
/// (the course method: forward differences of the sampled q).
#[derive(Debug, Clone, PartialEq)]
pub struct JointPath {
    arm: PlanarArm,
    ik: Ik,
    side: Side,
    branch: Branch,
    span: Span,
    model: Model,
    states: Vec<JointState>,
    /// Intervals over which q moves more than the samples' rates show, followed at exact
    /// states between them (see [`Self::fast_intervals`]).
    fast: Vec<usize>,
    /// Intervals over which some joint moves by more than [`SETTLED_STEP`], whose states are
    /// unwrapped along the curve ([`unwrap_along`]), in order.
    followed: Vec<usize>,
}

/// x″ = d²x/dλ² of the task: (κ n_L, κ′) with n_L = (−t_y, t_x).
#[inline]
fn second_task_derivative(g: &PathSample) -> [f64; 3] {
    let kappa = g.curvature;
    [-kappa * g.tangent[1], kappa * g.tangent[0], g.dcurvature]
}

/// The IK of an arm that holds a tool along a path.
fn ik_of(arm: &PlanarArm) -> Result<Ik, KinematicsError> {
    match arm.joints() {
        3 => Ok(Ik::ClosedForm(Arm3R::try_from(arm)?)),
        n if n > 3 => Ok(Ik::Redundant),
        n => Err(KinematicsError::PathNeedsThreeLinks { got: n }),
    }
}

impl JointPath {
    /// Traces `curve` over `span` at `samples` values of λ: uniform, except that the sample
    /// nearest each of the curve's knots is moved onto it, so that the profile's λ̈ may change
    /// where q″ jumps ([`SmoothPath::sample_grid`]). A redundant arm starts from its default
    /// seed on `branch` (see [`Self::smooth_seeded`]).
    ///
    /// # Errors
    /// [`KinematicsError::PathNeedsThreeLinks`]; geometry errors for the span or sample count;
    /// [`KinematicsError::UnreachablePath`] / [`KinematicsError::SingularPath`] naming the
    /// offending samples; [`KinematicsError::JointLimit`] where the path leaves a joint range.
    pub fn smooth(
        arm: &PlanarArm,
        curve: SmoothPath,
        span: Span,
        samples: usize,
        side: Side,
        branch: Branch,
    ) -> Result<Self, KinematicsError> {
        Self::smooth_seeded(arm, curve, span, samples, side, branch, None)
    }

    /// As [`Self::smooth`]; for an arm of more than 3 links the first configuration is
    /// Levenberg–Marquardt's from `seed` (one angle per joint), or, when `None`, from a default
    /// seed that points the first link at the path and bends the others with the sign of
    /// `branch`. A 3-link arm takes `branch` and no seed.
    ///
    /// # Errors
    /// As [`Self::smooth`]; [`KinematicsError::SeedNotUsed`] for a seed given to a 3-link arm;
    /// [`KinematicsError::NotConverged`] when no first configuration is found.
    pub fn smooth_seeded(
        arm: &PlanarArm,
        curve: SmoothPath,
        span: Span,
        samples: usize,
        side: Side,
        branch: Branch,
        seed: Option<&[f64]>,
    ) -> Result<Self, KinematicsError> {
        // Two passes: the arc-length inversion is a chain from sample to sample, the IK is not;
        // kept apart, the second pass runs at full throughput.
        let geometry = curve.sample_grid(span, samples)?;
        Self::trace_smooth(arm, curve, &geometry, side, branch, seed)
    }

    /// As [`Self::smooth_seeded`], on the grid given by its values of λ (strictly increasing,
    /// at least two, on the curve), as a trajectory file records them: the path its samples
    /// were traced on, whatever grid the writer chose.
    ///
    /// # Errors
    /// As [`Self::smooth_seeded`]; [`pacer_geometry::GeometryError::SamplesNotIncreasing`]
    /// and [`pacer_geometry::GeometryError::LambdaOutsidePath`] for unusable values.
    pub fn smooth_at(
        arm: &PlanarArm,
        curve: SmoothPath,
        lambdas: &[f64],
        side: Side,
        branch: Branch,
        seed: Option<&[f64]>,
    ) -> Result<Self, KinematicsError> {
        let geometry = curve.sample_at_lambdas(lambdas)?;
        Self::trace_smooth(arm, curve, &geometry, side, branch, seed)
    }

    /// Traces `curve` at the samples `geometry` (the IK, the joint derivatives, the knots).
    fn trace_smooth(
        arm: &PlanarArm,
        curve: SmoothPath,
        geometry: &[PathSample],
        side: Side,
        branch: Branch,
        seed: Option<&[f64]>,
    ) -> Result<Self, KinematicsError> {
        let ik = ik_of(arm)?;
        // A redundant arm's flow: where it turns faster than the samples resolve (interval,
        // λ, q), found by the integration's error control.
        let mut turns: Vec<(usize, f64, Joints)> = Vec::new();
        let mut states: Vec<JointState> = Vec::with_capacity(geometry.len());
        let (mut fast, mut followed) = (Vec::new(), Vec::new());
        match ik {
            Ik::ClosedForm(arm3) => {
                if seed.is_some() {
                    return Err(KinematicsError::SeedNotUsed { links: 3 });
                }
                let mut faults = Faults::default();
                for (k, g) in geometry.iter().enumerate() {
                    match closed_form::state(&arm3, g, side, branch) {
                        Ok(mut s) => {
                            if let Some(prev) = states.last() {
                                unwrap_after(&mut s, prev);
                                // Large steps are followed once the samples are known to be
                                // in reach (reach errors come first).
                                if jumps(prev, &s) {
                                    fast.push(k - 1);
                                }
                                if !settled(prev, &s) {
                                    followed.push(k - 1);
                                }
                            }
                            states.push(s);
                        }
                        Err(fault) => faults.add(k, g.lambda, fault),
                    }
                }
                faults.into_result(arm)?;
                for &k in &followed {
                    follow_interval(&arm3, arm, &curve, (side, branch), k, &mut states)?;
                }
            }
            Ik::Redundant => {
                let mut q = redundant_start(arm, geometry, side, branch, seed)?;
                for (k, g) in geometry.iter().enumerate() {
                    if k > 0 {
                        let from = geometry[k - 1].lambda;
                        let mut found = Vec::new();
                        q = redundant::advance(
                            arm,
                            &curve,
                            q,
                            (from, g.lambda),
                            k,
                            Some(&mut found),
                        )?;
                        turns.extend(found.into_iter().map(|(l, q)| (k - 1, l, q)));
                    }
                    // (The first configuration is on its pose already: projecting it is a
                    // no-op.)
                    let s = redundant::state_on_pose(arm, q, g, side)
                        .map_err(|f| Faults::single(k, g.lambda, f).error(arm))?;
                    q = s.q;
                    states.push(s);
                }
            }
        }
        let mut path = Self::assemble(arm, ik, side, branch, states)?;
        (path.fast, path.followed) = (fast, followed);
        let mut knots = path.knot_states(&curve)?;
        path.add_turns(&curve, &turns, &mut knots)?;
        path.model = Model::Smooth(curve, knots);
        Ok(path)
    }

    /// Traces the polyline by the course method: one sample per segment start within `span`
    /// (all of them when `None`), q′ and q″ by forward differences (the last sample reusing the
    /// last difference), x′ = J q′. A redundant arm starts from its default seed on `branch`.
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
        Self::discrete_seeded(arm, points, span, side, branch, None)
    }

    /// As [`Self::discrete`], with the seed of [`Self::smooth_seeded`]. For a redundant arm each
    /// sample's q is Levenberg–Marquardt's from the previous sample's.
    ///
    /// # Errors
    /// As [`Self::smooth_seeded`].
    pub fn discrete_seeded(
        arm: &PlanarArm,
        points: &PathPoints,
        span: Option<Span>,
        side: Side,
        branch: Branch,
        seed: Option<&[f64]>,
    ) -> Result<Self, KinematicsError> {
        let ik = ik_of(arm)?;
        let geometry = match span {
            Some(span) => discrete::course_samples_in(points, span)?,
            None => discrete::course_samples(points)?,
        };
        let mut qs: Vec<Joints> = Vec::with_capacity(geometry.len());
        let mut radii: Vec<f64> = Vec::with_capacity(geometry.len());
        match ik {
            Ik::ClosedForm(arm3) => {
                if seed.is_some() {
                    return Err(KinematicsError::SeedNotUsed { links: 3 });
                }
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
                faults.into_result(arm)?;
                qs.extend(frames.iter().map(|f| Joints::from(f.q)));
                radii.extend(frames.iter().map(|f| f.wrist_radius));
            }
            Ik::Redundant => {
                let mut q = redundant_start(arm, &geometry, side, branch, seed)?;
                for (k, g) in geometry.iter().enumerate() {
                    if k > 0 {
                        q = redundant::first_configuration(arm, g, side, branch, Some(&q))?;
                    }
                    qs.push(q);
                    radii.push(wrist_radius(arm, g, side));
                }
            }
        }
        let lambda: Vec<f64> = geometry.iter().map(|g| g.lambda).collect();
        let dq = forward_differences(&lambda, &qs);
        let d2q = forward_differences(&lambda, &dq);
        let states: Vec<JointState> = (0..geometry.len())
            .map(|k| {
                let g = &geometry[k];
                JointState {
                    lambda: g.lambda,
                    q: qs[k],
                    dq: dq[k],
                    d2q: d2q[k],
                    task_rate: task_rate(arm, &qs[k], &dq[k]),
                    point: g.point,
                    normal: g.normal(side),
                    wrist_radius: radii[k],
                }
            })
            .collect();
        Self::assemble(arm, ik, side, branch, states)
    }

    /// The path of the traced `states` (as the discrete model until a curve is attached), with
    /// the arm's joint limits applied.
    fn assemble(
        arm: &PlanarArm,
        ik: Ik,
        side: Side,
        branch: Branch,
        mut states: Vec<JointState>,
    ) -> Result<Self, KinematicsError> {
        limits::apply(arm, &mut states)?;
        let span = Span::new(states[0].lambda, states[states.len() - 1].lambda)?;
        Ok(Self {
            arm: arm.clone(),
            ik,
            side,
            branch,
            span,
            model: Model::Discrete,
            states,
            fast: Vec::new(),
            followed: Vec::new(),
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

    /// Number of joints.
    pub fn joints(&self) -> usize {
        self.arm.joints()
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

    /// IK branch (for a redundant arm: the one its default seed bends toward).
    pub fn branch(&self) -> Branch {
        self.branch
    }

    /// Whether the arm is redundant (more than 3 links), its q found along the minimum-norm
    /// flow rather than in closed form.
    pub fn is_redundant(&self) -> bool {
        self.ik == Ik::Redundant
    }

    /// The arm.
    pub fn arm(&self) -> &PlanarArm {
        &self.arm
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
    /// smooth representation this is the exact IK of the curve (unwrapped next to sample k;
    /// for a redundant arm, the flow integrated from sample k); for the discrete one q is
    /// linear over the interval and q′, q″ are the interval's forward differences, at both of
    /// its ends (so `s = 1` gives the left limit at λ_{k+1}). At a knot of the curve, q″ is the
    /// limit from the piece that follows it.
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
        // λ_k + 1·Δλ may round an ulp past λ_{k+1}, and so past a knot there.
        let lambda = if s == 1.0 {
            next.lambda
        } else {
            base.lambda + s * h
        };
        match &self.model {
            Model::Smooth(curve, _) => {
                if s == 0.0 && toward >= 0.0 {
                    return Ok(*base);
                }
                let g = curve.eval_toward(lambda, base.lambda + toward * h)?;
                self.smooth_state_near(curve, &g, k, base)
            }
            Model::Discrete => {
                let d = lambda - base.lambda;
                let mix = |a: Vec2, b: Vec2| [a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])];
                Ok(JointState {
                    lambda,
                    q: Joints::from_fn(base.q.len(), |i| base.q[i] + d * base.dq[i]),
                    point: mix(base.point, next.point),
                    ..*base
                })
            }
        }
    }

    /// The state on the curve sample `g` of interval k, continued from the sample `base`.
    fn smooth_state_near(
        &self,
        curve: &SmoothPath,
        g: &PathSample,
        k: usize,
        base: &JointState,
    ) -> Result<JointState, KinematicsError> {
        let fail = |fault| Faults::single(k, g.lambda, fault).error(&self.arm);
        match self.ik {
            Ik::ClosedForm(arm3) => {
                let mut st = closed_form::state(&arm3, g, self.side, self.branch).map_err(fail)?;
                if self.followed.binary_search(&k).is_err() {
                    unwrap_after(&mut st, base);
                } else {
                    // A joint may turn by more than π inside this interval: follow it there.
                    let state = |lambda: f64| -> Result<JointState, KinematicsError> {
                        let g = curve.eval(lambda)?;
                        closed_form::state(&arm3, &g, self.side, self.branch)
                            .map_err(|fault| Faults::single(k, lambda, fault).error(&self.arm))
                    };
                    if !unwrap_along(base, &mut st, state)? {
                        return Err(singular_between(k + 1, base, &st));
                    }
                }
                Ok(st)
            }
            Ik::Redundant => {
                let q =
                    redundant::advance(&self.arm, curve, base.q, (base.lambda, g.lambda), k, None)?;
                redundant::state_on_pose(&self.arm, q, g, self.side).map_err(fail)
            }
        }
    }

    /// The curve's knots inside interval k (λ_k < λ ≤ λ_{k+1}), with the joint state on both
    /// sides: there q″ jumps and q′ has a kink (and, for a redundant arm, the points where the
    /// flow turns sharply, with the same state on both sides; see [`KnotState`]). Empty for the
    /// discrete representation (and for an interval index out of range).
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

    /// Every knot inside the span (curve knots and, for a redundant arm, the flow's sharp
    /// turns; see [`KnotState`]), in order of λ (none for the discrete representation).
    pub fn knots(&self) -> &[KnotState] {
        match &self.model {
            Model::Smooth(_, knots) => knots,
            Model::Discrete => &[],
        }
    }

    /// The intervals k (between samples k and k + 1) over which a joint of the 3R closed form
    /// moves far more than its rates at the samples show (half a radian, and four times what
    /// they explain): motion the grid does not resolve, such as a tool that turns faster than
    /// the samples follow on a coarse grid, or a near pass by a singularity. Each was traced
    /// through at exact states between its samples (a real singularity is an error), but the
    /// limits' rows there come from a model of q′ that the samples fit poorly: conservative,
    /// and slow. A finer grid resolves them. Empty when the grid resolves the path.
    pub fn fast_intervals(&self) -> &[usize] {
        &self.fast
    }

    /// Number of knots inside the span, as [`Self::knots`] (0 for the discrete representation).
    pub fn knots_in_count(&self) -> usize {
        self.knots().len()
    }

    /// Index k of the interval [λ_k, λ_{k+1}] holding `lambda` (the last interval for the end).
    pub fn interval_of(&self, lambda: f64) -> usize {
        let n = self.states.len();
        (self.states.partition_point(|s| s.lambda <= lambda).max(1) - 1).min(n - 2)
    }

    /// Both-sided joint states at the knots strictly inside the sampled span.
    fn knot_states(&self, curve: &SmoothPath) -> Result<Vec<KnotState>, KinematicsError> {
        let states = &self.states;
        let arc = curve.knot_lambdas();
        let (first, last) = (states[0].lambda, states[states.len() - 1].lambda);
        let eps = 1e-12 * last.abs().max(1.0);
        let mut out = Vec::new();
        for j in 1..arc.len() - 1 {
            let lambda = arc[j];
            if lambda <= first + eps || lambda >= last - eps {
                continue;
            }
            let k = (states.partition_point(|s| s.lambda < lambda - eps).max(1) - 1)
                .min(states.len() - 2);
            let at = |toward: f64| -> Result<JointState, KinematicsError> {
                let g = curve.eval_toward(lambda, toward)?;
                self.smooth_state_near(curve, &g, k, &states[k])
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

    /// Adds the redundant flow's `turns` (interval, λ, q) to `knots` as knots whose two sides
    /// are the same state: cuts at which the rows see the flow's sharp turns between samples.
    /// Turns within 1e-9 of an interval's length from a sample or a curve knot are left out.
    fn add_turns(
        &self,
        curve: &SmoothPath,
        turns: &[(usize, f64, Joints)],
        knots: &mut Vec<KnotState>,
    ) -> Result<(), KinematicsError> {
        if turns.is_empty() {
            return Ok(());
        }
        let curve_knots = knots.len();
        for &(k, lambda, q) in turns {
            let (base, next) = (self.states[k].lambda, self.states[k + 1].lambda);
            let fraction = (lambda - base) / (next - base);
            let near = |f: f64| (f - fraction).abs() <= 1e-9;
            let at_knot = knots[..curve_knots]
                .iter()
                .any(|kn| kn.interval == k && near(kn.fraction));
            if near(0.0) || near(1.0) || at_knot {
                continue;
            }
            let g = curve.eval(lambda)?;
            let fail = |fault| Faults::single(k, lambda, fault).error(&self.arm);
            let state = redundant::state_on_pose(&self.arm, q, &g, self.side).map_err(fail)?;
            knots.push(KnotState {
                interval: k,
                fraction,
                before: state,
                after: state,
            });
        }
        knots.sort_by(|a, b| {
            a.interval
                .cmp(&b.interval)
                .then(a.fraction.total_cmp(&b.fraction))
        });
        Ok(())
    }
}

/// A redundant arm's first configuration, once every sample's wrist is known to be within the
/// reach of the first n − 1 links (or an error naming those that are not).
fn redundant_start(
    arm: &PlanarArm,
    geometry: &[PathSample],
    side: Side,
    branch: Branch,
    seed: Option<&[f64]>,
) -> Result<Joints, KinematicsError> {
    let (min_reach, max_reach) = arm.wrist_reach();
    let mut faults = Faults::default();
    for (k, g) in geometry.iter().enumerate() {
        let r = wrist_radius(arm, g, side);
        if !(min_reach..=max_reach).contains(&r) {
            faults.add(k, g.lambda, Fault::OutOfReach(r));
        }
    }
    faults.into_result(arm)?;
    redundant::first_configuration(arm, &geometry[0], side, branch, seed)
}

/// |w| of the wrist w = p − l_n n that holds the tool at sample `g` along the normal on `side`.
fn wrist_radius(arm: &PlanarArm, g: &PathSample, side: Side) -> f64 {
    let (last, n) = (arm.links()[arm.joints() - 1], g.normal(side));
    (g.point[0] - last * n[0]).hypot(g.point[1] - last * n[1])
}

/// J q′ at q: the task rate a joint rate realises.
fn task_rate(arm: &PlanarArm, q: &Joints, dq: &Joints) -> [f64; 3] {
    match arm.jacobian(q) {
        Ok(j) => {
            let v = j * nalgebra::DVector::from_column_slice(dq);
            [v[0], v[1], v[2]]
        }
        Err(_) => [f64::NAN; 3],
    }
}

/// Most halvings of an interval in [`unwrap_along`]: pieces down to 2⁻²⁰ of it.
const MAX_JUMP_HALVINGS: u32 = 20;

/// Interval k of a closed-form trace over which some joint moves by more than
/// [`SETTLED_STEP`]: by a large but smooth motion, by motion the samples do not resolve (a tool
/// that turns by more than they show on a coarse grid), or past a singularity (the wrist
/// through the base, for one). Sample k + 1 is unwrapped along the curve from sample k
/// ([`unwrap_along`]), and every later sample is shifted by the same whole turns, since a joint
/// may have turned by more than π between them.
///
/// # Errors
/// [`KinematicsError::SingularPath`] at samples k and k + 1 for a singularity, and the reach
/// or singularity error at them of a state between them that the IK cannot find.
fn follow_interval(
    arm3: &Arm3R,
    arm: &PlanarArm,
    curve: &SmoothPath,
    (side, branch): (Side, Branch),
    k: usize,
    states: &mut [JointState],
) -> Result<(), KinematicsError> {
    // A state between the samples that the IK cannot find is reported at both of them.
    let (before, after) = (states[k].lambda, states[k + 1].lambda);
    let state = |lambda: f64| -> Result<JointState, KinematicsError> {
        let g = curve.eval(lambda)?;
        closed_form::state(arm3, &g, side, branch).map_err(|fault| {
            let mut faults = Faults::single(k, before, fault);
            faults.add(k + 1, after, fault);
            faults.error(arm)
        })
    };
    let mut end = states[k + 1];
    if !unwrap_along(&states[k], &mut end, state)? {
        return Err(singular_between(k + 1, &states[k], &states[k + 1]));
    }
    // Sample k + 1 unwrapped along the pieces: shift it and the later samples by the turns
    // that adds.
    let turns: Vec<f64> = end
        .q
        .iter()
        .zip(states[k + 1].q.iter())
        .map(|(a, b)| a - b)
        .collect();
    for st in &mut states[k + 1..] {
        for (v, t) in st.q.iter_mut().zip(&turns) {
            *v += t;
        }
    }
    Ok(())
}

/// `to`, a closed-form state further along the curve than `from`, unwrapped along the curve
/// from it: the stretch is halved at exact states (`state` at a λ) until every piece is
/// [`settled`], and each piece's end is unwrapped next to its start. `false` when a piece 2⁻²⁰
/// of the stretch long is still not settled (a singularity, where a joint flips).
///
/// # Errors
/// The error of `state` at a λ where the IK fails.
fn unwrap_along(
    from: &JointState,
    to: &mut JointState,
    state: impl Fn(f64) -> Result<JointState, KinematicsError>,
) -> Result<bool, KinematicsError> {
    // Pieces still to follow, as their end states; each starts where the last one ended.
    let mut reached = *from;
    let mut pending = vec![(*to, 0)];
    while let Some((mut end, depth)) = pending.pop() {
        unwrap_after(&mut end, &reached);
        if settled(&reached, &end) {
            reached = end;
            continue;
        }
        if depth == MAX_JUMP_HALVINGS {
            return Ok(false);
        }
        let mid = state(0.5 * (reached.lambda + end.lambda))?;
        pending.push((end, depth + 1));
        pending.push((mid, depth + 1));
    }
    to.q = reached.q;
    Ok(true)
}

/// Every joint of `st` moved by whole turns to within π of its value at `prev`.
#[inline]
fn unwrap_after(st: &mut JointState, prev: &JointState) {
    for (v, p) in st.q.iter_mut().zip(prev.q.iter()) {
        *v = unwrap_near(*v, *p);
    }
}

/// Most a joint may move between two states, rad, for the nearest turn to be taken as its
/// own without following the curve between them (by the values, and by the rates at both).
const SETTLED_STEP: f64 = 0.5;

/// Whether `next` (unwrapped next to `prev`) is certainly on the turn of `prev`: no joint
/// moves by more than [`SETTLED_STEP`] between them, by their values or by the mean of their
/// rates over the stretch.
#[inline]
fn settled(prev: &JointState, next: &JointState) -> bool {
    let h = next.lambda - prev.lambda;
    (0..prev.q.len()).all(|i| {
        (next.q[i] - prev.q[i]).abs() <= SETTLED_STEP
            && (0.5 * (prev.dq[i] + next.dq[i]) * h).abs() <= SETTLED_STEP
    })
}

fn forward_differences(lambda: &[f64], values: &[Joints]) -> Vec<Joints> {
    let n = values.len();
    (0..n)
        .map(|k| {
            let j = k.min(n - 2);
            let h = lambda[j + 1] - lambda[j];
            Joints::from_fn(values[j].len(), |i| (values[j + 1][i] - values[j][i]) / h)
        })
        .collect()
}
