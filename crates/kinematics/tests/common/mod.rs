//! What the tests of this crate share: the shipped S-letter path, and generated ones.

use pacer_geometry::PathPoints;

/// The project's `data/s_letter_path.json`.
pub fn s_letter() -> PathPoints {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/s_letter_path.json"
    ))
    .expect("shipped data");
    PathPoints::from_json_str(&text).expect("valid path")
}

/// The points of a `--path-gen` specification (`line:…`, `arc:…`, `sine:…`).
pub fn generated(spec: &str) -> PathPoints {
    spec.parse::<pacer_geometry::PathGen>()
        .expect("valid generator")
        .points()
        .expect("valid points")
}
