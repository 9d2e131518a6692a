//! The importer on a third-party FMU: a container FMU built by fmu-manipulation-toolbox's
//! `fmucontainer` (pinned in tests/requirements.txt, venv made by scripts/venv) around
//! srths_structure.fmu. Its binary (container.so) is not ours: it unpacks and drives the embedded
//! FMU through its own FMI 2.0 importer. The test proves that our importer loads and simulates it
//! and that it gives bit for bit what srths_structure.fmu gives when imported directly.

mod importer_common;
use importer_common as common;

use std::path::{Path, PathBuf};
use std::process::Command;

use srths::importer::{Fmu, Instance, ValueReference};

const H: f64 = 1.0 / 4096.0;
const OUTPUTS: [&str; 9] = [
    "x[1]", "x[2]", "x[3]", "v[1]", "v[2]", "v[3]", "a[1]", "a[2]", "a[3]",
];

/// The `fmucontainer` script of the pinned Python venv (created by scripts/venv if needed).
fn fmucontainer() -> PathBuf {
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/../scripts/venv");
    let output = Command::new("bash")
        .arg(script)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {script}: {e}"));
    assert!(
        output.status.success(),
        "{script} failed (it installs tests/requirements.txt into .venv):\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let python = PathBuf::from(String::from_utf8(output.stdout).unwrap().trim());
    let tool = python.with_file_name("fmucontainer");
    assert!(
        tool.is_file(),
        "{} missing: fmu-manipulation-toolbox is not installed in the venv",
        tool.display()
    );
    tool
}

/// Builds `wrapped.fmu` in `folder` around a copy of srths_structure.fmu, exposing its inputs,
/// its nine outputs (explicitly, by name) and its parameters (as `srths_structure.<name>`).
fn build_container(folder: &Path) -> PathBuf {
    std::fs::copy(
        common::packaged_fmu("srths_structure.fmu"),
        folder.join("srths_structure.fmu"),
    )
    .unwrap();
    let mut csv = String::from("rule;from_fmu;from_port;to_fmu;to_port\n");
    csv.push_str("FMU;srths_structure.fmu;;;\n");
    for input in ["a_g", "f"] {
        csv.push_str(&format!("INPUT;;{input};srths_structure.fmu;{input}\n"));
    }
    for output in OUTPUTS {
        csv.push_str(&format!("OUTPUT;srths_structure.fmu;{output};;{output}\n"));
    }
    std::fs::write(folder.join("wrapped.csv"), csv).unwrap();
    let result = Command::new(fmucontainer())
        .arg("-container")
        .arg(format!("wrapped.csv:{H}"))
        .arg("-fmu-directory")
        .arg(folder)
        .args(["-no-auto-input", "-no-auto-output", "-auto-parameter"])
        .output()
        .expect("cannot run fmucontainer");
    let log = format!(
        "{}{}",
        String::from_utf8_lossy(&result.stdout),
        String::from_utf8_lossy(&result.stderr)
    );
    let container = folder.join("wrapped.fmu");
    assert!(
        result.status.success() && container.is_file() && !log.contains("ERROR"),
        "fmucontainer failed ({}):\n{log}",
        result.status
    );
    container
}

fn references(fmu: &Fmu, names: &[&str]) -> Vec<ValueReference> {
    names.iter().map(|n| fmu.real_ref(n).unwrap()).collect()
}

fn initialized(fmu: &Fmu, parameters: &[(String, f64)]) -> Instance {
    let mut instance = fmu.instantiate("under test", false).unwrap();
    instance.setup_experiment(0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    for (name, value) in parameters {
        instance
            .set_real(&[fmu.real_ref(name).unwrap()], &[*value])
            .unwrap();
    }
    instance.exit_initialization_mode().unwrap();
    instance
}

/// Outputs after each of `steps` steps under a varying ground acceleration and damper force.
fn run(fmu: &Fmu, parameters: &[(String, f64)], steps: usize) -> Vec<[f64; 9]> {
    let inputs = references(fmu, &["a_g", "f"]);
    let outputs = references(fmu, &OUTPUTS);
    let mut instance = initialized(fmu, parameters);
    let mut history = Vec::with_capacity(steps);
    for n in 0..steps {
        let t = n as f64 * H;
        let a_g = 3.0 * (2.0 * std::f64::consts::PI * 2.5 * t).sin();
        let f = 200.0 * (2.0 * std::f64::consts::PI * 7.0 * t).cos();
        instance.set_real(&inputs, &[a_g, f]).unwrap();
        instance.do_step(t, H).unwrap();
        let mut values = [0.0; 9];
        instance.get_real(&outputs, &mut values).unwrap();
        history.push(values);
    }
    instance.terminate().unwrap();
    history
}

#[test]
fn an_fmucontainer_fmu_simulates_like_the_fmu_it_wraps() {
    let folder = tempfile::tempdir().unwrap();
    let container = Fmu::open(build_container(folder.path())).unwrap();
    let direct = Fmu::open(common::packaged_fmu("srths_structure.fmu")).unwrap();
    assert_eq!(container.model_description().model_identifier(), "wrapped");
    assert!(
        container
            .model_description()
            .generation_tool
            .as_deref()
            .is_some_and(|tool| tool.starts_with("FMUContainer")),
        "a third-party FMU"
    );

    // Nominal parameters.
    let steps = 400;
    let through_container = run(&container, &[], steps);
    let direct_run = run(&direct, &[], steps);
    for (n, (c, d)) in through_container.iter().zip(&direct_run).enumerate() {
        assert_eq!(
            c.map(f64::to_bits),
            d.map(f64::to_bits),
            "step {n}: {c:?} vs {d:?}"
        );
    }
    assert!(direct_run[steps - 1][0].abs() > 1e-6, "the frame moved");

    // A campaign parameter set by name reaches the wrapped FMU (and changes the response).
    let heavier = |prefix: &str| {
        vec![
            (format!("{prefix}m"), 1300.0),
            (format!("{prefix}zeta"), 0.02),
        ]
    };
    let through_container = run(&container, &heavier("srths_structure."), steps);
    let direct_heavier = run(&direct, &heavier(""), steps);
    assert_eq!(
        through_container[steps - 1].map(f64::to_bits),
        direct_heavier[steps - 1].map(f64::to_bits)
    );
    assert_ne!(direct_heavier[steps - 1][0], direct_run[steps - 1][0]);
}
