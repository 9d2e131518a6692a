//! The srths master library: studies as data ([`study`], checked against the units' model
//! descriptions by [`system`]), ground-motion records, the Jacobi coupling of substructures
//! (FMUs or the same models in-process), single hybrid runs, resumable parallel campaigns and
//! the paper's run figures.

pub mod backend;
pub mod campaign;
pub mod coupling;
pub mod excitation;
pub mod fmu_backend;
pub mod hybrid;
/// The FMI 2.0 CS importer (crate `srths-fmi-import`).
pub use srths_fmi_import as importer;
pub mod plots;
pub mod qoi;
pub mod realtime;
pub mod record;
pub mod run;
pub mod rust_backend;
pub mod ssp;
pub mod study;
pub mod substructure;
pub mod system;

use anyhow::Result;
use std::path::Path;

/// Which back end runs the units.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BackendKind {
    /// The study's FMUs through the FMI 2.0 importer.
    Fmu,
    /// The same models in-process through `srths_fmi::Instance` (no C ABI).
    Rust,
}

/// A study ready to run: checked against its back end's model descriptions, with its record.
pub struct Session {
    /// The checked system.
    pub system: system::System,
    /// What runs the units.
    pub backend: Box<dyn backend::Backend>,
    /// The record the excitation plays.
    pub record: record::Record,
}

impl Session {
    /// Opens the units of `study` with the back end `kind`, resolves the study against their
    /// model descriptions and reads its record.
    pub fn open(study: study::Study, kind: BackendKind) -> Result<Session> {
        let backend: Box<dyn backend::Backend> = match kind {
            BackendKind::Fmu => Box::new(fmu_backend::FmuBackend::new(&study.units)?),
            BackendKind::Rust => Box::new(rust_backend::RustBackend::new(&study.units)?),
        };
        let record = run::load_record(&study.excitation)?;
        let system = system::System::resolve(study, backend.as_ref())?;
        Ok(Session {
            system,
            backend,
            record,
        })
    }

    /// The built-in paper study with the FMUs in `fmu_dir` (tests and benchmarks).
    pub fn paper(fmu_dir: &Path, kind: BackendKind) -> Result<Session> {
        Session::open(study::Study::default_study(fmu_dir)?, kind)
    }

    /// A nominal run recording every signal of the study.
    pub fn nominal_run(&self) -> Result<run::RunOutput> {
        run::nominal_run(
            &self.system,
            self.backend.as_ref(),
            &self.record,
            &self.system.study.signals,
        )
    }
}
