//! The in-process reference runs of the interoperability tests (tests/interop): one plain-Rust
//! substructure stepped exactly as an FMI 2.0 co-simulation master steps its FMU, from an input
//! CSV to an output CSV. The `*_reference` examples of the model crates (`reference` in
//! fmus.toml: fmu-structure, fmu-damper, fmu-controller) depend on it; each example only says how
//! its substructure takes inputs and shows outputs ([`Subject`]) and calls [`run`].
//!
//! Usage of every example: `<example> <input.csv> <output.csv>`.
//!
//! Input CSV: a header `t,<input>,...` (the input columns in any order, each named once, no
//! other column) and one row per communication point t_0 < t_1 < ... at a fixed step (to
//! [`FIXED_STEP_TOLERANCE`]); every value a finite number (t in s, inputs in the FMU's units).
//!
//! Master order (that of fmpy's and libcosim's step loops):
//! - the inputs of row 0 are set during initialisation, then the outputs at t_0 are read;
//! - for k = 0, 1, ...: the inputs of row k are held over the step, `step(inputs_k, h_k)` with
//!   h_k = t_{k+1} - t_k (the difference of the master's time points), then the outputs at
//!   t_{k+1} are read *before* the inputs of row k+1 are set (direct-feedthrough outputs see the
//!   inputs of row k).
//!
//! Output CSV: a header `t,<output>,...` and one row per input row. Real outputs are written as
//! the shortest decimal that parses back to the same f64, Integer outputs as integers, Boolean
//! outputs as 0 or 1.

use std::process::ExitCode;

/// Largest relative deviation of a step from the first one that still counts as a fixed step
/// (masters on an integer nanosecond clock, like libcosim, differ by a few ulps).
pub const FIXED_STEP_TOLERANCE: f64 = 1e-9;

/// One output value, typed as the FMU's output variable.
#[derive(Clone, Copy, Debug)]
pub enum Value {
    Real(f64),
    Integer(u64),
    Boolean(bool),
}

/// A plain-Rust substructure with `N` Real inputs and `M` outputs, named as in its FMU.
pub trait Subject<const N: usize, const M: usize> {
    /// The input names (CSV columns after `t`).
    const INPUTS: [&'static str; N];
    /// The output names (CSV columns after `t`), in the order of [`Subject::outputs`].
    const OUTPUTS: [&'static str; M];
    /// One communication step of `h` seconds with `inputs` held.
    fn step(&mut self, inputs: [f64; N], h: f64) -> Result<(), String>;
    /// The outputs at the current time with `inputs` set.
    fn outputs(&self, inputs: [f64; N]) -> [Value; M];
}

/// The example's `main`: reads the arguments, builds the subject with `build`, runs it in the
/// master order over the input CSV and writes the output CSV. Errors go to stderr with exit
/// status 1 (2 for a usage error).
pub fn run<S: Subject<N, M>, const N: usize, const M: usize>(
    build: impl FnOnce() -> Result<S, String>,
) -> ExitCode {
    let mut args = std::env::args();
    let program = args.next().unwrap_or_else(|| "reference".into());
    let args: Vec<String> = args.collect();
    let [input, output] = args.as_slice() else {
        eprintln!(
            "usage: {program} <input.csv> <output.csv>  (input columns t [s], {})",
            S::INPUTS.join(", ")
        );
        return ExitCode::from(2);
    };
    let result = build().and_then(|subject| {
        let rows = read_input::<N>(input, &S::INPUTS)?;
        let table = simulate(subject, &rows)?;
        write_output(output, &S::OUTPUTS, &rows, &table)
    });
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("reference: {message}");
            ExitCode::FAILURE
        }
    }
}

/// One communication point of the input: time (s) and the inputs by [`Subject::INPUTS`] order.
type Row<const N: usize> = (f64, [f64; N]);

/// Reads the input CSV at `path` with columns `t` and `names` (see the module documentation).
fn read_input<const N: usize>(path: &str, names: &[&str; N]) -> Result<Vec<Row<N>>, String> {
    let fail = |e: String| format!("{path}: {e}");
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| format!("cannot read the input CSV {path}: {e}"))?;
    let header = reader.headers().map_err(|e| fail(e.to_string()))?.clone();
    let column = |name: &str| -> Result<usize, String> {
        let mut found = header.iter().enumerate().filter(|(_, h)| *h == name);
        match (found.next(), found.next()) {
            (Some((i, _)), None) => Ok(i),
            (None, _) => Err(format!("the header has no column `{name}`")),
            (Some(_), Some(_)) => Err(format!("the header names `{name}` twice")),
        }
    };
    let t_column = column("t").map_err(fail)?;
    let mut columns = [0; N];
    for (slot, name) in columns.iter_mut().zip(names) {
        *slot = column(name).map_err(fail)?;
    }
    if header.len() != N + 1 {
        return Err(fail(format!(
            "expected the columns t,{} only, got `{}`",
            names.join(","),
            header.iter().collect::<Vec<_>>().join(",")
        )));
    }
    let mut rows = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| fail(e.to_string()))?;
        let line = record.position().map_or(0, |p| p.line());
        let number = |index: usize| -> Result<f64, String> {
            let field = &record[index];
            field
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    fail(format!(
                        "line {line}: {} must be a finite number, got `{field}`",
                        &header[index]
                    ))
                })
        };
        let mut inputs = [0.0; N];
        for (value, &index) in inputs.iter_mut().zip(&columns) {
            *value = number(index)?;
        }
        rows.push((number(t_column)?, inputs));
    }
    check_fixed_step(&rows).map_err(fail)?;
    Ok(rows)
}

/// At least two rows, increasing times, a fixed step.
fn check_fixed_step<const N: usize>(rows: &[Row<N>]) -> Result<(), String> {
    if rows.len() < 2 {
        return Err(format!(
            "at least two rows (t_0 and t_1) are needed, got {}",
            rows.len()
        ));
    }
    let h0 = rows[1].0 - rows[0].0;
    if h0 <= 0.0 {
        return Err(format!(
            "t must increase, got t_0 = {} s, t_1 = {} s",
            rows[0].0, rows[1].0
        ));
    }
    for (k, pair) in rows.windows(2).enumerate() {
        let h = pair[1].0 - pair[0].0;
        if (h - h0).abs() > FIXED_STEP_TOLERANCE * h0 {
            return Err(format!(
                "t must advance at a fixed step: step {k} is {h} s, step 0 is {h0} s"
            ));
        }
    }
    Ok(())
}

/// Runs `subject` over `rows` in the master order; one output row per input row.
fn simulate<S: Subject<N, M>, const N: usize, const M: usize>(
    mut subject: S,
    rows: &[Row<N>],
) -> Result<Vec<[Value; M]>, String> {
    let mut table = Vec::with_capacity(rows.len());
    // Initialisation: the inputs of row 0 are set, then the outputs at t_0 are read.
    table.push(subject.outputs(rows[0].1));
    for pair in rows.windows(2) {
        let (t, held) = pair[0];
        subject
            .step(held, pair[1].0 - t)
            .map_err(|e| format!("step at t = {t} s: {e}"))?;
        // Outputs at t_{k+1} under the inputs still held from row k; then row k+1 is set.
        let outputs = subject.outputs(held);
        if let Some(i) = outputs
            .iter()
            .position(|v| matches!(v, Value::Real(x) if !x.is_finite()))
        {
            return Err(format!(
                "output {} is no longer finite at t = {} s",
                S::OUTPUTS[i],
                pair[1].0
            ));
        }
        table.push(outputs);
    }
    Ok(table)
}

/// Writes the output CSV (see the module documentation).
fn write_output<const N: usize, const M: usize>(
    path: &str,
    names: &[&str; M],
    rows: &[Row<N>],
    table: &[[Value; M]],
) -> Result<(), String> {
    let fail = |e: csv::Error| format!("cannot write the output CSV {path}: {e}");
    let mut writer = csv::Writer::from_path(path).map_err(fail)?;
    writer
        .write_record(std::iter::once("t").chain(names.iter().copied()))
        .map_err(fail)?;
    for ((t, _), outputs) in rows.iter().zip(table) {
        let fields = outputs.iter().map(|value| match value {
            Value::Real(x) => format!("{x:?}"),
            Value::Integer(n) => n.to_string(),
            Value::Boolean(b) => u8::from(*b).to_string(),
        });
        writer
            .write_record(std::iter::once(format!("{t:?}")).chain(fields))
            .map_err(fail)?;
    }
    writer
        .flush()
        .map_err(|e| format!("cannot write the output CSV {path}: {e}"))
}
