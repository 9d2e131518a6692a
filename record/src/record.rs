//! Ground-motion records as read from disk: a two-column text file (time, acceleration) or the
//! PEER NGA `.AT2` format. Accelerations are converted to m/s^2 at this boundary.
//!
//! Every parse error names the file and the 1-based line it comes from. Lines end with LF, CRLF
//! or a lone CR; a UTF-8 byte-order mark at the start is skipped. A file larger than
//! [`MAX_RECORD_BYTES`] is refused before it is read.

use anyhow::{Context, Result, anyhow, bail};
use sha2::{Digest, Sha256};
use std::io::Read;
use std::path::Path;

/// Largest record file read (bytes): 256 MiB. The longest PEER NGA records are a few MB; a file
/// beyond this is refused before reading, so that a wrong path (a disk image, `/dev/zero`)
/// cannot exhaust memory.
pub const MAX_RECORD_BYTES: u64 = 256 << 20;

/// Standard gravity (m/s^2), for records in units of g.
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// The default record: El Centro 1940 N-S (quakeio 0.1.21, BSD; see master/data/README.md),
/// 3995 samples at 0.02 s, in g.
pub const DEFAULT_RECORD_TEXT: &str = include_str!("../../master/data/elcentro_1940_ns.txt");
/// Name under which the default record is reported.
pub const DEFAULT_RECORD_NAME: &str = "elcentro_1940_ns.txt (built in)";
/// How a study file (`excitation.record`) and the ground-motion FMU (parameter `record`) name
/// the built-in record.
pub const BUILT_IN_RECORD: &str = "builtin:elcentro_1940_ns";

/// Unit of the acceleration column of a text record.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
pub enum AccelUnit {
    /// Multiples of standard gravity (9.80665 m/s^2).
    G,
    /// m/s^2.
    #[cfg_attr(feature = "clap", value(name = "m/s2"))]
    MPerS2,
    /// cm/s^2 (gal).
    #[cfg_attr(feature = "clap", value(name = "cm/s2"))]
    CmPerS2,
}

impl AccelUnit {
    /// The unit as written in a study file and in messages (`g`, `m/s2`, `cm/s2`).
    pub fn label(self) -> &'static str {
        match self {
            AccelUnit::G => "g",
            AccelUnit::MPerS2 => "m/s2",
            AccelUnit::CmPerS2 => "cm/s2",
        }
    }

    /// Every unit, in the order of the study file's documentation.
    pub const ALL: [AccelUnit; 3] = [AccelUnit::G, AccelUnit::MPerS2, AccelUnit::CmPerS2];

    /// The unit of a [`AccelUnit::label`].
    pub fn from_label(label: &str) -> Option<AccelUnit> {
        AccelUnit::ALL.into_iter().find(|u| u.label() == label)
    }

    /// Factor converting a value in this unit to m/s^2.
    pub fn to_si(self) -> f64 {
        match self {
            AccelUnit::G => STANDARD_GRAVITY,
            AccelUnit::MPerS2 => 1.0,
            AccelUnit::CmPerS2 => 0.01,
        }
    }
}

/// File format of a record.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
pub enum RecordFormat {
    /// Chosen from the extension: `.at2` is PEER NGA, anything else two-column text.
    Auto,
    /// Whitespace- or comma-separated columns time (s), acceleration; `#` starts a comment.
    Text,
    /// PEER NGA `.AT2` (four header lines, then accelerations in g at a fixed DT).
    At2,
}

impl RecordFormat {
    /// Every format.
    pub const ALL: [RecordFormat; 3] = [RecordFormat::Auto, RecordFormat::Text, RecordFormat::At2];

    /// The format as written in a study file (`auto`, `text`, `at2`).
    pub fn label(self) -> &'static str {
        match self {
            RecordFormat::Auto => "auto",
            RecordFormat::Text => "text",
            RecordFormat::At2 => "at2",
        }
    }

    /// The format of a [`RecordFormat::label`].
    pub fn from_label(label: &str) -> Option<RecordFormat> {
        RecordFormat::ALL.into_iter().find(|f| f.label() == label)
    }
}

/// An acceleration record sampled at increasing times.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    /// Where it came from (file path or built-in name), for messages and summaries.
    pub name: String,
    /// Sample times (s), strictly increasing, the first one 0 (a text file's times are shifted so
    /// that its first sample is at t = 0).
    pub time: Vec<f64>,
    /// Ground acceleration at each time (m/s^2).
    pub accel: Vec<f64>,
    /// The 1-based line of the file each sample was read from (for messages).
    pub lines: Vec<usize>,
    /// SHA-256 of the file's bytes, lower-case hex.
    pub sha256: String,
}

impl Record {
    /// Peak absolute acceleration (m/s^2).
    pub fn pga(&self) -> f64 {
        self.accel.iter().fold(0.0, |m, a| m.max(a.abs()))
    }

    /// Time of the last sample (s).
    pub fn duration(&self) -> f64 {
        *self.time.last().expect("a record has at least two samples")
    }

    /// The built-in El Centro 1940 N-S record (in g).
    pub fn default_record() -> Record {
        parse_text(DEFAULT_RECORD_NAME, DEFAULT_RECORD_TEXT, AccelUnit::G, 1)
            .expect("the built-in record parses")
    }

    /// Reads a record file. `units` applies to text files (AT2 files are in g by definition);
    /// `column` is the 0-based column of the acceleration in a text file (time is column 0).
    pub fn read(
        path: &Path,
        format: RecordFormat,
        units: AccelUnit,
        column: usize,
    ) -> Result<Record> {
        let name = path.display().to_string();
        let file =
            std::fs::File::open(path).with_context(|| format!("cannot read record {name}"))?;
        let mut bytes = Vec::new();
        file.take(MAX_RECORD_BYTES + 1)
            .read_to_end(&mut bytes)
            .with_context(|| format!("cannot read record {name}"))?;
        if bytes.len() as u64 > MAX_RECORD_BYTES {
            bail!(
                "record {name} is larger than {} MiB: not a ground-motion record",
                MAX_RECORD_BYTES >> 20
            );
        }
        let text = String::from_utf8(bytes)
            .map_err(|e| anyhow!("record {name} is not UTF-8 text: {e}"))?;
        let is_at2 = match format {
            RecordFormat::At2 => true,
            RecordFormat::Text => false,
            RecordFormat::Auto => path
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("at2")),
        };
        if is_at2 {
            parse_at2(&name, &text)
        } else {
            parse_text(&name, &text, units, column)
        }
    }
}

fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The lines of `text` without their terminators (LF, CRLF or a lone CR), after a UTF-8
/// byte-order mark if the text starts with one; like [`str::lines`], a final terminator does not
/// start an empty line.
fn split_lines(text: &str) -> Vec<&str> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let bytes = text.as_bytes();
    let mut lines = Vec::new();
    let (mut start, mut i) = (0, 0);
    while i < bytes.len() {
        match bytes[i] {
            b'\n' => {
                lines.push(&text[start..i]);
                i += 1;
                start = i;
            }
            b'\r' => {
                lines.push(&text[start..i]);
                i += if bytes.get(i + 1) == Some(&b'\n') {
                    2
                } else {
                    1
                };
                start = i;
            }
            _ => i += 1,
        }
    }
    if start < bytes.len() {
        lines.push(&text[start..]);
    }
    lines
}

/// `value` (a number read as `token` in `unit`) converted to m/s^2 by `factor`, refused when the
/// product leaves the range of f64.
fn to_si(
    name: &str,
    line_no: usize,
    token: &str,
    unit: &str,
    value: f64,
    factor: f64,
) -> Result<f64> {
    let si = value * factor;
    if !si.is_finite() {
        bail!(
            "record {name}, line {line_no}: acceleration {token} {unit} is beyond the range of \
             f64 in m/s^2"
        );
    }
    Ok(si)
}

fn parse_number(name: &str, line_no: usize, token: &str, what: &str) -> Result<f64> {
    let v: f64 = token
        .parse()
        .map_err(|_| anyhow!("record {name}, line {line_no}: {what} {token:?} is not a number"))?;
    if !v.is_finite() {
        bail!("record {name}, line {line_no}: {what} {token:?} is not finite");
    }
    Ok(v)
}

/// Parses a two-column (or wider) text record: each data line holds the same number of columns,
/// time (s) in column 0 and the acceleration in `column`, in `units`. Blank lines and lines
/// starting with `#` are skipped; separators are whitespace or commas.
pub fn parse_text(name: &str, text: &str, units: AccelUnit, column: usize) -> Result<Record> {
    if column == 0 {
        bail!("record {name}: the acceleration column must not be column 0 (time)");
    }
    let mut time = Vec::new();
    let mut accel = Vec::new();
    let mut lines = Vec::new();
    let mut width = None;
    for (i, line) in split_lines(text).into_iter().enumerate() {
        let line_no = i + 1;
        let content = line.trim();
        if content.is_empty() || content.starts_with('#') {
            continue;
        }
        let tokens: Vec<&str> = content
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|s| !s.is_empty())
            .collect();
        let w = *width.get_or_insert(tokens.len());
        if tokens.len() != w {
            bail!(
                "record {name}, line {line_no}: {} columns, expected {w} as on the first data line",
                tokens.len()
            );
        }
        if w <= column {
            bail!(
                "record {name}, line {line_no}: {w} columns, the acceleration column {column} is missing"
            );
        }
        let t = parse_number(name, line_no, tokens[0], "time")?;
        let a = parse_number(name, line_no, tokens[column], "acceleration")?;
        if let Some(&prev) = time.last()
            && t <= prev
        {
            bail!(
                "record {name}, line {line_no}: time {t} s does not increase (previous {prev} s)"
            );
        }
        time.push(t);
        accel.push(to_si(
            name,
            line_no,
            tokens[column],
            units.label(),
            a,
            units.to_si(),
        )?);
        lines.push(line_no);
    }
    if time.len() < 2 {
        bail!("record {name}: fewer than two data lines");
    }
    let t0 = time[0];
    if t0 != 0.0 {
        for t in &mut time {
            *t -= t0;
        }
        // Shifted to start at 0, times must stay finite and distinct (1e20 + 1 == 1e20 + 2).
        for k in 1..time.len() {
            if !(time[k].is_finite() && time[k] > time[k - 1]) {
                bail!(
                    "record {name}, line {}: time {} s minus the first time {t0} s is not a \
                     finite time after the previous sample's",
                    lines[k],
                    time[k] + t0
                );
            }
        }
    }
    Ok(Record {
        name: name.to_string(),
        time,
        accel,
        lines,
        sha256: sha256_hex(text.as_bytes()),
    })
}

/// Reads `NPTS` and `DT` from the fourth header line of an AT2 file, in either of its two
/// layouts: `NPTS=  5590, DT=   .0050 SEC` (NGA-West2) or `5590   .0050   NPTS, DT` (older).
fn parse_at2_header(name: &str, line: &str) -> Result<(usize, f64)> {
    let err = || {
        anyhow!(
            "record {name}, line 4: expected the AT2 header \"NPTS= <n>, DT= <s> SEC\", found {line:?}"
        )
    };
    let upper = line.to_ascii_uppercase();
    let (npts, dt) = if upper.contains("NPTS=") || upper.contains("NPTS =") {
        let value_after = |key: &str| -> Option<&str> {
            let at = upper.find(key)? + key.len();
            line[at..]
                .trim_start_matches(|c: char| c == '=' || c.is_whitespace())
                .split(|c: char| c == ',' || c.is_whitespace())
                .find(|s| !s.is_empty())
        };
        (value_after("NPTS"), value_after("DT"))
    } else {
        let mut it = line.split_whitespace();
        (it.next(), it.next())
    };
    let npts: usize = npts
        .and_then(|s| s.parse().ok())
        .filter(|&n| n >= 2)
        .ok_or_else(err)?;
    let dt: f64 = dt
        .and_then(|s| s.parse().ok())
        .filter(|&d: &f64| d.is_finite() && d > 0.0)
        .ok_or_else(err)?;
    Ok((npts, dt))
}

/// Parses a PEER NGA `.AT2` record: three free header lines, the `NPTS`/`DT` line, then `NPTS`
/// accelerations in g, several per line.
pub fn parse_at2(name: &str, text: &str) -> Result<Record> {
    let lines = split_lines(text);
    if lines.len() < 5 {
        bail!(
            "record {name}: an AT2 file has four header lines and data, found {} lines",
            lines.len()
        );
    }
    let (npts, dt) = parse_at2_header(name, lines[3])?;
    if !((npts - 1) as f64 * dt).is_finite() {
        bail!(
            "record {name}, line 4: NPTS = {npts} samples at DT = {dt} s span more than the range \
             of f64 in seconds"
        );
    }
    // Every value takes at least two bytes ("0 "): never reserve more than the text can hold,
    // whatever the header says.
    let mut accel = Vec::with_capacity(npts.min(text.len() / 2 + 1));
    let mut sample_lines = Vec::with_capacity(accel.capacity());
    for (i, line) in lines.iter().enumerate().skip(4) {
        for token in line.split_whitespace() {
            if accel.len() == npts {
                bail!(
                    "record {name}, line {}: more values than NPTS = {npts}",
                    i + 1
                );
            }
            let a = parse_number(name, i + 1, token, "acceleration")?;
            accel.push(to_si(name, i + 1, token, "g", a, STANDARD_GRAVITY)?);
            sample_lines.push(i + 1);
        }
    }
    if accel.len() != npts {
        bail!(
            "record {name}, line {}: {} values, the header says NPTS = {npts}",
            lines.len(),
            accel.len()
        );
    }
    let time = (0..npts).map(|k| k as f64 * dt).collect();
    Ok(Record {
        name: name.to_string(),
        time,
        accel,
        lines: sample_lines,
        sha256: sha256_hex(text.as_bytes()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_record_is_the_quakeio_el_centro_ns() {
        let r = Record::default_record();
        assert_eq!(r.time.len(), 3995);
        assert!((r.time[1] - 0.02).abs() < 1e-12);
        assert!((r.duration() - 3994.0 * 0.02).abs() < 1e-9);
        // PGA 0.3128806 g, as printed in quakeio/elcentro.py.
        assert!((r.pga() - 0.3128806 * STANDARD_GRAVITY).abs() < 1e-12);
        assert_eq!(r.sha256.len(), 64);
    }

    #[test]
    fn text_units_and_extra_columns() {
        let text = "# header\n0.0, 1.0, 5\n\n0.5 2.0 6\n1.0\t-3.0 7\n";
        let g = parse_text("a.txt", text, AccelUnit::G, 1).unwrap();
        assert_eq!(g.time, vec![0.0, 0.5, 1.0]);
        assert_eq!(g.accel[2], -3.0 * STANDARD_GRAVITY);
        let cm = parse_text("a.txt", text, AccelUnit::CmPerS2, 2).unwrap();
        assert_eq!(cm.accel, vec![0.05, 0.06, 0.07]);
        let shifted = parse_text("b.txt", "2 1\n3 1\n", AccelUnit::MPerS2, 1).unwrap();
        assert_eq!(shifted.time, vec![0.0, 1.0]);
    }

    #[test]
    fn text_errors_name_file_and_line() {
        let cases = [
            ("0 1\n0.1 x\n", "line 2"),
            ("0 1\n0.1 1 2\n", "line 2"),
            ("# c\n0 1\n0.2 1\n0.1 1\n", "line 4"),
            ("0 1\n0.1 inf\n", "line 2"),
            ("0 1\n", "fewer than two"),
        ];
        for (text, want) in cases {
            let e = parse_text("bad.txt", text, AccelUnit::G, 1)
                .unwrap_err()
                .to_string();
            assert!(e.contains("bad.txt") && e.contains(want), "{e}");
        }
    }

    const AT2: &str = "PEER NGA STRONG MOTION DATABASE RECORD\n\
        Test event, station\n\
        ACCELERATION TIME SERIES IN UNITS OF G\n\
        NPTS=    7, DT=   .0100 SEC\n\
        .1E-01  .2E-01 -.3E-01  .4E-01\n\
        -.5E-01  .6E-01  .7E-01\n";

    #[test]
    fn at2_both_header_layouts() {
        let r = parse_at2("x.AT2", AT2).unwrap();
        assert_eq!(r.accel.len(), 7);
        assert!((r.time[6] - 0.06).abs() < 1e-15);
        assert_eq!(r.accel[2], -0.03 * STANDARD_GRAVITY);
        let old = AT2.replace("NPTS=    7, DT=   .0100 SEC", "   7   .0100   NPTS, DT");
        assert_eq!(parse_at2("y.at2", &old).unwrap().accel, r.accel);
    }

    #[test]
    fn at2_errors_name_file_and_line() {
        let short = AT2.replace(" .7E-01", "");
        let e = parse_at2("x.AT2", &short).unwrap_err().to_string();
        assert!(e.contains("x.AT2") && e.contains("NPTS = 7"), "{e}");
        let bad = AT2.replace("-.5E-01", "-.5Q-01");
        let e = parse_at2("x.AT2", &bad).unwrap_err().to_string();
        assert!(e.contains("x.AT2") && e.contains("line 6"), "{e}");
        let hdr = AT2.replace("NPTS=    7, DT=   .0100 SEC", "garbage");
        let e = parse_at2("x.AT2", &hdr).unwrap_err().to_string();
        assert!(e.contains("x.AT2") && e.contains("line 4"), "{e}");
    }

    #[test]
    fn read_dispatches_on_extension_and_reports_missing_files() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.at2");
        std::fs::write(&p, AT2).unwrap();
        let r = Record::read(&p, RecordFormat::Auto, AccelUnit::MPerS2, 1).unwrap();
        assert_eq!(r.accel.len(), 7);
        let missing = dir.path().join("nope.txt");
        let e = Record::read(&missing, RecordFormat::Auto, AccelUnit::G, 1).unwrap_err();
        assert!(format!("{e:#}").contains("nope.txt"));
    }
    // Issue 12 item 7: absurd but well-formed headers are refused with the file and line, not
    // an allocation abort.
    #[test]
    fn at2_absurd_npts_is_refused_without_allocating() {
        let huge = AT2.replace("NPTS=    7", "NPTS=99999999999999999");
        let e = parse_at2("x.AT2", &huge).unwrap_err().to_string();
        assert!(e.contains("x.AT2") && e.contains("NPTS"), "{e}");
    }

    #[test]
    fn at2_dt_that_overflows_the_time_axis_is_refused() {
        let huge = AT2.replace("DT=   .0100", "DT=   1e308");
        let e = parse_at2("x.AT2", &huge).unwrap_err().to_string();
        assert!(e.contains("x.AT2") && e.contains("line 4"), "{e}");
    }

    // Issue 12 item 14: a value beyond the f64 range in m/s^2 names file and line.
    #[test]
    fn huge_values_name_file_and_line() {
        let e = parse_text("big.txt", "0 0\n0.02 1e308\n0.04 0\n", AccelUnit::G, 1)
            .unwrap_err()
            .to_string();
        assert!(e.contains("big.txt") && e.contains("line 2"), "{e}");
        let at2 = AT2.replace("-.5E-01", "1E308");
        let e = parse_at2("x.AT2", &at2).unwrap_err().to_string();
        assert!(e.contains("x.AT2") && e.contains("line 6"), "{e}");
        let shifted = "-1e308 0\n1e308 1\n";
        let e = parse_text("t.txt", shifted, AccelUnit::G, 1)
            .unwrap_err()
            .to_string();
        assert!(e.contains("t.txt") && e.contains("line 2"), "{e}");
    }

    // Issue 12 item 15: a UTF-8 byte-order mark and CR-only or mixed line endings.
    #[test]
    fn bom_and_cr_line_endings_are_read() {
        let want = parse_text("a.txt", "0 0\n0.02 1\n0.04 2\n", AccelUnit::G, 1).unwrap();
        for text in [
            "\u{feff}0 0\n0.02 1\n0.04 2\n",
            "0 0\r0.02 1\r0.04 2\r",
            "\u{feff}# c\r\n0 0\r0.02 1\r\n0.04 2",
        ] {
            let r = parse_text("a.txt", text, AccelUnit::G, 1).unwrap();
            assert_eq!((&r.time, &r.accel), (&want.time, &want.accel), "{text:?}");
        }
        let e = parse_text("cr.txt", "0 0\r0.02 x\r", AccelUnit::G, 1)
            .unwrap_err()
            .to_string();
        assert!(e.contains("cr.txt") && e.contains("line 2"), "{e}");
        let cr = format!("\u{feff}{}", AT2.replace('\n', "\r"));
        assert_eq!(
            parse_at2("x.AT2", &cr).unwrap().accel,
            parse_at2("x.AT2", AT2).unwrap().accel
        );
    }
}
