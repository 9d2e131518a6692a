//! Packages the srths FMUs: for each FMU of `fmus.toml` (the list is generated from it by
//! build.rs), zips its committed `modelDescription/<modelIdentifier>/modelDescription.xml`, the
//! release shared library as `binaries/linux64/<modelIdentifier>.so`, its model crate's
//! `doc/index.html` as `documentation/index.html` and its resources (`resources` in `fmus.toml`,
//! e.g. the ground-motion FMU's `resources/elcentro_1940_ns.txt`) into
//! `<out>/<modelIdentifier>.fmu`. It names no model type, so a new FMU needs no change here.
//!
//! The committed description is the one the model crate's test checks against its variable
//! table; the packaged FMU is then opened with the importer and instantiated, so a description
//! out of date with the built binary (another GUID) fails here, naming the fix, instead of
//! shipping. Run by `scripts/build-fmus` after the release build.
//!
//! Usage: `srths-package <cargo target dir> <output dir>`

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use zip::write::SimpleFileOptions;

include!(concat!(env!("OUT_DIR"), "/fmus.rs"));

/// One FMU of the registry, as build.rs embeds it: the files are read at build time.
struct Entry {
    /// The modelIdentifier.
    id: &'static str,
    /// The model crate (for messages).
    model_crate: &'static str,
    /// The committed `modelDescription.xml`.
    description: &'static [u8],
    /// The model crate's `doc/index.html`.
    documentation: &'static [u8],
    /// The files of `resources/`: (name inside `resources/`, content).
    resources: &'static [(&'static str, &'static [u8])],
}

/// Zips the FMU of `fmu` into `out` and checks it loads and instantiates.
fn package(fmu: &Entry, target: &Path, out: &Path) -> Result<PathBuf, String> {
    let id = fmu.id;
    let lib = target.join("release").join(format!("lib{id}.so"));
    let binary = std::fs::read(&lib).map_err(|e| {
        format!(
            "{}: {e} (build it first: cargo build --release -p <fmu crate>)",
            lib.display()
        )
    })?;
    let path = out.join(format!("{id}.fmu"));
    let file = File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let mut entries: Vec<(String, &[u8])> = vec![
        ("modelDescription.xml".into(), fmu.description),
        (format!("binaries/linux64/{id}.so"), &binary),
        ("documentation/index.html".into(), fmu.documentation),
    ];
    entries.extend(
        fmu.resources
            .iter()
            .map(|(n, d)| (format!("resources/{n}"), *d)),
    );
    for (name, data) in entries {
        zip.start_file(name.as_str(), opts.unix_permissions(0o755))
            .and_then(|()| zip.write_all(data).map_err(Into::into))
            .map_err(|e| format!("{}: writing {name}: {e}", path.display()))?;
    }
    zip.finish()
        .map_err(|e| format!("{}: {e}", path.display()))?;
    check(fmu, &path).inspect_err(|_| {
        let _ = std::fs::remove_file(&path);
    })?;
    Ok(path)
}

/// Opens the packaged FMU with the importer and instantiates it: the binary accepts the
/// description's GUID only if the description was generated from the table it was built with.
fn check(fmu: &Entry, path: &Path) -> Result<(), String> {
    let loaded = srths_fmi_import::Fmu::open(path).map_err(|e| format!("{e}"))?;
    loaded.instantiate("srths-package check", false).map_err(|e| {
        format!(
            "{}: the built binary refuses the committed modelDescription/{id}/modelDescription.xml \
             ({e}); if the variable table changed, regenerate the description with \
             SRTHS_BLESS=1 cargo test -p {krate}, then rerun",
            path.display(),
            id = fmu.id,
            krate = fmu.model_crate
        )
    })?;
    Ok(())
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 3 {
        eprintln!("usage: {} <cargo target dir> <output dir>", args[0]);
        std::process::exit(2);
    }
    let (target, out) = (Path::new(&args[1]), Path::new(&args[2]));
    if let Err(e) = std::fs::create_dir_all(out) {
        eprintln!("cannot create {}: {e}", out.display());
        std::process::exit(1);
    }
    let mut failed = false;
    for fmu in FMUS {
        match package(fmu, target, out) {
            Ok(p) => println!("wrote {}", p.display()),
            Err(e) => {
                eprintln!("error: {e}");
                failed = true;
            }
        }
    }
    if failed {
        std::process::exit(1);
    }
}
