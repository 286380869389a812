//! The study's figures: the path with its normals, every strategy's profile over the bound, and
//! joint velocities against time with their limits.

use crate::error::PacerError;
use crate::plot::{Figure, Series, Style};
use crate::study::Study;
use pacer_geometry::SmoothPath;
use pacer_solver::trajectory::TrajectoryFile;
use pacer_solver::{Problem, StrategyKind};
use std::str::FromStr;

/// The figures `pacer plot` draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FigureKind {
    /// The path points, the curve through them and the tool normals.
    Path,
    /// λ̇(λ) of every strategy over the pointwise bound, the active joint marked.
    Profiles,
    /// q̇_i(t) of one strategy's trajectory with ±v̄_i.
    JointVelocities,
}

impl FigureKind {
    /// Every figure, in the order `demo` writes them.
    pub const ALL: [FigureKind; 3] = [
        FigureKind::Path,
        FigureKind::Profiles,
        FigureKind::JointVelocities,
    ];

    /// Name, as the CLI spells it (and the file name without `.svg`).
    pub fn name(self) -> &'static str {
        match self {
            FigureKind::Path => "path",
            FigureKind::Profiles => "profiles",
            FigureKind::JointVelocities => "joint-velocities",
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

/// The figure of `kind` for `study`, as SVG; `strategy` is the one whose trajectory the joint
/// figure shows.
///
/// # Errors
/// The study's errors (reach, limits, solver).
pub fn draw(study: &Study, kind: FigureKind, strategy: StrategyKind) -> Result<String, PacerError> {
    Ok(match kind {
        FigureKind::Path => path(study)?,
        FigureKind::Profiles => profiles(study)?,
        FigureKind::JointVelocities => joint_velocities(study, strategy)?,
    }
    .to_svg())
}

fn path(study: &Study) -> Result<Figure, PacerError> {
    let points: Vec<[f64; 2]> = study.points.points().to_vec();
    let curve = SmoothPath::fit(&study.points)?;
    let n = 400;
    let samples = curve.sample_uniform(pacer_geometry::Span::new(0.0, curve.length())?, n)?;
    let line: Vec<[f64; 2]> = samples.iter().map(|s| s.point).collect();
    // Every 10th sample's normal, 0.15 m long, as separate segments.
    let mut normals = Vec::new();
    for s in samples.iter().step_by(10) {
        let nrm = s.normal(study.side);
        normals.push(s.point);
        normals.push([s.point[0] + 0.15 * nrm[0], s.point[1] + 0.15 * nrm[1]]);
        normals.push([f64::NAN, f64::NAN]);
    }
    let mut figure = Figure::new(
        &format!(
            "Path {} and its {} normals",
            study.path_source,
            study.side.name()
        ),
        "x [m]",
        "y [m]",
    )
    .with(Series::new("curve", line, Style::Line))
    .with(Series::new("points", points, Style::Dots))
    .with(Series::new("normals", normals, Style::Line))
    .with(Series::new("base", vec![[0.0, 0.0]], Style::Dots));
    figure.equal_axes = true;
    Ok(figure)
}

fn profiles(study: &Study) -> Result<Figure, PacerError> {
    let (joint_path, _) = study.joint_path()?;
    let problem = Problem::new(&joint_path, &study.limits)?;
    let lambda = problem.lambda();
    let bound: Vec<[f64; 2]> = (0..problem.len())
        .map(|k| [lambda[k], problem.bound(k)])
        .collect();
    let mut figure = Figure::new(
        "Path speed: every strategy under the pointwise bound",
        "λ [m]",
        "λ̇ [m/s]",
    )
    .with(Series::new("bound min v̄/|q′|", bound, Style::Dashed));
    // Where each joint sets the bound, marked on it.
    for joint in 0..3 {
        let marks: Vec<[f64; 2]> = (0..problem.len())
            .filter(|&k| problem.active_joints()[k] == joint && k % 8 == 0)
            .map(|k| [lambda[k], problem.bound(k)])
            .collect();
        if !marks.is_empty() {
            figure = figure.with(Series::new(
                format!("joint {} active", joint + 1),
                marks,
                Style::Dots,
            ));
        }
    }
    // On the problem already posed above (not a second joint path per figure).
    for kind in StrategyKind::ALL {
        if let Ok(p) = study.strategy(kind)?.solve(&problem) {
            let pts = p
                .lambda
                .iter()
                .zip(&p.lambda_dot)
                .map(|(l, v)| [*l, *v])
                .collect();
            figure = figure.with(Series::new(kind.name(), pts, Style::Line));
        }
    }
    Ok(figure)
}

fn joint_velocities(study: &Study, strategy: StrategyKind) -> Result<Figure, PacerError> {
    let run = study
        .run(&[strategy], crate::study::DEFAULT_DT)?
        .into_iter()
        .next()
        .ok_or_else(|| PacerError::Usage("no run".into()))?;
    let file: &TrajectoryFile = &run.trajectory;
    let end = file.header.duration;
    let mut figure = Figure::new(
        &format!("Joint velocities, {}", strategy.name()),
        "t [s]",
        "q̇ [rad/s]",
    );
    for joint in 0..3 {
        let pts = file
            .points
            .iter()
            .map(|p| [p.time_from_start, p.velocities[joint]])
            .collect();
        figure = figure.with(Series::new(format!("q̇{}", joint + 1), pts, Style::Line));
    }
    let v = study.limits.vmax.iter().copied().fold(0.0, f64::max);
    figure = figure.with(Series::new(
        format!("±v̄ = {v} rad/s"),
        vec![
            [0.0, v],
            [end, v],
            [f64::NAN, f64::NAN],
            [0.0, -v],
            [end, -v],
        ],
        Style::Dashed,
    ));
    Ok(figure)
}
