//! Steady-state Kalman filter on the sampled actuator model, augmented with an output disturbance
//! (a random walk added to the measured displacement) for offset-free tracking.
//!
//! Augmented state s = [x_m, x_m', d] (mm, mm/s, mm), measurement y = x_m + d:
//!
//! s_{k+1} = F s_k + g_new u_k + g_old u_{k-1} + w_k,   y_k = H s_k + v_k,
//!
//! with w_k ~ N(0, Q), Q = blkdiag(q_u Gamma Gamma^T, q_d) (q_u: white disturbance on the command,
//! entering like the command over a whole interval, Gamma = b_new + b_old; q_d: increment variance
//! of the disturbance), v_k ~ N(0, r). The gain comes from the discrete algebraic Riccati equation,
//! iterated to convergence at construction.

use crate::discrete_model::DiscreteActuator;
use nalgebra::{Matrix3, RowVector3, Vector2, Vector3};

/// Riccati iterations allowed before the design is rejected.
const MAX_RICCATI_ITERATIONS: usize = 1_000_000;
/// Relative change of the covariance (max norm) at which the Riccati iteration has converged.
const RICCATI_TOLERANCE: f64 = 1e-14;

/// The time-invariant filter: model matrices and the steady-state gain.
#[derive(Clone, Debug, PartialEq)]
pub struct KalmanDesign {
    /// Augmented transition matrix F.
    pub f: Matrix3<f64>,
    /// Augmented input vector of the new command.
    pub g_new: Vector3<f64>,
    /// Augmented input vector of the previous command.
    pub g_old: Vector3<f64>,
    /// Measurement row H = [1, 0, 1].
    pub h: RowVector3<f64>,
    /// Steady-state prior covariance (mm^2 units), the fixed point of the Riccati recursion.
    pub prior_covariance: Matrix3<f64>,
    /// Measurement-update gain L: s(k|k) = s(k|k-1) + L (y_k - H s(k|k-1)).
    pub gain: Vector3<f64>,
    /// Riccati iterations the design took.
    pub iterations: usize,
}

impl KalmanDesign {
    /// Designs the filter for `model`; the noise variances are in mm^2 (command, disturbance
    /// increment, measurement). Fails if the Riccati iteration does not converge.
    pub fn new(
        model: &DiscreteActuator,
        command_noise: f64,
        disturbance_noise: f64,
        measurement_noise: f64,
    ) -> Result<Self, String> {
        let mut f = Matrix3::identity();
        f.fixed_view_mut::<2, 2>(0, 0).copy_from(&model.ad);
        let lift = |b: &Vector2<f64>| Vector3::new(b[0], b[1], 0.0);
        let g_new = lift(&model.b_new);
        let g_old = lift(&model.b_old);
        let gamma = g_new + g_old;
        let mut q = gamma * gamma.transpose() * command_noise;
        q[(2, 2)] += disturbance_noise;
        let h = RowVector3::new(1.0, 0.0, 1.0);

        let mut p = q + Matrix3::identity() * measurement_noise;
        for iteration in 1..=MAX_RICCATI_ITERATIONS {
            let ph = p * h.transpose();
            let innovation = (h * ph)[0] + measurement_noise;
            let posterior = p - ph * ph.transpose() / innovation;
            let next = f * posterior * f.transpose() + q;
            let change = (next - p).amax();
            p = next;
            if !p.iter().all(|v| v.is_finite()) {
                return Err("Kalman filter: the Riccati iteration diverged".into());
            }
            if change <= RICCATI_TOLERANCE * p.amax() {
                let ph = p * h.transpose();
                let gain = ph / ((h * ph)[0] + measurement_noise);
                return Ok(KalmanDesign {
                    f,
                    g_new,
                    g_old,
                    h,
                    prior_covariance: p,
                    gain,
                    iterations: iteration,
                });
            }
        }
        Err(format!(
            "Kalman filter: the Riccati iteration did not converge in {MAX_RICCATI_ITERATIONS} \
             iterations (check process_noise, disturbance_noise, measurement_noise)"
        ))
    }

    /// Measurement update: the posterior s(k|k) from the prior s(k|k-1) and the measurement y (mm).
    pub fn correct(&self, prior: &Vector3<f64>, y: f64) -> Vector3<f64> {
        prior + self.gain * (y - (self.h * prior)[0])
    }

    /// Time update: the prior s(k+1|k) from the posterior s(k|k), the command `u` computed at k
    /// and the previous one `u_prev` (mm).
    pub fn predict(&self, posterior: &Vector3<f64>, u: f64, u_prev: f64) -> Vector3<f64> {
        self.f * posterior + self.g_new * u + self.g_old * u_prev
    }

    /// The error dynamics of the posterior estimate, e(k+1|k+1) = (I - L H) F e(k|k) (noise-free);
    /// stable when the design is (for tests and diagnostics).
    pub fn error_dynamics(&self) -> Matrix3<f64> {
        (Matrix3::identity() - self.gain * self.h) * self.f
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmu_damper::actuator::ActuatorModel;

    fn design() -> KalmanDesign {
        let model = DiscreteActuator::new(&ActuatorModel::PAPER, 1.0 / 1024.0, 1.0 / 4096.0);
        KalmanDesign::new(&model, 1e-2, 1e-6, 1e-6).unwrap()
    }

    /// The converged covariance satisfies the Riccati equation itself.
    #[test]
    fn covariance_is_a_riccati_fixed_point() {
        let d = design();
        let p = d.prior_covariance;
        let ph = p * d.h.transpose();
        let post = p - ph * ph.transpose() / ((d.h * ph)[0] + 1e-6);
        let mut q = (d.g_new + d.g_old) * (d.g_new + d.g_old).transpose() * 1e-2;
        q[(2, 2)] += 1e-6;
        let residual = (d.f * post * d.f.transpose() + q - p).amax();
        assert!(residual <= 1e-12 * p.amax(), "residual {residual}");
    }

    /// The estimate of the exact (noise-free) augmented model converges from a wrong initial
    /// state, including the split between actuator state and disturbance.
    #[test]
    fn estimate_converges_on_the_exact_model() {
        let d = design();
        let mut truth = Vector3::new(2.0, -30.0, 0.5);
        let mut prior = Vector3::zeros();
        let (mut u_prev, mut err0, mut err) = (0.0, 0.0, 0.0);
        for k in 0..4000 {
            let u = (k as f64 * 0.02).sin();
            let post = d.correct(&prior, (d.h * truth)[0]);
            let e = (post - truth).amax();
            if k == 0 {
                err0 = (prior - truth).amax();
            }
            err = e;
            prior = d.predict(&post, u, u_prev);
            truth = d.predict(&truth, u, u_prev);
            u_prev = u;
        }
        assert!(err0 > 1.0);
        assert!(err < 1e-9, "final error {err}");
        // Stable error dynamics.
        let m = d.error_dynamics();
        let mut power = Matrix3::<f64>::identity();
        for _ in 0..4000 {
            power *= m;
        }
        assert!(power.amax() < 1e-6);
    }
}
