//! The active-set QP solver against clarabel on the controller's own QP (H and A of the MPC built
//! from `ControllerParams::NOMINAL`): more than 16,000 constrained instances, random ones (q and b
//! from estimates and references drawn over realistic and extreme ranges, including infeasible
//! ones) and saturated ones taken from closed-loop runs (the 50 mm 2 Hz benchmark and others).
//!
//! On every instance the active-set method and clarabel must agree on feasibility; on every
//! feasible one the active-set solution must satisfy the KKT conditions at [`KKT_TOL`] (each
//! residual scaled by the size of the terms it balances, so that it reads as a relative rounding
//! level; eps = 2.2e-16) and its objective must equal clarabel's within [`OBJECTIVE_TOL`]
//! relative to the size of the objective's terms |1/2 x'Hx| + |q'x|, and lie within that of
//! clarabel's dual bound g(z_clarabel) <= f* (weak duality: a certificate from clarabel's
//! multipliers alone). Both tolerances are the specification's 1e-9; the measured worst values are
//! far below (printed: KKT residuals and duality gaps of the active-set solutions at 1e-15, the
//! objective difference at 1e-10).
//!
//! The reference is clarabel at high accuracy ([`reference_settings`]). Clarabel as the controller
//! runs it (the fallback: tolerances 1e-8, iterative refinement off) is solved too and its
//! agreement printed, but it is less accurate than the active-set method and than a 1e-9
//! comparison needs: its objective differs from the active set's by up to 7e-8 of the objective's
//! terms, its plans by up to 3e-3 relative along the Hessian's weak directions, its own duality
//! gap reaches 1e-8 relative (1e-4 on small instances, where its absolute gap tolerance 1e-8
//! dominates) and its primal infeasibility 3e-6; its objective is mostly the lower one because it
//! buys cost with that infeasibility (the identity f(x) - f* = z*'(b - A x) + 1/2 |x - x*|_H^2,
//! checked at the reference's x, explains every difference to 1e-15). On references of up to
//! 100 m (the "huge-reference" class) it reports `DualInfeasible`, impossible for a strictly convex
//! QP, on 328 of 500 instances (printed; the reference, with refinement, solves them all).

mod common;

use clarabel::solver::{DefaultSettings, DefaultSettingsBuilder, SolverStatus};
use common::{closed_loop, sine};
use fmu_controller::qp::{ActiveSetStatus, DenseQp, QpWorkspace};
use fmu_controller::{ConstrainedSolver, Controller, ControllerParams};
use fmu_damper::actuator::{Actuator, ActuatorModel};
use nalgebra::{DVector, Vector4};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Seed of every random instance in this file.
const SEED: u64 = 20_251_207;
/// Scaled KKT residuals allowed of the active-set solution (the specification's; measured 1e-15).
const KKT_TOL: f64 = 1e-9;
/// Relative objective difference allowed between the active-set method and the clarabel reference,
/// and between the active set's objective and the reference's dual bound (the specification's).
const OBJECTIVE_TOL: f64 = 1e-9;

/// Clarabel at high accuracy, the reference: gap tolerances 1e-14 absolute and 1e-13 relative,
/// feasibility 1e-13, KKT ratio 1e-10, iterative refinement on (its default), equilibration off
/// (with it on, clarabel stalls with `InsufficientProgress` on most of these instances at such
/// tolerances), static regularisation 1e-12 instead of 1e-8 (with 1e-8 it stops at
/// `AlmostSolved`, objective off by up to 3e-9, on the QPs of a plan held at the stroke limit,
/// where ten constraints are active with multipliers near 1e6), up to 200 iterations.
fn reference_settings() -> DefaultSettings<f64> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(200)
        .static_regularization_constant(1e-12)
        .tol_gap_abs(1e-14)
        .tol_gap_rel(1e-13)
        .tol_feas(1e-13)
        .tol_ktratio(1e-10)
        .equilibrate_enable(false)
        .build()
        .unwrap()
}

/// The size of the terms of the Lagrangian at (x, z): |1/2 x^T H x| + |q^T x| + sum_i z_i
/// (|b_i| + |a_i^T x|), the level at which the rounding of the complementarity and the duality gap
/// lives (multipliers reach 1e5 times the objective here).
fn lagrangian_scale(qp: &DenseQp, q: &[f64], b: &[f64], x: &[f64], z: &[f64]) -> f64 {
    let xv = DVector::from_column_slice(x);
    let ax = qp.constraints() * &xv;
    let terms: f64 = (0..b.len())
        .map(|i| z[i] * (b[i].abs() + ax[i].abs()))
        .sum();
    objective_scale(qp, q, x) + terms
}

/// The size of the objective's terms, |1/2 x^T H x| + |q^T x|.
fn objective_scale(qp: &DenseQp, q: &[f64], x: &[f64]) -> f64 {
    let xv = DVector::from_column_slice(x);
    let qv = DVector::from_column_slice(q);
    (0.5 * xv.dot(&(qp.hessian() * &xv))).abs() + qv.dot(&xv).abs()
}

/// Scaled KKT residuals [stationarity, primal feasibility, dual feasibility, complementarity] of
/// (x, z) for q and b, each scaled by the size of the terms it balances, so that they read as
/// relative rounding levels (eps = 2.2e-16): stationarity |H x + q + A^T z| by the largest of
/// |H x|, |q|, |A^T z|; the violation of row i by |b_i| + |a_i| |x|; a negative multiplier by the
/// largest one; max_i |z_i (b_i - a_i^T x)| by the Lagrangian's terms ([`lagrangian_scale`]).
fn kkt(qp: &DenseQp, q: &[f64], b: &[f64], x: &[f64], z: &[f64]) -> [f64; 4] {
    let tiny = f64::MIN_POSITIVE;
    let (h, a) = (qp.hessian(), qp.constraints());
    let scale = lagrangian_scale(qp, q, b, x, z).max(tiny);
    let (x, z, q, b) = (
        DVector::from_column_slice(x),
        DVector::from_column_slice(z),
        DVector::from_column_slice(q),
        DVector::from_column_slice(b),
    );
    let hx = h * &x;
    let atz = a.transpose() * &z;
    let ax = a * &x;
    let stationarity = (&hx + &q + &atz).amax() / hx.amax().max(q.amax()).max(atz.amax()).max(tiny);
    let x_norm = x.norm();
    let primal = (0..b.len())
        .map(|i| (ax[i] - b[i]).max(0.0) / (b[i].abs() + a.row(i).norm() * x_norm).max(tiny))
        .fold(0.0, f64::max);
    let dual = (-z.min()).max(0.0) / z.amax().max(tiny);
    let complementarity = (0..b.len())
        .map(|i| (z[i] * (b[i] - ax[i])).abs())
        .fold(0.0, f64::max)
        / scale;
    [stationarity, primal, dual, complementarity]
}

/// The Lagrange dual function g(z) = min_x L(x, z) = -1/2 (q + A^T z)^T H^-1 (q + A^T z) - b^T z:
/// by weak duality g(z) <= f* for every z >= 0, whatever the primal point it came with.
fn dual_value(qp: &DenseQp, q: &[f64], b: &[f64], z: &[f64]) -> f64 {
    let (qv, bv, zv) = (
        DVector::from_column_slice(q),
        DVector::from_column_slice(b),
        DVector::from_column_slice(z),
    );
    let g_lin = &qv + qp.constraints().transpose() * &zv;
    let w = qp.unconstrained_minimiser(&g_lin);
    0.5 * g_lin.dot(&w) - bv.dot(&zv)
}

/// The duality gap f(x) - g(z) of a primal-dual pair relative to the Lagrangian's terms. For x
/// feasible and z >= 0 it bounds f(x) - f* from above (and is never negative up to rounding).
fn relative_gap(qp: &DenseQp, q: &[f64], b: &[f64], x: &[f64], z: &[f64]) -> f64 {
    (qp.objective(q, x) - dual_value(qp, q, b, z))
        / lagrangian_scale(qp, q, b, x, z).max(f64::MIN_POSITIVE)
}

/// Accuracy of one solver over a set of instances.
#[derive(Debug, Default)]
struct Accuracy {
    /// Worst scaled KKT residuals (stationarity, primal, dual, complementarity).
    kkt: [f64; 4],
    /// Worst |relative duality gap|.
    gap: f64,
    /// Worst |f - f_as| / (|1/2 x'Hx| + |q'x|) against the active set.
    objective: f64,
    /// Instances where this solver's objective is below the active set's.
    lower: usize,
    /// Worst |x - x_as|_inf / |x_as|_inf.
    solution: f64,
}

impl Accuracy {
    fn absorb(&mut self, other: &Accuracy) {
        for i in 0..4 {
            self.kkt[i] = self.kkt[i].max(other.kkt[i]);
        }
        self.gap = self.gap.max(other.gap);
        self.objective = self.objective.max(other.objective);
        self.lower += other.lower;
        self.solution = self.solution.max(other.solution);
    }

    fn line(&self) -> String {
        format!(
            "KKT {:.1e} {:.1e} {:.1e} {:.1e}, gap {:.1e}, objective vs active set {:.1e} (lower in \
             {}), solution vs active set {:.1e}",
            self.kkt[0],
            self.kkt[1],
            self.kkt[2],
            self.kkt[3],
            self.gap,
            self.objective,
            self.lower,
            self.solution
        )
    }
}

/// Results over a set of instances.
#[derive(Debug, Default)]
struct Tally {
    /// Feasible instances with at least one active constraint.
    constrained: usize,
    /// Instances whose unconstrained minimiser is feasible.
    unconstrained: usize,
    /// Instances the active-set method and the reference both find infeasible.
    infeasible: usize,
    /// Constrained instances where the active-set method dropped a constraint on the way.
    with_drops: usize,
    max_iterations: usize,
    max_active: usize,
    active_set: Accuracy,
    reference: Accuracy,
    /// Clarabel as the controller runs it, where it reports `Solved`.
    production: Accuracy,
    /// Statuses other than `Solved` of clarabel as the controller runs it, on instances the
    /// active-set method and the reference solve.
    production_not_solved: std::collections::BTreeMap<String, usize>,
    /// Instances where the reference reached only `AlmostSolved`, and the worst relative objective
    /// difference there.
    reference_almost: usize,
    reference_almost_objective: f64,
    /// Worst and least (f(x_as) - g(z_ref)) / (|1/2 x'Hx| + |q'x|): the active set's objective
    /// against clarabel's dual bound on the optimum.
    certified: f64,
    certified_least: f64,
    /// Worst relative residual of the identity f(x) - f(x_as) = z_as^T (b - A x) +
    /// 1/2 |x - x_as|_H^2 at the reference's x (it explains an objective difference by the
    /// reference's constraint violation times the multipliers).
    explained: f64,
    failures: Vec<String>,
}

impl Tally {
    fn absorb(&mut self, other: Tally) {
        self.constrained += other.constrained;
        self.unconstrained += other.unconstrained;
        self.infeasible += other.infeasible;
        self.with_drops += other.with_drops;
        self.max_iterations = self.max_iterations.max(other.max_iterations);
        self.max_active = self.max_active.max(other.max_active);
        self.active_set.absorb(&other.active_set);
        self.reference.absorb(&other.reference);
        self.production.absorb(&other.production);
        for (k, v) in other.production_not_solved {
            *self.production_not_solved.entry(k).or_default() += v;
        }
        self.reference_almost += other.reference_almost;
        self.reference_almost_objective = self
            .reference_almost_objective
            .max(other.reference_almost_objective);
        self.certified = self.certified.max(other.certified);
        self.certified_least = self.certified_least.min(other.certified_least);
        self.explained = self.explained.max(other.explained);
        self.failures.extend(other.failures);
    }

    fn report(&self, name: &str) {
        println!(
            "{name}: {} constrained, {} unconstrained, {} infeasible; drops in {}, at most {} \
             iterations and {} active constraints\n  active set:          {}\n  \
             clarabel reference:  {} (where Solved); AlmostSolved in {}, objective vs active set \
             there {:.1e}\n  active set objective - reference dual bound: {:.1e} .. {:.1e}, \
             objective differences explained by the reference's violation to {:.1e}\n  \
             clarabel production: {}; not Solved: {:?}",
            self.constrained,
            self.unconstrained,
            self.infeasible,
            self.with_drops,
            self.max_iterations,
            self.max_active,
            self.active_set.line(),
            self.reference.line(),
            self.reference_almost,
            self.reference_almost_objective,
            self.certified_least,
            self.certified,
            self.explained,
            self.production.line(),
            self.production_not_solved
        );
    }

    fn assert_clean(&self) {
        assert!(
            self.failures.is_empty(),
            "{} disagreements, e.g. {:?}",
            self.failures.len(),
            &self.failures[..self.failures.len().min(10)]
        );
    }
}

/// Records the accuracy of (x, z) and its agreement with the active-set solution.
#[allow(clippy::too_many_arguments)]
fn record(
    acc: &mut Accuracy,
    qp: &DenseQp,
    q: &[f64],
    b: &[f64],
    x: &[f64],
    z: &[f64],
    x_as: &[f64],
    f_as: f64,
) -> f64 {
    let r = kkt(qp, q, b, x, z);
    for (worst, ri) in acc.kkt.iter_mut().zip(r) {
        *worst = worst.max(ri);
    }
    acc.gap = acc.gap.max(relative_gap(qp, q, b, x, z).abs());
    let f = qp.objective(q, x);
    let objective = (f - f_as).abs() / objective_scale(qp, q, x_as).max(f64::MIN_POSITIVE);
    acc.objective = acc.objective.max(objective);
    if f < f_as {
        acc.lower += 1;
    }
    let dx = x
        .iter()
        .zip(x_as)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
        / x_as.iter().fold(f64::MIN_POSITIVE, |m, v| m.max(v.abs()));
    acc.solution = acc.solution.max(dx);
    objective
}

/// Solves one instance with the active-set method, the clarabel reference and the production
/// clarabel, and records the comparison.
fn compare(
    qp: &DenseQp,
    ws: &mut QpWorkspace,
    reference: &DefaultSettings<f64>,
    q: &[f64],
    b: &[f64],
    label: &str,
    t: &mut Tally,
) {
    let status = qp.solve_active_set(q, b, ws);
    let (qv, bv) = (DVector::from_column_slice(q), DVector::from_column_slice(b));
    let exact = qp.solve_clarabel_with(&qv, &bv, reference).expect("setup");
    let production = qp.solve_clarabel(&qv, &bv).expect("setup");
    match status {
        ActiveSetStatus::Solved { iterations } => {
            if !exact.is_usable() {
                t.failures.push(format!(
                    "{label}: active set solved it, the clarabel reference {:?}",
                    exact.status
                ));
                return;
            }
            if iterations == 0 {
                t.unconstrained += 1;
            } else {
                t.constrained += 1;
            }
            let active = ws.active_set().len();
            // Each addition and each drop is an iteration; the final set is additions - drops.
            if iterations > active {
                t.with_drops += 1;
            }
            t.max_iterations = t.max_iterations.max(iterations);
            t.max_active = t.max_active.max(active);
            let (x, z) = (ws.solution(), ws.multipliers());
            let f = qp.objective(q, x);
            record(&mut t.active_set, qp, q, b, x, z, x, f);
            let r = kkt(qp, q, b, x, z);
            if r.iter().any(|&v| v > KKT_TOL) {
                t.failures.push(format!("{label}: KKT residuals {r:?}"));
            }
            let (xe, ze) = (exact.x.as_slice(), exact.z.as_slice());
            let scale = objective_scale(qp, q, x).max(f64::MIN_POSITIVE);
            // Clarabel's dual bound g(z_ref) <= f* <= f(x_as): certifies the active set's
            // objective from clarabel's multipliers alone (valid for any z >= 0, so also when
            // clarabel's own primal point is slightly infeasible).
            let certified = (f - dual_value(qp, q, b, ze)) / scale;
            t.certified = t.certified.max(certified);
            t.certified_least = t.certified_least.min(certified);
            if certified.abs() > OBJECTIVE_TOL {
                t.failures.push(format!(
                    "{label}: active set objective {f:e} vs clarabel's dual bound, relative \
                     {certified:e}"
                ));
            }
            // f(x) - f(x_as) = z_as^T (b - A x) + 1/2 (x - x_as)^T H (x - x_as) for any x, by
            // the active set's KKT conditions; evaluated at the reference's x.
            let dx = DVector::from_column_slice(xe) - DVector::from_column_slice(x);
            let slack =
                DVector::from_column_slice(b) - qp.constraints() * DVector::from_column_slice(xe);
            let predicted =
                DVector::from_column_slice(z).dot(&slack) + 0.5 * dx.dot(&(qp.hessian() * &dx));
            let explained = (qp.objective(q, xe) - f - predicted).abs()
                / lagrangian_scale(qp, q, b, x, z).max(f64::MIN_POSITIVE);
            t.explained = t.explained.max(explained);
            if exact.status == SolverStatus::Solved {
                let objective = record(&mut t.reference, qp, q, b, xe, ze, x, f);
                if objective > OBJECTIVE_TOL {
                    t.failures.push(format!(
                        "{label}: objective {f:e} (active set) vs {:e} (clarabel reference), \
                         relative {objective:e}",
                        qp.objective(q, xe)
                    ));
                }
            } else {
                t.reference_almost += 1;
                let objective = (qp.objective(q, xe) - f).abs() / scale;
                t.reference_almost_objective = t.reference_almost_objective.max(objective);
            }
            if production.status == SolverStatus::Solved {
                let (xp, zp) = (production.x.as_slice(), production.z.as_slice());
                record(&mut t.production, qp, q, b, xp, zp, x, f);
            } else {
                *t.production_not_solved
                    .entry(format!("{:?}", production.status))
                    .or_default() += 1;
            }
        }
        ActiveSetStatus::Infeasible { .. } => {
            if exact.status == SolverStatus::PrimalInfeasible {
                t.infeasible += 1;
            } else {
                t.failures.push(format!(
                    "{label}: active set infeasible, the clarabel reference {:?}",
                    exact.status
                ));
            }
        }
        other => t.failures.push(format!(
            "{label}: active set {other:?}, the clarabel reference {:?}",
            exact.status
        )),
    }
}

/// A controller built from the nominal parameters, for its QP.
fn nominal() -> Controller {
    Controller::new(&ControllerParams::NOMINAL).unwrap()
}

/// Random instances: estimates zeta = [x_m (mm), x_m' (mm/s), d (mm), u_prev (mm)] and references
/// r_hat (mm) from several ranges.
#[test]
fn random_instances_agree_with_clarabel() {
    let controller = nominal();
    let mpc = controller.mpc();
    let qp = mpc.qp();
    let mut ws = qp.workspace();
    let reference = reference_settings();
    let mut rng = ChaCha8Rng::seed_from_u64(SEED);
    let (mut q, mut b) = (vec![0.0; 10], vec![0.0; 40]);
    let mut total = Tally::default();
    // (name, count, sampler)
    type Sampler = fn(&mut ChaCha8Rng) -> (Vector4<f64>, f64);
    let classes: [(&str, usize, Sampler); 6] = [
        // Anywhere inside the limits, references beyond them.
        ("wide", 1500, |r| {
            (
                Vector4::new(
                    r.random_range(-240.0..240.0),
                    r.random_range(-95.0..95.0),
                    r.random_range(-5.0..5.0),
                    r.random_range(-250.0..250.0),
                ),
                r.random_range(-400.0..400.0),
            )
        }),
        // Riding the velocity limit: |x_m'| near 100 mm/s, the reference running ahead.
        ("velocity-saturated", 1500, |r| {
            let sign = if r.random_bool(0.5) { 1.0 } else { -1.0 };
            let x = r.random_range(-100.0..100.0);
            (
                Vector4::new(
                    x,
                    sign * r.random_range(80.0..100.0),
                    r.random_range(-1.0..1.0),
                    x + sign * r.random_range(0.0..20.0),
                ),
                x + sign * r.random_range(1.0..200.0),
            )
        }),
        // At the stroke limit, the reference beyond it.
        ("stroke-saturated", 1000, |r| {
            let sign = if r.random_bool(0.5) { 1.0 } else { -1.0 };
            let x = sign * r.random_range(200.0..250.0);
            (
                Vector4::new(
                    x,
                    sign * r.random_range(-50.0..100.0),
                    r.random_range(-1.0..1.0),
                    x + sign * r.random_range(0.0..30.0),
                ),
                sign * r.random_range(240.0..1000.0),
            )
        }),
        // Small signals (|q| ~ 1e-3 .. 1): mostly unconstrained, some tight.
        ("small", 500, |r| {
            let s = 10f64.powf(r.random_range(-3.0..0.0));
            (
                Vector4::new(
                    s * r.random_range(-1.0..1.0),
                    s * r.random_range(-10.0..10.0),
                    s * r.random_range(-0.1..0.1),
                    s * r.random_range(-1.0..1.0),
                ),
                s * r.random_range(-1.0..1.0),
            )
        }),
        // Huge references (|q| up to 1e8), estimates inside the limits.
        ("huge-reference", 500, |r| {
            (
                Vector4::new(
                    r.random_range(-200.0..200.0),
                    r.random_range(-100.0..100.0),
                    r.random_range(-5.0..5.0),
                    r.random_range(-250.0..250.0),
                ),
                r.random_range(-1e5..1e5),
            )
        }),
        // Infeasible-looking: the estimate beyond a limit (|x_m'| up to 400 mm/s, |x_m| up to
        // 300 mm), where the QP may have no feasible plan.
        ("beyond-limits", 1500, |r| {
            let sign = if r.random_bool(0.5) { 1.0 } else { -1.0 };
            (
                Vector4::new(
                    r.random_range(-300.0..300.0),
                    sign * r.random_range(95.0..400.0),
                    r.random_range(-5.0..5.0),
                    r.random_range(-300.0..300.0),
                ),
                r.random_range(-500.0..500.0),
            )
        }),
    ];
    for (name, count, sample) in classes {
        let mut tally = Tally::default();
        for k in 0..count {
            let (zeta, r_hat) = sample(&mut rng);
            mpc.qp_terms(&zeta, r_hat, &mut q, &mut b);
            compare(
                qp,
                &mut ws,
                &reference,
                &q,
                &b,
                &format!("{name} {k}"),
                &mut tally,
            );
        }
        tally.report(name);
        total.absorb(tally);
    }
    total.report("all random instances");
    total.assert_clean();
    // With the closed-loop instances below, more than 10,000 constrained ones in all.
    assert!(total.constrained >= 5000, "{total:?}");
    assert!(
        total.infeasible >= 100 && total.with_drops >= 100,
        "{total:?}"
    );
}

/// The QPs of the constrained updates of closed-loop runs that saturate: the 50 mm 2 Hz benchmark
/// (velocity limit), faster and larger sines, and a 300 mm step that runs into the stroke limit.
#[test]
fn saturated_closed_loop_instances_agree_with_clarabel() {
    let runs: [(&str, Vec<f64>); 4] = [
        ("50 mm 2 Hz, 4 s", sine(0.05, 2.0, 4 * 4096)),
        ("20 mm 5 Hz, 1 s", sine(0.02, 5.0, 4096)),
        ("200 mm 0.5 Hz, 2 s", sine(0.2, 0.5, 2 * 4096)),
        ("300 mm step, 3 s", vec![0.3; 3 * 4096]),
    ];
    let reference = reference_settings();
    let mut total = Tally::default();
    for (name, target) in runs {
        let mut controller = nominal();
        let mut ws = controller.mpc().qp().workspace();
        let mut instances = Vec::new();
        let mut updates = 0;
        let mut actuator = Actuator::new(ActuatorModel::PAPER);
        closed_loop(&mut controller, &mut actuator, &target, |_, c| {
            if c.control_updates() > updates {
                updates = c.control_updates();
                if c.constraint_active() {
                    instances.push(c.last_qp());
                }
            }
        });
        let qp = controller.mpc().qp();
        let mut tally = Tally::default();
        for (k, (q, b)) in instances.iter().enumerate() {
            compare(
                qp,
                &mut ws,
                &reference,
                q,
                b,
                &format!("{name} {k}"),
                &mut tally,
            );
        }
        tally.report(name);
        total.absorb(tally);
    }
    total.report("all closed-loop instances");
    total.assert_clean();
    assert!(total.constrained >= 10_000, "{total:?}");
}

/// The saturated benchmark's closed loop with the active-set method and with clarabel alone: the
/// two trajectories agree to clarabel's accuracy, and the active-set method never falls back.
///
/// The bound: clarabel's plans (production settings) are off by up to ~1e-4 relative along the
/// Hessian's weak directions on these instances (the instance tests above print the worst), but
/// the applied first command is far better determined (measured: 1.4e-9 m of 50 mm, 3e-8
/// relative); the bound, 1e-6 of the amplitude, says that the loops are the same to well below
/// anything physical while leaving that measured margin of about 40.
#[test]
fn saturated_closed_loops_agree() {
    let target = sine(0.05, 2.0, 4 * 4096);
    let run = |solver| {
        let mut c = Controller::with_solver(&ControllerParams::NOMINAL, solver).unwrap();
        let mut a = Actuator::new(ActuatorModel::PAPER);
        let mut commands = Vec::new();
        let record = closed_loop(&mut c, &mut a, &target, |_, c| commands.push(c.command()));
        (c, record, commands)
    };
    let (fast, fast_record, fast_u) = run(ConstrainedSolver::ActiveSet);
    let (reference, reference_record, reference_u) = run(ConstrainedSolver::ClarabelOnly);
    let du = fast_u
        .iter()
        .zip(&reference_u)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    let dx = fast_record
        .measured
        .iter()
        .zip(&reference_record.measured)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    println!(
        "50 mm 2 Hz, 4 s: {} constrained updates; largest difference active set vs clarabel: \
         command {du:.3e} m, measured displacement {dx:.3e} m; active-set iterations {:?} \
         (total, max)",
        fast.constrained_solves(),
        fast.active_set_iterations()
    );
    assert_eq!(fast.constrained_solves(), reference.constrained_solves());
    assert_eq!(fast.active_set_solves(), fast.constrained_solves());
    assert_eq!(fast.clarabel_runs(), 0);
    assert_eq!(fast.solver_failures() + reference.solver_failures(), 0);
    assert!(du <= 1e-6 * 0.05 && dx <= 1e-6 * 0.05, "{du:e} {dx:e}");
}
