//! Fuzz target `abi_damper` (see the crate docs and docs/fuzzing.md).
fn main() {
    srths_fuzz::main(srths_fuzz::abi_damper);
}
