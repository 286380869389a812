//! The study's figures, as SVG: the arm, the path, the speed profiles, joint trajectories in
//! time, and the sweeps. Each figure is built from the library's own results (no second
//! implementation of the maths here) and drawn by [`crate::plot`].

mod arm;
mod path;
mod profiles;
mod sweep;
mod time;

pub use sweep::{sweep_figure, SweepFigure};

use crate::error::PacerError;
use crate::plot::Figure;
use crate::study::{Study, DEFAULT_DT};
use pacer_geometry::{PathSample, SmoothPath, Span};
use pacer_solver::trajectory::TrajectoryFile;
use pacer_solver::StrategyKind;
use std::str::FromStr;

/// The figures `pacer plot` draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FigureKind {
    /// The arm in its zero configuration q = 0, with its joints and reach.
    ZeroConfiguration,
    /// A random configuration (seeded) and both closed-form IK solutions of its pose.
    IkSolutions,
    /// The path points, the curve through them and the tool normals.
    Path,
    /// Elbow-up and elbow-down poses of the arm along the path.
    Poses,
    /// Tip x and y against λ: forward kinematics of the traced q against the path.
    Tip,
    /// λ̇(λ) of every strategy over the pointwise bound, the active joint marked.
    Profiles,
    /// q_i(t) of one strategy's trajectory.
    JointAngles,
    /// q̇_i(t) of one strategy's trajectory with ±v̄_i.
    JointVelocities,
    /// q̈_i(t) of one strategy's trajectory with ±ā_i (when the study limits accelerations).
    JointAccelerations,
}

impl FigureKind {
    /// Every figure, in the order `demo` writes them.
    pub const ALL: [FigureKind; 9] = [
        FigureKind::ZeroConfiguration,
        FigureKind::IkSolutions,
        FigureKind::Path,
        FigureKind::Poses,
        FigureKind::Tip,
        FigureKind::Profiles,
        FigureKind::JointAngles,
        FigureKind::JointVelocities,
        FigureKind::JointAccelerations,
    ];

    /// Name, as the CLI spells it (and the file name without `.svg`).
    pub fn name(self) -> &'static str {
        match self {
            FigureKind::ZeroConfiguration => "zero-configuration",
            FigureKind::IkSolutions => "ik-solutions",
            FigureKind::Path => "path",
            FigureKind::Poses => "poses",
            FigureKind::Tip => "tip",
            FigureKind::Profiles => "profiles",
            FigureKind::JointAngles => "joint-angles",
            FigureKind::JointVelocities => "joint-velocities",
            FigureKind::JointAccelerations => "joint-accelerations",
        }
    }
}

impl FromStr for FigureKind {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        FigureKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = FigureKind::ALL.iter().map(|k| k.name()).collect();
                format!(
                    "unknown figure '{s}' (expected one of {})",
                    names.join(", ")
                )
            })
    }
}

/// Seed of the random configuration that [`FigureKind::IkSolutions`] draws.
pub const IK_FIGURE_SEED: u64 = 7;

/// The figure of `kind` for `study`, as SVG; `strategy` is the one whose trajectory the joint
/// figures show.
///
/// # Errors
/// The study's errors (reach, limits, solver).
pub fn draw(study: &Study, kind: FigureKind, strategy: StrategyKind) -> Result<String, PacerError> {
    draw_all(study, &[kind], strategy)?
        .pop()
        .ok_or_else(|| PacerError::Usage("no figure drawn".into()))
}

/// The figures of `kinds` for `study`, as SVG, in order. The joint figures share one run of
/// `strategy` (trace, solve, trajectory file): it is made once, for the first that needs it.
///
/// # Errors
/// As [`draw`].
pub fn draw_all(
    study: &Study,
    kinds: &[FigureKind],
    strategy: StrategyKind,
) -> Result<Vec<String>, PacerError> {
    let mut trajectory: Option<TrajectoryFile> = None;
    let mut joint = |quantity| -> Result<Figure, PacerError> {
        let file = match &mut trajectory {
            Some(file) => file,
            None => trajectory.insert(
                study
                    .run(&[strategy], DEFAULT_DT)?
                    .pop()
                    .ok_or_else(|| PacerError::Usage("no run".into()))?
                    .trajectory,
            ),
        };
        Ok(time::joint_figure(file, quantity))
    };
    kinds
        .iter()
        .map(|kind| {
            Ok(match kind {
                FigureKind::ZeroConfiguration => arm::zero_configuration(study)?,
                FigureKind::IkSolutions => arm::ik_solutions(study, IK_FIGURE_SEED)?,
                FigureKind::Path => path::path(study)?,
                FigureKind::Poses => arm::poses(study)?,
                FigureKind::Tip => path::tip(study)?,
                FigureKind::Profiles => profiles::profiles(study)?,
                FigureKind::JointAngles => joint(time::Quantity::Angle)?,
                FigureKind::JointVelocities => joint(time::Quantity::Velocity)?,
                FigureKind::JointAccelerations => joint(time::Quantity::Acceleration)?,
            }
            .to_svg())
        })
        .collect()
}

/// Two horizontal dashed levels `lower` and `upper` from t = 0 to `end`, as one broken series.
fn levels(lower: f64, upper: f64, end: f64) -> Vec<[f64; 2]> {
    vec![
        [0.0, lower],
        [end, lower],
        [f64::NAN, f64::NAN],
        [0.0, upper],
        [end, upper],
    ]
}

/// The path's curve through all of its points (interpolating), at 400 samples: what the
/// figures of the plane draw the path as.
fn curve_samples(study: &Study) -> Result<Vec<PathSample>, PacerError> {
    let curve = SmoothPath::fit(&study.points)?;
    Ok(curve.sample_uniform(Span::new(0.0, curve.length())?, 400)?)
}
