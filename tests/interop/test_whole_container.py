"""The whole vRTHS as one FMU: the container `scripts/export-container` makes (whole_container.py:
fmucontainer of fmu-manipulation-toolbox 2.0 around the four FMUs of the exported
studies/ground-motion-fmu.toml archive, its connections as internal links, the .ssv values as
start values, the archive's 2^-12 s as internal step) passes `fmpy validate`, and
`fmpy.simulate_fmu` of it at 2^-12 s equals `srths run --system` of the archive bit for bit,
every recorded signal at every step of the whole record (89.88 s).

Why bit for bit: fmpy's communication points start + k h are exact at h = 2^-12 s, the container
makes one internal step per communication step, and its default (parallel) schedule steps every
embedded FMU from the values of t_k, then copies the links: the Jacobi scheme of srths. Its
sequential schedule (Gauss-Seidel: each FMU in turn sees the outputs of t_{k+1} of those stepped
before it) differs from the first step on; the second test measures that, which also shows the
comparison can fail.
"""

import multiprocessing
import time

import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from whole_container import build

STEP = 2.0**-12


def _simulate_here(container, stop_time: float, recorded):
    names = {column: f"{unit}.{var}" for column, (unit, var) in recorded.items()}
    start = time.perf_counter()
    result = simulate_fmu(str(container), start_time=0.0, stop_time=stop_time, step_size=STEP,
                          output_interval=STEP, output=list(names.values()))
    wall = time.perf_counter() - start
    return {"t_s": result["time"]} | {c: result[n] for c, n in names.items()}, wall


def _simulate(container, stop_time: float, recorded):
    """fmpy.simulate_fmu of the container at 2^-12 s: time and the recorded signals, wall time (s).

    In a fresh process, as a user runs it. In the pytest process the container's
    fmi2Instantiate crashes with a segmentation fault after test_validation's bad-record test,
    which passes `logger=` to simulate_fmu. The fault is fmpy's (0.3.32), not an FMU's: its
    native logger proxy (fmpy/logging/linux64/logging.so, `addLoggerProxy`) keeps one
    process-wide pointer to the last Python logger; once that call's ctypes callback is
    collected, the next message any FMU logs through fmpy's default callbacks jumps to freed
    memory (gdb: logMessage in logging.so, called from the container's logger while it
    configures). Reproduced without srths's container: simulate_fmu(srths_damper.fmu,
    logger=...), gc.collect(), then simulate_fmu(srths_damper.fmu, debug_logging=True)
    crashes the same way."""
    with multiprocessing.get_context("spawn").Pool(1) as pool:
        return pool.apply(_simulate_here, (container, stop_time, recorded))


def test_the_whole_vrths_as_one_fmu_in_fmpy_equals_srths(whole_vrths, tmp_path):
    ssp, recorded, run, srths_wall = whole_vrths
    start = time.perf_counter()
    container = build(ssp, tmp_path / "whole_vrths.fmu")
    build_wall = time.perf_counter() - start
    problems = validate_fmu(str(container))
    assert not problems, "fmpy validate on the container:\n" + "\n".join(problems)
    md = read_model_description(str(container))
    assert float(md.defaultExperiment.stepSize) == STEP
    got, wall = _simulate(container, float(run["t_s"][-1]), recorded)
    assert got["t_s"].shape == run["t_s"].shape, f"{got['t_s'].size} points, srths {run['t_s'].size}"
    for column in ["t_s", *recorded]:
        differ = np.flatnonzero(got[column] != run[column])
        assert differ.size == 0, (
            f"{column}: the container differs from srths from step {differ[0]} on, by up to "
            f"{np.max(np.abs(got[column] - run[column])):.3e}")
    assert np.max(np.abs(run["x1_m"])) > 0.0, "a vacuous comparison: x1 is zero"
    print(f"\nthe whole vRTHS as one FMU: {run['t_s'].size - 1} steps bit for bit with srths; "
          f"fmucontainer {build_wall:.2f} s, fmpy.simulate_fmu {wall:.2f} s, srths {srths_wall:.2f} s")


def test_the_sequential_schedule_differs_from_the_first_step(whole_vrths, tmp_path):
    ssp, recorded, run, _ = whole_vrths
    got, _ = _simulate(build(ssp, tmp_path / "sequential.fmu", sequential=True), 1.0, recorded)
    n = got["t_s"].size
    print("\nsequential container vs srths over 1 s:")
    first = {}
    for column in recorded:
        diff = np.abs(got[column] - run[column][:n])
        differ = np.flatnonzero(diff)
        first[column] = int(differ[0]) if differ.size else None
        print(f"  {column}: " + ("equal" if differ.size == 0 else
              f"first differs at step {differ[0]}, by up to {diff.max():.3e} ({diff.max() / np.max(np.abs(run[column][:n])):.2e} of its peak)"))
    # The controller, stepped after the structure, reads x[1] of t_1 in the first step already.
    assert first["u_m"] == 1 and first["a_g_m_s2"] is None, first
