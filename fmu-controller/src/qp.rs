//! A small dense convex QP with a fixed Hessian and constraint matrix,
//!
//! minimise 1/2 x^T H x + q^T x   subject to   A x <= b,
//!
//! where only q and b change between solves (H symmetric positive definite, n x n; A m x n; for
//! the tracking MPC n = P = 10 commands in mm and m = 4P = 40 stroke and velocity rows, b in mm
//! and mm/s). Three ways to a solution, reported as [`QpMethod`]:
//!
//! - [`QpMethod::Unconstrained`]: the unconstrained minimiser x* = -H^-1 q from a Cholesky factor
//!   computed once; when A x* <= b holds it is the QP's solution (a feasible point minimising the
//!   cost over the whole space minimises it over the feasible set), so nothing iterates;
//! - [`QpMethod::ActiveSet`]: the dual active-set method of Goldfarb and Idnani (below), the
//!   solver of every constrained control update;
//! - [`QpMethod::Clarabel`]: the interior-point solver clarabel, the fallback when the active-set
//!   method reports infeasibility or fails its checks, and the reference the tests certify the
//!   active-set solutions against (tests/active_set_vs_clarabel.rs).
//!
//! # The active-set method (documented choice: Goldfarb-Idnani, cold started)
//!
//! Why a dual method: the QP is strictly convex and small, and a dual active-set method starts
//! from the unconstrained minimiser, which is already at hand, needs no feasible starting point
//! (a primal active-set method would need a phase 1 whenever the last plan is infeasible for the
//! new bounds, which is typical at saturation), keeps every iterate dual feasible (multipliers >= 0)
//! and adds the most violated constraint at a time, so it stops after about as many iterations as
//! constraints end up active; it detects infeasibility as a violated constraint that no step can
//! reduce. Goldfarb, D., Idnani, A. (1983), "A numerically stable dual method for solving strictly
//! convex quadratic programs", Math. Programming 27, 1-33.
//!
//! Implementation. With H = L L^T (Cholesky, once) and the whitened variable y = L^T x the problem
//! is the projection of y0 = -L^-1 q onto {y : c_i^T y <= b_i}, c_i = L^-1 a_i (the columns of
//! L^-1 A^T, computed once). The method keeps an active set W of linearly independent constraints
//! (at most n), their multipliers u_W >= 0 and the QR factorisation C_W = Q_1 R of their normals,
//! Q = [Q_1 Q_2] orthogonal n x n. One iteration, for the most violated constraint p (largest
//! violation c_p^T y - b_p per unit |c_p|, i.e. the farthest in the whitened metric):
//!
//! - primal direction z = Q_2 Q_2^T c_p (c_p projected off the active normals) and dual
//!   direction r = R^-1 Q_1^T c_p; moving by t, y -= t z, u_W -= t r, u_p += t keeps the active
//!   constraints tight and stationarity y - y0 + C u = 0 exact;
//! - full step t2 = (c_p^T y - b_p) / |z|^2 (p becomes tight), partial step t1 = min over r_j > 0
//!   of u_j / r_j (a multiplier reaches zero);
//! - t2 <= t1: take it and add p (Q and R updated by Givens rotations, O(n^2)); else take t1,
//!   drop that constraint (R back to triangular by Givens rotations) and continue with the same p;
//!   when z = 0 (c_p depends on the active normals) only the dual step t1 is possible, and when
//!   additionally no r_j > 0 the problem is infeasible (c_p is a nonpositive combination of the
//!   active normals whose constraints are tight: a Farkas certificate).
//!
//! Orthogonal transformations only (no normal equations, no inverse updates), so rounding errors do
//! not grow with the iterations. The iterate is y0 minus the sum of the steps, so when |y0| >> |y|
//! (a reference far beyond the limits) the active constraints hold only to eps |y0|; one step of
//! iterative refinement at the end (with the final Q and R, O(n k)) makes them tight to eps |y|
//! while keeping stationarity. On the tracking QP the scaled KKT residuals of the result are then
//! at the 1e-15 level and its duality gap at 1e-16 (tests/active_set_vs_clarabel.rs prints the
//! worst over 16,000 instances; without the refinement the feasibility residual reached 2e-11).
//!
//! Tolerances (relative, in the whitened metric, which is the cost's own): a constraint counts as
//! violated when c_i^T y - b_i > [`feasibility_tol`]`(n)` (|b_i| + |c_i| |y|), with
//! feasibility_tol(n) = 4 n eps, four times the worst-case rounding of evaluating the dot product
//! (9e-15 for n = 10), so that rounding alone does not make a tight constraint look violated;
//! c_p counts as dependent on the active normals when |z| <= [`DEPENDENCE_TOL`] |c_p| (a new R
//! diagonal smaller than that would amplify rounding in the multipliers by more than 1e10).
//! Iteration bound: [`active_set_iteration_limit`] additions and drops (the nominal QP needs at
//! most 29 on the test instances, 10 or 11 at the velocity limit). The result is verified in the
//! original variables before it is accepted (stationarity and primal feasibility at
//! [`VERIFY_TOL`], multipliers >= 0 by construction); any failure (infeasible, iteration limit,
//! verification, non-finite input) makes [`DenseQp::solve`] fall back to clarabel.
//!
//! Determinism and state: every solve starts cold from the unconstrained minimiser (no warm start
//! from the previous active set), so the solution is a function of (H, A, q, b) alone, bit for bit:
//! a controller restored from a saved state gives bit-identical results with nothing about the
//! solver in the state. A warm start would save little: on the saturated benchmark (50 mm at
//! 2 Hz) the cold start needs 10 or 11 iterations (the ten velocity rows become active one by one)
//! of about 0.5 us each, 5 us per solve, and a warm start would still have to factorise the ten
//! active normals. No allocation per solve: every buffer lives in a [`QpWorkspace`] made once by
//! [`DenseQp::workspace`] (the clarabel fallback allocates, as clarabel does).
//!
//! # Clarabel
//!
//! Settings (documented choice): verbose off; default tolerances (tol_gap_abs = tol_gap_rel =
//! tol_feas = 1e-8; the reduced-accuracy "AlmostSolved" tolerances 5e-5 gap / 1e-4 feasibility);
//! max_iter = 100; no time limit (a wall-clock limit would make results depend on machine load);
//! equilibration and iterative refinement off: the tracking QP is already well scaled in mm
//! (Hessian eigenvalues 0.08 to 16), and on 300 seeded random instances of it both off halve the
//! interior-point iterations (12.8 -> 6.7 on average) and the time (490 -> 200 us here), all still
//! `Solved`; the KKT tests (tests/qp_kkt.rs) check the accuracy at 1e-6.
//!
//! A clarabel solver is set up afresh for every solve from the stored sparse H and A and the
//! current q and b. Updating q in place in one long-lived solver is not an option: clarabel scales
//! the cost by the size of q at setup, and with a q set up at one magnitude and solved at another
//! (|q| spans 1e-3 to 1e6 here) it misreports feasible problems as dual infeasible. Setting up per
//! solve also makes every result a function of (H, A, q, b) alone.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT,
    SolverStatus,
};
use nalgebra::{DMatrix, DVector, linalg::Cholesky};
use serde::{Deserialize, Serialize};

/// Iteration limit of clarabel (an interior-point method needs 10 to 30 on these problems).
pub const CLARABEL_MAX_ITER: u32 = 100;

/// Relative violation beyond which the active-set method counts a constraint as violated, for n
/// variables: c_i^T y - b_i > feasibility_tol(n) (|b_i| + |c_i| |y|), feasibility_tol(n) =
/// 4 n eps (module docs). Dimensionless.
pub fn feasibility_tol(n: usize) -> f64 {
    4.0 * n as f64 * f64::EPSILON
}

/// Relative size |z| / |c_p| of the projected normal below which the active-set method treats a
/// constraint as linearly dependent on the active ones (module docs). Dimensionless.
pub const DEPENDENCE_TOL: f64 = 1e-10;

/// Scaled KKT residual (stationarity and primal feasibility) above which an active-set result is
/// rejected and clarabel runs instead. A breakdown detector, not an accuracy target: accepted
/// results are at the 1e-15 level on the tracking QP. Dimensionless.
pub const VERIFY_TOL: f64 = 1e-9;

/// Additions plus drops the active-set method may take for n variables and m constraints:
/// 2 (n + m), at least 50 (100 for the nominal QP, which needs at most 29 on the test instances; an
/// iteration costs about 0.5 us there, so the bound also caps the time before the fallback at
/// about 50 us).
pub fn active_set_iteration_limit(n: usize, m: usize) -> usize {
    (2 * (n + m)).max(50)
}

/// A QP with fixed H (n x n, symmetric positive definite) and A (m x n).
#[derive(Clone, Debug)]
pub struct DenseQp {
    hessian: DMatrix<f64>,
    constraints: DMatrix<f64>,
    cholesky: Cholesky<f64, nalgebra::Dyn>,
    /// The Cholesky factor L of H, row-major n x n (lower triangle used).
    factor: Vec<f64>,
    /// A row-major, m x n: row i (the constraint normal a_i) contiguous.
    rows: Vec<f64>,
    /// L^-1 A^T column-major, n x m: the whitened normal c_i = L^-1 a_i contiguous.
    normals: Vec<f64>,
    /// |c_i| for each constraint.
    normal_norms: Vec<f64>,
    /// |a_i| for each constraint.
    row_norms: Vec<f64>,
    /// Upper triangle of H for clarabel.
    hessian_csc: CscMatrix<f64>,
    /// A for clarabel, without its exact zeros.
    constraints_csc: CscMatrix<f64>,
    settings: DefaultSettings<f64>,
}

/// How a solution was obtained.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum QpMethod {
    /// The unconstrained minimiser satisfied every constraint.
    Unconstrained,
    /// The Goldfarb-Idnani active-set method solved it.
    ActiveSet,
    /// Clarabel solved it.
    Clarabel,
}

/// The outcome of one active-set solve ([`DenseQp::solve_active_set`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ActiveSetStatus {
    /// Optimal: the workspace holds the solution and its multipliers.
    Solved {
        /// Constraint additions plus drops.
        iterations: usize,
    },
    /// A violated constraint that no step can reduce: no feasible point (up to the tolerances).
    Infeasible {
        /// Constraint additions plus drops before the detection.
        iterations: usize,
    },
    /// The iteration bound was reached.
    IterationLimit,
    /// The result failed its final check (scaled stationarity or feasibility residual above
    /// [`VERIFY_TOL`]); the residual is given.
    Inaccurate {
        /// The larger of the two scaled residuals.
        residual: f64,
    },
    /// q or b has the wrong length or a non-finite entry.
    InvalidInput,
}

impl ActiveSetStatus {
    /// True for [`ActiveSetStatus::Solved`].
    pub fn is_solved(&self) -> bool {
        matches!(self, ActiveSetStatus::Solved { .. })
    }

    /// Additions plus drops, when the method ran to a verdict.
    pub fn iterations(&self) -> Option<usize> {
        match *self {
            ActiveSetStatus::Solved { iterations } | ActiveSetStatus::Infeasible { iterations } => {
                Some(iterations)
            }
            _ => None,
        }
    }
}

/// The outcome of [`DenseQp::solve`]: who produced the solution in the workspace.
#[derive(Clone, Debug, PartialEq)]
pub struct QpOutcome {
    /// The method whose solution the workspace holds; `None` when neither the active-set method
    /// nor clarabel gave a usable one (then the workspace's solution is meaningless).
    pub method: Option<QpMethod>,
    /// The active-set method's verdict (it always runs first).
    pub active_set: ActiveSetStatus,
    /// Clarabel's status, or its setup error, when the fallback ran.
    pub clarabel: Option<Result<SolverStatus, String>>,
}

/// Preallocated buffers of the active-set method for one QP size, and its last solution. Its
/// contents between solves do not influence the next solve (every solve starts cold).
#[derive(Clone, Debug)]
pub struct QpWorkspace {
    n: usize,
    m: usize,
    /// Whitened iterate y = L^T x.
    y: Vec<f64>,
    /// Solution x (the caller's units).
    x: Vec<f64>,
    /// Multipliers of A x <= b, one per constraint (zero for the inactive ones).
    multipliers: Vec<f64>,
    /// Q, column-major n x n.
    q_factor: Vec<f64>,
    /// R, column-major n x n, upper triangular in its first `active.len()` columns.
    r_factor: Vec<f64>,
    /// Active constraint indices, in factorisation order (capacity n).
    active: Vec<usize>,
    /// Multipliers of the active constraints, same order.
    active_multipliers: Vec<f64>,
    is_active: Vec<bool>,
    /// Q^T c_p.
    projected: Vec<f64>,
    /// Primal direction z.
    direction: Vec<f64>,
    /// Dual direction r.
    dual_direction: Vec<f64>,
    /// Scratch of length n (H x, A^T z) and m (A x).
    scratch_n: Vec<f64>,
    scratch_n2: Vec<f64>,
    scratch_m: Vec<f64>,
}

impl QpWorkspace {
    /// The last solution x (length n).
    pub fn solution(&self) -> &[f64] {
        &self.x
    }

    /// The multipliers z >= 0 of A x <= b of the last solution (length m).
    pub fn multipliers(&self) -> &[f64] {
        &self.multipliers
    }

    /// The constraints active at the last active-set solution, in the order they entered.
    pub fn active_set(&self) -> &[usize] {
        &self.active
    }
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

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

fn amax(a: &[f64]) -> f64 {
    a.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// A Givens rotation (c, s) with [c s; -s c] [a; b] = [rho; 0]; returns (c, s, rho). The plain
/// sqrt(a^2 + b^2) where it can neither overflow nor underflow (magnitudes 1e-150 to 1e150), else
/// the slower, scaled `hypot`.
fn givens(a: f64, b: f64) -> (f64, f64, f64) {
    let size = a.abs().max(b.abs());
    let rho = if size > 1e-150 && size < 1e150 {
        (a * a + b * b).sqrt()
    } else {
        a.hypot(b)
    };
    if rho == 0.0 {
        (1.0, 0.0, 0.0)
    } else {
        (a / rho, b / rho, rho)
    }
}

/// Rotates columns j and j + 1 of the column-major n x n matrix `q`: [q_j q_j+1] [c -s; s c].
fn rotate_columns(q: &mut [f64], n: usize, j: usize, c: f64, s: f64) {
    let (left, right) = q.split_at_mut((j + 1) * n);
    let (qa, qb) = (&mut left[j * n..], &mut right[..n]);
    for (a, b) in qa.iter_mut().zip(qb.iter_mut()) {
        let (va, vb) = (*a, *b);
        *a = c * va + s * vb;
        *b = -s * va + c * vb;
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
        let l = cholesky.l();
        let factor: Vec<f64> = (0..n * n).map(|k| l[(k / n, k % n)]).collect();
        let rows: Vec<f64> = (0..m * n).map(|k| constraints[(k / n, k % n)]).collect();
        let whitened = l
            .solve_lower_triangular(&constraints.transpose())
            .ok_or_else(|| "QP: singular Cholesky factor".to_string())?;
        let normals = whitened.as_slice().to_vec();
        let normal_norms: Vec<f64> = (0..m).map(|i| norm(&normals[i * n..(i + 1) * n])).collect();
        let row_norms: Vec<f64> = (0..m).map(|i| norm(&rows[i * n..(i + 1) * n])).collect();
        if normal_norms.iter().any(|&v| !(v.is_finite() && v > 0.0)) {
            return Err("QP: a constraint row is zero".into());
        }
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
            factor,
            rows,
            normals,
            normal_norms,
            row_norms,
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

    /// The objective 1/2 x^T H x + q^T x (the caller's units, e.g. the tracking cost up to a
    /// constant).
    pub fn objective(&self, q: &[f64], x: &[f64]) -> f64 {
        let n = self.variables();
        let mut quadratic = 0.0;
        for i in 0..n {
            let hx: f64 = (0..n).map(|j| self.hessian[(i, j)] * x[j]).sum();
            quadratic += x[i] * hx;
        }
        0.5 * quadratic + dot(q, x)
    }

    /// A workspace for [`DenseQp::solve`] and [`DenseQp::solve_active_set`] (the only allocation).
    pub fn workspace(&self) -> QpWorkspace {
        let (n, m) = (self.variables(), self.constraint_count());
        QpWorkspace {
            n,
            m,
            y: vec![0.0; n],
            x: vec![0.0; n],
            multipliers: vec![0.0; m],
            q_factor: vec![0.0; n * n],
            r_factor: vec![0.0; n * n],
            active: Vec::with_capacity(n),
            active_multipliers: Vec::with_capacity(n),
            is_active: vec![false; m],
            projected: vec![0.0; n],
            direction: vec![0.0; n],
            dual_direction: vec![0.0; n],
            scratch_n: vec![0.0; n],
            scratch_n2: vec![0.0; n],
            scratch_m: vec![0.0; m],
        }
    }

    /// Solves the QP for q (length n) and b (length m): the active-set method, and clarabel if
    /// that does not give a verified solution. The solution x and the multipliers of A x <= b are
    /// then in `ws` ([`QpWorkspace::solution`], [`QpWorkspace::multipliers`]). No allocation unless
    /// clarabel runs.
    pub fn solve(&self, q: &[f64], b: &[f64], ws: &mut QpWorkspace) -> QpOutcome {
        let active_set = self.solve_active_set(q, b, ws);
        match active_set {
            ActiveSetStatus::Solved { iterations } => QpOutcome {
                method: Some(if iterations == 0 {
                    QpMethod::Unconstrained
                } else {
                    QpMethod::ActiveSet
                }),
                active_set,
                clarabel: None,
            },
            _ => self.clarabel_fallback(q, b, ws, active_set),
        }
    }

    #[cold]
    fn clarabel_fallback(
        &self,
        q: &[f64],
        b: &[f64],
        ws: &mut QpWorkspace,
        active_set: ActiveSetStatus,
    ) -> QpOutcome {
        let (n, m) = (self.variables(), self.constraint_count());
        if q.len() != n || b.len() != m || ws.n != n || ws.m != m {
            return QpOutcome {
                method: None,
                active_set,
                clarabel: Some(Err("QP: q, b or the workspace has the wrong size".into())),
            };
        }
        let outcome = self.solve_clarabel(
            &DVector::from_column_slice(q),
            &DVector::from_column_slice(b),
        );
        let (method, clarabel) = match outcome {
            Ok(s) => {
                let usable = s.is_usable();
                if usable {
                    ws.x.copy_from_slice(s.x.as_slice());
                    ws.multipliers.copy_from_slice(s.z.as_slice());
                }
                (usable.then_some(QpMethod::Clarabel), Ok(s.status))
            }
            Err(e) => (None, Err(e)),
        };
        QpOutcome {
            method,
            active_set,
            clarabel: Some(clarabel),
        }
    }

    /// The Goldfarb-Idnani dual active-set method (module docs), cold started from the
    /// unconstrained minimiser, on q (length n) and b (length m). On
    /// [`ActiveSetStatus::Solved`] the workspace holds the solution, its multipliers and the
    /// active set. No allocation.
    pub fn solve_active_set(&self, q: &[f64], b: &[f64], ws: &mut QpWorkspace) -> ActiveSetStatus {
        let (n, m) = (self.variables(), self.constraint_count());
        if q.len() != n || b.len() != m || ws.n != n || ws.m != m {
            return ActiveSetStatus::InvalidInput;
        }
        if !q.iter().chain(b).all(|v| v.is_finite()) {
            return ActiveSetStatus::InvalidInput;
        }
        let limit = active_set_iteration_limit(n, m);
        let feasibility = feasibility_tol(n);
        let l = &self.factor;
        // y0 = -L^-1 q by forward substitution.
        for i in 0..n {
            let row = &l[i * n..i * n + i];
            let s = q[i] + dot(row, &ws.y[..i]);
            ws.y[i] = -s / l[i * n + i];
        }
        // Q = I, no active constraint.
        ws.q_factor.fill(0.0);
        for j in 0..n {
            ws.q_factor[j * n + j] = 1.0;
        }
        ws.active.clear();
        ws.active_multipliers.clear();
        ws.is_active.fill(false);
        let mut iterations = 0;
        loop {
            // The most violated inactive constraint, per unit |c_i|.
            let y_norm = norm(&ws.y);
            let mut chosen: Option<usize> = None;
            let mut worst = 0.0;
            let rows = self.normals.chunks_exact(n).zip(b).zip(&self.normal_norms);
            for (i, ((c, &bi), &c_norm)) in rows.enumerate() {
                if ws.is_active[i] {
                    continue;
                }
                let violation = dot(c, &ws.y) - bi;
                let tol = feasibility * (bi.abs() + c_norm * y_norm);
                if violation > tol {
                    let score = violation / c_norm;
                    if score > worst {
                        worst = score;
                        chosen = Some(i);
                    }
                }
            }
            let Some(p) = chosen else {
                break;
            };
            let c_p = &self.normals[p * n..(p + 1) * n];
            let mut added_multiplier = 0.0;
            loop {
                if iterations >= limit {
                    return ActiveSetStatus::IterationLimit;
                }
                iterations += 1;
                let k = ws.active.len();
                // d = Q^T c_p; z = Q_2 d_2; r = R^-1 d_1.
                for j in 0..n {
                    ws.projected[j] = dot(&ws.q_factor[j * n..(j + 1) * n], c_p);
                }
                ws.direction.fill(0.0);
                for j in k..n {
                    let dj = ws.projected[j];
                    let col = &ws.q_factor[j * n..(j + 1) * n];
                    for (zi, qi) in ws.direction.iter_mut().zip(col) {
                        *zi += dj * qi;
                    }
                }
                let z_norm = norm(&ws.projected[k..n]);
                for i in (0..k).rev() {
                    let mut s = ws.projected[i];
                    for j in i + 1..k {
                        s -= ws.r_factor[j * n + i] * ws.dual_direction[j];
                    }
                    ws.dual_direction[i] = s / ws.r_factor[i * n + i];
                }
                // Partial (dual) step: the first active multiplier to reach zero.
                let mut partial = f64::INFINITY;
                let mut leaving: Option<usize> = None;
                for j in 0..k {
                    let rj = ws.dual_direction[j];
                    if rj > 0.0 {
                        let t = ws.active_multipliers[j] / rj;
                        if t < partial {
                            partial = t;
                            leaving = Some(j);
                        }
                    }
                }
                let dependent = z_norm <= DEPENDENCE_TOL * self.normal_norms[p];
                let step = if dependent {
                    f64::INFINITY
                } else {
                    (dot(c_p, &ws.y) - b[p]).max(0.0) / (z_norm * z_norm)
                };
                if dependent && leaving.is_none() {
                    return ActiveSetStatus::Infeasible { iterations };
                }
                let t = step.min(partial);
                if !dependent {
                    for (yi, zi) in ws.y.iter_mut().zip(&ws.direction) {
                        *yi -= t * zi;
                    }
                }
                for j in 0..k {
                    let u = ws.active_multipliers[j] - t * ws.dual_direction[j];
                    ws.active_multipliers[j] = u.max(0.0);
                }
                added_multiplier += t;
                if step <= partial {
                    // Full step: p becomes active. Zero d[k+1..n] by rotations from the bottom
                    // (they touch Q's columns k.. only, so R's columns stay valid).
                    for j in (k + 1..n).rev() {
                        let (c, s, rho) = givens(ws.projected[j - 1], ws.projected[j]);
                        if s != 0.0 {
                            rotate_columns(&mut ws.q_factor, n, j - 1, c, s);
                            ws.projected[j - 1] = rho;
                            ws.projected[j] = 0.0;
                        }
                    }
                    ws.r_factor[k * n..k * n + k + 1].copy_from_slice(&ws.projected[..=k]);
                    ws.active.push(p);
                    ws.active_multipliers.push(added_multiplier);
                    ws.is_active[p] = true;
                    break;
                }
                // Partial step: drop the leaving constraint, restore R to triangular.
                let drop = leaving.expect("a finite partial step has a leaving constraint");
                ws.is_active[ws.active[drop]] = false;
                ws.active.remove(drop);
                ws.active_multipliers.remove(drop);
                let k = k - 1;
                for j in drop..k {
                    ws.r_factor
                        .copy_within((j + 1) * n..(j + 1) * n + j + 2, j * n);
                }
                for j in drop..k {
                    let (c, s, rho) = givens(ws.r_factor[j * n + j], ws.r_factor[j * n + j + 1]);
                    ws.r_factor[j * n + j] = rho;
                    ws.r_factor[j * n + j + 1] = 0.0;
                    for col in j + 1..k {
                        let (ra, rb) = (ws.r_factor[col * n + j], ws.r_factor[col * n + j + 1]);
                        ws.r_factor[col * n + j] = c * ra + s * rb;
                        ws.r_factor[col * n + j + 1] = -s * ra + c * rb;
                    }
                    rotate_columns(&mut ws.q_factor, n, j, c, s);
                }
            }
        }
        self.finish_active_set(q, b, ws, iterations)
    }

    /// One refinement step on the active constraints, x = L^-T y, the full multiplier vector, and
    /// the final check in the original variables.
    fn finish_active_set(
        &self,
        q: &[f64],
        b: &[f64],
        ws: &mut QpWorkspace,
        iterations: usize,
    ) -> ActiveSetStatus {
        let (n, m) = (ws.n, ws.m);
        let k = ws.active.len();
        // Refinement: y is y0 minus the sum of the steps, so when |y0| >> |y| (a reference far
        // beyond the limits) the active constraints hold only to eps |y0|. The correction that
        // makes them tight while keeping stationarity y - y0 + C_W u = 0 is dy = -C_W du with
        // C_W^T C_W du = C_W^T y - b_W, i.e. w = R^-T e, dy = -Q_1 w, du = R^-1 w: it is
        // computed from the small residual e, so afterwards they hold to eps |y|.
        if k > 0 {
            for j in 0..k {
                let i = ws.active[j];
                ws.projected[j] = dot(&self.normals[i * n..(i + 1) * n], &ws.y) - b[i];
            }
            for i in 0..k {
                let mut s = ws.projected[i];
                for j in 0..i {
                    s -= ws.r_factor[i * n + j] * ws.projected[j];
                }
                ws.projected[i] = s / ws.r_factor[i * n + i];
            }
            for j in 0..k {
                let wj = ws.projected[j];
                for (yi, qi) in ws.y.iter_mut().zip(&ws.q_factor[j * n..(j + 1) * n]) {
                    *yi -= wj * qi;
                }
            }
            for i in (0..k).rev() {
                let mut s = ws.projected[i];
                for j in i + 1..k {
                    s -= ws.r_factor[j * n + i] * ws.dual_direction[j];
                }
                ws.dual_direction[i] = s / ws.r_factor[i * n + i];
            }
            for j in 0..k {
                ws.active_multipliers[j] =
                    (ws.active_multipliers[j] + ws.dual_direction[j]).max(0.0);
            }
        }
        let l = &self.factor;
        for i in (0..n).rev() {
            let mut s = ws.y[i];
            for j in i + 1..n {
                s -= l[j * n + i] * ws.x[j];
            }
            ws.x[i] = s / l[i * n + i];
        }
        ws.multipliers.fill(0.0);
        for (&i, &u) in ws.active.iter().zip(&ws.active_multipliers) {
            ws.multipliers[i] = u;
        }
        // Stationarity H x + q + A^T z and feasibility A x <= b, each scaled by its terms.
        let (hx, atz, ax) = (&mut ws.scratch_n, &mut ws.scratch_n2, &mut ws.scratch_m);
        for (i, hxi) in hx.iter_mut().enumerate() {
            *hxi = (0..n).map(|j| self.hessian[(i, j)] * ws.x[j]).sum();
        }
        atz.fill(0.0);
        for (&i, &u) in ws.active.iter().zip(&ws.active_multipliers) {
            for (a, r) in atz.iter_mut().zip(&self.rows[i * n..(i + 1) * n]) {
                *a += u * r;
            }
        }
        let scale = amax(hx).max(amax(q)).max(amax(atz));
        let stationarity = (0..n)
            .map(|i| (hx[i] + q[i] + atz[i]).abs())
            .fold(0.0, f64::max);
        let stationarity = if scale > 0.0 {
            stationarity / scale
        } else {
            stationarity
        };
        let x_norm = norm(&ws.x);
        let mut primal = 0.0f64;
        for i in 0..m {
            ax[i] = dot(&self.rows[i * n..(i + 1) * n], &ws.x);
            let size = b[i].abs() + self.row_norms[i] * x_norm;
            let excess = (ax[i] - b[i]).max(0.0);
            if excess > 0.0 {
                primal = primal.max(excess / size);
            }
        }
        let residual = stationarity.max(primal);
        if residual <= VERIFY_TOL && ws.x.iter().all(|v| v.is_finite()) {
            ActiveSetStatus::Solved { iterations }
        } else {
            ActiveSetStatus::Inaccurate { residual }
        }
    }

    /// Solves with clarabel (never the fast path), set up afresh for this q and b, with the
    /// settings of the module docs.
    pub fn solve_clarabel(
        &self,
        q: &DVector<f64>,
        b: &DVector<f64>,
    ) -> Result<ClarabelSolution, String> {
        self.solve_clarabel_with(q, b, &self.settings)
    }

    /// The clarabel settings of [`DenseQp::solve_clarabel`] (module docs).
    pub fn clarabel_settings(&self) -> &DefaultSettings<f64> {
        &self.settings
    }

    /// Solves with clarabel under other settings (the tests' high-accuracy reference).
    pub fn solve_clarabel_with(
        &self,
        q: &DVector<f64>,
        b: &DVector<f64>,
        settings: &DefaultSettings<f64>,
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
            settings.clone(),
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
        let mut ws = qp.workspace();
        let outcome = qp.solve(q.as_slice(), b.as_slice(), &mut ws);
        assert_eq!(outcome.method, Some(QpMethod::ActiveSet));
        assert_eq!(
            outcome.active_set,
            ActiveSetStatus::Solved { iterations: 1 }
        );
        assert_eq!((ws.solution()[0], ws.multipliers()[0]), (1.0, 1.0));
        assert_eq!(ws.active_set(), &[0]);
    }

    /// Two-variable QPs solved by hand (the projection of a point onto a polygon) and an
    /// infeasible pair of bounds, which the fallback confirms.
    #[test]
    fn small_qps_by_hand() {
        let h = DMatrix::identity(2, 2);
        let a = DMatrix::from_row_slice(3, 2, &[1.0, 1.0, 1.0, 0.0, 0.0, 1.0]);
        let qp = DenseQp::new(h, a).unwrap();
        let mut ws = qp.workspace();
        // min 1/2 |x|^2 - 2 x1 - 2 x2 s.t. x1 + x2 <= 2, x1 <= 0.5, x2 <= 3:
        // x = (0.5, 1.5), z = (0.5, 1.0, 0).
        let outcome = qp.solve(&[-2.0, -2.0], &[2.0, 0.5, 3.0], &mut ws);
        assert_eq!(outcome.method, Some(QpMethod::ActiveSet));
        let (x, z) = (ws.solution(), ws.multipliers());
        assert!(
            (x[0] - 0.5).abs() < 1e-15 && (x[1] - 1.5).abs() < 1e-15,
            "{x:?}"
        );
        assert!((z[0] - 0.5).abs() < 1e-15 && (z[1] - 1.0).abs() < 1e-15 && z[2] == 0.0);
        // min 1/2 |x|^2 - 3 x1 + x2, same constraints: the free optimum (3, -1) violates only
        // x1 <= 0.5 (x1 + x2 <= 2 holds with equality), so x = (0.5, -1), z = (0, 2.5, 0).
        let outcome = qp.solve(&[-3.0, 1.0], &[2.0, 0.5, 3.0], &mut ws);
        assert_eq!(outcome.method, Some(QpMethod::ActiveSet));
        assert_eq!(ws.solution(), &[0.5, -1.0]);
        assert_eq!(ws.multipliers(), &[0.0, 2.5, 0.0]);
        // Infeasible: x1 <= -1 and -x1 <= -1 (x1 >= 1).
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, -1.0, 0.0]);
        let qp = DenseQp::new(DMatrix::identity(2, 2), a).unwrap();
        let mut ws = qp.workspace();
        assert!(matches!(
            qp.solve_active_set(&[0.0, 0.0], &[-1.0, -1.0], &mut ws),
            ActiveSetStatus::Infeasible { .. }
        ));
        let outcome = qp.solve(&[0.0, 0.0], &[-1.0, -1.0], &mut ws);
        assert_eq!(outcome.method, None);
        assert_eq!(outcome.clarabel, Some(Ok(SolverStatus::PrimalInfeasible)));
    }
}
