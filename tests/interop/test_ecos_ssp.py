"""Ecos (ecospy 0.7.2, Ecos 0.7.2) runs the archive `srths export-ssp` writes for the whole vRTHS
(studies/ground-motion-fmu.toml: four FMUs, the ground motion played by srths_ground_motion.fmu)
and its runs equal `srths run --system` of the same archive bit for bit at 2^-12 s, every
recorded signal at every step:

- in-process: `EcosSimulation(ssp_path=...)` on the archive as exported (Ecos's own SSP loader
  reads the components, connections and the .ssv parameter set);
- each FMU in its own process: the same archive with every component's `source` prefixed by
  `proxyfmu://localhost?file=` (Ecos's documented way to ask for its proxyfmu server; nothing
  else changes), and the test checks that four proxyfmu processes run.

Why bit for bit: Ecos counts time in double and advances it by `t + h` (fixed_step_algorithm);
with h = 2^-12 s every t_k = k 2^-12 is exact, so its communication points are the master's.
Its step is the same Jacobi scheme (every unit stepped from the inputs of t_k, then the
connections copied, then the outputs read). Ecos applies a parameter set by name at `init`, and
srths names each unit's .ssv set after the unit, so the archive must hold at most one set (here
the ground motion's intensity and tail): the test asserts it.

Needs Debian's libtbb12 (scripts/test installs it) and the exec bit on ecospy's bundled
proxyfmu binary, which its wheel ships without (set here). A few seconds of record (the strong
motion, PGA at 2.12 s) keep the test short; the wall times are printed.
"""

import os
import re
import stat
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest


STEP = 2.0**-12
#: Compared window (s) in-process and through proxyfmu (4 FMU processes: slower per step).
IN_PROCESS_SECONDS = 8.0
PROXY_SECONDS = 4.0
SSD = "SystemStructure.ssd"


def _ecospy():
    """ecospy, with its proxyfmu binary made executable; fails (never skips) without libtbb12."""
    try:
        import ecospy
    except OSError as error:
        pytest.fail(f"ecospy cannot load its library ({error}): install Debian's libtbb12 "
                    "(apt-get install -y libtbb12; scripts/test does)")
    proxy = Path(ecospy.__file__).parent / "binaries" / "proxyfmu"
    assert proxy.is_file(), f"{proxy} is missing from the ecospy wheel"
    if not os.access(proxy, os.X_OK):
        proxy.chmod(proxy.stat().st_mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)
    return ecospy


def _parameter_sets(ssp: Path) -> list[str]:
    """The names of the .ssv parameter sets the archive binds."""
    with zipfile.ZipFile(ssp) as z:
        sources = re.findall(r'<ssd:ParameterBinding[^>]*source="([^"]+)"', z.read(SSD).decode())
        return [re.search(r'<ssv:ParameterSet[^>]*name="([^"]+)"', z.read(s).decode()).group(1)
                for s in sources]


def _proxied(ssp: Path, out: Path) -> Path:
    """A copy of `ssp` whose components Ecos loads each in its own proxyfmu process."""
    with zipfile.ZipFile(ssp) as zin, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            data = zin.read(item)
            if item.filename == SSD:
                data, n = re.subn(rb'source="(resources/[^"]+\.fmu)"',
                                  rb'source="proxyfmu://localhost?file=\1"', data)
                assert n == 4, f"{n} FMU components in {ssp.name}, expected 4"
            zout.writestr(item, data)
    return out


def _children() -> list[str]:
    """The command names of this process's child processes."""
    pids = []
    for task in Path("/proc/self/task").iterdir():
        pids += (task / "children").read_text().split()
    return [Path(f"/proc/{p}/comm").read_text().strip() for p in pids if Path(f"/proc/{p}").exists()]


def _ecos_run(ssp: Path, recorded: dict[str, tuple[str, str]], steps: int):
    """Ecos on `ssp` at 2^-12 s: its time and every recorded signal at t_0 .. t_steps, the wall
    time (s) and the child processes it ran."""
    ecospy = _ecospy()
    ecospy.EcosLib.set_log_level("warn")
    sets = _parameter_sets(ssp)
    assert len(sets) <= 1, f"Ecos applies one parameter set at init; the archive binds {sets}"
    ids = {column: f"{unit}::{var}" for column, (unit, var) in recorded.items()}
    rows = []
    start = time.perf_counter()
    with ecospy.EcosSimulation(ssp_path=str(ssp), step_size=STEP) as sim:
        assert sim.init(parameter_set=sets[0] if sets else None), ecospy.EcosLib.get_last_error()
        children = _children()
        for k in range(steps + 1):
            if k:
                sim.step()
            rows.append([sim.get_time()] + [sim.get_real(i) for i in ids.values()])
        sim.terminate()
    wall = time.perf_counter() - start
    table = np.array(rows)
    return {"t_s": table[:, 0]} | {c: table[:, j + 1] for j, c in enumerate(ids)}, wall, children


def _compare(ecos: dict, run: dict, recorded, what: str):
    n = len(ecos["t_s"])
    assert np.array_equal(ecos["t_s"], STEP * np.arange(n)), f"{what}: Ecos's time is not k 2^-12 s"
    for column in ["t_s", *recorded]:
        got, want = ecos[column], run[column][:n]
        differ = np.flatnonzero(got != want)
        assert differ.size == 0, (
            f"{what}: {column} differs from srths from t = {differ[0] * STEP} s "
            f"(step {differ[0]}) on, by up to {np.max(np.abs(got - want)):.3e}")
    assert np.max(np.abs(run["x1_m"][:n])) > 0.0, "a vacuous comparison: x1 is zero"


def test_ecos_runs_the_whole_vrths_in_process_as_srths_does(whole_vrths):
    ssp, recorded, run, srths_wall = whole_vrths
    steps = round(IN_PROCESS_SECONDS / STEP)
    ecos, wall, children = _ecos_run(ssp, recorded, steps)
    assert "proxyfmu" not in children, children
    _compare(ecos, run, recorded, "Ecos in-process")
    print(f"\nEcos in-process: {steps} steps ({IN_PROCESS_SECONDS} s) bit for bit with srths; "
          f"wall time {wall:.2f} s (srths: the whole {run['t_s'][-1]:.2f} s record in {srths_wall:.2f} s)")


def test_ecos_runs_the_whole_vrths_with_each_fmu_in_its_own_process_as_srths_does(whole_vrths, tmp_path, monkeypatch):
    ssp, recorded, run, _ = whole_vrths
    monkeypatch.chdir(tmp_path)  # each proxyfmu process writes logs/<instance>.txt in the working folder
    steps = round(PROXY_SECONDS / STEP)
    ecos, wall, children = _ecos_run(_proxied(ssp, tmp_path / "proxied.ssp"), recorded, steps)
    assert children.count("proxyfmu") == 4, f"Ecos's child processes: {children}"
    _compare(ecos, run, recorded, "Ecos through proxyfmu")
    print(f"\nEcos with 4 proxyfmu processes: {steps} steps ({PROXY_SECONDS} s) bit for bit with "
          f"srths; wall time {wall:.2f} s")
