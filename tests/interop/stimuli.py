"""Input signals of the simulation tests, sampled exactly at the master's communication points.

Every signal is given only at the communication points t_k. fmpy's `Input` interpolates
linearly between samples, and at a sample time t_k it returns that sample exactly (weight
(t1 - t)/(t1 - t0) = 0 on the left neighbour), so with one sample per communication point
the FMU sees exactly the tabulated value at t_k and holds it over [t_k, t_k+1]. libcosim gets
the same values one per step through an override manipulator, and the Rust reference reads
them from the same CSV.
"""

from pathlib import Path

import numpy as np

#: The record the product ships and runs by default: El Centro 1940 N-S (quakeio, BSD), in g.
ELCENTRO = Path(__file__).resolve().parents[2] / "master" / "data" / "elcentro_1940_ns.txt"
#: Sampling interval of the El Centro record (s).
ELCENTRO_DT = 0.02
#: Standard gravity (m/s^2): the record is in g.
G = 9.80665
#: Intensity the benchmark applies to the record (docs/model.md sections 5 to 7).
INTENSITY = 0.4


def elcentro_ground_acceleration(times: np.ndarray) -> np.ndarray:
    """El Centro 1940 N-S (column 2, g, dt 0.02 s) in m/s^2 at 40 %, linearly interpolated at
    `times` (s); zero after the end of the record."""
    if not ELCENTRO.is_file():
        raise FileNotFoundError(f"the El Centro record {ELCENTRO} is missing")
    record = np.loadtxt(ELCENTRO, comments="#", usecols=1)
    if record.size != 3995:
        raise ValueError(f"{ELCENTRO}: expected 3995 samples, got {record.size}")
    t_record = ELCENTRO_DT * np.arange(record.size)
    return INTENSITY * G * np.interp(times, t_record, record, right=0.0)


def structure_inputs(times: np.ndarray) -> dict[str, np.ndarray]:
    """Structure inputs: a_g (m/s^2) the scaled El Centro record; f (N) a 300 N sine at the
    first natural frequency (3.6 Hz), so that the second input's path (and sign) is exercised."""
    return {
        "a_g": elcentro_ground_acceleration(times),
        "f": 300.0 * np.sin(2.0 * np.pi * 3.6 * times),
    }


def structure_exercised(run: dict[str, np.ndarray], start: dict[str, float]) -> list[str]:
    """The strong motion reaches the structure: a first-floor drift above 1 mm."""
    peak = np.max(np.abs(run["x[1]"]))
    return [] if peak > 1e-3 else [f"x[1] peaks at {peak:.3g} m, not above 1 mm"]


def ground_motion_inputs(times: np.ndarray) -> dict[str, np.ndarray]:
    """The ground-motion FMU has no inputs: it plays its record (the built-in El Centro)."""
    return {}


def ground_motion_exercised(run: dict[str, np.ndarray], start: dict[str, float]) -> list[str]:
    """The record's strong motion is played: |a_g| above 2 m/s^2 (its PGA is 3.07 m/s^2)."""
    peak = np.max(np.abs(run["a_g"]))
    return [] if peak > 2.0 else [f"a_g peaks at {peak:.3g} m/s^2, not above 2 m/s^2"]


def damper_inputs(times: np.ndarray) -> dict[str, np.ndarray]:
    """Damper input: u (m) a displacement command of 3 mm at the first natural frequency
    (3.6 Hz, the structure's floor-1 response under El Centro) plus 0.5 mm at 16 Hz, so that
    the piston velocity reverses within the main cycle: the bang-bang voltage switches and the
    Dahl state w sweeps back and forth."""
    return {"u": 3e-3 * np.sin(2.0 * np.pi * 3.6 * times) + 0.5e-3 * np.sin(2.0 * np.pi * 16.0 * times)}


def damper_exercised(run: dict[str, np.ndarray], start: dict[str, float]) -> list[str]:
    """The voltage switches between V_min and V_max at least 100 times, the Dahl state w covers
    [-0.5, 0.5], and the load-cell noise is on (f_measured differs from f after t_0)."""
    problems = []
    voltage = run["voltage"]
    if not np.all((voltage == start["V_min"]) | (voltage == start["V_max"])):
        problems.append("the voltage takes values other than V_min and V_max")
    switches = int(np.count_nonzero(np.diff(voltage)))
    if switches < 100:
        problems.append(f"the voltage switches {switches} times, fewer than 100")
    w = run["w"]
    if not (w.min() < -0.5 and w.max() > 0.5):
        problems.append(f"w covers only [{w.min():.3g}, {w.max():.3g}], not [-0.5, 0.5]")
    quiet = int(np.count_nonzero(run["f_measured"][1:] == run["f"][1:]))
    if quiet > 0:
        problems.append(f"f_measured equals f at {quiet} points after t_0: is the noise on?")
    return problems


#: Onset of the controller references (s): they rise from rest like a ground motion, so that
#: the controller, which starts at rest, does not meet a step in the reference's velocity.
ONSET = 0.5
#: Lag of the measured displacement behind the reference (s): 2 ms, 8 communication steps.
MEASUREMENT_LAG = 0.002


def _onset(times: np.ndarray) -> np.ndarray:
    """0.5 (1 - cos(pi t / ONSET)) up to ONSET, then 1."""
    return np.where(times < ONSET, 0.5 * (1.0 - np.cos(np.pi * np.clip(times, 0.0, ONSET) / ONSET)), 1.0)


def _tracking_reference(times: np.ndarray) -> np.ndarray:
    """3 mm at 1.5 Hz plus 1 mm at 3.6 Hz (m) after the onset: at most 51 mm/s, within the
    100 mm/s velocity limit."""
    return _onset(times) * (3e-3 * np.sin(2.0 * np.pi * 1.5 * times) + 1e-3 * np.sin(2.0 * np.pi * 3.6 * times))


def _constrained_reference(times: np.ndarray) -> np.ndarray:
    """4 mm at 6 Hz (m) after the onset: up to 151 mm/s, beyond the 100 mm/s velocity limit."""
    return _onset(times) * 4e-3 * np.sin(2.0 * np.pi * 6.0 * times)


def _reference_and_lagged_copy(reference, times: np.ndarray) -> dict[str, np.ndarray]:
    """x_ref (m) the reference; x_meas (m) the reference MEASUREMENT_LAG late (an actuator that
    lags; x_meas does not answer the command, the FMU runs alone)."""
    return {"x_ref": reference(times), "x_meas": reference(times - MEASUREMENT_LAG)}


def controller_tracking_inputs(times: np.ndarray) -> dict[str, np.ndarray]:
    """Controller inputs: `_tracking_reference` and its lagged copy."""
    return _reference_and_lagged_copy(_tracking_reference, times)


def controller_constrained_inputs(times: np.ndarray) -> dict[str, np.ndarray]:
    """Controller inputs: `_constrained_reference` and its lagged copy."""
    return _reference_and_lagged_copy(_constrained_reference, times)


def controller_tracking_exercised(run: dict[str, np.ndarray], start: dict[str, float]) -> list[str]:
    """The command answers a millimetre-scale reference (peak of u above 2 mm) on the
    unconstrained QP path only: no constraint active, no clarabel solve, no solver failure."""
    problems = []
    peak = np.max(np.abs(run["u"]))
    if peak <= 2e-3:
        problems.append(f"u peaks at {peak:.3g} m, not above 2 mm")
    if np.any(run["constraint_active"]) or run["clarabel_solves"][-1] != 0:
        problems.append(f"a constraint became active ({run['clarabel_solves'][-1]} clarabel solves)")
    if run["solver_failures"][-1] != 0:
        problems.append(f"{run['solver_failures'][-1]} solver failures")
    return problems


def controller_constrained_exercised(run: dict[str, np.ndarray], start: dict[str, float]) -> list[str]:
    """A constraint binds in every cycle: at least 500 clarabel solves (of 10240 control
    updates), and the constraint is both active and inactive over the run (both QP paths)."""
    problems = []
    solves = int(run["clarabel_solves"][-1])
    if solves < 500:
        problems.append(f"{solves} clarabel solves, fewer than 500")
    active = run["constraint_active"]
    if active.all() or not active.any():
        problems.append(f"constraint_active is {bool(active[0])} throughout")
    return problems


def fmpy_signal(times: np.ndarray, inputs: dict[str, np.ndarray]) -> np.ndarray:
    """The structured array fmpy's `simulate_fmu(input=...)` takes: column `time` then one column
    per input, one row per communication point."""
    dtype = [("time", np.float64)] + [(name, np.float64) for name in inputs]
    signal = np.zeros(times.size, dtype=dtype)
    signal["time"] = times
    for name, values in inputs.items():
        signal[name] = values
    return signal


def write_reference_input(path: Path, times: np.ndarray, inputs: dict[str, np.ndarray]) -> None:
    """The CSV of the Rust reference runner: header `t,<input>,...`, 17 significant digits
    (every f64 parses back to itself)."""
    rows = np.column_stack([times] + [np.asarray(v, dtype=np.float64) for v in inputs.values()])
    np.savetxt(path, rows, fmt="%.17g", delimiter=",", header=",".join(["t", *inputs]), comments="")
