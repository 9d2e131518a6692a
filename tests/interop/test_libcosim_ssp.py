"""libcosim (libcosimpy 0.0.6) runs the SSP archives `srths export-ssp` writes, unchanged
(`CosimExecution.from_ssp_file`: components, connections, .ssv parameter sets and the OSP
FixedStepAlgorithm step read from the archive), and its runs equal `srths run --system` of the
same archive at libcosim's step bit for bit.

libcosim counts time in whole nanoseconds: the archive's step 2^-12 s = 244140.625 ns becomes
244140 ns, t_k = k 244140 / 1e9 s and h_k = t_{k+1} - t_k. `srths run --step 0.00024414` counts
a whole-nanosecond step the same way (master/src/coupling.rs), and the coupling is the same
Jacobi scheme (outputs at t_k read, inputs set, every unit stepped to t_{k+1}).

- The round-trip study (master/tests/data/ssp/noise-driven.toml: the three FMUs in a loop that
  the load-cell noise drives) runs now.
- The whole vRTHS (the paper's study with the ground motion played by srths_ground_motion.fmu
  instead of the master) needs that FMU in build/fmus; it is skipped, saying so, until it is
  there.

Each test prints its wall times and the difference between the 244140 ns run and the 2^-12 s
run: a different time grid, 0.625 ns shorter per step (t_k drifts apart by 1.3 us over 2 s, 230 us
over the paper's 90 s) and a different step for every integration inside the FMUs, so the two
runs are two discretisations of the same model and differ by their discretisation errors, which
the controller's feedback carries on (and the damper's bang-bang voltage switches a step earlier
or later here and there); not a bit-for-bit comparison. Measured: studies/README.md, SSP section.
"""

import json
import time
from pathlib import Path

import numpy as np
import pytest

from fmus import FMU_DIR, ROOT
from ssp_runs import series as _series, signals as _signals, srths as _srths, srths_run as _srths_run
NOISE_STUDY = ROOT / "master" / "tests" / "data" / "ssp" / "noise-driven.toml"
PAPER_STUDY = ROOT / "studies" / "paper.toml"
GROUND_MOTION_FMU = FMU_DIR / "srths_ground_motion.fmu"
#: libcosim's step for the study's 2^-12 s (ns) and the same step in seconds for `srths --step`.
LIBCOSIM_STEP_NS = 244_140
LIBCOSIM_STEP_S = "0.00024414"


def _libcosim_run(ssp: Path, signals: dict[str, tuple[str, str]], steps: int):
    """libcosim on the archive alone: every signal's samples at t_0 .. t_steps, and wall time."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)
    start = time.perf_counter()
    execution = CosimExecution.from_ssp_file(ssp_path=str(ssp))
    observer = CosimObserver.create_time_series(buffer_size=steps + 1)
    assert execution.add_observer(observer=observer)
    refs = {}
    for column, (unit, var) in signals.items():
        index = execution.slave_index_from_instance_name(unit)
        ref = {v.name.decode(): v.reference for v in execution.slave_variables(index)}[var]
        assert observer.start_time_series(index, ref, CosimVariableType.REAL)
        refs[column] = (index, ref)
    assert execution.step(step_count=steps), "libcosim failed a step"
    wall = time.perf_counter() - start
    out = {}
    for column, (index, ref) in refs.items():
        # Step 0 alone (the samples call drops one trailing sample per step number 0), then 1..
        t0, s0, v0 = observer.time_series_real_samples(index, ref, from_step=0, sample_count=2)
        t1, s1, v1 = observer.time_series_real_samples(index, ref, from_step=1, sample_count=steps)
        assert s0 + s1 == list(range(steps + 1)), f"{column}: step numbers"
        assert np.array_equal(np.array(t0 + t1), LIBCOSIM_STEP_NS * np.arange(steps + 1))
        out[column] = np.array(v0 + v1)
    return out, wall


def _compare(ssp: Path, study_text: str, work: Path):
    """libcosim vs `srths run --system --step 244140 ns`, bit for bit; the 2^-12 s run reported."""
    signals = _signals(study_text)
    at_ns, srths_wall = _srths_run(ssp, work / "srths-ns", LIBCOSIM_STEP_S)
    steps = len(at_ns["t_s"]) - 1
    assert np.array_equal(at_ns["t_s"], np.arange(steps + 1) * LIBCOSIM_STEP_NS / 1e9)
    cosim, cosim_wall = _libcosim_run(ssp, signals, steps)
    for column in signals:
        assert np.array_equal(cosim[column], at_ns[column]), (
            f"{column}: libcosim differs from srths at 244140 ns by up to "
            f"{np.max(np.abs(cosim[column] - at_ns[column])):.3e}")
    exact, _ = _srths_run(ssp, work / "srths-exact")
    n = min(len(exact["t_s"]), steps + 1)
    print(f"\n{ssp.name}: {steps} steps; wall time libcosim {cosim_wall:.2f} s, srths {srths_wall:.2f} s")
    for column in signals:
        d = np.max(np.abs(exact[column][:n] - at_ns[column][:n]))
        peak = np.max(np.abs(exact[column]))
        print(f"  {column}: |2^-12 s run - 244140 ns run| <= {d:.3e} ({d / peak:.2e} of its peak)")
    qois = [json.loads((work / f"srths-{w}" / "summary.json").read_text())["qoi"] for w in ("exact", "ns")]
    for name, value in qois[0].items():
        d = abs(qois[1][name] - value)
        print(f"  QoI {name}: {value:.6e} at 2^-12 s, {qois[1][name]:.6e} at 244140 ns "
              f"(difference {d:.2e}" + (f", {d / abs(value):.2e} relative)" if value else ")"))


def test_libcosim_runs_the_exported_round_trip_study_as_srths_does(tmp_path):
    ssp = tmp_path / "model.ssp"
    _srths("export-ssp", "--study", NOISE_STUDY, "--out", ssp)
    _compare(ssp, NOISE_STUDY.read_text(), tmp_path)


def _whole_vrths_study(directory: Path) -> Path:
    """The paper's study with the ground motion as a unit (srths_ground_motion.fmu, output a_g in
    m/s^2) instead of the master's excitation, which then drives nothing (its record and tail
    still give the run length) and is not recorded: studies/ground-motion-fmu.toml where it is
    shipped, else made here from studies/paper.toml."""
    shipped = ROOT / "studies" / "ground-motion-fmu.toml"
    if shipped.is_file():
        return shipped
    text = PAPER_STUDY.read_text()
    unit = ('[[system.units]]\nname = "ground_motion"\nfmu = "{fmu_dir}/srths_ground_motion.fmu"\n'
            'parameters = { intensity = 0.4, tail = 10.0 }\n\n[excitation]')
    assert text.count('drives = ["structure.a_g"]') == 1 and text.count("\n[excitation]") == 1
    text = (text.replace('drives = ["structure.a_g"]', "drives = []")
                .replace("\n[excitation]", "\n" + unit)
                .replace('    "damper.f_measured -> structure.f",',
                         '    "damper.f_measured -> structure.f",\n    "ground_motion.a_g -> structure.a_g",')
                .replace('{ column = "a_g_m_s2", from = "excitation.a_g" }',
                         '{ column = "a_g_m_s2", from = "ground_motion.a_g" }'))
    path = directory / "whole-vrths.toml"
    path.write_text(text)
    return path


@pytest.mark.skipif(not GROUND_MOTION_FMU.is_file(),
                    reason=f"{GROUND_MOTION_FMU} is not built yet: the whole vRTHS needs the "
                           "ground motion as an FMU (issue 13, item 1)")
def test_libcosim_runs_the_whole_vrths_as_srths_does(tmp_path):
    study = _whole_vrths_study(tmp_path)
    ssp = tmp_path / "whole-vrths.ssp"
    _srths("export-ssp", "--study", study, "--out", ssp)
    # The ground-motion unit gives the master's excitation's run, bit for bit.
    master, _ = _srths_run_study(PAPER_STUDY, tmp_path / "paper")
    unit, _ = _srths_run(ssp, tmp_path / "ssp")
    for column in master:
        assert np.array_equal(master[column], unit[column]), column
    _compare(ssp, study.read_text(), tmp_path)


def _srths_run_study(study: Path, out: Path):
    start = time.perf_counter()
    _srths("run", "--study", study, "--out", out)
    return _series(out / "series.csv"), time.perf_counter() - start
