"""The structure FMU simulated by FMPy 0.3.32 (fmpy.simulate_fmu, FMI 2.0 co-simulation) under
El Centro 1940 S00E at 40 % (first 10 s, linearly resampled to 4096 Hz) and a 300 N sine force,
against the in-process Rust run of `fmu_structure::Structure` (fmu-structure/examples/
reference.rs) stepped in the same master order: every output x[1..3], v[1..3], a[1..3] agrees
to 1e-12 of its peak at every communication point.
"""

from compare import STRUCTURE_OUTPUTS, assert_agree
from reference import run_reference


def test_fmpy_matches_in_process_rust(cached_runs, tmp_path):
    times, inputs, fmpy = cached_runs.fmpy("srths_structure")
    assert times[1] - times[0] == 1 / 4096
    ref = run_reference(tmp_path, times, inputs["a_g"], inputs["f"])
    assert (ref["t"] == fmpy["time"]).all()
    assert_agree(fmpy, ref, STRUCTURE_OUTPUTS, 1e-12, "fmpy vs Rust reference")
