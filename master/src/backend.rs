//! Back ends: where the units of a hybrid run come from (FMUs or the plain Rust crates).

use crate::substructure::Substructure;
use crate::wiring::ParameterValue;
use anyhow::Result;

/// Builds fresh, initialised units for one run. Owned by one worker thread.
pub trait UnitFactory: Send {
    /// The structure, damper and controller (any order) with `params` set before
    /// initialisation, ready to step from t = 0.
    fn build(&mut self, params: &[ParameterValue]) -> Result<Vec<Box<dyn Substructure>>>;
}

/// A source of unit factories, one per worker.
pub trait Backend: Sync {
    /// What the runs are made of (back-end kind, FMU GUIDs and paths, versions), recorded in
    /// summaries and campaign settings.
    fn describe(&self) -> serde_json::Value;
    /// A factory with its own resources (its own FMU instances), for one worker.
    fn factory(&self) -> Result<Box<dyn UnitFactory>>;
}
