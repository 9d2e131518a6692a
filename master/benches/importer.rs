//! Cost of the FMI boundary: one communication step of the structure FMU through the importer
//! (fmi2SetReal of a_g and f, fmi2DoStep, fmi2GetReal of the nine outputs) against the same step
//! of the plain Rust `fmu_structure::Structure`. Needs build/fmus/srths_structure.fmu
//! (`bash scripts/build-fmus`). Figures are per-thread CPU time (the machine is shared), best of
//! three passes.

use std::hint::black_box;

use fmu_structure::{Structure, StructureParams};
use srths::importer::Fmu;

mod common;

const H: f64 = 1.0 / 4096.0;
const STEPS: usize = 1_000_000;

fn input(n: usize) -> f64 {
    black_box((n & 1023) as f64 * 1e-3 - 0.5)
}

/// set 2 / step / get 3 through the importer on the hand-written C test FMU
/// (csrc/test_fmu/integrator.c, whose functions do almost nothing): the importer's own floor.
fn importer_floor() -> f64 {
    let folder = tempfile::tempdir().unwrap();
    let path = common::integrator_fmu(folder.path());
    let fmu = Fmu::open(&path).unwrap();
    let refs = ["k", "u", "x"].map(|name| fmu.real_ref(name).unwrap());
    let mut instance = common::initialized(&fmu, "floor");
    let mut values = [0.0; 3];
    common::best_per_call(STEPS, |n| {
        instance.set_real(&refs[..2], &[1.0, input(n)]).unwrap();
        instance.do_step(n as f64 * H, H).unwrap();
        instance.get_real(&refs, &mut values).unwrap();
        black_box(&values);
    })
}

fn main() {
    let dir = std::env::var_os("SRTHS_FMU_DIR")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| concat!(env!("CARGO_MANIFEST_DIR"), "/../build/fmus").into());
    let path = dir.join("srths_structure.fmu");
    let fmu = Fmu::open(&path).unwrap_or_else(|e| {
        panic!("{e} (build the FMUs first: bash scripts/build-fmus)");
    });
    let inputs = [fmu.real_ref("a_g").unwrap(), fmu.real_ref("f").unwrap()];
    let outputs: Vec<u32> = ["x", "v", "a"]
        .iter()
        .flat_map(|q| (1..=3).map(move |i| format!("{q}[{i}]")))
        .map(|name| fmu.real_ref(&name).unwrap())
        .collect();
    let mut instance = fmu.instantiate("bench", false).unwrap();
    instance.setup_experiment(0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.exit_initialization_mode().unwrap();
    let mut values = [0.0; 9];
    // The FMU checks that each step starts where the last ended: count steps across passes.
    let mut done = 0u64;
    let through_fmu = common::best_per_call(STEPS, |n| {
        instance.set_real(&inputs, &[input(n), 50.0]).unwrap();
        instance.do_step(done as f64 * H, H).unwrap();
        done += 1;
        instance.get_real(&outputs, &mut values).unwrap();
        black_box(&values);
    });

    let x1 = [outputs[0]];
    let mut one = [0.0];
    let get_one = common::best_per_call(STEPS, |_| {
        instance.get_real(&x1, &mut one).unwrap();
        black_box(&one);
    });
    let f_ref = [inputs[1]];
    let set_one = common::best_per_call(STEPS, |n| {
        instance.set_real(&f_ref, &[input(n)]).unwrap();
    });
    println!(
        "per call on the structure FMU: fmi2GetReal of 1 (no recalculation) {:.1} ns, fmi2SetReal of 1 {:.1} ns",
        get_one * 1e9,
        set_one * 1e9
    );

    let mut plain = Structure::new(&StructureParams::NOMINAL).unwrap();
    let direct = common::best_per_call(STEPS, |n| {
        let a_g = input(n);
        plain.step(a_g, 50.0, H);
        let (x, v, a) = (
            plain.displacements(),
            plain.velocities(),
            plain.accelerations(a_g, 50.0),
        );
        black_box((x, v, a));
    });

    println!(
        "structure step through the importer (set 2, step, get 9): {:.1} ns",
        through_fmu * 1e9
    );
    println!(
        "same step of the plain Rust Structure:                     {:.1} ns",
        direct * 1e9
    );
    println!(
        "importer floor (C test FMU, set 2, step, get 3):          {:.1} ns",
        importer_floor() * 1e9
    );
    println!(
        "FMI boundary overhead: {:.1} ns per step ({:.2}x); at 4096 Hz that is {:.3} % of one core",
        (through_fmu - direct) * 1e9,
        through_fmu / direct,
        (through_fmu - direct) * 4096.0 * 100.0
    );
}
