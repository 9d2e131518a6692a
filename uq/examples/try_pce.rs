use srths_uq::pce::{Pce, PceOptions};
use srths_uq::testfns::*;
use std::time::Instant;
fn main() {
    let inp = ishigami_inputs();
    let x = inp.sample_lhs(200, 1);
    let y: Vec<f64> = x.iter().map(|r| ishigami(r, 7.0, 0.1)).collect();
    let t = Instant::now();
    let p = Pce::fit(&inp, &x, &y, &PceOptions::default()).unwrap();
    println!(
        "fit {:?} deg {} q {} terms {} loo {:e}",
        t.elapsed(),
        p.degree,
        p.q_norm,
        p.terms(),
        p.loo_corrected
    );
    let xv = inp.sample_lhs(10000, 99);
    let yv: Vec<f64> = xv.iter().map(|r| ishigami(r, 7.0, 0.1)).collect();
    let e = srths_uq::validation::relative_error(&yv, &p.eval_many(&xv));
    let s = p.sobol();
    println!(
        "val {e:e} total {:?} first {:?} exact {:?}",
        s.total,
        s.first,
        ishigami_indices(7.0, 0.1)
    );
    let pp = PowerProduct::campaign_like();
    let x = pp.inputs.sample_lhs(160, 1);
    let y: Vec<f64> = x.iter().map(|r| pp.eval(r)).collect();
    let t = Instant::now();
    let p = Pce::fit(&pp.inputs, &x, &y, &PceOptions::default()).unwrap();
    println!(
        "fit {:?} deg {} q {} terms {} loo {:e}",
        t.elapsed(),
        p.degree,
        p.q_norm,
        p.terms(),
        p.loo_corrected
    );
    let xv = pp.inputs.sample_lhs(10000, 99);
    let yv: Vec<f64> = xv.iter().map(|r| pp.eval(r)).collect();
    let e = srths_uq::validation::relative_error(&yv, &p.eval_many(&xv));
    let s = p.sobol();
    println!("val {e:e} total {:?} exact {:?}", s.total, pp.total());
    let t = Instant::now();
    let k = srths_uq::kriging::Kriging::fit(&x, &y, &Default::default()).unwrap();
    println!(
        "kriging fit {:?} {:?} theta {:?} ll {} cands {:?}",
        t.elapsed(),
        k.kernel,
        k.theta,
        k.log_likelihood,
        k.candidates
    );
    println!("kriging val {:e}", k.validation_error(&xv, &yv));
    let big = pp.inputs.sample_lhs(1_000_000, 5);
    let t = Instant::now();
    let v = p.eval_many(&big);
    println!("1e6 pce {:?} {}", t.elapsed(), v[0]);
    let t = Instant::now();
    let v = k.predict_mean_many(&big);
    println!("1e6 kriging {:?} {}", t.elapsed(), v[0]);
}
