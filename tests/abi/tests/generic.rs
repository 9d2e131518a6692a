//! The generic C-ABI checks (`srths_abi_tests::checks`) of every FMU of the registry
//! `fmus.toml`, each loaded with dlopen like any FMI host loads it: one module per FMU, generated
//! by build.rs from the registry, so a new FMU is tested without a test file of its own. The
//! files beside this one hold what is particular to one FMU.

include!(concat!(env!("OUT_DIR"), "/generic_tests.rs"));
