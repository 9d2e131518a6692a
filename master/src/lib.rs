//! The srths master library: ground-motion records, the Jacobi coupling of substructures
//! (FMUs or the plain Rust crates) wired by a data table, single hybrid runs, resumable parallel
//! campaigns and the paper's run figures.

pub mod backend;
pub mod campaign;
pub mod coupling;
pub mod excitation;
pub mod fmu_backend;
pub mod hybrid;
pub mod importer;
pub mod plots;
pub mod qoi;
pub mod record;
pub mod run;
pub mod rust_backend;
pub mod substructure;
pub mod wiring;
