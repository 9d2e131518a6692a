//! The FMU back end: the three FMI 2.0 Co-Simulation FMUs loaded with [`crate::importer`].
//! Variables are resolved by name from each model description; nothing assumes a value
//! reference.

use crate::backend::{Backend, UnitFactory};
use crate::importer::{Causality, Fmu, Instance, VariableType};
use crate::substructure::{Substructure, VarHandle};
use crate::wiring::{CONTROLLER, DAMPER, ParameterValue, STRUCTURE};
use anyhow::{Context, Result, bail};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The default FMU folder: `build/fmus` under the workspace root (where `scripts/build-fmus`
/// puts them), fixed at compile time; override with `--fmu-dir`.
pub const DEFAULT_FMU_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../build/fmus");

/// `$SRTHS_FMU_DIR` if set (as `scripts/build-fmus` honours it), else [`DEFAULT_FMU_DIR`].
pub fn default_fmu_dir() -> PathBuf {
    std::env::var_os("SRTHS_FMU_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(DEFAULT_FMU_DIR))
}

/// The units and their FMU files (`<dir>/srths_<unit>.fmu`).
pub const FMU_FILES: [(&str, &str); 3] = [
    (STRUCTURE, "srths_structure.fmu"),
    (DAMPER, "srths_damper.fmu"),
    (CONTROLLER, "srths_controller.fmu"),
];

/// One initialised FMU instance as a coupled unit.
struct FmuUnit {
    name: &'static str,
    fmu: Arc<Fmu>,
    instance: Instance,
}

fn real_ref(fmu: &Fmu, unit: &str, var: &str, causality: &[Causality]) -> Result<u32> {
    let v = fmu.variable(var).with_context(|| format!("unit {unit}"))?;
    if !matches!(v.variable_type, VariableType::Real { .. }) {
        bail!("unit {unit}: variable {var:?} is not Real");
    }
    if !causality.contains(&v.causality) {
        bail!(
            "unit {unit}: variable {var:?} has causality {:?}, expected one of {causality:?}",
            v.causality
        );
    }
    Ok(v.value_reference)
}

impl Substructure for FmuUnit {
    fn name(&self) -> &str {
        self.name
    }
    fn input(&self, var: &str) -> Result<VarHandle> {
        Ok(VarHandle(real_ref(
            &self.fmu,
            self.name,
            var,
            &[Causality::Input],
        )?))
    }
    fn output(&self, var: &str) -> Result<VarHandle> {
        Ok(VarHandle(real_ref(
            &self.fmu,
            self.name,
            var,
            &[Causality::Output],
        )?))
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
    fn step(&mut self, t: f64, h: f64) -> Result<()> {
        Ok(self.instance.do_step(t, h)?)
    }
}

/// A worker's own copies of the three FMUs (each `Fmu::open` unpacks and loads its own binary,
/// as the importer recommends for parallel workers); every run instantiates them afresh.
pub struct FmuFactory {
    fmus: Vec<(&'static str, Arc<Fmu>)>,
    runs: u64,
}

impl FmuFactory {
    /// Opens the three FMUs in `dir`.
    pub fn open(dir: &Path) -> Result<FmuFactory> {
        let mut fmus = Vec::new();
        for (unit, file) in FMU_FILES {
            let path = dir.join(file);
            if !path.is_file() {
                bail!(
                    "FMU {} not found (build them with `bash scripts/build-fmus`, or pass --fmu-dir)",
                    path.display()
                );
            }
            fmus.push((unit, Arc::new(Fmu::open(&path)?)));
        }
        Ok(FmuFactory { fmus, runs: 0 })
    }
}

impl UnitFactory for FmuFactory {
    fn build(&mut self, params: &[ParameterValue]) -> Result<Vec<Box<dyn Substructure>>> {
        self.runs += 1;
        if let Some(p) = params
            .iter()
            .find(|p| !self.fmus.iter().any(|(u, _)| *u == p.port.unit))
        {
            bail!("no unit {:?} for parameter {:?}", p.port.unit, p.port.var);
        }
        let mut units: Vec<Box<dyn Substructure>> = Vec::with_capacity(3);
        for (unit, fmu) in &self.fmus {
            let fmu = Arc::clone(fmu);
            let mut instance = fmu.instantiate(&format!("{unit}-{}", self.runs), false)?;
            instance.setup_experiment(0.0, None)?;
            let mut refs = Vec::new();
            let mut values = Vec::new();
            for p in params.iter().filter(|p| p.port.unit == *unit) {
                refs.push(real_ref(&fmu, unit, p.port.var, &[Causality::Parameter])?);
                values.push(p.value);
            }
            if !refs.is_empty() {
                instance
                    .set_real(&refs, &values)
                    .with_context(|| format!("setting the parameters of {unit}"))?;
            }
            instance
                .enter_initialization_mode()
                .with_context(|| format!("initialising {unit}"))?;
            instance
                .exit_initialization_mode()
                .with_context(|| format!("initialising {unit}"))?;
            units.push(Box::new(FmuUnit {
                name: unit,
                fmu,
                instance,
            }));
        }
        Ok(units)
    }
}

/// The FMU back end over the FMUs in a folder.
pub struct FmuBackend {
    dir: PathBuf,
    description: serde_json::Value,
}

impl FmuBackend {
    /// Checks that the three FMUs open, and records their GUIDs, generation tools and the
    /// SHA-256 of each file (the GUID names the interface; the hash pins the binary, so that a
    /// campaign does not resume on rebuilt FMUs). The folder is not recorded: the same FMUs
    /// elsewhere are the same campaign.
    pub fn new(dir: &Path) -> Result<FmuBackend> {
        let probe = FmuFactory::open(dir)?;
        let fmus: serde_json::Map<String, serde_json::Value> = probe
            .fmus
            .iter()
            .map(|(unit, fmu)| {
                let md = fmu.model_description();
                let bytes = std::fs::read(fmu.path())
                    .with_context(|| format!("cannot read {}", fmu.path().display()))?;
                let sha256: String = Sha256::digest(&bytes)
                    .iter()
                    .map(|b| format!("{b:02x}"))
                    .collect();
                Ok((
                    unit.to_string(),
                    serde_json::json!({
                        "file_name": fmu.path().file_name().map(|n| n.to_string_lossy()),
                        "sha256": sha256,
                        "guid": md.guid,
                        "model_name": md.model_name,
                        "generation_tool": md.generation_tool,
                    }),
                ))
            })
            .collect::<Result<_>>()?;
        Ok(FmuBackend {
            dir: dir.to_path_buf(),
            description: serde_json::json!({ "kind": "fmu", "fmus": fmus }),
        })
    }
}

impl Backend for FmuBackend {
    fn describe(&self) -> serde_json::Value {
        self.description.clone()
    }
    fn factory(&self) -> Result<Box<dyn UnitFactory>> {
        Ok(Box::new(FmuFactory::open(&self.dir)?))
    }
}
