//! `srths surrogate` checks its arguments and its data before it fits anything (issue 12,
//! items 14 and 18): duplicate sample ids, too few bootstrap replicates, a density grid out of
//! range, a campaign too small for the split and the quadratic trend, and a constant input
//! column, each refused with a message naming the argument, the line or the column.

use srths_uq::results::write_results;
use srths_uq::synthetic::{
    paper_qois, paper_table1_inputs, synthetic_f, synthetic_x1, write_synthetic_campaign,
};
use srths_uq::{SurrogateArgs, surrogate_command};
use std::path::{Path, PathBuf};
use std::time::Instant;

fn args(csv: PathBuf, out: PathBuf) -> SurrogateArgs {
    SurrogateArgs {
        density_samples: 2_000,
        sobol_samples: 200,
        bootstrap: 20,
        figures: false,
        print: false,
        ..SurrogateArgs::new(csv, out, paper_table1_inputs(), paper_qois())
    }
}

/// A results file of `n` runs of the synthetic stand-ins, with input `fixed` (if any) held at
/// one value.
fn campaign(path: &Path, n: usize, fixed: Option<usize>) {
    let rows: Vec<(Vec<f64>, Vec<f64>)> = paper_table1_inputs()
        .sample_lhs(n, 5)
        .into_iter()
        .map(|mut x| {
            if let Some(k) = fixed {
                x[k] = paper_table1_inputs().marginals[k].distribution.mean();
            }
            let q = vec![synthetic_x1(&x), synthetic_f(&x)];
            (x, q)
        })
        .collect();
    let names = paper_table1_inputs().names();
    let qois: Vec<String> = paper_qois().into_iter().map(|q| q.column).collect();
    write_results(path, &names, &qois, &rows).unwrap();
}

#[test]
fn a_duplicate_sample_id_is_refused_with_both_lines() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("results.csv");
    write_synthetic_campaign(&csv, 60, 3).unwrap();
    // line 12 holds sample 10: give line 40 (sample 38) the same id
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<String> = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 39 {
                let rest = l.split_once(',').unwrap().1;
                format!("10,{rest}")
            } else {
                l.to_string()
            }
        })
        .collect();
    std::fs::write(&csv, lines.join("\n") + "\n").unwrap();
    let e = surrogate_command(&args(csv, dir.path().join("o"))).unwrap_err();
    assert!(
        e.contains("results.csv")
            && e.contains("line 40")
            && e.contains("sample 10")
            && e.contains("line 12"),
        "{e}"
    );
}

#[test]
fn arguments_are_checked_before_the_results_are_read() {
    // the results file does not exist: each bad argument must be reported first
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("none.csv");
    for (bootstrap, grid, what) in [
        (0, 512, "bootstrap"),
        (1, 512, "bootstrap"),
        (20, 8, "density_grid"),
        (20, 1 << 40, "density_grid"),
    ] {
        let a = SurrogateArgs {
            bootstrap,
            density_grid: grid,
            ..args(missing.clone(), dir.path().join("o"))
        };
        let e = surrogate_command(&a).unwrap_err();
        assert!(
            e.contains(what) && !e.contains("cannot open"),
            "{what}: {e}"
        );
    }
}

#[test]
fn a_bad_density_grid_is_refused_before_fitting() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("results.csv");
    write_synthetic_campaign(&csv, 200, 7).unwrap();
    let t = Instant::now();
    let e = surrogate_command(&SurrogateArgs {
        density_grid: 4,
        ..args(csv, dir.path().join("o"))
    })
    .unwrap_err();
    assert!(e.contains("density_grid") && e.contains("4"), "{e}");
    // no surrogate was fitted (a fit of 160 runs takes seconds)
    assert!(t.elapsed().as_secs_f64() < 0.5, "{:?}", t.elapsed());
}

#[test]
fn too_few_runs_for_the_split_and_the_trend_are_refused_by_the_reader() {
    // 25 runs pass the 20-run floor, but the 6-input quadratic Kriging trend has 28 terms:
    // 36 runs give the 29 training runs it needs (and 7 validation runs)
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("results.csv");
    for n in [20, 25, 35] {
        write_synthetic_campaign(&csv, n, 1).unwrap();
        let e = surrogate_command(&args(csv.clone(), dir.path().join("o"))).unwrap_err();
        assert!(
            e.contains(&format!("only {n} successful runs")) && e.contains("at least 36"),
            "{n}: {e}"
        );
    }
}

#[test]
fn a_constant_input_column_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("results.csv");
    campaign(&csv, 80, Some(2));
    let e = surrogate_command(&args(csv, dir.path().join("o"))).unwrap_err();
    assert!(e.contains("`M`") && e.contains("constant"), "{e}");
}
