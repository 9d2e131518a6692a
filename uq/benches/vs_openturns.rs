//! Side-by-side benchmark against OpenTURNS 1.27 on identical data (160 training points of the
//! six-lognormal power product, 40 validation points): fit time of the sparse PCE and of the
//! Kriging (quadratic trend, ellipsoidal Matern 5/2, maximum likelihood), and the time to
//! evaluate 1e6 points, as ratios OpenTURNS / srths-uq.
//!
//! `cargo bench -p srths-uq --bench vs_openturns`. The OpenTURNS side runs
//! tests/uq/ot_reference.py with the pinned environment (`SRTHS_PYTHON`, else the python path
//! printed by scripts/venv).

use srths_uq::kriging::{
    Anisotropy, Kernel, Kriging, KrigingData, KrigingOptions, MaternFamily, log_likelihood,
};
use srths_uq::pce::{Pce, PceOptions};
use srths_uq::testfns::PowerProduct;
use srths_uq::validation::relative_error;
use std::path::PathBuf;
use std::process::Command;
use std::time::Instant;

fn python(root: &std::path::Path) -> Result<String, String> {
    if let Ok(p) = std::env::var("SRTHS_PYTHON") {
        return Ok(p);
    }
    let out = Command::new(root.join("scripts/venv"))
        .output()
        .map_err(|e| format!("cannot run scripts/venv: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "scripts/venv failed: {}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    Ok(String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// CPU seconds of this process (user + system, all threads), the clock Python's
/// `time.process_time` reads on the OpenTURNS side.
fn cpu_seconds() -> f64 {
    cpu_time::ProcessTime::now().as_duration().as_secs_f64()
}

/// Wall and CPU seconds of `f`.
fn timed<T>(f: impl FnOnce() -> T) -> (T, f64, f64) {
    let (c, t) = (cpu_seconds(), Instant::now());
    let v = f();
    (v, t.elapsed().as_secs_f64(), cpu_seconds() - c)
}

fn main() -> Result<(), String> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let f = PowerProduct::campaign_like();
    let x = f.inputs.sample_lhs(200, 2024);
    let y: Vec<f64> = x.iter().map(|r| f.eval(r)).collect();
    let (xt, yt, xv, yv) = (&x[..160], &y[..160], &x[160..], &y[160..]);
    let n_eval = 1_000_000;
    let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
    let prob = serde_json::json!({
        "inputs": f.inputs.marginals.iter().map(|m| serde_json::to_value(m.distribution).expect("json")).collect::<Vec<_>>(),
        "train_x": xt, "train_y": yt, "valid_x": xv, "valid_y": yv,
        "pce_degrees": [1, 2, 3, 4, 5, 6], "q_norm": 1.0, "kriging": true,
        "eval_points": n_eval, "eval_seed": 1,
    });
    let p_prob = dir.path().join("problem.json");
    let p_ot = dir.path().join("ot.json");
    std::fs::write(&p_prob, prob.to_string()).map_err(|e| e.to_string())?;

    // srths-uq side
    let threads = rayon::current_num_threads();
    let (pce, pce_fit, pce_fit_cpu) = timed(|| Pce::fit(&f.inputs, xt, yt, &PceOptions::default()));
    let pce = pce?;
    let pce_err = relative_error(yv, &pce.eval_many(xv));
    let kernel = Kernel {
        family: MaternFamily::Matern52,
        anisotropy: Anisotropy::Ellipsoidal,
    };
    let kopts = KrigingOptions {
        kernels: vec![kernel],
        ..KrigingOptions::default()
    };
    let (kr, kr_fit, kr_fit_cpu) = timed(|| Kriging::fit(xt, yt, &kopts));
    let kr = kr?;
    let kr_err = kr.validation_error(xv, yv);
    let big = f.inputs.sample_lhs(n_eval, 1);
    let (v, pce_eval, pce_eval_cpu) = timed(|| pce.eval_many(&big));
    let (w, kr_eval, kr_eval_cpu) = timed(|| kr.predict_mean_many(&big));
    let (dens, kde_wall, kde_cpu) = timed(|| srths_uq::kde::kde(&v, 512, None));
    let dens = dens?;
    std::hint::black_box((v, w, dens.pdf[0]));

    // OpenTURNS side, same data
    let py = python(&root)?;
    let status = Command::new(&py)
        .arg(root.join("tests/uq/ot_reference.py"))
        .arg(&p_prob)
        .arg(&p_ot)
        .status()
        .map_err(|e| format!("cannot run {py}: {e}"))?;
    if !status.success() {
        return Err("ot_reference.py failed".into());
    }
    let ot: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&p_ot).map_err(|e| e.to_string())?)
            .map_err(|e| e.to_string())?;
    let g = |v: &serde_json::Value| v.as_f64().unwrap_or(f64::NAN);
    let ot_pce_best = &ot["pce_best"];
    let ot_pce_all: f64 = ot["pce"]
        .as_array()
        .map(|a| a.iter().map(|c| g(&c["fit_seconds"])).sum())
        .unwrap_or(f64::NAN);
    let ot_pce_all_cpu: f64 = ot["pce"]
        .as_array()
        .map(|a| a.iter().map(|c| g(&c["fit_cpu_seconds"])).sum())
        .unwrap_or(f64::NAN);
    let ot_kr = &ot["kriging"];
    let theta_ot: Vec<f64> = ot_kr["theta"]
        .as_array()
        .map(|a| a.iter().map(g).collect())
        .unwrap_or_default();
    let data = KrigingData::new(xt, yt)?;
    let ll_at_ot = log_likelihood(&data, &kernel, &theta_ot, kopts.nugget).unwrap_or(f64::NAN);

    println!(
        "srths-uq vs OpenTURNS {} (160 training points, 6 lognormal inputs; {threads} threads)",
        ot["openturns"]
    );
    println!(
        "{:<36} {:>10} {:>10} {:>7}   {:>10} {:>10} {:>7}",
        "", "OT wall", "ours wall", "ratio", "OT CPU", "ours CPU", "ratio"
    );
    let row = |name: &str, a: f64, b: f64, c: f64, d: f64| {
        println!(
            "{name:<36} {a:>10.4} {b:>10.4} {:>7.1}   {c:>10.4} {d:>10.4} {:>7.1}",
            a / b,
            c / d
        )
    };
    row(
        "sparse PCE fit (s), OT best degree",
        g(&ot_pce_best["fit_seconds"]),
        pce_fit,
        g(&ot_pce_best["fit_cpu_seconds"]),
        pce_fit_cpu,
    );
    row(
        "sparse PCE fit (s), OT degrees 1-6",
        ot_pce_all,
        pce_fit,
        ot_pce_all_cpu,
        pce_fit_cpu,
    );
    row(
        "Kriging ML fit (s)",
        g(&ot_kr["fit_seconds"]),
        kr_fit,
        g(&ot_kr["fit_cpu_seconds"]),
        kr_fit_cpu,
    );
    row(
        "1e6 PCE evaluations (s)",
        g(&ot["pce_eval_seconds"]),
        pce_eval,
        g(&ot["pce_eval_cpu_seconds"]),
        pce_eval_cpu,
    );
    row(
        "1e6 Kriging predictions (s)",
        g(&ot_kr["eval_seconds"]),
        kr_eval,
        g(&ot_kr["eval_cpu_seconds"]),
        kr_eval_cpu,
    );
    println!(
        "KDE of the 1e6 PCE samples on 512 points (binned FFT, Silverman bandwidth {:.3e}): {kde_wall:.4} s wall, {kde_cpu:.2} s CPU",
        dens.bandwidth
    );
    println!(
        "(machine load average at the end: {})",
        std::fs::read_to_string("/proc/loadavg")
            .unwrap_or_default()
            .trim()
    );
    println!(
        "PCE validation error: OpenTURNS {:.3e} (best of degrees 1-6, degree {}), srths-uq {:.3e} (degree {}, q {})",
        g(&ot_pce_best["validation_error"]),
        ot_pce_best["degree"],
        pce_err,
        pce.degree,
        pce.q_norm
    );
    println!(
        "Kriging validation error: OpenTURNS {:.3e}, srths-uq {:.3e}; log-likelihood (srths-uq's function) at OT optimum {:.4}, at srths-uq's {:.4}",
        g(&ot_kr["validation_error"]),
        kr_err,
        ll_at_ot,
        kr.log_likelihood()
    );
    Ok(())
}
