//! One hybrid run: the units of a back end plus the ground motion, wired by the study's
//! connections, stepped by the Jacobi scheme at each unit's decimation, with the study's
//! scheduled overrides.

use crate::backend::UnitFactory;
use crate::coupling::{Coupling, Series, StepTimer, Untimed};
use crate::study::{Signal, Study};
use crate::substructure::{GroundMotionUnit, Substructure};
use crate::system::Assignment;
use anyhow::{Result, anyhow};
use std::sync::Arc;

/// Runs the hybrid loop of `study` (its connections, decimations and overrides) over the whole
/// excitation (`accel`, sampled every `step` seconds) with `params` set before
/// initialisation, and records `probes`. A panic inside a unit is turned
/// into an error, so that a campaign goes on.
pub fn run_hybrid(
    factory: &mut dyn UnitFactory,
    params: &[Assignment],
    accel: &Arc<Vec<f64>>,
    step: f64,
    study: &Study,
    probes: &[Signal],
) -> Result<Series> {
    run_hybrid_timed(factory, params, accel, step, study, probes, &mut Untimed)
}

/// [`run_hybrid`] with the loop paced or measured by `timer` (the units are the factory's, in
/// its order, then the excitation).
pub fn run_hybrid_timed<T: StepTimer>(
    factory: &mut dyn UnitFactory,
    params: &[Assignment],
    accel: &Arc<Vec<f64>>,
    step: f64,
    study: &Study,
    probes: &[Signal],
    timer: &mut T,
) -> Result<Series> {
    let run = std::panic::AssertUnwindSafe(|| -> Result<Series> {
        let mut units = factory.build(params)?;
        units.push(Box::new(GroundMotionUnit::new(accel.clone())) as Box<dyn Substructure>);
        let mut coupling = Coupling::new(units, &study.connections, probes)?;
        for u in study.units.iter().filter(|u| u.decimation != 1) {
            coupling.set_decimation(&u.name, u.decimation)?;
        }
        for o in &study.overrides {
            coupling
                .add_manipulator(Box::new(o.scheduled(step)))
                .map_err(|e| o.at.error(e))?;
        }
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
