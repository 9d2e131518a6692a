//! The files of a campaign folder: the lock that keeps a second writer out, and atomic
//! replacement through a temporary file of a recognisable name (`.NAME.PID.tmp` beside the
//! file), which the next start of whoever owns the file removes if a kill left it behind.

use anyhow::{Context, Result, bail};
use std::fs::{File, OpenOptions, TryLockError};
use std::io::{BufWriter, Read, Write};
use std::path::{Path, PathBuf};

/// The folder of `path` (`.` for a bare file name).
fn folder(path: &Path) -> &Path {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

fn file_name(path: &Path) -> String {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// The temporary file this process writes `path` through: `.NAME.PID.tmp` in its folder.
pub fn temp_path(path: &Path) -> PathBuf {
    folder(path).join(format!(".{}.{}.tmp", file_name(path), std::process::id()))
}

/// Replaces `path` atomically by what `write` writes: into its temporary file (created anew,
/// never through an existing file or link, with the default mode, 0666 less the umask, as
/// `path` had while a campaign wrote it), synced, renamed over `path`; then the folder is
/// synced. On an error the temporary file is removed.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> Result<()>,
) -> Result<()> {
    let tmp = temp_path(path);
    let result = (|| -> Result<()> {
        match std::fs::remove_file(&tmp) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(e.into()),
            _ => {}
        }
        let file = OpenOptions::new().write(true).create_new(true).open(&tmp)?;
        let mut w = BufWriter::new(file);
        write(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        std::fs::rename(&tmp, path)?;
        Ok(())
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(e).with_context(|| format!("cannot write {}", path.display()));
    }
    if let Ok(d) = File::open(folder(path)) {
        // Best effort: the rename is durable once the folder is synced.
        let _ = d.sync_all();
    }
    Ok(())
}

/// Removes the temporary files (`.NAME.*.tmp`) that killed writes of `paths` left. Only for
/// files the caller owns (it holds their lock).
pub fn remove_stray_temps(paths: &[&Path]) -> Result<()> {
    for path in paths {
        let prefix = format!(".{}.", file_name(path));
        let Ok(entries) = std::fs::read_dir(folder(path)) else {
            continue;
        };
        for e in entries {
            let e = e?;
            let name = e.file_name().to_string_lossy().into_owned();
            if name.starts_with(&prefix) && name.ends_with(".tmp") {
                std::fs::remove_file(e.path())
                    .with_context(|| format!("cannot remove {}", e.path().display()))?;
            }
        }
    }
    Ok(())
}

/// An exclusive lock on a lock file (flock, released when dropped or when the process ends,
/// however it ends), with the holder's pid written in the file for the message of the next
/// writer.
#[derive(Debug)]
pub struct Lock {
    file: Option<File>,
}

/// How long a held lock is retried before [`Lock::take`] refuses (a real second writer holds it
/// for its whole campaign).
const LOCK_WAIT: std::time::Duration = std::time::Duration::from_secs(2);

impl Lock {
    /// Takes the lock `path` for writing `what` (e.g. `campaign folder X`), or refuses naming
    /// the pid of the process that holds it. A file system without locks gives a warning and
    /// no protection.
    pub fn take(path: &Path, what: &str) -> Result<Lock> {
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)
            .with_context(|| format!("cannot open the lock file {}", path.display()))?;
        // A process forked by another thread of this one and not yet exec'd shares the open
        // file description of a lock just released (the fd is close-on-exec, so only until its
        // exec): a held lock is retried for up to LOCK_WAIT before it counts as another writer's.
        let start = std::time::Instant::now();
        let mut attempt = file.try_lock();
        while matches!(attempt, Err(TryLockError::WouldBlock)) && start.elapsed() < LOCK_WAIT {
            std::thread::sleep(std::time::Duration::from_millis(10));
            attempt = file.try_lock();
        }
        match attempt {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                let mut pid = String::new();
                let _ = file.read_to_string(&mut pid);
                let holder = match pid.trim() {
                    "" => "another srths process".to_string(),
                    p => format!("another srths process (pid {p})"),
                };
                bail!(
                    "{what} is in use: {holder} is writing to it (it holds {}); wait until it ends or stop it, then rerun",
                    path.display()
                );
            }
            Err(TryLockError::Error(e)) => {
                log::warn!(
                    "cannot lock {} ({e}): nothing keeps a second srths from writing {what} at the same time",
                    path.display()
                );
                return Ok(Lock { file: None });
            }
        }
        file.set_len(0)?;
        file.write_all(format!("{}\n", std::process::id()).as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))?;
        Ok(Lock { file: Some(file) })
    }
}

impl Drop for Lock {
    fn drop(&mut self) {
        if let Some(f) = &self.file {
            // The pid of a process that no longer holds the lock would mislead the next one.
            let _ = f.set_len(0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_lock_is_refused_naming_the_pid_and_atomic_writes_leave_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("campaign.lock");
        let held = Lock::take(&p, "campaign folder X").unwrap();
        let e = Lock::take(&p, "campaign folder X").unwrap_err().to_string();
        assert!(
            e.contains("campaign folder X is in use")
                && e.contains(&format!("pid {}", std::process::id())),
            "{e}"
        );
        drop(held);
        Lock::take(&p, "campaign folder X").unwrap();

        let f = dir.path().join("a.json");
        std::fs::write(dir.path().join(".a.json.1.tmp"), "{").unwrap();
        write_atomically(&f, |w| Ok(w.write_all(b"{}\n")?)).unwrap();
        assert!(
            temp_path(&f)
                .file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with(".a.json.")
        );
        remove_stray_temps(&[&f]).unwrap();
        let mut names: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, ["a.json", "campaign.lock"]);
        // A failed write removes its temporary file and keeps the old content.
        let e = write_atomically(&f, |_| bail!("disk full")).unwrap_err();
        assert!(format!("{e:#}").contains("disk full"));
        assert_eq!(std::fs::read_to_string(&f).unwrap(), "{}\n");
        assert!(!temp_path(&f).exists());
    }
}
