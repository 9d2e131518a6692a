//! Campaign bookkeeping end to end through the FMUs: determinism, failure isolation, and resume
//! after SIGKILL. Needs the FMUs: `bash scripts/build-fmus` (or `$SRTHS_FMU_DIR`).

mod campaign_common;
use campaign_common::{data_rows, spec};
use srths::campaign::run_campaign;
use srths::fmu_backend::default_fmu_dir;
use srths::study::Study;
use srths::{BackendKind, Session};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The paper's study on 2 s of the record plus 0.5 s of tail, through the FMUs, with `seed`.
fn session(seed: u64) -> Session {
    let mut study = Study::default_study(&default_fmu_dir()).unwrap();
    study
        .apply_sets(&["excitation.duration=2".into(), "excitation.tail=0.5".into()])
        .unwrap();
    study.campaign.as_mut().unwrap().seed = seed;
    study.campaign.as_mut().unwrap().samples = 4;
    Session::open(study, BackendKind::Fmu).unwrap_or_else(|e| {
        panic!("{e:#}\n(these tests need the FMUs: run `bash scripts/build-fmus` first)")
    })
}

fn design(s: &Session) -> Vec<Vec<f64>> {
    srths::campaign::design::design(s.system.study.campaign.as_ref().unwrap())
}

fn rows(path: &Path) -> Vec<csv::StringRecord> {
    csv::Reader::from_path(path)
        .unwrap()
        .records()
        .map(|r| r.unwrap())
        .collect()
}

#[test]
fn same_seed_gives_identical_results_on_one_or_two_workers() {
    let s = session(11);
    let backend = s.backend.as_ref();
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let sa = run_campaign(backend, &spec(&s, design(&s), 2), &a).unwrap();
    let sb = run_campaign(backend, &spec(&s, design(&s), 1), &b).unwrap();
    assert_eq!((sa.n_ok, sa.n_failed, sb.n_ok), (4, 0, 4));
    let fa = std::fs::read(a.join("results.csv")).unwrap();
    assert_eq!(fa, std::fs::read(b.join("results.csv")).unwrap());
    let r = rows(&a.join("results.csv"));
    // Different inputs give different QoIs, all physical.
    for row in &r {
        let x1: f64 = row[7].parse().unwrap();
        let f: f64 = row[8].parse().unwrap();
        assert!(x1 > 1e-5 && x1 < 1e-2 && f > 1.0 && f < 2000.0, "{row:?}");
    }
    assert_ne!(&r[0][7], &r[1][7]);
    // Resuming a finished campaign runs nothing and keeps the file.
    let again = run_campaign(backend, &spec(&s, design(&s), 2), &a).unwrap();
    assert_eq!(again.resumed, 4);
    assert_eq!(fa, std::fs::read(a.join("results.csv")).unwrap());
    // Another design in the same folder is refused, naming what changed.
    let other = session(12);
    let e = run_campaign(other.backend.as_ref(), &spec(&other, design(&other), 2), &a).unwrap_err();
    let e = format!("{e:#}");
    assert!(
        e.contains("other settings") && e.contains("seed: recorded 11, requested 12"),
        "{e}"
    );
}

#[test]
fn an_invalid_sample_fails_alone() {
    let session = session(5);
    let dir = tempfile::tempdir().unwrap();
    let mut design = design(&session);
    design[1][1] = -0.635; // L_c < 0: the structure FMU must refuse it.
    let s = run_campaign(
        session.backend.as_ref(),
        &spec(&session, design, 2),
        dir.path(),
    )
    .unwrap();
    assert_eq!((s.n_ok, s.n_failed), (3, 1));
    let r = rows(&dir.path().join("results.csv"));
    assert_eq!(&r[1][12], "failed");
    assert!(r[1][13].contains("structure"), "reason: {}", &r[1][13]);
    assert!(r[1][7].is_empty());
    for k in [0, 2, 3] {
        assert_eq!(&r[k][12], "ok");
        assert!(r[k][13].is_empty());
    }
}

fn srths(args: &[&str], out: &Path) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_srths"));
    c.arg("campaign")
        .args(args)
        .arg("--out")
        .arg(out)
        .arg("--fmu-dir")
        .arg(default_fmu_dir())
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    c
}

#[test]
fn a_campaign_killed_with_sigkill_resumes_to_the_identical_file() {
    let args = [
        "--samples",
        "10",
        "--seed",
        "3",
        "--duration",
        "3",
        "--tail",
        "0.5",
        "--workers",
        "1",
        "--quiet",
    ];
    let dir = tempfile::tempdir().unwrap();
    let (whole, killed) = (dir.path().join("whole"), dir.path().join("killed"));
    assert!(srths(&args, &whole).status().unwrap().success());

    let csv = killed.join("results.csv");
    // A private temporary folder shows the FMUs' unpack folders the killed process leaves.
    let tmp = dir.path().join("tmp");
    std::fs::create_dir(&tmp).unwrap();
    let unpacked = |pid: u32| {
        std::fs::read_dir(&tmp)
            .unwrap()
            .filter(|e| {
                let name = e.as_ref().unwrap().file_name();
                name.to_string_lossy()
                    .starts_with(&format!("srths-fmu-{pid}-"))
            })
            .count()
    };
    let mut child = srths(&args, &killed).env("TMPDIR", &tmp).spawn().unwrap();
    let start = Instant::now();
    while data_rows(&csv) < 3 {
        assert!(start.elapsed() < Duration::from_secs(120), "no progress");
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let killed_pid = child.id();
    assert!(
        unpacked(killed_pid) > 0,
        "no unpack folder was left to clean"
    );
    let done = data_rows(&csv);
    assert!(
        done < 10,
        "the campaign finished before the kill ({done} rows)"
    );
    // A torn last line, as a kill in the middle of a write leaves it.
    let mut text = std::fs::read_to_string(&csv).unwrap();
    text.push_str("7,0.81,0.6");
    std::fs::write(&csv, text).unwrap();

    assert!(
        srths(&args, &killed)
            .env("TMPDIR", &tmp)
            .status()
            .unwrap()
            .success()
    );
    assert_eq!(
        unpacked(killed_pid),
        0,
        "the rerun removes the killed run's folders"
    );
    assert_eq!(
        std::fs::read(&csv).unwrap(),
        std::fs::read(whole.join("results.csv")).unwrap()
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(killed.join("campaign.json")).unwrap())
            .unwrap();
    assert_eq!(json["status"]["completed"], true);
    assert!(json["status"]["resumed_samples"].as_u64().unwrap() >= 3);
    assert_eq!(json["settings"]["seed"], 3);
}

#[test]
fn resuming_with_a_changed_study_is_refused_naming_what_changed() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("c");
    let args = [
        "--samples",
        "2",
        "--duration",
        "1",
        "--tail",
        "0.1",
        "--quiet",
    ];
    assert!(srths(&args, &out).status().unwrap().success());
    let before = std::fs::read(out.join("results.csv")).unwrap();
    let o = srths(&args, &out)
        .args(["--set", "damper.V_max=2", "--intensity", "0.5"])
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("holds a campaign with other settings")
            && err.contains("excitation.intensity: recorded 0.4, requested 0.5")
            && err.contains("units[1].parameters.V_max: recorded null, requested 2"),
        "{err}"
    );
    // Nothing of the finished campaign is lost.
    assert_eq!(std::fs::read(out.join("results.csv")).unwrap(), before);
}
