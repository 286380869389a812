//! `pacer plot`.

use super::SetupArgs;
use clap::Args;
use pacer::figures::{draw, FigureKind};
use pacer::output::write_atomic;
use pacer::solver::StrategyKind;
use pacer::PacerError;
use std::path::PathBuf;

/// Arguments of `pacer plot`.
#[derive(Args, Debug)]
pub struct PlotArgs {
    /// Figure: zero-configuration, ik-solutions, path, poses, tip, profiles, joint-angles,
    /// joint-velocities or joint-accelerations.
    kind: FigureKind,
    #[command(flatten)]
    setup: SetupArgs,
    /// Strategy whose trajectory the joint-angles, -velocities and -accelerations figures show
    /// (default: socp-min-time, the time optimum).
    #[arg(long)]
    strategy: Option<StrategyKind>,
    /// Output SVG file (default: KIND.svg).
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn run(args: &PlotArgs) -> Result<(), PacerError> {
    let study = args.setup.study()?;
    let svg = draw(
        &study,
        args.kind,
        args.strategy
            .unwrap_or_else(|| args.setup.default_strategy()),
    )?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{}.svg", args.kind.name())));
    write_atomic(&out, svg.as_bytes())?;
    eprintln!("wrote {}", out.display());
    Ok(())
}
