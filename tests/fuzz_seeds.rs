//! The fuzz targets' seeds (`fuzz/seeds/`) through the same readers and steps as the targets
//! (`fuzz/fuzz_targets/`): every seed must read cleanly, so the targets start from valid files.
//! An input a fuzzer crashes on becomes a named test here, replaying it through its reader.
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use pacer::geometry::{PathPoints, Side, SmoothPath};
use pacer::kinematics::{ArmFile, Branch, JointPath, PlanarArm};
use pacer::solver::trajectory::TrajectoryFile;
use pacer::solver::validate::{validate, ValidateSettings};
use std::path::{Path, PathBuf};

/// The files of one folder (none when it does not exist), sorted.
fn files(dir: &Path) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    out.sort();
    out
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The path target: read, trace by both representations. `Ok` when the file reads.
fn path_reader(text: &str) -> Result<(), String> {
    let points = PathPoints::from_json_str(text).map_err(|e| e.to_string())?;
    let arm = PlanarArm::course_arm();
    let _ = JointPath::discrete(&arm, &points, None, Side::Right, Branch::ElbowUp);
    if let Ok(curve) = SmoothPath::fit(&points) {
        let span = curve.course_span();
        let _ = JointPath::smooth(&arm, curve, span, 64, Side::Left, Branch::ElbowDown);
    }
    Ok(())
}

/// The arm target: read, FK and Jacobian at a configuration.
fn arm_reader(text: &str) -> Result<(), String> {
    let file = ArmFile::from_json_str(text).map_err(|e| e.to_string())?;
    let q = vec![0.3; file.arm.joints()];
    file.arm.forward(&q).map_err(|e| e.to_string())?;
    file.arm.jacobian(&q).map_err(|e| e.to_string())?;
    Ok(())
}

/// The trajectory target: read and validate against the file's own limits.
fn trajectory_reader(text: &str) -> Result<(), String> {
    let file = TrajectoryFile::from_json_str(text).map_err(|e| e.to_string())?;
    let limits = file.header.limits.clone();
    validate(&file, None, &limits, &ValidateSettings::default()).map_err(|e| e.to_string())?;
    Ok(())
}

type Reader = fn(&str) -> Result<(), String>;

const TARGETS: [(&str, Reader); 3] = [
    ("path_reader", path_reader),
    ("arm_reader", arm_reader),
    ("trajectory_reader", trajectory_reader),
];

#[test]
fn fuzz_seeds_read_cleanly() {
    for (target, reader) in TARGETS {
        let seeds = files(&root().join("fuzz/seeds").join(target));
        assert!(!seeds.is_empty(), "{target} has no seeds");
        for seed in seeds {
            let text = std::fs::read_to_string(&seed).unwrap();
            assert_eq!(reader(&text), Ok(()), "{}", seed.display());
        }
    }
}
