"""The FMI cross-check artefacts (crosscheck.py, scripts/cross-check) follow the rules' layout and
CSV format, and an importer that replays `<Model>_in.csv` reproduces `<Model>_ref.csv`: FMPy
0.3.32 (fmpy.simulate_fmu at the `_ref.opt` StepSize, the inputs read by fmpy.util.read_csv) on
the packaged FMU against the reference of the in-process Rust run: every output bit for bit (the
FMU and the reference run the same Rust code; RelTol in `_ref.opt` is the margin left to other
importers). A replay of inputs 1 % off differs by more than 1000 RelTol (the comparison can
fail).
"""

import re

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.util import read_csv

import crosscheck
import runs
from compare import relative_differences
from fmus import FMUS, fmu_path
from reference import DTYPES

FILES = {"{m}.fmu", "{m}_in.csv", "{m}_ref.csv", "{m}_ref.opt", "ReadMe.md", "LICENSE.txt"}


@pytest.fixture(scope="module")
def artefacts(tmp_path_factory):
    out = tmp_path_factory.mktemp("cross-check")
    folders = crosscheck.write_artefacts(out)
    return {folder.name: folder for folder in folders}


def options(folder) -> dict[str, float]:
    """The `_ref.opt` entries (`Key, value` lines)."""
    result = {}
    for line in (folder / f"{folder.name}_ref.opt").read_text().splitlines():
        key, value = (part.strip() for part in line.split(","))
        result[key] = float(value) if key != "SolverType" else value
    return result


def reference_outputs(folder) -> dict[str, np.ndarray]:
    """The `_ref.csv` columns, each typed as the FMU's output (Integer and Boolean ones must be
    whole numbers), plus `time`."""
    data = read_csv(folder / f"{folder.name}_ref.csv")
    kinds = dict(runs.outputs_of(fmu_path(folder.name)))
    result = {"time": data["time"]}
    for name in data.dtype.names[1:]:
        if kinds[name] != "Real":
            assert np.array_equal(data[name], np.round(data[name])), f"{folder.name}_ref.csv: {name} not whole"
        result[name] = data[name].astype(DTYPES[kinds[name]])
    return result


def replay(folder, scale: float = 1.0) -> np.ndarray:
    """fmpy on the folder's FMU with its `_in.csv` (times `scale`d inputs), per `_ref.opt`. An
    FMU without inputs gets its first Real parameter with a non-zero start value `scale`d
    instead."""
    model = folder.name
    opt = options(folder)
    signal = read_csv(folder / f"{model}_in.csv")
    for name in signal.dtype.names[1:]:
        signal[name] *= scale
    start_values = {}
    if len(signal.dtype.names) == 1 and scale != 1.0:
        md = read_model_description(str(folder / f"{model}.fmu"))
        first = next(v for v in md.modelVariables
                     if v.causality == "parameter" and v.type == "Real" and float(v.start) != 0.0)
        start_values[first.name] = float(first.start) * scale
    reference = read_csv(folder / f"{model}_ref.csv")
    return simulate_fmu(str(folder / f"{model}.fmu"), start_time=opt["StartTime"], stop_time=opt["StopTime"],
                        output_interval=opt["StepSize"], input=signal, start_values=start_values,
                        output=list(reference.dtype.names[1:]))


def test_layout_and_files(artefacts):
    assert set(artefacts) == set(FMUS)
    for model, folder in artefacts.items():
        version = read_model_description(str(fmu_path(model))).version
        assert folder.relative_to(folder.parents[6]).parts == ("fmus", "2.0", "cs", "linux64", "srths", version, model)
        assert {p.name for p in folder.iterdir()} == {f.format(m=model) for f in FILES}
        assert (folder / f"{model}.fmu").read_bytes() == fmu_path(model).read_bytes(), f"{model}: not the shipped FMU"
        opt = options(folder)
        assert {"StartTime", "StopTime", "StepSize", "RelTol"} <= set(opt), f"{model}_ref.opt: {opt}"
        assert opt["StepSize"] == runs.default_step(fmu_path(model))


def test_csv_files_follow_the_rules(artefacts):
    for model, folder in artefacts.items():
        md = read_model_description(str(fmu_path(model)))
        causality = {v.name: v.causality for v in md.modelVariables}
        inputs = [v.name for v in md.modelVariables if v.causality == "input"]
        opt = options(folder)
        for kind in ("in", "ref"):
            path = folder / f"{model}_{kind}.csv"
            text = path.read_text()
            assert len(text.encode()) <= 1_000_000, f"{path.name}: {len(text.encode())} bytes"
            lines = text.splitlines()
            names = re.findall(r'"([^"]*)"', lines[0])
            assert lines[0] == ",".join(f'"{n}"' for n in names), f"{path.name}: header {lines[0]}"
            assert names[0] == "time" and all(n in causality for n in names[1:]), f"{path.name}: {names}"
            assert all(not line.endswith(",") and len(line.split(",")) == len(names) for line in lines[1:])
            data = read_csv(path)
            assert np.all(np.diff(data["time"]) > 0), f"{path.name}: time does not increase"
            assert (data["time"][0], data["time"][-1]) == (opt["StartTime"], opt["StopTime"]), path.name
            if kind == "in":
                assert sorted(names[1:]) == sorted(inputs), f"{path.name}: {names[1:]}, the FMU's inputs {inputs}"
                assert np.array_equal(np.diff(data["time"]), np.full(data.size - 1, opt["StepSize"]))
            else:
                assert all(causality[n] == "output" for n in names[1:]) and len(names) - 1 <= 10


@pytest.mark.parametrize("model", list(FMUS))
def test_fmpy_replays_the_inputs_to_the_reference(artefacts, model):
    folder = artefacts[model]
    opt = options(folder)
    reference = reference_outputs(folder)
    result = replay(folder)
    at = np.searchsorted(result["time"], reference["time"])
    assert np.array_equal(result["time"][at], reference["time"]), f"{model}: fmpy's points miss the reference's"
    names = list(reference)[1:]
    diffs = relative_differences({n: result[n][at] for n in names}, reference, names)
    print(f"{model}: fmpy replay vs reference, max relative differences {diffs}")
    assert max(diffs.values()) == 0.0, f"{model}: the replay differs from the reference: {diffs}"

    other = replay(folder, scale=1.01)
    diffs = relative_differences({n: other[n][at] for n in names}, reference, names)
    assert max(diffs.values()) > 1e3 * opt["RelTol"], f"{model}: inputs (or, without inputs, a parameter) 1 % off still match: {diffs}"
