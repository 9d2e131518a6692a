use srths_uq::pce::{Pce, PceOptions};
use srths_uq::testfns::*;
use std::time::Instant;
fn cpu() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap();
    let f: Vec<&str> = s.rsplit(')').next().unwrap().split_whitespace().collect();
    (f[11].parse::<f64>().unwrap() + f[12].parse::<f64>().unwrap()) / 100.0
}
fn main() {
    let pp = PowerProduct::campaign_like();
    let x = pp.inputs.sample_lhs(160, 1);
    let y: Vec<f64> = x.iter().map(|r| pp.eval(r)).collect();
    let (c, t) = (cpu(), Instant::now());
    let p = Pce::fit(&pp.inputs, &x, &y, &PceOptions::default()).unwrap();
    println!("pce fit wall {:?} cpu {:.3}", t.elapsed(), cpu() - c);
    let mut o = srths_uq::kriging::KrigingOptions::default();
    o.kernels.truncate(1);
    let (c, t) = (cpu(), Instant::now());
    let k = srths_uq::kriging::Kriging::fit(&x, &y, &o).unwrap();
    println!(
        "kriging fit wall {:?} cpu {:.3} ll {}",
        t.elapsed(),
        cpu() - c,
        k.log_likelihood
    );
    let big = pp.inputs.sample_lhs(200_000, 5);
    let (c, t) = (cpu(), Instant::now());
    let v = p.eval_many(&big);
    println!(
        "2e5 pce wall {:?} cpu {:.3} {}",
        t.elapsed(),
        cpu() - c,
        v[0]
    );
    let (c, t) = (cpu(), Instant::now());
    let v = k.predict_mean_many(&big);
    println!(
        "2e5 kriging wall {:?} cpu {:.3} {}",
        t.elapsed(),
        cpu() - c,
        v[0]
    );
    let d = srths_uq::kriging::KrigingData::new(&x, &y).unwrap();
    let (c, t) = (cpu(), Instant::now());
    let mut s = 0.0;
    for _ in 0..100 {
        s += srths_uq::kriging::log_likelihood(&d, &k.kernel, &k.theta, 1e-10).unwrap();
    }
    println!("100 ll wall {:?} cpu {:.3} {}", t.elapsed(), cpu() - c, s);
}
