//! The bang-bang (semi-active) voltage rule of the paper.

/// Coil voltage (V) for piston displacement `x_m` (m) and velocity `v_d` (m/s): `v_max` when the
/// piston moves away from the centre (sign(x_m) = sign(v_d), both non-zero), otherwise `v_min`.
///
/// At the centre (x_m = 0, either sign of zero) or at rest (v_d = 0) the rule gives `v_min`; so
/// does a NaN input. The signs are compared directly, not through the product x_m v_d, which
/// underflows to 0 for tiny non-zero values. The [`crate::Damper`] applies this rule to its state at the start of
/// each internal step and holds the voltage over that step.
#[inline]
pub fn bang_bang(x_m: f64, v_d: f64, v_min: f64, v_max: f64) -> f64 {
    let away = (x_m > 0.0 && v_d > 0.0) || (x_m < 0.0 && v_d < 0.0);
    if away { v_max } else { v_min }
}
