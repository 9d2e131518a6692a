"""The FMUs under test, where scripts/build-fmus puts them, and the simulation cases.

`ALL_FMUS`: every FMU of the registry `fmus.toml` (the workspace root), by modelIdentifier.
`FMUS`: those with an in-process Rust reference run (`reference` in the registry: an example of
the model crate, `<crate>/examples/reference.rs` on tests/reference-runner), with the
cargo package and example. `CASES`: the
simulation cases, each an FMU under one stimulus (`stimuli.py`) with the check that the
stimulus reaches what the case is there for (`exercised`, on the Rust reference run). The
first case of an FMU is its default (the container test runs it).
"""

import os
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np
import pytest

import stimuli

ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = Path(os.environ.get("SRTHS_FMU_DIR", ROOT / "build" / "fmus"))


@dataclass(frozen=True)
class Reference:
    """The in-process Rust run of an FMU: cargo package and example name."""

    crate: str
    example: str


with open(ROOT / "fmus.toml", "rb") as registry:
    _REGISTRY = tomllib.load(registry)["fmu"]

#: Every FMU of fmus.toml, by modelIdentifier, in its order.
ALL_FMUS = [entry["model_identifier"] for entry in _REGISTRY]

#: modelIdentifier -> its Rust reference run, for the FMUs of fmus.toml that have one.
FMUS = {
    entry["model_identifier"]: Reference(entry["crate"], entry["reference"])
    for entry in _REGISTRY
    if "reference" in entry
}


@dataclass(frozen=True)
class Case:
    """One FMU under one stimulus."""

    fmu: str
    name: str
    #: times (s) -> input name -> values at those times.
    inputs: Callable[[np.ndarray], dict[str, np.ndarray]]
    #: (outputs of a run, the FMU's start values by name) -> what the stimulus failed to
    #: exercise (empty when all was).
    exercised: Callable[[dict[str, np.ndarray], dict[str, float]], list[str]]

    @property
    def id(self) -> str:
        return f"{self.fmu}-{self.name}"


CASES = [
    Case("srths_structure", "elcentro", stimuli.structure_inputs, stimuli.structure_exercised),
    Case("srths_damper", "command", stimuli.damper_inputs, stimuli.damper_exercised),
    Case("srths_controller", "tracking", stimuli.controller_tracking_inputs,
         stimuli.controller_tracking_exercised),
    Case("srths_controller", "constrained", stimuli.controller_constrained_inputs,
         stimuli.controller_constrained_exercised),
    Case("srths_ground_motion", "elcentro", stimuli.ground_motion_inputs,
         stimuli.ground_motion_exercised),
]
CASE_IDS = [case.id for case in CASES]


def default_case(fmu: str) -> Case:
    """The first case of `fmu`."""
    return next(case for case in CASES if case.fmu == fmu)


def fmu_path(name: str) -> Path:
    """The packaged FMU `name`; fails the test (never skips) when it has not been built."""
    path = FMU_DIR / f"{name}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run scripts/build-fmus first (scripts/test does)")
    return path
