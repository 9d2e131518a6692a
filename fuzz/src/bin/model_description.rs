//! Fuzz target `model_description` (see the crate docs and docs/fuzzing.md).
fn main() {
    srths_fuzz::main(srths_fuzz::model_description);
}
