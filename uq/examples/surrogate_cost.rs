//! Cost of the two surrogate fits against the number of training runs, on the six-input
//! power product (the campaign's shape): wall time of `Kriging::fit` with the default options
//! (two kernels) and of `Pce::fit`, for the row counts given as arguments (default 100 200 400
//! 800). The bounds of `srths surrogate` (`MAX_KRIGING_RUNS`, `MAX_PCE_RUNS`) are set from it.
//!
//! `cargo run --release -p srths-uq --example surrogate_cost -- 100 200 400 800` (`--pce-only`
//! skips the Kriging, for larger row counts).

use srths_uq::kriging::{Kriging, KrigingOptions};
use srths_uq::pce::{Pce, PceOptions};
use srths_uq::testfns::PowerProduct;
use std::time::Instant;

fn main() -> Result<(), String> {
    let pce_only = std::env::args().any(|a| a == "--pce-only");
    let ns: Vec<usize> = std::env::args()
        .skip(1)
        .filter(|a| a != "--pce-only")
        .map(|a| a.parse().map_err(|_| format!("`{a}` is not a row count")))
        .collect::<Result<_, _>>()?;
    let ns = if ns.is_empty() {
        vec![100, 200, 400, 800]
    } else {
        ns
    };
    let f = PowerProduct::campaign_like();
    println!(
        "rows  kriging_fit_s  pce_fit_s  ({} threads)",
        rayon::current_num_threads()
    );
    for n in ns {
        let x = f.inputs.sample_lhs(n, 2024);
        let y: Vec<f64> = x.iter().map(|r| f.eval(r)).collect();
        let t = Instant::now();
        if !pce_only {
            Kriging::fit(&x, &y, &KrigingOptions::default())?;
        }
        let kt = if pce_only {
            f64::NAN
        } else {
            t.elapsed().as_secs_f64()
        };
        let t = Instant::now();
        Pce::fit(&f.inputs, &x, &y, &PceOptions::default())?;
        let pt = t.elapsed().as_secs_f64();
        println!("{n:5} {kt:14.3} {pt:10.3}");
    }
    Ok(())
}
