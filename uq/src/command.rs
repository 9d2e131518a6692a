//! `srths surrogate`: from a campaign's results file to validation errors, moments, Sobol'
//! indices, densities and the paper's Figures 8 to 10 (docs/paper-comparison.md), for any
//! campaign: the inputs (names, distributions, units, labels) and the QoIs (columns, units,
//! labels) are arguments, read by the caller from the study file.

use crate::input::{Inputs, Marginal};
use crate::kde::{Density, kde, kde_nonnegative};
use crate::kriging::{Kriging, KrigingError, KrigingOptions, Trend};
use crate::pce::{Pce, PceOptions, SobolIndices};
use crate::plots::{DensityPanel, Histogram, SobolBars};
use crate::results::{CampaignResults, MIN_OK_RUNS, QoiSpec, check_columns, read_results_needing};
use crate::sobol_mc::{SobolMc, SobolMcOptions, sobol_indices};
use crate::validation::{relative_error, split_indices, take};
use serde::Serialize;
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `srths surrogate`.
#[derive(Debug, Clone)]
pub struct SurrogateArgs {
    /// Campaign results CSV.
    pub results: PathBuf,
    /// Output directory (created if missing) for the JSON report and the figures.
    pub out_dir: PathBuf,
    /// The campaign's uncertain inputs: their results columns (by name), distributions (the
    /// isoprobabilistic maps of the PCE and the samples of the densities and Monte Carlo
    /// Sobol' indices), units and labels.
    pub inputs: Inputs,
    /// The QoIs to fit, one surrogate pair each, in this order.
    pub qois: Vec<QoiSpec>,
    /// Total Sobol' indices to compare with, as (label, [(input name, total index in [0, 1])]),
    /// e.g. ("paper (both QoIs)", [("L_c", 0.8513), ("M", 0.1376)]); printed in the summary
    /// and carried by the report. None: no comparison.
    pub reference_totals: Option<(String, Vec<(String, f64)>)>,
    /// A line across the top of every figure: the study, the record and its intensity (may be
    /// empty).
    pub caption: String,
    /// Seed of the train/validation split, the Kriging optimiser, the density samples and the
    /// Monte Carlo Sobol' estimation (each derived from it by a fixed offset).
    pub seed: u64,
    /// Fraction of the ok runs used for training (the paper: 0.8).
    pub train_fraction: f64,
    /// Surrogate samples per QoI for the densities (1,000,000).
    pub density_samples: usize,
    /// Grid points of the kernel densities.
    pub density_grid: usize,
    /// Base sample size of the Monte Carlo Sobol' estimation.
    pub sobol_samples: usize,
    /// Bootstrap replicates of the Monte Carlo Sobol' intervals.
    pub bootstrap: usize,
    /// Most training runs of the Kriging fit ([`MAX_KRIGING_RUNS`]); more are subsampled.
    pub max_kriging_runs: usize,
    /// Most training runs of the PCE fit ([`MAX_PCE_RUNS`]); more are subsampled.
    pub max_pce_runs: usize,
    /// Draw the figures.
    pub figures: bool,
    /// Print the summary to stdout.
    pub print: bool,
}

impl SurrogateArgs {
    /// Defaults of docs/paper-comparison.md for a results file, an output directory and the
    /// campaign's inputs and QoIs (no reference indices).
    pub fn new(results: PathBuf, out_dir: PathBuf, inputs: Inputs, qois: Vec<QoiSpec>) -> Self {
        SurrogateArgs {
            results,
            out_dir,
            inputs,
            qois,
            reference_totals: None,
            caption: String::new(),
            seed: 2024,
            train_fraction: 0.8,
            density_samples: 1_000_000,
            density_grid: 512,
            sobol_samples: 10_000,
            bootstrap: 200,
            max_kriging_runs: MAX_KRIGING_RUNS,
            max_pce_runs: MAX_PCE_RUNS,
            figures: true,
            print: true,
        }
    }
}

/// Fewest validation runs of the split.
pub const MIN_VALIDATION_RUNS: usize = 5;
/// Fewest bootstrap replicates of the Monte Carlo Sobol' intervals: the ends of a 95 %
/// percentile interval need a handful of replicates on either side of the estimate (0 or 1
/// replicate gives an interval of zero width).
pub const MIN_BOOTSTRAP: usize = 10;
/// Most bootstrap replicates (each one re-estimates every index from the base sample).
pub const MAX_BOOTSTRAP: usize = 10_000;
/// Most surrogate samples for the densities (each a row of the inputs in memory).
pub const MAX_DENSITY_SAMPLES: usize = 10_000_000;
/// Fewest and most base samples of the Monte Carlo Sobol' estimation (the model is evaluated
/// at (2 d + 2) times as many points).
pub const SOBOL_SAMPLES: (usize, usize) = (10, 200_000);
/// Most training runs of the Kriging fit. Its cost grows as n^3 (one Cholesky factorisation
/// of the n x n correlation matrix per likelihood evaluation, a few hundred evaluations per
/// kernel) and its memory as n^2 d (the pair differences, n x n buffers per thread).
/// Measured by examples/surrogate_cost.rs on the six-input campaign shape (two kernels, 2
/// threads on the shared 2-core machine, load about 13): 100 runs 0.34 s, 200 runs 1.3 s,
/// 400 runs 10.9 s, 800 runs 120 s (the 2,000 runs took 256 s on a quiet machine).
/// At 500 runs a fit takes about 20 s under that load, a few seconds on a quiet machine,
/// and the paper's campaigns (160 training runs) are far below. Beyond the bound the Kriging
/// is fitted on a seeded subsample of the training runs (validated on all the validation
/// runs), said in the report's notes.
pub const MAX_KRIGING_RUNS: usize = 500;
/// Most training runs of the sparse PCE. LARS costs about n P^2 for a candidate basis of P
/// terms, and larger n admit larger candidate bases (up to
/// [`crate::pce::PceOptions::max_basis_size`], 6000 terms, an n x P design of 8 n P bytes),
/// so the fit also grows about as n^3: measured as above, 100 runs 0.02 s, 400 runs 0.9 s,
/// 800 runs 13 s, 1,600 runs 107 s. At 1,000 runs a fit takes about 25 s under that load.
/// Beyond the bound the PCE is fitted on a seeded subsample of the training runs.
pub const MAX_PCE_RUNS: usize = 1000;

impl SurrogateArgs {
    /// Checks every argument that needs no data (before the results file is read).
    pub fn check(&self) -> Result<(), String> {
        if !(self.train_fraction > 0.0 && self.train_fraction < 1.0) {
            return Err(format!(
                "surrogate: train_fraction must be in (0, 1), got {}",
                self.train_fraction
            ));
        }
        if !(1000..=MAX_DENSITY_SAMPLES).contains(&self.density_samples) {
            return Err(format!(
                "surrogate: density_samples must be in [1000, {MAX_DENSITY_SAMPLES}], got {}",
                self.density_samples
            ));
        }
        crate::kde::check_grid_points(self.density_grid).map_err(|_| {
            format!(
                "surrogate: density_grid must be in [{}, {}], got {}",
                crate::kde::MIN_GRID_POINTS,
                crate::kde::MAX_GRID_POINTS,
                self.density_grid
            )
        })?;
        let (lo, hi) = SOBOL_SAMPLES;
        if !(lo..=hi).contains(&self.sobol_samples) {
            return Err(format!(
                "surrogate: sobol_samples must be in [{lo}, {hi}], got {}",
                self.sobol_samples
            ));
        }
        if !(MIN_BOOTSTRAP..=MAX_BOOTSTRAP).contains(&self.bootstrap) {
            return Err(format!(
                "surrogate: bootstrap must be in [{MIN_BOOTSTRAP}, {MAX_BOOTSTRAP}], got {} (the 95 % intervals of the Sobol' indices are percentiles of the replicates; with fewer they collapse)",
                self.bootstrap
            ));
        }
        let terms = Trend::quadratic(self.inputs.dim()).len();
        if self.max_kriging_runs <= terms || self.max_pce_runs <= terms {
            return Err(format!(
                "surrogate: max_kriging_runs ({}) and max_pce_runs ({}) must exceed the {terms} terms of the quadratic trend in {} inputs",
                self.max_kriging_runs,
                self.max_pce_runs,
                self.inputs.dim()
            ));
        }
        minimum_runs(self.inputs.dim(), self.train_fraction).map(|_| ())
    }
}

/// Fewest ok runs the surrogates need with `dims` inputs at `train_fraction`: a training
/// split with more runs than the quadratic Kriging trend has terms, and at least
/// [`MIN_VALIDATION_RUNS`] validation runs (the split of [`split_indices`]); never below
/// [`MIN_OK_RUNS`].
pub fn minimum_runs(dims: usize, train_fraction: f64) -> Result<usize, String> {
    let terms = Trend::quadratic(dims).len();
    (MIN_OK_RUNS..=100_000_000)
        .find(|&n| {
            let train = ((train_fraction * n as f64).round() as usize).min(n);
            train > terms && n - train >= MIN_VALIDATION_RUNS
        })
        .ok_or_else(|| {
            format!(
                "surrogate: train_fraction {train_fraction} leaves fewer than {MIN_VALIDATION_RUNS} validation runs for any campaign up to 1e8 runs"
            )
        })
}

/// Refuses an input that takes one value over `rows` (its effect cannot be resolved, and the
/// standardisation and the PCE's design would be singular), naming its column.
fn check_varying_inputs(inputs: &Inputs, rows: &[Vec<f64>], which: &str) -> Result<(), String> {
    for (k, m) in inputs.marginals.iter().enumerate() {
        let first = rows[0][k];
        if rows.iter().all(|r| r[k] == first) {
            return Err(format!(
                "surrogate: input column `{}` is constant ({first}) over the {} {which}: a surrogate cannot resolve its effect; vary it in the campaign or leave it out of the study's inputs",
                m.name,
                rows.len()
            ));
        }
    }
    Ok(())
}

/// At most `max` of `idx`, a seeded subsample (sorted) when there are more.
fn subsample(idx: &[usize], max: usize, seed: u64) -> Vec<usize> {
    if idx.len() <= max {
        return idx.to_vec();
    }
    use rand::SeedableRng;
    use rand::seq::SliceRandom;
    let mut keep = idx.to_vec();
    keep.shuffle(&mut rand_chacha::ChaCha8Rng::seed_from_u64(seed));
    keep.truncate(max);
    keep.sort_unstable();
    keep
}

/// PCE part of a QoI's report.
#[derive(Debug, Clone, Serialize)]
pub struct PceReport {
    /// Relative error on the validation runs: sum (y - y_hat)^2 / sum (y - mean y)^2.
    pub validation_error: f64,
    /// Corrected leave-one-out error on the training runs (relative to Var y).
    pub loo_corrected: f64,
    /// Plain leave-one-out error on the training runs (relative to Var y).
    pub loo: f64,
    /// Selected maximal total degree.
    pub degree: u32,
    /// Selected q-norm of the hyperbolic truncation.
    pub q_norm: f64,
    /// Number of terms of the sparse expansion.
    pub terms: usize,
    /// Mean of the expansion (the QoI's unit).
    pub mean: f64,
    /// Standard deviation of the expansion (the QoI's unit).
    pub std: f64,
    /// Analytic Sobol' indices from the coefficients.
    pub sobol: SobolIndices,
    /// Monte Carlo Sobol' indices of the PCE (cross-check).
    pub sobol_mc: SobolMc,
    /// Wall-clock time of the fit (s).
    pub fit_seconds: f64,
    /// Training runs the PCE was fitted on (at most [`MAX_PCE_RUNS`]).
    pub train_runs: usize,
}

/// Kriging part of a QoI's report.
#[derive(Debug, Clone, Serialize)]
pub struct KrigingReport {
    /// Relative error of the mean predictor on the validation runs: sum (y - y_hat)^2 /
    /// sum (y - mean y)^2.
    pub validation_error: f64,
    /// Leave-one-out error on the training runs (relative to the sum of squared deviations).
    pub loo: f64,
    /// Kernel that won (smallest LOO error).
    pub kernel: String,
    /// Every candidate kernel tried: (name, log-likelihood, LOO error).
    pub candidates: Vec<(String, f64, f64)>,
    /// Correlation lengths in standardised input units.
    pub theta: Vec<f64>,
    /// Maximised concentrated log-likelihood.
    pub log_likelihood: f64,
    /// Nugget actually used (relative to the process variance).
    pub nugget: f64,
    /// Monte Carlo Sobol' indices of the mean predictor.
    pub sobol_mc: SobolMc,
    /// Wall-clock time of the fit, kernel selection included (s).
    pub fit_seconds: f64,
    /// Training runs the Kriging was fitted on (at most [`MAX_KRIGING_RUNS`]).
    pub train_runs: usize,
}

/// Sample moments.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Moments {
    /// Mean (the QoI's unit).
    pub mean: f64,
    /// Standard deviation, with the n - 1 denominator (the QoI's unit).
    pub std: f64,
}

fn moments(v: &[f64]) -> Moments {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    Moments {
        mean,
        std: var.sqrt(),
    }
}

/// Report of one QoI.
#[derive(Debug, Clone, Serialize)]
pub struct QoiReport {
    /// Results column of the QoI.
    pub name: String,
    /// Its SI unit.
    pub unit: String,
    /// Its human-readable meaning (may be empty).
    pub label: String,
    /// Moments of the ok runs.
    pub runs: Moments,
    /// The sparse polynomial chaos expansion.
    pub pce: PceReport,
    /// The universal Kriging surrogate.
    pub kriging: KrigingReport,
    /// "pce" or "kriging": smaller validation error.
    pub chosen: String,
    /// Moments of the chosen surrogate over the density samples.
    pub surrogate_moments: Moments,
    /// Total Sobol' indices of the chosen surrogate (PCE: analytic; Kriging: Monte Carlo), in
    /// the order of the inputs.
    pub total_indices: Vec<f64>,
    /// Density of the chosen surrogate's samples.
    pub density: Density,
    /// Wall-clock time of the density samples, their evaluation and the KDE (s).
    pub density_seconds: f64,
}

/// Report of `srths surrogate`.
#[derive(Debug, Clone, Serialize)]
pub struct SurrogateReport {
    /// The campaign results CSV read.
    pub results_file: String,
    /// Runs that succeeded (the surrogates' data).
    pub ok_runs: usize,
    /// Runs that failed (skipped).
    pub failed_runs: usize,
    /// Ok runs used for training.
    pub train_runs: usize,
    /// Ok runs held out for validation.
    pub validation_runs: usize,
    /// [`SurrogateArgs::seed`].
    pub seed: u64,
    /// Surrogate samples per QoI for the densities.
    pub density_samples: usize,
    /// Names of the inputs, in the order of every per-input vector of the report.
    pub inputs: Vec<String>,
    /// The inputs in full: name, distribution, unit, label.
    pub marginals: Vec<Marginal>,
    /// One report per QoI, in the order of [`SurrogateArgs::qois`].
    pub qois: Vec<QoiReport>,
    /// The reference total indices of [`SurrogateArgs::reference_totals`], if any.
    pub reference_totals: Option<ReferenceTotals>,
    /// The figure files written (empty without [`SurrogateArgs::figures`]).
    pub figures: Vec<String>,
    /// Path of this report as JSON (`surrogate_report.json` in the output directory).
    pub json: String,
    /// What the command changed about the fit (a subsample of the training runs), in words.
    pub notes: Vec<String>,
}

/// Total Sobol' indices to compare with (e.g. a paper's).
#[derive(Debug, Clone, Serialize)]
pub struct ReferenceTotals {
    /// Where they come from ("paper (both QoIs)").
    pub label: String,
    /// (input name, total index in [0, 1]).
    pub total_indices: Vec<(String, f64)>,
}

impl SurrogateReport {
    /// Human-readable summary.
    pub fn summary(&self) -> String {
        let mut s = format!(
            "srths surrogate: {} ({} ok runs, {} failed; {} train / {} validation, seed {})\n",
            self.results_file,
            self.ok_runs,
            self.failed_runs,
            self.train_runs,
            self.validation_runs,
            self.seed
        );
        for q in &self.qois {
            let label = if q.label.is_empty() {
                String::new()
            } else {
                format!(" ({})", q.label)
            };
            s += &format!(
                "\n{}{label} [{}]: runs mean {:.4e} std {:.4e}\n  PCE: validation error {:.3e}, corrected LOO {:.3e}, degree {}, q {}, {} terms\n  Kriging ({}): validation error {:.3e}, LOO {:.3e}, log-likelihood {:.3}\n  chosen: {} (surrogate mean {:.4e}, std {:.4e}; KDE bandwidth {:.3e})\n",
                q.name,
                q.unit,
                q.runs.mean,
                q.runs.std,
                q.pce.validation_error,
                q.pce.loo_corrected,
                q.pce.degree,
                q.pce.q_norm,
                q.pce.terms,
                q.kriging.kernel,
                q.kriging.validation_error,
                q.kriging.loo,
                q.kriging.log_likelihood,
                q.chosen,
                q.surrogate_moments.mean,
                q.surrogate_moments.std,
                q.density.bandwidth
            );
            s += "  input    S_i(PCE)  S_Ti(PCE)  S_Ti(MC, chosen) [95 % CI]\n";
            let mc = if q.chosen == "pce" {
                &q.pce.sobol_mc
            } else {
                &q.kriging.sobol_mc
            };
            for (i, name) in self.inputs.iter().enumerate() {
                s += &format!(
                    "  {:6} {:9.4} {:10.4} {:10.4} [{:.4}, {:.4}]\n",
                    name,
                    q.pce.sobol.first[i],
                    q.pce.sobol.total[i],
                    mc.total[i].value,
                    mc.total[i].low,
                    mc.total[i].high
                );
            }
        }
        if let Some(r) = &self.reference_totals {
            let list: Vec<String> = r
                .total_indices
                .iter()
                .map(|(n, v)| format!("{n} {:.2} %", 100.0 * v))
                .collect();
            s += &format!("\n{}: {}\n", r.label, list.join(", "));
        }
        for n in &self.notes {
            s += &format!("note: {n}\n");
        }
        s += &format!("wrote {}\n", self.json);
        for f in &self.figures {
            s += &format!("wrote {f}\n");
        }
        s
    }
}

/// The runs each part of the fit uses (indices into the ok runs).
struct Split {
    /// The training split.
    train: Vec<usize>,
    /// The validation split.
    valid: Vec<usize>,
    /// The PCE's training runs (all, or a subsample of at most [`MAX_PCE_RUNS`]).
    pce: Vec<usize>,
    /// The Kriging's training runs (all, or a subsample of at most [`MAX_KRIGING_RUNS`]).
    kriging: Vec<usize>,
}

fn fit_qoi(
    inputs: &Inputs,
    res: &CampaignResults,
    q: usize,
    split: &Split,
    args: &SurrogateArgs,
) -> Result<(QoiReport, Vec<f64>, Vec<f64>), String> {
    let spec = &args.qois[q];
    let name = spec.column.as_str();
    let ctx = |e: String| format!("{name}: {e}");
    let xv = take(&res.x, &split.valid);
    let yv = take(&res.y[q], &split.valid);

    let t = Instant::now();
    let pce = Pce::fit(
        inputs,
        &take(&res.x, &split.pce),
        &take(&res.y[q], &split.pce),
        &PceOptions::default(),
    )
    .map_err(ctx)?;
    let pce_time = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let kopts = KrigingOptions {
        seed: args.seed.wrapping_add(17 + q as u64),
        ..KrigingOptions::default()
    };
    let kr = Kriging::fit(
        &take(&res.x, &split.kriging),
        &take(&res.y[q], &split.kriging),
        &kopts,
    )
    .map_err(|e| match e {
        KrigingError::ConstantInput(k) => ctx(format!(
            "kriging: input column `{}` is constant over the training runs",
            inputs.marginals[k].name
        )),
        e => ctx(e.to_string()),
    })?;
    let kr_time = t.elapsed().as_secs_f64();
    let pce_err = relative_error(&yv, &pce.eval_many(&xv));
    let kr_err = relative_error(&yv, &kr.predict_mean_many(&xv));

    let mc_opts = SobolMcOptions {
        n: args.sobol_samples,
        second_order: true,
        bootstrap: args.bootstrap,
        confidence: 0.95,
        seed: args.seed.wrapping_add(101 + q as u64),
    };
    let pce_mc = sobol_indices(inputs, |x| pce.eval_many(x), &mc_opts).map_err(ctx)?;
    let kr_mc = sobol_indices(inputs, |x| kr.predict_mean_many(x), &mc_opts).map_err(ctx)?;

    let t = Instant::now();
    let samples = inputs.sample_lhs(
        args.density_samples,
        args.seed.wrapping_add(1000 + q as u64),
    );
    let y_pce = pce.eval_many(&samples);
    let y_kr = kr.predict_mean_many(&samples);
    let chosen_pce = pce_err <= kr_err;
    let chosen = if chosen_pce { &y_pce } else { &y_kr };
    let density = density_of(&res.y[q], chosen, args.density_grid).map_err(ctx)?;
    let density_seconds = t.elapsed().as_secs_f64();
    let sob = pce.sobol();
    let total_indices = if chosen_pce {
        sob.total.clone()
    } else {
        kr_mc.total.iter().map(|e| e.value).collect()
    };
    let rep = QoiReport {
        name: name.to_string(),
        unit: spec.unit.clone(),
        label: spec.label.clone(),
        runs: moments(&res.y[q]),
        pce: PceReport {
            validation_error: pce_err,
            loo_corrected: pce.loo_corrected,
            loo: pce.loo,
            degree: pce.degree,
            q_norm: pce.q_norm,
            terms: pce.terms(),
            mean: pce.mean(),
            std: pce.variance().sqrt(),
            sobol: sob,
            sobol_mc: pce_mc,
            fit_seconds: pce_time,
            train_runs: split.pce.len(),
        },
        kriging: KrigingReport {
            validation_error: kr_err,
            loo: kr.loo(),
            kernel: kr.kernel().name(),
            candidates: kr.candidates().to_vec(),
            theta: kr.theta().to_vec(),
            log_likelihood: kr.log_likelihood(),
            nugget: kr.nugget(),
            sobol_mc: kr_mc,
            fit_seconds: kr_time,
            train_runs: split.kriging.len(),
        },
        chosen: if chosen_pce { "pce" } else { "kriging" }.to_string(),
        surrogate_moments: moments(chosen),
        total_indices,
        density,
        density_seconds,
    };
    Ok((rep, y_pce, y_kr))
}

/// Checks the reference indices: finite, each naming one of the inputs.
fn check_reference(args: &SurrogateArgs) -> Result<Option<ReferenceTotals>, String> {
    let Some((label, totals)) = &args.reference_totals else {
        return Ok(None);
    };
    let names = args.inputs.names();
    for (n, v) in totals {
        if !names.contains(n) {
            return Err(format!(
                "surrogate: reference_totals ({label}): `{n}` is not one of the inputs {names:?}"
            ));
        }
        if !v.is_finite() {
            return Err(format!(
                "surrogate: reference_totals ({label}): the index of `{n}` is {v}, not finite"
            ));
        }
    }
    Ok(Some(ReferenceTotals {
        label: label.clone(),
        total_indices: totals.clone(),
    }))
}

/// Runs `srths surrogate`: reads the campaign results (the columns of `args.inputs` and
/// `args.qois`), fits both surrogates for every QoI on the seeded 80 % training split,
/// validates them on the other 20 %, picks the better one per QoI, computes moments, Sobol'
/// indices and densities from `density_samples` surrogate samples, writes
/// `surrogate_report.json` and Figures 8-10 (PNG and SVG) to `out_dir`.
pub fn surrogate_command(args: &SurrogateArgs) -> Result<SurrogateReport, String> {
    args.check()?;
    check_columns(&args.inputs, &args.qois).map_err(|e| format!("surrogate: {e}"))?;
    let reference_totals = check_reference(args)?;
    let inputs = &args.inputs;
    let need = minimum_runs(inputs.dim(), args.train_fraction)?;
    let reason = format!(
        " ({} inputs at train_fraction {}: more training runs than the {} terms of the quadratic Kriging trend, and {MIN_VALIDATION_RUNS} validation runs)",
        inputs.dim(),
        args.train_fraction,
        Trend::quadratic(inputs.dim()).len()
    );
    let res = read_results_needing(&args.results, inputs, &args.qois, need, &reason)?;
    let n = res.x.len();
    check_varying_inputs(inputs, &res.x, "successful runs")
        .map_err(|e| format!("{}: {e}", args.results.display()))?;
    let (train, valid) = split_indices(n, args.train_fraction, args.seed);
    check_varying_inputs(inputs, &take(&res.x, &train), "training runs")
        .map_err(|e| format!("{}: {e}", args.results.display()))?;
    let mut notes = Vec::new();
    let split = Split {
        pce: subsample(&train, args.max_pce_runs, args.seed.wrapping_add(7)),
        kriging: subsample(&train, args.max_kriging_runs, args.seed.wrapping_add(8)),
        train,
        valid,
    };
    for (what, used, max) in [
        ("PCE", split.pce.len(), args.max_pce_runs),
        ("Kriging", split.kriging.len(), args.max_kriging_runs),
    ] {
        if used < split.train.len() {
            let note = format!(
                "the {what} is fitted on a seeded subsample of {used} of the {} training runs (its cost grows with the runs; bound: {max})",
                split.train.len()
            );
            if args.print {
                eprintln!("srths surrogate: {note}");
            }
            notes.push(note);
        }
    }
    std::fs::create_dir_all(&args.out_dir)
        .map_err(|e| format!("surrogate: cannot create {}: {e}", args.out_dir.display()))?;
    let mut qois = Vec::new();
    let mut samples = Vec::new();
    for q in 0..args.qois.len() {
        let (r, yp, yk) = fit_qoi(inputs, &res, q, &split, args)?;
        qois.push(r);
        samples.push((yp, yk));
    }
    let mut figures = Vec::new();
    if args.figures {
        figures = draw_figures(args, &res, inputs, &qois, &samples)?;
    }
    let json = args.out_dir.join("surrogate_report.json");
    let mut rep = SurrogateReport {
        results_file: args.results.display().to_string(),
        ok_runs: n,
        failed_runs: res.failed,
        train_runs: split.train.len(),
        validation_runs: split.valid.len(),
        seed: args.seed,
        density_samples: args.density_samples,
        inputs: inputs.names(),
        marginals: inputs.marginals.clone(),
        qois,
        reference_totals,
        figures: figures.iter().map(|p| p.display().to_string()).collect(),
        json: json.display().to_string(),
        notes,
    };
    let text = serde_json::to_string_pretty(&rep).map_err(|e| format!("surrogate: JSON: {e}"))?;
    std::fs::write(&json, text)
        .map_err(|e| format!("surrogate: cannot write {}: {e}", json.display()))?;
    rep.json = json.display().to_string();
    if args.print {
        print!("{}", rep.summary());
    }
    Ok(rep)
}

/// The density of a QoI's surrogate samples: with reflection at 0 when every run of it is
/// positive (a mean |x|, an RMS: such a QoI cannot be negative, and a plain kernel density
/// would spill below 0), else the plain Gaussian KDE.
fn density_of(runs: &[f64], samples: &[f64], grid: usize) -> Result<Density, String> {
    if runs.iter().all(|&r| r > 0.0) {
        kde_nonnegative(samples, grid, None)
    } else {
        kde(samples, grid, None)
    }
}

fn draw_figures(
    args: &SurrogateArgs,
    res: &CampaignResults,
    inputs: &Inputs,
    qois: &[QoiReport],
    samples: &[(Vec<f64>, Vec<f64>)],
) -> Result<Vec<PathBuf>, String> {
    let mut files = Vec::new();
    let cols: Vec<Vec<f64>> = (0..inputs.dim())
        .map(|k| res.x.iter().map(|r| r[k]).collect())
        .collect();
    let mut panels: Vec<Histogram> = inputs
        .marginals
        .iter()
        .zip(&cols)
        .map(|(m, v)| Histogram {
            label: m.axis_label(),
            values: v,
        })
        .collect();
    panels.extend(args.qois.iter().zip(&res.y).map(|(spec, y)| Histogram {
        label: spec.axis_label(),
        values: y,
    }));
    files.extend(crate::plots::figure_histograms(
        &args.out_dir.join("fig8_histograms"),
        &args.caption,
        &panels,
    )?);

    let others: Vec<Density> = qois
        .iter()
        .zip(samples)
        .zip(&res.y)
        .map(|((q, (yp, yk)), runs)| {
            let other = if q.chosen == "pce" { yk } else { yp };
            density_of(runs, other, args.density_grid)
        })
        .collect::<Result<_, _>>()?;
    let dpanels: Vec<DensityPanel> = qois
        .iter()
        .zip(&others)
        .zip(args.qois.iter().zip(&res.y))
        .map(|((q, other), (spec, y))| {
            let (cn, on) = if q.chosen == "pce" {
                ("PCE", "Kriging")
            } else {
                ("Kriging", "PCE")
            };
            DensityPanel {
                label: spec.axis_label(),
                runs: y,
                curves: vec![
                    (
                        format!("{cn} (chosen), {:.0e} samples", args.density_samples as f64),
                        &q.density.x,
                        &q.density.pdf,
                    ),
                    (
                        format!("{on}, {:.0e} samples", args.density_samples as f64),
                        &other.x,
                        &other.pdf,
                    ),
                ],
            }
        })
        .collect();
    files.extend(crate::plots::figure_densities(
        &args.out_dir.join("fig9_densities"),
        &args.caption,
        &dpanels,
    )?);

    let names = inputs.names();
    let bars = SobolBars {
        inputs: &names,
        series: qois
            .iter()
            .zip(&args.qois)
            .map(|(q, spec)| {
                (
                    format!("{} ({})", spec.display_name(), q.chosen),
                    q.total_indices.clone(),
                )
            })
            .collect(),
    };
    files.extend(crate::plots::figure_sobol(
        &args.out_dir.join("fig10_sobol_total"),
        &args.caption,
        &bars,
    )?);
    Ok(files)
}

/// `srths compare`: the total Sobol' indices of the chosen surrogate of every QoI of several
/// surrogate reports (`surrogate_report.json`), side by side with each report's reference,
/// one row per (report, QoI), one column per input (the union of the reports' inputs, in order
/// of first appearance; "-" where a report lacks an input).
pub fn compare_reports(paths: &[PathBuf]) -> Result<String, String> {
    let mut reports = Vec::new();
    for p in paths {
        let text = std::fs::read_to_string(p)
            .map_err(|e| format!("compare: cannot read {}: {e}", p.display()))?;
        let v: serde_json::Value = serde_json::from_str(&text)
            .map_err(|e| format!("compare: {} is not a surrogate report: {e}", p.display()))?;
        let inputs: Vec<String> = v["inputs"]
            .as_array()
            .ok_or_else(|| format!("compare: {} has no `inputs`", p.display()))?
            .iter()
            .filter_map(|s| s.as_str().map(String::from))
            .collect();
        reports.push((p, v, inputs));
    }
    let mut columns: Vec<String> = Vec::new();
    for (_, _, inputs) in &reports {
        for i in inputs {
            if !columns.contains(i) {
                columns.push(i.clone());
            }
        }
    }
    let pct = |x: Option<f64>| {
        x.map(|x| format!("{:.1} %", 100.0 * x))
            .unwrap_or("-".into())
    };
    let mut s = format!("{:<44}", "total Sobol' indices");
    for c in &columns {
        s += &format!("{c:>10}");
    }
    s.push('\n');
    for (p, v, inputs) in &reports {
        s += &format!("{}\n", p.display());
        for q in v["qois"].as_array().into_iter().flatten() {
            let name = format!(
                "  {} ({})",
                q["name"].as_str().unwrap_or("?"),
                q["chosen"].as_str().unwrap_or("?")
            );
            s += &format!("{name:<44}");
            let totals: Vec<f64> = q["total_indices"]
                .as_array()
                .into_iter()
                .flatten()
                .filter_map(|x| x.as_f64())
                .collect();
            for c in &columns {
                let x = inputs
                    .iter()
                    .position(|i| i == c)
                    .and_then(|k| totals.get(k));
                s += &format!("{:>10}", pct(x.copied()));
            }
            s.push('\n');
        }
        if let Some(r) = v["reference_totals"].as_object() {
            s += &format!(
                "{:<44}",
                format!("  {}", r["label"].as_str().unwrap_or("reference"))
            );
            let pairs = r["total_indices"].as_array().cloned().unwrap_or_default();
            for c in &columns {
                let x = pairs
                    .iter()
                    .find(|p| p[0].as_str() == Some(c))
                    .and_then(|p| p[1].as_f64());
                s += &format!("{:>10}", pct(x));
            }
            s.push('\n');
        }
    }
    Ok(s)
}
