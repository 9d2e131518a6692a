//! Unpacking an `.fmu` (a zip archive) into a temporary folder.

use std::fs::File;
use std::path::Path;

use tempfile::TempDir;

use super::error::ImportError;

/// Name prefix of the unpack folders; the owning process id follows, then a random part.
const PREFIX: &str = "srths-fmu-";

/// Whether process `pid` no longer exists (kill(pid, 0) fails with ESRCH). A live process of
/// another user answers EPERM and counts as alive.
fn process_is_gone(pid: i32) -> bool {
    // SAFETY: signal 0 only checks that the process exists; nothing is sent.
    let rc = unsafe { libc::kill(pid, 0) };
    rc != 0 && std::io::Error::last_os_error().raw_os_error() == Some(libc::ESRCH)
}

/// Removes the unpack folders in `dir` left behind by processes that no longer run (a master
/// killed with SIGKILL cannot remove its own). Folders of live processes, and anything not
/// named `srths-fmu-<pid>-...`, are left alone; failures are ignored (the folder may belong to
/// another user).
pub fn remove_stale_folders(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(rest) = name.to_str().and_then(|n| n.strip_prefix(PREFIX)) else {
            continue;
        };
        let Some(pid) = rest.split('-').next().and_then(|p| p.parse::<i32>().ok()) else {
            continue;
        };
        if pid > 0 && process_is_gone(pid) && entry.file_type().is_ok_and(|t| t.is_dir()) {
            let _ = std::fs::remove_dir_all(entry.path());
        }
    }
}

/// Extracts the archive at `path` into a fresh temporary folder (removed when the returned
/// `TempDir` is dropped), named after this process so that a later run can remove it if this
/// process is killed (see [`remove_stale_folders`]). Entries whose names would escape the
/// folder are rejected by the zip crate's `extract`.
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
    remove_stale_folders(&std::env::temp_dir());
    let folder = tempfile::Builder::new()
        .prefix(&format!("{PREFIX}{}-", std::process::id()))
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_folders_of_finished_processes_are_removed() {
        let dir = tempfile::tempdir().unwrap();
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let dead = child.id();
        child.wait().unwrap();
        let own = std::process::id();
        let stale = dir.path().join(format!("{PREFIX}{dead}-abc"));
        let live = dir.path().join(format!("{PREFIX}{own}-abc"));
        let other = dir.path().join("srths-fmu-notapid");
        let unrelated = dir.path().join(format!("other-{dead}-abc"));
        for d in [&stale, &live, &other, &unrelated] {
            std::fs::create_dir_all(d.join("binaries")).unwrap();
        }
        remove_stale_folders(dir.path());
        assert!(!stale.exists(), "the dead process's folder stays");
        assert!(live.exists() && other.exists() && unrelated.exists());
    }
}
