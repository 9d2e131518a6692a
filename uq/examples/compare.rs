//! Fits srths-uq's sparse PCE and Kriging to a problem file written by the OpenTURNS
//! comparison (tests/uq/ot_reference.py format) and writes a result JSON:
//! `cargo run --release -p srths-uq --example compare -- problem.json result.json [ot_result.json]`.
//! With an OpenTURNS result, also evaluates srths-uq's log-likelihood at OpenTURNS' optimum.

use serde_json::{Value, json};
use srths_uq::input::{Distribution, Inputs};
use srths_uq::kriging::{
    Anisotropy, Kernel, Kriging, KrigingData, KrigingOptions, MaternFamily, log_likelihood,
};
use srths_uq::pce::{Pce, PceOptions};
use srths_uq::validation::relative_error;
use std::time::Instant;

fn rows(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .expect("array of rows")
        .iter()
        .map(|r| {
            r.as_array()
                .expect("row")
                .iter()
                .map(|x| x.as_f64().expect("number"))
                .collect()
        })
        .collect()
}

fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

fn main() -> Result<(), String> {
    let a: Vec<String> = std::env::args().skip(1).collect();
    if a.len() < 2 {
        return Err("usage: compare problem.json result.json [ot_result.json]".into());
    }
    let read = |p: &str| -> Result<Value, String> {
        serde_json::from_str(&std::fs::read_to_string(p).map_err(|e| format!("{p}: {e}"))?)
            .map_err(|e| format!("{p}: {e}"))
    };
    let prob = read(&a[0])?;
    let dists: Vec<Distribution> = prob["inputs"]
        .as_array()
        .expect("inputs")
        .iter()
        .map(|s| {
            let f = |k: &str| s[k].as_f64().expect("parameter");
            match s["kind"].as_str().expect("kind") {
                "lognormal" => Distribution::lognormal(f("mean"), f("std")),
                "normal" => Distribution::normal(f("mean"), f("std")),
                "uniform" => Distribution::uniform(f("lower"), f("upper")),
                k => Err(format!("unknown kind {k}")),
            }
        })
        .collect::<Result<_, _>>()?;
    let inputs = Inputs::from_distributions(&dists)?;
    let (x, y) = (rows(&prob["train_x"]), vector(&prob["train_y"]));
    let (xv, yv) = (rows(&prob["valid_x"]), vector(&prob["valid_y"]));

    let t = Instant::now();
    let pce = Pce::fit(&inputs, &x, &y, &PceOptions::default())?;
    let pce_secs = t.elapsed().as_secs_f64();
    let pce_err = relative_error(&yv, &pce.eval_many(&xv));

    let mut out = json!({
        "pce": {
            "fit_seconds": pce_secs, "validation_error": pce_err, "degree": pce.degree,
            "q_norm": pce.q_norm, "terms": pce.terms(), "loo_corrected": pce.loo_corrected,
            "total": pce.sobol().total, "first": pce.sobol().first,
        }
    });
    if prob["kriging"].as_bool().unwrap_or(true) {
        let kernel = Kernel {
            family: MaternFamily::Matern52,
            anisotropy: Anisotropy::Ellipsoidal,
        };
        let opts = KrigingOptions {
            kernels: vec![kernel],
            ..KrigingOptions::default()
        };
        let t = Instant::now();
        let kr = Kriging::fit(&x, &y, &opts)?;
        let kr_secs = t.elapsed().as_secs_f64();
        let mut k = json!({
            "fit_seconds": kr_secs,
            "validation_error": kr.validation_error(&xv, &yv),
            "theta": kr.theta(), "log_likelihood": kr.log_likelihood(), "loo": kr.loo(),
        });
        if let Some(p) = a.get(2) {
            let ot = read(p)?;
            let theta = vector(&ot["kriging"]["theta"]);
            let data = KrigingData::new(&x, &y)?;
            k["log_likelihood_at_ot_theta"] =
                json!(log_likelihood(&data, &kernel, &theta, opts.nugget));
        }
        let n_eval = prob["eval_points"].as_u64().unwrap_or(0) as usize;
        if n_eval > 0 {
            let big = inputs.sample_lhs(n_eval, 1);
            let t = Instant::now();
            let v = pce.eval_many(&big);
            out["pce"]["eval_seconds"] = json!(t.elapsed().as_secs_f64());
            let t = Instant::now();
            let w = kr.predict_mean_many(&big);
            k["eval_seconds"] = json!(t.elapsed().as_secs_f64());
            out["check"] = json!(v[0] + w[0]);
        }
        out["kriging"] = k;
    }
    std::fs::write(&a[1], serde_json::to_string_pretty(&out).expect("json"))
        .map_err(|e| format!("{}: {e}", a[1]))?;
    Ok(())
}
