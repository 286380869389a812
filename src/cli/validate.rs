//! `pacer validate`.

use super::Numbers;
use clap::Args;
use pacer::output::read_text;
use pacer::solver::joint_trajectory::{check, Interpolation, JointTrajectory, WorstAt};
use pacer::solver::trajectory::TrajectoryFile;
use pacer::solver::validate::validate;
use pacer::solver::{Limits, SolveError};
use pacer::PacerError;
use std::path::PathBuf;

/// Arguments of `pacer validate`.
#[derive(Args, Debug)]
pub struct ValidateArgs {
    /// The trajectory file: pacer's, or a plain joint trajectory ({"joint_names": […],
    /// "points": [{"time_from_start", "positions", "velocities"[, "accelerations"]}, …]},
    /// checked on the cubic or quintic a ROS controller runs between the points).
    file: PathBuf,
    /// Joint velocity limits to check against, rad/s (default: the file's; needed for a plain
    /// joint trajectory).
    #[arg(long, allow_hyphen_values = true)]
    vmax: Option<Numbers>,
    /// Joint acceleration limits to check against, rad/s² (default: the file's).
    #[arg(long, allow_hyphen_values = true)]
    amax: Option<Numbers>,
    /// Relative excess of a limit that still passes.
    #[arg(long, default_value_t = 1e-3, allow_negative_numbers = true)]
    tol: f64,
    /// Check only the points, as a plain joint trajectory: the cubic or quintic a controller
    /// runs between them, in place of pacer's constant-λ̈ intervals (limits default to the
    /// file's).
    #[arg(long)]
    as_joint_trajectory: bool,
    /// With --as-joint-trajectory or a plain joint trajectory: the interpolation between the
    /// points, cubic (positions and velocities; the accelerations are ignored) or quintic
    /// (default: quintic where the points carry accelerations, else cubic).
    #[arg(long)]
    interpolation: Option<Interpolation>,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
}

/// Returns whether the file passed; the caller turns a failure into exit code 1.
pub fn run(args: &ValidateArgs) -> Result<bool, PacerError> {
    let text = read_text(&args.file)?;
    let in_file = |e: SolveError| PacerError::Io {
        path: args.file.display().to_string(),
        message: e.to_string(),
    };
    // pacer's own files say which format they are; anything else is read as a plain joint
    // trajectory.
    let pacer_file = serde_json::from_str::<serde_json::Value>(&text)
        .map(|v| v.get("format").is_some())
        .unwrap_or(true);
    if !pacer_file {
        let trajectory = JointTrajectory::from_json_str(&text).map_err(in_file)?;
        return joint_trajectory(args, &trajectory, None);
    }
    let file = TrajectoryFile::from_json_str(&text).map_err(in_file)?;
    if args.as_joint_trajectory {
        let trajectory = JointTrajectory::from(&file);
        return joint_trajectory(args, &trajectory, Some(&file.header.limits));
    }
    let limits = limits(args, file.joint_names.len(), Some(&file.header.limits))?;
    let settings = super::validation_settings(args.tol)?;
    // Re-trace the file's path on its own samples' λ when its source can be read.
    let study = pacer::Study::from_header(&file.header, args.file.parent())?;
    let traced = match &study {
        Some(study) => Some(study.joint_path_at(&file.samples.lambda)?),
        None => None,
    };
    let report = validate(&file, traced.as_ref(), &limits, &settings)?;
    if args.json {
        super::print_json(&report)?;
    } else {
        let mut out = Vec::new();
        out.push(format!(
            "{}: {} ({})",
            args.file.display(),
            file.header.strategy,
            if report.passed() { "passes" } else { "FAILS" }
        ));
        out.push(format!(
            "  worst |qdot|/vmax   at points {:.6}, between samples {:.6}",
            report.velocity_at_points.ratio, report.velocity_between_samples.ratio
        ));
        if let (Some(a), Some(b)) = (
            report.acceleration_at_points,
            report.acceleration_between_samples,
        ) {
            out.push(format!(
                "  worst |qddot|/amax  at points {:.6}, between samples {:.6}",
                a.ratio, b.ratio
            ));
        }
        let accelerations = report
            .acceleration_mismatch
            .map(|m| format!(", accelerations {m:.2e} rad/s²"))
            .unwrap_or_default();
        out.push(format!(
            "  consistency: positions {:.2e} rad, velocities {:.2e} rad/s{accelerations}, times {:.2e}, tip chord excess {:.2e}, position steps {:.4} × v̄Δt",
            report.position_mismatch, report.velocity_mismatch, report.time_mismatch, report.chord_excess, report.position_steps
        ));
        match (&study, report.pose_mismatch) {
            (Some(study), Some(m)) => out.push(format!(
                "  samples against the path re-traced from {}: {m:.2e}",
                study.path_source
            )),
            _ => out.push(
                "  path source not readable: joint path modelled from the samples alone".into(),
            ),
        }
        for f in &report.failures {
            out.push(format!("  fails: {f}"));
        }
        super::emit(&(out.join("\n") + "\n"))?;
    }
    Ok(report.passed())
}

/// `validate` of the points alone, as a plain joint trajectory, against --vmax and --amax or
/// else the limits of the file's header, `header` (none for a file without pacer's header).
fn joint_trajectory(
    args: &ValidateArgs,
    trajectory: &JointTrajectory,
    header: Option<&Limits>,
) -> Result<bool, PacerError> {
    let limits = limits(args, trajectory.joint_names.len(), header)?;
    let settings = super::validation_settings(args.tol)?;
    let report = match args.interpolation {
        Some(Interpolation::Cubic) => check(
            &trajectory.clone().without_accelerations(),
            &limits,
            &settings,
        )?,
        Some(Interpolation::Quintic) if trajectory.interpolation() == Interpolation::Cubic => {
            return Err(PacerError::Usage(format!(
                "{}: the points carry no accelerations, so the interpolation is cubic",
                args.file.display()
            )))
        }
        _ => check(trajectory, &limits, &settings)?,
    };
    if args.json {
        super::print_json(&report)?;
    } else {
        let mut out = Vec::new();
        out.push(format!(
            "{}: joint trajectory, {} joints, {} points, {} interpolation ({})",
            args.file.display(),
            report.joints,
            report.points,
            report.interpolation.name(),
            if report.passed() { "passes" } else { "FAILS" }
        ));
        let at = |w: Option<WorstAt>| w.map_or("-".to_string(), |w| format!("{:.6}", w.ratio));
        out.push(format!(
            "  worst |qdot|/vmax   at points {:.6}, between points {:.6}",
            report.velocity_at_points.ratio, report.velocity_between_points.ratio
        ));
        if let Some(b) = report.acceleration_between_points {
            out.push(format!(
                "  worst |qddot|/amax  at points {}, between points {:.6}",
                at(report.acceleration_at_points),
                b.ratio
            ));
        }
        for f in &report.failures {
            out.push(format!("  fails: {f}"));
        }
        super::emit(&(out.join("\n") + "\n"))?;
    }
    Ok(report.passed())
}

/// The limits to check against: the file's header's, `header` (none for a file without
/// pacer's header), with --vmax and --amax in place of its own where given (one value for
/// every joint, or one per joint).
fn limits(
    args: &ValidateArgs,
    joints: usize,
    header: Option<&Limits>,
) -> Result<Limits, PacerError> {
    let limits = match (&args.vmax, header) {
        (None, Some(h)) => h.clone(),
        (Some(v), h) => {
            let (start, end) = h.map_or((None, None), |h| (h.start_speed, h.end_speed));
            let limits = Limits::new(v.per_joint(joints), start, end)?;
            limits.for_joints(joints)?;
            match h.and_then(|h| h.amax.clone()) {
                Some(a) => limits.with_amax(a)?,
                None => limits,
            }
        }
        (None, None) => {
            return Err(PacerError::Usage(format!(
                "{} has no pacer header to take limits from; give --vmax (and --amax)",
                args.file.display()
            )))
        }
    };
    Ok(match &args.amax {
        Some(a) => limits.with_amax(a.per_joint(joints))?,
        None => limits,
    })
}
