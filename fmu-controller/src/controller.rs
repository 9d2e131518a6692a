//! The tracking controller: reference extrapolation, Kalman estimation and MPC, stepped by the
//! co-simulation master.
//!
//! # Timing
//!
//! Control instants are t_k = k T (T the control interval, t_0 = 0 the start of the run). The
//! master calls [`Controller::step`] once per communication step [t, t + h) with the inputs it set
//! at t (reference x_ref(t), measured displacement x_meas(t)). Every control instant the step
//! covers, t <= t_k < t + h (up to a rounding margin of 1e-9 T), gets one full control update
//! computed from the inputs of the step start (the latest the controller has; inputs are held over
//! a communication step). With the hybrid loop's h = T/4 this is exactly one update every fourth
//! step, at the step that starts on t_k; a step longer than T processes each instant it covers in
//! turn, with the same held inputs. The command is held between control instants and read with
//! [`Controller::command`] after the step; in the Jacobi loop the actuator applies it during the
//! next step, i.e. [`ControllerParams::command_delay`] = h after the control instant, which the
//! prediction model includes. Other step sizes work but differ from the design assumption.
//!
//! # One control update at t_k (internally in mm)
//!
//! 1. the reference sample enters the history, r_hat = Eq. 10 (one Td ahead);
//! 2. Kalman measurement update with x_meas(t_k): estimate [x_m, x_m', d];
//! 3. the QP in the P future commands: fast path (unconstrained optimum, used when it satisfies all
//!    constraints), else the constrained QP ([`Controller::constrained_solves`]), solved by the
//!    [`ConstrainedSolver`]: by default the Goldfarb-Idnani active-set method ([`crate::qp`]; a few
//!    microseconds, no allocation), with clarabel as the fallback when it reports infeasibility or
//!    fails its checks (counted in [`Controller::active_set_failures`], a message queued); of
//!    clarabel, `Solved` and `AlmostSolved` are accepted (the latter counted and reported);
//! 4. when no solver gives a usable solution (clarabel with any other status, or a setup error),
//!    the safe command is the previous plan shifted by one interval (its second element; the last
//!    element is repeated), which the previous solve found feasible for the prediction it made;
//!    the failure is counted ([`Controller::solver_failures`]) and a message queued
//!    ([`Controller::take_warnings`]);
//! 5. the command is the plan's first element; Kalman time update.
//!
//! # State save and restore
//!
//! `Controller` serialises as its parameters plus its dynamic state (`ControllerState`); the design
//! (discretised model, Kalman gain, QP matrices) is rebuilt from the parameters on deserialisation
//! with the same code, so it is bit-identical; the [`ConstrainedSolver`] choice is saved with it.
//! No solver object or warm-start data is kept between control updates: the active-set method
//! starts cold every time and its workspace is scratch, and clarabel is set up per solve (see
//! [`crate::qp`]), so every QP solution is a function of that update's q and b. A restored
//! controller gives
//! bit-identical commands with a binary format such as postcard (formats that print floats must
//! round-trip them exactly, e.g. serde_json with its `float_roundtrip` feature).

use crate::discrete_model::DiscreteActuator;
use crate::extrapolation::ReferenceHistory;
use crate::kalman::KalmanDesign;
use crate::mpc::MpcDesign;
use crate::params::ControllerParams;
use crate::qp::{ClarabelSolution, QpMethod, QpWorkspace};
use clarabel::solver::SolverStatus;
use nalgebra::{DVector, Vector3, Vector4};
use serde::{Deserialize, Serialize};

/// Millimetres per metre: the controller works in mm internally.
const MM: f64 = 1000.0;
/// Warnings kept until the FMU layer takes them; further ones are counted only.
const MAX_PENDING_WARNINGS: usize = 64;
/// Relative rounding margin of the control-instant test (fraction of the control interval).
const INSTANT_MARGIN: f64 = 1e-9;

/// The time-invariant design, rebuilt from the parameters (never serialised).
#[derive(Clone, Debug)]
struct Design {
    kalman: KalmanDesign,
    mpc: MpcDesign,
    spacing: usize,
}

impl Design {
    fn new(p: &ControllerParams) -> Result<Self, String> {
        p.validate()?;
        let model = DiscreteActuator::new(&p.actuator, p.control_interval, p.command_delay);
        let mm2 = MM * MM;
        let kalman = KalmanDesign::new(
            &model,
            p.process_noise * mm2,
            p.disturbance_noise * mm2,
            p.measurement_noise * mm2,
        )?;
        let mpc = MpcDesign::new(
            &model,
            p.horizon,
            p.output_weight,
            p.move_weight,
            p.stroke_limit * MM,
            p.velocity_limit * MM,
        )?;
        Ok(Design {
            kalman,
            mpc,
            spacing: p.extrapolation_intervals(),
        })
    }
}

/// How the controller solves a control update's QP when the unconstrained optimum violates a limit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum ConstrainedSolver {
    /// The Goldfarb-Idnani active-set method, clarabel as its fallback (the default).
    #[default]
    ActiveSet,
    /// Clarabel for every constrained update: the controller as it was before the active-set
    /// method, bit for bit, kept as the reference of comparisons and benchmarks.
    ClarabelOnly,
}

/// Preallocated buffers of the constrained update (never serialised; contents do not carry over
/// between updates).
#[derive(Clone, Debug)]
struct Scratch {
    /// The QP's linear term q (length P).
    q: Vec<f64>,
    /// The QP's bounds b (length 4P; mm and mm/s).
    b: Vec<f64>,
    workspace: QpWorkspace,
}

impl Scratch {
    fn new(mpc: &MpcDesign) -> Self {
        Scratch {
            q: vec![0.0; mpc.qp().variables()],
            b: vec![0.0; mpc.qp().constraint_count()],
            workspace: mpc.qp().workspace(),
        }
    }
}

/// The dynamic state of the controller (what a saved FMU state holds), in mm internally.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerState {
    /// Time at the end of the last step (s).
    time: f64,
    /// Index of the next control instant to process.
    next_instant: u64,
    /// Reference samples at the control instants (mm).
    history: ReferenceHistory,
    /// Prior estimate s(k|k-1) = [x_m, x_m', d] for the next control instant (mm, mm/s, mm).
    prior: Vector3<f64>,
    /// Posterior estimate s(k|k) of the last control instant.
    posterior: Vector3<f64>,
    /// The command currently output (mm).
    command: f64,
    /// The last plan, P commands (mm).
    plan: Vec<f64>,
    /// Predicted measured displacement under the last plan, k+1..k+P (mm).
    predicted_displacement: Vec<f64>,
    /// Predicted velocity under the last plan, k+1..k+P (mm/s).
    predicted_velocity: Vec<f64>,
    /// The last extrapolated reference (mm).
    r_hat: f64,
    /// The estimate zeta = [x_m, x_m', d, u_prev] the last control update planned from (mm, mm/s,
    /// mm, mm).
    estimate: Vector4<f64>,
    /// Whether the last control update needed the constrained QP.
    constraint_active: bool,
    /// The method that solved the last control update's QP (`None`: no usable solution).
    last_method: Option<QpMethod>,
    fast_path_solves: u64,
    /// Control updates that needed the constrained QP (any outcome).
    constrained_solves: u64,
    /// Constrained updates solved by the active-set method.
    active_set_solves: u64,
    /// Constrained updates where clarabel ran (fallback, or every one with `ClarabelOnly`).
    clarabel_runs: u64,
    /// Constrained updates where the active-set method gave no verified solution.
    active_set_failures: u64,
    /// Active-set iterations (additions plus drops) over all constrained updates, and the most
    /// in one update.
    active_set_iterations: u64,
    max_active_set_iterations: u64,
    almost_solved: u64,
    solver_failures: u64,
    warnings: Vec<String>,
    dropped_warnings: u64,
}

impl ControllerState {
    fn initial(horizon: usize, spacing: usize) -> Self {
        ControllerState {
            time: 0.0,
            next_instant: 0,
            history: ReferenceHistory::new(spacing),
            prior: Vector3::zeros(),
            posterior: Vector3::zeros(),
            command: 0.0,
            plan: vec![0.0; horizon],
            predicted_displacement: vec![0.0; horizon],
            predicted_velocity: vec![0.0; horizon],
            r_hat: 0.0,
            estimate: Vector4::zeros(),
            constraint_active: false,
            last_method: None,
            fast_path_solves: 0,
            constrained_solves: 0,
            active_set_solves: 0,
            clarabel_runs: 0,
            active_set_failures: 0,
            active_set_iterations: 0,
            max_active_set_iterations: 0,
            almost_solved: 0,
            solver_failures: 0,
            warnings: Vec::new(),
            dropped_warnings: 0,
        }
    }

    fn check(&self, horizon: usize, spacing: usize) -> Result<(), String> {
        self.history.check(spacing)?;
        if self.plan.len() != horizon
            || self.predicted_displacement.len() != horizon
            || self.predicted_velocity.len() != horizon
        {
            return Err(format!(
                "controller state holds a plan of {} commands, expected the horizon {horizon}",
                self.plan.len()
            ));
        }
        let finite = [self.time, self.command, self.r_hat]
            .iter()
            .chain(self.prior.iter())
            .chain(self.posterior.iter())
            .chain(self.estimate.iter())
            .chain(self.plan.iter())
            .all(|v| v.is_finite());
        if !finite || self.time < 0.0 {
            return Err("controller state holds non-finite values".into());
        }
        Ok(())
    }
}

/// The MPC tracking controller of the hybrid loop (see the module documentation for timing,
/// algorithm and state restore).
#[derive(Clone, Debug)]
pub struct Controller {
    params: ControllerParams,
    solver: ConstrainedSolver,
    design: Design,
    state: ControllerState,
    scratch: Scratch,
}

/// The serialised form: parameters, solver choice and dynamic state.
#[derive(Serialize)]
struct SnapshotRef<'a> {
    params: &'a ControllerParams,
    solver: ConstrainedSolver,
    state: &'a ControllerState,
}

#[derive(Deserialize)]
struct Snapshot {
    params: ControllerParams,
    solver: ConstrainedSolver,
    state: ControllerState,
}

impl Serialize for Controller {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        SnapshotRef {
            params: &self.params,
            solver: self.solver,
            state: &self.state,
        }
        .serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for Controller {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let snapshot = Snapshot::deserialize(deserializer)?;
        let mut controller = Controller::with_solver(&snapshot.params, snapshot.solver)
            .map_err(serde::de::Error::custom)?;
        snapshot
            .state
            .check(controller.design.mpc.horizon(), controller.design.spacing)
            .map_err(serde::de::Error::custom)?;
        controller.state = snapshot.state;
        Ok(controller)
    }
}

/// The names of [`Controller::checked`]'s values, in its order.
const CHECKED: [&str; 8] = [
    "the command u",
    "the extrapolated reference r_hat",
    "the estimate x_hat",
    "the estimated velocity",
    "the estimated disturbance",
    "the predicted displacement",
    "the predicted velocity",
    "the predicted disturbance",
];

/// The error of a step after which `name` is `x`, not finite.
#[cold]
fn not_finite(name: &str, x: f64) -> String {
    format!("{name} is {x}, not finite (the controller left its domain)")
}

impl Controller {
    /// A controller at rest (time 0, zero command, zero estimate) for validated parameters, with
    /// the default [`ConstrainedSolver::ActiveSet`].
    pub fn new(params: &ControllerParams) -> Result<Self, String> {
        Self::with_solver(params, ConstrainedSolver::default())
    }

    /// A controller at rest that solves constrained updates with `solver`.
    pub fn with_solver(
        params: &ControllerParams,
        solver: ConstrainedSolver,
    ) -> Result<Self, String> {
        let design = Design::new(params)?;
        let state = ControllerState::initial(design.mpc.horizon(), design.spacing);
        let scratch = Scratch::new(&design.mpc);
        Ok(Controller {
            params: *params,
            solver,
            design,
            state,
            scratch,
        })
    }

    /// How constrained updates are solved.
    pub fn solver(&self) -> ConstrainedSolver {
        self.solver
    }

    /// The parameters the controller was built with.
    pub fn params(&self) -> &ControllerParams {
        &self.params
    }

    /// The Kalman filter design (gain, steady-state covariance), for diagnostics.
    pub fn kalman(&self) -> &KalmanDesign {
        &self.design.kalman
    }

    /// The tracking QP design, for diagnostics and tests.
    pub fn mpc(&self) -> &MpcDesign {
        &self.design.mpc
    }

    /// The number of control updates a step of `h` seconds from the current time runs: the
    /// control instants in [t, t + h) (to rounding), as an `f64` so that no `h` overflows it.
    pub fn updates_in(&self, h: f64) -> f64 {
        let end = (self.state.time + h) / self.params.control_interval - INSTANT_MARGIN;
        (end.ceil() - self.state.next_instant as f64).max(0.0)
    }

    /// One communication step [t, t + h) with the inputs set at t: the reference `x_ref` (m, the
    /// structure's first-floor displacement) and the measured actuator displacement `x_meas` (m).
    /// Runs a control update at every control instant the step covers (module docs). A command
    /// or estimate that is no longer finite after the step is an error naming it.
    pub fn step(&mut self, x_ref: f64, x_meas: f64, h: f64) -> Result<(), String> {
        if !(h.is_finite() && h > 0.0) {
            return Err(format!(
                "communication step h must be positive and finite, got {h}"
            ));
        }
        if !x_ref.is_finite() {
            return Err(format!("x_ref must be finite, got {x_ref}"));
        }
        if !x_meas.is_finite() {
            return Err(format!("x_meas must be finite, got {x_meas}"));
        }
        let interval = self.params.control_interval;
        let end = self.state.time + h;
        while (self.state.next_instant as f64) * interval < end - INSTANT_MARGIN * interval {
            self.control_update(x_ref * MM, x_meas * MM);
            self.state.next_instant += 1;
        }
        self.state.time = end;
        let checked = self.checked();
        match checked.iter().position(|x| !x.is_finite()) {
            None => Ok(()),
            Some(i) => Err(not_finite(CHECKED[i], checked[i])),
        }
    }

    /// The command and estimates a step must leave finite, named in [`CHECKED`].
    #[inline]
    fn checked(&self) -> [f64; 8] {
        let st = &self.state;
        [
            st.command,
            st.r_hat,
            st.posterior[0],
            st.posterior[1],
            st.posterior[2],
            st.prior[0],
            st.prior[1],
            st.prior[2],
        ]
    }

    fn warn(&mut self, message: String) {
        if self.state.warnings.len() < MAX_PENDING_WARNINGS {
            self.state.warnings.push(message);
        } else {
            self.state.dropped_warnings += 1;
        }
    }

    fn control_update(&mut self, r: f64, y: f64) {
        let st = &mut self.state;
        st.history.push(r);
        st.r_hat = st.history.extrapolate();
        st.posterior = self.design.kalman.correct(&st.prior, y);
        let u_prev = st.command;
        let zeta = Vector4::new(st.posterior[0], st.posterior[1], st.posterior[2], u_prev);
        st.estimate = zeta;
        let mpc = &self.design.mpc;
        let unconstrained = mpc.free_prediction(
            &zeta,
            st.r_hat,
            &mut st.predicted_displacement,
            &mut st.predicted_velocity,
        );
        if unconstrained {
            st.fast_path_solves += 1;
            st.constraint_active = false;
            st.last_method = Some(QpMethod::Unconstrained);
            mpc.free_plan(&zeta, st.r_hat, &mut st.plan);
        } else {
            self.constrained_update(&zeta);
        }
        let st = &mut self.state;
        st.command = st.plan[0];
        st.prior = self
            .design
            .kalman
            .predict(&st.posterior, st.command, u_prev);
    }

    /// The plan when the unconstrained minimiser violates a limit (module docs, steps 3 and 4).
    /// Writes the plan and its predictions into the state.
    #[cold]
    fn constrained_update(&mut self, zeta: &Vector4<f64>) {
        self.state.constrained_solves += 1;
        self.state.constraint_active = true;
        match self.solver {
            ConstrainedSolver::ActiveSet => self.active_set_update(zeta),
            ConstrainedSolver::ClarabelOnly => self.clarabel_update(zeta),
        }
    }

    /// The active-set method, clarabel if it fails, the shifted plan if both fail. No allocation
    /// unless clarabel runs or a warning is queued.
    fn active_set_update(&mut self, zeta: &Vector4<f64>) {
        let t = self.state.next_instant as f64 * self.params.control_interval;
        let Controller {
            design,
            state: st,
            scratch,
            ..
        } = self;
        let mpc = &design.mpc;
        mpc.qp_terms(zeta, st.r_hat, &mut scratch.q, &mut scratch.b);
        let outcome = mpc
            .qp()
            .solve(&scratch.q, &scratch.b, &mut scratch.workspace);
        if let Some(iterations) = outcome.active_set.iterations() {
            st.active_set_iterations += iterations as u64;
            st.max_active_set_iterations = st.max_active_set_iterations.max(iterations as u64);
        }
        st.last_method = outcome.method;
        let mut warning = None;
        match outcome.method {
            Some(QpMethod::Unconstrained | QpMethod::ActiveSet) => st.active_set_solves += 1,
            Some(QpMethod::Clarabel) => {
                st.clarabel_runs += 1;
                st.active_set_failures += 1;
                let almost = outcome.clarabel == Some(Ok(SolverStatus::AlmostSolved));
                if almost {
                    st.almost_solved += 1;
                }
                warning = Some(format!(
                    "t = {t:.6} s: the active-set QP solver gave no solution ({:?}); clarabel \
                     solved the update{}",
                    outcome.active_set,
                    if almost {
                        " at reduced accuracy only (AlmostSolved)"
                    } else {
                        ""
                    }
                ));
            }
            None => {
                st.active_set_failures += 1;
                st.solver_failures += 1;
                let clarabel = match &outcome.clarabel {
                    Some(Ok(status)) => {
                        st.clarabel_runs += 1;
                        format!("status {status:?}")
                    }
                    Some(Err(e)) => e.clone(),
                    None => "not run".into(),
                };
                warning = Some(format!(
                    "t = {t:.6} s: MPC solve failed (active set: {:?}; clarabel: {clarabel}); \
                     applying the previous plan shifted by one control interval",
                    outcome.active_set
                ));
            }
        }
        if outcome.method.is_some() {
            st.plan.copy_from_slice(scratch.workspace.solution());
        } else {
            st.plan.rotate_left(1);
            let p = st.plan.len();
            if p > 1 {
                st.plan[p - 1] = st.plan[p - 2];
            }
        }
        mpc.predict_into(
            zeta,
            &st.plan,
            &mut st.predicted_displacement,
            &mut st.predicted_velocity,
        );
        if let Some(message) = warning {
            self.warn(message);
        }
    }

    /// Clarabel for the update ([`ConstrainedSolver::ClarabelOnly`]), the shifted plan if it fails:
    /// the controller before the active-set method, unchanged.
    fn clarabel_update(&mut self, zeta: &Vector4<f64>) {
        let mpc = &self.design.mpc;
        let r_hat = self.state.r_hat;
        self.state.clarabel_runs += 1;
        let t = self.state.next_instant as f64 * self.params.control_interval;
        let q = mpc.linear_term(zeta, r_hat);
        let b = mpc.bounds(zeta);
        let plan = match mpc.qp().solve_clarabel(&q, &b) {
            Ok(s) if s.is_usable() => {
                self.state.last_method = Some(QpMethod::Clarabel);
                if s.status == SolverStatus::AlmostSolved {
                    self.state.almost_solved += 1;
                    self.warn(format!(
                        "t = {t:.6} s: clarabel reached reduced accuracy only (AlmostSolved)"
                    ));
                }
                s.x
            }
            outcome => {
                let reason = match outcome {
                    Ok(ClarabelSolution { status, .. }) => format!("status {status:?}"),
                    Err(e) => e,
                };
                self.state.last_method = None;
                self.state.solver_failures += 1;
                self.warn(format!(
                    "t = {t:.6} s: MPC solve failed ({reason}); applying the previous plan \
                     shifted by one control interval"
                ));
                let old = &self.state.plan;
                DVector::from_fn(old.len(), |i, _| old[(i + 1).min(old.len() - 1)])
            }
        };
        let (y_pred, v_pred) = self.design.mpc.predict(zeta, &plan);
        let st = &mut self.state;
        st.plan.copy_from_slice(plan.as_slice());
        st.predicted_displacement.copy_from_slice(y_pred.as_slice());
        st.predicted_velocity.copy_from_slice(v_pred.as_slice());
    }

    /// The command output after the last step (m).
    pub fn command(&self) -> f64 {
        self.state.command / MM
    }

    /// Time at the end of the last step (s).
    pub fn time(&self) -> f64 {
        self.state.time
    }

    /// Control updates done so far.
    pub fn control_updates(&self) -> u64 {
        self.state.next_instant
    }

    /// The last extrapolated reference r_hat (m).
    pub fn extrapolated_reference(&self) -> f64 {
        self.state.r_hat / MM
    }

    /// The estimate of the measured displacement x_m + d at the last control instant (m).
    pub fn estimated_displacement(&self) -> f64 {
        (self.state.posterior[0] + self.state.posterior[2]) / MM
    }

    /// The estimated actuator velocity at the last control instant (m/s).
    pub fn estimated_velocity(&self) -> f64 {
        self.state.posterior[1] / MM
    }

    /// The estimated output disturbance d at the last control instant (m).
    pub fn estimated_disturbance(&self) -> f64 {
        self.state.posterior[2] / MM
    }

    /// The last plan of P commands (m).
    pub fn plan(&self) -> Vec<f64> {
        self.state.plan.iter().map(|u| u / MM).collect()
    }

    /// Predicted measured displacement under the last plan at k+1..k+P (m).
    pub fn predicted_displacements(&self) -> Vec<f64> {
        self.state
            .predicted_displacement
            .iter()
            .map(|y| y / MM)
            .collect()
    }

    /// Predicted actuator velocity under the last plan at k+1..k+P (m/s).
    pub fn predicted_velocities(&self) -> Vec<f64> {
        self.state
            .predicted_velocity
            .iter()
            .map(|v| v / MM)
            .collect()
    }

    /// Control updates for which no solver gave a usable solution (a safe command was applied
    /// instead).
    pub fn solver_failures(&self) -> u64 {
        self.state.solver_failures
    }

    /// Clarabel solves accepted at reduced accuracy (`AlmostSolved`).
    pub fn almost_solved(&self) -> u64 {
        self.state.almost_solved
    }

    /// True when the last control update had an active constraint (the unconstrained optimum
    /// violated one, so the constrained QP was solved).
    pub fn constraint_active(&self) -> bool {
        self.state.constraint_active
    }

    /// The QP of the last control update, for diagnostics and tests: its linear term q (length P)
    /// and bounds b (length 4P: stroke rows in mm, velocity rows in mm/s), with the fixed H and A of
    /// [`Controller::mpc`]`().qp()`. Exactly the q and b the active-set method was given when that
    /// update was constrained.
    pub fn last_qp(&self) -> (Vec<f64>, Vec<f64>) {
        let qp = self.design.mpc.qp();
        let (mut q, mut b) = (vec![0.0; qp.variables()], vec![0.0; qp.constraint_count()]);
        self.design
            .mpc
            .qp_terms(&self.state.estimate, self.state.r_hat, &mut q, &mut b);
        (q, b)
    }

    /// The method that solved the last control update's QP; `None` before the first update and
    /// after an update with no usable solution.
    pub fn last_method(&self) -> Option<QpMethod> {
        self.state.last_method
    }

    /// Control updates solved by the fast path (unconstrained optimum feasible).
    pub fn fast_path_solves(&self) -> u64 {
        self.state.fast_path_solves
    }

    /// Control updates that needed the constrained QP (the unconstrained optimum violated a limit),
    /// whatever solved them. The FMU reports this count as `clarabel_solves`, its name from before
    /// the active-set solver.
    pub fn constrained_solves(&self) -> u64 {
        self.state.constrained_solves
    }

    /// Constrained updates solved by the active-set method.
    pub fn active_set_solves(&self) -> u64 {
        self.state.active_set_solves
    }

    /// Constrained updates where clarabel ran: the active-set method's fallback, or every one with
    /// [`ConstrainedSolver::ClarabelOnly`].
    pub fn clarabel_runs(&self) -> u64 {
        self.state.clarabel_runs
    }

    /// Constrained updates where the active-set method gave no verified solution (then clarabel
    /// ran).
    pub fn active_set_failures(&self) -> u64 {
        self.state.active_set_failures
    }

    /// Active-set iterations (constraint additions plus drops): the total over all constrained
    /// updates and the most in one.
    pub fn active_set_iterations(&self) -> (u64, u64) {
        (
            self.state.active_set_iterations,
            self.state.max_active_set_iterations,
        )
    }

    /// Takes the queued warnings (solver failures, reduced accuracy) for the FMU layer to log.
    pub fn take_warnings(&mut self) -> Vec<String> {
        let mut out = std::mem::take(&mut self.state.warnings);
        if self.state.dropped_warnings > 0 {
            out.push(format!(
                "{} further controller warnings were dropped",
                self.state.dropped_warnings
            ));
            self.state.dropped_warnings = 0;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn control_instants_every_fourth_step() {
        let mut c = Controller::new(&ControllerParams::NOMINAL).unwrap();
        let h = 1.0 / 4096.0;
        let mut updates_at = Vec::new();
        for n in 0..16 {
            let before = c.control_updates();
            c.step(0.001, 0.0, h).unwrap();
            if c.control_updates() > before {
                updates_at.push(n);
            }
        }
        assert_eq!(updates_at, vec![0, 4, 8, 12]);
        // A step of two control intervals covers two instants.
        c.step(0.001, 0.0, 2.0 / 1024.0).unwrap();
        assert_eq!(c.control_updates(), 6);
    }

    /// Steps that are not a divisor of the control interval: an update at every instant the step
    /// covers, none twice.
    #[test]
    fn control_instants_with_other_step_sizes() {
        for h in [1e-4, 3e-4, 2.5 / 1024.0] {
            let mut c = Controller::new(&ControllerParams::NOMINAL).unwrap();
            let steps = (0.1 / h) as usize;
            for _ in 0..steps {
                c.step(0.0, 0.0, h).unwrap();
            }
            let end = steps as f64 * h;
            // Instants k T with k T < end.
            let expected = (end * 1024.0).ceil() as u64;
            assert_eq!(c.control_updates(), expected, "h = {h}");
        }
    }

    #[test]
    fn controller_can_move_between_threads() {
        fn assert_send_sync<T: Send + Sync>() {}
        assert_send_sync::<Controller>();
    }

    #[test]
    fn a_value_left_non_finite_by_a_step_is_named() {
        let mut c = Controller::new(&ControllerParams::NOMINAL).unwrap();
        let h = 1.0 / 4096.0;
        c.step(0.0, 0.0, h).unwrap(); // the update at t = 0
        c.state.r_hat = f64::NAN; // no update in the next step (the next one is at 4 h)
        let e = c.step(0.0, 0.0, h).unwrap_err();
        assert_eq!(
            e,
            "the extrapolated reference r_hat is NaN, not finite (the controller left its domain)"
        );
    }

    #[test]
    fn bad_inputs_are_errors() {
        let mut c = Controller::new(&ControllerParams::NOMINAL).unwrap();
        assert!(c.step(0.0, 0.0, 0.0).unwrap_err().contains('h'));
        assert!(c.step(f64::NAN, 0.0, 1e-3).unwrap_err().contains("x_ref"));
        assert!(
            c.step(0.0, f64::INFINITY, 1e-3)
                .unwrap_err()
                .contains("x_meas")
        );
        let bad = ControllerParams {
            extrapolation_delay: 1e-3,
            ..ControllerParams::NOMINAL
        };
        assert!(
            Controller::new(&bad)
                .unwrap_err()
                .contains("extrapolation_delay")
        );
    }
}
