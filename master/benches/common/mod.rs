//! Shared by the benches: the importer's hand-written C test FMU (csrc/test_fmu/integrator.c,
//! whose functions do almost nothing and check nothing) packed as an FMU, to measure the cost
//! of the FMI calls themselves.

use std::io::Write;
use std::path::{Path, PathBuf};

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
