//! Any bytes as a trajectory file: reading it and validating it against its own limits must
//! return errors or a report, never panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pacer::solver::trajectory::TrajectoryFile;
use pacer::solver::validate::{validate, ValidateSettings};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(file) = TrajectoryFile::from_json_str(text) else {
        return;
    };
    let limits = file.header.limits.clone();
    let _ = validate(&file, None, &limits, &ValidateSettings::default());
});
