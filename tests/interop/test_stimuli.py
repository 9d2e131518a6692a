"""The stimuli do what their cases are there for (fmus.CASES, stimuli.py), checked on the
in-process Rust run: the structure under strong motion; the damper's bang-bang voltage
switching, its Dahl state sweeping and its load-cell noise on; the controller on the
unconstrained QP path for a slow reference and on clarabel for a reference faster than its
velocity limit. Without this, an agreement of two runs could be that of two idle models.
"""

import pytest

import runs
from fmus import CASE_IDS, CASES, fmu_path


@pytest.mark.parametrize("case", CASES, ids=CASE_IDS)
def test_stimulus_exercises_the_case(cached_runs, case):
    run = cached_runs.reference(case, "fmpy")
    problems = case.exercised(run, runs.start_values_of(fmu_path(case.fmu)))
    assert not problems, f"{case.id}: " + "; ".join(problems)
