//! The in-process back end: the same physics as the FMUs, through the plain Rust crates
//! (`fmu_structure`, `fmu_damper`, `fmu_controller`) with the FMUs' variable names. It serves
//! the FMU-versus-in-process equality test and the FMI-overhead benchmark.

use crate::backend::{Backend, UnitFactory};
use crate::substructure::{Substructure, VarHandle, resolve};
use crate::wiring::{CONTROLLER, DAMPER, ParameterValue, STRUCTURE};
use anyhow::{Result, anyhow, bail};
use fmu_controller::{Controller, ControllerParams};
use fmu_damper::{Damper, DamperParams};
use fmu_structure::{Structure, StructureParams};

const STRUCTURE_INPUTS: &[&str] = &["a_g", "f"];
const STRUCTURE_OUTPUTS: &[&str] = &[
    "x[1]", "x[2]", "x[3]", "v[1]", "v[2]", "v[3]", "a[1]", "a[2]", "a[3]",
];
const DAMPER_INPUTS: &[&str] = &["u"];
const DAMPER_OUTPUTS: &[&str] = &["x_m", "v_m", "f", "f_measured", "voltage", "w"];
const CONTROLLER_INPUTS: &[&str] = &["x_ref", "x_meas"];
const CONTROLLER_OUTPUTS: &[&str] = &["u", "r_hat", "x_hat"];

/// The frame, inputs a_g (m/s^2) and f (N).
struct StructureUnit {
    model: Structure,
    inputs: [f64; 2],
}

impl Substructure for StructureUnit {
    fn name(&self) -> &str {
        STRUCTURE
    }
    fn input(&self, var: &str) -> Result<VarHandle> {
        resolve(STRUCTURE, "input", STRUCTURE_INPUTS, var)
    }
    fn output(&self, var: &str) -> Result<VarHandle> {
        resolve(STRUCTURE, "output", STRUCTURE_OUTPUTS, var)
    }
    fn set_inputs(&mut self, handles: &[VarHandle], values: &[f64]) -> Result<()> {
        for (h, v) in handles.iter().zip(values) {
            self.inputs[h.0 as usize] = *v;
        }
        Ok(())
    }
    fn get_outputs(&mut self, handles: &[VarHandle], values: &mut [f64]) -> Result<()> {
        let x = self.model.displacements();
        let v = self.model.velocities();
        let a = self.model.accelerations(self.inputs[0], self.inputs[1]);
        for (h, out) in handles.iter().zip(values) {
            let i = h.0 as usize;
            *out = [x, v, a][i / 3][i % 3];
        }
        Ok(())
    }
    fn step(&mut self, _t: f64, h: f64) -> Result<()> {
        self.model
            .checked_step(self.inputs[0], self.inputs[1], h)
            .map_err(|e| anyhow!("{e}"))
    }
}

/// Actuator + MR damper + load cell, input u (m).
struct DamperUnit {
    model: Damper,
    u: f64,
}

impl Substructure for DamperUnit {
    fn name(&self) -> &str {
        DAMPER
    }
    fn input(&self, var: &str) -> Result<VarHandle> {
        resolve(DAMPER, "input", DAMPER_INPUTS, var)
    }
    fn output(&self, var: &str) -> Result<VarHandle> {
        resolve(DAMPER, "output", DAMPER_OUTPUTS, var)
    }
    fn set_inputs(&mut self, _: &[VarHandle], values: &[f64]) -> Result<()> {
        self.u = values[0];
        Ok(())
    }
    fn get_outputs(&mut self, handles: &[VarHandle], values: &mut [f64]) -> Result<()> {
        let d = &self.model;
        for (h, out) in handles.iter().zip(values) {
            *out = match h.0 {
                0 => d.displacement(),
                1 => d.velocity(),
                2 => d.force(),
                3 => d.measured_force(),
                4 => d.voltage(),
                _ => d.dahl_state(),
            };
        }
        Ok(())
    }
    fn step(&mut self, _t: f64, h: f64) -> Result<()> {
        self.model.step(self.u, h).map_err(|e| anyhow!("{e}"))
    }
}

/// The MPC tracking controller, inputs x_ref (m) and x_meas (m).
struct ControllerUnit {
    model: Controller,
    inputs: [f64; 2],
}

impl Substructure for ControllerUnit {
    fn name(&self) -> &str {
        CONTROLLER
    }
    fn input(&self, var: &str) -> Result<VarHandle> {
        resolve(CONTROLLER, "input", CONTROLLER_INPUTS, var)
    }
    fn output(&self, var: &str) -> Result<VarHandle> {
        resolve(CONTROLLER, "output", CONTROLLER_OUTPUTS, var)
    }
    fn set_inputs(&mut self, handles: &[VarHandle], values: &[f64]) -> Result<()> {
        for (h, v) in handles.iter().zip(values) {
            self.inputs[h.0 as usize] = *v;
        }
        Ok(())
    }
    fn get_outputs(&mut self, handles: &[VarHandle], values: &mut [f64]) -> Result<()> {
        let c = &self.model;
        for (h, out) in handles.iter().zip(values) {
            *out = match h.0 {
                0 => c.command(),
                1 => c.extrapolated_reference(),
                _ => c.estimated_displacement(),
            };
        }
        Ok(())
    }
    fn step(&mut self, _t: f64, h: f64) -> Result<()> {
        self.model
            .step(self.inputs[0], self.inputs[1], h)
            .map_err(|e| anyhow!("{e}"))
    }
}

fn set_structure(p: &mut StructureParams, var: &str, v: f64) -> Result<()> {
    match var {
        "L_b" => p.l_b = v,
        "L_c" => p.l_c = v,
        "m" => p.m = v,
        "zeta" => p.zeta = v,
        "E" => p.e = v,
        "I_c" => p.i_c = v,
        "I_b" => p.i_b = v,
        _ => bail!("unit {STRUCTURE} has no real parameter {var:?}"),
    }
    Ok(())
}

fn set_damper(p: &mut DamperParams, var: &str, v: f64) -> Result<()> {
    match var {
        "k_xa" => p.k_xa = v,
        "k_xb" => p.k_xb = v,
        "k_wa" => p.k_wa = v,
        "k_wb" => p.k_wb = v,
        "rho" => p.rho = v,
        "V_min" => p.v_min = v,
        "V_max" => p.v_max = v,
        "sigma_f" => p.sigma_f = v,
        "actuator.b0" => p.actuator.b0 = v,
        "actuator.a1" => p.actuator.a1 = v,
        "actuator.a0" => p.actuator.a0 = v,
        _ => bail!("unit {DAMPER} has no real parameter {var:?}"),
    }
    Ok(())
}

/// Builds the three units from the crates' nominal parameters with the given overrides.
#[derive(Clone, Copy, Debug, Default)]
pub struct RustFactory;

impl UnitFactory for RustFactory {
    fn build(&mut self, params: &[ParameterValue]) -> Result<Vec<Box<dyn Substructure>>> {
        let mut sp = StructureParams::NOMINAL;
        let mut dp = DamperParams::NOMINAL;
        let cp = ControllerParams::NOMINAL;
        for p in params {
            match p.port.unit {
                STRUCTURE => set_structure(&mut sp, p.port.var, p.value)?,
                DAMPER => set_damper(&mut dp, p.port.var, p.value)?,
                other => bail!("no parameter {:?} on unit {other}", p.port.var),
            }
        }
        let structure = Structure::new(&sp).map_err(|e| anyhow!("{STRUCTURE}: {e}"))?;
        let damper = Damper::new(&dp).map_err(|e| anyhow!("{DAMPER}: {e}"))?;
        let controller = Controller::new(&cp).map_err(|e| anyhow!("{CONTROLLER}: {e}"))?;
        Ok(vec![
            Box::new(StructureUnit {
                model: structure,
                inputs: [0.0; 2],
            }),
            Box::new(DamperUnit {
                model: damper,
                u: 0.0,
            }),
            Box::new(ControllerUnit {
                model: controller,
                inputs: [0.0; 2],
            }),
        ])
    }
}

/// The in-process back end.
#[derive(Clone, Copy, Debug, Default)]
pub struct RustBackend;

impl Backend for RustBackend {
    fn describe(&self) -> serde_json::Value {
        serde_json::json!({
            "kind": "rust",
            "crates": {
                "fmu-structure": env!("CARGO_PKG_VERSION"),
                "fmu-damper": env!("CARGO_PKG_VERSION"),
                "fmu-controller": env!("CARGO_PKG_VERSION"),
            },
            "damper_noise_seed": DamperParams::NOMINAL.noise_seed,
        })
    }
    fn factory(&self) -> Result<Box<dyn UnitFactory>> {
        Ok(Box::new(RustFactory))
    }
}
