//! Writing files whole or not at all.

use crate::error::PacerError;
use std::io::Write;
use std::path::Path;

/// Writes `contents` to `path` through a temporary file in the same folder and a rename, so a
/// reader never sees a half-written file and a failed write leaves any earlier file intact.
///
/// # Errors
/// [`PacerError::Io`] naming the file.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), PacerError> {
    let io = |e: std::io::Error| PacerError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .ok_or_else(|| io(std::io::Error::other("not a file name")))?;
    let tmp = dir.join(format!(
        ".{}.tmp-{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(contents)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        // Best effort: the temporary may not exist if creating it failed.
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io)
}

/// Reads a whole text file.
///
/// # Errors
/// [`PacerError::Io`] naming the file.
pub fn read_text(path: &Path) -> Result<String, PacerError> {
    std::fs::read_to_string(path).map_err(|e| PacerError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_whole_files_and_reports_bad_folders() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("a.json");
        write_atomic(&file, b"first").unwrap();
        write_atomic(&file, b"second").unwrap();
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "second");
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "no temporaries left"
        );
        let bad = dir.path().join("missing").join("b.json");
        assert!(matches!(
            write_atomic(&bad, b"x"),
            Err(PacerError::Io { .. })
        ));
    }
}
