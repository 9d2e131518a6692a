//! Packages the srths FMUs: for each model, zips its generated `modelDescription.xml`, the
//! release shared library as `binaries/linux64/<modelIdentifier>.so` and its documentation into
//! `<out>/<modelIdentifier>.fmu`. Run by `scripts/build-fmus` after the release build.
//!
//! Usage: `srths-package <cargo target dir> <output dir>`

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use srths_fmi::Model;
use zip::write::SimpleFileOptions;

fn package<M: Model>(target: &Path, out: &Path) -> Result<PathBuf, String> {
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
    let entries: [(String, &[u8]); 3] = [
        ("modelDescription.xml".into(), description.as_bytes()),
        (format!("binaries/linux64/{id}.so"), &binary),
        (
            "documentation/index.html".into(),
            M::INFO.documentation.as_bytes(),
        ),
    ];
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
    let results = [
        package::<fmu_structure::fmu::StructureFmu>(target, out),
        package::<fmu_damper::fmu::DamperFmu>(target, out),
        package::<fmu_controller::fmu::ControllerFmu>(target, out),
    ];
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
