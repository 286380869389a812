//! Joint angles, velocities and accelerations of one strategy's trajectory against time, with
//! the limits that apply drawn as dashed levels (joint ranges, ±v̄, ±ā).

use super::levels;
use crate::plot::{Figure, Series, Style};
use pacer_solver::trajectory::{TrajectoryFile, TrajectoryPoint};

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

/// The figure of one joint quantity of a trajectory file, with the limits its header records.
pub(super) fn joint_figure(file: &TrajectoryFile, quantity: Quantity) -> Figure {
    let end = file.header.duration;
    let (word, symbol, unit) = quantity.words();
    let mut figure = Figure::new(
        &format!(
            "Joint {word}, {} ({:.3} s)",
            file.header.strategy, file.header.duration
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
    let header = &file.header;
    if let (Quantity::Angle, Some(ranges)) = (quantity, &header.arm.joint_limits) {
        for (i, r) in ranges.iter().enumerate() {
            // In the colour of its joint's line.
            let name = format!("q{} range [{}, {}]", i + 1, r.lower, r.upper);
            figure = figure.with(Series {
                same_colour_as: Some(i),
                ..Series::new(name, levels(r.lower, r.upper, end), Style::Dashed)
            });
        }
    }
    let limits = match quantity {
        Quantity::Angle => None,
        Quantity::Velocity => Some(("v̄", header.limits.vmax.as_slice())),
        Quantity::Acceleration => header.limits.amax.as_deref().map(|a| ("ā", a)),
    };
    if let Some((name, values)) = limits {
        // One dashed pair per distinct limit value.
        let mut distinct: Vec<f64> = values.to_vec();
        distinct.sort_by(f64::total_cmp);
        distinct.dedup();
        for v in distinct {
            figure = figure.with(Series::new(
                format!("±{name} = {v} {unit}"),
                levels(-v, v, end),
                Style::Dashed,
            ));
        }
    }
    figure
}
