//! In-process reference run of the structure for the interoperability tests (tests/interop).
//!
//! Usage: `reference <input.csv> <output.csv>`
//!
//! The input CSV has a header line and the columns `t` (s), `a_g` (m/s^2), `f` (N): one row per
//! communication point t_0 < t_1 < ... at a nominally fixed step. The run steps
//! [`fmu_structure::Structure`] (plain Rust, no FMI) exactly as an FMI 2.0 co-simulation master
//! does with the structure FMU built from the nominal parameters:
//!
//! - the inputs of row 0 are set during initialisation and the outputs at t_0 are read;
//! - for k = 0, 1, ...: `step(a_g_k, f_k, h_k)` with h_k = t_{k+1} - t_k (the difference of the
//!   master's time points, as fmpy and libcosim compute it), i.e. the inputs of row k are held
//!   over [t_k, t_{k+1}]; then the outputs at t_{k+1} are read *before* the inputs of row k+1 are
//!   set, so the direct-feedthrough accelerations a[i] at t_{k+1} are those under the held inputs
//!   of row k (this is the order of fmpy's and libcosim's step loops: set inputs, doStep, read).
//!
//! The output CSV has the header `t,x[1],x[2],x[3],v[1],v[2],v[3],a[1],a[2],a[3]` (s, m, m/s,
//! m/s^2, relative to the ground) and one row per input row, every number written as the
//! shortest decimal that parses back to the same f64.

use std::fmt::Write as _;
use std::process::ExitCode;

use fmu_structure::{Structure, StructureParams};

/// One communication point of the input: time (s), ground acceleration (m/s^2), damper force (N).
#[derive(Clone, Copy, Debug)]
struct InputRow {
    t: f64,
    a_g: f64,
    f: f64,
}

/// Largest relative deviation of a step from the first one that still counts as a fixed step
/// (masters on an integer nanosecond clock, like libcosim, differ by a few ulps).
const FIXED_STEP_TOLERANCE: f64 = 1e-9;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [input, output] = args.as_slice() else {
        eprintln!(
            "usage: reference <input.csv> <output.csv>  (input columns t [s], a_g [m/s^2], f [N])"
        );
        return ExitCode::from(2);
    };
    match run(input, output) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("reference: {message}");
            ExitCode::FAILURE
        }
    }
}

fn run(input: &str, output: &str) -> Result<(), String> {
    let text = std::fs::read_to_string(input)
        .map_err(|e| format!("cannot read the input CSV {input}: {e}"))?;
    let rows = parse_input(&text).map_err(|e| format!("{input}: {e}"))?;
    let csv = simulate(&rows)?;
    std::fs::write(output, csv).map_err(|e| format!("cannot write the output CSV {output}: {e}"))
}

/// Parses the input CSV (header `t,a_g,f`) and checks that the times increase at a fixed step
/// and that every value is finite.
fn parse_input(text: &str) -> Result<Vec<InputRow>, String> {
    let mut lines = text.lines().enumerate();
    let (_, header) = lines.next().ok_or("the input CSV is empty")?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    if names != ["t", "a_g", "f"] {
        return Err(format!(
            "the header must be `t,a_g,f` (s, m/s^2, N), got `{header}`"
        ));
    }
    let mut rows = Vec::new();
    for (index, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let [t, a_g, f] = fields.as_slice() else {
            return Err(format!(
                "line {}: expected 3 columns t,a_g,f, got {}",
                index + 1,
                fields.len()
            ));
        };
        let number = |name: &str, field: &str| -> Result<f64, String> {
            field
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    format!(
                        "line {}: {name} must be a finite number, got `{field}`",
                        index + 1
                    )
                })
        };
        rows.push(InputRow {
            t: number("t (s)", t)?,
            a_g: number("a_g (m/s^2)", a_g)?,
            f: number("f (N)", f)?,
        });
    }
    if rows.len() < 2 {
        return Err(format!(
            "at least two rows (t_0 and t_1) are needed, got {}",
            rows.len()
        ));
    }
    let h0 = rows[1].t - rows[0].t;
    if h0 <= 0.0 {
        return Err(format!(
            "t must increase, got t_0 = {} s, t_1 = {} s",
            rows[0].t, rows[1].t
        ));
    }
    for (k, pair) in rows.windows(2).enumerate() {
        let h = pair[1].t - pair[0].t;
        if (h - h0).abs() > FIXED_STEP_TOLERANCE * h0 {
            return Err(format!(
                "t must advance at a fixed step: step {k} is {h} s, step 0 is {h0} s"
            ));
        }
    }
    Ok(rows)
}

/// Runs the nominal structure over `rows` in the FMI master's order and returns the output CSV.
fn simulate(rows: &[InputRow]) -> Result<String, String> {
    let mut structure = Structure::new(&StructureParams::NOMINAL)?;
    let mut csv = String::from("t,x[1],x[2],x[3],v[1],v[2],v[3],a[1],a[2],a[3]\n");
    // Initialisation: the inputs of row 0 are set, then the outputs at t_0 are read.
    let mut held = rows[0];
    write_outputs(&mut csv, rows[0].t, &structure, &held);
    for pair in rows.windows(2) {
        let h = pair[1].t - pair[0].t;
        structure.step(held.a_g, held.f, h);
        if structure.state().iter().any(|z| !z.is_finite()) {
            return Err(format!(
                "the state is no longer finite at t = {} s",
                pair[1].t
            ));
        }
        // Outputs at t_{k+1} under the inputs still held from row k; then row k+1 is set.
        write_outputs(&mut csv, pair[1].t, &structure, &held);
        held = pair[1];
    }
    Ok(csv)
}

/// Appends one output row: t, x[1..3], v[1..3], a[1..3] under the currently set inputs.
fn write_outputs(csv: &mut String, t: f64, structure: &Structure, inputs: &InputRow) {
    let x = structure.displacements();
    let v = structure.velocities();
    let a = structure.accelerations(inputs.a_g, inputs.f);
    let _ = write!(csv, "{t:?}");
    for value in x.iter().chain(&v).chain(&a) {
        let _ = write!(csv, ",{value:?}");
    }
    csv.push('\n');
}
