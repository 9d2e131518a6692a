//! Packages the srths FMUs: for each model, zips its generated `modelDescription.xml`, the
//! release shared library as `binaries/linux64/<modelIdentifier>.so`, its documentation and its
//! resources (`resources` in `fmus.toml`, e.g. the ground-motion FMU's
//! `resources/elcentro_1940_ns.txt`) into `<out>/<modelIdentifier>.fmu`, for every FMU of
//! `fmus.toml` (the list is generated from it by build.rs). Run by `scripts/build-fmus` after the
//! release build.
//!
//! Usage: `srths-package <cargo target dir> <output dir>`

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use srths_fmi::Model;
use zip::write::SimpleFileOptions;

include!(concat!(env!("OUT_DIR"), "/fmus.rs"));

/// Zips the FMU of `M`, with `resources` as (name inside `resources/`, content).
fn package<M: Model>(
    target: &Path,
    out: &Path,
    resources: &[(&str, &[u8])],
) -> Result<PathBuf, String> {
    let id = M::INFO.model_identifier;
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
    let description = srths_fmi::model_description::<M>();
    let mut entries: Vec<(String, &[u8])> = vec![
        ("modelDescription.xml".into(), description.as_bytes()),
        (format!("binaries/linux64/{id}.so"), &binary),
        (
            "documentation/index.html".into(),
            M::INFO.documentation.as_bytes(),
        ),
    ];
    entries.extend(
        resources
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
    Ok(path)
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
    let results = package_all(target, out);
    let mut failed = false;
    for r in results {
        match r {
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
