//! `pacer demo`.

use clap::Args;
use pacer::demo::{self, DemoReport};
use pacer::output::write_atomic;
use pacer::study::DEFAULT_DT;
use pacer::PacerError;
use std::path::PathBuf;

/// Arguments of `pacer demo`.
#[derive(Args, Debug)]
pub struct DemoArgs {
    /// Output folder (created if missing).
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// Time step of the trajectory points, seconds.
    #[arg(long, default_value_t = DEFAULT_DT, allow_negative_numbers = true)]
    dt: f64,
}

pub fn run(args: &DemoArgs) -> Result<(), PacerError> {
    let report: DemoReport = demo::run(args.dt)?;
    std::fs::create_dir_all(&args.out).map_err(|e| PacerError::Io {
        path: args.out.display().to_string(),
        message: e.to_string(),
    })?;
    for (name, file) in &report.trajectories {
        write_atomic(&args.out.join(name), file.to_json_string()?.as_bytes())?;
    }
    let summary = serde_json::to_string_pretty(&report.summary).map_err(|e| PacerError::Io {
        path: "summary.json".into(),
        message: e.to_string(),
    })?;
    write_atomic(&args.out.join("summary.json"), summary.as_bytes())?;
    let figures = demo::figures()?;
    for (name, svg) in &figures {
        write_atomic(&args.out.join(name), svg.as_bytes())?;
    }
    super::emit(&format!(
        "{}wrote {} trajectories, summary.json and {} figures to {}\n",
        report.table(),
        report.trajectories.len(),
        figures.len(),
        args.out.display()
    ))
}
