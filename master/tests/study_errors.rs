//! Mistakes in study files and the exact message each gets. Every case is the paper's study
//! (studies/paper.toml) with one edit, so each message tests one mistake; most go through the
//! library (`Study::parse`, `Study::apply_sets`, `Session::open`), three through the binary.
//! Needs the FMUs: `bash scripts/build-fmus` (or `$SRTHS_FMU_DIR`).

use srths::fmu_backend::default_fmu_dir;
use srths::study::Study;
use srths::{BackendKind, Session};
use std::path::Path;
use std::process::Command;

const PAPER: &str = include_str!("../../studies/paper.toml");
/// The name the library cases give their study (the binary cases print `STUDY` instead).
const NAME: &str = "study.toml";

/// The paper's study with the one occurrence of `from` replaced by `to`.
fn edited(from: &str, to: &str) -> String {
    assert_eq!(
        PAPER.matches(from).count(),
        1,
        "{from:?} must occur exactly once in studies/paper.toml"
    );
    PAPER.replacen(from, to, 1)
}

/// Parses `text`, applies `sets` and opens it through the FMUs: the result.
fn open(text: &str, sets: &[&str]) -> anyhow::Result<Session> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../studies");
    let mut study = Study::parse(NAME, text, &dir, &default_fmu_dir())?;
    study.apply_sets(&sets.iter().map(|s| s.to_string()).collect::<Vec<_>>())?;
    Session::open(study, BackendKind::Fmu)
}

/// Asserts that `text` with `sets` fails with exactly `expected` (one line per problem).
fn assert_error(text: &str, sets: &[&str], expected: &str) {
    match open(text, sets) {
        Ok(_) => panic!("the study was accepted; expected:\n{expected}"),
        Err(e) => assert_eq!(format!("{e:#}"), expected),
    }
}

/// Runs the binary on `text` written to a temporary study file: (exit code, stderr with the
/// file's path replaced by `STUDY`). `args` may hold `STUDY` (the file) and `OUT` (a folder).
fn cli(text: &str, args: &[&str]) -> (Option<i32>, String) {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("study.toml");
    std::fs::write(&file, text).unwrap();
    let path = file.display().to_string();
    let out = dir.path().join("out").display().to_string();
    let args: Vec<&str> = args
        .iter()
        .map(|a| match *a {
            "STUDY" => path.as_str(),
            "OUT" => out.as_str(),
            a => a,
        })
        .collect();
    let o = Command::new(env!("CARGO_BIN_EXE_srths"))
        .args(&args)
        .arg("--fmu-dir")
        .arg(default_fmu_dir())
        .output()
        .unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).replace(&path, "STUDY"),
    )
}

#[test]
fn the_unedited_paper_study_is_valid() {
    let s = open(PAPER, &[]).unwrap_or_else(|e| {
        panic!("{e:#}\n(these tests need the FMUs: run `bash scripts/build-fmus` first)")
    });
    assert!(s.system.warnings.is_empty(), "{:?}", s.system.warnings);
}

// ---------------------------------------------------------------------------------------------
// Through the binary.

#[test]
fn a_toml_syntax_error_is_reported_at_its_line_by_study_check() {
    // The comma after the first connection is missing.
    let text = edited(
        "\"structure.x[1] -> controller.x_ref\",",
        "\"structure.x[1] -> controller.x_ref\"",
    );
    assert_eq!(
        cli(&text, &["study", "check", "STUDY"]),
        (
            Some(1),
            "srths: error: STUDY:18:5: TOML syntax error: invalid array: expected `]`\n".into()
        )
    );
}

#[test]
fn an_unknown_variable_names_the_closest_ones_in_study_check() {
    // The unfed input is the consequence of the same typo, reported with it.
    let text = edited("controller.x_ref", "controller.xref");
    assert_eq!(
        cli(&text, &["study", "check", "STUDY"]),
        (
            Some(1),
            "srths: error: STUDY:17:5: system.connections[0]: unit controller has no variable \
             \"xref\" (closest: \"x_ref\")\n\
             STUDY:34:8: system.units[2].name: input controller.x_ref is not fed by any \
             connection (each input must be fed exactly once)\n"
                .into()
        )
    );
}

#[test]
fn set_with_an_unknown_unit_stops_a_run() {
    let (code, err) = cli(
        PAPER,
        &[
            "run",
            "--study",
            "STUDY",
            "--set",
            "dampr.V_max=1",
            "--out",
            "OUT",
        ],
    );
    assert_eq!(
        (code, err.as_str()),
        (
            Some(1),
            "srths: error: --set dampr.V_max=1: unknown unit \"dampr\" (the units are \
             [\"structure\", \"damper\", \"controller\"] and \"excitation\")\n"
        )
    );
}

// ---------------------------------------------------------------------------------------------
// The system: units, connections, parameters.

#[test]
fn an_unknown_unit_in_a_connection() {
    assert_error(
        &edited(
            "\"controller.u -> damper.u\"",
            "\"controler.u -> damper.u\"",
        ),
        &[],
        "study.toml:19:5: system.connections[2]: unknown unit \"controler\" in controler.u \
         (the units are [\"structure\", \"damper\", \"controller\"] and \"excitation\")",
    );
}

#[test]
fn a_connection_into_an_output() {
    assert_error(
        &edited(
            "    \"damper.f_measured -> structure.f\",\n",
            "    \"damper.f_measured -> structure.f\",\n    \"structure.x[2] -> damper.x_m\",\n",
        ),
        &[],
        "study.toml:21:5: system.connections[4]: damper.x_m is an output, but the destination \
         of a connection must be an input",
    );
}

#[test]
fn an_input_fed_twice() {
    assert_error(
        &edited(
            "    \"damper.f_measured -> structure.f\",\n",
            "    \"damper.f_measured -> structure.f\",\n    \"structure.x[2] -> damper.u\",\n",
        ),
        &[],
        "study.toml:21:5: system.connections[4]: input damper.u is fed twice (first at \
         study.toml:19:5: system.connections[2])",
    );
}

#[test]
fn an_unconnected_input() {
    assert_error(
        &edited("    \"controller.u -> damper.u\",\n", ""),
        &[],
        "study.toml:29:8: system.units[1].name: input damper.u is not fed by any connection \
         (each input must be fed exactly once)",
    );
}

#[test]
fn a_connection_without_an_arrow() {
    assert_error(
        &edited(
            "\"controller.u -> damper.u\"",
            "\"controller.u => damper.u\"",
        ),
        &[],
        "study.toml:19:5: system.connections[2]: \"controller.u => damper.u\" is not a \
         connection \"unit.output -> unit.input\"",
    );
}

#[test]
fn a_duplicate_unit_name() {
    assert_error(
        &edited("name = \"controller\"", "name = \"damper\""),
        &[],
        "study.toml:34:8: system.units[2].name: unit \"damper\" is defined twice (first at \
         study.toml:30:8: system.units[1].name)",
    );
}

#[test]
fn a_unit_without_its_fmu() {
    assert_error(
        &edited("fmu = \"{fmu_dir}/srths_damper.fmu\"\n", ""),
        &[],
        "study.toml:29:1: system.units[1]: missing key `fmu`",
    );
}

/// The damper's unit table with a `parameters` line.
fn damper_parameters(parameters: &str) -> String {
    edited(
        "fmu = \"{fmu_dir}/srths_damper.fmu\"\n",
        &format!("fmu = \"{{fmu_dir}}/srths_damper.fmu\"\nparameters = {parameters}\n"),
    )
}

#[test]
fn a_parameter_outside_its_declared_range() {
    // The damper declares V_max with min 0 (modelDescription/srths_damper).
    assert_error(
        &damper_parameters("{ V_max = -1 }"),
        &[],
        "study.toml:32:16: system.units[1].parameters.V_max: -1 is outside the declared range \
         [0, 100] of damper.V_max",
    );
}

#[test]
fn a_string_into_a_real_parameter() {
    assert_error(
        &damper_parameters("{ V_max = \"high\" }"),
        &[],
        "study.toml:32:16: system.units[1].parameters.V_max: damper.V_max is of type Real and \
         takes a number, got \"high\"",
    );
}

#[test]
fn an_array_as_a_parameter_value() {
    assert_error(
        &damper_parameters("{ V_max = [2.0] }"),
        &[],
        "study.toml:32:16: system.units[1].parameters.V_max: a parameter value must be a \
         number, a boolean or a string, got an array",
    );
}

#[test]
fn an_unknown_parameter_names_the_closest() {
    assert_error(
        &damper_parameters("{ Vmax = 2.0 }"),
        &[],
        "study.toml:32:16: system.units[1].parameters.Vmax: unit damper has no variable \
         \"Vmax\" (closest: \"V_max\", \"v_m\")",
    );
}

#[test]
fn set_an_unknown_variable_names_the_closest() {
    assert_error(
        PAPER,
        &["damper.Vmax=1"],
        "--set damper.Vmax=1: unit damper has no variable \"Vmax\" (closest: \"V_max\", \"v_m\")",
    );
}

#[test]
fn set_an_output() {
    assert_error(
        PAPER,
        &["damper.f=2"],
        "--set damper.f=2: damper.f is an output, but a variable set by the study or --set must \
         be a parameter",
    );
}

#[test]
fn set_outside_the_declared_range() {
    assert_error(
        PAPER,
        &["damper.V_max=-2"],
        "--set damper.V_max=-2: -2 is outside the declared range [0, 100] of damper.V_max",
    );
}

// ---------------------------------------------------------------------------------------------
// The file's structure: keys and types (serde's errors, with the key named).

#[test]
fn an_unknown_top_level_key() {
    assert_error(
        &edited("title = ", "titel = "),
        &[],
        "study.toml:9:1: titel: unknown key `titel`, expected one of `title`, `system`, \
         `excitation`, `output`, `campaign`, `surrogate`, `realtime`",
    );
}

#[test]
fn an_unknown_key_in_a_section() {
    assert_error(
        &edited("samples = 200", "sample = 200"),
        &[],
        "study.toml:94:1: campaign.sample: unknown key `sample`, expected one of `design`, \
         `samples`, `seed`, `inputs`",
    );
}

#[test]
fn a_string_where_a_number_is_expected() {
    assert_error(
        &edited("samples = 200", "samples = \"200\""),
        &[],
        "study.toml:94:11: campaign.samples: invalid type: string \"200\", expected an integer",
    );
}

#[test]
fn an_unknown_statistic() {
    assert_error(
        &edited("stat = \"j3\"", "stat = \"j4\""),
        &[],
        "study.toml:87:8: output.qoi[4].stat: unknown value `j4`, expected one of `mean_abs`, \
         `peak_abs`, `rms`, `j1`, `j2`, `j3`",
    );
}

// ---------------------------------------------------------------------------------------------
// The excitation and the outputs.

#[test]
fn the_excitation_driving_a_missing_input() {
    // The unfed a_g is the consequence of the same typo, reported with it.
    assert_error(
        &edited(
            "drives = [\"structure.a_g\"]",
            "drives = [\"structure.ag\"]",
        ),
        &[],
        "study.toml:41:11: excitation.drives[0]: unit structure has no variable \"ag\" \
         (closest: \"a_g\")\n\
         study.toml:26:8: system.units[0].name: input structure.a_g is not fed by any \
         connection (each input must be fed exactly once)",
    );
}

#[test]
fn the_excitation_driving_an_output() {
    assert_error(
        &edited(
            "drives = [\"structure.a_g\"]",
            "drives = [\"structure.a_g\", \"structure.x[1]\"]",
        ),
        &[],
        "study.toml:41:28: excitation.drives[1]: structure.x[1] is an output, but the \
         destination of a connection must be an input",
    );
}

#[test]
fn a_qoi_on_an_unrecorded_signal() {
    // The QoI names the variable, not the recorded column f_measured_N.
    assert_error(
        &edited("signal = \"f_N\"", "signal = \"f_measured\""),
        &[],
        "study.toml:68:10: output.qoi[1].signal: signal \"f_measured\" is not recorded (the \
         recorded signals are [\"a_g_m_s2\", \"x1_m\", \"x2_m\", \"x3_m\", \"x_m_m\", \"u_m\", \
         \"f_N\", \"f_measured_N\", \"voltage_V\"])",
    );
}

#[test]
fn a_recorded_signal_from_an_unknown_variable() {
    assert_error(
        &edited("from = \"damper.voltage\"", "from = \"damper.volt\""),
        &[],
        "study.toml:54:36: output.signals[8].from: unit damper has no variable \"volt\" \
         (closest: \"voltage\")",
    );
}

// ---------------------------------------------------------------------------------------------
// The campaign and the surrogate.

/// The column length's distribution (campaign.inputs[1]) replaced by `d`.
fn column_length_distribution(d: &str) -> String {
    edited("{ kind = \"lognormal\", mean = 0.635, std = 0.127 }", d)
}

#[test]
fn a_negative_std() {
    assert_error(
        &edited("std = 0.127", "std = -0.127"),
        &[],
        "study.toml:107:16: campaign.inputs[1].distribution: lognormal std must be finite and > \
         0, got -0.127",
    );
}

#[test]
fn a_uniform_with_lower_above_upper() {
    assert_error(
        &column_length_distribution("{ kind = \"uniform\", lower = 0.9, upper = 0.5 }"),
        &[],
        "study.toml:107:16: campaign.inputs[1].distribution: uniform bounds must be finite with \
         upper > lower, got [0.9, 0.5]",
    );
}

#[test]
fn an_unknown_distribution_kind() {
    assert_error(
        &column_length_distribution("{ kind = \"lognormel\", mean = 0.635, std = 0.127 }"),
        &[],
        "study.toml:107:25: campaign.inputs[1].distribution.kind: unknown value `lognormel`, \
         expected one of `lognormal`, `normal`, `uniform`, `truncated_normal`",
    );
}

#[test]
fn an_unknown_distribution_parameter() {
    assert_error(
        &column_length_distribution("{ kind = \"lognormal\", mean = 0.635, sd = 0.127 }"),
        &[],
        "study.toml:107:52: campaign.inputs[1].distribution.sd: unknown key `sd`, expected \
         `mean` or `std`",
    );
}

#[test]
fn a_bounded_distribution_leaving_the_declared_range() {
    // k_wa declares min 0.
    assert_error(
        &edited(
            "{ kind = \"lognormal\", mean = 60.11, std = 12.022 }",
            "{ kind = \"uniform\", lower = -10.0, upper = 100.0 }",
        ),
        &[],
        "study.toml:130:10: campaign.inputs[5].target: the distribution's support [-10, 100] \
         leaves the declared range [0, 10000000] of damper.k_wa",
    );
}

#[test]
fn an_unbounded_distribution_that_can_leave_the_declared_range_is_a_warning() {
    let s = open(
        &edited(
            "{ kind = \"lognormal\", mean = 60.11, std = 12.022 }",
            "{ kind = \"normal\", mean = 60.11, std = 30.0 }",
        ),
        &[],
    )
    .unwrap();
    assert_eq!(
        s.system.warnings,
        [
            "study.toml:130:10: campaign.inputs[5].target: a sample falls outside the declared \
          range [0, 10000000] of damper.k_wa with probability 2.255e-2; such runs fail"
        ]
    );
}

#[test]
fn a_campaign_input_on_a_calculated_parameter() {
    assert_error(
        &edited(
            "target = \"structure.zeta\"",
            "target = \"structure.omega[1]\"",
        ),
        &[],
        "study.toml:118:10: campaign.inputs[3].target: structure.omega[1] is a \
         calculatedParameter, but an uncertain input must be a parameter",
    );
}

#[test]
fn a_campaign_input_on_an_output() {
    assert_error(
        &edited("target = \"structure.zeta\"", "target = \"structure.x[1]\""),
        &[],
        "study.toml:118:10: campaign.inputs[3].target: structure.x[1] is an output, but an \
         uncertain input must be a parameter",
    );
}

#[test]
fn a_campaign_input_on_an_integer_parameter() {
    assert_error(
        &edited(
            "target = \"structure.zeta\"",
            "target = \"damper.noise_seed\"",
        ),
        &[],
        "study.toml:118:10: campaign.inputs[3].target: damper.noise_seed is of type Integer, \
         but an uncertain input must be Real",
    );
}

#[test]
fn two_campaign_inputs_with_one_column() {
    assert_error(
        &edited("column = \"M\"", "column = \"L_c\""),
        &[],
        "study.toml:111:10: campaign.inputs[2].column: results column \"L_c\" is already the \
         column of the input at study.toml:106:10: campaign.inputs[1].target; each input needs \
         a column of its own",
    );
}

#[test]
fn a_surrogate_qoi_that_is_not_a_qoi() {
    assert_error(
        &edited(
            "qois = [\"qoi_mean_abs_x1\", \"qoi_mean_abs_f\"]",
            "qois = [\"qoi_mean_abs_x1\", \"qoi_mean_abs_F\"]",
        ),
        &[],
        "study.toml:137:28: surrogate.qois[1]: \"qoi_mean_abs_F\" is not a QoI (the QoIs are \
         [\"qoi_mean_abs_x1\", \"qoi_mean_abs_f\", \"J1\", \"J2\", \"J3\"])",
    );
}

#[test]
fn a_reference_index_of_an_unknown_input() {
    assert_error(
        &edited("L_c = 0.8513", "Lc = 0.8513"),
        &[],
        "study.toml:138:54: surrogate.reference.total.Lc: \"Lc\" is not an input column of the \
         campaign (the input columns are [\"L_b\", \"L_c\", \"M\", \"Z\", \"K_xa\", \"K_wa\"])",
    );
}

#[test]
fn an_unknown_built_in_record() {
    assert_error(
        &edited(
            "record = \"builtin:elcentro_1940_ns\"",
            "record = \"builtin:kobe_1995\"",
        ),
        &[],
        "study.toml:38:10: excitation.record: unknown built-in record \"builtin:kobe_1995\" \
         (the built-in record is \"builtin:elcentro_1940_ns\"; anything else is a file path)",
    );
}
