//! Reader (and, for tests, writer) of a campaign results CSV: header
//! `sample,L_b,L_c,M,Z,K_xa,K_wa,qoi_mean_abs_x1,qoi_mean_abs_f,J1,J2,J3,status,error`,
//! inputs in SI (m, m, kg, -, Ns/m, N), QoIs in m and N. Only rows with status `ok` are used.

use std::path::{Path, PathBuf};

/// Input columns, in the order of [`crate::input::CAMPAIGN_INPUTS`].
pub const INPUT_COLUMNS: [&str; 6] = ["L_b", "L_c", "M", "Z", "K_xa", "K_wa"];
/// QoI columns: mean |x1| (m) and mean |f| (N).
pub const QOI_COLUMNS: [&str; 2] = ["qoi_mean_abs_x1", "qoi_mean_abs_f"];
/// Full header written by the campaign.
pub const HEADER: [&str; 14] = [
    "sample",
    "L_b",
    "L_c",
    "M",
    "Z",
    "K_xa",
    "K_wa",
    "qoi_mean_abs_x1",
    "qoi_mean_abs_f",
    "J1",
    "J2",
    "J3",
    "status",
    "error",
];
/// Fewest successful runs a surrogate is fitted to.
pub const MIN_OK_RUNS: usize = 20;

/// The successful runs of a campaign.
#[derive(Debug, Clone)]
pub struct CampaignResults {
    pub path: PathBuf,
    /// Sample ids of the ok rows.
    pub samples: Vec<u64>,
    /// Inputs of the ok rows (SI), columns as [`INPUT_COLUMNS`].
    pub x: Vec<Vec<f64>>,
    /// QoIs of the ok rows, one vector per [`QOI_COLUMNS`] entry.
    pub y: [Vec<f64>; 2],
    /// Rows with status `failed`.
    pub failed: usize,
}

/// Reads a results file; errors name the file, the line and the column.
pub fn read_results(path: &Path) -> Result<CampaignResults, String> {
    let shown = path.display();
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
    let xi: Vec<usize> = INPUT_COLUMNS
        .iter()
        .map(|c| col(c))
        .collect::<Result<_, _>>()?;
    let yi: Vec<usize> = QOI_COLUMNS
        .iter()
        .map(|c| col(c))
        .collect::<Result<_, _>>()?;
    let si = col("sample")?;
    let st = col("status")?;
    let mut out = CampaignResults {
        path: path.to_path_buf(),
        samples: Vec::new(),
        x: Vec::new(),
        y: [Vec::new(), Vec::new()],
        failed: 0,
    };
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
        let sample = field(si, "sample")?;
        out.samples.push(sample.parse().map_err(|_| {
            format!("{shown}: line {line}: column `sample`: `{sample}` is not an integer")
        })?);
        let mut row = Vec::with_capacity(6);
        for (&k, name) in xi.iter().zip(INPUT_COLUMNS) {
            let v = num(k, name)?;
            if v <= 0.0 {
                return Err(format!(
                    "{shown}: line {line}: column `{name}`: {v} is outside the support of a lognormal input (must be > 0)"
                ));
            }
            row.push(v);
        }
        out.x.push(row);
        for (q, (&k, name)) in yi.iter().zip(QOI_COLUMNS).enumerate() {
            out.y[q].push(num(k, name)?);
        }
    }
    if out.x.len() < MIN_OK_RUNS {
        return Err(format!(
            "{shown}: only {} successful runs ({} failed); at least {MIN_OK_RUNS} are needed to fit a surrogate",
            out.x.len(),
            out.failed
        ));
    }
    Ok(out)
}

/// Writes a results file in the campaign's format (tests and examples): `rows` holds
/// (inputs, [qoi_x1, qoi_f]) per sample; every row has status `ok` and zero tracking metrics.
pub fn write_results(path: &Path, rows: &[(Vec<f64>, [f64; 2])]) -> Result<(), String> {
    let mut w = csv::Writer::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let err = |e: csv::Error| format!("{}: {e}", path.display());
    w.write_record(HEADER).map_err(err)?;
    for (i, (x, q)) in rows.iter().enumerate() {
        let mut rec = vec![i.to_string()];
        rec.extend(x.iter().map(|v| format!("{v:e}")));
        rec.extend(q.iter().map(|v| format!("{v:e}")));
        rec.extend(["0", "0", "0", "ok", ""].map(String::from));
        w.write_record(&rec).map_err(err)?;
    }
    w.flush().map_err(|e| format!("{}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows(n: usize) -> Vec<(Vec<f64>, [f64; 2])> {
        crate::input::campaign_inputs()
            .sample_lhs(n, 3)
            .into_iter()
            .map(|x| {
                let q = [x[1] * 1e-3, x[2] * 0.2];
                (x, q)
            })
            .collect()
    }

    #[test]
    fn round_trip_and_failed_rows() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.csv");
        write_results(&p, &rows(30)).unwrap();
        let mut text = std::fs::read_to_string(&p).unwrap();
        text.push_str("30,1,1,1,1,1,1,,,,,,failed,solver diverged\n");
        std::fs::write(&p, text).unwrap();
        let r = read_results(&p).unwrap();
        assert_eq!((r.x.len(), r.failed), (30, 1));
        assert_eq!(r.x[0], rows(30)[0].0);
    }

    #[test]
    fn malformed_rows_name_file_line_and_column() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("bad.csv");
        write_results(&p, &rows(25)).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        let mut lines: Vec<String> = text.lines().map(String::from).collect();
        lines[4] = lines[4].replacen(",ok,", ",maybe,", 1);
        std::fs::write(&p, lines.join("\n")).unwrap();
        let e = read_results(&p).unwrap_err();
        assert!(
            e.contains("bad.csv") && e.contains("line 5") && e.contains("status"),
            "{e}"
        );

        let mut lines: Vec<String> = text.lines().map(String::from).collect();
        let mut f: Vec<&str> = lines[7].split(',').collect();
        f[3] = "heavy";
        lines[7] = f.join(",");
        std::fs::write(&p, lines.join("\n")).unwrap();
        let e = read_results(&p).unwrap_err();
        assert!(
            e.contains("line 8") && e.contains("`M`") && e.contains("heavy"),
            "{e}"
        );

        let mut lines: Vec<String> = text.lines().map(String::from).collect();
        lines[2] = "1,2,3".into();
        std::fs::write(&p, lines.join("\n")).unwrap();
        let e = read_results(&p).unwrap_err();
        assert!(e.contains("line 3"), "{e}");
    }

    #[test]
    fn too_few_runs_and_missing_columns_are_reported() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("small.csv");
        write_results(&p, &rows(19)).unwrap();
        let e = read_results(&p).unwrap_err();
        assert!(e.contains("only 19 successful runs"), "{e}");
        std::fs::write(&p, "sample,L_b\n1,2\n").unwrap();
        assert!(
            read_results(&p)
                .unwrap_err()
                .contains("missing column `L_c`")
        );
        assert!(
            read_results(&dir.path().join("none.csv"))
                .unwrap_err()
                .contains("cannot open")
        );
    }
}
