//! The FMU back end: any FMI 2.0 Co-Simulation FMUs, one per unit of the study, loaded with
//! [`crate::importer`]. Variables are resolved by name from each model description; nothing
//! assumes a value reference, and nothing here knows which models the FMUs hold.

use crate::backend::{Backend, UnitFactory};
use crate::importer::{Fmu, Instance, ModelDescription, UnpackedFmu};
use crate::study::UnitSpec;
use crate::substructure::{
    Direction, Substructure, ValueType, VarHandle, resolve_real, resolve_variable,
};
use crate::system::{Assignment, TypedValue};
use anyhow::{Context, Result, bail};
use sha2::{Digest, Sha256};
use std::path::PathBuf;
use std::sync::Arc;

/// The default FMU folder: `build/fmus` under the workspace root (where `scripts/build-fmus`
/// puts them), fixed at compile time; override with `--fmu-dir` or `$SRTHS_FMU_DIR`.
pub const DEFAULT_FMU_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../build/fmus");

/// `$SRTHS_FMU_DIR` if set (as `scripts/build-fmus` honours it), else [`DEFAULT_FMU_DIR`].
pub fn default_fmu_dir() -> PathBuf {
    std::env::var_os("SRTHS_FMU_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(DEFAULT_FMU_DIR))
}

/// One initialised FMU instance as a coupled unit.
struct FmuUnit {
    name: String,
    fmu: Arc<Fmu>,
    instance: Instance,
}

impl Substructure for FmuUnit {
    fn name(&self) -> &str {
        &self.name
    }
    fn input(&self, var: &str) -> Result<VarHandle> {
        resolve_real(
            self.fmu.model_description(),
            &self.name,
            var,
            Direction::Input,
        )
    }
    fn output(&self, var: &str) -> Result<VarHandle> {
        resolve_real(
            self.fmu.model_description(),
            &self.name,
            var,
            Direction::Output,
        )
    }
    fn variable(&self, var: &str, dir: Direction) -> Result<(VarHandle, ValueType)> {
        resolve_variable(self.fmu.model_description(), &self.name, var, dir)
    }
    fn set_inputs(&mut self, handles: &[VarHandle], values: &[f64]) -> Result<()> {
        Ok(self
            .instance
            .set_real(VarHandle::as_u32s(handles), values)?)
    }
    fn get_outputs(&mut self, handles: &[VarHandle], values: &mut [f64]) -> Result<()> {
        Ok(self
            .instance
            .get_real(VarHandle::as_u32s(handles), values)?)
    }
    fn set_integers(&mut self, handles: &[VarHandle], values: &[i32]) -> Result<()> {
        Ok(self
            .instance
            .set_integer(VarHandle::as_u32s(handles), values)?)
    }
    fn get_integers(&mut self, handles: &[VarHandle], values: &mut [i32]) -> Result<()> {
        Ok(self
            .instance
            .get_integer(VarHandle::as_u32s(handles), values)?)
    }
    fn set_booleans(&mut self, handles: &[VarHandle], values: &[bool]) -> Result<()> {
        Ok(self
            .instance
            .set_boolean(VarHandle::as_u32s(handles), values)?)
    }
    fn get_booleans(&mut self, handles: &[VarHandle], values: &mut [bool]) -> Result<()> {
        Ok(self
            .instance
            .get_boolean(VarHandle::as_u32s(handles), values)?)
    }
    fn step(&mut self, t: f64, h: f64) -> Result<()> {
        Ok(self.instance.do_step(t, h)?)
    }
}

/// The assignments of one unit, grouped by type: what a set call per type takes.
#[derive(Default)]
pub struct Grouped {
    /// (value references, values) of the Real parameters.
    pub real: (Vec<u32>, Vec<f64>),
    /// Integer parameters.
    pub integer: (Vec<u32>, Vec<i32>),
    /// Boolean parameters.
    pub boolean: (Vec<u32>, Vec<bool>),
    /// String parameters.
    pub string: (Vec<u32>, Vec<String>),
}

impl Grouped {
    /// The assignments of unit `unit` among `params`.
    pub fn of(unit: usize, params: &[Assignment]) -> Grouped {
        let mut g = Grouped::default();
        for a in params.iter().filter(|a| a.unit == unit) {
            match &a.value {
                TypedValue::Real(x) => {
                    g.real.0.push(a.vr);
                    g.real.1.push(*x);
                }
                TypedValue::Integer(i) => {
                    g.integer.0.push(a.vr);
                    g.integer.1.push(*i);
                }
                TypedValue::Boolean(b) => {
                    g.boolean.0.push(a.vr);
                    g.boolean.1.push(*b);
                }
                TypedValue::String(s) => {
                    g.string.0.push(a.vr);
                    g.string.1.push(s.clone());
                }
            }
        }
        g
    }
}

/// A worker's own loaded copies of the FMUs (each loads its own copy of every binary from the
/// archives the backend unpacked once, as the importer recommends for parallel workers); every
/// run instantiates them afresh.
pub struct FmuFactory {
    fmus: Vec<(String, Arc<Fmu>)>,
}

impl FmuFactory {
    /// Loads the binary of each unpacked unit.
    fn load(unpacked: &[(UnitSpec, Arc<UnpackedFmu>)]) -> Result<FmuFactory> {
        let mut fmus = Vec::new();
        for (u, archive) in unpacked {
            let fmu = archive
                .load()
                .with_context(|| format!("{}: unit {}", u.at, u.name))?;
            fmus.push((u.name.clone(), Arc::new(fmu)));
        }
        Ok(FmuFactory { fmus })
    }
}

impl UnitFactory for FmuFactory {
    fn build(&mut self, params: &[Assignment]) -> Result<Vec<Box<dyn Substructure>>> {
        let mut units: Vec<Box<dyn Substructure>> = Vec::with_capacity(self.fmus.len());
        for (i, (unit, fmu)) in self.fmus.iter().enumerate() {
            let fmu = Arc::clone(fmu);
            // Instances are named after their unit only: a failure's message must not depend on
            // which worker ran the sample, or on how many runs it had made before.
            let mut instance = fmu.instantiate(unit, false)?;
            instance.setup_experiment(0.0, None)?;
            let g = Grouped::of(i, params);
            let ctx = || format!("setting the parameters of {unit}");
            if !g.real.0.is_empty() {
                instance.set_real(&g.real.0, &g.real.1).with_context(ctx)?;
            }
            if !g.integer.0.is_empty() {
                instance
                    .set_integer(&g.integer.0, &g.integer.1)
                    .with_context(ctx)?;
            }
            if !g.boolean.0.is_empty() {
                instance
                    .set_boolean(&g.boolean.0, &g.boolean.1)
                    .with_context(ctx)?;
            }
            if !g.string.0.is_empty() {
                let s: Vec<&str> = g.string.1.iter().map(String::as_str).collect();
                instance.set_string(&g.string.0, &s).with_context(ctx)?;
            }
            instance
                .enter_initialization_mode()
                .with_context(|| format!("initialising {unit}"))?;
            instance
                .exit_initialization_mode()
                .with_context(|| format!("initialising {unit}"))?;
            units.push(Box::new(FmuUnit {
                name: unit.clone(),
                fmu,
                instance,
            }));
        }
        Ok(units)
    }
}

/// The FMU back end over the units of a study: each unit's archive is unpacked once per
/// process and shared by the workers' factories (its folder is removed when the backend and
/// every factory are dropped).
pub struct FmuBackend {
    unpacked: Vec<(UnitSpec, Arc<UnpackedFmu>)>,
    description: serde_json::Value,
}

impl FmuBackend {
    /// Unpacks every unit's FMU, checks that its binary loads, and records its GUID, generation
    /// tool and the SHA-256 of the file (the GUID names the interface; the hash pins the
    /// binary, so that a campaign does not resume on rebuilt FMUs). The folder is not recorded:
    /// the same FMUs elsewhere are the same campaign.
    pub fn new(units: &[UnitSpec]) -> Result<FmuBackend> {
        let mut unpacked = Vec::new();
        for u in units {
            if !u.fmu.is_file() {
                bail!(
                    "{}: FMU {} not found (build srths's own with `scripts/build-fmus`, or pass --fmu-dir)",
                    u.at,
                    u.fmu.display()
                );
            }
            let archive = UnpackedFmu::unpack(&u.fmu)
                .with_context(|| format!("{}: unit {}", u.at, u.name))?;
            unpacked.push((u.clone(), archive));
        }
        // The probe: every binary loads (then is closed again; the first worker reuses its file).
        FmuFactory::load(&unpacked)?;
        let mut fmus = serde_json::Map::new();
        for (u, archive) in &unpacked {
            let bytes = std::fs::read(archive.path())
                .with_context(|| format!("cannot read {}", archive.path().display()))?;
            let md = archive.model_description();
            let sha256: String = Sha256::digest(&bytes)
                .iter()
                .map(|b| format!("{b:02x}"))
                .collect();
            fmus.insert(
                u.name.clone(),
                serde_json::json!({
                    "file_name": archive.path().file_name().map(|n| n.to_string_lossy()),
                    "sha256": sha256,
                    "guid": md.guid,
                    "model_name": md.model_name,
                    "generation_tool": md.generation_tool,
                }),
            );
        }
        Ok(FmuBackend {
            unpacked,
            description: serde_json::json!({ "kind": "fmu", "fmus": fmus }),
        })
    }
}

impl Backend for FmuBackend {
    fn describe(&self) -> serde_json::Value {
        self.description.clone()
    }
    fn model_description(&self, unit: &str) -> Option<&ModelDescription> {
        self.unpacked
            .iter()
            .find(|(u, _)| u.name == unit)
            .map(|(_, archive)| archive.model_description())
    }
    fn factory(&self) -> Result<Box<dyn UnitFactory>> {
        Ok(Box::new(FmuFactory::load(&self.unpacked)?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::Loc;
    use std::io::Write;

    /// An FMU holding the importer's C test binary (build.rs) as `integrator`.
    fn integrator_fmu(folder: &std::path::Path) -> PathBuf {
        let path = folder.join("integrator.fmu");
        let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
        let options = zip::write::SimpleFileOptions::default();
        zip.start_file("modelDescription.xml", options).unwrap();
        zip.write_all(
            br#"<fmiModelDescription fmiVersion="2.0" modelName="integrator" guid="{g}">
  <CoSimulation modelIdentifier="integrator"/>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="30" causality="output"><Real/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>"#,
        )
        .unwrap();
        zip.start_file("binaries/linux64/integrator.so", options)
            .unwrap();
        let binary =
            std::path::Path::new(env!("SRTHS_IMPORTER_TEST_BINARIES")).join("integrator.so");
        zip.write_all(&std::fs::read(binary).unwrap()).unwrap();
        zip.finish().unwrap();
        path
    }

    /// Issue 12, item 3: the workers' factories share one unpack folder (before, each factory
    /// unpacked the archive again), each loads its own copy of the binary, and the folder goes
    /// when the backend and the factories are dropped.
    #[test]
    fn workers_share_one_unpack_folder_and_load_their_own_binary() {
        let dir = tempfile::tempdir().unwrap();
        let unit = UnitSpec {
            name: "i".to_owned(),
            fmu: integrator_fmu(dir.path()),
            parameters: Vec::new(),
            decimation: 1,
            at: Loc::cli("test"),
        };
        let backend = FmuBackend::new(std::slice::from_ref(&unit)).unwrap();
        let folder = backend.unpacked[0].1.folder().to_owned();
        let factories: Vec<FmuFactory> = (0..3)
            .map(|_| FmuFactory::load(&backend.unpacked).unwrap())
            .collect();
        for f in &factories {
            assert_eq!(f.fmus[0].1.unpacked_folder(), folder);
        }
        let binaries = folder.join("binaries/linux64");
        let mut files: Vec<String> = std::fs::read_dir(&binaries)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        files.sort();
        assert_eq!(
            files,
            [
                "integrator.so",
                "integrator.srths-copy1.so",
                "integrator.srths-copy2.so"
            ]
        );
        drop(factories);
        // A free slot is reused: no fourth file for a later worker.
        let again = FmuFactory::load(&backend.unpacked).unwrap();
        assert_eq!(std::fs::read_dir(&binaries).unwrap().count(), 3);
        drop(again);
        drop(backend);
        assert!(!folder.exists(), "{} is left behind", folder.display());
    }
}
