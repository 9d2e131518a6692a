//! The campaign's results CSV: one row per sample, appended as each run finishes (so a killed
//! campaign loses at most the run in flight), parsed back on resume (a torn last line is
//! dropped), and rewritten sorted by sample index, atomically, when the campaign completes.

use anyhow::{Context, Result, bail};
use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The header of a campaign's results: `sample`, the input columns (SI, the parameters'
/// units), the QoI columns (their units in campaign.json), `status` (`ok` or `failed`) and
/// `error` (the reason of a failure).
pub fn header(inputs: &[String], qois: &[String]) -> Vec<String> {
    let mut h = vec!["sample".to_string()];
    h.extend(inputs.iter().cloned());
    h.extend(qois.iter().cloned());
    h.push("status".into());
    h.push("error".into());
    h
}

/// The result of one run for the CSV.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// The QoIs, in study order.
    Ok(Vec<f64>),
    /// Why the run failed.
    Failed(String),
}

/// One finished sample.
#[derive(Clone, Debug, PartialEq)]
pub struct ResultRow {
    /// Sample index (0-based, the row of the design).
    pub sample: usize,
    /// The inputs (SI), in study order.
    pub inputs: Vec<f64>,
    /// What the run gave.
    pub outcome: Outcome,
}

/// Shortest text that parses back to the same f64 (Rust's `Display` for f64).
pub fn format_value(v: f64) -> String {
    format!("{v}")
}

impl ResultRow {
    /// The row's fields as written to the CSV, for `n_qois` QoIs.
    pub fn fields(&self, n_qois: usize) -> Vec<String> {
        let mut f = Vec::with_capacity(self.inputs.len() + n_qois + 3);
        f.push(self.sample.to_string());
        f.extend(self.inputs.iter().map(|&v| format_value(v)));
        match &self.outcome {
            Outcome::Ok(values) => {
                f.extend(values.iter().map(|&v| format_value(v)));
                f.push("ok".into());
                f.push(String::new());
            }
            Outcome::Failed(reason) => {
                f.extend(std::iter::repeat_n(String::new(), n_qois));
                f.push("failed".into());
                // One line per row, so that a torn write can only affect the last line.
                f.push(reason.replace(['\n', '\r'], " "));
            }
        }
        f
    }
}

/// Encodes one CSV line (with its newline).
fn encode_line(fields: &[String]) -> Result<Vec<u8>> {
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    w.write_record(fields)?;
    w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))
}

/// Reads the complete rows of the results file `path` (none if it is missing) for a campaign of
/// `design.len()` samples with the columns `header`: the rows by sample index, as their CSV
/// fields, and the length of the file up to its last complete line (a last line without its
/// newline, a write torn by a kill, is not read). Every row must belong to the design (same
/// sample index, the same input values as text), else the campaign refuses to resume.
pub fn read_rows(
    path: &Path,
    header: &[String],
    design: &[Vec<f64>],
) -> Result<(BTreeMap<usize, Vec<String>>, usize)> {
    let n_inputs = design.first().map(Vec::len).unwrap_or(0);
    let name = path.display();
    let mut rows = BTreeMap::new();
    let existing = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Vec::new(),
        Err(e) => return Err(e).with_context(|| format!("cannot read results {name}")),
    };
    let complete = match existing.iter().rposition(|&b| b == b'\n') {
        Some(i) => i + 1,
        None => 0,
    };
    if complete > 0 {
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .from_reader(&existing[..complete]);
        let found = reader
            .headers()
            .with_context(|| format!("results {name}: unreadable header"))?;
        if found.iter().ne(header.iter().map(String::as_str)) {
            bail!(
                "results {name}: header {:?} is not the campaign header {header:?}",
                found.iter().collect::<Vec<_>>()
            );
        }
        for (i, record) in reader.records().enumerate() {
            let line = i + 2;
            let record = record.with_context(|| format!("results {name}, line {line}"))?;
            let fields: Vec<String> = record.iter().map(String::from).collect();
            if fields.len() != header.len() {
                bail!("results {name}, line {line}: {} fields", fields.len());
            }
            let sample: usize = fields[0].parse().with_context(|| {
                format!(
                    "results {name}, line {line}: bad sample index {:?}",
                    fields[0]
                )
            })?;
            let Some(inputs) = design.get(sample) else {
                bail!(
                    "results {name}, line {line}: sample {sample} is outside this campaign's {} samples",
                    design.len()
                );
            };
            if (0..n_inputs).any(|j| fields[1 + j] != format_value(inputs[j])) {
                bail!(
                    "results {name}, line {line}: the inputs of sample {sample} differ from this campaign's design (another seed or settings?)"
                );
            }
            if rows.insert(sample, fields).is_some() {
                bail!("results {name}, line {line}: sample {sample} appears twice");
            }
        }
    }
    Ok((rows, complete))
}

/// A results file open for appending, with the rows already in it.
pub struct ResultsFile {
    path: PathBuf,
    header: Vec<String>,
    file: File,
    /// Finished rows by sample index, as their CSV fields.
    rows: BTreeMap<usize, Vec<String>>,
}

impl ResultsFile {
    /// Opens `path` for a campaign of `design.len()` samples with the columns `header`. A
    /// missing or empty file is started with the header. An existing one is parsed: a last
    /// line without its newline (a write torn by a kill) is cut off; every complete row must
    /// belong to the design (same sample index and the same input values as text), else the
    /// campaign refuses to resume.
    pub fn open(path: &Path, header: &[String], design: &[Vec<f64>]) -> Result<ResultsFile> {
        let name = path.display();
        let (rows, complete) = read_rows(path, header, design)?;
        let mut file = OpenOptions::new()
            .create(true)
            .read(true)
            .write(true)
            .truncate(false)
            .open(path)
            .with_context(|| format!("cannot open results {name}"))?;
        file.set_len(complete as u64)
            .with_context(|| format!("cannot cut the torn last line of {name}"))?;
        use std::io::Seek;
        file.seek(std::io::SeekFrom::End(0))?;
        if complete == 0 {
            file.write_all(&encode_line(header)?)?;
            file.flush()?;
        }
        Ok(ResultsFile {
            path: path.to_path_buf(),
            header: header.to_vec(),
            file,
            rows,
        })
    }

    /// Samples already finished.
    pub fn finished(&self) -> impl Iterator<Item = usize> + '_ {
        self.rows.keys().copied()
    }

    /// Number of finished samples whose status is `failed`.
    pub fn failed(&self) -> usize {
        let status = self.header.len() - 2;
        self.rows.values().filter(|f| f[status] == "failed").count()
    }

    /// Number of finished samples.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// True when no sample has finished.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// Appends one finished row at once (a single write of the whole line).
    pub fn append(&mut self, row: &ResultRow) -> Result<()> {
        let fields = row.fields(self.header.len() - 3 - row.inputs.len());
        self.file
            .write_all(&encode_line(&fields)?)
            .with_context(|| format!("cannot append to {}", self.path.display()))?;
        self.file.flush()?;
        self.rows.insert(row.sample, fields);
        Ok(())
    }

    /// Rewrites the file sorted by sample index (see [`write_sorted`]).
    pub fn finalize(self) -> Result<()> {
        write_sorted(&self.path, &self.header, &self.rows)
    }
}

/// Writes a results file: the header, then the rows sorted by sample index; written to a
/// temporary file in the same directory, synced, then renamed over `path`. An interrupted or
/// sharded campaign written this way is byte for byte the file of an uninterrupted one.
pub fn write_sorted(
    path: &Path,
    header: &[String],
    rows: &BTreeMap<usize, Vec<String>>,
) -> Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let mut tmp = tempfile::NamedTempFile::new_in(dir)
        .with_context(|| format!("cannot create a temporary file in {}", dir.display()))?;
    tmp.write_all(&encode_line(header)?)?;
    for fields in rows.values() {
        tmp.write_all(&encode_line(fields)?)?;
    }
    tmp.as_file().sync_all()?;
    tmp.persist(path)
        .with_context(|| format!("cannot replace {}", path.display()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn design() -> Vec<Vec<f64>> {
        (0..4)
            .map(|i| vec![0.7 + i as f64 * 0.01, 0.6, 1000.0 / 3.0, 0.05, 978.0, 60.11])
            .collect()
    }

    fn names(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    fn paper_header() -> Vec<String> {
        header(
            &names(&["L_b", "L_c", "M", "Z", "K_xa", "K_wa"]),
            &names(&["qoi_mean_abs_x1", "qoi_mean_abs_f", "J1", "J2", "J3"]),
        )
    }

    fn row(sample: usize, d: &[Vec<f64>]) -> ResultRow {
        ResultRow {
            sample,
            inputs: d[sample].clone(),
            outcome: if sample == 2 {
                Outcome::Failed("fmi2DoStep failed:\n \"bad\", value".into())
            } else {
                Outcome::Ok(vec![1e-4 * sample as f64, 200.0, 0.0, 1.5, 3.25])
            },
        }
    }

    #[test]
    fn append_resume_torn_line_and_sorted_finalize() {
        let d = design();
        let h = paper_header();
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("results.csv");
        let mut f = ResultsFile::open(&p, &h, &d).unwrap();
        f.append(&row(3, &d)).unwrap();
        f.append(&row(1, &d)).unwrap();
        drop(f);
        // A torn write of row 0.
        let mut text = std::fs::read_to_string(&p).unwrap();
        let full = encode_line(&row(0, &d).fields(5)).unwrap();
        text.push_str(std::str::from_utf8(&full[..full.len() / 2]).unwrap());
        std::fs::write(&p, &text).unwrap();

        let mut f = ResultsFile::open(&p, &h, &d).unwrap();
        assert_eq!(f.finished().collect::<Vec<_>>(), vec![1, 3]);
        f.append(&row(2, &d)).unwrap();
        f.append(&row(0, &d)).unwrap();
        f.finalize().unwrap();

        // The same rows written in order, uninterrupted.
        let q = dir.path().join("reference.csv");
        let mut g = ResultsFile::open(&q, &h, &d).unwrap();
        for s in 0..4 {
            g.append(&row(s, &d)).unwrap();
        }
        g.finalize().unwrap();
        let got = std::fs::read_to_string(&p).unwrap();
        assert_eq!(got, std::fs::read_to_string(&q).unwrap());
        assert!(got.starts_with(
            "sample,L_b,L_c,M,Z,K_xa,K_wa,qoi_mean_abs_x1,qoi_mean_abs_f,J1,J2,J3,status,error\n"
        ));
        let mut r = csv::Reader::from_path(&p).unwrap();
        let recs: Vec<csv::StringRecord> = r.records().map(|r| r.unwrap()).collect();
        assert_eq!(recs.len(), 4);
        assert_eq!(&recs[2][12], "failed");
        assert_eq!(&recs[2][13], "fmi2DoStep failed:  \"bad\", value");
        assert_eq!(recs[1][3].parse::<f64>().unwrap(), 1000.0 / 3.0);
        // Finished rows survive a resume of the completed file.
        assert_eq!(ResultsFile::open(&p, &h, &d).unwrap().len(), 4);
    }

    #[test]
    fn refuses_rows_from_another_design() {
        let d = design();
        let h = paper_header();
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("results.csv");
        let mut f = ResultsFile::open(&p, &h, &d).unwrap();
        f.append(&row(1, &d)).unwrap();
        drop(f);
        let mut other = d.clone();
        other[1][0] += 1e-9;
        let e = ResultsFile::open(&p, &h, &other).err().unwrap().to_string();
        assert!(e.contains("line 2") && e.contains("sample 1"), "{e}");
        let e = ResultsFile::open(&p, &h, &d[..1])
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("outside"), "{e}");
        std::fs::write(&p, "a,b\n").unwrap();
        let e = ResultsFile::open(&p, &h, &d).err().unwrap().to_string();
        assert!(e.contains("header"), "{e}");
    }
}
