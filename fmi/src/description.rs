//! Generates a model's `modelDescription.xml` from its Rust variable table, so the two cannot
//! drift apart. The GUID is derived from the rest of the description: any change of the
//! interface (a name, a value reference, a start value, a unit, a flag) changes it.

use std::fmt::Write;

use sha2::{Digest, Sha256};

use crate::core::LOG_CATEGORIES;
use crate::model::Model;
use crate::units;
use crate::variable::{Causality, Initial, Kind, Variability};

const GUID_PLACEHOLDER: &str = "@GUID@";

/// Escapes text for an XML attribute value.
fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// Formats a Real so that parsing it gives back the same bits (Rust's shortest round-trip form).
fn real(x: f64) -> String {
    format!("{x:?}")
}

fn body<M: Model>(guid: &str) -> String {
    let info = M::INFO;
    let vars = M::VARIABLES;
    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{guid}" description="{}" author="srths developers" version="{}" license="MIT OR Apache-2.0" generationTool="srths-fmi {}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        esc(info.model_name),
        esc(info.description),
        esc(info.version),
        env!("CARGO_PKG_VERSION"),
    );
    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{}" {}/>"#,
        esc(info.model_identifier),
        crate::capabilities::CAPABILITIES.xml_attributes()
    );
    let mut used: Vec<&str> = vars.iter().filter_map(|v| v.unit).collect();
    used.sort_unstable();
    used.dedup();
    if !used.is_empty() {
        let _ = writeln!(w, "  <UnitDefinitions>");
        for u in used {
            let b = units::lookup(u).expect("check_table verified every unit");
            let mut attrs = String::new();
            for (name, e) in [
                ("kg", b.kg),
                ("m", b.m),
                ("s", b.s),
                ("A", b.a),
                ("rad", b.rad),
            ] {
                if e != 0 {
                    let _ = write!(attrs, r#" {name}="{e}""#);
                }
            }
            let _ = writeln!(
                w,
                r#"    <Unit name="{}"><BaseUnit{attrs}/></Unit>"#,
                esc(u)
            );
        }
        let _ = writeln!(w, "  </UnitDefinitions>");
    }
    let _ = writeln!(w, "  <LogCategories>");
    for (name, description) in LOG_CATEGORIES {
        let _ = writeln!(
            w,
            r#"    <Category name="{name}" description="{}"/>"#,
            esc(description)
        );
    }
    let _ = writeln!(w, "  </LogCategories>");
    let _ = writeln!(
        w,
        r#"  <DefaultExperiment startTime="0.0" stepSize="{}"/>"#,
        real(info.default_step)
    );
    let _ = writeln!(w, "  <ModelVariables>");
    for (i, v) in vars.iter().enumerate() {
        let causality = match v.causality {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
        };
        let variability = match v.variability {
            Variability::Fixed => "fixed",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        };
        let initial = match v.initial {
            Some(Initial::Exact) => r#" initial="exact""#,
            Some(Initial::Calculated) => r#" initial="calculated""#,
            None => "",
        };
        let _ = writeln!(w, "    <!-- index {} -->", i + 1);
        let _ = writeln!(
            w,
            r#"    <ScalarVariable name="{}" valueReference="{}" description="{}" causality="{causality}" variability="{variability}"{initial}>"#,
            esc(v.name),
            v.vr,
            esc(v.description)
        );
        let mut attrs = String::new();
        match v.kind {
            Kind::Real(start) => {
                if let Some(u) = v.unit {
                    let _ = write!(attrs, r#" unit="{}""#, esc(u));
                }
                let (lo, hi) = v.range.xml_bounds();
                if let Some(lo) = lo {
                    let _ = write!(attrs, r#" min="{}""#, real(lo));
                }
                if let Some(hi) = hi {
                    let _ = write!(attrs, r#" max="{}""#, real(hi));
                }
                if let Some(s) = start {
                    let _ = write!(attrs, r#" start="{}""#, real(s));
                }
            }
            Kind::Integer(start) => {
                let (lo, hi) = v.range.xml_bounds();
                if let Some(lo) = lo {
                    let _ = write!(attrs, r#" min="{}""#, lo.ceil() as i64);
                }
                if let Some(hi) = hi {
                    let _ = write!(attrs, r#" max="{}""#, hi.floor() as i64);
                }
                if let Some(s) = start {
                    let _ = write!(attrs, r#" start="{s}""#);
                }
            }
            Kind::Boolean(start) => {
                if let Some(s) = start {
                    let _ = write!(attrs, r#" start="{s}""#);
                }
            }
            Kind::String(start) => {
                if let Some(s) = start {
                    let _ = write!(attrs, r#" start="{}""#, esc(s));
                }
            }
        }
        let _ = writeln!(w, "      <{}{attrs}/>", v.type_name());
        let _ = writeln!(w, "    </ScalarVariable>");
    }
    let _ = writeln!(w, "  </ModelVariables>");
    let _ = writeln!(w, "  <ModelStructure>");
    let index = |vr: u32| vars.iter().position(|v| v.vr == vr).expect("checked") + 1;
    let outputs: Vec<usize> = (0..vars.len())
        .filter(|&i| vars[i].causality == Causality::Output)
        .collect();
    if !outputs.is_empty() {
        let _ = writeln!(w, "    <Outputs>");
        for &i in &outputs {
            let deps: Vec<String> = vars[i]
                .depends_on
                .iter()
                .map(|&d| index(d).to_string())
                .collect();
            let _ = writeln!(
                w,
                r#"      <Unknown index="{}" dependencies="{}"/>"#,
                i + 1,
                deps.join(" ")
            );
        }
        let _ = writeln!(w, "    </Outputs>");
    }
    // Initial unknowns (FMI 2.0, 2.2.8): the outputs and calculated parameters with
    // initial="calculated"; their dependencies on the knowns are not declared (all knowns).
    let initial: Vec<usize> = (0..vars.len())
        .filter(|&i| {
            matches!(
                vars[i].causality,
                Causality::Output | Causality::CalculatedParameter
            ) && vars[i].initial == Some(Initial::Calculated)
        })
        .collect();
    if !initial.is_empty() {
        let _ = writeln!(w, "    <InitialUnknowns>");
        for &i in &initial {
            let _ = writeln!(w, r#"      <Unknown index="{}"/>"#, i + 1);
        }
        let _ = writeln!(w, "    </InitialUnknowns>");
    }
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}

/// The model's GUID: a UUID-formatted SHA-256 digest of its model description (GUID excluded).
pub fn guid<M: Model>() -> String {
    let d = Sha256::digest(body::<M>(GUID_PLACEHOLDER).as_bytes());
    let h: String = d[..16].iter().map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}

/// The complete `modelDescription.xml` of a model.
pub fn model_description<M: Model>() -> String {
    body::<M>(&guid::<M>())
}

/// Test helper for model crates: the variable table obeys the FMI rules and the committed
/// `modelDescription/<modelIdentifier>/modelDescription.xml` (found from the model crate's
/// manifest folder, `env!("CARGO_MANIFEST_DIR")`) equals the generated one.
pub fn assert_model_consistent<M: Model>(crate_dir: &str) {
    if let Err(e) = crate::variable::check_table(M::VARIABLES) {
        panic!("{}: {e}", M::INFO.model_name);
    }
    let path = std::path::Path::new(crate_dir)
        .join("../modelDescription")
        .join(M::INFO.model_identifier)
        .join("modelDescription.xml");
    assert_committed_description::<M>(&path);
}

/// Test helper for model crates: asserts that the committed model description at `path`
/// equals the generated one. With `SRTHS_BLESS=1` in the environment it rewrites the file
/// instead (then the test still fails, so a bless cannot pass silently in CI).
pub fn assert_committed_description<M: Model>(path: &std::path::Path) {
    let generated = model_description::<M>();
    if std::env::var_os("SRTHS_BLESS").is_some() {
        std::fs::create_dir_all(path.parent().expect("a file path")).expect("create folder");
        std::fs::write(path, &generated).expect("write model description");
        panic!("wrote {}; rerun without SRTHS_BLESS", path.display());
    }
    let committed = std::fs::read_to_string(path).unwrap_or_else(|e| {
        panic!(
            "cannot read {}: {e} (run with SRTHS_BLESS=1 once)",
            path.display()
        )
    });
    assert!(
        committed == generated,
        "{} is out of date with the Rust variable table; regenerate it with SRTHS_BLESS=1",
        path.display()
    );
}
