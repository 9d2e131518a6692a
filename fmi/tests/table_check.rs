//! A bad variable table fails `cargo build`, not a run: each file in `tests/ui/` declares a table
//! with [`srths_fmi::variables!`] that breaks one rule (of the table, of the params struct's
//! fields, or of the typed handles), or (`export_wrong_signature.rs`) a set of FMI exports with
//! one signature that differs from fmi2FunctionTypes.h, checked as [`srths_fmi::export_fmu!`]
//! checks its exports; each must not compile, with the compiler output in the `.stderr` beside
//! it (rewrite with `TRYBUILD=overwrite` after a deliberate
//! change of a message).

#[test]
fn bad_variable_tables_do_not_compile() {
    trybuild::TestCases::new().compile_fail("tests/ui/*.rs");
}
