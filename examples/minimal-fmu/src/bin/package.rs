//! Packages the example FMU: zips the generated `modelDescription.xml`, the release shared
//! library as `binaries/linux64/<modelIdentifier>.so` and the documentation into
//! `<output dir>/<modelIdentifier>.fmu` (what `scripts/package` does for the product's FMUs).
//!
//! Usage: `package-example-lag <cargo target dir> <output dir>`, after
//! `cargo build --release -p example-lag-fmu`.

use std::io::Write;
use std::path::Path;

use example_lag::Lag;
use srths_fmi::Model;
use zip::write::SimpleFileOptions;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let [_, target, out] = args.as_slice() else {
        return Err("usage: package-example-lag <cargo target dir> <output dir>".into());
    };
    let id = Lag::INFO.model_identifier;
    let lib = Path::new(target)
        .join("release")
        .join(format!("lib{id}.so"));
    let binary = std::fs::read(&lib).map_err(|e| {
        format!(
            "{}: {e} (build it first: cargo build --release -p example-lag-fmu)",
            lib.display()
        )
    })?;
    std::fs::create_dir_all(out)?;
    let path = Path::new(out).join(format!("{id}.fmu"));
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&path)?);
    let opts = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o755);
    let description = srths_fmi::model_description::<Lag>();
    let entries: [(String, &[u8]); 3] = [
        ("modelDescription.xml".into(), description.as_bytes()),
        (format!("binaries/linux64/{id}.so"), &binary),
        (
            "documentation/index.html".into(),
            Lag::INFO.documentation.as_bytes(),
        ),
    ];
    for (name, data) in entries {
        zip.start_file(name, opts)?;
        zip.write_all(data)?;
    }
    zip.finish()?;
    println!("wrote {}", path.display());
    Ok(())
}
