//! `pacer trace`.

use super::SetupArgs;
use clap::Args;
use pacer::output::write_atomic;
use pacer::solver::trajectory::PointTimes;
use pacer::solver::StrategyKind;
use pacer::study::DEFAULT_DT;
use pacer::PacerError;
use std::path::PathBuf;

/// Arguments of `pacer trace`.
#[derive(Args, Debug)]
pub struct TraceArgs {
    #[command(flatten)]
    setup: SetupArgs,
    /// Strategy (default: socp-min-time, the time optimum).
    #[arg(long)]
    strategy: Option<StrategyKind>,
    /// Time step of the trajectory points, seconds.
    #[arg(long, default_value_t = DEFAULT_DT, allow_negative_numbers = true)]
    dt: f64,
    /// Where the points fall in time: uniform (every --dt) or samples (every sample's time,
    /// where q̈ may jump, and even steps of at most --dt between them, for controllers that
    /// interpolate cubics through positions and velocities).
    #[arg(long, default_value = "uniform")]
    points: PointTimes,
    /// Output file (default: standard output).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Relative excess of a limit that the file's validation still passes (as `validate
    /// --tol`).
    #[arg(long, default_value_t = 1e-3, allow_negative_numbers = true)]
    tol: f64,
    /// Write the problem that lp-whole, socp-min-time or qp-smooth hands Clarabel to this
    /// JSON file, before it is solved (`pacer replay FILE` solves it again; Clarabel's own
    /// load_from_file reads it too).
    #[arg(long, value_name = "FILE")]
    save_solver_problem: Option<PathBuf>,
}

/// Returns whether the file may be run: `false` (exit code 1) where the strategy is executable
/// and its file fails the validation `trace` runs. The file is written either way, with the
/// validator's report in its header. The pointwise strategies' files carry their violation by
/// design (their header says so), and pass.
pub fn run(args: &TraceArgs) -> Result<bool, PacerError> {
    let mut study = args.setup.study()?;
    study.solver_problem.clone_from(&args.save_solver_problem);
    study.point_times = args.points;
    study.validation = super::validation_settings(args.tol)?;
    let runs = study.run(
        &[args
            .strategy
            .unwrap_or_else(|| args.setup.default_strategy())],
        args.dt,
    )?;
    let run = &runs[0];
    let json = run.trajectory.to_json_string()?;
    match &args.out {
        Some(file) => write_atomic(file, json.as_bytes())?,
        None => super::emit(&(json + "\n"))?,
    }
    let p = &run.profile;
    let accel = p
        .check
        .acceleration
        .map(|a| format!("; worst |qddot|/amax {}", ratio(a.ratio)))
        .unwrap_or_default();
    let header = &run.trajectory.header;
    let failed = header.validation.as_ref().is_some_and(|r| !r.passed());
    let verdict = match &header.validation {
        Some(_) if failed => "; validation FAILS (see the file's header)",
        Some(_) => "; validation passes",
        None => "",
    };
    let saved = args
        .save_solver_problem
        .as_ref()
        .map(|f| format!("; Clarabel's problem in {}", f.display()))
        .unwrap_or_default();
    eprintln!(
        "{}: duration {} s; slowest point lambda = {:.4} m, bound {} m/s (joint {}); \
         worst |qdot|/vmax {} between samples, {} at samples{accel}{verdict}{saved}",
        p.strategy,
        six_figures(p.duration),
        run.slowest.lambda,
        six_figures(run.slowest.bound),
        run.slowest.joint,
        ratio(p.check.between_samples),
        ratio(p.check.at_samples)
    );
    Ok(!(failed && header.executable))
}

/// `x` with six decimals where that shows it well (1e-3 ≤ |x| < 1e7), and to six significant
/// figures in powers of ten otherwise: a trajectory of microseconds or of years keeps its
/// digits.
fn six_figures(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-3..1e7).contains(&x.abs()) {
        format!("{x:.6}")
    } else {
        format!("{x:.5e}")
    }
}

/// A limit ratio to four decimals, in powers of ten from 1e7 on.
fn ratio(x: f64) -> String {
    if x < 1e7 {
        format!("{x:.4}")
    } else {
        format!("{x:.3e}")
    }
}

#[cfg(test)]
mod tests {
    use super::{ratio, six_figures};

    #[test]
    fn ratios_keep_four_decimals_until_they_are_huge() {
        assert_eq!(ratio(1.00005), "1.0001");
        assert_eq!(ratio(229.99942), "229.9994");
        assert_eq!(ratio(2.3e302), "2.300e302");
    }

    #[test]
    fn six_figures_switches_to_powers_of_ten_outside_the_fixed_range() {
        assert_eq!(six_figures(14.98183), "14.981830");
        assert_eq!(six_figures(0.0), "0.000000");
        assert_eq!(six_figures(1.046234e-9), "1.04623e-9");
        assert_eq!(six_figures(1.349622e10), "1.34962e10");
        assert_eq!(six_figures(f64::INFINITY), "inf");
    }
}
