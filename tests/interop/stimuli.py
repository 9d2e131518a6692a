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

ELCENTRO = Path("/work/shared/data/elcentro_1940_s00e.txt")
#: Sampling interval of the El Centro record (s).
ELCENTRO_DT = 0.02
#: Intensity the benchmark applies to the record (MODEL.md section 4).
INTENSITY = 0.4


def elcentro_ground_acceleration(times: np.ndarray) -> np.ndarray:
    """El Centro 1940 S00E (column 2, m/s^2, dt 0.02 s) at 40 %, linearly interpolated at
    `times` (s); zero after the end of the record."""
    if not ELCENTRO.is_file():
        raise FileNotFoundError(f"the El Centro record {ELCENTRO} is missing")
    record = np.loadtxt(ELCENTRO, comments="#", usecols=1)
    if record.size != 2688:
        raise ValueError(f"{ELCENTRO}: expected 2688 samples, got {record.size}")
    t_record = ELCENTRO_DT * np.arange(record.size)
    return INTENSITY * np.interp(times, t_record, record, right=0.0)


def structure_inputs(times: np.ndarray) -> dict[str, np.ndarray]:
    """Structure inputs: a_g (m/s^2) the scaled El Centro record; f (N) a 300 N sine at the
    first natural frequency (3.6 Hz), so that the second input's path (and sign) is exercised."""
    return {
        "a_g": elcentro_ground_acceleration(times),
        "f": 300.0 * np.sin(2.0 * np.pi * 3.6 * times),
    }


def damper_inputs(times: np.ndarray) -> dict[str, np.ndarray]:
    """Damper input: u (m) a 3 mm displacement command at 1.5 Hz (floor-1 scale under El Centro)."""
    return {"u": 3e-3 * np.sin(2.0 * np.pi * 1.5 * times)}


def controller_inputs(times: np.ndarray) -> dict[str, np.ndarray]:
    """Controller inputs: x_ref (m) a 3 mm sine at 1.5 Hz; x_meas (m) the same, 10 ms late and
    at 90 % amplitude (an actuator that lags and undershoots)."""
    return {
        "x_ref": 3e-3 * np.sin(2.0 * np.pi * 1.5 * times),
        "x_meas": 2.7e-3 * np.sin(2.0 * np.pi * 1.5 * (times - 0.01)),
    }


def fmpy_signal(times: np.ndarray, inputs: dict[str, np.ndarray]) -> np.ndarray:
    """The structured array fmpy's `simulate_fmu(input=...)` takes: column `time` then one column
    per input, one row per communication point."""
    dtype = [("time", np.float64)] + [(name, np.float64) for name in inputs]
    signal = np.zeros(times.size, dtype=dtype)
    signal["time"] = times
    for name, values in inputs.items():
        signal[name] = values
    return signal


def write_reference_input(path: Path, times: np.ndarray, a_g: np.ndarray, f: np.ndarray) -> None:
    """The CSV of the Rust reference runner: header `t,a_g,f`, 17 significant digits (every f64
    parses back to itself)."""
    rows = np.column_stack([times, a_g, f])
    np.savetxt(path, rows, fmt="%.17g", delimiter=",", header="t,a_g,f", comments="")
