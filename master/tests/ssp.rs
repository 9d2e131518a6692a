//! SSP 1.0 export and import (master/src/ssp.rs): a run of the exported archive (or of its
//! unpacked folder) equals the study's run bit for bit, campaigns too; what the archive holds
//! (the step written exactly, the bindings); the master's excitation refused; malformed systems
//! named by file, line and element. Through the FMUs: `bash scripts/build-fmus` first (or
//! `$SRTHS_FMU_DIR`).

use srths::fmu_backend::default_fmu_dir;
use srths::ssp::{SspSystem, export};
use srths::study::{DEFAULT_STUDY_TEXT, Study};
use srths::{BackendKind, Session};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The round-trip study: the three FMUs in a loop driven by the load-cell noise, with Real,
/// Integer and Boolean parameter values and a record file.
fn study_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/ssp/noise-driven.toml")
}

fn open_study() -> (Session, String) {
    let path = study_path();
    let study = Study::read(&path, &default_fmu_dir()).unwrap();
    let s = Session::open(study, BackendKind::Fmu).unwrap_or_else(|e| {
        panic!("{e:#}\n(these tests need the FMUs: run `bash scripts/build-fmus` first)")
    });
    (s, std::fs::read_to_string(&path).unwrap())
}

/// The round-trip study exported to `dir/model.ssp`.
fn exported(dir: &Path) -> PathBuf {
    let (s, text) = open_study();
    let out = dir.join("model.ssp");
    export(&s, &text, &out).unwrap_or_else(|e| panic!("{e:#}"));
    out
}

/// An SSP archive or folder opened as `srths run --system` opens it.
fn open_ssp(path: &Path) -> anyhow::Result<(Session, SspSystem)> {
    let (study, ssp) = SspSystem::read(path)?;
    let mut s = Session::open(study, BackendKind::Fmu)?;
    ssp.finish(&mut s)?;
    Ok((s, ssp))
}

/// The archive unpacked into `dir/unpacked` (a folder is an SSP too).
fn unpacked(archive: &Path, dir: &Path) -> PathBuf {
    let to = dir.join("unpacked");
    let mut zip = zip::ZipArchive::new(std::fs::File::open(archive).unwrap()).unwrap();
    zip.extract(&to).unwrap();
    to
}

/// `got` equals `want` bit for bit; else the first sample that differs, by column.
fn assert_same_series(got: &srths::coupling::Series, want: &srths::coupling::Series, at: &Path) {
    assert_eq!(got.names, want.names, "{}", at.display());
    assert_eq!(got.time, want.time, "{}", at.display());
    for (name, (g, w)) in want.names.iter().zip(got.columns.iter().zip(&want.columns)) {
        let bits = |c: &[f64]| c.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        if let Some(k) = (0..w.len()).find(|&k| g[k].to_bits() != w[k].to_bits()) {
            panic!(
                "{}: {name} differs first at t = {} s: {} vs {} (study)",
                at.display(),
                want.time[k],
                g[k],
                w[k]
            );
        }
        assert_eq!(bits(g), bits(w));
    }
}

#[test]
fn a_run_of_the_exported_archive_equals_the_study_run_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let archive = exported(dir.path());
    let (study, _) = open_study();
    let want = study.nominal_run().unwrap();
    // The loop is driven (the noise reaches the frame): the comparison is not one of zeros.
    let x1 = want.series.column("x1_m").unwrap();
    assert!(
        x1.iter().any(|x| x.abs() > 1e-3),
        "the test study does not move"
    );
    for path in [archive.clone(), unpacked(&archive, dir.path())] {
        let (s, _ssp) = open_ssp(&path).unwrap_or_else(|e| panic!("{e:#}"));
        let got = s.nominal_run().unwrap();
        assert_same_series(&got.series, &want.series, &path);
        let bits = |q: &[f64]| q.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&got.qois), bits(&want.qois));
        assert_eq!(got.simulated_s, want.simulated_s);
        assert_eq!(s.system.parameters.len(), study.system.parameters.len());
    }
}

#[test]
fn the_archive_holds_the_exact_step_the_experiment_and_the_parameter_sets() {
    let dir = tempfile::tempdir().unwrap();
    let root = unpacked(&exported(dir.path()), dir.path());
    let ssd = std::fs::read_to_string(root.join("SystemStructure.ssd")).unwrap();
    assert!(ssd.contains(r#"<ssd:DefaultExperiment startTime="0" stopTime="2">"#));
    assert!(ssd.contains(
        r#"<ssc:Annotation type="com.opensimulationplatform"><osp:Algorithm><osp:FixedStepAlgorithm baseStepSize="0.000244140625"/>"#
    ));
    assert!(
        ssd.contains(r#"<ssd:Component name="structure" source="resources/srths_structure.fmu">"#)
    );
    assert!(ssd.contains(
        r#"<ssd:Connector name="x[1]" kind="output"><ssc:Real unit="m"/></ssd:Connector>"#
    ));
    assert!(ssd.contains(r#"<ssd:Connection startElement="damper" startConnector="f_measured" endElement="structure" endConnector="a_g"/>"#));
    assert!(ssd.contains(r#"<ssd:ParameterBinding source="resources/damper.ssv"/>"#));
    // No parameter values for the controller, so no binding.
    assert_eq!(ssd.matches("<ssd:ParameterBinding ").count(), 2);
    let damper = std::fs::read_to_string(root.join("resources/damper.ssv")).unwrap();
    for p in [
        r#"<ssv:Parameter name="sigma_f"><ssv:Real value="50.0" unit="N"/></ssv:Parameter>"#,
        r#"<ssv:Parameter name="noise_seed"><ssv:Integer value="7"/></ssv:Parameter>"#,
        r#"<ssv:Parameter name="noise_on"><ssv:Boolean value="true"/></ssv:Parameter>"#,
    ] {
        assert!(damper.contains(p), "{p} not in\n{damper}");
    }
    for f in [
        "srths_structure.fmu",
        "srths_damper.fmu",
        "srths_controller.fmu",
    ] {
        let a = std::fs::read(root.join("resources").join(f)).unwrap();
        let b = std::fs::read(default_fmu_dir().join(f)).unwrap();
        assert!(a == b, "{f} is not the FMU of the study");
    }
    assert!(root.join("resources/record/elcentro_1940_ns.txt").is_file());
    // The same study gives the same bytes.
    let again = tempfile::tempdir().unwrap();
    assert_eq!(
        std::fs::read(dir.path().join("model.ssp")).unwrap(),
        std::fs::read(exported(again.path())).unwrap()
    );
}

#[test]
fn a_study_driven_by_the_master_excitation_is_refused_with_the_way_out() {
    let s = Session::paper(&default_fmu_dir(), BackendKind::Fmu).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let e = export(&s, DEFAULT_STUDY_TEXT, &dir.path().join("paper.ssp"))
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("studies/paper.toml (built in):41:11: excitation.drives[0]: the master's excitation drives structure.a_g")
            && e.contains("srths_ground_motion.fmu"),
        "{e}"
    );
    assert!(!dir.path().join("paper.ssp").exists());
}

/// The unpacked round-trip archive with `from` replaced by `to` in its file `file`; the
/// error of opening it, and the line `to` is on.
fn malformed(file: &str, from: &str, to: &str) -> (String, usize) {
    let dir = tempfile::tempdir().unwrap();
    let root = unpacked(&exported(dir.path()), dir.path());
    let path = root.join(file);
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(text.matches(from).count(), 1, "{from} in {file}");
    let text = text.replace(from, to);
    let line = text[..text.find(to).unwrap()].matches('\n').count() + 1;
    std::fs::write(&path, text).unwrap();
    let e = match open_ssp(&root) {
        Ok(_) => panic!("{file} with {to} opens"),
        Err(e) => format!("{e:#}"),
    };
    let e = e.replace(&root.display().to_string(), "SSP");
    (e, line)
}

#[test]
fn an_unknown_component_is_named_with_file_line_and_element() {
    let (e, line) = malformed(
        "SystemStructure.ssd",
        r#"startElement="damper" startConnector="x_m""#,
        r#"startElement="dampr" startConnector="x_m""#,
    );
    assert_eq!(
        e,
        format!(
            "SSP/SystemStructure.ssd:{line}: <Connection>: startElement \"dampr\" is not a component (the components are [\"structure\", \"damper\", \"controller\"])"
        )
    );
}

#[test]
fn a_connector_the_fmu_lacks_is_named_with_file_line_and_element() {
    let (e, line) = malformed(
        "SystemStructure.ssd",
        r#"<ssd:Connector name="voltage" kind="output">"#,
        r#"<ssd:Connector name="voltag" kind="output">"#,
    );
    assert_eq!(
        e,
        format!(
            "SSP/SystemStructure.ssd:{line}: <Connector name=\"voltag\">: the FMU of component \"damper\" (SSP/resources/srths_damper.fmu) has no variable \"voltag\" (closest: [\"voltage\"])"
        )
    );
    // A declared kind that is not the FMU's causality.
    let (e, line) = malformed(
        "SystemStructure.ssd",
        r#"<ssd:Connector name="w" kind="output">"#,
        r#"<ssd:Connector name="w" kind="input">"#,
    );
    assert_eq!(
        e,
        format!(
            "SSP/SystemStructure.ssd:{line}: <Connector name=\"w\">: kind \"input\", but the FMU's variable is output"
        )
    );
}

#[test]
fn a_dangling_connection_is_named_with_file_line_and_element() {
    let (e, line) = malformed(
        "SystemStructure.ssd",
        r#"endElement="controller" endConnector="x_ref""#,
        r#"endElement="controller" endConnector="x_reff""#,
    );
    assert_eq!(
        e,
        format!(
            "SSP/SystemStructure.ssd:{line}: <Connection>: endConnector \"x_reff\" is not a connector of component \"controller\" (closest: [\"x_ref\"])"
        )
    );
}

#[test]
fn bad_ssv_values_are_named_with_file_line_and_parameter() {
    let (e, line) = malformed(
        "resources/structure.ssv",
        r#"<ssv:Real value="1200.0""#,
        r#"<ssv:Real value="12OO""#,
    );
    assert_eq!(
        e,
        format!(
            "SSP/resources/structure.ssv:{line}: <ssv:Real> of parameter \"m\": \"12OO\" is not a number (xs:double)"
        )
    );
    // Typed against the FMU: an Integer value for a Boolean parameter.
    let (e, line) = malformed(
        "resources/damper.ssv",
        r#"<ssv:Boolean value="true"/>"#,
        r#"<ssv:Integer value="1"/>"#,
    );
    assert_eq!(
        e,
        format!(
            "SSP/resources/damper.ssv:{line}: parameter \"noise_on\": damper.noise_on is of type Boolean and takes true or false, got 1"
        )
    );
    // Checked against the declared range.
    let (e, line) = malformed(
        "resources/damper.ssv",
        r#"<ssv:Real value="50.0""#,
        r#"<ssv:Real value="-50.0""#,
    );
    // (The FMU's declared range, [0, inf] today, is the FMU's business.)
    let prefix = format!(
        "SSP/resources/damper.ssv:{line}: parameter \"sigma_f\": -50 is outside the declared range [0, "
    );
    assert!(
        e.starts_with(&prefix) && e.ends_with("] of damper.sigma_f"),
        "{e}"
    );
}

fn srths() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_srths"));
    c.env("SRTHS_FMU_DIR", default_fmu_dir());
    c
}

fn ok(c: &mut Command) -> String {
    let out = c.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn the_cli_exports_runs_with_a_step_and_runs_campaigns_over_an_archive() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let ssp = d.join("model.ssp");
    let study = study_path();
    let said = ok(srths()
        .args(["export-ssp", "--study"])
        .arg(&study)
        .arg("--out")
        .arg(&ssp));
    assert!(
        said.contains(
            "3 components, 5 connections, 5 parameter values, 2 s at a step of 0.000244140625 s"
        ),
        "{said}"
    );
    // libcosim's step: 244140 ns.
    ok(srths()
        .args(["run", "--step", "0.00024414", "--system"])
        .arg(&ssp)
        .arg("--out")
        .arg(d.join("run")));
    let series = std::fs::read_to_string(d.join("run/series.csv")).unwrap();
    let t: Vec<f64> = series
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    // 2 s / 244140 ns = 8192.02: 8192 steps, 8193 samples.
    assert_eq!(t.len(), 8193);
    // Counted in nanoseconds as libcosim counts them (t_k = k 244140 / 1e9 s), which is not
    // k * 0.00024414 at every step.
    let libcosim = |k: usize| k as f64 * 244140.0 / 1e9;
    assert!(t.iter().enumerate().all(|(k, &t)| t == libcosim(k)));
    assert!((0..t.len()).any(|k| libcosim(k) != k as f64 * 0.00024414));
    // The campaign over the archive is the study's, byte for byte.
    for (flag, path, out) in [("--study", &study, "a"), ("--system", &ssp, "b")] {
        ok(srths()
            .args(["campaign", "--quiet", "--workers", "1", flag])
            .arg(path)
            .arg("--out")
            .arg(d.join(out)));
    }
    assert_eq!(
        std::fs::read(d.join("a/results.csv")).unwrap(),
        std::fs::read(d.join("b/results.csv")).unwrap()
    );
    // It resumes over another unpacking of the archive (the record is named by its place in
    // the archive, not by the temporary folder).
    let said = ok(srths()
        .args(["campaign", "--quiet", "--workers", "1", "--system"])
        .arg(&ssp)
        .arg("--out")
        .arg(d.join("b")));
    assert!(said.contains("3 samples (3 resumed)"), "{said}");
    let json = std::fs::read_to_string(d.join("b/campaign.json")).unwrap();
    assert!(
        json.contains("model.ssp/resources/record/elcentro_1940_ns.txt\""),
        "{json}"
    );
    // A malformed system: the message names the file, line and element.
    let out = srths()
        .args(["run", "--system"])
        .arg(d.join("missing.ssp"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        e.starts_with("srths: error: SSP ") && e.contains("missing.ssp"),
        "{e}"
    );
}

#[test]
fn a_system_without_the_srths_annotation_records_every_output_up_to_the_stop_time() {
    let dir = tempfile::tempdir().unwrap();
    let root = unpacked(&exported(dir.path()), dir.path());
    let path = root.join("SystemStructure.ssd");
    let text = std::fs::read_to_string(&path).unwrap();
    let start = text.find("  <ssd:Annotations>\n").unwrap();
    let end = text.find("  </ssd:Annotations>\n").unwrap() + "  </ssd:Annotations>\n".len();
    std::fs::write(&path, format!("{}{}", &text[..start], &text[end..])).unwrap();
    let (s, _ssp) = open_ssp(&root).unwrap_or_else(|e| panic!("{e:#}"));
    let got = s.nominal_run().unwrap();
    let (study, _) = open_study();
    let want = study.nominal_run().unwrap();
    assert_eq!(got.series.time, want.series.time);
    // Every Real output of every component, named unit.variable.
    assert_eq!(got.series.names.len(), 9 + 6 + 3);
    for (mine, theirs) in [
        ("structure.x[1]", "x1_m"),
        ("damper.x_m", "x_m_m"),
        ("controller.u", "u_m"),
        ("damper.f_measured", "f_measured_N"),
    ] {
        assert_eq!(
            got.series.column(mine).unwrap(),
            want.series.column(theirs).unwrap()
        );
    }
    // And without a stop time, the run length is unknown.
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(&path, text.replace(r#" stopTime="2""#, "")).unwrap();
    let e = match open_ssp(&root) {
        Ok(_) => panic!("opens without a run length"),
        Err(e) => format!("{e:#}"),
    };
    assert!(e.contains("<DefaultExperiment>: without an \"org.srths.study\" annotation, the run length is the stopTime"), "{e}");
}
