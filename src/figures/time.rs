//! Joint angles, velocities and accelerations of one strategy's trajectory against time, with
//! the limits that apply drawn as dashed levels (joint ranges, ±v̄, ±ā).

use super::plus_minus;
use crate::error::PacerError;
use crate::plot::{Figure, Series, Style};
use crate::study::{Study, DEFAULT_DT};
use pacer_solver::trajectory::TrajectoryPoint;
use pacer_solver::StrategyKind;

/// Which joint quantity a figure shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Quantity {
    Angle,
    Velocity,
    Acceleration,
}

impl Quantity {
    fn of(self, p: &TrajectoryPoint, joint: usize) -> f64 {
        match self {
            Quantity::Angle => p.positions[joint],
            Quantity::Velocity => p.velocities[joint],
            Quantity::Acceleration => p.accelerations[joint],
        }
    }

    /// Title word, symbol and unit.
    fn words(self) -> (&'static str, &'static str, &'static str) {
        match self {
            Quantity::Angle => ("angles", "q", "rad"),
            Quantity::Velocity => ("velocities", "q̇", "rad/s"),
            Quantity::Acceleration => ("accelerations", "q̈", "rad/s²"),
        }
    }
}

pub(super) fn joint_figure(
    study: &Study,
    strategy: StrategyKind,
    quantity: Quantity,
) -> Result<Figure, PacerError> {
    let run = study
        .run(&[strategy], DEFAULT_DT)?
        .into_iter()
        .next()
        .ok_or_else(|| PacerError::Usage("no run".into()))?;
    let file = &run.trajectory;
    let end = file.header.duration;
    let (word, symbol, unit) = quantity.words();
    let mut figure = Figure::new(
        &format!(
            "Joint {word}, {} ({:.3} s)",
            strategy.name(),
            file.header.duration
        ),
        "t [s]",
        &format!("{symbol} [{unit}]"),
    );
    for joint in 0..file.joint_names.len() {
        let pts = file
            .points
            .iter()
            .map(|p| [p.time_from_start, quantity.of(p, joint)])
            .collect();
        figure = figure.with(Series::new(
            format!("{symbol}{}", joint + 1),
            pts,
            Style::Line,
        ));
    }
    if let (Quantity::Angle, Some(ranges)) = (quantity, study.arm.joint_limits()) {
        for (i, r) in ranges.iter().enumerate() {
            // In the colour of its joint's line.
            let levels = vec![
                [0.0, r.lower],
                [end, r.lower],
                [f64::NAN, f64::NAN],
                [0.0, r.upper],
                [end, r.upper],
            ];
            let name = format!("q{} range [{}, {}]", i + 1, r.lower, r.upper);
            figure = figure.with(Series {
                same_colour_as: Some(i),
                ..Series::new(name, levels, Style::Dashed)
            });
        }
    }
    let limits = match quantity {
        Quantity::Angle => None,
        Quantity::Velocity => Some(("v̄", study.limits.vmax.as_slice())),
        Quantity::Acceleration => study.limits.amax.as_deref().map(|a| ("ā", a)),
    };
    if let Some((name, values)) = limits {
        // One dashed pair per distinct limit value.
        let mut levels: Vec<f64> = values.to_vec();
        levels.sort_by(f64::total_cmp);
        levels.dedup();
        for v in levels {
            figure = figure.with(Series::new(
                format!("±{name} = {v} {unit}"),
                plus_minus(v, end),
                Style::Dashed,
            ));
        }
    }
    Ok(figure)
}
