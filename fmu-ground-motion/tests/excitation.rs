//! The ground-motion FMU, run in-process through `srths_fmi::Instance` (the same state machine
//! as the C ABI), plays the master's excitation bit for bit: the built-in record, the same
//! record from resources/, an AT2 file by absolute path, at the 4096 Hz step and at libcosim's
//! 244,140 ns; a bad record fails the initialisation naming file and line.

use fmu_ground_motion::fmu::{
    COLUMN, DURATION, END_TIME, FORMAT, GroundMotionFmu, INTENSITY, PGA, RECORD, RECORD_END, TAIL,
    UNITS,
};
use srths_fmi::{FmiError, Instance, description::guid};
use srths_record::record::{BUILT_IN_RECORD, DEFAULT_RECORD_TEXT};
use srths_record::{AccelUnit, Excitation, ExcitationSettings, Record, RecordFormat};
use std::path::Path;

const A_G: u32 = fmu_ground_motion::fmu::A_G.vr();

/// An instance with `resources` as its folder and the parameters set, in initialisation mode.
fn instance(
    resources: Option<&Path>,
    record: &str,
    strings: &[(u32, &str)],
    reals: &[(u32, f64)],
) -> Instance<GroundMotionFmu> {
    let mut fmu = Instance::<GroundMotionFmu>::new("gm", &guid::<GroundMotionFmu>(), true, true)
        .expect("instantiate");
    fmu.set_resources(resources.map(Path::to_path_buf));
    fmu.setup_experiment(0.0, None).unwrap();
    fmu.enter_initialization_mode().unwrap();
    fmu.set_string(&[RECORD.vr], &[record]).unwrap();
    for &(vr, s) in strings {
        fmu.set_string(&[vr], &[s]).unwrap();
    }
    for &(vr, x) in reals {
        fmu.set_real(&[vr], &[x]).unwrap();
    }
    fmu
}

fn real(fmu: &mut Instance<GroundMotionFmu>, vr: u32) -> f64 {
    let mut y = [0.0];
    fmu.get_real(&[vr], &mut y).unwrap();
    y[0]
}

/// Runs the FMU over every sample of `want` at `step` and compares the bits of a_g.
fn assert_plays(mut fmu: Instance<GroundMotionFmu>, want: &Excitation) {
    fmu.exit_initialization_mode().unwrap();
    let h = want.step;
    for (k, w) in want.accel.iter().enumerate() {
        let a = real(&mut fmu, A_G);
        assert_eq!(
            a.to_bits(),
            w.to_bits(),
            "sample {k}: {a} vs the master's {w}"
        );
        if k + 1 < want.accel.len() {
            fmu.do_step(k as f64 * h, h).unwrap();
        }
    }
}

fn settings(intensity: f64, tail: f64, duration: Option<f64>, step: f64) -> ExcitationSettings {
    ExcitationSettings {
        intensity,
        tail,
        max_duration: duration,
        step,
    }
}

#[test]
fn the_built_in_record_at_the_paper_settings_is_the_masters_excitation() {
    let want = Excitation::new(
        &Record::default_record(),
        &settings(0.4, 10.0, None, srths_numerics::SIM_STEP),
    )
    .unwrap();
    let mut fmu = instance(
        None,
        BUILT_IN_RECORD,
        &[],
        &[(INTENSITY.vr, 0.4), (TAIL.vr, 10.0)],
    );
    fmu.exit_initialization_mode().unwrap();
    assert_eq!(real(&mut fmu, RECORD_END.vr), want.record_end);
    assert_eq!(real(&mut fmu, END_TIME.vr), want.record_end + 10.0);
    assert_eq!(real(&mut fmu, PGA.vr), 0.4 * Record::default_record().pga());
    fmu.reset().unwrap();
    fmu.setup_experiment(0.0, None).unwrap();
    fmu.enter_initialization_mode().unwrap();
    fmu.set_real(&[INTENSITY.vr, TAIL.vr], &[0.4, 10.0])
        .unwrap();
    assert_plays(fmu, &want);
}

#[test]
fn the_record_from_resources_and_an_absolute_at2_play_as_in_the_master() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("elcentro_1940_ns.txt"), DEFAULT_RECORD_TEXT).unwrap();
    // 0.2 s cut, 0.5 s tail, at libcosim's 244,140 ns step (not a binary fraction).
    let step = 244_140e-9;
    let want = Excitation::new(
        &Record::default_record(),
        &settings(0.7, 0.5, Some(0.2), step),
    )
    .unwrap();
    let fmu = instance(
        Some(dir.path()),
        "elcentro_1940_ns.txt",
        &[],
        &[(INTENSITY.vr, 0.7), (TAIL.vr, 0.5), (DURATION.vr, 0.2)],
    );
    assert_plays(fmu, &want);

    let at2 = dir.path().join("r.AT2");
    std::fs::write(
        &at2,
        "PEER\r\nevent\r\nG\r\nNPTS=    7, DT=   .0100 SEC\r\n.1E-01  .2E-01 -.3E-01  .4E-01\r\n\
         -.5E-01  .6E-01  .7E-01\r\n",
    )
    .unwrap();
    let record = Record::read(&at2, RecordFormat::Auto, AccelUnit::G, 1).unwrap();
    let want = Excitation::new(&record, &settings(1.0, 0.05, None, 1.0 / 4096.0)).unwrap();
    let fmu = instance(None, at2.to_str().unwrap(), &[], &[(TAIL.vr, 0.05)]);
    assert_plays(fmu, &want);

    // A text record in cm/s^2 in its third column.
    let txt = dir.path().join("cm.csv");
    std::fs::write(&txt, "0,9,1\n0.01,9,-2\n0.02,9,3\n").unwrap();
    let record = Record::read(&txt, RecordFormat::Text, AccelUnit::CmPerS2, 2).unwrap();
    let want = Excitation::new(&record, &settings(1.0, 0.0, None, 1.0 / 4096.0)).unwrap();
    let mut fmu = instance(
        None,
        txt.to_str().unwrap(),
        &[(FORMAT.vr, "text"), (UNITS.vr, "cm/s2")],
        &[],
    );
    fmu.set_integer(&[COLUMN.vr], &[2]).unwrap();
    assert_plays(fmu, &want);
}

fn init_error(fmu: &mut Instance<GroundMotionFmu>) -> String {
    let e: FmiError = fmu.exit_initialization_mode().unwrap_err();
    assert_eq!(e.status, srths_fmi::Status::Error);
    e.message
}

#[test]
fn a_bad_record_fails_the_initialisation_naming_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.txt"), "0 0\n0.02 1\n0.04 x\n").unwrap();
    let mut fmu = instance(Some(dir.path()), "bad.txt", &[], &[]);
    let e = init_error(&mut fmu);
    assert!(e.contains("bad.txt") && e.contains("line 3"), "{e}");
    let mut fmu = instance(Some(dir.path()), "missing.txt", &[], &[]);
    let e = init_error(&mut fmu);
    assert!(e.contains("missing.txt"), "{e}");
    let mut fmu = instance(Some(dir.path()), "bad.txt", &[(UNITS.vr, "furlong")], &[]);
    let e = init_error(&mut fmu);
    assert!(e.contains("'units'") && e.contains("furlong"), "{e}");
    let mut fmu = instance(None, "bad.txt", &[], &[]);
    let e = init_error(&mut fmu);
    assert!(e.contains("resource location"), "{e}");
}
