//! The model-predictive tracking law as a condensed QP in the P future commands (mm units).
//!
//! With the estimate zeta = [x_m, x_m', d, u_prev] at control instant k (mm, mm/s, mm, mm) and the
//! future commands U = [u_k, ..., u_{k+P-1}], the sampled model predicts linearly
//!
//! Y = S_yz zeta + S_yu U  (predicted measured displacement x_m + d at k+1..k+P),
//! V = S_vz zeta + S_vu U  (predicted velocity at k+1..k+P).
//!
//! Cost: sum_{i=1..P} (w (r_hat - Y_i))^2 + lambda sum_{i=0..P-1} (u_{k+i} - u_{k+i-1})^2, the
//! extrapolated reference r_hat held over the horizon, i.e. 1/2 U^T H U + q^T U + const with
//! H = 2 (w^2 S_yu^T S_yu + lambda D^T D) (D the first-difference matrix), fixed, and
//! q = 2 w^2 S_yu^T (S_yz zeta - r_hat 1) - 2 lambda u_prev e_1, linear in (zeta, r_hat).
//!
//! Constraints, for i = 1..P: |Y_i| <= stroke limit, |V_i| <= velocity limit, as A U <= b(zeta)
//! with A = [S_yu; -S_yu; S_vu; -S_vu] fixed.
//!
//! Fast path: the unconstrained minimiser U* = -H^-1 q is linear in (zeta, r_hat), and so are its
//! predictions Y(U*) and V(U*). Their P x 5 maps are computed once, so a control update whose U*
//! respects every limit (then U* solves the QP) costs three small affine maps and 2P comparisons,
//! with no allocation; only an update with an active limit builds q and b ([`MpcDesign::qp_terms`],
//! also without allocation) for the active-set solver ([`crate::qp`]).

use crate::discrete_model::DiscreteActuator;
use crate::qp::DenseQp;
use nalgebra::{DMatrix, DVector, Vector2, Vector4};

/// Length of the estimate vector zeta = [x_m, x_m', d, u_prev].
pub const ESTIMATE_LEN: usize = 4;

/// The fixed matrices of the tracking QP.
#[derive(Clone, Debug)]
pub struct MpcDesign {
    horizon: usize,
    s_yz: DMatrix<f64>,
    s_yu: DMatrix<f64>,
    s_vz: DMatrix<f64>,
    s_vu: DMatrix<f64>,
    /// q = q_z zeta + q_r r_hat.
    q_z: DMatrix<f64>,
    q_r: DVector<f64>,
    output_weight: f64,
    move_weight: f64,
    stroke_limit: f64,
    velocity_limit: f64,
    qp: DenseQp,
    /// The unconstrained minimiser U* = -H^-1 q and its predictions Y(U*), V(U*) are affine in
    /// (zeta, r_hat): row i of each P x 5 map holds the coefficients of zeta (4) and r_hat (1).
    free_plan: DMatrix<f64>,
    free_y: DMatrix<f64>,
    free_v: DMatrix<f64>,
}

/// `out[i] = map[(i, 0..4)] . zeta + map[(i, 4)] r_hat` for a P x 5 affine map.
fn apply_affine(map: &DMatrix<f64>, zeta: &Vector4<f64>, r_hat: f64, out: &mut [f64]) {
    let (z0, z1, z2, z3) = (zeta[0], zeta[1], zeta[2], zeta[3]);
    let (c0, c1, c2, c3, c4) = (
        map.column(0),
        map.column(1),
        map.column(2),
        map.column(3),
        map.column(4),
    );
    for (i, o) in out.iter_mut().enumerate() {
        *o = c0[i] * z0 + c1[i] * z1 + c2[i] * z2 + c3[i] * z3 + c4[i] * r_hat;
    }
}

/// Predicted displacement (Y) and velocity (V) over the horizon, by direct simulation of the model.
fn simulate(model: &DiscreteActuator, zeta: &Vector4<f64>, u: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut z = Vector2::new(zeta[0], zeta[1]);
    let mut u_before = zeta[3];
    let mut y = Vec::with_capacity(u.len());
    let mut v = Vec::with_capacity(u.len());
    for &ui in u {
        z = model.advance(&z, ui, u_before);
        u_before = ui;
        y.push(z[0] + zeta[2]);
        v.push(z[1]);
    }
    (y, v)
}

impl MpcDesign {
    /// Builds the QP for `model` (sampled at the control interval), horizon P, output weight w
    /// (1/mm), move weight lambda (1/mm^2) and the limits in mm and mm/s.
    pub fn new(
        model: &DiscreteActuator,
        horizon: usize,
        output_weight: f64,
        move_weight: f64,
        stroke_limit: f64,
        velocity_limit: f64,
    ) -> Result<Self, String> {
        let p = horizon;
        let mut s_yz = DMatrix::zeros(p, ESTIMATE_LEN);
        let mut s_vz = DMatrix::zeros(p, ESTIMATE_LEN);
        let zero_u = vec![0.0; p];
        for j in 0..ESTIMATE_LEN {
            let (y, v) = simulate(model, &Vector4::ith(j, 1.0), &zero_u);
            s_yz.set_column(j, &DVector::from_vec(y));
            s_vz.set_column(j, &DVector::from_vec(v));
        }
        let mut s_yu = DMatrix::zeros(p, p);
        let mut s_vu = DMatrix::zeros(p, p);
        for j in 0..p {
            let mut u = vec![0.0; p];
            u[j] = 1.0;
            let (y, v) = simulate(model, &Vector4::zeros(), &u);
            s_yu.set_column(j, &DVector::from_vec(y));
            s_vu.set_column(j, &DVector::from_vec(v));
        }
        let w2 = output_weight * output_weight;
        let mut d = DMatrix::identity(p, p);
        for i in 1..p {
            d[(i, i - 1)] = -1.0;
        }
        let h = (s_yu.transpose() * &s_yu * w2 + d.transpose() * &d * move_weight) * 2.0;
        let h = (&h + h.transpose()) * 0.5;
        let mut q_z = s_yu.transpose() * &s_yz * (2.0 * w2);
        q_z[(0, 3)] -= 2.0 * move_weight;
        let q_r = -(s_yu.transpose() * DVector::from_element(p, 1.0)) * (2.0 * w2);
        let a = DMatrix::from_fn(4 * p, p, |i, j| match i / p {
            0 => s_yu[(i % p, j)],
            1 => -s_yu[(i % p, j)],
            2 => s_vu[(i % p, j)],
            _ => -s_vu[(i % p, j)],
        });
        let qp = DenseQp::new(h, a)?;
        let mut q_zr = DMatrix::zeros(p, ESTIMATE_LEN + 1);
        q_zr.columns_mut(0, ESTIMATE_LEN).copy_from(&q_z);
        q_zr.set_column(ESTIMATE_LEN, &q_r);
        let free_plan = qp.unconstrained_minimisers(&q_zr);
        let mut free_y = &s_yu * &free_plan;
        let mut y_zeta = free_y.columns_mut(0, ESTIMATE_LEN);
        y_zeta += &s_yz;
        let mut free_v = &s_vu * &free_plan;
        let mut v_zeta = free_v.columns_mut(0, ESTIMATE_LEN);
        v_zeta += &s_vz;
        Ok(MpcDesign {
            horizon,
            s_yz,
            s_yu,
            s_vz,
            s_vu,
            q_z,
            q_r,
            output_weight,
            move_weight,
            stroke_limit,
            velocity_limit,
            qp,
            free_plan,
            free_y,
            free_v,
        })
    }

    /// The horizon P.
    pub fn horizon(&self) -> usize {
        self.horizon
    }

    /// The fixed QP (Hessian and constraint matrix).
    pub fn qp(&self) -> &DenseQp {
        &self.qp
    }

    /// The linear term q of the cost for the estimate zeta and the extrapolated reference (mm).
    pub fn linear_term(&self, zeta: &Vector4<f64>, r_hat: f64) -> DVector<f64> {
        &self.q_z * zeta + &self.q_r * r_hat
    }

    /// The predicted displacement Y (mm) and velocity V (mm/s) at k+1..k+P under the
    /// unconstrained minimiser U* for (zeta, r_hat), written into `y` and `v` (length P). True
    /// when every |Y_i| and |V_i| is inside its limit, i.e. when U* satisfies A U <= b(zeta) and
    /// so solves the QP (then [`MpcDesign::free_plan`] gives it). No allocation.
    pub fn free_prediction(
        &self,
        zeta: &Vector4<f64>,
        r_hat: f64,
        y: &mut [f64],
        v: &mut [f64],
    ) -> bool {
        apply_affine(&self.free_y, zeta, r_hat, y);
        apply_affine(&self.free_v, zeta, r_hat, v);
        y.iter().all(|yi| yi.abs() <= self.stroke_limit)
            && v.iter().all(|vi| vi.abs() <= self.velocity_limit)
    }

    /// The unconstrained minimiser U* = -H^-1 q(zeta, r_hat) (mm), written into `u` (length P).
    pub fn free_plan(&self, zeta: &Vector4<f64>, r_hat: f64, u: &mut [f64]) {
        apply_affine(&self.free_plan, zeta, r_hat, u);
    }

    /// The constraint bounds b(zeta).
    pub fn bounds(&self, zeta: &Vector4<f64>) -> DVector<f64> {
        let y0 = &self.s_yz * zeta;
        let v0 = &self.s_vz * zeta;
        let p = self.horizon;
        DVector::from_fn(4 * p, |i, _| match i / p {
            0 => self.stroke_limit - y0[i % p],
            1 => self.stroke_limit + y0[i % p],
            2 => self.velocity_limit - v0[i % p],
            _ => self.velocity_limit + v0[i % p],
        })
    }

    /// The QP's linear term q (as [`MpcDesign::linear_term`]) and bounds b(zeta) (as
    /// [`MpcDesign::bounds`]: stroke rows in mm, velocity rows in mm/s) for the estimate zeta and
    /// the extrapolated reference r_hat (mm), written into `q` (length P) and `b` (length 4P).
    /// No allocation. Equal to the allocating pair up to the order of the floating-point sums.
    pub fn qp_terms(&self, zeta: &Vector4<f64>, r_hat: f64, q: &mut [f64], b: &mut [f64]) {
        let p = self.horizon;
        for (i, qi) in q.iter_mut().enumerate() {
            *qi = (0..ESTIMATE_LEN)
                .map(|j| self.q_z[(i, j)] * zeta[j])
                .sum::<f64>()
                + self.q_r[i] * r_hat;
        }
        for i in 0..p {
            let y0: f64 = (0..ESTIMATE_LEN).map(|j| self.s_yz[(i, j)] * zeta[j]).sum();
            let v0: f64 = (0..ESTIMATE_LEN).map(|j| self.s_vz[(i, j)] * zeta[j]).sum();
            b[i] = self.stroke_limit - y0;
            b[p + i] = self.stroke_limit + y0;
            b[2 * p + i] = self.velocity_limit - v0;
            b[3 * p + i] = self.velocity_limit + v0;
        }
    }

    /// Predicted measured displacement Y (mm) and velocity V (mm/s) at k+1..k+P under the plan U
    /// (mm, length P), written into `y` and `v` (length P). No allocation.
    pub fn predict_into(&self, zeta: &Vector4<f64>, u: &[f64], y: &mut [f64], v: &mut [f64]) {
        for i in 0..self.horizon {
            let mut yi: f64 = (0..ESTIMATE_LEN).map(|j| self.s_yz[(i, j)] * zeta[j]).sum();
            let mut vi: f64 = (0..ESTIMATE_LEN).map(|j| self.s_vz[(i, j)] * zeta[j]).sum();
            for (j, uj) in u.iter().enumerate() {
                yi += self.s_yu[(i, j)] * uj;
                vi += self.s_vu[(i, j)] * uj;
            }
            y[i] = yi;
            v[i] = vi;
        }
    }

    /// Predicted measured displacement Y (mm) and velocity V (mm/s) at k+1..k+P under the plan U.
    pub fn predict(&self, zeta: &Vector4<f64>, u: &DVector<f64>) -> (DVector<f64>, DVector<f64>) {
        (
            &self.s_yz * zeta + &self.s_yu * u,
            &self.s_vz * zeta + &self.s_vu * u,
        )
    }

    /// The cost (weighted squared tracking errors plus weighted squared increments) of a plan,
    /// evaluated directly from the prediction (for tests and diagnostics).
    pub fn cost(&self, zeta: &Vector4<f64>, r_hat: f64, u: &DVector<f64>) -> f64 {
        let (output_weight, move_weight) = (self.output_weight, self.move_weight);
        let (y, _) = self.predict(zeta, u);
        let tracking: f64 = y
            .iter()
            .map(|yi| (output_weight * (r_hat - yi)).powi(2))
            .sum();
        let mut before = zeta[3];
        let mut moves = 0.0;
        for &ui in u.iter() {
            moves += (ui - before).powi(2);
            before = ui;
        }
        tracking + move_weight * moves
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmu_damper::actuator::ActuatorModel;

    /// 1/2 U^T H U + q^T U differs from the directly evaluated cost by a U-independent constant.
    #[test]
    fn quadratic_form_matches_direct_cost() {
        let model = DiscreteActuator::new(&ActuatorModel::PAPER, 1.0 / 1024.0, 1.0 / 4096.0);
        let mpc = MpcDesign::new(&model, 10, 64.072, 0.1, 250.0, 100.0).unwrap();
        let zeta = Vector4::new(1.5, -20.0, 0.3, 1.2);
        let r_hat = 2.5;
        let q = mpc.linear_term(&zeta, r_hat);
        let form = |u: &DVector<f64>| 0.5 * (u.transpose() * mpc.qp().hessian() * u)[0] + q.dot(u);
        let u1 = DVector::from_fn(10, |i, _| (i as f64 * 0.7).sin());
        let u2 = DVector::from_fn(10, |i, _| 3.0 - i as f64 * 0.2);
        let c1 = mpc.cost(&zeta, r_hat, &u1) - form(&u1);
        let c2 = mpc.cost(&zeta, r_hat, &u2) - form(&u2);
        assert!((c1 - c2).abs() < 1e-9 * c1.abs().max(1.0), "{c1} vs {c2}");
        // The prediction matrices reproduce the direct simulation.
        let (y, v) = mpc.predict(&zeta, &u1);
        let (ys, vs) = simulate(&model, &zeta, u1.as_slice());
        for i in 0..10 {
            assert!((y[i] - ys[i]).abs() < 1e-12 && (v[i] - vs[i]).abs() < 1e-10);
        }
    }

    /// The allocation-free q, b and predictions equal the allocating ones up to summation order.
    #[test]
    fn qp_terms_and_predict_into_match_the_allocating_versions() {
        let model = DiscreteActuator::new(&ActuatorModel::PAPER, 1.0 / 1024.0, 1.0 / 4096.0);
        let mpc = MpcDesign::new(&model, 10, 64.072, 0.1, 250.0, 100.0).unwrap();
        let zeta = Vector4::new(120.0, -85.0, 0.7, 118.0);
        let r_hat = 300.0;
        let (mut q, mut b) = (vec![0.0; 10], vec![0.0; 40]);
        mpc.qp_terms(&zeta, r_hat, &mut q, &mut b);
        let (qa, ba) = (mpc.linear_term(&zeta, r_hat), mpc.bounds(&zeta));
        for i in 0..10 {
            assert!((q[i] - qa[i]).abs() <= 1e-14 * qa.amax(), "q[{i}]");
        }
        for i in 0..40 {
            assert!((b[i] - ba[i]).abs() <= 1e-14 * ba.amax(), "b[{i}]");
        }
        let u = DVector::from_fn(10, |i, _| 100.0 + 3.0 * i as f64);
        let (mut y, mut v) = (vec![0.0; 10], vec![0.0; 10]);
        mpc.predict_into(&zeta, u.as_slice(), &mut y, &mut v);
        let (ya, va) = mpc.predict(&zeta, &u);
        for i in 0..10 {
            assert!((y[i] - ya[i]).abs() <= 1e-13 * ya.amax(), "y[{i}]");
            assert!((v[i] - va[i]).abs() <= 1e-13 * va.amax(), "v[{i}]");
        }
    }

    /// The precomputed affine maps give the same plan, predictions and feasibility verdict as
    /// the explicit path: q, Cholesky solve, predict, A U <= b.
    #[test]
    fn free_prediction_matches_the_explicit_unconstrained_solution() {
        let model = DiscreteActuator::new(&ActuatorModel::PAPER, 1.0 / 1024.0, 1.0 / 4096.0);
        let mpc = MpcDesign::new(&model, 10, 64.072, 0.1, 250.0, 100.0).unwrap();
        let (mut u, mut y, mut v) = (vec![0.0; 10], vec![0.0; 10], vec![0.0; 10]);
        let (mut inside, mut outside) = (0, 0);
        for k in 0..200 {
            // Amplitudes grow with k, from well inside the limits to far outside them.
            let (s, a) = (k as f64, (k as f64 / 50.0).powi(3));
            let zeta = Vector4::new(
                a * (0.37 * s).sin(),
                10.0 * a * (0.11 * s).cos(),
                0.1 * a * (0.23 * s).sin(),
                a * (0.41 * s).cos(),
            );
            let r_hat = a * (0.29 * s).sin();
            let q = mpc.linear_term(&zeta, r_hat);
            let free = mpc.qp().unconstrained_minimiser(&q);
            let (ye, ve) = mpc.predict(&zeta, &free);
            let feasible = mpc.qp().satisfies_constraints(&free, &mpc.bounds(&zeta));
            let verdict = mpc.free_prediction(&zeta, r_hat, &mut y, &mut v);
            mpc.free_plan(&zeta, r_hat, &mut u);
            let scale = free.amax().max(1.0);
            for i in 0..10 {
                assert!((u[i] - free[i]).abs() < 1e-9 * scale, "{k} u[{i}]");
                assert!((y[i] - ye[i]).abs() < 1e-9 * scale, "{k} y[{i}]");
                assert!((v[i] - ve[i]).abs() < 1e-7 * scale, "{k} v[{i}]");
            }
            assert_eq!(verdict, feasible, "sample {k}");
            if verdict { inside += 1 } else { outside += 1 }
        }
        // Both verdicts occur, so the comparison covers each.
        assert!(
            inside > 20 && outside > 20,
            "{inside} inside, {outside} outside"
        );
    }
}
