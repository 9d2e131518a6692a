//! How long `Instance::new` (the checks of fmi2Instantiate) takes, next to the work it did on
//! every call before the table check and the GUID were made once per model type: checking the
//! variable table and regenerating the model description to hash it into the GUID.
//!
//! `cargo run --release -p srths-fmi --example instantiate_time` prints, for the layer's test
//! model (a first-order lag, `tests/common`), the mean time per instantiation (ns), the mean
//! time of that former per-call work, and the ratio (former work + instantiation) /
//! instantiation. Run on two commits, the first line compares them directly.

#[path = "../tests/common/mod.rs"]
mod common;

use common::Lag;
use srths_fmi::variable::check_table;
use srths_fmi::{Instance, Model, guid};
use std::hint::black_box;
use std::time::Instant;

/// Mean wall-clock time of `f` over `n` calls (ns), the best of five rounds (the machine is
/// shared; the minimum is the least disturbed).
fn mean_ns(n: u32, mut f: impl FnMut()) -> f64 {
    (0..5)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..n {
                f();
            }
            start.elapsed().as_nanos() as f64 / n as f64
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let g = guid::<Lag>();
    let n = 20_000;
    let instantiate = mean_ns(n, || {
        let i = Instance::<Lag>::new("lag", black_box(&g), true, false).expect("instantiate");
        black_box(i);
    });
    let former = mean_ns(n, || {
        black_box(check_table(black_box(Lag::VARIABLES))).expect("a good table");
        black_box(guid::<Lag>());
    });
    println!("Instance::new: {instantiate:.0} ns per instantiation");
    println!("its former per-call work (check_table, guid::<M>()): {former:.0} ns");
    println!(
        "ratio (former work + Instance::new) / Instance::new: {:.1}",
        (former + instantiate) / instantiate
    );
}
