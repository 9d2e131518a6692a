//! Generates `$OUT_DIR/fmus.rs` from the FMU registry (`fmus.toml`): `FMUS`, one `Entry` per FMU
//! with its committed model description, its model crate's `doc/index.html` and its resources
//! embedded at build time.

use std::fmt::Write;

fn main() {
    let fmus = srths_registry::load_in_build_script();
    let root = srths_registry::workspace_root();
    let embed = |path: &std::path::Path| {
        assert!(path.is_file(), "{}: missing", path.display());
        println!("cargo:rerun-if-changed={}", path.display());
        format!("include_bytes!({:?})", path.display().to_string())
    };
    let mut code =
        String::from("/// Every FMU of fmus.toml, in its order.\nconst FMUS: &[Entry] = &[\n");
    for fmu in &fmus {
        let resources: Vec<String> = fmu
            .resources
            .iter()
            .map(|r| format!("({:?}, {})", r.name, embed(&root.join(&r.path))))
            .collect();
        let description = root
            .join("modelDescription")
            .join(&fmu.model_identifier)
            .join("modelDescription.xml");
        let documentation = root.join(&fmu.model_crate).join("doc/index.html");
        writeln!(
            code,
            "    Entry {{ id: {:?}, model_crate: {:?}, description: {}, documentation: {}, \
             resources: &[{}] }},",
            fmu.model_identifier,
            fmu.model_crate,
            embed(&description),
            embed(&documentation),
            resources.join(", ")
        )
        .expect("writing to a String");
    }
    code.push_str("];\n");
    srths_registry::write_generated("fmus.rs", &code);
}
