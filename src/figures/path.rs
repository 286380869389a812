//! Figures of the path: the curve with its tool normals, and the tip position against λ.

use crate::error::PacerError;
use crate::plot::{Figure, Series, Style};
use crate::study::Study;

pub(super) fn path(study: &Study) -> Result<Figure, PacerError> {
    let points: Vec<[f64; 2]> = study.points.points().to_vec();
    let samples = super::curve_samples(study)?;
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

/// Tip x and y against λ: forward kinematics of the traced joint path (lines) over the path's
/// own target points (dots), so the figure shows the IK reproducing the path.
pub(super) fn tip(study: &Study) -> Result<Figure, PacerError> {
    let (joint_path, _) = study.joint_path()?;
    let states = joint_path.states();
    let (mut x, mut y) = (
        Vec::with_capacity(states.len()),
        Vec::with_capacity(states.len()),
    );
    for s in states {
        let pose = study.arm.forward(&s.q)?;
        x.push([s.lambda, pose.x]);
        y.push([s.lambda, pose.y]);
    }
    let every = (states.len() / 40).max(1);
    let target = |i: usize| -> Vec<[f64; 2]> {
        states
            .iter()
            .step_by(every)
            .map(|s| [s.lambda, s.point[i]])
            .collect()
    };
    Ok(Figure::new(
        &format!(
            "Tip position against arc length ({}, {})",
            joint_path.representation().name(),
            joint_path.branch().name()
        ),
        "λ [m]",
        "tip position [m]",
    )
    .with(Series::new("x = FK(q)", x, Style::Line))
    .with(Series::new("y = FK(q)", y, Style::Line))
    .with(Series::new("path x", target(0), Style::Dots))
    .with(Series::new("path y", target(1), Style::Dots)))
}
