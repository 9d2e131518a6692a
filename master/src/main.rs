//! `srths`: hybrid runs and stochastic campaigns of the vSRTHS model.

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use srths::backend::Backend;
use srths::campaign::{self, CampaignSpec, design};
use srths::excitation::{Excitation, ExcitationSettings};
use srths::fmu_backend::{DEFAULT_FMU_DIR, FmuBackend};
use srths::record::{AccelUnit, Record, RecordFormat};
use srths::rust_backend::RustBackend;
use srths::wiring::RUN_PROBES;
use std::path::PathBuf;
use std::sync::Arc;

#[derive(Parser)]
#[command(
    name = "srths",
    version,
    about = "Virtual stochastic real-time hybrid simulation"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// One deterministic hybrid run at nominal parameters: time series CSV + JSON summary.
    Run(RunArgs),
    /// Latin Hypercube campaign over the six lognormal inputs, one hybrid run per sample
    /// (resumable: rerun the same command after an interruption).
    Campaign(CampaignArgs),
    /// PCE and Kriging surrogates of a campaign's QoIs, validation, Sobol' indices and
    /// densities (srths_uq::surrogate_command).
    Surrogate(SurrogateCli),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum BackendKind {
    /// The three FMUs through the FMI 2.0 importer.
    Fmu,
    /// The same models in-process through the Rust crates (no FMI boundary).
    Rust,
}

#[derive(Args, Clone)]
struct Common {
    /// Ground-motion record (two-column text or PEER .AT2); default: the built-in El Centro
    /// 1940 N-S record (quakeio, BSD).
    #[arg(long)]
    record: Option<PathBuf>,
    /// Record format.
    #[arg(long, value_enum, default_value = "auto")]
    format: RecordFormat,
    /// Unit of a text record's acceleration column (AT2 files are in g).
    #[arg(long, value_enum, default_value = "g")]
    units: AccelUnit,
    /// 0-based column of the acceleration in a text record (column 0 is time).
    #[arg(long, default_value_t = 1)]
    column: usize,
    /// Intensity: scale factor on the record.
    #[arg(long, default_value_t = 0.4)]
    intensity: f64,
    /// Zero tail appended after the record (s).
    #[arg(long, default_value_t = 10.0)]
    tail: f64,
    /// Use only the first SECONDS of the record (default: all of it).
    #[arg(long, value_name = "SECONDS")]
    duration: Option<f64>,
    /// Units from FMUs or in-process Rust crates.
    #[arg(long, value_enum, default_value = "fmu")]
    backend: BackendKind,
    /// Folder holding srths_structure.fmu, srths_damper.fmu, srths_controller.fmu (default:
    /// build/fmus under the workspace root, as written by scripts/build-fmus).
    #[arg(long, env = "SRTHS_FMU_DIR", default_value = DEFAULT_FMU_DIR)]
    fmu_dir: PathBuf,
}

#[derive(Args)]
struct RunArgs {
    #[command(flatten)]
    common: Common,
    /// Output folder (series.csv, summary.json, figures).
    #[arg(long, default_value = "srths-run")]
    out: PathBuf,
    /// Also draw the paper's Figures 4, 5 and 7 as PNG and SVG.
    #[arg(long)]
    plots: bool,
}

#[derive(Args)]
struct CampaignArgs {
    #[command(flatten)]
    common: Common,
    /// Number of Latin Hypercube samples.
    #[arg(long, default_value_t = 200)]
    samples: usize,
    /// Seed of the Latin Hypercube design.
    #[arg(long, default_value_t = 20240)]
    seed: u64,
    /// Worker threads (default: all cores).
    #[arg(long)]
    workers: Option<usize>,
    /// Output folder (results.csv, campaign.json).
    #[arg(long, default_value = "srths-campaign")]
    out: PathBuf,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

#[derive(Args)]
struct SurrogateCli {
    /// Campaign results CSV.
    #[arg(long, default_value = "srths-campaign/results.csv")]
    results: PathBuf,
    /// Output folder (JSON report, Figures 8-10).
    #[arg(long, default_value = "srths-surrogate")]
    out: PathBuf,
    /// Seed of the train/validation split, the Kriging optimiser and the surrogate samples.
    #[arg(long, default_value_t = 2024)]
    seed: u64,
    /// Fraction of the successful runs used for training.
    #[arg(long, default_value_t = 0.8)]
    train_fraction: f64,
    /// Surrogate samples per QoI for the kernel densities.
    #[arg(long, default_value_t = 1_000_000)]
    density_samples: usize,
    /// Grid points of the kernel densities.
    #[arg(long, default_value_t = 512)]
    density_grid: usize,
    /// Base sample size of the Monte Carlo Sobol' check.
    #[arg(long, default_value_t = 10_000)]
    sobol_samples: usize,
    /// Bootstrap replicates of the Monte Carlo Sobol' intervals.
    #[arg(long, default_value_t = 200)]
    bootstrap: usize,
    /// Skip the figures.
    #[arg(long)]
    no_figures: bool,
    /// Do not print the summary.
    #[arg(long)]
    quiet: bool,
}

fn surrogate(a: &SurrogateCli) -> Result<()> {
    let args = srths_uq::SurrogateArgs {
        seed: a.seed,
        train_fraction: a.train_fraction,
        density_samples: a.density_samples,
        density_grid: a.density_grid,
        sobol_samples: a.sobol_samples,
        bootstrap: a.bootstrap,
        figures: !a.no_figures,
        print: !a.quiet,
        ..srths_uq::SurrogateArgs::new(a.results.clone(), a.out.clone())
    };
    srths_uq::surrogate_command(&args).map_err(|e| anyhow::anyhow!(e))?;
    Ok(())
}

struct Prepared {
    record: Record,
    settings: ExcitationSettings,
    excitation: Excitation,
    backend: Box<dyn Backend>,
}

fn prepare(c: &Common) -> Result<Prepared> {
    let record = match &c.record {
        Some(p) => Record::read(p, c.format, c.units, c.column)?,
        None => Record::default_record(),
    };
    let settings = ExcitationSettings {
        intensity: c.intensity,
        tail: c.tail,
        max_duration: c.duration,
        ..Default::default()
    };
    let excitation = Excitation::new(&record, &settings)?;
    let backend: Box<dyn Backend> = match c.backend {
        BackendKind::Fmu => Box::new(FmuBackend::new(&c.fmu_dir)?),
        BackendKind::Rust => Box::new(RustBackend),
    };
    Ok(Prepared {
        record,
        settings,
        excitation,
        backend,
    })
}

fn run(a: &RunArgs) -> Result<()> {
    let p = prepare(&a.common)?;
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("cannot create {}", a.out.display()))?;
    let out = srths::run::nominal_run(p.backend.as_ref(), &p.excitation, RUN_PROBES)?;
    srths::run::write_series_csv(&a.out.join("series.csv"), &out.series)?;
    let summary = srths::run::summary_json(&out, &p.record, &p.settings, p.backend.as_ref());
    std::fs::write(
        a.out.join("summary.json"),
        serde_json::to_string_pretty(&summary)? + "\n",
    )?;
    if a.plots {
        srths::plots::run_figures(&out.series, &a.out)?;
    }
    let m = &out.metrics;
    println!(
        "mean |x1| = {:.6e} m, mean |f| = {:.3} N; J1 = {:.3} ms, J2 = {:.3} %, J3 = {:.3} %",
        m.qoi_mean_abs_x1,
        m.qoi_mean_abs_f,
        m.j1 * 1e3,
        m.j2,
        m.j3
    );
    println!(
        "{:.2} s simulated in {:.3} s wall time: {:.1}x faster than real time; output in {}",
        out.simulated_s,
        out.wall_time_s,
        out.real_time_factor(),
        a.out.display()
    );
    Ok(())
}

fn campaign_cmd(a: &CampaignArgs) -> Result<()> {
    let p = prepare(&a.common)?;
    let design = design::lhs_design(a.samples, a.seed)?;
    let settings = serde_json::json!({
        "samples": a.samples,
        "seed": a.seed,
        "design": "Latin Hypercube (srths_uq::latin_hypercube), lognormal marginals (srths_uq::campaign_inputs)",
        "design_sha256": campaign::design_sha256(&design),
        "inputs": design::marginals_json(),
        "record": { "name": p.record.name, "sha256": p.record.sha256, "samples": p.record.time.len() },
        "excitation": p.settings,
        "backend": p.backend.describe(),
        "versions": { "srths": env!("CARGO_PKG_VERSION") },
        "results_columns": campaign::results_file::HEADER,
    });
    let workers = a.workers.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    let spec = CampaignSpec {
        settings,
        design,
        accel: Arc::new(p.excitation.accel.clone()),
        step: p.excitation.step,
        workers,
        progress: !a.quiet,
    };
    let s = campaign::run_campaign(p.backend.as_ref(), &spec, &a.out)?;
    println!(
        "{} samples ({} resumed): {} ok, {} failed; {:.1} s on {} workers; results in {}",
        s.n_samples,
        s.resumed,
        s.n_ok,
        s.n_failed,
        s.wall_time_s,
        s.workers,
        s.results.display()
    );
    Ok(())
}

fn main() {
    // FMU log messages (target srths::fmu) and the master's own: warnings and errors by default,
    // more with RUST_LOG (e.g. RUST_LOG=info).
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Run(a) => run(a),
        Command::Campaign(a) => campaign_cmd(a),
        Command::Surrogate(a) => surrogate(a),
    };
    if let Err(e) = result {
        eprintln!("srths: error: {e:#}");
        std::process::exit(1);
    }
}
