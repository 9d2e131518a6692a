//! `srths`: hybrid runs, stochastic campaigns and surrogates of a study (a TOML file; the
//! paper's study is built in).

use anyhow::{Context, Result, bail};
use clap::{Args, Parser, Subcommand, ValueEnum};
use srths::campaign::{self, CampaignSettings, CampaignSpec};
use srths::fmu_backend::DEFAULT_FMU_DIR;
use srths::plots::FigureSignals;
use srths::record::{AccelUnit, RecordFormat};
use srths::study::{EXCITATION, RecordSource, Stat, Study};
use srths::system::System;
use srths::{BackendKind, Session};
use std::path::{Path, PathBuf};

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
    /// One deterministic hybrid run of the study at its parameters: time series CSV + JSON
    /// summary.
    Run(RunArgs),
    /// The study's campaign: one hybrid run per design sample (resumable: rerun the same
    /// command after an interruption); `--shard K/N` runs one shard of it, `merge`, `status`
    /// and `slurm` handle sharded campaigns.
    Campaign(Box<CampaignCli>),
    /// PCE and Kriging surrogates of a campaign's QoIs, validation, Sobol' indices and
    /// densities; inputs, distributions and QoIs come from the campaign's campaign.json.
    Surrogate(SurrogateCli),
    /// The total Sobol' indices of several surrogate reports side by side, with their
    /// references (e.g. the paper's).
    Compare {
        /// surrogate_report.json files written by `srths surrogate`.
        #[arg(required = true)]
        reports: Vec<PathBuf>,
    },
    /// Writes the study as an SSP 1.0 archive (SystemStructure.ssd, the FMUs, the parameter
    /// values as .ssv files) that `srths run --system`, libcosim and other SSP tools run.
    ExportSsp(ExportSspArgs),
    /// Study files: `srths study check FILE`.
    Study {
        #[command(subcommand)]
        command: StudyCommand,
    },
}

#[derive(Subcommand)]
enum StudyCommand {
    /// Opens the FMUs and checks every unit, variable, causality, type, declared range,
    /// connection and distribution of a study; prints the resolved wiring, parameters and
    /// inputs.
    Check(CheckArgs),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum BackendArg {
    /// The study's FMUs through the FMI 2.0 importer.
    Fmu,
    /// The same models in-process through srths_fmi::Instance (srths's own models only).
    Rust,
}

#[derive(Args, Clone)]
struct StudyArgs {
    /// Study file (TOML; see studies/README.md). Default: the paper's study
    /// (studies/paper.toml, built in).
    #[arg(long)]
    study: Option<PathBuf>,
    #[command(flatten)]
    units: UnitArgs,
}

/// How a study's units are found and set.
#[derive(Args, Clone)]
struct UnitArgs {
    /// Set a parameter: `unit.parameter=value` (an FMU parameter, or excitation.intensity /
    /// excitation.tail / excitation.duration). Repeatable; later ones win.
    #[arg(long = "set", value_name = "UNIT.PARAMETER=VALUE")]
    sets: Vec<String>,
    /// Units from FMUs or in-process.
    #[arg(long, value_enum, default_value = "fmu")]
    backend: BackendArg,
    /// The folder `{fmu_dir}` stands for in the study's FMU paths (default: build/fmus
    /// under the workspace root, as written by scripts/build-fmus).
    #[arg(long, env = "SRTHS_FMU_DIR", default_value = DEFAULT_FMU_DIR)]
    fmu_dir: PathBuf,
}

#[derive(Args)]
struct ExportSspArgs {
    #[command(flatten)]
    study: StudyArgs,
    /// The SSP archive to write.
    #[arg(long, default_value = "model.ssp")]
    out: PathBuf,
}

#[derive(Args, Clone)]
struct Common {
    #[command(flatten)]
    study: StudyArgs,
    /// Run an SSP 1.0 system (an .ssp archive or its unpacked folder, e.g. from `srths
    /// export-ssp`) instead of a study file: its components, connections, parameter bindings
    /// and fixed step, and the srths study annotation if it has one.
    #[arg(long, value_name = "SSP", conflicts_with = "study")]
    system: Option<PathBuf>,
    /// Ground-motion record (two-column text or PEER .AT2), instead of the study's.
    #[arg(long)]
    record: Option<PathBuf>,
    /// Record format (with --record).
    #[arg(long, value_enum)]
    format: Option<RecordFormat>,
    /// Unit of a text record's acceleration column (with --record; AT2 files are in g).
    #[arg(long, value_enum)]
    units: Option<AccelUnit>,
    /// 0-based column of the acceleration in a text record (with --record).
    #[arg(long)]
    column: Option<usize>,
    /// Intensity: scale factor on the record (same as --set excitation.intensity=X).
    #[arg(long)]
    intensity: Option<f64>,
    /// Zero tail appended after the record (s; same as --set excitation.tail=X).
    #[arg(long)]
    tail: Option<f64>,
    /// Use only the first SECONDS of the record (same as --set excitation.duration=X).
    #[arg(long, value_name = "SECONDS")]
    duration: Option<f64>,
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
    /// Communication step (s) instead of the study's: e.g. 0.00024414 for libcosim's
    /// 244140 ns (libcosim counts time in whole nanoseconds, so it cannot step 2^-12 s).
    #[arg(long, value_name = "SECONDS")]
    step: Option<f64>,
    /// Pace the loop to the wall clock (one step every 1/4096 s, as with hardware in the loop)
    /// and report deadline misses, release lateness and compute times (also `[realtime]
    /// enabled = true` in the study).
    #[arg(long)]
    realtime: bool,
    /// Real time: pin the loop to this CPU.
    #[arg(long, value_name = "N")]
    cpu: Option<usize>,
    /// Real time: SCHED_FIFO priority, 1 to 99 (default 80; refused without the privilege, with
    /// a warning).
    #[arg(long, value_parser = clap::value_parser!(i32).range(1..=99))]
    priority: Option<i32>,
    /// Real time: on a deadline miss, count it and go on, or stop naming the step.
    #[arg(long, value_enum)]
    on_miss: Option<OnMissArg>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum OnMissArg {
    /// Count the miss and go on.
    Count,
    /// Stop at the first miss.
    Stop,
}

#[derive(Args)]
#[command(args_conflicts_with_subcommands = true)]
struct CampaignCli {
    #[command(subcommand)]
    command: Option<CampaignCommand>,
    #[command(flatten)]
    run: CampaignArgs,
}

#[derive(Subcommand)]
enum CampaignCommand {
    /// Joins the shards of a campaign folder into its results.csv (byte for byte the file of
    /// an unsharded run), after checking that every shard has the campaign's settings;
    /// reports missing and failed samples by index.
    Merge {
        /// The campaign folder.
        dir: PathBuf,
    },
    /// Done, failed and missing samples per shard and overall, throughput and ETA.
    Status {
        /// The campaign folder.
        dir: PathBuf,
    },
    /// Writes (and with --submit, submits) a Slurm job array running the campaign in shards,
    /// and a merge job that depends on it.
    Slurm(Box<SlurmArgs>),
}

/// The study of a campaign and its design's size and seed.
#[derive(Args)]
struct DesignArgs {
    #[command(flatten)]
    common: Common,
    /// Number of samples (default: the study's).
    #[arg(long)]
    samples: Option<usize>,
    /// Seed of the design (default: the study's).
    #[arg(long)]
    seed: Option<u64>,
}

#[derive(Args)]
struct SlurmArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// The campaign folder, on a file system every node sees (scripts in OUT/slurm/).
    #[arg(long, default_value = "srths-campaign")]
    out: PathBuf,
    /// Number of array tasks, one shard each.
    #[arg(long)]
    tasks: usize,
    /// CPUs per array task (its campaign workers).
    #[arg(long, default_value_t = 1)]
    cpus_per_task: usize,
    /// Slurm partition (sbatch --partition).
    #[arg(long)]
    partition: Option<String>,
    /// Time limit per array task (sbatch --time, e.g. 00:30:00).
    #[arg(long)]
    time: Option<String>,
    /// Submit the array and the merge job with sbatch and print their job ids (rerun after
    /// failures to resubmit only the unfinished shards).
    #[arg(long)]
    submit: bool,
}

#[derive(Args)]
struct CampaignArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// Worker threads (default: all cores).
    #[arg(long)]
    workers: Option<usize>,
    /// Output folder (results.csv, campaign.json).
    #[arg(long, default_value = "srths-campaign")]
    out: PathBuf,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Run only shard K of N (0 <= K < N): the samples s with s mod N = K, into
    /// OUT/shards/K-of-N.csv (merge the shards with `srths campaign merge OUT`).
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// On resume, run again the samples recorded `failed`.
    #[arg(long)]
    retry_failed: bool,
}

#[derive(Args)]
struct CheckArgs {
    /// The study file.
    file: PathBuf,
    #[command(flatten)]
    units: UnitArgs,
}

#[derive(Args)]
struct SurrogateCli {
    /// Campaign results CSV (its campaign.json beside it names the inputs and QoIs).
    #[arg(long, default_value = "srths-campaign/results.csv")]
    results: PathBuf,
    /// Output folder (JSON report, Figures 8-10).
    #[arg(long, default_value = "srths-surrogate")]
    out: PathBuf,
    /// Seed of the train/validation split, the Kriging optimiser and the surrogate samples
    /// (default: the study's surrogate seed).
    #[arg(long)]
    seed: Option<u64>,
    /// Fraction of the successful runs used for training (default: the study's).
    #[arg(long)]
    train_fraction: Option<f64>,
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

fn backend_kind(b: BackendArg) -> BackendKind {
    match b {
        BackendArg::Fmu => BackendKind::Fmu,
        BackendArg::Rust => BackendKind::Rust,
    }
}

fn load_study(path: Option<&Path>, u: &UnitArgs) -> Result<Study> {
    let mut study = match path {
        Some(p) => Study::read(p, &u.fmu_dir)?,
        None => Study::default_study(&u.fmu_dir)?,
    };
    study.apply_sets(&u.sets)?;
    Ok(study)
}

/// An open session and, for `--system`, the SSP files it runs from.
struct Opened {
    session: Session,
    _ssp: Option<srths::ssp::SspSystem>,
}

impl std::ops::Deref for Opened {
    type Target = Session;
    fn deref(&self) -> &Session {
        &self.session
    }
}

impl std::ops::DerefMut for Opened {
    fn deref_mut(&mut self) -> &mut Session {
        &mut self.session
    }
}

/// The study (or SSP system) of a run or campaign with the command-line overrides applied,
/// opened; `step` replaces the study's communication step (s).
fn session(c: &Common, step: Option<f64>) -> Result<Opened> {
    let a = &c.study;
    let (mut study, ssp) = match &c.system {
        Some(path) => {
            let (mut study, ssp) = srths::ssp::SspSystem::read(path)?;
            study.apply_sets(&a.units.sets)?;
            (study, Some(ssp))
        }
        None => (load_study(a.study.as_deref(), &a.units)?, None),
    };
    if let Some(h) = step {
        if !(h.is_finite() && h > 0.0) {
            bail!("--step must be a positive number of seconds, got {h}");
        }
        study.step = h;
    }
    let e = &mut study.excitation;
    if let Some(r) = &c.record {
        e.record = RecordSource::File(r.clone());
    }
    if let Some(f) = c.format {
        e.format = f;
    }
    if let Some(u) = c.units {
        e.units = u;
    }
    if let Some(col) = c.column {
        e.column = col;
    }
    let mut sets = Vec::new();
    for (name, v) in [
        ("intensity", c.intensity),
        ("tail", c.tail),
        ("duration", c.duration),
    ] {
        if let Some(v) = v {
            // `{:?}` keeps 1e300 as `1e300` (Display writes 301 digits, not read back as a
            // number).
            sets.push(format!("{EXCITATION}.{name}={v:?}"));
        }
    }
    study.apply_sets(&sets)?;
    let mut s = Session::open(study, backend_kind(a.units.backend))?;
    if let Some(ssp) = &ssp {
        ssp.finish(&mut s)?;
    }
    for w in &s.system.warnings {
        eprintln!("srths: warning: {w}");
    }
    Ok(Opened {
        session: s,
        _ssp: ssp,
    })
}

fn export_ssp(a: &ExportSspArgs) -> Result<()> {
    let study = load_study(a.study.study.as_deref(), &a.study.units)?;
    let text = match &a.study.study {
        Some(p) => std::fs::read_to_string(p)
            .with_context(|| format!("cannot read study file {}", p.display()))?,
        None => srths::study::DEFAULT_STUDY_TEXT.to_string(),
    };
    let s = Session::open(study, backend_kind(a.study.units.backend))?;
    let e = srths::ssp::export(&s, &text, &a.out)?;
    println!(
        "wrote {}: {} components, {} connections, {} parameter values, {} s at a step of {} s",
        a.out.display(),
        e.components,
        e.connections,
        e.parameters,
        e.stop_time,
        s.system.study.step
    );
    Ok(())
}

fn figure_signals(system: &System, record_name: &str) -> FigureSignals {
    let s = &system.study;
    FigureSignals {
        ground: s
            .signals
            .iter()
            .find(|sig| sig.port.unit == EXCITATION)
            .map(|sig| sig.column.clone()),
        force: s
            .qois
            .iter()
            .zip(&system.qoi_units)
            .find(|(q, u)| !q.stat.is_tracking() && u.as_str() == "N")
            .map(|(q, _)| q.signal.clone()),
        tracking: s
            .qois
            .iter()
            .find(|q| matches!(q.stat, Stat::J1 | Stat::J2 | Stat::J3))
            .map(|q| (q.target.clone().unwrap_or_default(), q.signal.clone())),
        context: format!(
            "{}; {} x {}",
            s.title,
            record_name,
            system.excitation_for(None).intensity
        ),
    }
}

fn run(a: &RunArgs) -> Result<()> {
    let s = session(&a.common, a.step)?;
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("cannot create {}", a.out.display()))?;
    let study = &s.system.study;
    let (out, realtime) = if a.realtime || study.realtime {
        let mut o = study.realtime_options.clone();
        if a.cpu.is_some() {
            o.cpu = a.cpu;
        }
        if a.priority.is_some() {
            o.priority = a.priority;
        }
        match a.on_miss {
            Some(OnMissArg::Count) => o.on_miss = srths::realtime::OnMiss::Count,
            Some(OnMissArg::Stop) => o.on_miss = srths::realtime::OnMiss::Stop,
            None => {}
        }
        let (out, report, pacer) =
            srths::run::realtime_run(&s.system, s.backend.as_ref(), &s.record, &study.signals, &o)?;
        srths::realtime::histogram(
            &pacer,
            report.budget_us,
            &a.out.join("realtime_step_compute"),
        )?;
        (out, Some(report))
    } else {
        (s.nominal_run()?, None)
    };
    srths::run::write_series_csv(&a.out.join("series.csv"), &out.series)?;
    let mut summary = srths::run::summary_json(&out, &s.system, &s.record, s.backend.as_ref());
    if let Some(r) = &realtime {
        summary["realtime"] = serde_json::to_value(r)?;
        print!("{}", r.summary());
    }
    std::fs::write(
        a.out.join("summary.json"),
        serde_json::to_string_pretty(&summary)? + "\n",
    )?;
    if a.plots {
        srths::plots::run_figures(
            &out.series,
            &figure_signals(&s.system, &s.record.name),
            &a.out,
        )?;
    }
    for ((q, v), unit) in s
        .system
        .study
        .qois
        .iter()
        .zip(&out.qois)
        .zip(&s.system.qoi_units)
    {
        println!("{:<24} {:<16} = {v:.6e} {unit}", q.label, q.column);
    }
    println!(
        "{:.2} s simulated in {:.3} s wall time: {:.1}x faster than real time; output in {}",
        out.simulated_s,
        out.wall_time_s,
        out.real_time_factor(),
        a.out.display()
    );
    Ok(())
}

/// The campaign's session (its study with `--samples` and `--seed` applied) and its design.
fn campaign_session(a: &DesignArgs) -> Result<(Opened, Vec<Vec<f64>>)> {
    let mut opened = session(&a.common, None)?;
    let s = &mut opened.session;
    let c =
        s.system.study.campaign.as_mut().with_context(|| {
            format!("study {} has no [campaign] section", s.system.study.source)
        })?;
    if let Some(n) = a.samples {
        if n == 0 {
            bail!("--samples must be at least 1");
        }
        c.samples = n;
    }
    let what = match a.samples {
        Some(_) => "--samples".to_string(),
        None => format!("{}: [campaign] samples", s.system.study.source),
    };
    campaign::check_samples(c.samples, c.inputs.len(), s.system.study.qois.len(), &what)?;
    if let Some(seed) = a.seed {
        c.seed = seed;
    }
    let design = campaign::design::design(c);
    Ok((opened, design))
}

fn campaign_cmd(a: &CampaignArgs) -> Result<()> {
    let (s, design) = campaign_session(&a.design)?;
    let workers = a.workers.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    let spec = CampaignSpec {
        workers,
        progress: !a.quiet,
        shard: a
            .shard
            .as_deref()
            .map(campaign::shard::Shard::parse)
            .transpose()?,
        retry_failed: a.retry_failed,
        ..CampaignSpec::new(&s.system, &s.record, s.backend.as_ref(), design)?
    };
    let r = campaign::run_campaign(s.backend.as_ref(), &spec, &a.out)?;
    println!(
        "{}{} samples ({} resumed): {} ok, {} failed; {:.1} s on {} workers; results in {}",
        spec.shard
            .map(|s| format!("shard {s}: "))
            .unwrap_or_default(),
        r.n_samples,
        r.resumed,
        r.n_ok,
        r.n_failed,
        r.wall_time_s,
        r.workers,
        r.results.display()
    );
    Ok(())
}

fn slurm(a: &SlurmArgs) -> Result<()> {
    let (s, design) = campaign_session(&a.design)?;
    let settings = CampaignSettings::new(&s.system, &s.record, s.backend.as_ref(), &design)?;
    // The options every array task repeats (the study and the FMUs are the job's copies).
    let mut forward: Vec<String> = Vec::new();
    let c = &a.design.common;
    for set in &c.study.units.sets {
        forward.extend(["--set".into(), set.clone()]);
    }
    let pairs = [
        ("--intensity", c.intensity.map(|x| x.to_string())),
        ("--tail", c.tail.map(|x| x.to_string())),
        ("--duration", c.duration.map(|x| x.to_string())),
        ("--samples", a.design.samples.map(|x| x.to_string())),
        ("--seed", a.design.seed.map(|x| x.to_string())),
    ];
    for (flag, v) in pairs {
        if let Some(v) = v {
            forward.extend([flag.into(), v]);
        }
    }
    if c.study.units.backend == BackendArg::Rust {
        forward.extend(["--backend".into(), "rust".into()]);
    }
    let job = srths::campaign::slurm::SlurmJob {
        study_file: c.study.study.clone(),
        fmu_dir: c.study.units.fmu_dir.clone(),
        ssp: c.system.clone(),
        system: &s.system,
        settings: &settings,
        forward,
        tasks: a.tasks,
        cpus_per_task: a.cpus_per_task,
        partition: a.partition.clone(),
        time: a.time.clone(),
        out: a.out.clone(),
    };
    let scripts = srths::campaign::slurm::write_job(&job)?;
    println!(
        "wrote {} and {}",
        scripts.array.display(),
        scripts.merge.display()
    );
    if a.submit {
        let ids = srths::campaign::slurm::submit(&a.out, &scripts)?;
        println!("{ids}");
    } else {
        println!(
            "submit with: srths campaign slurm ... --submit (or sbatch {} then sbatch --dependency=afterok:<array id> {})",
            scripts.array.display(),
            scripts.merge.display()
        );
    }
    Ok(())
}

fn merge(dir: &Path) -> Result<()> {
    let r = srths::campaign::merge::merge(dir)?;
    println!(
        "{} samples of {} shards merged: {} ok, {} failed; results in {}",
        r.samples,
        r.shards,
        r.n_ok,
        r.failed.len(),
        r.results.display()
    );
    for (s, reason) in &r.failed {
        println!("  sample {s} failed: {reason}");
    }
    Ok(())
}

fn check(a: &CheckArgs) -> Result<()> {
    let study = load_study(Some(&a.file), &a.units)?;
    let s = Session::open(study, backend_kind(a.units.backend))?;
    print!("{}", s.system.table());
    println!("\nstudy {} is valid", a.file.display());
    Ok(())
}

fn surrogate(a: &SurrogateCli) -> Result<()> {
    let setup = srths::campaign::surrogate::setup(&a.results)?;
    let args = srths_uq::SurrogateArgs {
        seed: a.seed.unwrap_or(setup.seed),
        train_fraction: a.train_fraction.unwrap_or(setup.train_fraction),
        density_samples: a.density_samples,
        density_grid: a.density_grid,
        sobol_samples: a.sobol_samples,
        bootstrap: a.bootstrap,
        figures: !a.no_figures,
        print: !a.quiet,
        reference_totals: setup.reference,
        caption: setup.caption,
        ..srths_uq::SurrogateArgs::new(a.results.clone(), a.out.clone(), setup.inputs, setup.qois)
    };
    srths_uq::surrogate_command(&args).map_err(|e| anyhow::anyhow!(e))?;
    Ok(())
}

fn main() {
    // FMU log messages (target srths::fmu) and the master's own: warnings and errors by default,
    // more with RUST_LOG (e.g. RUST_LOG=info).
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Run(a) => run(a),
        Command::Campaign(c) => match &c.command {
            None => campaign_cmd(&c.run),
            Some(CampaignCommand::Merge { dir }) => merge(dir),
            Some(CampaignCommand::Status { dir }) => {
                srths::campaign::merge::status(dir).map(|t| print!("{t}"))
            }
            Some(CampaignCommand::Slurm(a)) => slurm(a),
        },
        Command::Surrogate(a) => surrogate(a),
        Command::ExportSsp(a) => export_ssp(a),
        Command::Compare { reports } => srths_uq::compare_reports(reports)
            .map(|t| print!("{t}"))
            .map_err(|e| anyhow::anyhow!(e)),
        Command::Study {
            command: StudyCommand::Check(a),
        } => check(a),
    };
    if let Err(e) = result {
        eprintln!("srths: error: {e:#}");
        std::process::exit(1);
    }
}
