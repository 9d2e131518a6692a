//! Shared by the benches: the thread CPU clock, a best-of-three timer, and the importer's
//! hand-written C test FMU (csrc/test_fmu/integrator.c, whose functions do almost nothing and
//! check nothing) packed as an FMU, to measure the cost of the FMI calls themselves.

use std::io::Write;
use std::path::{Path, PathBuf};

/// CPU time (s) consumed by the calling thread: on a shared machine the wall time includes
/// waiting for the cores, the CPU time does not.
pub fn thread_cpu() -> f64 {
    cpu_time::ThreadTime::now().as_duration().as_secs_f64()
}

/// Thread CPU time (s) per call of `step(k)`, k = 0..calls: the best of three passes after a
/// warm-up of calls / 10.
pub fn best_per_call(calls: usize, mut step: impl FnMut(usize)) -> f64 {
    for k in 0..calls / 10 {
        step(k);
    }
    (0..3)
        .map(|_| {
            let start = thread_cpu();
            for k in 0..calls {
                step(k);
            }
            (thread_cpu() - start) / calls as f64
        })
        .fold(f64::INFINITY, f64::min)
}

/// Writes `integrator.fmu` into `folder` and returns its path.
pub fn integrator_fmu(folder: &Path) -> PathBuf {
    let path = folder.join("integrator.fmu");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    let options = zip::write::SimpleFileOptions::default();
    zip.start_file("modelDescription.xml", options).unwrap();
    zip.write_all(
        br#"<fmiModelDescription fmiVersion="2.0" modelName="integrator" guid="{8c4e810f-3df3-4a00-8276-176fa3c9f000}">
  <CoSimulation modelIdentifier="integrator"/>
  <ModelVariables>
    <ScalarVariable name="k" valueReference="10" causality="parameter" variability="tunable"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="u" valueReference="20" causality="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="x" valueReference="30" causality="output"><Real/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>"#,
    )
    .unwrap();
    let binary = Path::new(env!("SRTHS_IMPORTER_TEST_BINARIES")).join("integrator.so");
    zip.start_file("binaries/linux64/integrator.so", options)
        .unwrap();
    zip.write_all(&std::fs::read(binary).unwrap()).unwrap();
    zip.finish().unwrap();
    path
}

/// An instance of `fmu` set up and initialized (fmi2DoStep is allowed only after
/// fmi2ExitInitializationMode: the importer refuses it before).
pub fn initialized(fmu: &srths::importer::Fmu, name: &str) -> srths::importer::Instance {
    let mut instance = fmu.instantiate(name, false).unwrap();
    instance.setup_experiment(0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.exit_initialization_mode().unwrap();
    instance
}
