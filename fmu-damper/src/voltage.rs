//! The bang-bang (semi-active) voltage rule of the paper.

/// Coil voltage (V) for piston displacement `x_m` (m) and velocity `v_d` (m/s): `v_max` when the
/// piston moves away from the centre (x_m v_d > 0, i.e. sign(x_m) = sign(v_d), both non-zero),
/// otherwise `v_min`.
///
/// At the centre (x_m = 0) or at rest (v_d = 0) the product is zero and the rule gives `v_min`;
/// so does a NaN input. The [`crate::Damper`] applies this rule to its state at the start of
/// each internal step and holds the voltage over that step.
#[inline]
pub fn bang_bang(x_m: f64, v_d: f64, v_min: f64, v_max: f64) -> f64 {
    if x_m * v_d > 0.0 { v_max } else { v_min }
}
