//! Fuzz target `abi_structure` (see the crate docs and docs/fuzzing.md).
fn main() {
    srths_fuzz::main(srths_fuzz::abi_structure);
}
