//! The QP layer: clarabel's solutions satisfy the KKT conditions, and the closed-form fast path
//! equals clarabel's solution whenever no constraint is active. Seeded random instances.

use fmu_controller::Controller;
use fmu_controller::ControllerParams;
use fmu_controller::qp::{ClarabelSolution, DenseQp};
use nalgebra::{DMatrix, DVector, Vector4};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Seed of every random instance in this file.
const SEED: u64 = 20_240_611;
const TOL: f64 = 1e-6;

fn inf(v: &DVector<f64>) -> f64 {
    v.amax()
}

/// Checks stationarity, primal and dual feasibility and complementarity, each scaled by the size
/// of the terms it balances; returns the four scaled residuals.
fn kkt(qp: &DenseQp, q: &DVector<f64>, b: &DVector<f64>, s: &ClarabelSolution) -> [f64; 4] {
    let (h, a) = (qp.hessian(), qp.constraints());
    let (x, z) = (&s.x, &s.z);
    let hx = h * x;
    let atz = a.transpose() * z;
    let ax = a * x;
    let stationarity = inf(&(&hx + q + &atz)) / 1f64.max(inf(&hx)).max(inf(q)).max(inf(&atz));
    let violation = (&ax - b).map(|v| v.max(0.0));
    let primal = inf(&violation) / 1f64.max(inf(b)).max(inf(&ax));
    let dual = (-z.min()).max(0.0) / 1f64.max(inf(z));
    let slack = b - &ax;
    let objective = 1f64.max(x.dot(&hx).abs()).max(q.dot(x).abs());
    let complementarity = z
        .iter()
        .zip(slack.iter())
        .map(|(zi, si)| (zi * si).abs())
        .fold(0.0, f64::max)
        / objective;
    [stationarity, primal, dual, complementarity]
}

/// Asserts the KKT conditions; returns the largest scaled residual.
fn assert_kkt(qp: &DenseQp, q: &DVector<f64>, b: &DVector<f64>, s: &ClarabelSolution) -> f64 {
    assert!(s.is_usable(), "status {:?}", s.status);
    let r = kkt(qp, q, b, s);
    assert!(r.iter().all(|&v| v <= TOL), "KKT residuals {r:?}");
    r.iter().copied().fold(0.0, f64::max)
}

/// Random strictly convex QPs, feasible by construction (b = A x0 + slack, slack >= 0 with some
/// exact zeros), with the unconstrained optimum pushed outside the feasible set.
#[test]
fn clarabel_satisfies_kkt_on_random_qps() {
    let mut rng = ChaCha8Rng::seed_from_u64(SEED);
    let (mut active_total, mut worst) = (0, 0.0f64);
    for _ in 0..30 {
        let (n, m) = (10, 40);
        let l = DMatrix::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0));
        let h = &l * l.transpose() + DMatrix::identity(n, n) * 0.1;
        let h = (&h + h.transpose()) * 0.5;
        let a = DMatrix::from_fn(m, n, |_, _| rng.random_range(-1.0..1.0));
        let x0 = DVector::from_fn(n, |_, _| rng.random_range(-1.0..1.0));
        let slack = DVector::from_fn(m, |_, _| {
            if rng.random_bool(0.2) {
                0.0
            } else {
                rng.random_range(0.0..2.0)
            }
        });
        let b = &a * &x0 + slack;
        let x_far = DVector::from_fn(n, |_, _| rng.random_range(-10.0..10.0));
        let q = -(&h * x_far);
        let qp = DenseQp::new(h, a).unwrap();
        let s = qp.solve_clarabel(&q, &b).unwrap();
        worst = worst.max(assert_kkt(&qp, &q, &b, &s));
        active_total += s.z.iter().filter(|&&z| z > 1e-6).count();
    }
    println!(
        "random QPs: largest scaled KKT residual {worst:.2e}, {active_total} active constraints"
    );
    assert!(
        active_total > 30,
        "instances too easy: {active_total} active constraints"
    );
}

/// The controller's own QP (nominal design) at random estimates and references, many of them
/// beyond the stroke and velocity limits.
#[test]
fn clarabel_satisfies_kkt_on_the_mpc_qp() {
    let controller = Controller::new(&ControllerParams::NOMINAL).unwrap();
    let mpc = controller.mpc();
    let mut rng = ChaCha8Rng::seed_from_u64(SEED + 1);
    let (mut constrained, mut worst) = (0, 0.0f64);
    for _ in 0..60 {
        let zeta = Vector4::new(
            rng.random_range(-240.0..240.0),
            rng.random_range(-95.0..95.0),
            rng.random_range(-5.0..5.0),
            rng.random_range(-250.0..250.0),
        );
        let r_hat = rng.random_range(-400.0..400.0);
        let q = mpc.linear_term(&zeta, r_hat);
        let b = mpc.bounds(&zeta);
        let s = mpc.qp().solve_clarabel(&q, &b).unwrap();
        worst = worst.max(assert_kkt(mpc.qp(), &q, &b, &s));
        if !mpc
            .qp()
            .satisfies_constraints(&mpc.qp().unconstrained_minimiser(&q), &b)
        {
            constrained += 1;
        }
    }
    println!("MPC QPs: largest scaled KKT residual {worst:.2e}, {constrained} of 60 constrained");
    assert!(
        constrained > 30,
        "only {constrained} instances had an active constraint"
    );
}

/// With no constraint active, the fast path (closed form) and clarabel agree to solver tolerance.
#[test]
fn fast_path_equals_clarabel_when_unconstrained() {
    let controller = Controller::new(&ControllerParams::NOMINAL).unwrap();
    let mpc = controller.mpc();
    let mut rng = ChaCha8Rng::seed_from_u64(SEED + 2);
    let (mut compared, mut worst) = (0, 0.0f64);
    while compared < 40 {
        let zeta = Vector4::new(
            rng.random_range(-5.0..5.0),
            rng.random_range(-50.0..50.0),
            rng.random_range(-0.5..0.5),
            rng.random_range(-5.0..5.0),
        );
        let r_hat = zeta[0] + rng.random_range(-1.0..1.0);
        let q = mpc.linear_term(&zeta, r_hat);
        let b = mpc.bounds(&zeta);
        let free = mpc.qp().unconstrained_minimiser(&q);
        if !mpc.qp().satisfies_constraints(&free, &b) {
            continue;
        }
        let s = mpc.qp().solve_clarabel(&q, &b).unwrap();
        assert!(s.is_usable(), "status {:?}", s.status);
        let diff = (&s.x - &free).amax();
        assert!(
            diff <= TOL * 1f64.max(free.amax()),
            "fast path {free} vs clarabel {} (difference {diff})",
            s.x
        );
        worst = worst.max(diff / 1f64.max(free.amax()));
        compared += 1;
    }
    println!("fast path vs clarabel: largest scaled difference {worst:.2e}");
}
