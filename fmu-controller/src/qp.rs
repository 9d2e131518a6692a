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
//! machine load); equilibration and iterative refinement off: the tracking QP is already well
//! scaled in mm (Hessian eigenvalues 0.08 to 16), and on 300 seeded random instances of it both
//! off halve the interior-point iterations (12.8 -> 6.7 on average) and the time (490 -> 200 us
//! here), all still `Solved`; the KKT tests (tests/qp_kkt.rs) check the accuracy at 1e-6.
//!
//! A clarabel solver is set up afresh for every solve from the stored sparse H and A and the
//! current q and b. Updating q in place in one long-lived solver is not an option: clarabel scales
//! the cost by the size of q at setup, and with a q set up at one magnitude and solved at another
//! (|q| spans 1e-3 to 1e6 here) it misreports feasible problems as dual infeasible. Setting up per
//! solve also makes every result a function of (H, A, q, b) alone, so a controller restored from a
//! saved state gives bit-identical solutions, and no solver object lives in the controller state.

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
    /// Upper triangle of H for clarabel.
    hessian_csc: CscMatrix<f64>,
    /// A for clarabel, without its exact zeros.
    constraints_csc: CscMatrix<f64>,
    settings: DefaultSettings<f64>,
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
        let m = constraints.nrows();
        // Upper triangle of H, column by column (dense).
        let (mut colptr, mut rowval, mut nzval) = (vec![0], Vec::new(), Vec::new());
        for j in 0..n {
            for i in 0..=j {
                rowval.push(i);
                nzval.push(hessian[(i, j)]);
            }
            colptr.push(rowval.len());
        }
        let hessian_csc = CscMatrix::new(n, n, colptr, rowval, nzval);
        let (mut colptr, mut rowval, mut nzval) = (vec![0], Vec::new(), Vec::new());
        for j in 0..n {
            for i in 0..m {
                let v = constraints[(i, j)];
                if v != 0.0 {
                    rowval.push(i);
                    nzval.push(v);
                }
            }
            colptr.push(rowval.len());
        }
        let constraints_csc = CscMatrix::new(m, n, colptr, rowval, nzval);
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(CLARABEL_MAX_ITER)
            .equilibrate_enable(false)
            .iterative_refinement_enable(false)
            .build()
            .map_err(|e| format!("clarabel settings: {e}"))?;
        Ok(DenseQp {
            hessian,
            constraints,
            cholesky,
            hessian_csc,
            constraints_csc,
            settings,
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

    /// The unconstrained minimisers -H^-1 Q of several linear terms at once (the columns of Q).
    pub fn unconstrained_minimisers(&self, q: &DMatrix<f64>) -> DMatrix<f64> {
        -self.cholesky.solve(q)
    }

    /// True when A x <= b holds row by row.
    pub fn satisfies_constraints(&self, x: &DVector<f64>, b: &DVector<f64>) -> bool {
        (&self.constraints * x)
            .iter()
            .zip(b.iter())
            .all(|(ax, bi)| ax <= bi)
    }

    /// Solves with clarabel (never the fast path), set up afresh for this q and b.
    pub fn solve_clarabel(
        &self,
        q: &DVector<f64>,
        b: &DVector<f64>,
    ) -> Result<ClarabelSolution, String> {
        if q.len() != self.variables() || b.len() != self.constraint_count() {
            return Err("QP: q or b has the wrong length".into());
        }
        let mut solver = DefaultSolver::new(
            &self.hessian_csc,
            q.as_slice(),
            &self.constraints_csc,
            b.as_slice(),
            &[NonnegativeConeT(self.constraint_count())],
            self.settings.clone(),
        )
        .map_err(|e| format!("clarabel setup: {e}"))?;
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
        let s = qp.solve_clarabel(&q, &b).unwrap();
        assert_eq!(s.status, SolverStatus::Solved);
        assert!((s.x[0] - 1.0).abs() < 1e-7 && (s.z[0] - 1.0).abs() < 1e-6);
    }
}
