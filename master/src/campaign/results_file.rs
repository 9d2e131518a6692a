//! The campaign's results CSV: one row per sample, appended as each run finishes (so a killed
//! campaign loses at most the run in flight), parsed back on resume (a torn last line is
//! dropped), and rewritten sorted by sample index, atomically, when the campaign completes.

use super::files::write_atomically;
use anyhow::{Context, Result, bail};
use sha2::{Digest, Sha256};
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
        .buffer_capacity(256)
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    w.write_record(fields)?;
    w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))
}

/// The row digests beside the results file `csv` (`results.csv`: `results.sha256`): a line
/// `sample,SHA-256 of the row's CSV line` per row, appended just before the row, so that a row
/// edited after srths wrote it is found on resume and by merge.
pub fn digests_path(csv: &Path) -> PathBuf {
    csv.with_extension("sha256")
}

/// SHA-256 (hex) of an encoded CSV line.
fn line_digest(line: &[u8]) -> String {
    format!("{:x}", Sha256::digest(line))
}

/// The digests line of a row.
fn digest_line(sample: usize, line: &[u8]) -> String {
    format!("{sample},{}\n", line_digest(line))
}

/// Length of `bytes` up to its last newline (a last line without one is a write torn by a kill).
fn complete_len(bytes: &[u8]) -> usize {
    bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1)
}

/// Reads a digests file: the last digest of each sample and the length up to its last complete
/// line; `None` when there is no such file.
fn read_digests(path: &Path) -> Result<Option<(BTreeMap<usize, String>, usize)>> {
    let name = path.display();
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e).with_context(|| format!("cannot read row digests {name}")),
    };
    let complete = complete_len(&bytes);
    let text = std::str::from_utf8(&bytes[..complete])
        .with_context(|| format!("row digests {name}: not text"))?;
    let mut out = BTreeMap::new();
    for (i, l) in text.lines().enumerate() {
        let parsed = l.split_once(',').and_then(|(s, d)| {
            let ok = d.len() == 64 && d.bytes().all(|b| b.is_ascii_hexdigit());
            Some((s.parse::<usize>().ok()?, d)).filter(|_| ok)
        });
        let Some((s, d)) = parsed else {
            bail!(
                "row digests {name}, line {}: expected `sample,sha256`, got {l:?}",
                i + 1
            );
        };
        out.insert(s, d.to_string());
    }
    Ok(Some((out, complete)))
}

/// The complete rows of a results file, read and checked.
pub struct RowsRead {
    /// The rows by sample index, as their CSV fields.
    pub rows: BTreeMap<usize, Vec<String>>,
    /// Length of the results file up to its last complete line.
    csv_len: usize,
    /// Length of the digests file up to its last complete line (`None`: there is none).
    digests_len: Option<usize>,
}

/// Reads the complete rows of the results file `path` (none if it is missing) for a campaign of
/// `design.len()` samples with the columns `header`, a last line without its newline (a write
/// torn by a kill) left out. Every row is checked, else the campaign refuses to resume (and
/// merge to merge), naming the line: the header; the number of fields; the sample index (in
/// the design, once); the inputs (those of the design, as text); the status (`ok` with finite
/// QoIs and no error, or `failed` without QoIs); and, when the file has its row digests
/// ([`digests_path`]), the row's digest. Without its digests file, a results file is refused
/// when `digests_required` (its campaign recorded them), else read with a warning (a file of
/// srths before row digests).
pub fn read_rows(
    path: &Path,
    header: &[String],
    design: &[Vec<f64>],
    digests_required: bool,
) -> Result<RowsRead> {
    let n_inputs = design.first().map(Vec::len).unwrap_or(0);
    let n_qois = header.len().saturating_sub(3 + n_inputs);
    let name = path.display();
    let mut rows = BTreeMap::new();
    let existing = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Vec::new(),
        Err(e) => return Err(e).with_context(|| format!("cannot read results {name}")),
    };
    let digests_file = digests_path(path);
    let digests = read_digests(&digests_file)?;
    let complete = complete_len(&existing);
    if complete > 0 {
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .from_reader(&existing[..complete]);
        let found = reader
            .headers()
            .with_context(|| format!("results {name}: unreadable header"))?;
        if found.iter().ne(header.iter().map(String::as_str)) {
            let mut diff = Vec::new();
            super::json_differences(
                "header",
                &serde_json::json!(found.iter().collect::<Vec<_>>()),
                &serde_json::json!(header),
                &mut diff,
            );
            bail!(
                "results {name}: the header is not this campaign's:\n  {}",
                super::shorten(&diff).join("\n  ")
            );
        }
        let mut record = csv::StringRecord::new();
        for line in 2.. {
            let at = || format!("results {name}, line {line}");
            // The row's bytes as in the file (the line its digest was made of).
            let start = reader.position().byte() as usize;
            if !reader.read_record(&mut record).with_context(at)? {
                break;
            }
            let raw = &existing[start..reader.position().byte() as usize];
            let fields: Vec<String> = record.iter().map(String::from).collect();
            if fields.len() != header.len() {
                bail!("{}: {} fields", at(), fields.len());
            }
            let sample: usize = fields[0]
                .parse()
                .with_context(|| format!("{}: bad sample index {:?}", at(), fields[0]))?;
            let Some(inputs) = design.get(sample) else {
                bail!(
                    "{}: sample {sample} is outside this campaign's {} samples",
                    at(),
                    design.len()
                );
            };
            if (0..n_inputs).any(|j| fields[1 + j] != format_value(inputs[j])) {
                bail!(
                    "{}: the inputs of sample {sample} differ from this campaign's design (another seed or settings?)",
                    at()
                );
            }
            let qois = &fields[1 + n_inputs..1 + n_inputs + n_qois];
            let columns = &header[1 + n_inputs..1 + n_inputs + n_qois];
            match fields[header.len() - 2].as_str() {
                "ok" => {
                    for (v, c) in qois.iter().zip(columns) {
                        if !v.parse::<f64>().is_ok_and(f64::is_finite) {
                            bail!(
                                "{}: sample {sample}: QoI {c} = {v:?} is not finite (a row of status `ok` has finite QoIs)",
                                at()
                            );
                        }
                    }
                    if !fields[header.len() - 1].is_empty() {
                        bail!(
                            "{}: sample {sample}: a row of status `ok` with an error",
                            at()
                        );
                    }
                }
                "failed" => {
                    if let Some((v, c)) = qois.iter().zip(columns).find(|(v, _)| !v.is_empty()) {
                        bail!(
                            "{}: sample {sample}: a row of status `failed` with a QoI ({c} = {v:?})",
                            at()
                        );
                    }
                }
                other => bail!(
                    "{}: sample {sample}: status {other:?} (expected `ok` or `failed`)",
                    at()
                ),
            }
            if let Some((d, _)) = &digests {
                let dname = digests_file.display();
                match d.get(&sample) {
                    None => bail!(
                        "{}: sample {sample} has no digest in {dname}: srths did not write this row; delete it to run the sample again",
                        at()
                    ),
                    Some(want) if *want != line_digest(raw) => bail!(
                        "{}: sample {sample} was edited after srths wrote it (its SHA-256 is not the one in {dname}); restore the row, or delete it to run the sample again",
                        at()
                    ),
                    Some(_) => {}
                }
            }
            if rows.insert(sample, fields).is_some() {
                bail!("{}: sample {sample} appears twice", at());
            }
        }
    }
    if digests.is_none() && !rows.is_empty() && digests_required {
        bail!(
            "results {name}: its row digests {} are missing, so its rows cannot be checked for edits; restore the file, or move the results away to run the campaign afresh",
            digests_file.display()
        );
    }
    if digests.is_none() && !rows.is_empty() {
        log::warn!(
            "results {name} has no row digests ({} is missing: written by an older srths?): its rows are checked, but edits made to them cannot be detected",
            digests_file.display()
        );
    }
    Ok(RowsRead {
        rows,
        csv_len: complete,
        digests_len: digests.map(|(_, n)| n),
    })
}

/// A results file open for appending (O_APPEND), with the rows already in it, and its row
/// digests.
pub struct ResultsFile {
    path: PathBuf,
    header: Vec<String>,
    file: File,
    digests: File,
    /// Finished rows by sample index, as their CSV fields.
    rows: BTreeMap<usize, Vec<String>>,
}

/// Opens `path` for appending, cut to `len` bytes (a torn last line removed).
fn open_append(path: &Path, len: u64) -> Result<File> {
    let name = path.display();
    let file = OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .with_context(|| format!("cannot open {name}"))?;
    file.set_len(len)
        .with_context(|| format!("cannot cut the torn last line of {name}"))?;
    Ok(file)
}

impl ResultsFile {
    /// Opens `path` for a campaign of `design.len()` samples with the columns `header`. A
    /// missing or empty file is started with the header. An existing one is read and checked
    /// ([`read_rows`], its digests file required with `digests_required`): a last line without
    /// its newline (a write torn by a kill) is cut off; every complete row must pass, else the
    /// campaign refuses to resume. With `retry_failed` the rows of status `failed` are dropped
    /// first, so that their samples run again.
    pub fn open(
        path: &Path,
        header: &[String],
        design: &[Vec<f64>],
        digests_required: bool,
        retry_failed: bool,
    ) -> Result<ResultsFile> {
        let mut read = read_rows(path, header, design, digests_required)?;
        let status = header.len() - 2;
        if retry_failed && read.rows.values().any(|f| f[status] == "failed") {
            read.rows.retain(|_, f| f[status] != "failed");
            write_sorted(path, header, &read.rows)?;
            return ResultsFile::open(path, header, design, digests_required, false);
        }
        let mut file = open_append(path, read.csv_len as u64)?;
        if read.csv_len == 0 {
            file.write_all(&encode_line(header)?)?;
        }
        let dpath = digests_path(path);
        let digests = match read.digests_len {
            Some(n) => open_append(&dpath, n as u64)?,
            None => {
                // A new campaign, or a results file of srths before row digests: its rows
                // (checked) get theirs now.
                write_digests(&dpath, &read.rows)?;
                open_append(&dpath, std::fs::metadata(&dpath)?.len())?
            }
        };
        Ok(ResultsFile {
            path: path.to_path_buf(),
            header: header.to_vec(),
            file,
            digests,
            rows: read.rows,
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

    /// Appends one finished row: its digest, then the row, each in a single write.
    pub fn append(&mut self, row: &ResultRow) -> Result<()> {
        let fields = row.fields(self.header.len() - 3 - row.inputs.len());
        let line = encode_line(&fields)?;
        let name = self.path.display();
        self.digests
            .write_all(digest_line(row.sample, &line).as_bytes())
            .with_context(|| format!("cannot append to the row digests of {name}"))?;
        self.file
            .write_all(&line)
            .with_context(|| format!("cannot append to {name}"))?;
        self.rows.insert(row.sample, fields);
        Ok(())
    }

    /// Rewrites the file sorted by sample index (see [`write_sorted`]).
    pub fn finalize(self) -> Result<()> {
        write_sorted(&self.path, &self.header, &self.rows)
    }
}

/// Writes the digests file `path` of `rows`, sorted by sample, atomically.
fn write_digests(path: &Path, rows: &BTreeMap<usize, Vec<String>>) -> Result<()> {
    write_atomically(path, |w| {
        for (s, fields) in rows {
            w.write_all(digest_line(*s, &encode_line(fields)?).as_bytes())?;
        }
        Ok(())
    })
}

/// Writes a results file: the header, then the rows sorted by sample index, atomically
/// ([`write_atomically`]), then its row digests in the same order. An interrupted or sharded
/// campaign written this way is byte for byte the file of an uninterrupted one.
pub fn write_sorted(
    path: &Path,
    header: &[String],
    rows: &BTreeMap<usize, Vec<String>>,
) -> Result<()> {
    let mut digests = String::new();
    write_atomically(path, |w| {
        w.write_all(&encode_line(header)?)?;
        for (s, fields) in rows {
            let line = encode_line(fields)?;
            w.write_all(&line)?;
            digests += &digest_line(*s, &line);
        }
        Ok(())
    })?;
    write_atomically(
        &digests_path(path),
        |w| Ok(w.write_all(digests.as_bytes())?),
    )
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
        let mut f = ResultsFile::open(&p, &h, &d, false, false).unwrap();
        f.append(&row(3, &d)).unwrap();
        f.append(&row(1, &d)).unwrap();
        drop(f);
        // A torn write of row 0.
        let mut text = std::fs::read_to_string(&p).unwrap();
        let full = encode_line(&row(0, &d).fields(5)).unwrap();
        text.push_str(std::str::from_utf8(&full[..full.len() / 2]).unwrap());
        std::fs::write(&p, &text).unwrap();

        let mut f = ResultsFile::open(&p, &h, &d, false, false).unwrap();
        assert_eq!(f.finished().collect::<Vec<_>>(), vec![1, 3]);
        f.append(&row(2, &d)).unwrap();
        f.append(&row(0, &d)).unwrap();
        f.finalize().unwrap();

        // The same rows written in order, uninterrupted.
        let q = dir.path().join("reference.csv");
        let mut g = ResultsFile::open(&q, &h, &d, false, false).unwrap();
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
        assert_eq!(
            ResultsFile::open(&p, &h, &d, false, false).unwrap().len(),
            4
        );
    }

    #[test]
    fn refuses_rows_from_another_design() {
        let d = design();
        let h = paper_header();
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("results.csv");
        let mut f = ResultsFile::open(&p, &h, &d, false, false).unwrap();
        f.append(&row(1, &d)).unwrap();
        drop(f);
        let mut other = d.clone();
        other[1][0] += 1e-9;
        let e = ResultsFile::open(&p, &h, &other, false, false)
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("line 2") && e.contains("sample 1"), "{e}");
        let e = ResultsFile::open(&p, &h, &d[..1], false, false)
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("outside"), "{e}");
        std::fs::write(&p, "a,b\n").unwrap();
        let e = ResultsFile::open(&p, &h, &d, false, false)
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("header"), "{e}");
    }
}
