"""The FMUs run by libcosim (libcosimpy 0.0.6, Open Simulation Platform), each as the only slave
of a fixed-step execution at 244140 ns (1/4096 s is not a whole number of libcosim's
nanoseconds). The inputs change every step: an override manipulator sets the stimulus of t_k
before step k; a time-series observer records every output at every step, including t_0.

- structure: against the in-process Rust reference (fmu-structure/examples/reference.rs) fed
  with the same inputs at libcosim's time points, to 1e-12 of each output's peak;
- every FMU: against fmpy on the same time grid, to 1e-12 of each output's peak.
"""

import numpy as np
import pytest

import runs
from compare import STRUCTURE_OUTPUTS, assert_agree
from fmus import FMUS, fmu_path
from reference import run_reference


def test_libcosim_structure_matches_in_process_rust(cached_runs, tmp_path):
    times, inputs, cosim = cached_runs.libcosim("srths_structure")
    ref = run_reference(tmp_path, times, inputs["a_g"], inputs["f"])
    assert (ref["t"] == cosim["time"]).all()
    assert_agree(cosim, ref, STRUCTURE_OUTPUTS, 1e-12, "libcosim vs Rust reference")


@pytest.mark.parametrize("name", list(FMUS))
def test_libcosim_matches_fmpy(cached_runs, name):
    times, inputs, cosim = cached_runs.libcosim(name)
    fmpy = runs.fmpy_run(fmu_path(name), times, inputs)
    names = [n for n, _ in runs.outputs_of(fmu_path(name))]
    assert_agree(cosim, fmpy, names, 1e-12, f"{name}: libcosim vs fmpy")
