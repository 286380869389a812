//! `pacer trace`.

use super::SetupArgs;
use clap::Args;
use pacer::output::write_atomic;
use pacer::solver::StrategyKind;
use pacer::study::DEFAULT_DT;
use pacer::PacerError;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `pacer trace`.
#[derive(Args, Debug)]
pub struct TraceArgs {
    #[command(flatten)]
    setup: SetupArgs,
    /// Strategy (default: lp-whole, or socp-min-time when --amax is given).
    #[arg(long)]
    strategy: Option<StrategyKind>,
    /// Time step of the trajectory points, seconds.
    #[arg(long, default_value_t = DEFAULT_DT)]
    dt: f64,
    /// Output file (default: standard output).
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn run(args: &TraceArgs) -> Result<(), PacerError> {
    let study = args.setup.study()?;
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
        None => {
            let mut out = std::io::stdout().lock();
            out.write_all(json.as_bytes())
                .and_then(|()| out.write_all(b"\n"))
                .map_err(|e| PacerError::Io {
                    path: "standard output".into(),
                    message: e.to_string(),
                })?;
        }
    }
    let p = &run.profile;
    let accel = p
        .check
        .acceleration
        .map(|a| format!("; worst |qddot|/amax {:.4}", a.ratio))
        .unwrap_or_default();
    let verdict = match &run.trajectory.header.validation {
        Some(r) if r.passed() => "; validation passes",
        Some(_) => "; validation FAILS (see the file's header)",
        None => "",
    };
    eprintln!(
        "{}: duration {:.6} s; slowest point lambda = {:.4} m, bound {:.6} m/s (joint {}); \
         worst |qdot|/vmax {:.4} between samples, {:.4} at samples{accel}{verdict}",
        p.strategy,
        p.duration,
        run.slowest.lambda,
        run.slowest.bound,
        run.slowest.joint,
        p.check.between_samples,
        p.check.at_samples
    );
    Ok(())
}
