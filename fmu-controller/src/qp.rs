//! A small dense convex QP with a fixed Hessian and constraint matrix,
//!
//! minimise 1/2 x^T H x + q^T x   subject to   A x <= b,
//!
//! where only q and b change between solves. Two ways to solve it:
//!
//! - the fast path: the unconstrained minimiser x* = -H^-1 q from a Cholesky factor computed once;
//!   when A x* <= b holds it is the QP's solution (a feasible point minimising the cost over the
//!   whole space minimises it over the feasible set), so no solver runs;
//! - clarabel (interior point, [`DefaultSolver`]) otherwise.
//!
//! Clarabel settings (documented choice): verbose off; default tolerances (tol_gap_abs =
//! tol_gap_rel = tol_feas = 1e-8; the reduced-accuracy "AlmostSolved" tolerances 5e-5 gap / 1e-4
//! feasibility); max_iter = 100; no time limit (a wall-clock limit would make results depend on
//! machine load); presolve off and structural zeros kept, so that q and b can be updated in place.
//!
//! Determinism: the clarabel solver is built from the fixed H and A with canonical vectors q = 0,
//! b = 1 (equilibration depends on H, A and the norm of q at build time), then q and b are written
//! in place before each solve. Each clarabel solve starts from its own default initial point, so
//! its result depends only on (H, A, q, b): a solver rebuilt after a state restore gives
//! bit-identical solutions. The solver object is not serialisable and lives in [`LazyClarabel`].

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT,
    SolverStatus,
};
use nalgebra::{DMatrix, DVector, linalg::Cholesky};

/// Iteration limit of clarabel (an interior-point method needs 10 to 30 on these problems).
pub const CLARABEL_MAX_ITER: u32 = 100;

/// A QP with fixed H (n x n, symmetric positive definite) and A (m x n).
#[derive(Clone, Debug)]
pub struct DenseQp {
    hessian: DMatrix<f64>,
    constraints: DMatrix<f64>,
    cholesky: Cholesky<f64, nalgebra::Dyn>,
}

/// How a solution was obtained.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum QpMethod {
    /// The unconstrained minimiser satisfied every constraint.
    Unconstrained,
    /// Clarabel solved it.
    Clarabel,
}

/// The result of one clarabel solve.
#[derive(Clone, Debug)]
pub struct ClarabelSolution {
    /// Primal solution x.
    pub x: DVector<f64>,
    /// Multipliers z >= 0 of A x <= b.
    pub z: DVector<f64>,
    /// Clarabel's final status.
    pub status: SolverStatus,
    /// Interior-point iterations.
    pub iterations: u32,
}

impl ClarabelSolution {
    /// True for the statuses accepted as a solution: `Solved` and `AlmostSolved` (reduced accuracy,
    /// still within 1e-4 feasibility; the caller counts and reports it).
    pub fn is_usable(&self) -> bool {
        matches!(
            self.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        ) && self.x.iter().all(|v| v.is_finite())
    }
}

/// The clarabel solver of a [`DenseQp`], built on first use. Cloning gives an empty slot (the
/// clone builds its own solver when it needs one); results do not depend on it (see module docs).
#[derive(Default)]
pub struct LazyClarabel(Option<DefaultSolver<f64>>);

impl Clone for LazyClarabel {
    fn clone(&self) -> Self {
        LazyClarabel(None)
    }
}

impl std::fmt::Debug for LazyClarabel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let state = if self.0.is_some() { "built" } else { "empty" };
        write!(f, "LazyClarabel({state})")
    }
}

impl DenseQp {
    /// A QP with the given Hessian (must be symmetric positive definite) and constraint matrix.
    pub fn new(hessian: DMatrix<f64>, constraints: DMatrix<f64>) -> Result<Self, String> {
        let n = hessian.nrows();
        if hessian.ncols() != n || constraints.ncols() != n || n == 0 {
            return Err(format!(
                "QP: Hessian {}x{} and constraints {}x{} do not match",
                hessian.nrows(),
                hessian.ncols(),
                constraints.nrows(),
                constraints.ncols()
            ));
        }
        if !hessian
            .iter()
            .chain(constraints.iter())
            .all(|v| v.is_finite())
        {
            return Err("QP: non-finite Hessian or constraint matrix".into());
        }
        let asymmetry = (&hessian - hessian.transpose()).amax();
        if asymmetry > 1e-12 * hessian.amax() {
            return Err(format!("QP: Hessian not symmetric (asymmetry {asymmetry})"));
        }
        let cholesky = Cholesky::new(hessian.clone())
            .ok_or_else(|| "QP: Hessian not positive definite".to_string())?;
        Ok(DenseQp {
            hessian,
            constraints,
            cholesky,
        })
    }

    /// Number of variables n.
    pub fn variables(&self) -> usize {
        self.hessian.nrows()
    }

    /// Number of inequality constraints m.
    pub fn constraint_count(&self) -> usize {
        self.constraints.nrows()
    }

    /// The Hessian H.
    pub fn hessian(&self) -> &DMatrix<f64> {
        &self.hessian
    }

    /// The constraint matrix A.
    pub fn constraints(&self) -> &DMatrix<f64> {
        &self.constraints
    }

    /// The unconstrained minimiser -H^-1 q.
    pub fn unconstrained_minimiser(&self, q: &DVector<f64>) -> DVector<f64> {
        -self.cholesky.solve(q)
    }

    /// True when A x <= b holds row by row.
    pub fn satisfies_constraints(&self, x: &DVector<f64>, b: &DVector<f64>) -> bool {
        (&self.constraints * x)
            .iter()
            .zip(b.iter())
            .all(|(ax, bi)| ax <= bi)
    }

    fn build_solver(&self) -> Result<DefaultSolver<f64>, String> {
        let n = self.variables();
        let m = self.constraint_count();
        // Upper triangle of H, column by column (dense, explicit zeros kept).
        let (mut colptr, mut rowval, mut nzval) = (vec![0], Vec::new(), Vec::new());
        for j in 0..n {
            for i in 0..=j {
                rowval.push(i);
                nzval.push(self.hessian[(i, j)]);
            }
            colptr.push(rowval.len());
        }
        let p = CscMatrix::new(n, n, colptr, rowval, nzval);
        // A without its exact zeros (A never changes).
        let (mut colptr, mut rowval, mut nzval) = (vec![0], Vec::new(), Vec::new());
        for j in 0..n {
            for i in 0..m {
                let v = self.constraints[(i, j)];
                if v != 0.0 {
                    rowval.push(i);
                    nzval.push(v);
                }
            }
            colptr.push(rowval.len());
        }
        let a = CscMatrix::new(m, n, colptr, rowval, nzval);
        let settings: DefaultSettings<f64> = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(CLARABEL_MAX_ITER)
            .presolve_enable(false)
            .input_sparse_dropzeros(false)
            .build()
            .map_err(|e| format!("clarabel settings: {e}"))?;
        DefaultSolver::new(
            &p,
            &vec![0.0; n],
            &a,
            &vec![1.0; m],
            &[NonnegativeConeT(m)],
            settings,
        )
        .map_err(|e| format!("clarabel setup: {e}"))
    }

    /// Solves with clarabel (never the fast path); `slot` holds the solver between calls.
    pub fn solve_clarabel(
        &self,
        slot: &mut LazyClarabel,
        q: &DVector<f64>,
        b: &DVector<f64>,
    ) -> Result<ClarabelSolution, String> {
        if q.len() != self.variables() || b.len() != self.constraint_count() {
            return Err("QP: q or b has the wrong length".into());
        }
        if slot.0.is_none() {
            slot.0 = Some(self.build_solver()?);
        }
        let solver = slot.0.as_mut().expect("solver built above");
        solver
            .update_q(&q.as_slice().to_vec())
            .map_err(|e| format!("clarabel update of q: {e}"))?;
        solver
            .update_b(&b.as_slice().to_vec())
            .map_err(|e| format!("clarabel update of b: {e}"))?;
        solver.solve();
        let s = &solver.solution;
        Ok(ClarabelSolution {
            x: DVector::from_column_slice(&s.x),
            z: DVector::from_column_slice(&s.z),
            status: s.status,
            iterations: s.iterations,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_matrices() {
        let h = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        let a = DMatrix::zeros(1, 2);
        assert!(
            DenseQp::new(h, a.clone())
                .unwrap_err()
                .contains("positive definite")
        );
        let h = DMatrix::from_row_slice(2, 2, &[1.0, 0.5, 0.0, 1.0]);
        assert!(DenseQp::new(h, a).unwrap_err().contains("symmetric"));
    }

    /// A one-variable QP with a known active bound: min 1/2 x^2 - 2 x s.t. x <= 1.
    #[test]
    fn known_active_bound() {
        let qp = DenseQp::new(
            DMatrix::from_element(1, 1, 1.0),
            DMatrix::from_element(1, 1, 1.0),
        )
        .unwrap();
        let q = DVector::from_element(1, -2.0);
        let b = DVector::from_element(1, 1.0);
        let x_free = qp.unconstrained_minimiser(&q);
        assert_eq!(x_free[0], 2.0);
        assert!(!qp.satisfies_constraints(&x_free, &b));
        let mut slot = LazyClarabel::default();
        let s = qp.solve_clarabel(&mut slot, &q, &b).unwrap();
        assert_eq!(s.status, SolverStatus::Solved);
        assert!((s.x[0] - 1.0).abs() < 1e-7 && (s.z[0] - 1.0).abs() < 1e-6);
    }
}
