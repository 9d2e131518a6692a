//! Fuzz targets of srths, one per input boundary (see docs/fuzzing.md):
//!
//! | target | boundary | public API |
//! | --- | --- | --- |
//! | `archive` | an `.fmu` file into the importer | `srths::importer::Fmu::open` |
//! | `model_description` | `modelDescription.xml` bytes into the importer | `ModelDescription::parse` |
//! | `record` | a record file into the reader | `srths::record::parse_text` / `parse_at2` |
//! | `abi_structure`, `abi_damper`, `abi_controller` | call sequences into each FMU's C ABI | `srths_fmi::abi` |
//!
//! Each target is a function of the input bytes that returns normally for every input: an
//! error from the code under test is a correct answer, a panic, an abort, a signal or a hang
//! is a defect. The binaries in `src/bin/` call [`main`]: built with the `afl` feature (by
//! `scripts/fuzz`) they are AFL++ persistent-mode targets; built without it they replay the
//! files or folders named on the command line, which is what the regression tests
//! (`tests/replay.rs`) run.

pub mod abi;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use srths::importer::{Fmu, ModelDescription};
use srths::record::{self, AccelUnit, Record};

/// The name the targets give the code under test for its input (appears in its messages).
const INPUT_NAME: &str = "fuzz-input";

/// A private folder of this process for the `archive` target's input file and for the
/// importer's unpack folders (TMPDIR points here, so a crash leaves nothing in /tmp).
fn scratch() -> &'static Path {
    static DIR: OnceLock<tempfile::TempDir> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = tempfile::Builder::new()
            .prefix("srths-fuzz-")
            .tempdir()
            .expect("a scratch folder in the temp folder");
        // SAFETY: set once, before any thread of this process reads the environment.
        unsafe { std::env::set_var("TMPDIR", dir.path()) };
        dir
    })
    .path()
}

/// An `.fmu` archive: `Fmu::open` unpacks it, parses and checks its model description and
/// loads its binary; on success the parsed description is queried by name for every variable.
/// The seeds' binaries are not ELF files (dlopen refuses them): running an FMU's code is what
/// opening an FMU means, so a mutated *valid* binary would crash the host by design, not
/// through a defect of the importer.
pub fn archive(data: &[u8]) {
    let path: PathBuf = scratch().join("input.fmu");
    {
        let mut f = std::fs::File::create(&path).expect("the scratch file can be written");
        f.write_all(data).expect("the scratch file can be written");
    }
    if let Ok(fmu) = Fmu::open(&path) {
        query(fmu.model_description());
    }
}

/// `modelDescription.xml` bytes: parsed (UTF-8 first, as `Fmu::open` reads it) and checked;
/// on success every variable is looked up by name.
pub fn model_description(data: &[u8]) {
    let Ok(xml) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(md) = ModelDescription::parse(xml, INPUT_NAME) {
        query(&md);
    }
}

/// Every variable of a parsed description is found by its own name with its own reference.
fn query(md: &ModelDescription) {
    let _ = md.model_identifier();
    for v in &md.variables {
        let found = md
            .variable(&v.name)
            .unwrap_or_else(|e| panic!("variable {:?} listed but not found: {e}", v.name));
        assert_eq!(found.value_reference, v.value_reference, "{:?}", v.name);
    }
}

/// A record file: the first byte chooses the format (bit 0: AT2 or text), the unit (bits 1-2)
/// and the acceleration column (bits 3-4, column 1 to 4) of a text record; the rest is the
/// file's content (UTF-8, as `Record::read` requires). On success the record's documented
/// invariants hold: at least two samples, times strictly increasing from 0, everything finite.
pub fn record(data: &[u8]) {
    let Some(Ok(r)) = parse_record(data) else {
        return;
    };
    assert_eq!(r.time.len(), r.accel.len(), "one acceleration per time");
    assert!(r.time.len() >= 2, "a record has at least two samples");
    assert_eq!(r.time[0], 0.0, "the first sample is at t = 0");
    assert!(
        r.time.windows(2).all(|w| w[0] < w[1]),
        "times strictly increase"
    );
    assert!(
        r.time.iter().chain(&r.accel).all(|x| x.is_finite()),
        "a record holds finite numbers only"
    );
    assert!(r.pga().is_finite() && r.duration() > 0.0);
}

/// Parses a `record` input (see [`record()`]); `None` if it is empty or not UTF-8.
pub fn parse_record(data: &[u8]) -> Option<anyhow::Result<Record>> {
    let (&mode, body) = data.split_first()?;
    let text = std::str::from_utf8(body).ok()?;
    let units = [
        AccelUnit::G,
        AccelUnit::MPerS2,
        AccelUnit::CmPerS2,
        AccelUnit::G,
    ][usize::from(mode >> 1 & 3)];
    let column = usize::from(mode >> 3 & 3) + 1;
    Some(if mode & 1 == 1 {
        record::parse_at2(INPUT_NAME, text)
    } else {
        record::parse_text(INPUT_NAME, text, units, column)
    })
}

/// The structure FMU's C ABI.
pub fn abi_structure(data: &[u8]) {
    abi::run::<fmu_structure::fmu::StructureFmu>(data);
}

/// The damper FMU's C ABI.
pub fn abi_damper(data: &[u8]) {
    abi::run::<fmu_damper::fmu::DamperFmu>(data);
}

/// The controller FMU's C ABI.
pub fn abi_controller(data: &[u8]) {
    abi::run::<fmu_controller::fmu::ControllerFmu>(data);
}

/// The entry point of each target binary.
///
/// With the `afl` feature: the AFL++ persistent loop (a panic anywhere, even one the FMU's
/// panic barrier would catch, aborts the process: AFL++ records a crash).
#[cfg(feature = "afl")]
pub fn main(target: fn(&[u8])) {
    scratch();
    afl::fuzz(true, |data: &[u8]| target(data));
}

/// The entry point of each target binary.
///
/// Without the `afl` feature: replays each file named on the command line (a folder stands for
/// the files in it, sorted), printing each name before running it, so that the last name
/// printed is the input at fault. As under AFL++, a panic aborts the process, even one that the
/// code under test would catch.
#[cfg(not(feature = "afl"))]
pub fn main(target: fn(&[u8])) {
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        default_hook(info);
        std::process::abort();
    }));
    scratch();
    let mut files = Vec::new();
    for arg in std::env::args_os().skip(1) {
        let p = PathBuf::from(arg);
        if p.is_dir() {
            let mut inside: Vec<PathBuf> = std::fs::read_dir(&p)
                .unwrap_or_else(|e| panic!("cannot list {}: {e}", p.display()))
                .map(|e| e.expect("a folder entry").path())
                .filter(|f| f.is_file())
                .collect();
            inside.sort();
            files.extend(inside);
        } else {
            files.push(p);
        }
    }
    for f in &files {
        eprintln!("replaying {}", f.display());
        let data = std::fs::read(f).unwrap_or_else(|e| panic!("cannot read {}: {e}", f.display()));
        target(&data);
    }
    eprintln!("replayed {} inputs", files.len());
}
