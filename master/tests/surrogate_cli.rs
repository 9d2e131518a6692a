//! `srths surrogate` on a real campaign of a study other than the paper's: the inputs, their
//! distributions and units, the QoIs and the surrogate settings come from the campaign's
//! campaign.json, not from constants.

use srths::fmu_backend::default_fmu_dir;
use std::path::Path;
use std::process::Command;

fn srths(args: &[&str]) {
    let o = Command::new(env!("CARGO_BIN_EXE_srths"))
        .args(args)
        .arg("--fmu-dir")
        .arg(default_fmu_dir())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn the_surrogate_reads_inputs_and_qois_from_the_campaign() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let study = root.join("studies/intensity-vmax.toml");
    let dir = tempfile::tempdir().unwrap();
    let campaign = dir.path().join("c");
    srths(&[
        "campaign",
        "--study",
        study.to_str().unwrap(),
        "--samples",
        "30",
        "--duration",
        "1",
        "--tail",
        "0.2",
        "--quiet",
        "--out",
        campaign.to_str().unwrap(),
    ]);
    let out = dir.path().join("s");
    let o = Command::new(env!("CARGO_BIN_EXE_srths"))
        .args(["surrogate", "--results"])
        .arg(campaign.join("results.csv"))
        .arg("--out")
        .arg(&out)
        .args([
            "--density-samples",
            "2000",
            "--sobol-samples",
            "500",
            "--bootstrap",
            "10",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("surrogate_report.json")).unwrap())
            .unwrap();
    assert_eq!(
        r["inputs"],
        serde_json::json!(["intensity", "V_max", "L_c", "M"])
    );
    let kinds: Vec<&str> = r["marginals"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["distribution"]["kind"].as_str().unwrap())
        .collect();
    assert_eq!(kinds, ["normal", "uniform", "lognormal", "lognormal"]);
    let units: Vec<&str> = r["marginals"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["unit"].as_str().unwrap())
        .collect();
    // The units come from the model descriptions (and "1" for the intensity, a scale factor).
    assert_eq!(units, ["1", "V", "m", "kg"]);
    let qois: Vec<&str> = r["qois"]
        .as_array()
        .unwrap()
        .iter()
        .map(|q| q["name"].as_str().unwrap())
        .collect();
    assert_eq!(qois, ["qoi_mean_abs_x1", "qoi_mean_abs_f"]);
    assert_eq!(
        (r["ok_runs"].as_u64(), r["train_runs"].as_u64()),
        (Some(30), Some(24))
    );
    // Fig. 8 labels its panels from the study: input labels with units, QoI labels.
    let fig8 = std::fs::read_to_string(out.join("fig8_histograms.svg")).unwrap();
    for text in [
        "ground-motion intensity",
        "damper high coil voltage",
        "mean |x1|",
    ] {
        assert!(fig8.contains(text), "Fig. 8 lacks {text:?}");
    }
}
