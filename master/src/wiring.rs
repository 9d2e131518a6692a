//! The hybrid model's wiring as data (MODEL.md section 4, docs INTERFACES.md): which output feeds
//! which input, which signals are recorded, and which campaign input sets which parameter. The
//! stepping code reads these tables only; a new unit or another wiring changes nothing else.

use crate::substructure::GROUND;

/// Name of the numerical substructure (the frame).
pub const STRUCTURE: &str = "structure";
/// Name of the virtual physical substructure (actuator + MR damper).
pub const DAMPER: &str = "damper";
/// Name of the tracking controller.
pub const CONTROLLER: &str = "controller";

/// A variable of a unit in the wiring table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Port {
    /// Unit name.
    pub unit: &'static str,
    /// Variable name in the unit (the FMU's model description name).
    pub var: &'static str,
}

/// One connection: the value of `from` at t is set into `to` for the step t -> t + h.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Connection {
    /// Source output.
    pub from: Port,
    /// Destination input.
    pub to: Port,
}

const fn link(
    from_unit: &'static str,
    from_var: &'static str,
    to_unit: &'static str,
    to_var: &'static str,
) -> Connection {
    Connection {
        from: Port {
            unit: from_unit,
            var: from_var,
        },
        to: Port {
            unit: to_unit,
            var: to_var,
        },
    }
}

/// The hybrid loop: ground motion into the frame, x1 as the controller's reference, the
/// measured piston displacement as its measurement, its command to the actuator, and the
/// measured (noisy) damper force back onto the frame.
pub const CONNECTIONS: &[Connection] = &[
    link(GROUND, "a_g", STRUCTURE, "a_g"),
    link(STRUCTURE, "x[1]", CONTROLLER, "x_ref"),
    link(DAMPER, "x_m", CONTROLLER, "x_meas"),
    link(CONTROLLER, "u", DAMPER, "u"),
    link(DAMPER, "f_measured", STRUCTURE, "f"),
];

/// A named port: a column of an output file and the variable it comes from or goes to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct NamedPort {
    /// Column name (with its unit for recorded signals, the paper's symbol for inputs).
    pub column: &'static str,
    /// The variable.
    pub port: Port,
}

/// A recorded signal: column name in the time-series CSV and the output it samples.
pub type Probe = NamedPort;

/// A campaign input (MODEL.md section 6): its results-CSV column and the parameter it sets
/// before initialisation (value in SI).
pub type CampaignParameter = NamedPort;

const fn named(column: &'static str, unit: &'static str, var: &'static str) -> NamedPort {
    NamedPort {
        column,
        port: Port { unit, var },
    }
}

/// Signals of `srths run`'s time series (after the time column `t_s`).
pub const RUN_PROBES: &[Probe] = &[
    named("a_g_m_s2", GROUND, "a_g"),
    named("x1_m", STRUCTURE, "x[1]"),
    named("x2_m", STRUCTURE, "x[2]"),
    named("x3_m", STRUCTURE, "x[3]"),
    named("x_m_m", DAMPER, "x_m"),
    named("u_m", CONTROLLER, "u"),
    named("f_N", DAMPER, "f"),
    named("f_measured_N", DAMPER, "f_measured"),
    named("voltage_V", DAMPER, "voltage"),
];

/// Column of the target displacement (first floor) among the probes.
pub const TARGET: &str = "x1_m";
/// Column of the measured actuator displacement.
pub const MEASURED: &str = "x_m_m";
/// Column of the force the damper generates (the force QoI).
pub const FORCE: &str = "f_N";

/// Signals a campaign run needs for its QoIs and tracking metrics.
pub const CAMPAIGN_PROBES: &[Probe] = &[
    named(TARGET, STRUCTURE, "x[1]"),
    named(MEASURED, DAMPER, "x_m"),
    named(FORCE, DAMPER, "f"),
];

/// The six lognormal inputs in the results-CSV order: L_b (m), L_c (m), M (kg), Z (1),
/// K_xa (N.s/m), K_wa (N).
pub const CAMPAIGN_PARAMETERS: [CampaignParameter; 6] = [
    named("L_b", STRUCTURE, "L_b"),
    named("L_c", STRUCTURE, "L_c"),
    named("M", STRUCTURE, "m"),
    named("Z", STRUCTURE, "zeta"),
    named("K_xa", DAMPER, "k_xa"),
    named("K_wa", DAMPER, "k_wa"),
];

/// Nominal values of the campaign inputs (SI): the units' own defaults (the crates' NOMINAL
/// parameters, which the FMUs declare as start values), so that a nominal run through the
/// master equals a run of the FMUs left at their defaults. These are the means of MODEL.md
/// Table 1; note K_xa = 9.78 Ns/cm * 100 = 977.9999999999999 Ns/m in binary floating point.
pub const NOMINAL_INPUTS: [f64; 6] = [
    fmu_structure::StructureParams::NOMINAL.l_b,
    fmu_structure::StructureParams::NOMINAL.l_c,
    fmu_structure::StructureParams::NOMINAL.m,
    fmu_structure::StructureParams::NOMINAL.zeta,
    fmu_damper::DamperParams::NOMINAL.k_xa,
    fmu_damper::DamperParams::NOMINAL.k_wa,
];

/// A parameter assignment handed to a back end before initialisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParameterValue {
    /// The parameter.
    pub port: Port,
    /// Its value (SI).
    pub value: f64,
}

/// The assignments for one set of campaign inputs (in [`CAMPAIGN_PARAMETERS`] order).
pub fn parameter_values(inputs: &[f64; 6]) -> Vec<ParameterValue> {
    CAMPAIGN_PARAMETERS
        .iter()
        .zip(inputs)
        .map(|(p, &value)| ParameterValue {
            port: p.port,
            value,
        })
        .collect()
}
