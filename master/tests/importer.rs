//! The importer on the packaged structure FMU (build/fmus/srths_structure.fmu, made by
//! `scripts/build-fmus`): the FMU run through the importer must give bit for bit what the plain
//! Rust `fmu_structure::Structure` gives (same code, same floating-point operations).

mod importer_common;
use importer_common as common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use fmu_structure::{Structure, StructureParams};
use srths::importer::{Causality, Fmu, Instance, ValueReference};

const H: f64 = 1.0 / 4096.0;

/// Counts this thread's heap allocations, to prove the hot path allocates nothing.
struct CountingAllocator;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator; the counter is a const-initialised thread-local Cell
// (no allocation, no lazy initialisation).
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

/// Value references of the structure's inputs and outputs, resolved by name.
struct Refs {
    inputs: [ValueReference; 2],
    /// x[1..3], v[1..3], a[1..3]
    outputs: [ValueReference; 9],
}

fn refs(fmu: &Fmu) -> Refs {
    let output = |name: String| fmu.real_ref(&name).unwrap();
    let names = ["x", "v", "a"];
    let mut outputs = [0; 9];
    for (k, slot) in outputs.iter_mut().enumerate() {
        *slot = output(format!("{}[{}]", names[k / 3], k % 3 + 1));
    }
    Refs {
        inputs: [fmu.real_ref("a_g").unwrap(), fmu.real_ref("f").unwrap()],
        outputs,
    }
}

fn open() -> Fmu {
    Fmu::open(common::packaged_fmu("srths_structure.fmu")).unwrap()
}

/// Instantiates and initialises with the given parameters set by name before initialisation.
fn initialized(fmu: &Fmu, name: &str, parameters: &[(&str, f64)]) -> Instance {
    let mut instance = fmu.instantiate(name, false).unwrap();
    instance.setup_experiment(0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    for &(parameter, value) in parameters {
        instance
            .set_real(&[fmu.real_ref(parameter).unwrap()], &[value])
            .unwrap();
    }
    instance.exit_initialization_mode().unwrap();
    instance
}

/// The plain-Rust outputs in the FMU's output order.
fn reference_outputs(s: &Structure, a_g: f64, f: f64) -> [f64; 9] {
    let (x, v, a) = (s.displacements(), s.velocities(), s.accelerations(a_g, f));
    [x[0], x[1], x[2], v[0], v[1], v[2], a[0], a[1], a[2]]
}

/// Runs `steps` steps of the FMU and of the plain Rust structure with inputs `input(n)` held over
/// step n, and asserts identical outputs after every step.
fn assert_same_run(
    instance: &mut Instance,
    refs: &Refs,
    params: &StructureParams,
    steps: usize,
    input: impl Fn(usize) -> [f64; 2],
) -> [f64; 9] {
    let mut plain = Structure::new(params).unwrap();
    let mut outputs = [0.0; 9];
    let mut t = 0.0;
    for n in 0..steps {
        let [a_g, f] = input(n);
        instance.set_real(&refs.inputs, &[a_g, f]).unwrap();
        instance.do_step(t, H).unwrap();
        t += H;
        plain.step(a_g, f, H);
        instance.get_real(&refs.outputs, &mut outputs).unwrap();
        let expected = reference_outputs(&plain, a_g, f);
        assert_eq!(
            outputs.map(f64::to_bits),
            expected.map(f64::to_bits),
            "step {n}: FMU {outputs:?} vs plain Rust {expected:?}"
        );
    }
    outputs
}

#[test]
fn the_model_description_is_read_by_name() {
    let fmu = open();
    let md = fmu.model_description();
    assert_eq!(md.model_identifier(), "srths_structure");
    assert_eq!(md.default_experiment.unwrap().step_size, Some(H));
    let a_g = fmu.variable("a_g").unwrap();
    assert_eq!(
        (a_g.causality, a_g.unit()),
        (Causality::Input, Some("m/s2"))
    );
    assert_eq!(fmu.variable("x[1]").unwrap().causality, Causality::Output);
    assert_eq!(
        fmu.variable("m").unwrap().real_start(),
        Some(StructureParams::NOMINAL.m)
    );
    assert_eq!(
        fmu.variable("omega[1]").unwrap().causality,
        Causality::CalculatedParameter
    );
}

#[test]
fn constant_ground_acceleration_matches_plain_rust_bit_for_bit() {
    let fmu = open();
    let refs = refs(&fmu);
    let mut instance = initialized(&fmu, "structure", &[]);
    let last = assert_same_run(&mut instance, &refs, &StructureParams::NOMINAL, 400, |_| {
        [0.4 * 9.81, 0.0]
    });
    // The run is not trivial: floor 1 moved (a constant a_g > 0 pushes the frame backwards).
    assert!(last[0] < -1e-5, "x[1] = {} m", last[0]);
    // Natural frequencies agree too.
    let omega: Vec<ValueReference> = (1..=3)
        .map(|i| fmu.real_ref(&format!("omega[{i}]")).unwrap())
        .collect();
    let mut w = [0.0; 3];
    instance.get_real(&omega, &mut w).unwrap();
    let plain = Structure::new(&StructureParams::NOMINAL).unwrap();
    assert_eq!(w, plain.matrices().omega.as_slice());
    instance.terminate().unwrap();
}

#[test]
fn campaign_parameters_set_by_name_and_a_damper_force_give_the_same_run() {
    let fmu = open();
    let refs = refs(&fmu);
    let params = StructureParams {
        l_b: 0.8,
        l_c: 0.6,
        m: 1100.0,
        zeta: 0.03,
        ..StructureParams::NOMINAL
    };
    let mut instance = initialized(
        &fmu,
        "campaign",
        &[
            ("L_b", params.l_b),
            ("L_c", params.l_c),
            ("m", params.m),
            ("zeta", params.zeta),
        ],
    );
    assert_same_run(&mut instance, &refs, &params, 300, |n| {
        let t = n as f64 * H;
        [
            2.0 * (2.0 * std::f64::consts::PI * 3.0 * t).sin(),
            -150.0 * (2.0 * std::f64::consts::PI * 5.0 * t).cos(),
        ]
    });
}

#[test]
fn the_hot_path_does_not_allocate() {
    let fmu = open();
    let refs = refs(&fmu);
    let mut instance = initialized(&fmu, "hot", &[]);
    let mut outputs = [0.0; 9];
    let mut t = 0.0;
    let before = allocations();
    for _ in 0..1000 {
        instance.set_real(&refs.inputs, &[1.0, 10.0]).unwrap();
        instance.do_step(t, H).unwrap();
        instance.get_real(&refs.outputs, &mut outputs).unwrap();
        t += H;
    }
    assert_eq!(
        allocations() - before,
        0,
        "set_real/do_step/get_real allocated on the master side"
    );
    assert!(outputs[0] != 0.0);
    // The counter does see master-side allocations (here, fmi2GetString's copies).
    let before = allocations();
    let _ = instance.get_string(&[]).unwrap();
    let boxed = std::hint::black_box(Box::new(1u8));
    assert!(allocations() > before && *boxed == 1);
}

#[test]
fn fmu_state_rollback_reproduces_the_run() {
    let fmu = open();
    let refs = refs(&fmu);
    let mut instance = initialized(&fmu, "rollback", &[]);
    let run = |instance: &mut Instance, from: usize, to: usize| {
        let mut outputs = [0.0; 9];
        for n in from..to {
            let a_g = (n as f64 * 0.01).sin();
            instance.set_real(&refs.inputs, &[a_g, 0.0]).unwrap();
            instance
                .do_step_with_rollback(n as f64 * H, H, true)
                .unwrap();
        }
        instance.get_real(&refs.outputs, &mut outputs).unwrap();
        outputs
    };
    run(&mut instance, 0, 100);
    let saved = instance.get_fmu_state().unwrap();
    let bytes = instance.serialize_fmu_state(&saved).unwrap();
    let first = run(&mut instance, 100, 200);
    instance.set_fmu_state(&saved).unwrap();
    assert_eq!(run(&mut instance, 100, 200), first, "restored state");
    let mut other = initialized(&fmu, "restored", &[]);
    let restored = other.deserialize_fmu_state(&bytes).unwrap();
    other.set_fmu_state(&restored).unwrap();
    assert_eq!(run(&mut other, 100, 200), first, "deserialised state");
}

#[test]
fn an_invalid_parameter_is_an_error_naming_instance_function_and_reason() {
    let fmu = open();
    let mut instance = fmu.instantiate("bad mass", false).unwrap();
    instance.setup_experiment(0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    let m = fmu.real_ref("m").unwrap();
    let text = instance.set_real(&[m], &[-5.0]).unwrap_err().to_string();
    assert!(
        text.starts_with("instance \"bad mass\": fmi2SetReal returned fmi2Error; FMU log: ")
            && text.contains("-5 is outside"),
        "{text}"
    );
}

#[test]
fn independent_instances_run_in_parallel_threads() {
    let fmu = open();
    let refs = refs(&fmu);
    let workers: Vec<_> = [0.5, -1.0]
        .into_iter()
        .map(|a_g| {
            // Each worker owns its own Fmu (own copy of the binary) and instance.
            let path = fmu.path().to_owned();
            let (inputs, outputs) = (refs.inputs, refs.outputs);
            std::thread::spawn(move || {
                let fmu = Fmu::open(path).unwrap();
                let mut instance = initialized(&fmu, "worker", &[]);
                let refs = Refs { inputs, outputs };
                assert_same_run(&mut instance, &refs, &StructureParams::NOMINAL, 200, |_| {
                    [a_g, 0.0]
                })
            })
        })
        .collect();
    let results: Vec<[f64; 9]> = workers.into_iter().map(|w| w.join().unwrap()).collect();
    // Linear structure: the response scales with the constant input.
    assert_eq!(results[1][0], results[0][0] * -2.0);
}

/// The importer refuses, without calling the FMU, what the FMI 2.0 CS state machine forbids:
/// the packaged structure FMU is never stepped before initialization or after fmi2Terminate.
#[test]
fn calls_out_of_order_are_refused_before_they_reach_the_fmu() {
    use srths::importer::{Call, ImportError, InstanceState};
    let fmu = open();
    let refs = refs(&fmu);
    let mut instance = fmu.instantiate("out of order", false).unwrap();
    let refused = |result: Result<(), ImportError>, call: Call, state: InstanceState| {
        let error = result.unwrap_err();
        assert!(
            matches!(error, ImportError::CallOrder { call: c, state: s, .. } if c == call && s == state),
            "{error}"
        );
    };
    refused(
        instance.do_step(0.0, H),
        Call::DoStep,
        InstanceState::Instantiated,
    );
    refused(
        instance.get_real(&refs.outputs[..1], &mut [0.0]),
        Call::GetReal,
        InstanceState::Instantiated,
    );
    instance.setup_experiment(0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    refused(
        instance.do_step(0.0, H),
        Call::DoStep,
        InstanceState::InitializationMode,
    );
    instance.exit_initialization_mode().unwrap();
    // The FMU checks that each step starts where the last ended: the refused steps never ran.
    instance.do_step(0.0, H).unwrap();
    instance.terminate().unwrap();
    refused(
        instance.do_step(H, H),
        Call::DoStep,
        InstanceState::Terminated,
    );
}
