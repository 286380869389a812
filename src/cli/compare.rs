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
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run(args: &CompareArgs) -> Result<(), PacerError> {
    let mut study = args.setup.study_any_samples()?;
    let grids = args.setup.sample_list().unwrap_or_else(|| vec![1000]);
    study.samples = None;
    let rows = compare(&study, &grids)?;
    if args.json {
        super::print_json(&rows)?;
    } else {
        super::emit(&render(&rows))?;
    }
    Ok(())
}
