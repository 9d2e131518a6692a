//! Shared helpers of the campaign tests: a test folder with its own temporary folder, the
//! binary run on it, the outcome checks, and a campaign spec of a session.
#![allow(dead_code)]

use srths::Session;
use srths::campaign::CampaignSpec;
use srths::fmu_backend::default_fmu_dir;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

/// A test's folder, with a private temporary folder for the FMUs' unpack folders (a killed
/// process leaves its own behind).
pub struct Env {
    dir: tempfile::TempDir,
}

impl Env {
    pub fn new() -> Env {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("tmp")).unwrap();
        Env { dir }
    }

    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    /// `srths ARGS` (stdout and stderr piped).
    pub fn srths(&self, args: &[&str]) -> Command {
        let mut c = Command::new(env!("CARGO_BIN_EXE_srths"));
        c.args(args)
            .env("TMPDIR", self.path("tmp"))
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped());
        c
    }

    /// `srths campaign ARGS --out OUT --fmu-dir FMUS`.
    pub fn campaign(&self, args: &[&str], out: &Path, fmus: &Path) -> Command {
        let mut c = self.srths(&["campaign"]);
        c.args(args)
            .arg("--out")
            .arg(out)
            .arg("--fmu-dir")
            .arg(fmus);
        c
    }

    /// `srths campaign ARGS --out OUT` with the built FMUs.
    pub fn campaign_built(&self, args: &[&str], out: &Path) -> Command {
        self.campaign(args, out, &default_fmu_dir())
    }
}

/// The status and output of a finished command, for a message.
pub fn describe(o: &Output) -> String {
    format!(
        "{}\nstdout:\n{}\nstderr:\n{}",
        o.status,
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// Runs `c`, which must succeed; its stdout.
pub fn ok(c: &mut Command) -> String {
    let o = c.output().unwrap();
    assert!(
        o.status.success(),
        "{c:?} failed (these tests need the FMUs: run `bash scripts/build-fmus` first): {}",
        describe(&o)
    );
    String::from_utf8(o.stdout).unwrap()
}

/// Runs `c`, which must fail with exit code 1; its stderr.
pub fn fails(c: &mut Command) -> String {
    let o = c.output().unwrap();
    assert_eq!(o.status.code(), Some(1), "{c:?}: {}", describe(&o));
    String::from_utf8(o.stderr).unwrap()
}

/// Complete data rows of a results file (0 if it does not exist).
pub fn data_rows(path: &Path) -> usize {
    std::fs::read_to_string(path)
        .map(|t| t.matches('\n').count().saturating_sub(1))
        .unwrap_or(0)
}

/// The campaign of session `s` over `design` on `workers` workers, unsharded, no progress bar.
pub fn spec(s: &Session, design: Vec<Vec<f64>>, workers: usize) -> CampaignSpec<'_> {
    CampaignSpec {
        workers,
        ..CampaignSpec::new(&s.system, &s.record, s.backend.as_ref(), design).unwrap()
    }
}
