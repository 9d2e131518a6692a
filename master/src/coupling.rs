//! The Jacobi fixed-step co-simulation (docs/model.md sections 5 to 7), in libcosim's parts:
//!
//! - the **wiring** ([`Coupling::new`]): units and connections, resolved once into typed
//!   exchange buffers (Real, Integer and Boolean values; a connection joins two variables of
//!   one type);
//! - the **algorithm** ([`Coupling::run_observed`]): fixed-step Jacobi on a base step `h`, time
//!   counted in integer ticks of `h` (t_k = k h). At each communication point the master reads
//!   the outputs of every unit due at that tick, shows them to the observers, routes them, lets
//!   the manipulators change routed values, sets the due units' inputs and steps each due unit.
//!   A unit with decimation `d` ([`Coupling::set_decimation`]) is due every `d` ticks and
//!   steps `d h` (its last step is shortened to end with the run); between its points its
//!   outputs are held. The default `d = 1` for every unit is the plain 4096 Hz scheme;
//! - **observers** ([`Observer`]): see chosen variables at every tick; [`TimeSeries`] records
//!   the study's signals (the series of `srths run` and the campaign's QoIs);
//! - **manipulators** ([`Manipulator`]): overrides and scheduled events on routed inputs;
//!   [`ScheduledOverride`] holds an input at a value over a window of time.
//!
//! Generic over [`Substructure`]. The loop allocates nothing: every buffer is sized before it.

use crate::study::{Connection, Port, Signal};
use crate::substructure::{Direction, Substructure, ValueType, VarHandle};
use anyhow::{Context, Result, bail};

/// Time as a whole number of base steps: tick k is t_k = k h.
pub type Tick = u64;

/// Where a value lives in the read buffers: unit, type and slot in that unit's outputs of
/// that type.
#[derive(Clone, Copy, Debug)]
struct Slot {
    unit: usize,
    ty: ValueType,
    index: usize,
}

/// Handles and values of one type, for one call per type.
#[derive(Default)]
struct Exchange<T> {
    handles: Vec<VarHandle>,
    values: Vec<T>,
}

/// Per-unit exchange buffers, resolved once.
#[derive(Default)]
struct UnitPlan {
    out_names: Vec<(String, ValueType)>,
    out_real: Exchange<f64>,
    out_integer: Exchange<i32>,
    out_boolean: Exchange<bool>,
    in_real: Exchange<f64>,
    in_integer: Exchange<i32>,
    in_boolean: Exchange<bool>,
    /// Due every `decimation` ticks.
    decimation: Tick,
    /// During a run: the next tick the unit is due at, and whether it is due at this one
    /// (one comparison per unit and tick, not a division per unit and call).
    next_due: Tick,
    due: bool,
    /// During a run: whether the unit has Real inputs, and Integer or Boolean inputs and
    /// outputs (one test each per tick instead of one per list).
    real_in: bool,
    typed_in: bool,
    typed_out: bool,
}

impl UnitPlan {
    /// Fixes the run's flags from the lists.
    fn start(&mut self) {
        self.next_due = 0;
        self.real_in = !self.in_real.handles.is_empty();
        self.typed_in = !(self.in_integer.handles.is_empty() && self.in_boolean.handles.is_empty());
        self.typed_out =
            !(self.out_integer.handles.is_empty() && self.out_boolean.handles.is_empty());
    }

    /// The value in `slot` as an f64 (Booleans as 0 or 1), for observers.
    fn value(&self, slot: Slot) -> f64 {
        match slot.ty {
            ValueType::Real => self.out_real.values[slot.index],
            ValueType::Integer => f64::from(self.out_integer.values[slot.index]),
            ValueType::Boolean => f64::from(u8::from(self.out_boolean.values[slot.index])),
        }
    }
}

/// A connection resolved to buffers of one type: source unit and output slot, destination
/// unit and input slot.
#[derive(Clone, Copy, Debug)]
struct Route {
    from_unit: usize,
    from_index: usize,
    unit: usize,
    index: usize,
}

/// The connections, one list per type (the loop copies each list without a type test).
#[derive(Default)]
struct Routes {
    real: Vec<Route>,
    integer: Vec<Route>,
    boolean: Vec<Route>,
}

/// Recorded signals: `time` (s) and one column per probe, sampled at t_k, k = 0..=n.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Series {
    /// Column names (the signals' `column`).
    pub names: Vec<String>,
    /// Sample times (s).
    pub time: Vec<f64>,
    /// One vector per probe, aligned with `time`.
    pub columns: Vec<Vec<f64>>,
}

impl Series {
    /// The column called `name`.
    pub fn column(&self, name: &str) -> Result<&[f64]> {
        match self.names.iter().position(|n| *n == name) {
            Some(i) => Ok(&self.columns[i]),
            None => bail!("no recorded signal {name:?} (recorded: {:?})", self.names),
        }
    }
}

/// Something that watches variables at every communication point (libcosim's observer).
pub trait Observer {
    /// The variables it watches, resolved once when the run starts.
    fn watches(&self) -> Vec<Port>;
    /// The run will have `n_steps` steps of `h` s: reserve here (the loop must not allocate).
    fn start(&mut self, n_steps: usize, h: f64);
    /// The watched values at tick `tick` (t = `t` s), in [`Observer::watches`] order;
    /// Integers and Booleans (0 or 1) as f64.
    fn observe(&mut self, tick: Tick, t: f64, values: &[f64]);
}

/// The observer that records signals into a [`Series`].
pub struct TimeSeries {
    signals: Vec<Port>,
    series: Series,
}

impl TimeSeries {
    /// Records `signals`, each into its column.
    pub fn new(signals: &[Signal]) -> TimeSeries {
        TimeSeries {
            signals: signals.iter().map(|s| s.port.clone()).collect(),
            series: Series {
                names: signals.iter().map(|s| s.column.clone()).collect(),
                time: Vec::new(),
                columns: vec![Vec::new(); signals.len()],
            },
        }
    }

    /// The recorded series.
    pub fn into_series(self) -> Series {
        self.series
    }
}

impl Observer for TimeSeries {
    fn watches(&self) -> Vec<Port> {
        self.signals.clone()
    }
    fn start(&mut self, n_steps: usize, _h: f64) {
        self.series.time = Vec::with_capacity(n_steps + 1);
        // One allocation per column, each of its final length (cloning a Vec does not keep
        // its capacity, so `vec![Vec::with_capacity(..); k]` would not do).
        for c in &mut self.series.columns {
            *c = Vec::with_capacity(n_steps + 1);
        }
    }
    fn observe(&mut self, _tick: Tick, t: f64, values: &[f64]) {
        self.series.time.push(t);
        for (c, &v) in self.series.columns.iter_mut().zip(values) {
            c.push(v);
        }
    }
}

/// Something that changes routed input values before they are set (libcosim's
/// manipulator): an override, a scheduled event such as a sensor fault.
pub trait Manipulator: Send {
    /// The Real inputs it acts on; each must be fed by a connection.
    fn targets(&self) -> Vec<Port>;
    /// At tick `tick` (t = `t` s), after routing: `values[i]` is the value routed to target
    /// `i`, which the manipulator may replace.
    fn manipulate(&mut self, tick: Tick, t: f64, values: &mut [f64]);
}

/// Holds a Real input at `value` from tick `from` up to (not including) tick `until`: the
/// connection that feeds it is overridden in that window.
#[derive(Clone, Debug, PartialEq)]
pub struct ScheduledOverride {
    /// The input.
    pub input: Port,
    /// The value it is held at (its unit's).
    pub value: f64,
    /// First tick of the window.
    pub from: Tick,
    /// First tick after the window.
    pub until: Tick,
}

impl Manipulator for ScheduledOverride {
    fn targets(&self) -> Vec<Port> {
        vec![self.input.clone()]
    }
    fn manipulate(&mut self, tick: Tick, _t: f64, values: &mut [f64]) {
        if (self.from..self.until).contains(&tick) {
            values[0] = self.value;
        }
    }
}

/// A manipulator with its targets resolved: (unit, Real input slot) each, and a buffer.
struct Manipulation {
    manipulator: Box<dyn Manipulator>,
    targets: Vec<(usize, usize)>,
    values: Vec<f64>,
}

/// The step `h` (s) as a whole number of nanoseconds, if it is one. Such a step is counted as
/// libcosim counts it: t_k = (k h_ns) / 1e9 s and h_k = t_{k+1} - t_k (`cosim::to_double_time_point`
/// and `to_double_duration`), so that a run at libcosim's 244140 ns is libcosim's bit for bit.
/// Any other step (2^-12 s is 244140.625 ns) gives t_k = k h and h_k = h.
fn whole_nanoseconds(h: f64) -> Option<f64> {
    let ns = (h * 1e9).round();
    (ns >= 1.0 && ns < 2f64.powi(53) && ns / 1e9 == h).then_some(ns)
}

/// The time of tick `k` (s) for a base step of `h` s (see [`whole_nanoseconds`]).
fn clock(k: Tick, h: f64, ns: Option<f64>) -> f64 {
    match ns {
        Some(ns) => k as f64 * ns / 1e9,
        None => k as f64 * h,
    }
}

/// A set of units wired for a Jacobi run.
pub struct Coupling {
    units: Vec<Box<dyn Substructure>>,
    plans: Vec<UnitPlan>,
    routes: Routes,
    probes: Vec<Signal>,
    manipulations: Vec<Manipulation>,
}

fn unit_index(units: &[Box<dyn Substructure>], port: &Port) -> Result<usize> {
    units
        .iter()
        .position(|u| u.name() == port.unit)
        .with_context(|| format!("the wiring names unit {:?}, which is not loaded", port.unit))
}

fn type_name(ty: ValueType) -> &'static str {
    match ty {
        ValueType::Real => "Real",
        ValueType::Integer => "Integer",
        ValueType::Boolean => "Boolean",
    }
}

impl Coupling {
    /// Resolves the wiring against the units. Every connection's endpoints must exist and
    /// have one type, and no input may be fed twice. `probes` are the signals that
    /// [`Coupling::run`] records.
    pub fn new(
        units: Vec<Box<dyn Substructure>>,
        connections: &[Connection],
        probes: &[Signal],
    ) -> Result<Coupling> {
        let mut c = Coupling {
            plans: units
                .iter()
                .map(|_| UnitPlan {
                    decimation: 1,
                    ..UnitPlan::default()
                })
                .collect(),
            units,
            routes: Routes::default(),
            probes: probes.to_vec(),
            manipulations: Vec::new(),
        };
        let mut fed: Vec<Port> = Vec::new();
        for conn in connections {
            let from = c.read_slot(&conn.from)?;
            if fed.contains(&conn.to) {
                bail!("input {} is fed by two connections", conn.to);
            }
            fed.push(conn.to.clone());
            let unit = unit_index(&c.units, &conn.to)?;
            let (handle, ty) = c.units[unit].variable(&conn.to.var, Direction::Input)?;
            if ty != from.ty {
                bail!(
                    "connection {} -> {}: a {} output cannot feed a {} input",
                    conn.from,
                    conn.to,
                    type_name(from.ty),
                    type_name(ty)
                );
            }
            let plan = &mut c.plans[unit];
            let (index, routes) = match ty {
                ValueType::Real => (
                    push(&mut plan.in_real, handle, f64::NAN),
                    &mut c.routes.real,
                ),
                ValueType::Integer => {
                    (push(&mut plan.in_integer, handle, 0), &mut c.routes.integer)
                }
                ValueType::Boolean => (
                    push(&mut plan.in_boolean, handle, false),
                    &mut c.routes.boolean,
                ),
            };
            routes.push(Route {
                from_unit: from.unit,
                from_index: from.index,
                unit,
                index,
            });
        }
        for p in probes {
            c.read_slot(&p.port)?;
        }
        Ok(c)
    }

    /// The read slot of output `port`, added to its unit's plan on first use.
    fn read_slot(&mut self, port: &Port) -> Result<Slot> {
        let unit = unit_index(&self.units, port)?;
        let plan = &mut self.plans[unit];
        if let Some(i) = plan.out_names.iter().position(|(n, _)| *n == port.var) {
            let ty = plan.out_names[i].1;
            let index = plan.out_names[..i].iter().filter(|(_, t)| *t == ty).count();
            return Ok(Slot { unit, ty, index });
        }
        let (handle, ty) = self.units[unit].variable(&port.var, Direction::Output)?;
        let index = match ty {
            ValueType::Real => push(&mut plan.out_real, handle, f64::NAN),
            ValueType::Integer => push(&mut plan.out_integer, handle, 0),
            ValueType::Boolean => push(&mut plan.out_boolean, handle, false),
        };
        plan.out_names.push((port.var.clone(), ty));
        Ok(Slot { unit, ty, index })
    }

    /// Steps unit `unit` every `factor` base steps (a multi-rate Jacobi scheme), with steps of
    /// `factor h`; between its communication points its outputs are held and its inputs are
    /// not set.
    pub fn set_decimation(&mut self, unit: &str, factor: u32) -> Result<()> {
        if factor == 0 {
            bail!("unit {unit}: the decimation factor must be at least 1");
        }
        let u = unit_index(&self.units, &Port::new(unit, ""))?;
        self.plans[u].decimation = Tick::from(factor);
        Ok(())
    }

    /// Adds a manipulator; its targets must be Real inputs fed by a connection.
    pub fn add_manipulator(&mut self, manipulator: Box<dyn Manipulator>) -> Result<()> {
        let mut targets = Vec::new();
        for port in manipulator.targets() {
            let unit = unit_index(&self.units, &port)?;
            let (handle, ty) = self.units[unit].variable(&port.var, Direction::Input)?;
            let plan = &self.plans[unit];
            let slot = match ty {
                ValueType::Real => plan.in_real.handles.iter().position(|h| *h == handle),
                _ => bail!(
                    "{port} is a {} input; overrides act on Reals",
                    type_name(ty)
                ),
            };
            let Some(index) = slot else {
                bail!("{port} is not fed by a connection, so there is nothing to override");
            };
            targets.push((unit, index));
        }
        self.manipulations.push(Manipulation {
            values: vec![0.0; targets.len()],
            targets,
            manipulator,
        });
        Ok(())
    }

    /// The unit names, in the order a [`StepTimer`] numbers them.
    pub fn unit_names(&self) -> Vec<String> {
        self.units.iter().map(|u| u.name().to_string()).collect()
    }

    /// Runs `n_steps` Jacobi steps of `h` seconds from t = 0 and returns the probes sampled at
    /// t_k = k h, k = 0..=n_steps. Any unit error or non-finite output stops the run with a
    /// message naming the unit, the variable and the time.
    pub fn run(&mut self, n_steps: usize, h: f64) -> Result<Series> {
        self.run_timed(n_steps, h, &mut Untimed)
    }

    /// [`Coupling::run`] with `timer` told when each step begins and ends and when each unit's
    /// call returns (the real-time mode paces and measures the loop this way).
    pub fn run_timed<T: StepTimer>(
        &mut self,
        n_steps: usize,
        h: f64,
        timer: &mut T,
    ) -> Result<Series> {
        let mut series = TimeSeries::new(&self.probes);
        self.run_observed(n_steps, h, timer, &mut [&mut series])?;
        Ok(series.into_series())
    }

    /// The algorithm: `n_steps` Jacobi steps of `h` s from t = 0, shown to `observers` at
    /// every tick 0..=n_steps.
    pub fn run_observed<T: StepTimer>(
        &mut self,
        n_steps: usize,
        h: f64,
        timer: &mut T,
        observers: &mut [&mut dyn Observer],
    ) -> Result<()> {
        let mut watched: Vec<(Vec<Slot>, Vec<f64>)> = Vec::with_capacity(observers.len());
        for o in observers.iter_mut() {
            let slots = o
                .watches()
                .iter()
                .map(|p| self.read_slot(p))
                .collect::<Result<Vec<_>>>()?;
            o.start(n_steps, h);
            let values = vec![0.0; slots.len()];
            watched.push((slots, values));
        }
        let end = n_steps as Tick;
        let ns = whole_nanoseconds(h);
        for plan in &mut self.plans {
            plan.start();
        }
        for k in 0..end {
            let t = clock(k, h, ns);
            timer.begin(k as usize)?;
            // Marks the units due at tick k (and when each is due next) and reads them.
            self.read_where(
                |plan| {
                    plan.due = plan.next_due == k;
                    if plan.due {
                        plan.next_due = k + plan.decimation;
                    }
                    plan.due
                },
                t,
                timer,
            )?;
            self.show(observers, &mut watched, k, t);
            let p = &mut self.plans;
            for r in &self.routes.real {
                p[r.unit].in_real.values[r.index] = p[r.from_unit].out_real.values[r.from_index];
            }
            for r in &self.routes.integer {
                p[r.unit].in_integer.values[r.index] =
                    p[r.from_unit].out_integer.values[r.from_index];
            }
            for r in &self.routes.boolean {
                p[r.unit].in_boolean.values[r.index] =
                    p[r.from_unit].out_boolean.values[r.from_index];
            }
            for m in &mut self.manipulations {
                for (v, &(u, i)) in m.values.iter_mut().zip(&m.targets) {
                    *v = self.plans[u].in_real.values[i];
                }
                m.manipulator.manipulate(k, t, &mut m.values);
                for (&v, &(u, i)) in m.values.iter().zip(&m.targets) {
                    self.plans[u].in_real.values[i] = v;
                }
            }
            timer.master();
            // Each due unit is set, then stepped: its inputs were all routed above, so the
            // order of the units' calls does not change what any unit sees (Jacobi).
            for (u, (unit, plan)) in self.units.iter_mut().zip(&self.plans).enumerate() {
                if plan.due {
                    if plan.real_in || plan.typed_in {
                        set_inputs(unit.as_mut(), plan).with_context(|| {
                            format!("setting the inputs of {} at t = {t} s", unit.name())
                        })?;
                        timer.unit(u);
                    }
                    let ticks = plan.decimation.min(end - k);
                    let h_k = match ns {
                        Some(_) => clock(k + ticks, h, ns) - t,
                        // (the common case, d = 1: h itself, without the conversion)
                        None if ticks == 1 => h,
                        None => ticks as f64 * h,
                    };
                    unit.step(t, h_k)
                        .with_context(|| format!("stepping {} from t = {t} s", unit.name()))?;
                    timer.unit(u);
                }
            }
            timer.end(k as usize)?;
        }
        let t_end = clock(end, h, ns);
        // Every unit is at its communication point at the end (its last step was shortened).
        self.read_where(|_| true, t_end, &mut Untimed)?;
        self.show(observers, &mut watched, end, t_end);
        Ok(())
    }

    #[inline(always)]
    fn show(
        &self,
        observers: &mut [&mut dyn Observer],
        watched: &mut [(Vec<Slot>, Vec<f64>)],
        k: Tick,
        t: f64,
    ) {
        for (o, (slots, values)) in observers.iter_mut().zip(watched.iter_mut()) {
            for (v, s) in values.iter_mut().zip(slots.iter()) {
                *v = self.plans[s.unit].value(*s);
            }
            o.observe(k, t, values);
        }
    }

    /// Reads the outputs of the units for which `due` (which may mark the plan) says so.
    fn read_where<T: StepTimer>(
        &mut self,
        due: impl Fn(&mut UnitPlan) -> bool,
        t: f64,
        timer: &mut T,
    ) -> Result<()> {
        for (u, (unit, plan)) in self.units.iter_mut().zip(&mut self.plans).enumerate() {
            if !due(plan) {
                continue;
            }
            get_outputs(unit.as_mut(), plan)
                .with_context(|| format!("reading the outputs of {} at t = {t} s", unit.name()))?;
            timer.unit(u);
            if let Some(i) = plan.out_real.values.iter().position(|v| !v.is_finite()) {
                let name = &plan
                    .out_names
                    .iter()
                    .filter(|(_, ty)| *ty == ValueType::Real)
                    .nth(i)
                    .expect("one name per Real slot")
                    .0;
                bail!(
                    "output {}.{name} is not finite ({}) at t = {t} s",
                    unit.name(),
                    plan.out_real.values[i]
                );
            }
        }
        Ok(())
    }
}

fn push<T>(e: &mut Exchange<T>, handle: VarHandle, value: T) -> usize {
    e.handles.push(handle);
    e.values.push(value);
    e.handles.len() - 1
}

fn get_outputs(unit: &mut dyn Substructure, plan: &mut UnitPlan) -> Result<()> {
    unit.get_outputs(&plan.out_real.handles, &mut plan.out_real.values)?;
    if plan.typed_out {
        if !plan.out_integer.handles.is_empty() {
            unit.get_integers(&plan.out_integer.handles, &mut plan.out_integer.values)?;
        }
        if !plan.out_boolean.handles.is_empty() {
            unit.get_booleans(&plan.out_boolean.handles, &mut plan.out_boolean.values)?;
        }
    }
    Ok(())
}

fn set_inputs(unit: &mut dyn Substructure, plan: &UnitPlan) -> Result<()> {
    if plan.real_in {
        unit.set_inputs(&plan.in_real.handles, &plan.in_real.values)?;
    }
    if plan.typed_in {
        if !plan.in_integer.handles.is_empty() {
            unit.set_integers(&plan.in_integer.handles, &plan.in_integer.values)?;
        }
        if !plan.in_boolean.handles.is_empty() {
            unit.set_booleans(&plan.in_boolean.handles, &plan.in_boolean.values)?;
        }
    }
    Ok(())
}

/// What a coupled loop tells about its timing (see [`Coupling::run_timed`]). Units are
/// numbered in the coupling's order ([`Coupling::unit_names`]).
pub trait StepTimer {
    /// Step `k` is about to start (a paced loop waits here for its release); an error stops
    /// the run.
    fn begin(&mut self, k: usize) -> Result<()>;
    /// Unit `u`'s call just returned: the time since the last mark was that unit's.
    fn unit(&mut self, u: usize);
    /// The master's own work (routing the values) just ended.
    fn master(&mut self);
    /// Step `k` is done; an error stops the run.
    fn end(&mut self, k: usize) -> Result<()>;
}

/// No timing: the plain loop.
pub struct Untimed;

impl StepTimer for Untimed {
    #[inline(always)]
    fn begin(&mut self, _: usize) -> Result<()> {
        Ok(())
    }
    #[inline(always)]
    fn unit(&mut self, _: usize) {}
    #[inline(always)]
    fn master(&mut self) {}
    #[inline(always)]
    fn end(&mut self, _: usize) -> Result<()> {
        Ok(())
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::substructure::resolve;

    /// A one-step delay: output y_k = u_{k-1} (y_0 = initial), optionally scaled.
    pub(crate) struct Delay {
        pub name: &'static str,
        pub y: f64,
        pub u: f64,
        pub gain: f64,
    }

    impl Substructure for Delay {
        fn name(&self) -> &str {
            self.name
        }
        fn input(&self, var: &str) -> Result<VarHandle> {
            resolve(self.name, "input", &["u"], var)
        }
        fn output(&self, var: &str) -> Result<VarHandle> {
            resolve(self.name, "output", &["y"], var)
        }
        fn set_inputs(&mut self, _: &[VarHandle], v: &[f64]) -> Result<()> {
            self.u = v[0];
            Ok(())
        }
        fn get_outputs(&mut self, _: &[VarHandle], v: &mut [f64]) -> Result<()> {
            v[0] = self.y;
            Ok(())
        }
        fn step(&mut self, _: f64, _: f64) -> Result<()> {
            self.y = self.gain * self.u;
            Ok(())
        }
    }

    fn delay(name: &'static str, gain: f64) -> Box<dyn Substructure> {
        Box::new(Delay {
            name,
            y: 0.0,
            u: 0.0,
            gain,
        })
    }

    fn port(unit: &str, var: &str) -> Port {
        Port::new(unit, var)
    }

    fn probe(column: &str, port: Port) -> Signal {
        Signal {
            column: column.into(),
            port,
            at: crate::study::Loc::cli("test"),
        }
    }

    #[test]
    fn jacobi_delays_each_hop_by_one_step() {
        // ground -> a -> b: Jacobi reads all outputs before any step, so b sees the ground two
        // steps late (Gauss-Seidel would give one).
        let accel: Vec<f64> = (0..10).map(|k| (k * k) as f64).collect();
        let units = vec![
            delay("b", 1.0),
            Box::new(crate::substructure::GroundMotionUnit::new(
                std::sync::Arc::new(accel),
            )) as Box<dyn Substructure>,
            delay("a", 2.0),
        ];
        let conns = [
            Connection {
                from: port("excitation", "a_g"),
                to: port("a", "u"),
            },
            Connection {
                from: port("a", "y"),
                to: port("b", "u"),
            },
        ];
        let probes = [
            probe("g", port("excitation", "a_g")),
            probe("b", port("b", "y")),
        ];
        let mut c = Coupling::new(units, &conns, &probes).unwrap();
        let s = c.run(9, 1.0).unwrap();
        assert_eq!(s.time.len(), 10);
        let b = s.column("b").unwrap();
        for (k, bk) in b.iter().enumerate().skip(2) {
            assert_eq!(*bk, 2.0 * ((k - 2) * (k - 2)) as f64);
        }
        assert_eq!(&b[..2], &[0.0, 0.0]);
    }

    #[test]
    fn wiring_errors_are_named() {
        let conns = [Connection {
            from: port("a", "y"),
            to: port("nope", "u"),
        }];
        let e = Coupling::new(vec![delay("a", 1.0)], &conns, &[])
            .err()
            .unwrap();
        assert!(e.to_string().contains("nope"), "{e}");
        let conns = [Connection {
            from: port("a", "z"),
            to: port("a", "u"),
        }];
        let e = Coupling::new(vec![delay("a", 1.0)], &conns, &[])
            .err()
            .unwrap();
        assert!(e.to_string().contains("\"z\""), "{e}");
        let twice = [
            Connection {
                from: port("a", "y"),
                to: port("b", "u"),
            },
            Connection {
                from: port("a", "y"),
                to: port("b", "u"),
            },
        ];
        let e = Coupling::new(vec![delay("a", 1.0), delay("b", 1.0)], &twice, &[])
            .err()
            .unwrap();
        assert!(e.to_string().contains("two connections"), "{e}");
    }

    #[test]
    fn non_finite_outputs_stop_the_run_with_the_unit_and_time() {
        // a feeds itself with gain 1e300: it overflows to inf at step 3.
        let conns = [Connection {
            from: port("a", "y"),
            to: port("a", "u"),
        }];
        let mut u = Delay {
            name: "a",
            y: 1e300,
            u: 0.0,
            gain: 1e300,
        };
        u.y = 1.0;
        let mut c = Coupling::new(vec![Box::new(u)], &conns, &[]).unwrap();
        let e = c.run(5, 0.5).unwrap_err().to_string();
        assert!(e.contains("a.y") && e.contains("t = 1 s"), "{e}");
    }

    /// Records every call: (tick of the step, h) and the inputs it was set; output `y` = the
    /// number of steps taken so far, `n` (Integer) the same, `odd` (Boolean) its parity; input
    /// `u` (Real), `m` (Integer), `b` (Boolean).
    #[derive(Default)]
    struct Probe {
        name: &'static str,
        steps: Vec<(f64, f64)>,
        reals: Vec<f64>,
        integers: Vec<i32>,
        booleans: Vec<bool>,
    }

    struct Shared(std::sync::Arc<std::sync::Mutex<Probe>>);

    impl Substructure for Shared {
        fn name(&self) -> &str {
            self.0.lock().unwrap().name
        }
        fn input(&self, var: &str) -> Result<VarHandle> {
            resolve(self.name(), "input", &["u"], var)
        }
        fn output(&self, var: &str) -> Result<VarHandle> {
            resolve(self.name(), "output", &["y"], var)
        }
        fn variable(&self, var: &str, dir: Direction) -> Result<(VarHandle, ValueType)> {
            let names: &[(&str, ValueType)] = match dir {
                Direction::Input => &[
                    ("u", ValueType::Real),
                    ("m", ValueType::Integer),
                    ("b", ValueType::Boolean),
                ],
                Direction::Output => &[
                    ("y", ValueType::Real),
                    ("n", ValueType::Integer),
                    ("odd", ValueType::Boolean),
                ],
            };
            match names.iter().position(|(n, _)| *n == var) {
                Some(i) => Ok((VarHandle(i as u32), names[i].1)),
                None => bail!("unit {} has no {var:?}", self.name()),
            }
        }
        fn set_inputs(&mut self, _: &[VarHandle], v: &[f64]) -> Result<()> {
            self.0.lock().unwrap().reals.push(v[0]);
            Ok(())
        }
        fn get_outputs(&mut self, h: &[VarHandle], v: &mut [f64]) -> Result<()> {
            v[..h.len()].fill(self.0.lock().unwrap().steps.len() as f64);
            Ok(())
        }
        fn set_integers(&mut self, _: &[VarHandle], v: &[i32]) -> Result<()> {
            self.0.lock().unwrap().integers.push(v[0]);
            Ok(())
        }
        fn get_integers(&mut self, h: &[VarHandle], v: &mut [i32]) -> Result<()> {
            v[..h.len()].fill(self.0.lock().unwrap().steps.len() as i32);
            Ok(())
        }
        fn set_booleans(&mut self, _: &[VarHandle], v: &[bool]) -> Result<()> {
            self.0.lock().unwrap().booleans.push(v[0]);
            Ok(())
        }
        fn get_booleans(&mut self, h: &[VarHandle], v: &mut [bool]) -> Result<()> {
            v[..h.len()].fill(self.0.lock().unwrap().steps.len() % 2 == 1);
            Ok(())
        }
        fn step(&mut self, t: f64, h: f64) -> Result<()> {
            self.0.lock().unwrap().steps.push((t, h));
            Ok(())
        }
    }

    fn shared(
        name: &'static str,
    ) -> (
        Box<dyn Substructure>,
        std::sync::Arc<std::sync::Mutex<Probe>>,
    ) {
        let p = std::sync::Arc::new(std::sync::Mutex::new(Probe {
            name,
            ..Probe::default()
        }));
        (Box::new(Shared(p.clone())), p)
    }

    fn conn(from: &str, to: &str) -> Connection {
        Connection {
            from: Port::parse(from).unwrap(),
            to: Port::parse(to).unwrap(),
        }
    }

    #[test]
    fn a_decimated_unit_steps_every_d_ticks_and_its_outputs_are_held() {
        // a (every tick) feeds b (every 3rd tick) and b feeds a, over 10 ticks of 0.5 s.
        let (a, pa) = shared("a");
        let (b, pb) = shared("b");
        let mut c = Coupling::new(
            vec![a, b],
            &[conn("a.y", "b.u"), conn("b.y", "a.u")],
            &[probe("by", port("b", "y"))],
        )
        .unwrap();
        c.set_decimation("b", 3).unwrap();
        let s = c.run(10, 0.5).unwrap();
        let pb = pb.lock().unwrap();
        // Due at ticks 0, 3, 6, 9; the last step is shortened to end at tick 10.
        assert_eq!(pb.steps, [(0.0, 1.5), (1.5, 1.5), (3.0, 1.5), (4.5, 0.5)]);
        // b's input is a's output at b's points: a has taken k steps at tick k.
        assert_eq!(pb.reals, [0.0, 3.0, 6.0, 9.0]);
        // a sees b's output held between b's points.
        let pa = pa.lock().unwrap();
        assert_eq!(pa.steps.len(), 10);
        assert_eq!(pa.reals, [0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 2.0, 2.0, 2.0, 3.0]);
        assert_eq!(
            s.column("by").unwrap(),
            [0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 2.0, 2.0, 2.0, 3.0, 4.0]
        );
        assert_eq!(s.time.len(), 11);
        drop((pa, pb)); // the unit's name takes its lock
        assert!(c.set_decimation("b", 0).is_err());
        assert!(c.set_decimation("zz", 2).is_err());
    }

    #[test]
    fn integer_and_boolean_values_are_routed_and_observed_and_types_must_match() {
        let (a, _) = shared("a");
        let (b, pb) = shared("b");
        let mut c = Coupling::new(
            vec![a, b],
            &[conn("a.n", "b.m"), conn("a.odd", "b.b")],
            &[probe("n", port("a", "n")), probe("odd", port("a", "odd"))],
        )
        .unwrap();
        let s = c.run(4, 1.0).unwrap();
        let pb = pb.lock().unwrap();
        assert_eq!(pb.integers, [0, 1, 2, 3]);
        assert_eq!(pb.booleans, [false, true, false, true]);
        assert!(pb.reals.is_empty(), "no Real input is connected");
        assert_eq!(s.column("n").unwrap(), [0.0, 1.0, 2.0, 3.0, 4.0]);
        assert_eq!(s.column("odd").unwrap(), [0.0, 1.0, 0.0, 1.0, 0.0]);
        let (a, _) = shared("a");
        let (b, _) = shared("b");
        let e = Coupling::new(vec![a, b], &[conn("a.n", "b.u")], &[])
            .err()
            .unwrap()
            .to_string();
        assert_eq!(
            e,
            "connection a.n -> b.u: a Integer output cannot feed a Real input"
        );
    }

    #[test]
    fn a_scheduled_override_holds_a_routed_input_in_its_window() {
        let (a, _) = shared("a");
        let (b, pb) = shared("b");
        let mut c = Coupling::new(vec![a, b], &[conn("a.y", "b.u")], &[]).unwrap();
        c.add_manipulator(Box::new(ScheduledOverride {
            input: port("b", "u"),
            value: -7.0,
            from: 2,
            until: 4,
        }))
        .unwrap();
        c.run(6, 1.0).unwrap();
        let reals = pb.lock().unwrap().reals.clone();
        assert_eq!(reals, [0.0, 1.0, -7.0, -7.0, 4.0, 5.0]);
        let over = |input: &str| ScheduledOverride {
            input: Port::parse(input).unwrap(),
            value: 0.0,
            from: 0,
            until: 1,
        };
        let e = c.add_manipulator(Box::new(over("a.u"))).unwrap_err();
        assert_eq!(
            e.to_string(),
            "a.u is not fed by a connection, so there is nothing to override"
        );
        let e = c.add_manipulator(Box::new(over("b.m"))).unwrap_err();
        assert_eq!(
            e.to_string(),
            "b.m is a Integer input; overrides act on Reals"
        );
    }

    #[test]
    fn observers_see_every_tick_in_order() {
        struct Seen(Vec<(Tick, f64, f64)>);
        impl Observer for Seen {
            fn watches(&self) -> Vec<Port> {
                vec![Port::new("a", "y")]
            }
            fn start(&mut self, n: usize, _: f64) {
                self.0.reserve(n + 1);
            }
            fn observe(&mut self, tick: Tick, t: f64, v: &[f64]) {
                self.0.push((tick, t, v[0]));
            }
        }
        let (a, _) = shared("a");
        let mut c = Coupling::new(vec![a], &[], &[]).unwrap();
        let mut seen = Seen(Vec::new());
        c.run_observed(3, 0.25, &mut Untimed, &mut [&mut seen])
            .unwrap();
        assert_eq!(
            seen.0,
            [(0, 0.0, 0.0), (1, 0.25, 1.0), (2, 0.5, 2.0), (3, 0.75, 3.0)]
        );
    }
}
