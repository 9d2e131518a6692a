//! The Jacobi fixed-step co-simulation (docs/model.md sections 5 to 7): at each communication point t_k the
//! master reads every unit's outputs, sets every unit's inputs from them according to the wiring
//! connections, then steps every unit from t_k to t_k + h. Generic over [`Substructure`].

use crate::study::{Connection, Port, Signal};
use crate::substructure::{Substructure, VarHandle};
use anyhow::{Context, Result, bail};

/// Where a value lives in the read buffers: unit index and slot in that unit's output list.
#[derive(Clone, Copy, Debug)]
struct Slot {
    unit: usize,
    index: usize,
}

/// Per-unit exchange buffers, resolved once.
struct UnitPlan {
    out_handles: Vec<VarHandle>,
    out_names: Vec<String>,
    out_values: Vec<f64>,
    in_handles: Vec<VarHandle>,
    in_values: Vec<f64>,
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

/// The step `h` (s) as a whole number of nanoseconds, if it is one. Such a step is counted as
/// libcosim counts it: t_k = (k h_ns) / 1e9 s and h_k = t_{k+1} - t_k (`cosim::to_double_time_point`
/// and `to_double_duration`), so that a run at libcosim's 244140 ns is libcosim's bit for bit.
/// Any other step (2^-12 s is 244140.625 ns) gives t_k = k h and h_k = h.
fn whole_nanoseconds(h: f64) -> Option<f64> {
    let ns = (h * 1e9).round();
    (ns >= 1.0 && ns < 2f64.powi(53) && ns / 1e9 == h).then_some(ns)
}

/// A set of units wired for a Jacobi run.
pub struct Coupling {
    units: Vec<Box<dyn Substructure>>,
    plans: Vec<UnitPlan>,
    /// (source slot, destination unit, destination input index)
    routes: Vec<(Slot, usize, usize)>,
    probes: Vec<(Slot, String)>,
}

fn unit_index(units: &[Box<dyn Substructure>], port: &Port) -> Result<usize> {
    units
        .iter()
        .position(|u| u.name() == port.unit)
        .with_context(|| format!("the wiring names unit {:?}, which is not loaded", port.unit))
}

impl Coupling {
    /// Resolves the wiring against the units. Every connection's endpoints must exist, and no
    /// input may be fed twice.
    pub fn new(
        units: Vec<Box<dyn Substructure>>,
        connections: &[Connection],
        probes: &[Signal],
    ) -> Result<Coupling> {
        let mut plans: Vec<UnitPlan> = units
            .iter()
            .map(|_| UnitPlan {
                out_handles: Vec::new(),
                out_names: Vec::new(),
                out_values: Vec::new(),
                in_handles: Vec::new(),
                in_values: Vec::new(),
            })
            .collect();
        let read_slot = |plans: &mut Vec<UnitPlan>, port: &Port| -> Result<Slot> {
            let unit = unit_index(&units, port)?;
            let plan = &mut plans[unit];
            let index = match plan.out_names.iter().position(|n| *n == port.var) {
                Some(i) => i,
                None => {
                    plan.out_handles.push(units[unit].output(&port.var)?);
                    plan.out_names.push(port.var.clone());
                    plan.out_values.push(f64::NAN);
                    plan.out_names.len() - 1
                }
            };
            Ok(Slot { unit, index })
        };
        let mut routes = Vec::with_capacity(connections.len());
        let mut fed: Vec<Port> = Vec::new();
        for c in connections {
            let src = read_slot(&mut plans, &c.from)?;
            if fed.contains(&c.to) {
                bail!("input {}.{} is fed by two connections", c.to.unit, c.to.var);
            }
            fed.push(c.to.clone());
            let dst = unit_index(&units, &c.to)?;
            let handle = units[dst].input(&c.to.var)?;
            plans[dst].in_handles.push(handle);
            plans[dst].in_values.push(f64::NAN);
            routes.push((src, dst, plans[dst].in_handles.len() - 1));
        }
        let mut probe_slots = Vec::with_capacity(probes.len());
        for p in probes {
            probe_slots.push((read_slot(&mut plans, &p.port)?, p.column.clone()));
        }
        Ok(Coupling {
            units,
            plans,
            routes,
            probes: probe_slots,
        })
    }

    fn read_all<T: StepTimer>(&mut self, t: f64, timer: &mut T) -> Result<()> {
        for (u, (unit, plan)) in self.units.iter_mut().zip(&mut self.plans).enumerate() {
            unit.get_outputs(&plan.out_handles, &mut plan.out_values)
                .with_context(|| format!("reading the outputs of {} at t = {t} s", unit.name()))?;
            timer.unit(u);
            if let Some(i) = plan.out_values.iter().position(|v| !v.is_finite()) {
                bail!(
                    "output {}.{} is not finite ({}) at t = {t} s",
                    unit.name(),
                    plan.out_names[i],
                    plan.out_values[i]
                );
            }
        }
        Ok(())
    }

    fn record(&self, series: &mut Series, t: f64) {
        series.time.push(t);
        for (col, (slot, _)) in series.columns.iter_mut().zip(&self.probes) {
            col.push(self.plans[slot.unit].out_values[slot.index]);
        }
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
    /// call returns (the real-time mode paces and measures the loop this way). The loop
    /// allocates nothing: the series' columns are allocated before it.
    pub fn run_timed<T: StepTimer>(
        &mut self,
        n_steps: usize,
        h: f64,
        timer: &mut T,
    ) -> Result<Series> {
        let mut series = Series {
            names: self.probes.iter().map(|(_, c)| c.clone()).collect(),
            time: Vec::with_capacity(n_steps + 1),
            // One allocation per column, each of its final length (cloning a Vec does not keep
            // its capacity, so `vec![Vec::with_capacity(..); k]` would not do).
            columns: (0..self.probes.len())
                .map(|_| Vec::with_capacity(n_steps + 1))
                .collect(),
        };
        let ns = whole_nanoseconds(h);
        for k in 0..n_steps {
            let (t, h) = match ns {
                Some(ns) => {
                    let t = k as f64 * ns / 1e9;
                    (t, (k + 1) as f64 * ns / 1e9 - t)
                }
                None => (k as f64 * h, h),
            };
            timer.begin(k)?;
            self.read_all(t, timer)?;
            self.record(&mut series, t);
            for &(src, dst, i) in &self.routes {
                self.plans[dst].in_values[i] = self.plans[src.unit].out_values[src.index];
            }
            timer.master();
            for (u, (unit, plan)) in self.units.iter_mut().zip(&self.plans).enumerate() {
                if !plan.in_handles.is_empty() {
                    unit.set_inputs(&plan.in_handles, &plan.in_values)
                        .with_context(|| {
                            format!("setting the inputs of {} at t = {t} s", unit.name())
                        })?;
                    timer.unit(u);
                }
            }
            for (u, unit) in self.units.iter_mut().enumerate() {
                unit.step(t, h)
                    .with_context(|| format!("stepping {} from t = {t} s", unit.name()))?;
                timer.unit(u);
            }
            timer.end(k)?;
        }
        let t_end = match ns {
            Some(ns) => n_steps as f64 * ns / 1e9,
            None => n_steps as f64 * h,
        };
        self.read_all(t_end, &mut Untimed)?;
        self.record(&mut series, t_end);
        Ok(series)
    }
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
}
