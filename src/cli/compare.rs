//! `pacer compare`.

use super::SetupArgs;
use clap::Args;
use pacer::compare::{compare, render};
use pacer::PacerError;

/// Arguments of `pacer compare`.
#[derive(Args, Debug)]
pub struct CompareArgs {
    #[command(flatten)]
    setup: SetupArgs,
    /// Pose each grid's problem and solve each strategy K times, and report the median wall
    /// times (a single run pays for first use)
    #[arg(long, value_name = "K", default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..))]
    repeat: u32,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run(args: &CompareArgs) -> Result<(), PacerError> {
    let mut study = args.setup.study_any_samples()?;
    let grids = args.setup.sample_list().unwrap_or_else(|| vec![1000]);
    study.samples = None;
    let rows = compare(&study, &grids, args.repeat as usize)?;
    if args.json {
        super::print_json(&rows)?;
    } else {
        super::emit(&render(&rows))?;
    }
    Ok(())
}
