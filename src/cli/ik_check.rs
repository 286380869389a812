//! `pacer ik-check`.

use clap::Args;
use pacer::kinematics::roundtrip::round_trip;
use pacer::kinematics::{IterativeSettings, PlanarArm};
use pacer::table;
use pacer::PacerError;

/// Arguments of `pacer ik-check`.
#[derive(Args, Debug)]
pub struct IkCheckArgs {
    /// Random configurations to try.
    #[arg(long, default_value_t = 1000)]
    samples: usize,
    /// Seed of the generator.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Link lengths, metres, comma-separated (3 links).
    #[arg(long, default_value = "1.5,1.5,0.5", allow_hyphen_values = true)]
    links: super::Numbers,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run(args: &IkCheckArgs) -> Result<(), PacerError> {
    let arm = PlanarArm::new(args.links.0.clone())?;
    let reports = round_trip(&arm, args.samples, args.seed, &IterativeSettings::default())?;
    if args.json {
        let text = serde_json::json!({
            "samples": args.samples,
            "seed": args.seed,
            "links": args.links.0,
            "methods": reports,
        });
        return super::emit(&format!("{text:#}\n"));
    }
    let rows: Vec<Vec<String>> = reports
        .iter()
        .map(|r| {
            vec![
                r.method.name().to_string(),
                format!("{:.2e}", r.worst_position_error),
                format!("{:.2e}", r.worst_angle_error),
                format!("{:.2e}", r.worst_joint_error),
                r.mismatches.to_string(),
                r.failures.to_string(),
                r.max_iterations.to_string(),
            ]
        })
        .collect();
    let table = table::render(
        &[
            "method",
            "pose error [m]",
            "angle error [rad]",
            "joint error [rad]",
            "q not found",
            "failed",
            "max iterations",
        ],
        &rows,
    );
    super::emit(&format!(
        "IK round trip: {} random q in [-pi, pi]^3, seed {}, links {:?}\n{table}",
        args.samples, args.seed, args.links.0
    ))
}
