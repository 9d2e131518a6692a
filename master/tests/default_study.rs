//! The default study (the built-in studies/paper.toml) gives the results of srths before study
//! files, bit for bit: the short nominal run's QoIs, peaks, nominal inputs and time series, and
//! a small campaign's results file, against digests made on main at 659afbc
//! (tests/data/default_study_659afbc.json). Through the FMUs and in-process.

use sha2::{Digest, Sha256};
use srths::fmu_backend::default_fmu_dir;
use std::process::Command;

fn expected() -> serde_json::Value {
    serde_json::from_str(include_str!("data/default_study_659afbc.json")).unwrap()
}

fn srths(args: &serde_json::Value, backend: &str, out: &std::path::Path) {
    let args: Vec<&str> = args
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a.as_str().unwrap())
        .collect();
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_srths"));
    cmd.args(&args).args(["--backend", backend]);
    if args[0] == "campaign" {
        cmd.arg("--quiet");
    }
    let o = cmd
        .arg("--fmu-dir")
        .arg(default_fmu_dir())
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn sha256(path: &std::path::Path) -> String {
    Sha256::digest(std::fs::read(path).unwrap())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

#[test]
fn the_default_study_gives_the_results_of_before_bit_for_bit() {
    let want = expected();
    let dir = tempfile::tempdir().unwrap();
    for backend in ["fmu", "rust"] {
        let run = dir.path().join(format!("run-{backend}"));
        srths(&want["run"]["args"], backend, &run);
        let got: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap())
                .unwrap();
        for block in ["qoi", "inputs", "peaks"] {
            for (k, v) in want["run"][block].as_object().unwrap() {
                let (a, b) = (v.as_f64().unwrap(), got[block][k].as_f64());
                assert_eq!(
                    Some(a.to_bits()),
                    b.map(f64::to_bits),
                    "{backend}: {block}.{k}: {a:e} before, {b:?} now"
                );
            }
        }
        assert_eq!(
            sha256(&run.join("series.csv")),
            want["run"]["series_csv_sha256"],
            "{backend}: series.csv"
        );
        let campaign = dir.path().join(format!("campaign-{backend}"));
        srths(&want["campaign"]["args"], backend, &campaign);
        assert_eq!(
            sha256(&campaign.join("results.csv")),
            want["campaign"]["results_csv_sha256"],
            "{backend}: results.csv"
        );
    }
}
