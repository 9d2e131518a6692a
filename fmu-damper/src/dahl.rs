//! The viscous + Dahl model of the MR damper (docs/model.md section 3):
//!
//! f = (k_xa + k_xb v) v_d + (k_wa + k_wb v) w,   w' = rho (v_d - |v_d| w),   w(0) = 0,
//!
//! with v_d the piston velocity (m/s), v the coil voltage (V) and w the dimensionless Dahl state.
//! These functions take v_d directly, so the damper can be driven by a prescribed velocity; the
//! full [`crate::Damper`] evaluates the same functions with v_d taken from the actuator state.

use crate::params::DamperParams;
use nalgebra::Vector2;
use srths_numerics::rk4_step;

/// Damper force (N) at piston velocity `v_d` (m/s), Dahl state `w` and coil voltage `v` (V).
#[inline]
pub fn force(p: &DamperParams, v_d: f64, w: f64, v: f64) -> f64 {
    (p.k_xa + p.k_xb * v) * v_d + (p.k_wa + p.k_wb * v) * w
}

/// Rate of the Dahl state, w' = rho (v_d - |v_d| w) (1/s), for `rho` (1/m) and `v_d` (m/s).
///
/// For |w| <= 1 the rate points toward sign(v_d), so the exact flow keeps |w| <= 1.
#[inline]
pub fn dahl_rate(rho: f64, v_d: f64, w: f64) -> f64 {
    rho * (v_d - v_d.abs() * w)
}

/// Advances the Dahl state `w` from time `t` (s) over `dt` seconds with one classic RK4 step,
/// the piston velocity prescribed as the function `v_d(t)` (m/s) and evaluated at the RK4 stage
/// times t, t + dt/2 and t + dt. Returns the new w.
pub fn advance_dahl(rho: f64, w: f64, v_d: impl Fn(f64) -> f64, t: f64, dt: f64) -> f64 {
    // State [w, t]: time rides along as a state with unit rate, so the stages see v_d at their times.
    let z = rk4_step(
        |z: &Vector2<f64>| Vector2::new(dahl_rate(rho, v_d(z[1]), z[0]), 1.0),
        &Vector2::new(w, t),
        dt,
    );
    z[0]
}
