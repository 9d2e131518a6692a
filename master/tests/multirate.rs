//! The coupling's algorithm options written in a study: per-unit decimation (a multi-rate
//! Jacobi scheme) and scheduled overrides. Each test states an identity the algorithm must
//! satisfy exactly, on the paper's hybrid model in-process (the same models as the FMUs).

use srths::study::Study;
use srths::{BackendKind, Session};
use std::path::Path;

const PAPER: &str = include_str!("../../studies/paper.toml");

/// The study `text` with `sets` applied, in-process.
fn open(text: &str, sets: &[&str]) -> Session {
    let mut study = Study::parse("test.toml", text, Path::new("."), Path::new("/nowhere"))
        .unwrap_or_else(|e| panic!("{e:#}"));
    study
        .apply_sets(&sets.iter().map(|s| s.to_string()).collect::<Vec<_>>())
        .unwrap();
    Session::open(study, BackendKind::Rust).unwrap_or_else(|e| panic!("{e:#}"))
}

const SHORT: [&str; 2] = ["excitation.duration=3", "excitation.tail=0"];

#[test]
fn every_unit_decimated_by_four_is_the_run_at_four_times_the_step() {
    // With every unit stepped every 4 base steps of 2^-12 s, the units see exactly what they
    // see in a run at 2^-10 s: the same inputs at the same times (the excitation sampled at
    // 4k 2^-12 = k 2^-10 s), steps of 2^-10 s. Between its points each output is held.
    let decimated = PAPER.replace(
        "fmu = \"{fmu_dir}/srths_",
        "decimation = 4\nfmu = \"{fmu_dir}/srths_",
    );
    assert_eq!(decimated.matches("decimation = 4").count(), 3);
    let coarse = PAPER.replace("step = 0.000244140625", "step = 0.0009765625");
    let fine = open(&decimated, &SHORT).nominal_run().unwrap().series;
    let coarse = open(&coarse, &SHORT).nominal_run().unwrap().series;
    assert_eq!(fine.names, coarse.names);
    assert_eq!(coarse.time.len(), 3 * 1024 + 1);
    assert_eq!(fine.time.len(), 3 * 4096 + 1);
    for (name, (f, c)) in fine
        .names
        .iter()
        .zip(fine.columns.iter().zip(&coarse.columns))
    {
        for (k, ck) in c.iter().enumerate() {
            assert_eq!(
                f[4 * k].to_bits(),
                ck.to_bits(),
                "{name} at coarse step {k}: {} vs {ck}",
                f[4 * k]
            );
            if name != "a_g_m_s2" && k + 1 < c.len() {
                // Held between the units' points (the excitation is not decimated).
                for j in 1..4 {
                    assert_eq!(
                        f[4 * k + j].to_bits(),
                        ck.to_bits(),
                        "{name} held at {k}+{j}"
                    );
                }
            }
        }
    }
    // And the scheme is not the plain one: the controller's command at 1024 Hz differs.
    let plain = open(PAPER, &SHORT).nominal_run().unwrap().series;
    assert_ne!(plain.column("u_m").unwrap(), fine.column("u_m").unwrap());
}

#[test]
fn an_override_of_the_damper_force_over_the_whole_run_is_the_bare_frame() {
    // Holding structure.f at 0 N for the whole run leaves the frame alone under the ground
    // motion: the coupled run equals the frame model stepped directly, a_g(t_k) and f = 0
    // held over each step.
    let overridden = format!(
        "{PAPER}\n[[system.overrides]]\ninput = \"structure.f\"\nvalue = 0.0\nfrom = 0.0\nuntil = 1e6\n"
    );
    let s = open(&overridden, &SHORT);
    assert!(
        s.system.table().contains("overrides:\n  structure.f"),
        "{}",
        s.system.table()
    );
    let run = s.nominal_run().unwrap().series;
    let e = srths::excitation::Excitation::new(&s.record, &s.system.excitation_for(None)).unwrap();
    let mut frame = fmu_structure::structure::Structure::new(&Default::default()).unwrap();
    let mut x1 = Vec::with_capacity(e.accel.len());
    for a_g in &e.accel {
        x1.push(frame.displacements()[0]);
        frame.step(*a_g, 0.0, e.step);
    }
    assert_eq!(run.column("x1_m").unwrap(), x1);
    let with_damper = open(PAPER, &SHORT).nominal_run().unwrap().series;
    assert_ne!(with_damper.column("x1_m").unwrap(), x1);
}

#[test]
fn an_override_window_changes_the_run_from_its_start_only() {
    // A sensor fault from 1 s to 2 s: the run equals the plain one before 1 s and differs
    // after it.
    let faulty = format!(
        "{PAPER}\n[[system.overrides]]\ninput = \"controller.x_meas\"\nvalue = 0.0\nfrom = 1.0\nuntil = 2.0\n"
    );
    let a = open(&faulty, &SHORT).nominal_run().unwrap().series;
    let b = open(PAPER, &SHORT).nominal_run().unwrap().series;
    let (ua, ub) = (a.column("u_m").unwrap(), b.column("u_m").unwrap());
    // The fault is first seen at t = 1 s (tick 4096) and the command changes at the next
    // control update, so everything up to and including t = 1 s agrees.
    assert_eq!(ua[..=4096], ub[..=4096]);
    assert_ne!(ua[4096..8192], ub[4096..8192]);
}

#[test]
fn bad_options_are_named_with_their_place() {
    let cases = [
        (
            PAPER.replacen(
                "fmu = \"{fmu_dir}/srths_damper",
                "decimation = 0\nfmu = \"{fmu_dir}/srths_damper",
                1,
            ),
            "test.toml:31:14: system.units[1].decimation: the decimation is a whole number of steps, at least 1",
        ),
        (
            format!(
                "{PAPER}\n[[system.overrides]]\ninput = \"damper.u_x\"\nvalue = 0.0\nfrom = 0.0\nuntil = 1.0\n"
            ),
            "test.toml:151:9: system.overrides[0].input: damper.u_x is not fed by a connection, so there is nothing to override",
        ),
        (
            format!(
                "{PAPER}\n[[system.overrides]]\ninput = \"damper.u\"\nvalue = 0.0\nfrom = 2.0\nuntil = 1.0\n"
            ),
            "test.toml:154:9: system.overrides[0].until: until (1 s) must be finite and after from (2 s)",
        ),
    ];
    for (text, expected) in cases {
        let e = Study::parse("test.toml", &text, Path::new("."), Path::new("/nowhere"))
            .expect_err("refused");
        assert_eq!(format!("{e:#}"), expected);
    }
}
