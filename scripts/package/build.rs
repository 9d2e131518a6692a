//! Generates `$OUT_DIR/fmus.rs` from the FMU registry (`fmus.toml`): `package_all`, which packages
//! each FMU's model type with its resources (embedded at build time).

use std::fmt::Write;

fn main() {
    let fmus = srths_registry::load_in_build_script();
    let root = srths_registry::workspace_root();
    let mut code = String::from(
        "/// Packages every FMU of fmus.toml, in its order.\n\
         fn package_all(target: &Path, out: &Path) -> Vec<Result<PathBuf, String>> {\n    vec![\n",
    );
    for fmu in &fmus {
        let resources: Vec<String> = fmu
            .resources
            .iter()
            .map(|r| {
                let file = root.join(&r.path);
                format!(
                    "({:?}, include_bytes!({:?}))",
                    r.name,
                    file.display().to_string()
                )
            })
            .collect();
        writeln!(
            code,
            "        package::<{}>(target, out, &[{}]),",
            fmu.model,
            resources.join(", ")
        )
        .expect("writing to a String");
    }
    code.push_str("    ]\n}\n");
    srths_registry::write_generated("fmus.rs", &code);
}
