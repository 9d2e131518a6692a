//! End-to-end run of `srths surrogate` on a synthetic 200-run campaign:
//! `cargo run --release -p srths-uq --example surrogate_demo -- [out_dir] [results.csv]`.
//! Without a results file, one is generated from the analytic stand-ins of `synthetic`. The
//! campaign is the paper's (the fixture `synthetic::paper_table1_inputs` and `paper_qois`).

use srths_uq::synthetic::{paper_qois, paper_reference_totals, paper_table1_inputs};
use srths_uq::{SurrogateArgs, surrogate_command};
use std::path::PathBuf;

fn main() {
    let mut a = std::env::args().skip(1);
    let out = PathBuf::from(a.next().unwrap_or_else(|| "target/surrogate_demo".into()));
    let csv = match a.next() {
        Some(p) => PathBuf::from(p),
        None => {
            std::fs::create_dir_all(&out).expect("output directory");
            let p = out.join("synthetic_results.csv");
            srths_uq::synthetic::write_synthetic_campaign(&p, 200, 7).expect("write CSV");
            p
        }
    };
    let t = std::time::Instant::now();
    let args = SurrogateArgs {
        reference_totals: Some(paper_reference_totals()),
        ..SurrogateArgs::new(csv, out, paper_table1_inputs(), paper_qois())
    };
    match surrogate_command(&args) {
        Ok(_) => eprintln!("done in {:.1} s", t.elapsed().as_secs_f64()),
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
