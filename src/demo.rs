//! The report's study on the S-letter path: both representations × both branches × every
//! strategy.

use crate::error::PacerError;
use crate::figures::{draw_all, sweep_figure, FigureKind, SweepFigure};
use crate::study::Study;
use crate::sweep::sweep;
use crate::table;
use pacer_geometry::Representation;
use pacer_kinematics::Branch;
use pacer_solver::trajectory::TrajectoryFile;
use pacer_solver::{Limits, StrategyKind};
use serde::Serialize;
use std::collections::BTreeMap;

/// One line of the summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SummaryEntry {
    /// Total time, seconds.
    pub duration: f64,
    /// Smallest pointwise bound, m/s.
    pub min_bound: f64,
    /// λ where it is attained, metres.
    pub min_bound_lambda: f64,
    /// Joint (1-based) that sets it.
    pub min_bound_joint: usize,
    /// Wall time of the strategy, seconds.
    pub runtime_s: f64,
    /// Worst |q̇_i|/v̄_i, at and between the samples.
    pub worst_velocity_ratio: f64,
    /// Solver iterations, where a solver ran.
    pub iterations: Option<u64>,
    /// Samples of the grid.
    pub samples: usize,
}

/// `summary.json`: representation → branch → strategy → entry.
pub type Summary = BTreeMap<String, BTreeMap<String, BTreeMap<String, SummaryEntry>>>;

/// Everything the demo produced.
#[derive(Debug, Clone)]
pub struct DemoReport {
    /// File name → trajectory.
    pub trajectories: Vec<(String, TrajectoryFile)>,
    /// The summary.
    pub summary: Summary,
    rows: Vec<Vec<String>>,
}

impl DemoReport {
    /// The table of durations.
    pub fn table(&self) -> String {
        table::render(
            &[
                "representation",
                "branch",
                "strategy",
                "samples",
                "duration [s]",
                "min bound [m/s]",
                "at lambda [m]",
                "worst |qdot|/vmax",
                "runtime [ms]",
            ],
            &self.rows,
        )
    }
}

/// Runs the study with trajectory points every `dt` seconds.
///
/// # Errors
/// Any error of the runs (none on the shipped data).
pub fn run(dt: f64) -> Result<DemoReport, PacerError> {
    let mut report = DemoReport {
        trajectories: Vec::new(),
        summary: Summary::new(),
        rows: Vec::new(),
    };
    for representation in [Representation::Discrete, Representation::Smooth] {
        for branch in Branch::BOTH {
            let mut study = Study::s_letter()?;
            study.representation = representation;
            study.branch = branch;
            for run in study.run(&StrategyKind::ALL, dt)? {
                let p = &run.profile;
                let entry = SummaryEntry {
                    duration: p.duration,
                    min_bound: run.slowest.bound,
                    min_bound_lambda: run.slowest.lambda,
                    min_bound_joint: run.slowest.joint,
                    runtime_s: p.runtime_s,
                    worst_velocity_ratio: p.check.between_samples,
                    iterations: p.iterations,
                    samples: p.lambda.len(),
                };
                report.rows.push(vec![
                    representation.name().into(),
                    branch.name().into(),
                    p.strategy.clone(),
                    entry.samples.to_string(),
                    format!("{:.4}", entry.duration),
                    format!("{:.5}", entry.min_bound),
                    format!("{:.4}", entry.min_bound_lambda),
                    format!("{:.4}", entry.worst_velocity_ratio),
                    format!("{:.2}", entry.runtime_s * 1e3),
                ]);
                report
                    .summary
                    .entry(representation.name().into())
                    .or_default()
                    .entry(branch.name().into())
                    .or_default()
                    .insert(p.strategy.clone(), entry);
                let name = format!(
                    "{}-{}-{}.json",
                    representation.name(),
                    branch.name(),
                    p.strategy
                );
                report.trajectories.push((name, run.trajectory));
            }
        }
    }
    Ok(report)
}

/// Acceleration limit of the demo's figures, rad/s² (rest to rest).
pub const FIGURE_AMAX: f64 = 1.0;

/// The demo's figures as (file name, SVG): every [`FigureKind`] on the report's setup with
/// ā = [`FIGURE_AMAX`] rest to rest (the joint figures show `reachability`), then the report's
/// two sweeps, each with its duration and bound plots: every link scaled 0.8…1.4 with the path
/// in place, and the path moved from dx = −0.3 m to +0.1 m with the report's arm.
///
/// # Errors
/// The study's errors (none on the shipped data).
pub fn figures() -> Result<Vec<(String, String)>, PacerError> {
    let mut study = Study::s_letter()?;
    study.limits =
        Limits::new(vec![1.0; 3], Some(0.0), Some(0.0))?.with_amax(vec![FIGURE_AMAX; 3])?;
    let svgs = draw_all(&study, &FigureKind::ALL, StrategyKind::Reachability)?;
    let mut out: Vec<(String, String)> = FigureKind::ALL
        .iter()
        .map(|kind| format!("{}.svg", kind.name()))
        .zip(svgs)
        .collect();
    let velocity_only = Study::s_letter()?;
    let sweeps = [
        (
            "scale",
            vec![0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4],
            vec![[0.0, 0.0]],
        ),
        (
            "offset",
            vec![1.0],
            (0..5).map(|j| [-0.3 + 0.1 * j as f64, 0.0]).collect(),
        ),
    ];
    for (name, scales, offsets) in sweeps {
        let rows = sweep(
            &velocity_only,
            &scales,
            &offsets,
            StrategyKind::Reachability,
            &|_, _| {},
        )?;
        for which in SweepFigure::ALL {
            let file = format!("{}-{name}.svg", which.name());
            out.push((file, sweep_figure(&rows, which).to_svg()));
        }
    }
    Ok(out)
}
