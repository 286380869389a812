//! Figures of the arm itself: its zero configuration, the two IK solutions of a random pose, and
//! its poses along the path on both elbow branches.

use crate::error::PacerError;
use crate::plot::{Figure, Series, Style};
use crate::study::Study;
use pacer_kinematics::roundtrip::SplitMix64;
use pacer_kinematics::{Arm3R, Branch, PlanarArm};
use std::f64::consts::PI;

/// Poses drawn per branch along the path.
const POSES_PER_BRANCH: usize = 6;

/// The links of the arm at `q` as one line from the base to the tip, then a break.
fn links_line(arm: &PlanarArm, q: &[f64], out: &mut Vec<[f64; 2]>) -> Result<(), PacerError> {
    out.extend(arm.joint_positions(q)?);
    out.push([f64::NAN, f64::NAN]);
    Ok(())
}

/// The joints (base and elbows, not the tip) of the arm at `q`.
fn joint_dots(arm: &PlanarArm, q: &[f64], out: &mut Vec<[f64; 2]>) -> Result<(), PacerError> {
    let points = arm.joint_positions(q)?;
    out.extend(&points[..points.len() - 1]);
    Ok(())
}

/// A circle of radius `r` about the base, as a closed line.
fn circle(r: f64) -> Vec<[f64; 2]> {
    (0..=180)
        .map(|j| {
            let a = 2.0 * PI * j as f64 / 180.0;
            [r * a.cos(), r * a.sin()]
        })
        .collect()
}

fn links_text(arm: &PlanarArm) -> String {
    let links: Vec<String> = arm.links().iter().map(|l| format!("{l}")).collect();
    format!("({}) m", links.join(", "))
}

pub(super) fn zero_configuration(study: &Study) -> Result<Figure, PacerError> {
    let arm = &study.arm;
    let q = vec![0.0; arm.joints()];
    let (mut line, mut joints) = (Vec::new(), Vec::new());
    links_line(arm, &q, &mut line)?;
    joint_dots(arm, &q, &mut joints)?;
    let tip = arm.forward(&q)?;
    let mut figure = Figure::new(
        &format!("Zero configuration q = 0, links {}", links_text(arm)),
        "x [m]",
        "y [m]",
    )
    .with(Series::new("links and joints", line, Style::Line))
    .with(Series::companion(0, joints, Style::Dots))
    .with(Series::new(
        format!("tip ({:.2}, {:.2})", tip.x, tip.y),
        vec![[tip.x, tip.y]],
        Style::Dots,
    ))
    .with(Series::new(
        format!("reach {:.2} m", arm.reach()),
        circle(arm.reach()),
        Style::Dashed,
    ));
    figure.equal_axes = true;
    Ok(figure)
}

pub(super) fn ik_solutions(study: &Study, seed: u64) -> Result<Figure, PacerError> {
    let arm = &study.arm;
    let arm3 = Arm3R::try_from(arm)?;
    let mut rng = SplitMix64::new(seed);
    let q: Vec<f64> = (0..3).map(|_| rng.next_angle()).collect();
    let pose = arm.forward(&q)?;
    let mut figure = Figure::new(
        &format!(
            "Random q = ({:.2}, {:.2}, {:.2}) (seed {seed}) and both IK solutions of its pose",
            q[0], q[1], q[2]
        ),
        "x [m]",
        "y [m]",
    );
    // The random configuration first, dashed, so the solution that equals it is drawn over it.
    let mut original = Vec::new();
    links_line(arm, &q, &mut original)?;
    figure = figure.with(Series::new("random q", original, Style::Dashed));
    for branch in Branch::BOTH {
        let solution = arm3.ik_algebraic(&pose, branch)?;
        let (mut line, mut joints) = (Vec::new(), Vec::new());
        links_line(arm, &solution, &mut line)?;
        joint_dots(arm, &solution, &mut joints)?;
        let index = figure.series.len();
        figure = figure
            .with(Series::new(branch.name(), line, Style::Line))
            .with(Series::companion(index, joints, Style::Dots));
    }
    figure = figure.with(Series::new("tip", vec![[pose.x, pose.y]], Style::Dots));
    figure.equal_axes = true;
    Ok(figure)
}

pub(super) fn poses(study: &Study) -> Result<Figure, PacerError> {
    let samples = super::curve_samples(study)?;
    let mut figure = Figure::new(
        &format!("Arm poses along the path ({} normal)", study.side.name()),
        "x [m]",
        "y [m]",
    )
    .with(Series::new(
        "path",
        samples.iter().map(|s| s.point).collect(),
        Style::Dashed,
    ));
    let mut first_error = None;
    let mut drawn = 0;
    for branch in Branch::BOTH {
        let mut s = study.clone();
        s.branch = branch;
        let path = match s.joint_path() {
            Ok((path, _)) => path,
            Err(e) => {
                first_error.get_or_insert(e);
                continue;
            }
        };
        let states = path.states();
        let (mut line, mut joints) = (Vec::new(), Vec::new());
        for j in 0..POSES_PER_BRANCH {
            let k = j * (states.len() - 1) / (POSES_PER_BRANCH - 1);
            links_line(&study.arm, &states[k].q, &mut line)?;
            joint_dots(&study.arm, &states[k].q, &mut joints)?;
        }
        let index = figure.series.len();
        figure = figure
            .with(Series::new(branch.name(), line, Style::Line))
            .with(Series::companion(index, joints, Style::Dots));
        drawn += 1;
    }
    match (drawn, first_error) {
        (0, Some(e)) => Err(e),
        _ => {
            figure.equal_axes = true;
            Ok(figure)
        }
    }
}
