"""Session-wide cache of the simulation runs, so that each FMU is simulated once per master."""

import numpy as np
import pytest

import runs
from fmus import FMUS, fmu_path

#: Simulated window (s): the first 10 s of El Centro hold its strong motion (PGA at 2.12 s).
DURATION = 10.0
#: libcosim step (ns): 1/4096 s = 244140.625 ns is not an integer number of nanoseconds, so
#: libcosim runs at the nearest step below it (one RK4 step per communication step).
LIBCOSIM_STEP_NS = 244_140


class Runs:
    """Lazily computed, cached runs by FMU name."""

    def __init__(self):
        self._fmpy = {}
        self._libcosim = {}

    def fmpy(self, name):
        """(times, inputs, fmpy result) at the FMU's default step over DURATION."""
        if name not in self._fmpy:
            fmu = fmu_path(name)
            step = runs.default_step(fmu)
            steps = round(DURATION / step)
            times = step * np.arange(steps + 1)
            inputs = FMUS[name](times)
            self._fmpy[name] = (times, inputs, runs.fmpy_run(fmu, times, inputs))
        return self._fmpy[name]

    def libcosim(self, name):
        """(times, inputs, libcosim result) at LIBCOSIM_STEP_NS over DURATION."""
        if name not in self._libcosim:
            fmu = fmu_path(name)
            steps = int(DURATION * runs.NS) // LIBCOSIM_STEP_NS
            times = runs.libcosim_times(LIBCOSIM_STEP_NS, steps)
            inputs = FMUS[name](times)
            self._libcosim[name] = (times, inputs, runs.libcosim_run(fmu, LIBCOSIM_STEP_NS, inputs))
        return self._libcosim[name]


@pytest.fixture(scope="session")
def cached_runs():
    return Runs()
