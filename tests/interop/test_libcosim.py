"""The FMUs run by libcosim (libcosimpy 0.0.6, Open Simulation Platform), each as the only slave
of a fixed-step execution at 244140 ns (1/4096 s is not a whole number of libcosim's
nanoseconds), under each of its cases' input signals (fmus.CASES). The inputs change every
step: an override manipulator sets the inputs of t_k before step k; a time-series observer
records every output at every step, including t_0.

- against the FMU's in-process Rust run (`<crate>/examples/reference.rs`) fed with the same
  inputs at libcosim's time points (and steps h_k = t_{k+1} - t_k, as libcosim passes them);
- against the same FMU driven through fmpy's FMI binding (FMU2Slave) at exactly libcosim's
  communication points (fmpy.simulate_fmu's points k * 0.00024414 differ from libcosim's
  k * 244140 / 1e9 s by rounding, which the controller amplifies to 6.5e-12 of the peak of u).

Real outputs agree to 1e-12 of their peak, Integer and Boolean outputs exactly (Booleans from
t_1 on: libcosim has no Boolean time series).
"""

import numpy as np
import pytest

import runs
from compare import assert_agree
from fmus import CASE_IDS, CASES, fmu_path


def _from_t1_for_booleans(run, cosim, names):
    """`run` with each output cut to the points libcosim recorded (Booleans from t_1 on)."""
    return {n: run[n][-len(cosim[n]):] for n in names}


@pytest.mark.parametrize("case", CASES, ids=CASE_IDS)
def test_libcosim_matches_in_process_rust(cached_runs, case):
    _, _, cosim = cached_runs.libcosim(case)
    ref = cached_runs.reference(case, "libcosim")
    assert np.array_equal(ref["t"], cosim["time"])
    names = [n for n, _ in runs.outputs_of(fmu_path(case.fmu))]
    expected = _from_t1_for_booleans(ref, cosim, names)
    assert_agree(cosim, expected, names, 1e-12, f"{case.id}: libcosim vs Rust reference")


@pytest.mark.parametrize("case", CASES, ids=CASE_IDS)
def test_libcosim_matches_fmpy(cached_runs, case):
    times, inputs, cosim = cached_runs.libcosim(case)
    fmpy = runs.fmpy_master_run(fmu_path(case.fmu), times, inputs)
    names = [n for n, _ in runs.outputs_of(fmu_path(case.fmu))]
    expected = _from_t1_for_booleans(fmpy, cosim, names)
    assert_agree(cosim, expected, names, 1e-12, f"{case.id}: libcosim vs fmpy")
