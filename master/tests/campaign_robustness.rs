//! Hostile and careless use of campaigns (issue 12, items 4, 5, 6, 7, 10, 14, 16, 17): a
//! failure to build the units stops the campaign and records nothing; a second writer of a
//! campaign folder is refused naming the first one's pid, and rows are appended with O_APPEND;
//! rows read back on resume (and by merge) are validated and checked against the row digests
//! recorded as the campaign went; absurd sample counts are refused naming --samples; a
//! non-finite QoI is a failed run; a resume refusal lists the keys that differ; no stray
//! temporary file survives; finished files keep the mode they had while running. Needs the
//! FMUs: `bash scripts/build-fmus` (or `$SRTHS_FMU_DIR`).

mod campaign_common;
use campaign_common::{Env, data_rows, fails, ok};
use srths::backend::{Backend, UnitFactory};
use srths::campaign::{CampaignSpec, run_campaign};
use srths::fmu_backend::default_fmu_dir;
use srths::importer::ModelDescription;
use srths::study::Study;
use srths::substructure::Substructure;
use srths::system::Assignment;
use srths::{BackendKind, Session};
use std::os::unix::fs::PermissionsExt;
use std::path::Path;
use std::process::Stdio;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// A tiny campaign: 3 samples of 1 s of the record (+ 0.1 s of tail).
const TINY: [&str; 7] = [
    "--samples",
    "3",
    "--duration",
    "1",
    "--tail",
    "0.1",
    "--quiet",
];

/// The paper's study on 1 s of the record plus 0.1 s of tail, 4 samples, through the FMUs.
fn session() -> Session {
    let mut study = Study::default_study(&default_fmu_dir()).unwrap();
    study
        .apply_sets(&["excitation.duration=1".into(), "excitation.tail=0.1".into()])
        .unwrap();
    study.campaign.as_mut().unwrap().samples = 4;
    Session::open(study, BackendKind::Fmu).unwrap_or_else(|e| {
        panic!("{e:#}\n(these tests need the FMUs: run `bash scripts/build-fmus` first)")
    })
}

fn spec(s: &Session, workers: usize, retry_failed: bool) -> CampaignSpec<'_> {
    let design = srths::campaign::design::design(s.system.study.campaign.as_ref().unwrap());
    CampaignSpec {
        retry_failed,
        ..campaign_common::spec(s, design, workers)
    }
}

/// A back end over `inner` whose first `no_factories` factories cannot be made (as with the
/// temporary folder full) and whose first `failing_builds` unit builds fail (a transient
/// failure of one run).
struct Faulty<'a> {
    inner: &'a dyn Backend,
    no_factories: AtomicUsize,
    failing_builds: &'static AtomicUsize,
}

struct FaultyFactory {
    inner: Box<dyn UnitFactory>,
    failing_builds: &'static AtomicUsize,
}

fn take(n: &AtomicUsize) -> bool {
    n.fetch_update(Ordering::SeqCst, Ordering::SeqCst, |v| v.checked_sub(1))
        .is_ok()
}

impl UnitFactory for FaultyFactory {
    fn build(&mut self, params: &[Assignment]) -> anyhow::Result<Vec<Box<dyn Substructure>>> {
        if take(self.failing_builds) {
            anyhow::bail!("the licence server did not answer");
        }
        self.inner.build(params)
    }
}

impl Backend for Faulty<'_> {
    fn describe(&self) -> serde_json::Value {
        self.inner.describe()
    }
    fn model_description(&self, unit: &str) -> Option<&ModelDescription> {
        self.inner.model_description(unit)
    }
    fn factory(&self) -> anyhow::Result<Box<dyn UnitFactory>> {
        if take(&self.no_factories) {
            anyhow::bail!(
                "cannot unpack srths_structure.fmu: No space left on device (os error 28)"
            );
        }
        Ok(Box::new(FaultyFactory {
            inner: self.inner.factory()?,
            failing_builds: self.failing_builds,
        }))
    }
}

/// Regression (item 4): with the temporary folder full every sample was recorded `failed`,
/// the campaign reported `0 ok, 4 failed` and succeeded, and a resume never retried them.
#[test]
fn a_setup_failure_stops_the_campaign_and_records_nothing() {
    static NONE: AtomicUsize = AtomicUsize::new(0);
    let s = session();
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("results.csv");
    // Every worker without units.
    let faulty = Faulty {
        inner: s.backend.as_ref(),
        no_factories: AtomicUsize::new(usize::MAX),
        failing_builds: &NONE,
    };
    let e = run_campaign(&faulty, &spec(&s, 2, false), dir.path()).unwrap_err();
    let e = format!("{e:#}");
    assert!(
        e.contains("No space left on device") && e.contains("units"),
        "{e}"
    );
    assert_eq!(data_rows(&csv), 0, "a setup failure recorded rows");
    // One of two workers without units: the campaign still stops, naming the reason; what the
    // other worker finished before it stopped is genuine and kept.
    let faulty = Faulty {
        inner: s.backend.as_ref(),
        no_factories: AtomicUsize::new(1),
        failing_builds: &NONE,
    };
    let e = format!(
        "{:#}",
        run_campaign(&faulty, &spec(&s, 2, false), dir.path()).unwrap_err()
    );
    assert!(e.contains("No space left on device"), "{e}");
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(!text.contains("failed"), "{text}");
    // With the units back, the resume runs the rest: all of them succeed.
    let r = run_campaign(s.backend.as_ref(), &spec(&s, 2, false), dir.path()).unwrap();
    assert_eq!((r.n_ok, r.n_failed), (4, 0));
    // A finished campaign resumed has nothing to run and builds no units.
    let faulty = Faulty {
        inner: s.backend.as_ref(),
        no_factories: AtomicUsize::new(usize::MAX),
        failing_builds: &NONE,
    };
    let r = run_campaign(&faulty, &spec(&s, 2, false), dir.path()).unwrap();
    assert_eq!((r.resumed, r.n_ok), (4, 4));
}

/// Item 4: `--retry-failed` reruns the rows recorded `failed`; the result is the file of a
/// campaign that never failed.
#[test]
fn retry_failed_reruns_the_failed_rows() {
    static ONE: AtomicUsize = AtomicUsize::new(1);
    let s = session();
    let dir = tempfile::tempdir().unwrap();
    let (a, clean) = (dir.path().join("a"), dir.path().join("clean"));
    let faulty = Faulty {
        inner: s.backend.as_ref(),
        no_factories: AtomicUsize::new(0),
        failing_builds: &ONE,
    };
    let r = run_campaign(&faulty, &spec(&s, 1, false), &a).unwrap();
    assert_eq!((r.n_ok, r.n_failed), (3, 1));
    // A plain resume keeps the failed row.
    let r = run_campaign(s.backend.as_ref(), &spec(&s, 1, false), &a).unwrap();
    assert_eq!((r.resumed, r.n_failed), (4, 1));
    let r = run_campaign(s.backend.as_ref(), &spec(&s, 1, true), &a).unwrap();
    assert_eq!((r.resumed, r.n_ok, r.n_failed), (3, 4, 0));
    run_campaign(s.backend.as_ref(), &spec(&s, 2, false), &clean).unwrap();
    for f in ["results.csv", "results.sha256"] {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(clean.join(f)).unwrap(),
            "{f}"
        );
    }
}

/// Regression (item 5): two campaigns into one folder overwrote each other and both reported
/// success. The second is now refused, naming the pid of the first; the first appends its rows
/// with O_APPEND.
#[test]
fn a_second_writer_is_refused_naming_the_first_ones_pid() {
    let env = Env::new();
    let out = env.path("c");
    let args = [
        "--samples",
        "400",
        "--duration",
        "40",
        "--tail",
        "20",
        "--workers",
        "1",
        "--quiet",
    ];
    let mut first = env
        .campaign_built(&args, &out)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let csv = out.join("results.csv");
    let start = Instant::now();
    while data_rows(&csv) < 1 {
        assert!(start.elapsed() < Duration::from_secs(120), "no progress");
        std::thread::sleep(Duration::from_millis(5));
    }
    let pid = first.id();
    // The first one's results file is open with O_APPEND.
    let fds = std::fs::read_dir(format!("/proc/{pid}/fd")).unwrap();
    let fd = fds
        .map(|e| e.unwrap())
        .find(|e| std::fs::read_link(e.path()).is_ok_and(|t| t == csv))
        .expect("the first campaign holds results.csv open");
    let info = std::fs::read_to_string(format!(
        "/proc/{pid}/fdinfo/{}",
        fd.file_name().to_string_lossy()
    ))
    .unwrap();
    let flags = info
        .lines()
        .find_map(|l| l.strip_prefix("flags:"))
        .map(|f| u32::from_str_radix(f.trim(), 8).unwrap())
        .unwrap();
    assert_ne!(flags & libc::O_APPEND as u32, 0, "{info}");

    let e = fails(&mut env.campaign_built(&args, &out));
    first.kill().unwrap();
    first.wait().unwrap();
    assert!(
        e.contains(&format!("pid {pid}")) && e.contains(out.to_str().unwrap()),
        "{e}"
    );
    // A shard of it is refused in the same way only for the same shard.
    let shard = ["--shard", "0/2"];
    let mut a = env
        .campaign_built(&[&args[..], &shard].concat(), &env.path("s"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let csv = env.path("s").join("shards/0-of-2.csv");
    let start = Instant::now();
    while data_rows(&csv) < 1 {
        assert!(start.elapsed() < Duration::from_secs(120), "no progress");
        std::thread::sleep(Duration::from_millis(5));
    }
    let e = fails(&mut env.campaign_built(&[&args[..], &shard].concat(), &env.path("s")));
    let pid = a.id();
    a.kill().unwrap();
    a.wait().unwrap();
    assert!(
        e.contains(&format!("pid {pid}")) && e.contains("0/2"),
        "{e}"
    );
}

/// One edit of a finished results file and what the refusal must say.
struct Edit {
    what: &'static str,
    edit: fn(&str) -> String,
    says: &'static [&'static str],
}

/// Replaces field `col` of data line `line` (1 = the first data row) with `value`.
fn set_field(text: &str, line: usize, col: usize, value: &str) -> String {
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let mut f: Vec<String> = lines[line].split(',').map(String::from).collect();
    f[col] = value.to_string();
    lines[line] = f.join(",");
    lines.join("\n") + "\n"
}

const EDITS: [Edit; 6] = [
    Edit {
        what: "an unknown status",
        edit: |t| set_field(t, 1, 12, "banana"),
        says: &["line 2", "banana"],
    },
    Edit {
        what: "a NaN QoI in an ok row",
        edit: |t| set_field(t, 2, 8, "NaN"),
        says: &["line 3", "qoi_mean_abs_f", "not finite"],
    },
    Edit {
        what: "an edited QoI",
        edit: |t| set_field(t, 3, 7, "0.000123"),
        says: &["line 4", "sample 2", "edited"],
    },
    Edit {
        what: "a failed row with QoIs",
        edit: |t| set_field(t, 1, 12, "failed"),
        says: &["line 2", "failed"],
    },
    Edit {
        what: "a duplicated row",
        edit: |t| format!("{t}{}\n", t.lines().nth(1).unwrap()),
        says: &["line 5", "sample 0 appears twice"],
    },
    Edit {
        what: "a missing column",
        edit: |t| {
            let mut lines: Vec<&str> = t.lines().collect();
            let short = lines[2].rsplit_once(',').unwrap().0.to_string();
            lines[2] = &short;
            lines.join("\n") + "\n"
        },
        says: &["line 3"],
    },
];

/// Regression (item 6): a resume trusted the rows it read back (an edited QoI, a NaN QoI in
/// an `ok` row, a status `banana`). Every row is now validated and checked against its
/// digest, and the refusal names the line; the file is left as it was.
#[test]
fn a_resume_refuses_edited_or_invalid_rows_naming_the_line() {
    let env = Env::new();
    let out = env.path("c");
    ok(&mut env.campaign_built(&TINY, &out));
    let csv = out.join("results.csv");
    let good = std::fs::read_to_string(&csv).unwrap();
    for e in &EDITS {
        let bad = (e.edit)(&good);
        assert_ne!(bad, good, "{}", e.what);
        std::fs::write(&csv, &bad).unwrap();
        let err = fails(&mut env.campaign_built(&TINY, &out));
        for s in e.says {
            assert!(err.contains(s), "{}: {s:?} not in {err}", e.what);
        }
        assert!(err.contains("results.csv"), "{}: {err}", e.what);
        assert_eq!(std::fs::read_to_string(&csv).unwrap(), bad, "{}", e.what);
    }
    std::fs::write(&csv, &good).unwrap();
    ok(&mut env.campaign_built(&TINY, &out));
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), good);

    // Without its digests file the rows cannot be checked: refused, naming the file...
    let digests = out.join("results.sha256");
    let kept = std::fs::read(&digests).unwrap();
    std::fs::remove_file(&digests).unwrap();
    let e = fails(&mut env.campaign_built(&TINY, &out));
    assert!(e.contains("results.sha256") && e.contains("missing"), "{e}");
    // ...unless the campaign is one of srths before row digests (its campaign.json does not
    // record them): read with a warning, and given its digests.
    let json = out.join("campaign.json");
    let mut record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    record
        .as_object_mut()
        .unwrap()
        .remove("row_digests")
        .unwrap();
    std::fs::write(&json, serde_json::to_string_pretty(&record).unwrap()).unwrap();
    let o = env.campaign_built(&TINY, &out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let warning = String::from_utf8_lossy(&o.stderr);
    assert!(warning.contains("has no row digests"), "{warning}");
    assert_eq!(std::fs::read(&digests).unwrap(), kept);
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), good);

    // A shard's edited row is refused by merge and status, naming the shard's file and line.
    let sharded = env.path("sharded");
    for k in 0..3 {
        ok(&mut env.campaign_built(
            &[&TINY[..], &["--shard", &format!("{k}/3")]].concat(),
            &sharded,
        ));
    }
    let shard = sharded.join("shards/1-of-3.csv");
    let text = std::fs::read_to_string(&shard).unwrap();
    std::fs::write(&shard, set_field(&text, 1, 7, "0.000123")).unwrap();
    for sub in ["merge", "status"] {
        let e = fails(env.srths(&["campaign", sub]).arg(&sharded));
        assert!(
            e.contains("1-of-3.csv") && e.contains("line 2") && e.contains("edited"),
            "{sub}: {e}"
        );
    }
    assert!(!sharded.join("results.csv").exists());
    std::fs::write(&shard, text).unwrap();
    ok(env.srths(&["campaign", "merge"]).arg(&sharded));
    for f in ["results.csv", "results.sha256"] {
        assert_eq!(
            std::fs::read(sharded.join(f)).unwrap(),
            std::fs::read(out.join(f)).unwrap(),
            "{f}"
        );
    }
}

/// Regression (item 7): `--samples 1000000000000` aborted on allocation, `--samples` u64::MAX
/// panicked. Both are refused naming --samples (and a study's `samples` naming the study).
#[test]
fn absurd_sample_counts_are_refused_naming_samples() {
    let env = Env::new();
    for n in ["1000000000000", &u64::MAX.to_string()] {
        let e = fails(&mut env.campaign_built(&["--samples", n, "--quiet"], &env.path("c")));
        assert!(e.contains("--samples") && e.contains(n), "{e}");
        assert!(
            !env.path("c").exists(),
            "a refused campaign made its folder"
        );
    }
    let o = env
        .campaign_built(&["--samples", "1e12"], &env.path("c"))
        .output()
        .unwrap();
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("--samples"));
    let paper = Path::new(env!("CARGO_MANIFEST_DIR")).join("../studies/paper.toml");
    let text = std::fs::read_to_string(paper).unwrap();
    assert_eq!(text.matches("samples = 200\n").count(), 1);
    let study = env.path("huge.toml");
    std::fs::write(
        &study,
        text.replace("samples = 200\n", "samples = 1000000000000\n"),
    )
    .unwrap();
    let e = fails(&mut env.campaign_built(&["--study", study.to_str().unwrap()], &env.path("c")));
    assert!(
        e.contains("huge.toml") && e.contains("samples") && e.contains("1000000000000"),
        "{e}"
    );
}

/// Regression (item 10): `--intensity 1e300` gave rc 0 and NaN QoIs. `srths run` now fails,
/// and a campaign records such samples as failed with the reason.
#[test]
fn a_non_finite_qoi_is_not_a_success() {
    let env = Env::new();
    let short = ["--duration", "1", "--tail", "0.1"];
    let e = fails(
        env.srths(&[&["run", "--set", "excitation.intensity=1e300"], &short[..]].concat())
            .arg("--fmu-dir")
            .arg(default_fmu_dir())
            .arg("--out")
            .arg(env.path("run")),
    );
    assert!(e.contains("not finite"), "{e}");
    let out = env.path("c");
    let o = ok(&mut env.campaign_built(
        &[&TINY[..], &["--intensity", "1e300", "--workers", "1"]].concat(),
        &out,
    ));
    assert!(o.contains("0 ok, 3 failed"), "{o}");
    let text = std::fs::read_to_string(out.join("results.csv")).unwrap();
    for line in text.lines().skip(1) {
        assert!(
            line.contains(",failed,") && line.contains("not finite"),
            "{line}"
        );
        // No NaN among the values (the error text may name a NaN state).
        let values = line.split(",failed,").next().unwrap();
        assert!(!values.to_lowercase().contains("nan"), "{line}");
    }
}

/// Regression (item 14): a resume with another study printed the recorded and the requested
/// settings whole (two 4 KB JSON blobs). It now prints one short line per key that differs.
#[test]
fn a_resume_refusal_lists_the_keys_that_differ() {
    let env = Env::new();
    let out = env.path("c");
    ok(&mut env.campaign_built(&TINY, &out));
    let other = Path::new(env!("CARGO_MANIFEST_DIR")).join("../studies/intensity-vmax.toml");
    let args = [&TINY[..], &["--study", other.to_str().unwrap()]].concat();
    let e = fails(&mut env.campaign_built(&args, &out));
    assert!(e.contains("other settings"), "{e}");
    let keys = e
        .lines()
        .find_map(|l| l.trim().strip_prefix("keys that differ: "))
        .unwrap_or_else(|| panic!("no keys in {e}"));
    for key in [
        "title",
        "inputs",
        "qois",
        "results_columns",
        "design_sha256",
    ] {
        assert!(keys.split(", ").any(|k| k == key), "{key:?} not in {keys}");
    }
    assert!(e.contains("inputs: recorded 6 entries, requested 4"), "{e}");
    for line in e.lines().filter(|l| !l.starts_with("srths: warning")) {
        assert!(
            line.len() <= 200,
            "a long line ({} bytes): {line}",
            line.len()
        );
    }
    // The same for a shard of another study, refused by merge.
    let (a, b) = (env.path("a"), env.path("b"));
    for k in 0..2 {
        ok(&mut env.campaign_built(&[&TINY[..], &["--shard", &format!("{k}/2")]].concat(), &a));
    }
    ok(&mut env.campaign_built(&[&args[..], &["--shard", "1/2"]].concat(), &b));
    for ext in ["csv", "json", "sha256"] {
        let name = format!("shards/1-of-2.{ext}");
        let _ = std::fs::copy(b.join(&name), a.join(&name));
    }
    let e = fails(env.srths(&["campaign", "merge"]).arg(&a));
    assert!(
        e.contains("other settings") && e.contains("keys that differ: ") && e.contains("title"),
        "{e}"
    );
    for line in e.lines().filter(|l| !l.starts_with("srths: warning")) {
        assert!(
            line.len() <= 200,
            "a long line ({} bytes): {line}",
            line.len()
        );
    }
}

/// The mode a new file gets here (0666 less the umask).
fn default_mode(dir: &Path) -> u32 {
    let p = dir.join("probe");
    std::fs::write(&p, "").unwrap();
    let m = std::fs::metadata(&p).unwrap().permissions().mode() & 0o777;
    std::fs::remove_file(p).unwrap();
    m
}

fn mode(p: &Path) -> u32 {
    std::fs::metadata(p).unwrap().permissions().mode() & 0o777
}

/// Regressions (items 16 and 17): the atomic writes left a `.tmpXXXXXX` behind when killed,
/// and made the finished results.csv and campaign.json mode 0600. The temporary files now have
/// fixed names that the next start removes, and the finished files keep the default mode.
#[test]
fn no_stray_temporary_files_and_finished_files_keep_their_mode() {
    let env = Env::new();
    let out = env.path("c");
    std::fs::create_dir(&out).unwrap();
    let want = default_mode(&out);
    // What a kill during the atomic writes leaves.
    for f in [".campaign.json.4242.tmp", ".results.csv.4242.tmp"] {
        std::fs::write(out.join(f), "{").unwrap();
    }
    ok(&mut env.campaign_built(&TINY, &out));
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "campaign.json",
            "campaign.lock",
            "results.csv",
            "results.sha256"
        ]
    );
    for f in ["campaign.json", "results.csv", "results.sha256"] {
        assert_eq!(mode(&out.join(f)), want, "{f}: {:o}", mode(&out.join(f)));
    }
    // The same for shards and their merge.
    let sharded = env.path("s");
    for k in 0..2 {
        ok(&mut env.campaign_built(
            &[&TINY[..], &["--shard", &format!("{k}/2")]].concat(),
            &sharded,
        ));
    }
    ok(env.srths(&["campaign", "merge"]).arg(&sharded));
    for f in [
        "campaign.json",
        "results.csv",
        "shards/0-of-2.csv",
        "shards/1-of-2.json",
    ] {
        assert_eq!(mode(&sharded.join(f)), want, "{f}");
    }
}
