//! The shipped studies (studies/*.toml): each one checks and runs, and each one shows the
//! physics it is written for. Every assertion is a physical or numerical truth (a transfer
//! function, a bound, a scaling law, an ordering), never a number copied from a run. A few
//! seconds of the record per run, through the FMUs: `bash scripts/build-fmus` first (or
//! `$SRTHS_FMU_DIR`).

use srths::fmu_backend::default_fmu_dir;
use srths::run::RunOutput;
use srths::study::Study;
use srths::{BackendKind, Session};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The folder of the shipped studies.
fn studies_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../studies")
}

/// The study file at `path` with `sets` applied (as `--set` does), opened through the FMUs.
fn open_path(path: &Path, sets: &[&str]) -> Session {
    let mut study = Study::read(path, &default_fmu_dir()).unwrap_or_else(|e| panic!("{e:#}"));
    study
        .apply_sets(&sets.iter().map(|s| s.to_string()).collect::<Vec<_>>())
        .unwrap();
    Session::open(study, BackendKind::Fmu).unwrap_or_else(|e| {
        panic!(
            "{}: {e:#}\n(these tests need the FMUs: run `bash scripts/build-fmus` first)",
            path.display()
        )
    })
}

/// The study `name` of studies/ (see [`open_path`]).
fn open(name: &str, sets: &[&str]) -> Session {
    open_path(&studies_dir().join(name), sets)
}

/// The study `name` of studies/ with `sets`, opened with the back end `kind`.
fn open_with(name: &str, sets: &[&str], kind: BackendKind) -> Session {
    let mut study = Study::read(&studies_dir().join(name), &default_fmu_dir())
        .unwrap_or_else(|e| panic!("{e:#}"));
    study
        .apply_sets(&sets.iter().map(|s| s.to_string()).collect::<Vec<_>>())
        .unwrap();
    Session::open(study, kind).unwrap_or_else(|e| panic!("{name}: {e:#}"))
}

fn run(s: &Session) -> RunOutput {
    s.nominal_run()
        .unwrap_or_else(|e| panic!("{}: {e:#}", s.system.study.source))
}

/// The QoI `column` of a run.
fn qoi(s: &Session, out: &RunOutput, column: &str) -> f64 {
    let i = s
        .system
        .qoi_index(column)
        .unwrap_or_else(|| panic!("{} has no QoI {column}", s.system.study.source));
    out.qois[i]
}

/// The value a Real parameter of a unit takes in the runs of `s`: the study's (or `--set`'s)
/// last assignment, else the FMU's start value from its model description.
fn parameter(s: &Session, unit: &str, var: &str) -> f64 {
    let set = s
        .system
        .study
        .units
        .iter()
        .find(|u| u.name == unit)
        .and_then(|u| u.parameters.iter().rev().find(|p| p.var == var))
        .and_then(|p| p.value.as_real());
    set.unwrap_or_else(|| {
        s.backend
            .model_description(unit)
            .unwrap()
            .variable(var)
            .unwrap()
            .real_start()
            .unwrap()
    })
}

fn peak(v: &[f64]) -> f64 {
    srths::qoi::peak_abs(v)
}

fn srths_cmd() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_srths"));
    c.env("SRTHS_FMU_DIR", default_fmu_dir());
    c
}

#[test]
fn every_shipped_study_checks_and_runs() {
    let mut files: Vec<PathBuf> = std::fs::read_dir(studies_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    let names: Vec<String> = files
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    for want in [
        "paper.toml",
        "ground-motion-fmu.toml",
        "ideal-tracking.toml",
        "intensity-vmax.toml",
        "weak-damper.toml",
    ] {
        assert!(names.iter().any(|n| n == want), "{want} missing: {names:?}");
    }
    for path in &files {
        // `srths study check FILE`, as a user runs it.
        let out = srths_cmd()
            .args(["study", "check"])
            .arg(path)
            .arg("--fmu-dir")
            .arg(default_fmu_dir())
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success() && stdout.contains("is valid"),
            "{}: {}{}",
            path.display(),
            stdout,
            String::from_utf8_lossy(&out.stderr)
        );
        // The same checks through the library, then 2 s of the record.
        let s = open_path(path, &["excitation.duration=2", "excitation.tail=0"]);
        let r = run(&s);
        assert!(
            r.simulated_s > 0.0 && r.simulated_s <= 2.0 + 1e-9,
            "{}: {} s simulated",
            path.display(),
            r.simulated_s
        );
        assert_eq!(r.qois.len(), s.system.study.qois.len());
        for (q, v) in s.system.study.qois.iter().zip(&r.qois) {
            assert!(v.is_finite(), "{}: QoI {} = {v}", path.display(), q.column);
        }
        if let Some(c) = &s.system.study.campaign {
            let d = srths::campaign::design::design(c);
            assert!(d.iter().flatten().all(|x| x.is_finite()));
        }
    }
}

/// The actuator of docs/model.md section 3, G(s) = B0 / (s^2 + A1 s + A0), from command to piston
/// displacement: the paper's numbers, not read from the FMU (this is what it must implement).
const B0: f64 = 3060.0;
const A1: f64 = 267.0;
const A0: f64 = 3060.0;

/// RK4's amplification of y' = lambda y over one step, R(z) = sum_{j<=4} z^j / j!, z = lambda h.
fn rk4_amplification(z: f64) -> f64 {
    1.0 + z * (1.0 + z / 2.0 * (1.0 + z / 3.0 * (1.0 + z / 4.0)))
}

#[test]
fn ideal_tracking_piston_is_the_command_filtered_by_the_actuator() {
    // 5 s of the record (its strong part) and 0.5 s of tail.
    let s = open(
        "ideal-tracking.toml",
        &["excitation.duration=5", "excitation.tail=0.5"],
    );
    let h = s.system.study.step;
    let out = run(&s);
    let u = out.series.column("u_m").unwrap();
    let xm = out.series.column("x_m_m").unwrap();
    let vm = out.series.column("v_m_m_s").unwrap();
    let n = u.len();
    assert_eq!(u, out.series.column("x1_m").unwrap(), "the command is x1");
    let (peak_u, peak_xm, peak_vm) = (peak(u), peak(xm), peak(vm));
    assert!(peak_xm > 1e-4, "the piston barely moves: {peak_xm} m");

    // G in partial fractions: G(s) = r / (s - l_slow) - r / (s - l_fast), both poles real
    // (-12 and -255 rad/s: 12 x 255 = 3060, 12 + 255 = 267), r = B0 / (l_slow - l_fast). Each mode q_i' = l_i q_i + u
    // from rest; x_m = r (q_slow - q_fast) and x_m' = r (l_slow q_slow - l_fast q_fast).
    let l_fast = -0.5 * A1 - (0.25 * A1 * A1 - A0).sqrt();
    let l_slow = A0 / l_fast; // Vieta: no cancellation
    let lambda = [l_slow, l_fast];
    let r = B0 / (l_slow - l_fast);
    // The exact zero-order-hold discretisation of each mode over h: q <- e q + phi u.
    let e = lambda.map(|l| (l * h).exp());
    let phi = lambda.map(|l| (l * h).exp_m1() / l);

    // The Jacobi coupling reads x1 at t_k, sets it as the damper's command and steps the damper
    // from t_k to t_k + h with it held: the piston recorded at t_k has seen the commands of
    // t_0 .. t_{k-1} only (x_m(0) = 0 from rest). `replay(true)` follows that convention;
    // `replay(false)` the one without the one-step delay (x_m(t_k) already driven by u(t_k)).
    let replay = |delayed: bool| {
        let mut q = [0.0f64; 2];
        let mut peak_q = [0.0f64; 2];
        let (mut x, mut v) = (Vec::with_capacity(n), Vec::with_capacity(n));
        let hold = |q: &mut [f64; 2], uk: f64| {
            for i in 0..2 {
                q[i] = e[i] * q[i] + phi[i] * uk;
            }
        };
        for &uk in u {
            if !delayed {
                hold(&mut q, uk);
            }
            x.push(r * (q[0] - q[1]));
            v.push(r * (lambda[0] * q[0] - lambda[1] * q[1]));
            for i in 0..2 {
                peak_q[i] = peak_q[i].max(q[i].abs());
            }
            if delayed {
                hold(&mut q, uk);
            }
        }
        (x, v, peak_q)
    };
    let max_diff = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
    };
    let (x_exact, v_exact, peak_q) = replay(true);
    let (x_early, _, _) = replay(false);
    let (err_x, err_v) = (max_diff(xm, &x_exact), max_diff(vm, &v_exact));

    // The tolerance, from RK4's truncation error at h = 1/4096 s. For a linear mode with the
    // input held over the step, RK4 is exactly q <- R q + g u with R = R(l h) the 4th-order
    // Taylor polynomial of e = exp(l h) and g = h (1 + z/2 + z^2/6 + z^3/24) that of phi (RK4 is
    // invariant under the linear change to modal coordinates, and the Dahl state does not feed
    // back into the actuator). The two discrete impulse responses differ by
    // d_j = g R^j - phi e^j, so over any command history |x_m,RK4 - x_m,exact| <=
    // |r| sum_i sum_j |d_ij| max|u| (and with weights |l_i| for x_m'). The fast mode's term
    // dominates: (l h)^5 / 120 = -7.8e-9 per step, 4.8e-9 max|u| in all; the slow mode's is
    // 5e-13 max|u|. Rounding on top: a few ulps per step in the FMU's RK4 and in this
    // replay, remembered over the slow mode's 1 / (12 h) = 340 steps, of the modal terms
    // r q_i that are combined: 1e-12 of their peaks is ample (340 x 4 x 1.1e-16 = 1.5e-13).
    let mut ell1 = [0.0f64; 2];
    for i in 0..2 {
        let z = lambda[i] * h;
        let big_r = rk4_amplification(z);
        let g = h * (1.0 + z / 2.0 * (1.0 + z / 3.0 * (1.0 + z / 4.0)));
        let (mut rk, mut ex) = (g, phi[i]);
        for _ in 0..n {
            ell1[i] += (rk - ex).abs();
            rk *= big_r;
            ex *= e[i];
        }
    }
    let rounding = |w: [f64; 2]| 1e-12 * r.abs() * (w[0] * peak_q[0] + w[1] * peak_q[1]);
    let tol_x = r.abs() * (ell1[0] + ell1[1]) * peak_u + rounding([1.0, 1.0]);
    let lam_abs = lambda.map(f64::abs);
    let tol_v =
        r.abs() * (lam_abs[0] * ell1[0] + lam_abs[1] * ell1[1]) * peak_u + rounding(lam_abs);
    eprintln!(
        "ideal tracking: peak u {peak_u:.4e} m, peak x_m {peak_xm:.4e} m, peak v_m {peak_vm:.4e} m/s; \
         max |x_m - G u| {err_x:.3e} m (tolerance {tol_x:.3e}, {:.2e} of peak x_m), \
         max |v_m - s G u| {err_v:.3e} m/s (tolerance {tol_v:.3e}); without the one-step delay {:.3e} m",
        tol_x / peak_xm,
        max_diff(xm, &x_early)
    );
    assert!(
        tol_x < 1e-7 * peak_xm,
        "the RK4 bound {tol_x:e} m is not small against the peak {peak_xm:e} m"
    );
    assert!(
        err_x <= tol_x,
        "x_m differs from G u by {err_x:e} m, more than RK4's {tol_x:e} m"
    );
    assert!(
        err_v <= tol_v,
        "v_m differs from s G u by {err_v:e} m/s, more than RK4's {tol_v:e} m/s"
    );
    // The comparison tells the conventions apart: without the delay it is far off.
    assert!(max_diff(xm, &x_early) > 1e3 * tol_x);
}

#[test]
fn passive_damper_at_zero_volts_obeys_the_dahl_bound() {
    let s = open(
        "ideal-tracking.toml",
        &[
            "damper.V_max=0",
            "excitation.duration=5",
            "excitation.tail=0.5",
        ],
    );
    assert_eq!(
        (
            parameter(&s, "damper", "V_min"),
            parameter(&s, "damper", "V_max")
        ),
        (0.0, 0.0)
    );
    // At 0 V the viscous + Dahl model is f = k_xa v_m + k_wa w, w' = rho (v_m - |v_m| w),
    // w(0) = 0, whose flow keeps |w| <= 1: |f| <= k_xa |v_m| + k_wa.
    let (k_xa, k_wa, rho) = (
        parameter(&s, "damper", "k_xa"),
        parameter(&s, "damper", "k_wa"),
        parameter(&s, "damper", "rho"),
    );
    let out = run(&s);
    let col = |c: &str| out.series.column(c).unwrap();
    let (f, v, w, x, volt) = (
        col("f_N"),
        col("v_m_m_s"),
        col("w"),
        col("x_m_m"),
        col("voltage_V"),
    );
    assert!(volt.iter().all(|&u| u == 0.0), "a voltage other than 0 V");
    assert_eq!(w[0], 0.0);
    let mut best_ratio = 0.0f64;
    for k in 0..f.len() {
        let bound = k_xa * v[k].abs() + k_wa;
        // Two roundings in the FMU's f = k_xa v + k_wa w.
        assert!(
            f[k].abs() <= bound * (1.0 + 4.0 * f64::EPSILON),
            "sample {k}: |f| = {} N exceeds k_xa |v_m| + k_wa = {bound} N",
            f[k].abs()
        );
        assert!(w[k].abs() <= 1.0, "sample {k}: |w| = {}", w[k].abs());
        best_ratio = best_ratio.max(f[k].abs() / bound);
    }
    // The bound is reached: along a stroke in one direction (v_m of one sign) the Dahl flow
    // gives dw/dx_m = rho (1 - w) (for v_m > 0; alike for v_m < 0), so from any w >= -1 at its
    // start w >= 1 - 2 exp(-rho dx) after a travel dx, and there |f| / bound >= w. The
    // longest stroke of the run sets the ratio that must be reached somewhere.
    let sign = |a: f64| (a > 0.0) as i8 - (a < 0.0) as i8;
    let (mut start, mut stroke) = (0usize, 0.0f64);
    for k in 1..x.len() {
        if sign(v[k]) == 0 || sign(v[k]) != sign(v[start]) {
            start = k;
        } else {
            stroke = stroke.max((x[k] - x[start]).abs());
        }
    }
    let reached = 1.0 - 2.0 * (-rho * stroke).exp();
    eprintln!(
        "passive damper: max |f| / (k_xa |v_m| + k_wa) = {best_ratio:.9}, longest stroke \
         {stroke:.4e} m = {:.1} / rho, so at least {reached:.9}",
        rho * stroke
    );
    assert!(
        reached > 0.99,
        "the run is too short to saturate the Dahl element"
    );
    assert!(
        best_ratio >= reached - 1e-9,
        "max |f| / bound = {best_ratio}, below the Dahl flow's {reached}"
    );
}

#[test]
fn intensity_scales_the_ground_motion_and_each_sample_runs_its_own() {
    // Two nominal runs, 2 s of the record each.
    let at = |i: &str| {
        let set = format!("excitation.intensity={i}");
        let s = open(
            "intensity-vmax.toml",
            &["excitation.duration=2", "excitation.tail=0.5", &set],
        );
        let out = run(&s);
        let a = out.series.column("a_g_m_s2").unwrap().to_vec();
        (
            qoi(&s, &out, "qoi_peak_abs_a_g"),
            qoi(&s, &out, "qoi_mean_abs_x1"),
            a,
        )
    };
    let (peak2, x2, a2) = at("0.2");
    let (peak4, x4, a4) = at("0.4");
    // 0.4 = 2 x 0.2 exactly in binary, and scaling by 2 commutes with the linear interpolation
    // of the record: the ground motion doubles sample by sample, to one rounding at most.
    assert!(peak2 > 0.0);
    for (k, (p, q)) in a2.iter().zip(&a4).enumerate() {
        assert!(
            (q - 2.0 * p).abs() <= q.abs() * f64::EPSILON,
            "sample {k}: {q} vs 2 x {p}"
        );
    }
    assert!(
        (peak4 - 2.0 * peak2).abs() <= peak4 * f64::EPSILON,
        "peak |a_g| {peak4} vs 2 x {peak2}"
    );
    assert!(
        x4 > x2,
        "mean |x1| {x4} m at 0.4 is not above {x2} m at 0.2"
    );
    eprintln!(
        "intensity: peak |a_g| {peak2} -> {peak4} m/s2 (ratio {}), mean |x1| {x2:.4e} -> {x4:.4e} m",
        peak4 / peak2
    );

    // A 5-sample campaign, as a user runs it.
    let dir = tempfile::tempdir().unwrap();
    let file = studies_dir().join("intensity-vmax.toml");
    let n = 5;
    let status = srths_cmd()
        .arg("campaign")
        .arg("--study")
        .arg(&file)
        .args([
            "--samples",
            &n.to_string(),
            "--duration",
            "2",
            "--tail",
            "0",
        ])
        .arg("--out")
        .arg(dir.path())
        .arg("--fmu-dir")
        .arg(default_fmu_dir())
        .arg("--quiet")
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let mut study = Study::read(&file, &default_fmu_dir()).unwrap();
    let c = study.campaign.as_mut().unwrap();
    c.samples = n;
    let design = srths::campaign::design::design(c);
    let j = c
        .inputs
        .iter()
        .position(|i| i.target.to_string() == "excitation.intensity")
        .unwrap();
    let mut reader = csv::Reader::from_path(dir.path().join("results.csv")).unwrap();
    let header = reader.headers().unwrap().clone();
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (ci, cp, cs) = (
        column("intensity"),
        column("qoi_peak_abs_a_g"),
        column("status"),
    );
    let rows: Vec<csv::StringRecord> = reader.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), n);
    let mut per_unit = Vec::new();
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(&row[cs], "ok", "{row:?}");
        let intensity: f64 = row[ci].parse().unwrap();
        assert_eq!(
            intensity, design[k][j],
            "sample {k}: not the design's intensity"
        );
        let p: f64 = row[cp].parse().unwrap();
        per_unit.push(p / intensity);
    }
    // The samples' intensities differ (one per LHS stratum) ...
    for a in 0..n {
        for b in 0..a {
            assert!(design[a][j] != design[b][j]);
        }
    }
    // ... and peak |a_g| / intensity is the record's own peak in every sample (the same 2 s of
    // it, as the nominal run at 0.4 shows): each sample was driven with its own intensity.
    let record_peak = peak4 / 0.4;
    for (k, q) in per_unit.iter().enumerate() {
        assert!(
            (q / record_peak - 1.0).abs() < 1e-12,
            "sample {k}: peak |a_g| / intensity = {q}, the record's peak is {record_peak}"
        );
    }
    eprintln!(
        "intensity campaign: intensities {:?}, peak |a_g| / intensity {per_unit:?}",
        design.iter().map(|r| r[j]).collect::<Vec<_>>()
    );
}

#[test]
fn weak_damper_reading_generates_a_far_smaller_force() {
    // The same 3 s of the record (and 0.5 s of tail) through the paper's study and through its
    // weak-damper reading (k_xa, k_xb and rho 100 times smaller).
    let sets = ["excitation.duration=3", "excitation.tail=0.5"];
    let (paper, weak) = (open("paper.toml", &sets), open("weak-damper.toml", &sets));
    for var in ["k_xa", "k_xb", "rho"] {
        let (p, w) = (
            parameter(&paper, "damper", var),
            parameter(&weak, "damper", var),
        );
        assert!(
            (p / w / 100.0 - 1.0).abs() < 1e-12,
            "{var}: {p} vs {w} is not the cm / m factor 100"
        );
    }
    let (po, wo) = (run(&paper), run(&weak));
    assert_eq!(
        po.series.column("a_g_m_s2").unwrap(),
        wo.series.column("a_g_m_s2").unwrap(),
        "not the same ground motion"
    );
    let (fp, fw) = (
        qoi(&paper, &po, "qoi_mean_abs_f"),
        qoi(&weak, &wo, "qoi_mean_abs_f"),
    );
    let (jp, jw) = (qoi(&paper, &po, "J2"), qoi(&weak, &wo, "J2"));
    eprintln!(
        "weak damper: mean |f| {fp:.4} N (SI) vs {fw:.4} N (per m), ratio {:.1}; J2 {jp:.4} % vs {jw:.4} %",
        fp / fw
    );
    assert!(fw > 0.0);
    assert!(
        fp / fw > 10.0,
        "mean |f| {fp} N vs {fw} N: not a 100 times weaker damper"
    );
    assert!(jw < jp, "J2 {jw} % (weak) is not below {jp} % (SI)");
}

/// The ground motion as an FMU (studies/ground-motion-fmu.toml) gives the run of the master's
/// own excitation (studies/paper.toml) bit for bit: every recorded signal, a_g included, and every
/// QoI, through the FMUs and in-process, over 5 s of the record and a 2 s zero tail.
#[test]
fn the_ground_motion_fmu_gives_the_masters_run_bit_for_bit() {
    let cut = ["excitation.duration=5", "excitation.tail=2"];
    let fmu_cut = [
        cut[0],
        cut[1],
        "ground_motion.duration=5",
        "ground_motion.tail=2",
    ];
    for kind in [BackendKind::Fmu, BackendKind::Rust] {
        let master = open_with("paper.toml", &cut, kind);
        let fmu = open_with("ground-motion-fmu.toml", &fmu_cut, kind);
        assert!(fmu.system.units.iter().any(|u| u == "ground_motion"));
        let (a, b) = (run(&master), run(&fmu));
        assert_eq!(a.series.names, b.series.names);
        assert_eq!(a.series.time.len(), 5 * 4096 + 2 * 4096 + 1);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a.series.time), bits(&b.series.time));
        for (name, (x, y)) in a
            .series
            .names
            .iter()
            .zip(a.series.columns.iter().zip(&b.series.columns))
        {
            assert!(peak(x) > 0.0, "{kind:?}: {name} is all zeros");
            assert!(bits(x) == bits(y), "{kind:?}: {name} differs");
        }
        assert_eq!(bits(&a.qois), bits(&b.qois), "{kind:?}: QoIs");
    }
}
