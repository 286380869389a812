//! The sweep figures: duration, and the smallest and mean pointwise bound, against the link
//! scale or the path offset, one line per branch (and per offset when the links are scaled).

use crate::plot::{Figure, Series, Style};
use crate::sweep::SweepRow;
use pacer_kinematics::Branch;

/// The figures of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepFigure {
    /// Duration with the sweep's strategy.
    Duration,
    /// Smallest (solid) and mean (dashed) pointwise bound on λ̇.
    Bound,
}

impl SweepFigure {
    /// Both figures.
    pub const ALL: [SweepFigure; 2] = [SweepFigure::Duration, SweepFigure::Bound];

    /// File name without `.svg`.
    pub fn name(self) -> &'static str {
        match self {
            SweepFigure::Duration => "sweep-duration",
            SweepFigure::Bound => "sweep-bound",
        }
    }
}

/// What varies along the x axis of a sweep figure.
enum Axis {
    Scale,
    Dx,
    Dy,
    /// Both coordinates of the offset vary: distance from the first offset.
    Along([f64; 2]),
}

impl Axis {
    fn of(rows: &[SweepRow]) -> Self {
        let varies = |f: &dyn Fn(&SweepRow) -> f64| {
            rows.iter()
                .any(|r| (f(r) - f(&rows[0])).abs() > 1e-12 * (1.0 + f(&rows[0]).abs()))
        };
        match (
            varies(&|r| r.scale),
            varies(&|r| r.offset[0]),
            varies(&|r| r.offset[1]),
        ) {
            (true, _, _) | (false, false, false) => Axis::Scale,
            (false, true, false) => Axis::Dx,
            (false, false, true) => Axis::Dy,
            (false, true, true) => Axis::Along(rows[0].offset),
        }
    }

    fn label(&self) -> &'static str {
        match self {
            Axis::Scale => "link scale [×]",
            Axis::Dx => "path offset dx [m]",
            Axis::Dy => "path offset dy [m]",
            Axis::Along(_) => "path offset along the sweep [m]",
        }
    }

    fn x(&self, r: &SweepRow) -> f64 {
        match self {
            Axis::Scale => r.scale,
            Axis::Dx => r.offset[0],
            Axis::Dy => r.offset[1],
            Axis::Along(o) => (r.offset[0] - o[0]).hypot(r.offset[1] - o[1]),
        }
    }
}

/// One figure of a sweep's rows; configurations out of reach break the lines.
pub fn sweep_figure(rows: &[SweepRow], which: SweepFigure) -> Figure {
    let (title, y_label) = match which {
        SweepFigure::Duration => ("Sweep: duration", "duration [s]"),
        SweepFigure::Bound => (
            "Sweep: smallest (solid) and mean (dashed) bound",
            "λ̇ bound [m/s]",
        ),
    };
    if rows.is_empty() {
        return Figure::new(title, "link scale [×]", y_label);
    }
    let axis = Axis::of(rows);
    // Configurations out of reach on every branch have no point: the title names them.
    let mut missing: Vec<f64> = rows
        .iter()
        .filter(|r| r.duration.is_none())
        .map(|r| axis.x(r))
        .collect();
    missing.sort_by(f64::total_cmp);
    missing.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    let title = match missing.is_empty() {
        true => title.to_string(),
        false => {
            let xs: Vec<String> = missing.iter().map(|x| format!("{x:.3}")).collect();
            format!("{title} (no profile at {})", xs.join(", "))
        }
    };
    let mut figure = Figure::new(&title, axis.label(), y_label);
    // One line per branch and, when the links are scaled, per offset.
    let mut groups: Vec<(Branch, [f64; 2])> = Vec::new();
    for r in rows {
        let key = match axis {
            Axis::Scale => (r.branch, r.offset),
            _ => (r.branch, [0.0, 0.0]),
        };
        if !groups.contains(&key) {
            groups.push(key);
        }
    }
    let several_offsets = groups.iter().any(|g| g.1 != groups[0].1);
    for (branch, offset) in groups {
        let mut members: Vec<&SweepRow> = rows
            .iter()
            .filter(|r| r.branch == branch && (!matches!(axis, Axis::Scale) || r.offset == offset))
            .collect();
        members.sort_by(|a, b| axis.x(a).total_cmp(&axis.x(b)));
        let line = |value: &dyn Fn(&SweepRow) -> Option<f64>| -> Vec<[f64; 2]> {
            members
                .iter()
                .map(|r| [axis.x(r), value(r).unwrap_or(f64::NAN)])
                .collect()
        };
        let name = match several_offsets {
            true => format!("{} at ({}, {}) m", branch.name(), offset[0], offset[1]),
            false => branch.name().to_string(),
        };
        figure = match which {
            SweepFigure::Duration => {
                figure.with(Series::new(name, line(&|r| r.duration), Style::LineDots))
            }
            SweepFigure::Bound => {
                let index = figure.series.len();
                figure
                    .with(Series::new(name, line(&|r| r.min_bound), Style::LineDots))
                    .with(Series::companion(
                        index,
                        line(&|r| r.mean_bound),
                        Style::Dashed,
                    ))
            }
        };
    }
    figure
}
