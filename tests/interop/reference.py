"""Runs the in-process Rust reference of an FMU (`<crate>/examples/reference.rs`, the master
loop of the srths-reference-runner crate, tests/reference-runner) on the inputs of a case.

The example binaries are the ones scripts/test builds next to the FMUs (release, in
$CARGO_TARGET_DIR or target/), run directly: a `cargo run` here could rebuild them from sources
edited after the FMUs were packaged.
"""

import os
import subprocess
from pathlib import Path

import numpy as np

import runs
from fmus import FMUS, ROOT, fmu_path
from stimuli import write_reference_input

#: Where cargo puts the release examples.
EXAMPLES = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "release" / "examples"

#: numpy type of each FMI output type as the FMU runs report it.
DTYPES = {"Real": np.float64, "Integer": np.int32, "Boolean": np.bool_}


def run_reference(fmu: str, workdir: Path, times: np.ndarray, inputs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Writes (t, inputs) to `workdir/<fmu>_input.csv`, runs the reference of `fmu`, returns its
    outputs by name (typed as the FMU's output variables) plus `t` (s)."""
    reference = FMUS[fmu]
    source = workdir / f"{fmu}_input.csv"
    target = workdir / f"{fmu}_reference.csv"
    write_reference_input(source, times, inputs)
    binary = EXAMPLES / reference.example
    assert binary.is_file(), (f"{binary} is missing: build it with `cargo build --release -p {reference.crate} "
                              f"--example {reference.example}` (scripts/test does)")
    run = subprocess.run([binary, source, target], capture_output=True, text=True)
    assert run.returncode == 0, f"the Rust reference of {fmu} failed ({run.returncode}):\n{run.stderr}"
    data = np.genfromtxt(target, delimiter=",", names=True, deletechars="", dtype=np.float64)
    assert data.size == times.size, f"the reference wrote {data.size} rows for {times.size} inputs"
    outputs = runs.outputs_of(fmu_path(fmu))
    missing = [name for name, _ in outputs if name not in data.dtype.names]
    assert not missing, f"the reference of {fmu} does not write the outputs {missing}"
    result = {"t": data["t"]}
    for name, kind in outputs:
        column = data[name]
        if kind != "Real":
            assert np.array_equal(column, np.round(column)), f"{name}: non-integer values in the reference"
        result[name] = column.astype(DTYPES[kind])
    return result
