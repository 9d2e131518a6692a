"""Every FMU simulated by FMPy 0.3.32 (fmpy.simulate_fmu, FMI 2.0 co-simulation, its default
step 1/4096 s, 10 s) under each of its cases' input signals (fmus.CASES, stimuli.py), against
its in-process Rust run (`<crate>/examples/reference.rs`: the plain-Rust substructure, nominal
parameters, no FMI, stepped in the same master order): every Real output agrees to 1e-12 of
its peak at every communication point, Integer and Boolean outputs exactly.

The damper's load-cell noise is on in both runs with the same seed (the FMU's start value is
the nominal one), so f_measured agrees only if the FMU draws the same numbers as the crate: the
determinism check, made exact by `test_damper_noise_is_the_seeded_stream`, which also shows that
the check can fail (another seed, other numbers).
"""

import numpy as np
import pytest

import runs
from compare import assert_agree
from fmus import CASE_IDS, CASES, default_case, fmu_path


@pytest.mark.parametrize("case", CASES, ids=CASE_IDS)
def test_fmpy_matches_in_process_rust(cached_runs, case):
    times, _, fmpy = cached_runs.fmpy(case)
    assert times[1] - times[0] == 1 / 4096
    ref = cached_runs.reference(case, "fmpy")
    assert np.array_equal(ref["t"], fmpy["time"])
    names = [name for name, _ in runs.outputs_of(fmu_path(case.fmu))]
    assert_agree(fmpy, ref, names, 1e-12, f"{case.id}: fmpy vs Rust reference")


def test_damper_noise_is_the_seeded_stream(cached_runs):
    """The FMU's load-cell noise f_measured - f equals the crate's bit for bit (same seed);
    another noise_seed changes it at (nearly) every point and nothing else (the noise does not
    feed back into the actuator or the damper)."""
    case = default_case("srths_damper")
    times, inputs, nominal = cached_runs.fmpy(case)
    ref = cached_runs.reference(case, "fmpy")
    fmu_noise = nominal["f_measured"] - nominal["f"]
    assert np.array_equal(fmu_noise, ref["f_measured"] - ref["f"]), "the FMU's noise is not the crate's"
    seed = runs.start_values_of(fmu_path(case.fmu))["noise_seed"]
    other = runs.fmpy_run(fmu_path(case.fmu), times, inputs, start_values={"noise_seed": seed + 1})
    for name in ["x_m", "v_m", "f", "voltage", "w"]:
        assert np.array_equal(other[name], nominal[name]), f"{name} depends on the noise seed"
    same = np.count_nonzero(other["f_measured"][1:] == nominal["f_measured"][1:])
    assert same <= 0.001 * (times.size - 1), f"seeds {seed} and {seed + 1}: f_measured equal at {same} points"
