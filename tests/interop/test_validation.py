"""Static checks of every packaged FMU by two independent FMI tools.

- `fmpy validate X.fmu` (FMPy 0.3.32, fmpy.validation.validate_fmu): the modelDescription.xml
  against the FMI XML schema, variable names against the structured-naming grammar, unique
  names, required start values, legal causality/variability/initial combinations, no start
  value with initial="calculated", units defined, ModelStructure (Outputs list every output,
  InitialUnknowns the expected set, dependencies/dependenciesKind lengths), no backslash in
  archive paths. Exit status = number of problems.
- `fmutool -input X.fmu -check` (fmu-manipulation-toolbox 2.0): the XSD schema of the FMI
  version, then the semantic rules of FMI 2.0.5 sections 2.2.7/2.2.8 (unique names,
  causality/variability/initial combinations, start values, ModelStructure references and
  dependencies). Any error makes it exit non-zero; the test also rejects ERROR lines.

Neither tool loads the binary; the simulation tests do. The ground-motion FMU (no inputs, no
Rust reference run of its own) is simulated here: fmpy's a_g must equal the a_g of `srths run`,
bit for bit.
"""

import os
import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu

from fmus import ALL_FMUS, ROOT, fmu_path
from tools import error_lines, run_tool

#: Every packaged FMU (fmus.toml): the simulated substructures and the ground motion.
VALIDATED = ALL_FMUS

#: The srths binary of the workspace (built by scripts/test before the interop tests).
SRTHS = os.path.join(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"), "release", "srths")


@pytest.mark.parametrize("name", VALIDATED)
def test_fmpy_validate_reports_no_problem(name):
    status, log = run_tool("fmpy", "validate", fmu_path(name))
    assert status == 0, f"fmpy validate found problems:\n{log}"
    assert "No problems found." in log, log


@pytest.mark.parametrize("name", VALIDATED)
def test_fmutool_check_passes(name):
    status, log = run_tool("fmutool", "-input", fmu_path(name), "-check")
    assert status == 0, f"fmutool -check failed ({status}):\n{log}"
    errors = error_lines(log)
    assert not errors, "fmutool -check reported:\n" + "\n".join(errors)
    assert "seems to be compliant with FMI-2.0" in log, log
    assert "No semantic error against the FMI-2 standard." in log, log


@pytest.mark.parametrize("record", ["builtin:elcentro_1940_ns", "elcentro_1940_ns.txt"])
def test_fmpy_plays_the_masters_excitation_bit_for_bit(record, tmp_path):
    """fmpy.simulate_fmu of srths_ground_motion.fmu (the built-in record, and the same record from
    the FMU's resources/) at 1/4096 s: a_g equals `srths run`'s a_g column sample for sample."""
    if not os.path.isfile(SRTHS):
        pytest.fail(f"{SRTHS} is missing: cargo build --release -p srths")
    run = subprocess.run([SRTHS, "run", "--fmu-dir", fmu_path("srths_structure").parent,
                          "--duration", "5", "--tail", "0.5", "--out", tmp_path],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    master = np.genfromtxt(tmp_path / "series.csv", delimiter=",", names=True, deletechars="",
                           dtype=np.float64)
    step = 1.0 / 4096.0
    result = simulate_fmu(str(fmu_path("srths_ground_motion")), start_time=0.0,
                          stop_time=float(master["t_s"][-1]), output_interval=step,
                          output=["a_g", "end_time"],
                          start_values={"record": record, "intensity": 0.4, "tail": 0.5,
                                        "duration": 5.0})
    assert result["end_time"][0] == 5.5
    assert result["time"].shape == master["t_s"].shape
    assert np.array_equal(result["time"], master["t_s"])
    assert np.abs(master["a_g_m_s2"]).max() > 1.0  # the PGA of the first 5 s: 1.23 m/s^2 at 4.3 s
    assert np.array_equal(result["a_g"], master["a_g_m_s2"]), (
        np.flatnonzero(result["a_g"] != master["a_g_m_s2"])[:5])


def test_a_bad_record_fails_in_fmpy_with_file_and_line(tmp_path):
    """A record with a bad number: the initialisation fails and the log names file and line."""
    bad = tmp_path / "bad.txt"
    bad.write_text("0 0\n0.02 1\n0.04 1,5\n")
    messages = []
    with pytest.raises(Exception):
        simulate_fmu(str(fmu_path("srths_ground_motion")), stop_time=0.1,
                     start_values={"record": str(bad)},
                     logger=lambda *args: messages.append(args[-1].decode()
                                                          if isinstance(args[-1], bytes)
                                                          else str(args[-1])))
    assert any(str(bad) in m and "line 3" in m for m in messages), messages
