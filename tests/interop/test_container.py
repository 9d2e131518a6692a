"""Every FMU wrapped alone in an FMU container built by `fmucontainer` (fmu-manipulation-toolbox
2.0) from a JSON description (explicit inputs and outputs under the FMU's own names, no
auto-wiring, the FMU's default step as the container's internal step), then simulated by fmpy
under the FMU's default case (fmus.CASES): the container builds without error, passes `fmpy validate`, and every
output matches the direct FMU to 1e-12 of its peak at every communication point.
"""

import json
import shutil
from pathlib import Path

import pytest

import runs
from compare import assert_agree
from fmus import FMUS, default_case, fmu_path
from tools import error_lines, run_tool


def build_container(fmu: Path, workdir: Path) -> Path:
    """Writes the JSON description next to a copy of `fmu`, runs fmucontainer, returns the
    container; fails on a non-zero exit or an ERROR line."""
    shutil.copy(fmu, workdir / fmu.name)
    inputs = [v for v in _variables(fmu) if v.causality == "input"]
    outputs = [v for v in _variables(fmu) if v.causality == "output"]
    description = {
        "name": f"{fmu.stem}_container.fmu",
        "step_size": runs.default_step(fmu),
        "auto_input": False,
        "auto_output": False,
        "auto_link": False,
        "auto_parameter": False,
        "fmu": [fmu.name],
        "input": [[v.name, fmu.name, v.name] for v in inputs],
        "output": [[fmu.name, v.name, v.name] for v in outputs],
    }
    (workdir / "container.json").write_text(json.dumps(description, indent=2))
    status, log = run_tool("fmucontainer", "-container", "container.json", "-fmu-directory", workdir)
    assert status == 0, f"fmucontainer failed ({status}):\n{log}"
    errors = error_lines(log)
    assert not errors, "fmucontainer reported:\n" + "\n".join(errors)
    container = workdir / description["name"]
    assert container.is_file(), f"fmucontainer wrote no {container.name}:\n{log}"
    return container


def _variables(fmu: Path):
    from fmpy import read_model_description

    return read_model_description(str(fmu)).modelVariables


@pytest.mark.parametrize("name", list(FMUS))
def test_container_matches_direct_fmu(cached_runs, tmp_path, name):
    times, inputs, direct = cached_runs.fmpy(default_case(name))
    container = build_container(fmu_path(name), tmp_path)

    from fmpy.validation import validate_fmu

    problems = validate_fmu(str(container))
    assert not problems, "fmpy validate on the container:\n" + "\n".join(problems)

    wrapped = runs.fmpy_run(container, times, inputs)
    names = [n for n, _ in runs.outputs_of(fmu_path(name))]
    assert_agree(wrapped, direct, names, 1e-12, f"{name}: container vs direct FMU in fmpy", allow_zero=True)
