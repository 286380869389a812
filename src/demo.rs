//! The report's study on the S-letter path: both representations × both branches × every
//! strategy.

use crate::error::PacerError;
use crate::study::Study;
use crate::table;
use pacer_geometry::Representation;
use pacer_kinematics::Branch;
use pacer_solver::trajectory::TrajectoryFile;
use pacer_solver::StrategyKind;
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
