//! The in-process back end: the same models as the FMUs, driven through the FMI layer's own
//! `srths_fmi::Instance<M>` (the state machine, range checks, `calculate` and `do_step` of the
//! FMU, without the C ABI). One generic adapter serves every model; a unit's model is the one
//! whose model identifier is its FMU file's stem (`srths_damper.fmu` -> `srths_damper`), and its
//! variables come from the model description generated from the model's own table. It serves
//! the FMU-versus-in-process equality test and the FMI-overhead benchmark.

use crate::backend::{Backend, UnitFactory};
use crate::fmu_backend::Grouped;
use crate::importer::ModelDescription;
use crate::study::UnitSpec;
use crate::substructure::{
    Direction, Substructure, ValueType, VarHandle, resolve_real, resolve_variable,
};
use crate::system::Assignment;
use anyhow::{Result, anyhow, bail};
use srths_fmi::{FmiError, Instance, Model};
use std::sync::Arc;

/// Builds an initialised unit: (unit name, its description, its parameters).
type MakeUnit = fn(&str, Arc<ModelDescription>, &Grouped) -> Result<Box<dyn Substructure>>;

/// A model that can run in-process: its identifier, description and constructor.
#[derive(Clone, Copy)]
struct Entry {
    id: &'static str,
    description: fn() -> String,
    make: MakeUnit,
}

fn entry<M: Model>() -> Entry {
    Entry {
        id: M::INFO.model_identifier,
        description: srths_fmi::model_description::<M>,
        make: InProcessUnit::<M>::boxed,
    }
}

/// The models srths builds as FMUs, available in-process: those of the registry `fmus.toml`, in
/// its order (the test `models_are_the_registry_fmus` fails when they differ).
fn models() -> [Entry; 4] {
    [
        entry::<fmu_structure::fmu::StructureFmu>(),
        entry::<fmu_damper::fmu::DamperFmu>(),
        entry::<fmu_controller::fmu::ControllerFmu>(),
        // In-process it has no resources folder: the built-in record or an absolute path.
        entry::<fmu_ground_motion::fmu::GroundMotionFmu>(),
    ]
}

/// One `Instance<M>` as a coupled unit.
struct InProcessUnit<M: Model> {
    name: String,
    md: Arc<ModelDescription>,
    instance: Instance<M>,
}

impl<M: Model> InProcessUnit<M> {
    fn err(&mut self, e: FmiError) -> anyhow::Error {
        let log: Vec<String> = self
            .instance
            .take_log()
            .into_iter()
            .map(|r| r.message)
            .filter(|m| *m != e.message)
            .collect();
        if log.is_empty() {
            anyhow!("unit {}: {}", self.name, e.message)
        } else {
            anyhow!("unit {}: {} ({})", self.name, e.message, log.join("; "))
        }
    }

    fn boxed(name: &str, md: Arc<ModelDescription>, g: &Grouped) -> Result<Box<dyn Substructure>> {
        let instance = Instance::<M>::new(name, &md.guid, true, false)
            .map_err(|e| anyhow!("unit {name}: {e}"))?;
        let mut u = InProcessUnit {
            name: name.to_string(),
            md,
            instance,
        };
        let r = (|| -> Result<(), FmiError> {
            u.instance.setup_experiment(0.0, None)?;
            if !g.real.0.is_empty() {
                u.instance.set_real(&g.real.0, &g.real.1)?;
            }
            if !g.integer.0.is_empty() {
                u.instance.set_integer(&g.integer.0, &g.integer.1)?;
            }
            if !g.boolean.0.is_empty() {
                u.instance.set_boolean(&g.boolean.0, &g.boolean.1)?;
            }
            if !g.string.0.is_empty() {
                let s: Vec<&str> = g.string.1.iter().map(String::as_str).collect();
                u.instance.set_string(&g.string.0, &s)?;
            }
            u.instance.enter_initialization_mode()?;
            u.instance.exit_initialization_mode()
        })();
        match r {
            Ok(()) => Ok(Box::new(u)),
            Err(e) => Err(u.err(e)),
        }
    }
}

impl<M: Model> Substructure for InProcessUnit<M> {
    fn name(&self) -> &str {
        &self.name
    }
    fn input(&self, var: &str) -> Result<VarHandle> {
        resolve_real(&self.md, &self.name, var, Direction::Input)
    }
    fn output(&self, var: &str) -> Result<VarHandle> {
        resolve_real(&self.md, &self.name, var, Direction::Output)
    }
    fn variable(&self, var: &str, dir: Direction) -> Result<(VarHandle, ValueType)> {
        resolve_variable(&self.md, &self.name, var, dir)
    }
    fn set_inputs(&mut self, handles: &[VarHandle], values: &[f64]) -> Result<()> {
        match self.instance.set_real(VarHandle::as_u32s(handles), values) {
            Ok(()) => Ok(()),
            Err(e) => Err(self.err(e)),
        }
    }
    fn get_outputs(&mut self, handles: &[VarHandle], values: &mut [f64]) -> Result<()> {
        match self.instance.get_real(VarHandle::as_u32s(handles), values) {
            Ok(()) => Ok(()),
            Err(e) => Err(self.err(e)),
        }
    }
    fn set_integers(&mut self, handles: &[VarHandle], values: &[i32]) -> Result<()> {
        let r = self
            .instance
            .set_integer(VarHandle::as_u32s(handles), values);
        r.map_err(|e| self.err(e))
    }
    fn get_integers(&mut self, handles: &[VarHandle], values: &mut [i32]) -> Result<()> {
        let r = self
            .instance
            .get_integer(VarHandle::as_u32s(handles), values);
        r.map_err(|e| self.err(e))
    }
    fn set_booleans(&mut self, handles: &[VarHandle], values: &[bool]) -> Result<()> {
        let r = self
            .instance
            .set_boolean(VarHandle::as_u32s(handles), values);
        r.map_err(|e| self.err(e))
    }
    fn get_booleans(&mut self, handles: &[VarHandle], values: &mut [bool]) -> Result<()> {
        let r = self
            .instance
            .get_boolean(VarHandle::as_u32s(handles), values);
        r.map_err(|e| self.err(e))
    }
    fn step(&mut self, t: f64, h: f64) -> Result<()> {
        match self.instance.do_step(t, h) {
            Ok(()) => Ok(()),
            Err(e) => Err(self.err(e)),
        }
    }
}

/// One resolved in-process unit.
#[derive(Clone)]
struct Resolved {
    name: String,
    md: Arc<ModelDescription>,
    entry: Entry,
}

/// Builds the units in-process.
struct InProcessFactory {
    units: Vec<Resolved>,
}

impl UnitFactory for InProcessFactory {
    fn build(&mut self, params: &[Assignment]) -> Result<Vec<Box<dyn Substructure>>> {
        self.units
            .iter()
            .enumerate()
            .map(|(i, u)| (u.entry.make)(&u.name, Arc::clone(&u.md), &Grouped::of(i, params)))
            .collect()
    }
}

/// The in-process back end over the units of a study.
pub struct RustBackend {
    units: Vec<Resolved>,
}

impl RustBackend {
    /// Finds each unit's model among the in-process models, by the FMU file's stem.
    pub fn new(units: &[UnitSpec]) -> Result<RustBackend> {
        let all = models();
        let units = units
            .iter()
            .map(|u| {
                let stem = u.fmu.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
                let Some(entry) = all.iter().find(|e| e.id == stem) else {
                    let ids: Vec<&str> = all.iter().map(|e| e.id).collect();
                    bail!(
                        "{}: unit {} has no in-process model {stem:?} (the in-process back end has {ids:?}; use --backend fmu)",
                        u.at,
                        u.name
                    );
                };
                let xml = (entry.description)();
                let md = ModelDescription::parse(&xml, &format!("in-process {}", entry.id))?;
                Ok(Resolved {
                    name: u.name.clone(),
                    md: Arc::new(md),
                    entry: *entry,
                })
            })
            .collect::<Result<_>>()?;
        Ok(RustBackend { units })
    }
}

impl Backend for RustBackend {
    fn describe(&self) -> serde_json::Value {
        let models: serde_json::Map<String, serde_json::Value> = self
            .units
            .iter()
            .map(|u| {
                (
                    u.name.clone(),
                    serde_json::json!({ "model": u.entry.id, "guid": u.md.guid }),
                )
            })
            .collect();
        serde_json::json!({
            "kind": "rust",
            "srths": env!("CARGO_PKG_VERSION"),
            "models": models,
        })
    }
    fn model_description(&self, unit: &str) -> Option<&ModelDescription> {
        self.units
            .iter()
            .find(|u| u.name == unit)
            .map(|u| u.md.as_ref())
    }
    fn factory(&self) -> Result<Box<dyn UnitFactory>> {
        Ok(Box::new(InProcessFactory {
            units: self.units.clone(),
        }))
    }
}

#[cfg(test)]
mod registry_tests {
    /// A model added to `fmus.toml` and not to [`super::models`] (or the other way round) fails
    /// here, instead of the in-process back end silently not knowing it.
    #[test]
    fn models_are_the_registry_fmus() {
        let registry: Vec<String> = srths_registry::load()
            .unwrap_or_else(|e| panic!("{e}"))
            .into_iter()
            .map(|f| f.model_identifier)
            .collect();
        let listed: Vec<&str> = super::models().iter().map(|m| m.id).collect();
        assert_eq!(
            listed, registry,
            "rust_backend::models() must list the FMUs of fmus.toml in its order"
        );
    }
}
