//! Unpacking an `.fmu` (a zip archive) into a temporary folder.

use std::fs::File;
use std::path::Path;

use tempfile::TempDir;

use super::error::ImportError;

/// Extracts the archive at `path` into a fresh temporary folder (removed when the returned
/// `TempDir` is dropped). Entries whose names would escape the folder are rejected by the zip
/// crate's `extract`.
pub fn unpack(path: &Path, label: &str) -> Result<TempDir, ImportError> {
    let io_error = |context: String| {
        let fmu = label.to_owned();
        move |source| ImportError::Io {
            fmu,
            context,
            source,
        }
    };
    let file = File::open(path).map_err(io_error(format!("cannot open {}", path.display())))?;
    let mut archive = zip::ZipArchive::new(file).map_err(|source| ImportError::Archive {
        fmu: label.to_owned(),
        source,
    })?;
    let folder = tempfile::Builder::new()
        .prefix("srths-fmu-")
        .tempdir()
        .map_err(io_error("cannot create a temporary folder".to_owned()))?;
    archive
        .extract(folder.path())
        .map_err(|source| ImportError::Archive {
            fmu: label.to_owned(),
            source,
        })?;
    Ok(folder)
}
