//! Fixed-step time integration shared by the srths substructures, and the RTHS benchmark's
//! tracking metrics J1 to J3 ([`metrics`]), which the controller's tests and the master's QoIs
//! both use.
//!
//! Every substructure of the hybrid model integrates with the classic fourth-order Runge-Kutta
//! scheme at an internal step of at most [`SIM_STEP`] seconds, with its inputs held constant over
//! the step (zero-order hold, as in a real-time hybrid test).

pub mod metrics;

use nalgebra::SVector;

/// The simulation rate of the hybrid model, 4096 Hz, as a step in seconds (exactly 2^-12 s).
pub const SIM_STEP: f64 = 1.0 / 4096.0;

/// One classic RK4 step of `dz/dt = f(z)` over `dt` seconds (inputs are captured by `f` and held).
pub fn rk4_step<const N: usize>(
    f: impl Fn(&SVector<f64, N>) -> SVector<f64, N>,
    z: &SVector<f64, N>,
    dt: f64,
) -> SVector<f64, N> {
    let k1 = f(z);
    let k2 = f(&(z + k1 * (0.5 * dt)));
    let k3 = f(&(z + k2 * (0.5 * dt)));
    let k4 = f(&(z + k3 * dt));
    z + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0)
}

/// Splits a communication step of `h` seconds into `n` equal internal steps of at most `max_dt`
/// seconds each; returns `(n, h / n)`. A step that exceeds a multiple of `max_dt` only by
/// rounding (relative 1e-9) is not split further.
///
/// `h` must be positive and finite (the FMI layer rejects anything else before calling a model).
#[inline]
pub fn substeps(h: f64, max_dt: f64) -> (usize, f64) {
    // A step of at most `max_dt` is one internal step: the count below is then 1 and h / 1 is
    // h, so this shortcut gives the same numbers without the rounding call of every step.
    if h <= max_dt {
        return (1, h);
    }
    let n = ((h / max_dt) * (1.0 - 1e-9)).ceil().max(1.0) as usize;
    (n, h / n as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector1;

    #[test]
    fn substeps_split_long_steps_evenly() {
        assert_eq!(substeps(SIM_STEP, SIM_STEP), (1, SIM_STEP));
        assert_eq!(substeps(SIM_STEP / 2.0, SIM_STEP), (1, SIM_STEP / 2.0));
        assert_eq!(substeps(4.0 * SIM_STEP, SIM_STEP), (4, SIM_STEP));
        let (n, dt) = substeps(1e-3, SIM_STEP);
        assert_eq!(n, 5);
        assert!((dt * 5.0 - 1e-3).abs() < 1e-18);
        assert!(dt <= SIM_STEP);
    }

    #[test]
    fn rk4_is_fourth_order_on_exponential_decay() {
        // dz/dt = -z, z(0) = 1: the global error at t = 1 falls 16 times per halving of dt.
        let err = |n: usize| {
            let dt = 1.0 / n as f64;
            let mut z = Vector1::new(1.0);
            for _ in 0..n {
                z = rk4_step(|z| -z, &z, dt);
            }
            (z[0] - (-1.0f64).exp()).abs()
        };
        let ratio = err(20) / err(40);
        assert!((ratio - 16.0).abs() < 0.5, "ratio {ratio}");
    }
}
