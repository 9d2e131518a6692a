//! Back ends: where the units of a hybrid run come from (FMUs, or the same models in-process
//! through `srths_fmi::Instance`). Both answer with each unit's model description, so a
//! study is checked the same way whatever runs it.

use crate::importer::ModelDescription;
use crate::substructure::Substructure;
use crate::system::Assignment;
use anyhow::Result;

/// Builds fresh, initialised units for one run. Owned by one worker thread.
pub trait UnitFactory: Send {
    /// The study's units, in study order, with `params` set before initialisation, ready to
    /// step from t = 0.
    fn build(&mut self, params: &[Assignment]) -> Result<Vec<Box<dyn Substructure>>>;
}

/// A source of unit factories, one per worker.
pub trait Backend: Sync {
    /// What the runs are made of (back-end kind, FMU digests and GUIDs, versions), recorded in
    /// summaries and campaign settings.
    fn describe(&self) -> serde_json::Value;
    /// The model description of the unit called `unit`.
    fn model_description(&self, unit: &str) -> Option<&ModelDescription>;
    /// A factory with its own resources (its own FMU instances), for one worker.
    fn factory(&self) -> Result<Box<dyn UnitFactory>>;
}
