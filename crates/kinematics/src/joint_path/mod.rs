//! The joint path q(λ) of an arm whose tool follows a path, held normal to it, with q′ and q″:
//! in closed form for 3 links, along the minimum-norm flow for more ([`redundant`]).

mod between;
mod closed_form;
mod faults;
mod limits;
mod redundant;
mod unwrap;

use crate::analytic::{Arm3R, Branch, Frame3R, SINGULAR_SIN};
use crate::angle::unwrap_near;
use crate::arm::PlanarArm;
use crate::error::KinematicsError;
use crate::joints::Joints;
use faults::{jumps, Fault, Faults};
use pacer_geometry::{
    discrete, Grid, PathPoints, PathSample, Representation, Sampling, Side, SmoothPath, Span, Vec2,
};
use unwrap::{follow_interval, settled, unwrap_after};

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
    /// Intervals over which some joint moves by more than
    /// [`SETTLED_STEP`](unwrap::SETTLED_STEP), whose states are unwrapped along the curve
    /// ([`unwrap_along`](unwrap::unwrap_along)), in order.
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
    /// Traces `curve` over `span` at `samples` values of λ on the grid of acceleration limits
    /// ([`Grid::Knots`]): uniform, except that the sample nearest each of the curve's knots is
    /// moved onto it, so that the profile's λ̈ may change where q″ jumps
    /// ([`SmoothPath::sample_grid`]). A redundant arm starts from its default seed on `branch`.
    /// [`Self::smooth_on`] takes the grid (velocity limits alone are posed on
    /// [`Grid::Uniform`]) and a seed.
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
        let sampling = Sampling {
            span,
            samples,
            grid: Grid::Knots,
        };
        Self::smooth_on(arm, curve, sampling, side, branch, None)
    }

    /// As [`Self::smooth`], on the grid of `sampling` ([`SmoothPath::sample_on`]); for an arm
    /// of more than 3 links the first configuration is Levenberg–Marquardt's from `seed` (one
    /// angle per joint), or, when `None`, from a default seed that points the first link at
    /// the path and bends the others with the sign of `branch`. A 3-link arm takes `branch`
    /// and no seed.
    ///
    /// # Errors
    /// As [`Self::smooth`]; [`KinematicsError::SeedNotUsed`] for a seed given to a 3-link arm;
    /// [`KinematicsError::NotConverged`] when no first configuration is found.
    pub fn smooth_on(
        arm: &PlanarArm,
        curve: SmoothPath,
        sampling: Sampling,
        side: Side,
        branch: Branch,
        seed: Option<&[f64]>,
    ) -> Result<Self, KinematicsError> {
        // Two passes: the arc-length inversion is a chain from sample to sample, the IK is not;
        // kept apart, the second pass runs at full throughput.
        let geometry = curve.sample_on(sampling)?;
        Self::trace_smooth(arm, curve, &geometry, side, branch, seed)
    }

    /// As [`Self::smooth_on`], on the grid given by its values of λ (strictly increasing,
    /// at least two, on the curve), as a trajectory file records them: the path its samples
    /// were traced on, whatever grid the writer chose.
    ///
    /// # Errors
    /// As [`Self::smooth_on`]; [`pacer_geometry::GeometryError::SamplesNotIncreasing`]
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

    /// As [`Self::discrete`], with the seed of [`Self::smooth_on`]. For a redundant arm each
    /// sample's q is Levenberg–Marquardt's from the previous sample's.
    ///
    /// # Errors
    /// As [`Self::smooth_on`].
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

    /// The curve of the smooth representation (`None` for the discrete one).
    pub fn curve(&self) -> Option<&SmoothPath> {
        match &self.model {
            Model::Smooth(curve, _) => Some(curve),
            Model::Discrete => None,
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
