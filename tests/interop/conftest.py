"""Session-wide cache of the simulation runs, so that each case is simulated once per master
(and its Rust reference once per time grid)."""

import numpy as np
import pytest

import runs
from fmus import Case, fmu_path
from reference import run_reference
from ssp_runs import WHOLE_VRTHS_STUDY, signals, srths, srths_run

#: Simulated window (s): the first 10 s of El Centro hold its strong motion (PGA at 2.12 s).
DURATION = 10.0
#: libcosim step (ns): 1/4096 s = 244140.625 ns is not an integer number of nanoseconds, so
#: libcosim runs at the nearest step below it (one RK4 step per communication step).
LIBCOSIM_STEP_NS = 244_140


class Runs:
    """Lazily computed, cached runs by case and master."""

    def __init__(self, workdir):
        self._workdir = workdir
        self._cache = {}

    def _cached(self, key, compute):
        if key not in self._cache:
            self._cache[key] = compute()
        return self._cache[key]

    def fmpy_grid(self, case: Case):
        """(times, inputs) at the FMU's default step over DURATION."""
        def compute():
            step = runs.default_step(fmu_path(case.fmu))
            times = step * np.arange(round(DURATION / step) + 1)
            return times, case.inputs(times)
        return self._cached(("fmpy grid", case.id), compute)

    def libcosim_grid(self, case: Case):
        """(times, inputs) at libcosim's points k * LIBCOSIM_STEP_NS over DURATION."""
        def compute():
            times = runs.libcosim_times(LIBCOSIM_STEP_NS, int(DURATION * runs.NS) // LIBCOSIM_STEP_NS)
            return times, case.inputs(times)
        return self._cached(("libcosim grid", case.id), compute)

    def fmpy(self, case: Case):
        """(times, inputs, fmpy.simulate_fmu result) on the fmpy grid."""
        def compute():
            times, inputs = self.fmpy_grid(case)
            return times, inputs, runs.fmpy_run(fmu_path(case.fmu), times, inputs)
        return self._cached(("fmpy", case.id), compute)

    def libcosim(self, case: Case):
        """(times, inputs, libcosim result) on the libcosim grid."""
        def compute():
            times, inputs = self.libcosim_grid(case)
            return times, inputs, runs.libcosim_run(fmu_path(case.fmu), LIBCOSIM_STEP_NS, len(times) - 1, inputs)
        return self._cached(("libcosim", case.id), compute)

    def reference(self, case: Case, grid: str):
        """The in-process Rust run of the case on the "fmpy" or "libcosim" grid."""
        def compute():
            times, inputs = {"fmpy": self.fmpy_grid, "libcosim": self.libcosim_grid}[grid](case)
            workdir = self._workdir / f"{case.id}-{grid}"
            workdir.mkdir()
            return run_reference(case.fmu, workdir, times, inputs)
        return self._cached(("reference", grid, case.id), compute)


@pytest.fixture(scope="session")
def cached_runs(tmp_path_factory):
    return Runs(tmp_path_factory.mktemp("runs"))


@pytest.fixture(scope="session")
def whole_vrths(tmp_path_factory):
    """The whole vRTHS exported by `srths export-ssp` (studies/ground-motion-fmu.toml): the
    archive, its recorded signals (column -> (unit, variable)), the `srths run --system` of it at
    2^-12 s (the whole record) and that run's wall time (s)."""
    d = tmp_path_factory.mktemp("whole-vrths")
    ssp = d / "whole-vrths.ssp"
    srths("export-ssp", "--study", WHOLE_VRTHS_STUDY, "--out", ssp)
    run, wall = srths_run(ssp, d / "srths")
    return ssp, signals(WHOLE_VRTHS_STUDY.read_text()), run, wall
