//! Shared helpers of the importer's integration tests: where the packaged srths FMUs are.

use std::path::PathBuf;

/// The folder `scripts/build-fmus` writes to: `$SRTHS_FMU_DIR` if set (as in the script), else
/// `<workspace>/build/fmus`.
pub fn fmu_dir() -> PathBuf {
    std::env::var_os("SRTHS_FMU_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../build/fmus")))
}

/// The packaged FMU `name` (e.g. "srths_structure.fmu"). Panics, with what to do, if it has not
/// been built: these tests must fail rather than skip silently.
pub fn packaged_fmu(name: &str) -> PathBuf {
    let path = fmu_dir().join(name);
    assert!(
        path.is_file(),
        "{} does not exist: run `bash scripts/build-fmus` in the workspace root first (it builds \
         and packages the srths FMUs into build/fmus/, or into $SRTHS_FMU_DIR)",
        path.display()
    );
    path
}
