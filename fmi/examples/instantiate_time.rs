//! How long `Instance::new` (the checks of fmi2Instantiate) takes, next to what regenerating
//! the model description for the GUID costs (every instantiation did that before the GUID was
//! computed once per model type).
//!
//! `cargo run --release -p srths-fmi --example instantiate_time` prints the mean time per
//! instantiation (ns) of the layer's test model (a first-order lag, `tests/common`), the mean
//! time of one `guid::<M>()` (the XML generation and its hash), and their ratio. Run it on two
//! commits to compare them: the first line is the figure to set side by side.

#[path = "../tests/common/mod.rs"]
mod common;

use common::Lag;
use srths_fmi::{Instance, guid};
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
    let regenerate = mean_ns(n, || {
        black_box(guid::<Lag>());
    });
    println!("Instance::new: {instantiate:.0} ns per instantiation");
    println!("guid::<M>() (XML generation and hash): {regenerate:.0} ns");
    println!(
        "ratio guid::<M>() / Instance::new: {:.2}",
        regenerate / instantiate
    );
}
