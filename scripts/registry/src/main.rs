//! Prints facts of the FMU registry (`fmus.toml`) for the shell scripts, one a line:
//! - `srths-registry packages`: the cdylib package of every FMU (scripts/build-fmus);
//! - `srths-registry references`: `<crate> <example>` of every FMU with an in-process reference
//!   run (scripts/test builds them for tests/interop).

use std::process::ExitCode;

fn main() -> ExitCode {
    let what = std::env::args().nth(1).unwrap_or_default();
    let fmus = match srths_registry::load() {
        Ok(f) => f,
        Err(e) => {
            eprintln!("srths-registry: {e}");
            return ExitCode::FAILURE;
        }
    };
    match what.as_str() {
        "packages" => fmus.iter().for_each(|f| println!("{}", f.package)),
        "references" => {
            for f in &fmus {
                if let Some(example) = &f.reference {
                    println!("{} {example}", f.model_crate);
                }
            }
        }
        _ => {
            eprintln!("usage: srths-registry packages|references");
            return ExitCode::from(2);
        }
    }
    ExitCode::SUCCESS
}
