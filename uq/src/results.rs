//! Reader (and, for tests, writer) of a campaign results CSV. The header holds `sample`, the
//! campaign's input columns, its QoI columns, `status` and `error` (the master writes
//! `sample,<inputs...>,<qois...>,J1,J2,J3,status,error`); every column is found by name and
//! columns not asked for (J1..J3, ...) are ignored. Values are in the units of the inputs'
//! marginals and of the [`QoiSpec`]s. Only rows with status `ok` are used.

use crate::input::Inputs;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Columns every results file has besides the inputs and QoIs.
pub const RESERVED_COLUMNS: [&str; 3] = ["sample", "status", "error"];

/// Fewest successful runs a surrogate is fitted to.
pub const MIN_OK_RUNS: usize = 20;

/// One quantity of interest of a campaign: its results column and how to show it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct QoiSpec {
    /// Column name in the results CSV ("qoi_mean_abs_x1").
    pub column: String,
    /// SI unit of the values ("m", "N", "-").
    pub unit: String,
    /// Human-readable meaning ("mean |x1|"); may be empty (figures then show the column).
    #[serde(default)]
    pub label: String,
}

impl QoiSpec {
    /// A QoI from its column, unit and label.
    pub fn new(column: &str, unit: &str, label: &str) -> Self {
        QoiSpec {
            column: column.to_string(),
            unit: unit.to_string(),
            label: label.to_string(),
        }
    }

    /// The label, or the column when there is none: "mean |x1|".
    pub fn display_name(&self) -> &str {
        if self.label.is_empty() {
            &self.column
        } else {
            &self.label
        }
    }

    /// Axis label of figures: "mean |x1| (m)".
    pub fn axis_label(&self) -> String {
        format!("{} ({})", self.display_name(), self.unit)
    }
}

/// Checks the columns a campaign asks for: at least one input and one QoI, non-empty names,
/// all distinct, none of [`RESERVED_COLUMNS`].
pub fn check_columns(inputs: &Inputs, qois: &[QoiSpec]) -> Result<(), String> {
    inputs.validate()?;
    if qois.is_empty() {
        return Err("qois: at least one QoI is needed".into());
    }
    let names: Vec<&str> = inputs
        .marginals
        .iter()
        .map(|m| m.name.as_str())
        .chain(qois.iter().map(|q| q.column.as_str()))
        .collect();
    for (i, n) in names.iter().enumerate() {
        if n.is_empty() {
            return Err("qois: a QoI has an empty column name".into());
        }
        if RESERVED_COLUMNS.contains(n) {
            return Err(format!(
                "column `{n}` is reserved for the results file's own columns (sample, status, error)"
            ));
        }
        if names[..i].contains(n) {
            return Err(format!(
                "column `{n}` is named twice among the inputs and QoIs; they must be distinct"
            ));
        }
    }
    Ok(())
}

/// The successful runs of a campaign.
#[derive(Debug, Clone)]
pub struct CampaignResults {
    /// The results CSV read.
    pub path: PathBuf,
    /// Sample ids of the ok rows.
    pub samples: Vec<u64>,
    /// Inputs of the ok rows (one row per run), in the order of the [`Inputs`] read.
    pub x: Vec<Vec<f64>>,
    /// QoIs of the ok rows: one vector per [`QoiSpec`] read, in their order.
    pub y: Vec<Vec<f64>>,
    /// Rows with status `failed`.
    pub failed: usize,
}

/// Reads a results file: the columns of `inputs` (each value must lie in its marginal's
/// support) and of `qois`, found by name in the header. Errors name the file, the line and
/// the column; at least [`MIN_OK_RUNS`] ok rows are needed.
pub fn read_results(
    path: &Path,
    inputs: &Inputs,
    qois: &[QoiSpec],
) -> Result<CampaignResults, String> {
    read_results_needing(path, inputs, qois, MIN_OK_RUNS, "")
}

/// [`read_results`] needing at least `min_ok_runs` ok rows (at least [`MIN_OK_RUNS`]);
/// `reason` (may be empty) says why, in the error.
pub fn read_results_needing(
    path: &Path,
    inputs: &Inputs,
    qois: &[QoiSpec],
    min_ok_runs: usize,
    reason: &str,
) -> Result<CampaignResults, String> {
    let min_ok_runs = min_ok_runs.max(MIN_OK_RUNS);
    let shown = path.display();
    check_columns(inputs, qois).map_err(|e| format!("{shown}: {e}"))?;
    let mut rd = csv::ReaderBuilder::new()
        .has_headers(true)
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| format!("{shown}: cannot open campaign results: {e}"))?;
    let header = rd
        .headers()
        .map_err(|e| format!("{shown}: cannot read the header: {e}"))?
        .clone();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| format!("{shown}: line 1: missing column `{name}` in the header"))
    };
    let xi: Vec<usize> = inputs
        .marginals
        .iter()
        .map(|m| col(&m.name))
        .collect::<Result<_, _>>()?;
    let yi: Vec<usize> = qois
        .iter()
        .map(|q| col(&q.column))
        .collect::<Result<_, _>>()?;
    let si = col("sample")?;
    let st = col("status")?;
    let mut out = CampaignResults {
        path: path.to_path_buf(),
        samples: Vec::new(),
        x: Vec::new(),
        y: vec![Vec::new(); qois.len()],
        failed: 0,
    };
    // line of each sample id seen (ok and failed rows alike: one run, one row)
    let mut seen: std::collections::HashMap<u64, u64> = std::collections::HashMap::new();
    for rec in rd.records() {
        let rec = rec.map_err(|e| {
            let line = e.position().map(|p| p.line()).unwrap_or(0);
            format!("{shown}: line {line}: malformed row: {e}")
        })?;
        let line = rec.position().map(|p| p.line()).unwrap_or(0);
        let field = |k: usize, name: &str| -> Result<&str, String> {
            rec.get(k)
                .ok_or_else(|| format!("{shown}: line {line}: missing field `{name}`"))
        };
        let sample_text = field(si, "sample")?;
        let sample: u64 = sample_text.parse().map_err(|_| {
            format!("{shown}: line {line}: column `sample`: `{sample_text}` is not an integer")
        })?;
        if let Some(first) = seen.insert(sample, line) {
            return Err(format!(
                "{shown}: line {line}: column `sample`: sample {sample} again (first at line {first}); every run must appear once"
            ));
        }
        match field(st, "status")? {
            "ok" => {}
            "failed" => {
                out.failed += 1;
                continue;
            }
            other => {
                return Err(format!(
                    "{shown}: line {line}: status must be `ok` or `failed`, got `{other}`"
                ));
            }
        }
        let num = |k: usize, name: &str| -> Result<f64, String> {
            let s = field(k, name)?;
            let v: f64 = s.parse().map_err(|_| {
                format!("{shown}: line {line}: column `{name}`: `{s}` is not a number")
            })?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(format!(
                    "{shown}: line {line}: column `{name}`: value {v} is not finite"
                ))
            }
        };
        out.samples.push(sample);
        let mut row = Vec::with_capacity(xi.len());
        for (&k, m) in xi.iter().zip(&inputs.marginals) {
            let v = num(k, &m.name)?;
            if !m.distribution.in_support(v) {
                return Err(format!(
                    "{shown}: line {line}: column `{}`: {v} is outside the support of its distribution {} ({})",
                    m.name,
                    m.distribution,
                    m.distribution.support_description()
                ));
            }
            row.push(v);
        }
        out.x.push(row);
        for (q, (&k, spec)) in yi.iter().zip(qois).enumerate() {
            out.y[q].push(num(k, &spec.column)?);
        }
    }
    if out.x.len() < min_ok_runs {
        return Err(format!(
            "{shown}: only {} successful runs ({} failed); at least {min_ok_runs} are needed to fit a surrogate{reason}",
            out.x.len(),
            out.failed
        ));
    }
    Ok(out)
}

/// Writes a results file in the campaign's layout (tests and examples):
/// `sample,<inputs...>,<qois...>,J1,J2,J3,status,error`, the header the master writes for the
/// paper's columns. `rows` holds (input values, QoI values) per sample, in the order of the
/// names; every row has status `ok` and zero tracking metrics.
pub fn write_results<I: AsRef<str>, Q: AsRef<str>>(
    path: &Path,
    inputs: &[I],
    qois: &[Q],
    rows: &[(Vec<f64>, Vec<f64>)],
) -> Result<(), String> {
    let shown = path.display();
    let mut w = csv::Writer::from_path(path).map_err(|e| format!("{shown}: {e}"))?;
    let err = |e: csv::Error| format!("{shown}: {e}");
    let mut header = vec!["sample"];
    header.extend(inputs.iter().map(|s| s.as_ref()));
    header.extend(qois.iter().map(|s| s.as_ref()));
    header.extend(["J1", "J2", "J3", "status", "error"]);
    w.write_record(&header).map_err(err)?;
    for (i, (x, q)) in rows.iter().enumerate() {
        if x.len() != inputs.len() || q.len() != qois.len() {
            return Err(format!(
                "{shown}: row {i} has {} inputs and {} QoIs, expected {} and {}",
                x.len(),
                q.len(),
                inputs.len(),
                qois.len()
            ));
        }
        let mut rec = vec![i.to_string()];
        rec.extend(x.iter().map(|v| format!("{v:e}")));
        rec.extend(q.iter().map(|v| format!("{v:e}")));
        rec.extend(["0", "0", "0", "ok", ""].map(String::from));
        w.write_record(&rec).map_err(err)?;
    }
    w.flush().map_err(|e| format!("{shown}: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::{Distribution, Marginal};
    use crate::synthetic::{paper_qois, paper_table1_inputs};

    fn rows(n: usize) -> Vec<(Vec<f64>, Vec<f64>)> {
        paper_table1_inputs()
            .sample_lhs(n, 3)
            .into_iter()
            .map(|x| {
                let q = vec![x[1] * 1e-3, x[2] * 0.2];
                (x, q)
            })
            .collect()
    }

    fn write(p: &Path, rows: &[(Vec<f64>, Vec<f64>)]) {
        let q: Vec<String> = paper_qois().into_iter().map(|q| q.column).collect();
        write_results(p, &paper_table1_inputs().names(), &q, rows).unwrap();
    }

    fn read(p: &Path) -> Result<CampaignResults, String> {
        read_results(p, &paper_table1_inputs(), &paper_qois())
    }

    #[test]
    fn round_trip_and_failed_rows() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.csv");
        write(&p, &rows(30));
        let mut text = std::fs::read_to_string(&p).unwrap();
        text.push_str("30,1,1,1,1,1,1,,,,,,failed,solver diverged\n");
        std::fs::write(&p, text).unwrap();
        let r = read(&p).unwrap();
        assert_eq!((r.x.len(), r.failed, r.y.len()), (30, 1, 2));
        assert_eq!(r.x[0], rows(30)[0].0);
        assert_eq!(r.y[1][3], rows(30)[3].1[1]);
    }

    #[test]
    fn columns_are_found_by_name_and_others_ignored() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.csv");
        // the QoIs before the inputs, an unknown column in between, status before sample
        let mut text = String::from("y,extra,b,a,status,error,sample\n");
        for i in 0..25 {
            let (a, b) = (0.1 + 0.01 * i as f64, -3.0 + 0.2 * i as f64);
            text += &format!("{},{},{b},{a},ok,,{i}\n", 2.0 * a, i * 7);
        }
        std::fs::write(&p, text).unwrap();
        let inputs = Inputs::new(vec![
            Marginal::new("a", Distribution::uniform(0.0, 1.0).unwrap(), "m").unwrap(),
            Marginal::new("b", Distribution::normal(0.0, 2.0).unwrap(), "kg").unwrap(),
        ])
        .unwrap();
        let r = read_results(&p, &inputs, &[QoiSpec::new("y", "N", "force")]).unwrap();
        assert_eq!(r.x[3], vec![0.1 + 0.01 * 3.0, -3.0 + 0.2 * 3.0]);
        assert_eq!(
            r.y,
            vec![r.x.iter().map(|x| 2.0 * x[0]).collect::<Vec<_>>()]
        );
        assert_eq!(r.samples[24], 24);
    }

    #[test]
    fn values_outside_the_support_name_the_distribution() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("support.csv");
        let inputs = Inputs::new(vec![
            Marginal::new("u", Distribution::uniform(0.0, 2.0).unwrap(), "m").unwrap(),
            Marginal::new(
                "t",
                Distribution::truncated_normal(1.0, 1.0, 0.0, 3.0).unwrap(),
                "s",
            )
            .unwrap(),
        ])
        .unwrap();
        let qois = [QoiSpec::new("y", "-", "")];
        let mut good: Vec<(Vec<f64>, Vec<f64>)> = (0..25)
            .map(|i| (vec![0.05 * i as f64, 1.0], vec![1.0]))
            .collect();
        write_results(&p, &inputs.names(), &["y"], &good).unwrap();
        assert!(read_results(&p, &inputs, &qois).is_ok());
        good[6].0[0] = 2.5;
        write_results(&p, &inputs.names(), &["y"], &good).unwrap();
        let e = read_results(&p, &inputs, &qois).unwrap_err();
        assert!(
            e.contains("support.csv")
                && e.contains("line 8")
                && e.contains("column `u`")
                && e.contains("2.5")
                && e.contains("uniform(lower 0, upper 2)")
                && e.contains("must be in [0, 2]"),
            "{e}"
        );
        good[6].0[0] = 1.0;
        good[9].0[1] = 0.0;
        write_results(&p, &inputs.names(), &["y"], &good).unwrap();
        let e = read_results(&p, &inputs, &qois).unwrap_err();
        assert!(
            e.contains("line 11") && e.contains("column `t`") && e.contains("truncated_normal"),
            "{e}"
        );
        // the paper's lognormals
        let pth = dir.path().join("neg.csv");
        let mut r = rows(25);
        r[2].0[2] = -5.0;
        write(&pth, &r);
        let e = read(&pth).unwrap_err();
        assert!(
            e.contains("line 4") && e.contains("`M`") && e.contains("must be > 0"),
            "{e}"
        );
    }

    #[test]
    fn requested_columns_must_be_distinct() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.csv");
        write(&p, &rows(25));
        let e =
            read_results(&p, &paper_table1_inputs(), &[QoiSpec::new("M", "kg", "")]).unwrap_err();
        assert!(e.contains("`M` is named twice"), "{e}");
        let e = read_results(&p, &paper_table1_inputs(), &[]).unwrap_err();
        assert!(e.contains("at least one QoI"), "{e}");
        let e = read_results(
            &p,
            &paper_table1_inputs(),
            &[QoiSpec::new("status", "-", "")],
        )
        .unwrap_err();
        assert!(e.contains("reserved"), "{e}");
    }

    #[test]
    fn malformed_rows_name_file_line_and_column() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("bad.csv");
        write(&p, &rows(25));
        let text = std::fs::read_to_string(&p).unwrap();
        let mut lines: Vec<String> = text.lines().map(String::from).collect();
        lines[4] = lines[4].replacen(",ok,", ",maybe,", 1);
        std::fs::write(&p, lines.join("\n")).unwrap();
        let e = read(&p).unwrap_err();
        assert!(
            e.contains("bad.csv") && e.contains("line 5") && e.contains("status"),
            "{e}"
        );

        let mut lines: Vec<String> = text.lines().map(String::from).collect();
        let mut f: Vec<&str> = lines[7].split(',').collect();
        f[3] = "heavy";
        lines[7] = f.join(",");
        std::fs::write(&p, lines.join("\n")).unwrap();
        let e = read(&p).unwrap_err();
        assert!(
            e.contains("line 8") && e.contains("`M`") && e.contains("heavy"),
            "{e}"
        );

        let mut lines: Vec<String> = text.lines().map(String::from).collect();
        lines[2] = "1,2,3".into();
        std::fs::write(&p, lines.join("\n")).unwrap();
        let e = read(&p).unwrap_err();
        assert!(e.contains("line 3"), "{e}");
    }

    #[test]
    fn too_few_runs_and_missing_columns_are_reported() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("small.csv");
        write(&p, &rows(19));
        let e = read(&p).unwrap_err();
        assert!(e.contains("only 19 successful runs"), "{e}");
        std::fs::write(&p, "sample,L_b\n1,2\n").unwrap();
        assert!(read(&p).unwrap_err().contains("missing column `L_c`"));
        assert!(
            read(&dir.path().join("none.csv"))
                .unwrap_err()
                .contains("cannot open")
        );
    }
}
