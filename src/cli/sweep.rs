//! `pacer sweep`.

use super::SetupArgs;
use clap::Args;
use pacer::figures::{sweep_figure, SweepFigure};
use pacer::output::write_atomic;
use pacer::solver::StrategyKind;
use pacer::sweep::{csv, render, sweep, Offsets, Steps};
use pacer::PacerError;
use std::io::{IsTerminal, Write};
use std::path::PathBuf;

/// Arguments of `pacer sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    #[command(flatten)]
    setup: SetupArgs,
    /// Link scales A:B:K: K factors from A to B on every link (default 1:1:1).
    #[arg(long, value_name = "A:B:K", allow_hyphen_values = true)]
    scale_links: Option<Steps>,
    /// Path offsets DX,DY:DX,DY:K: K offsets (metres) between the two, relative to the base.
    #[arg(long, value_name = "DX,DY:DX,DY:K", allow_hyphen_values = true)]
    offset: Option<Offsets>,
    /// Strategy for the duration column.
    #[arg(long, default_value = "reachability")]
    strategy: StrategyKind,
    /// Print JSON instead of a table.
    #[arg(long, conflicts_with = "csv")]
    json: bool,
    /// Print CSV instead of a table.
    #[arg(long)]
    csv: bool,
    /// Also write sweep-duration.svg and sweep-bound.svg into this folder.
    #[arg(long, value_name = "DIR")]
    plots: Option<PathBuf>,
}

pub fn run(args: &SweepArgs) -> Result<(), PacerError> {
    let study = args.setup.study()?;
    let scales = args.scale_links.clone().map_or(vec![1.0], |s| s.0);
    let offsets = args.offset.clone().map_or(vec![[0.0, 0.0]], |o| o.0);
    // Progress on stderr: one line, rewritten in place on a terminal; elsewhere (a log file,
    // a pipe) only the last count, on a line of its own.
    let terminal = std::io::stderr().is_terminal();
    let progress = |done: usize, total: usize| {
        let mut err = std::io::stderr().lock();
        if terminal {
            let _ = write!(err, "\rsweep: {done}/{total} configurations");
        }
        if done == total {
            let _ = if terminal {
                writeln!(err)
            } else {
                writeln!(err, "sweep: {total} configurations")
            };
        }
    };
    let rows = sweep(&study, &scales, &offsets, args.strategy, &progress)?;
    if let Some(dir) = &args.plots {
        std::fs::create_dir_all(dir).map_err(|e| PacerError::Io {
            path: dir.display().to_string(),
            message: e.to_string(),
        })?;
        for which in SweepFigure::ALL {
            let file = dir.join(format!("{}.svg", which.name()));
            write_atomic(&file, sweep_figure(&rows, which).to_svg().as_bytes())?;
            eprintln!("wrote {}", file.display());
        }
    }
    if args.json {
        super::print_json(&rows)?;
    } else if args.csv {
        super::emit(&csv(&rows))?;
    } else {
        super::emit(&render(&rows))?;
    }
    Ok(())
}
