//! The frame's mass, stiffness and damping matrices and its modes (docs/model.md section 2).
//!
//! The stiffness is assembled from Euler-Bernoulli elements on 12 degrees of freedom (3 floor
//! translations, then 9 joint rotations, floor by floor and left to right) and condensed
//! statically onto the 3 translations.

use nalgebra::{Matrix3, SMatrix, SymmetricEigen, Vector3};
use serde::{Deserialize, Serialize};

use crate::params::StructureParams;

/// Number of stories (floors) of the frame.
pub const STORIES: usize = 3;
/// Number of column lines (2 bays).
pub const COLUMN_LINES: usize = 3;
/// Degrees of freedom of the uncondensed model: 3 translations + 9 joint rotations.
pub const FULL_DOFS: usize = STORIES + ROTATIONS;
/// Number of joint rotations (3 column lines x 3 floors), condensed out of the model.
pub const ROTATIONS: usize = STORIES * COLUMN_LINES;

/// The 12x12 stiffness matrix on the full set of degrees of freedom.
pub type FullStiffness = SMatrix<f64, FULL_DOFS, FULL_DOFS>;

/// Index of the lateral translation of `floor` (1-based) in the 12-DOF model.
pub fn translation_dof(floor: usize) -> usize {
    floor - 1
}

/// Index of the rotation of the joint of `floor` (1-based) on column `line` (0-based, left to
/// right) in the 12-DOF model.
pub fn rotation_dof(floor: usize, line: usize) -> usize {
    STORIES + (floor - 1) * COLUMN_LINES + line
}

/// Adds the element matrix `k` on the degrees of freedom `dofs` into `full`.
fn scatter<const N: usize>(full: &mut FullStiffness, dofs: [usize; N], k: &SMatrix<f64, N, N>) {
    for (a, &i) in dofs.iter().enumerate() {
        for (b, &j) in dofs.iter().enumerate() {
            full[(i, j)] += k[(a, b)];
        }
    }
}

/// Assembles the 12x12 stiffness (N/m, N, N m per unit translation or rotation).
///
/// Sign convention: translations positive in the global +x direction, rotations positive
/// counter-clockwise. A vertical column's local transverse axis points to global -x, so its
/// translation-rotation couplings carry the opposite sign of a horizontal beam's.
/// Fails when a parameter is invalid.
pub fn full_stiffness(p: &StructureParams) -> Result<FullStiffness, String> {
    p.validate()?;
    let (h, l) = (p.l_c, p.l_b);
    let eic = p.e * p.i_c;
    let eib = p.e * p.i_b;
    let mut k = FullStiffness::zeros();

    // First story: pinned-fixed columns on (u1, theta_top): 3EI/h^3, 3EI/h^2, 3EI/h.
    let pinned = SMatrix::<f64, 2, 2>::new(
        3.0 * eic / h.powi(3),
        3.0 * eic / h.powi(2),
        3.0 * eic / h.powi(2),
        3.0 * eic / h,
    );
    // Upper stories: fixed-fixed columns on (u_bottom, theta_bottom, u_top, theta_top).
    let (a, b, c, d) = (
        12.0 * eic / h.powi(3),
        6.0 * eic / h.powi(2),
        4.0 * eic / h,
        2.0 * eic / h,
    );
    #[rustfmt::skip]
    let column = SMatrix::<f64, 4, 4>::new(
         a, -b, -a, -b,
        -b,  c,  b,  d,
        -a,  b,  a,  b,
        -b,  d,  b,  c,
    );
    // Beams: rotations only, [[4, 2], [2, 4]] EI_b / L_b on (theta_left, theta_right).
    let beam = SMatrix::<f64, 2, 2>::new(4.0, 2.0, 2.0, 4.0) * (eib / l);

    for line in 0..COLUMN_LINES {
        scatter(&mut k, [translation_dof(1), rotation_dof(1, line)], &pinned);
        for floor in 2..=STORIES {
            scatter(
                &mut k,
                [
                    translation_dof(floor - 1),
                    rotation_dof(floor - 1, line),
                    translation_dof(floor),
                    rotation_dof(floor, line),
                ],
                &column,
            );
        }
    }
    for floor in 1..=STORIES {
        for bay in 0..COLUMN_LINES - 1 {
            scatter(
                &mut k,
                [rotation_dof(floor, bay), rotation_dof(floor, bay + 1)],
                &beam,
            );
        }
    }
    Ok(k)
}

/// Static condensation of the rotations: K = K_uu - K_ut K_tt^-1 K_tu (N/m).
pub fn condense(full: &FullStiffness) -> Result<Matrix3<f64>, String> {
    let k_uu = full.fixed_view::<STORIES, STORIES>(0, 0).into_owned();
    let k_ut = full
        .fixed_view::<STORIES, ROTATIONS>(0, STORIES)
        .into_owned();
    let k_tt = full
        .fixed_view::<ROTATIONS, ROTATIONS>(STORIES, STORIES)
        .into_owned();
    let chol = k_tt
        .cholesky()
        .ok_or("rotational stiffness K_tt is not positive definite")?;
    let k = k_uu - k_ut * chol.solve(&k_ut.transpose());
    // Symmetrise away the rounding of the solve.
    Ok((k + k.transpose()) * 0.5)
}

/// The condensed 3-DOF model of the frame in floor translations relative to the ground.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrameMatrices {
    /// Mass matrix M = m I (kg).
    pub mass: Matrix3<f64>,
    /// Condensed lateral stiffness K (N/m).
    pub stiffness: Matrix3<f64>,
    /// Classical modal damping C = M Phi diag(2 zeta omega) Phi^T M (N s/m).
    pub damping: Matrix3<f64>,
    /// Natural circular frequencies, ascending (rad/s).
    pub omega: Vector3<f64>,
    /// Mass-normalised mode shapes as columns (Phi^T M Phi = I, units kg^-1/2), in the order of
    /// `omega`; each column's roof (floor 3) component is made non-negative.
    pub modes: Matrix3<f64>,
}

impl FrameMatrices {
    /// Builds M, K, C and the modes from the parameters; fails on invalid parameters.
    pub fn new(p: &StructureParams) -> Result<Self, String> {
        let stiffness = condense(&full_stiffness(p)?)?;
        let mass = Matrix3::identity() * p.m;
        // M = m I, so K Phi = M Phi Omega^2 reduces to the symmetric problem of K / m.
        let eig = SymmetricEigen::new(stiffness / p.m);
        let mut order = [0usize, 1, 2];
        order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
        let mut omega = Vector3::zeros();
        let mut modes = Matrix3::zeros();
        for (col, &i) in order.iter().enumerate() {
            let lambda = eig.eigenvalues[i];
            if !(lambda.is_finite() && lambda > 0.0) {
                return Err(format!(
                    "stiffness matrix is not positive definite (eigenvalue {lambda} of K/m)"
                ));
            }
            omega[col] = lambda.sqrt();
            let mut shape = eig.eigenvectors.column(i) / p.m.sqrt();
            if shape[STORIES - 1] < 0.0 {
                shape = -shape;
            }
            modes.set_column(col, &shape);
        }
        let modal = Matrix3::from_diagonal(&(omega * (2.0 * p.zeta)));
        let damping = mass * modes * modal * modes.transpose() * mass;
        let damping = (damping + damping.transpose()) * 0.5;
        Ok(FrameMatrices {
            mass,
            stiffness,
            damping,
            omega,
            modes,
        })
    }
}
