"""The FMUs run by libcosim (libcosimpy 0.0.6, Open Simulation Platform), each as the only slave
of a fixed-step execution at 244140 ns (1/4096 s is not a whole number of libcosim's
nanoseconds). The inputs change every step: an override manipulator sets the stimulus of t_k
before step k; a time-series observer records every output at every step, including t_0.

- structure: against the in-process Rust reference (fmu-structure/examples/reference.rs) fed
  with the same inputs at libcosim's time points, to 1e-12 of each output's peak;
- every FMU: against the same FMU driven through fmpy's FMI binding (FMU2Slave) at exactly
  libcosim's communication points (fmpy.simulate_fmu's points k * 0.00024414 differ from
  libcosim's k * 244140 / 1e9 s by rounding, which the controller amplifies to 6.5e-12 of the peak of u),
  Real outputs to 1e-12 of their peak, Integer and Boolean outputs exactly (Booleans from t_1
  on: libcosim has no Boolean time series).
"""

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
    fmpy = runs.fmpy_master_run(fmu_path(name), times, inputs)
    names = [n for n, _ in runs.outputs_of(fmu_path(name))]
    # Boolean outputs come from t_1 on (see runs.libcosim_run): align fmpy's on the same points.
    expected = {n: fmpy[n][-len(cosim[n]):] for n in names}
    assert_agree(cosim, expected, names, 1e-12, f"{name}: libcosim vs fmpy", allow_zero=True)
