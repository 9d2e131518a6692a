//! One hybrid run: the units of a back end plus the ground motion, wired by the study's
//! connections, stepped by the Jacobi scheme.

use crate::backend::UnitFactory;
use crate::coupling::{Coupling, Series, StepTimer, Untimed};
use crate::study::{Connection, Signal};
use crate::substructure::{GroundMotionUnit, Substructure};
use crate::system::Assignment;
use anyhow::{Result, anyhow};
use std::sync::Arc;

/// Runs the hybrid loop over the whole excitation (`accel`, sampled every `step` seconds) with
/// `params` set before initialisation, and records `probes`. A panic inside a unit is turned
/// into an error, so that a campaign goes on.
pub fn run_hybrid(
    factory: &mut dyn UnitFactory,
    params: &[Assignment],
    accel: &Arc<Vec<f64>>,
    step: f64,
    connections: &[Connection],
    probes: &[Signal],
) -> Result<Series> {
    run_hybrid_timed(
        factory,
        params,
        accel,
        step,
        connections,
        probes,
        &mut Untimed,
    )
}

/// [`run_hybrid`] with the loop paced or measured by `timer` (the units are the factory's, in
/// its order, then the excitation).
pub fn run_hybrid_timed<T: StepTimer>(
    factory: &mut dyn UnitFactory,
    params: &[Assignment],
    accel: &Arc<Vec<f64>>,
    step: f64,
    connections: &[Connection],
    probes: &[Signal],
    timer: &mut T,
) -> Result<Series> {
    let run = std::panic::AssertUnwindSafe(|| -> Result<Series> {
        let mut units = factory.build(params)?;
        units.push(Box::new(GroundMotionUnit::new(accel.clone())) as Box<dyn Substructure>);
        let mut coupling = Coupling::new(units, connections, probes)?;
        coupling.run_timed(accel.len() - 1, step, timer)
    });
    match std::panic::catch_unwind(run) {
        Ok(r) => r,
        Err(payload) => {
            let msg = payload
                .downcast_ref::<String>()
                .map(String::as_str)
                .or_else(|| payload.downcast_ref::<&str>().copied())
                .unwrap_or("unknown panic");
            Err(anyhow!("a unit panicked: {msg}"))
        }
    }
}
