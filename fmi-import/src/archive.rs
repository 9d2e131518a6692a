//! Unpacking an `.fmu` (a zip archive) into a temporary folder.

use std::fs::File;
use std::io::{Read, Write};
use std::os::unix::fs::OpenOptionsExt;
use std::path::{Component, Path, PathBuf};

use tempfile::TempDir;
use zip::result::ZipError;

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

/// Most bytes unpacked from one FMU archive, all entries together: 1 GiB. Counted on the bytes
/// actually decompressed, never on the sizes the archive declares.
pub const MAX_UNPACKED_BYTES: u64 = 1 << 30;
/// Most entries (files and folders) in one FMU archive: 10,000.
pub const MAX_ENTRIES: usize = 10_000;
/// Largest `modelDescription.xml` read from an FMU archive: 16 MiB.
pub const MAX_MODEL_DESCRIPTION_BYTES: u64 = 16 << 20;

/// The caps on what is unpacked from one FMU archive, an untrusted file (see
/// `docs/security.md`). [`ArchiveLimits::DEFAULT`] holds the constants above.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ArchiveLimits {
    /// Most bytes unpacked from all entries together (bytes).
    pub max_unpacked_bytes: u64,
    /// Most entries (files and folders).
    pub max_entries: usize,
    /// Largest `modelDescription.xml` (bytes).
    pub max_model_description_bytes: u64,
}

impl ArchiveLimits {
    /// [`MAX_UNPACKED_BYTES`], [`MAX_ENTRIES`] and [`MAX_MODEL_DESCRIPTION_BYTES`].
    pub const DEFAULT: ArchiveLimits = ArchiveLimits {
        max_unpacked_bytes: MAX_UNPACKED_BYTES,
        max_entries: MAX_ENTRIES,
        max_model_description_bytes: MAX_MODEL_DESCRIPTION_BYTES,
    };
}

impl Default for ArchiveLimits {
    fn default() -> Self {
        ArchiveLimits::DEFAULT
    }
}

/// The name of the model description, at the top of the archive.
pub const MODEL_DESCRIPTION: &str = "modelDescription.xml";

/// Opens `path` for reading without following a symbolic link in its last component (the
/// unpack folder holds no links: [`unpack`] never makes one) and without blocking on a FIFO, and
/// checks that it is a regular file.
pub fn open_regular(path: &Path) -> std::io::Result<File> {
    let file = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK | libc::O_CLOEXEC)
        .open(path)?;
    if file.metadata()?.is_file() {
        Ok(file)
    } else {
        Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a regular file",
        ))
    }
}

/// What an archive entry is, from its name and its Unix mode.
enum Kind {
    File { executable: bool },
    Folder,
}

/// The suffix of every refused entry type.
const ONLY_FILES: &str = "an FMU archive may hold only regular files and folders";

/// An archive error: an I/O error stays one (a full disk is not a broken archive).
fn zip_error(fmu: &str, context: String, error: ZipError) -> ImportError {
    match error {
        ZipError::Io(source) => ImportError::Io {
            fmu: fmu.to_owned(),
            context,
            source,
        },
        source => ImportError::Archive {
            fmu: fmu.to_owned(),
            source,
        },
    }
}

fn refused(fmu: &str, message: String) -> ImportError {
    ImportError::Refused {
        fmu: fmu.to_owned(),
        message,
    }
}

fn io_error(fmu: &str, context: String) -> impl FnOnce(std::io::Error) -> ImportError {
    let fmu = fmu.to_owned();
    move |source| ImportError::Io {
        fmu,
        context,
        source,
    }
}

/// The kind of entry `name` with Unix mode `mode` (None: the archive records none), or why it is
/// refused.
fn kind(name: &str, mode: Option<u32>) -> Result<Kind, String> {
    let folder_name = name.ends_with('/');
    let what = match mode.map(|m| m & libc::S_IFMT) {
        None | Some(0) | Some(libc::S_IFREG) if folder_name => return Ok(Kind::Folder),
        None | Some(0) => return Ok(Kind::File { executable: false }),
        Some(libc::S_IFREG) => {
            return Ok(Kind::File {
                executable: mode.is_some_and(|m| m & 0o111 != 0),
            });
        }
        Some(libc::S_IFDIR) if folder_name => return Ok(Kind::Folder),
        Some(libc::S_IFDIR) => {
            return Err(format!(
                "archive entry {name:?} is marked as a folder but its name does not end in \"/\""
            ));
        }
        Some(libc::S_IFLNK) => "a symbolic link",
        Some(libc::S_IFCHR) => "a character device",
        Some(libc::S_IFBLK) => "a block device",
        Some(libc::S_IFIFO) => "a FIFO",
        Some(libc::S_IFSOCK) => "a socket",
        Some(_) => {
            return Err(format!(
                "archive entry {name:?} has an unknown file type (mode {:#o}); {ONLY_FILES}",
                mode.unwrap_or(0)
            ));
        }
    };
    Err(format!("archive entry {name:?} is {what}; {ONLY_FILES}"))
}

/// The entry's path inside the unpack folder, `..` and `.` resolved; None if it leaves the
/// folder (absolute, or `..` past the top).
fn relative_path(name: &str) -> Option<PathBuf> {
    if name.contains('\0') {
        return None;
    }
    let mut path = PathBuf::new();
    for component in Path::new(name).components() {
        match component {
            Component::Normal(part) => path.push(part),
            Component::ParentDir => {
                if !path.pop() {
                    return None;
                }
            }
            Component::CurDir => {}
            Component::RootDir | Component::Prefix(_) => return None,
        }
    }
    Some(path)
}

/// Unpacks the archive at `path` into a fresh temporary folder (removed when the returned
/// `TempDir` is dropped), named after this process so that a later run can remove it if this
/// process is killed (see `remove_stale_folders`).
///
/// The archive is untrusted: only regular files and folders are unpacked (a link, device, FIFO
/// or socket entry is refused, so the folder never holds a link), no entry may leave the folder,
/// and the caps of `limits` hold on the bytes actually decompressed (declared sizes are never
/// trusted, nor used to size a buffer). `label` names the FMU in errors.
pub fn unpack(path: &Path, label: &str, limits: &ArchiveLimits) -> Result<TempDir, ImportError> {
    let file =
        File::open(path).map_err(io_error(label, format!("cannot open {}", path.display())))?;
    let mut archive = zip::ZipArchive::new(file)
        .map_err(|e| zip_error(label, format!("cannot read {}", path.display()), e))?;
    if archive.len() > limits.max_entries {
        return Err(refused(
            label,
            format!(
                "the archive has {} entries, more than the cap of {} (see docs/security.md)",
                archive.len(),
                limits.max_entries
            ),
        ));
    }
    remove_stale_folders(&std::env::temp_dir());
    let folder = tempfile::Builder::new()
        .prefix(&format!("{PREFIX}{}-", std::process::id()))
        .tempdir()
        .map_err(io_error(
            label,
            "cannot create a temporary folder".to_owned(),
        ))?;
    let mut buffer = vec![0u8; 64 << 10];
    let mut unpacked = 0u64;
    for index in 0..archive.len() {
        let name = archive.name_for_index(index).unwrap_or_default().to_owned();
        let mut entry = archive
            .by_index(index)
            .map_err(|e| zip_error(label, format!("cannot read archive entry {name:?}"), e))?;
        let kind = kind(&name, entry.unix_mode()).map_err(|m| refused(label, m))?;
        let relative = relative_path(&name).ok_or_else(|| {
            refused(
                label,
                format!(
                    "archive entry {name:?}: the path leaves the FMU's folder (absolute, or \"..\" \
                     past the top)"
                ),
            )
        })?;
        let target = folder.path().join(&relative);
        let executable = match kind {
            Kind::Folder => {
                let mut byte = [0u8; 1];
                let holds_data = entry.read(&mut byte).map_err(io_error(
                    label,
                    format!("cannot read archive entry {name:?}"),
                ))? > 0;
                if holds_data {
                    return Err(refused(
                        label,
                        format!(
                            "archive entry {name:?} is a folder (its name ends in \"/\") but holds \
                             data"
                        ),
                    ));
                }
                std::fs::create_dir_all(&target).map_err(io_error(
                    label,
                    format!("cannot create {}", target.display()),
                ))?;
                continue;
            }
            Kind::File { .. } if relative.as_os_str().is_empty() => {
                return Err(refused(
                    label,
                    format!("archive entry {name:?}: a file without a name"),
                ));
            }
            Kind::File { executable } => executable,
        };
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent).map_err(io_error(
                label,
                format!("cannot create {}", parent.display()),
            ))?;
        }
        let mut out = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .mode(if executable { 0o755 } else { 0o644 })
            .custom_flags(libc::O_NOFOLLOW | libc::O_CLOEXEC)
            .open(&target)
            .map_err(|source| {
                if source.kind() == std::io::ErrorKind::AlreadyExists {
                    refused(
                        label,
                        format!("archive entry {name:?}: a file or folder of that name exists"),
                    )
                } else {
                    io_error(label, format!("cannot create {}", target.display()))(source)
                }
            })?;
        let left = limits.max_unpacked_bytes - unpacked;
        let (cap, cap_message) = if relative == Path::new(MODEL_DESCRIPTION)
            && limits.max_model_description_bytes < left
        {
            (
                limits.max_model_description_bytes,
                format!(
                    "larger than the cap of {} bytes on {MODEL_DESCRIPTION} (see docs/security.md)",
                    limits.max_model_description_bytes
                ),
            )
        } else {
            (
                left,
                format!(
                    "the archive unpacks to more than the cap of {} bytes (see docs/security.md)",
                    limits.max_unpacked_bytes
                ),
            )
        };
        let mut written = 0u64;
        loop {
            let n = match entry.read(&mut buffer) {
                Ok(0) => break,
                Ok(n) => n,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                Err(e) => {
                    return Err(io_error(
                        label,
                        format!("cannot read archive entry {name:?}"),
                    )(e));
                }
            };
            written += n as u64;
            if written > cap {
                return Err(refused(
                    label,
                    format!("archive entry {name:?}: {cap_message}"),
                ));
            }
            out.write_all(&buffer[..n]).map_err(io_error(
                label,
                format!("cannot write {}", target.display()),
            ))?;
        }
        unpacked += written;
    }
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
