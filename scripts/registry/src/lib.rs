//! The FMU registry: `fmus.toml` at the workspace root, the one list of the FMUs srths builds.
//! Read by the scripts (through the `srths-registry` binary), by the build scripts that generate
//! Rust code naming each model type (the packager, the C-ABI tests) and by the tests that check
//! a hand-written list against it (the master's in-process back end).

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use serde::Deserialize;

/// The prefix of every srths model identifier.
pub const PREFIX: &str = "srths_";

/// A file shipped in an FMU's `resources/` folder.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Resource {
    /// Its name inside `resources/`.
    pub name: String,
    /// Its source, relative to the workspace root.
    pub path: String,
}

/// One input's excitation in an FMU's C-ABI test case: `amplitude * sin(2 pi frequency t)`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AbiInput {
    /// The input variable's name.
    pub name: String,
    /// Amplitude, in the SI unit of the input.
    pub amplitude: f64,
    /// Frequency (Hz).
    pub frequency: f64,
}

/// What the generic C-ABI checks (tests/abi) need to know of an FMU beyond its model
/// description: the `[fmu.abi]` table of its entry.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AbiCase {
    /// Real parameters whose physical range is strictly positive; the reset check also changes
    /// them by 10 %, so together they must change an output.
    #[serde(default)]
    pub positive_parameters: Vec<String>,
    /// The excitation of a test run, one entry per input (none for an FMU without inputs: then
    /// the checks that need an input do not run).
    #[serde(default)]
    pub inputs: Vec<AbiInput>,
    /// Communication steps of one test run (a few hundred milliseconds of model time).
    pub steps: usize,
}

/// One FMU (the keys are documented in `fmus.toml`).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fmu {
    /// The modelIdentifier, `srths_<name>`.
    pub model_identifier: String,
    /// The model crate.
    #[serde(rename = "crate")]
    pub model_crate: String,
    /// The cdylib package exporting the C ABI.
    pub package: String,
    /// The path of the `srths_fmi::Model` type.
    pub model: String,
    /// The files shipped in `resources/`.
    #[serde(default)]
    pub resources: Vec<Resource>,
    /// The in-process reference example of `model_crate` (tests/interop).
    pub reference: Option<String>,
    /// Whether the master links the model to run it in-process (`backend = "in-process"`); the
    /// master then needs `model_crate` as a dependency.
    #[serde(default)]
    pub in_process: bool,
    /// The C-ABI test case.
    pub abi: AbiCase,
}

impl Fmu {
    /// The short name: the model identifier without [`PREFIX`] (`srths_damper` -> `damper`).
    pub fn name(&self) -> &str {
        &self.model_identifier[PREFIX.len()..]
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    fmu: Vec<Fmu>,
}

/// The workspace root (canonical when it can be resolved, for readable messages).
pub fn workspace_root() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    root.canonicalize().unwrap_or(root)
}

/// The registry file, `<workspace>/fmus.toml`.
pub fn path() -> PathBuf {
    workspace_root().join("fmus.toml")
}

/// Parses and checks a registry: every identifier `srths_<name>` with a non-empty name, the
/// identifiers and packages unique, every resource file present. Errors name the file and the
/// entry at fault.
pub fn parse(text: &str, file: &Path) -> Result<Vec<Fmu>, String> {
    let fmus = toml::from_str::<File>(text)
        .map_err(|e| format!("{}: {e}", file.display()))?
        .fmu;
    let mut ids = HashSet::new();
    let mut packages = HashSet::new();
    for (i, fmu) in fmus.iter().enumerate() {
        let at = format!("{}: [[fmu]] number {}", file.display(), i + 1);
        let id = &fmu.model_identifier;
        let ok = id.strip_prefix(PREFIX).is_some_and(|name| {
            !name.is_empty() && name.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_')
        });
        if !ok {
            return Err(format!(
                "{at}: model_identifier {id:?} is not {PREFIX}<name> (name: letters, digits, _)"
            ));
        }
        if !ids.insert(id) {
            return Err(format!("{at}: model_identifier {id:?} listed twice"));
        }
        if !packages.insert(&fmu.package) {
            return Err(format!("{at}: package {:?} listed twice", fmu.package));
        }
        let root = file.parent().unwrap_or(Path::new("."));
        for r in &fmu.resources {
            if !root.join(&r.path).is_file() {
                return Err(format!("{at}: resource {:?}: no file {}", r.name, r.path));
            }
        }
    }
    Ok(fmus)
}

/// Reads the workspace's registry.
pub fn load() -> Result<Vec<Fmu>, String> {
    let file = path();
    let text = std::fs::read_to_string(&file).map_err(|e| format!("{}: {e}", file.display()))?;
    parse(&text, &file)
}

/// For a build script: the registry, with `cargo:rerun-if-changed` printed for it and its
/// resources; panics with the registry's error (a build script's way to fail).
pub fn load_in_build_script() -> Vec<Fmu> {
    let fmus = load().unwrap_or_else(|e| panic!("{e}"));
    println!("cargo:rerun-if-changed={}", path().display());
    for r in fmus.iter().flat_map(|f| &f.resources) {
        println!(
            "cargo:rerun-if-changed={}",
            workspace_root().join(&r.path).display()
        );
    }
    fmus
}

/// For a build script: writes generated Rust code to `$OUT_DIR/<file>` (for `include!`).
pub fn write_generated(file: &str, code: &str) {
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    let path = out.join(file);
    std::fs::write(&path, code).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry(id: &str, package: &str) -> String {
        format!(
            "[[fmu]]\nmodel_identifier = \"{id}\"\ncrate = \"c\"\npackage = \"{package}\"\nmodel = \"m::M\"\nabi = {{ steps = 1 }}\n"
        )
    }

    #[test]
    fn the_workspace_registry_parses() {
        let fmus = load().unwrap();
        assert!(fmus.iter().any(|f| f.name() == "structure"));
    }

    #[test]
    fn bad_entries_are_named() {
        let file = Path::new("/nowhere/fmus.toml");
        let twice = entry("srths_a", "p") + &entry("srths_a", "q");
        let e = parse(&twice, file).unwrap_err();
        assert!(
            e.contains("[[fmu]] number 2") && e.contains("listed twice"),
            "{e}"
        );
        let e = parse(&entry("other_a", "p"), file).unwrap_err();
        assert!(e.contains("number 1") && e.contains("srths_<name>"), "{e}");
        let e = parse(&(entry("srths_a", "p") + "extra = 1\n"), file).unwrap_err();
        assert!(
            e.contains("/nowhere/fmus.toml") && e.contains("extra"),
            "{e}"
        );
        let missing =
            entry("srths_a", "p") + "resources = [{ name = \"r\", path = \"no/file\" }]\n";
        let e = parse(&missing, file).unwrap_err();
        assert!(e.contains("no file no/file"), "{e}");
    }
}
