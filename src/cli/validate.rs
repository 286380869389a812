//! `pacer validate`.

use super::Numbers;
use clap::Args;
use pacer::output::read_text;
use pacer::solver::trajectory::TrajectoryFile;
use pacer::solver::validate::{validate, ValidateSettings};
use pacer::solver::Limits;
use pacer::PacerError;
use std::path::PathBuf;

/// Arguments of `pacer validate`.
#[derive(Args, Debug)]
pub struct ValidateArgs {
    /// The trajectory file.
    file: PathBuf,
    /// Joint velocity limits to check against, rad/s (default: the file's).
    #[arg(long, allow_hyphen_values = true)]
    vmax: Option<Numbers>,
    /// Joint acceleration limits to check against, rad/s² (default: the file's).
    #[arg(long, allow_hyphen_values = true)]
    amax: Option<Numbers>,
    /// Relative excess of a limit that still passes.
    #[arg(long, default_value_t = 1e-3, allow_negative_numbers = true)]
    tol: f64,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
}

/// Returns whether the file passed; the caller turns a failure into exit code 1.
pub fn run(args: &ValidateArgs) -> Result<bool, PacerError> {
    let file =
        TrajectoryFile::from_json_str(&read_text(&args.file)?).map_err(|e| PacerError::Io {
            path: args.file.display().to_string(),
            message: e.to_string(),
        })?;
    let joints = file.joint_names.len();
    let per_joint = |values: &Numbers| match values.0.as_slice() {
        [v] => vec![*v; joints],
        list => list.to_vec(),
    };
    let mut limits = file.header.limits.clone();
    if let Some(v) = &args.vmax {
        limits = Limits::new(per_joint(v), limits.start_speed, limits.end_speed)?;
        if let Some(a) = &file.header.limits.amax {
            limits = limits.with_amax(a.clone())?;
        }
    }
    if let Some(a) = &args.amax {
        limits = limits.with_amax(per_joint(a))?;
    }
    if !(args.tol.is_finite() && args.tol >= 0.0) {
        return Err(PacerError::Usage(format!(
            "--tol {} must be finite and not negative",
            args.tol
        )));
    }
    let settings = ValidateSettings {
        tol: args.tol,
        ..ValidateSettings::default()
    };
    // Re-trace the file's path on its own samples' λ when its source can be read.
    let traced = match pacer::Study::from_header(&file.header)? {
        Some(study) => Some(study.joint_path_at(&file.samples.lambda)?),
        None => None,
    };
    let report = validate(&file, traced.as_ref(), &limits, &settings)?;
    if args.json {
        super::print_json(&report)?;
    } else {
        println!(
            "{}: {} ({})",
            args.file.display(),
            file.header.strategy,
            if report.passed() { "passes" } else { "FAILS" }
        );
        println!(
            "  worst |qdot|/vmax   at points {:.6}, between samples {:.6}",
            report.velocity_at_points.ratio, report.velocity_between_samples.ratio
        );
        if let (Some(a), Some(b)) = (
            report.acceleration_at_points,
            report.acceleration_between_samples,
        ) {
            println!(
                "  worst |qddot|/amax  at points {:.6}, between samples {:.6}",
                a.ratio, b.ratio
            );
        }
        println!(
            "  consistency: positions {:.2e} rad, velocities {:.2e} rad/s, times {:.2e}, tip chord excess {:.2e}",
            report.position_mismatch, report.velocity_mismatch, report.time_mismatch, report.chord_excess
        );
        match report.pose_mismatch {
            Some(m) => println!("  samples against the re-traced path: {m:.2e}"),
            None => {
                println!("  path source not readable: joint path modelled from the samples alone")
            }
        }
        for f in &report.failures {
            println!("  fails: {f}");
        }
    }
    Ok(report.passed())
}
