"""The FMUs under test and where scripts/build-fmus puts them.

Each FMU is one entry of `FMUS`: its modelIdentifier and the stimulus (`stimuli.py`) that drives
its inputs in the simulation tests. Enable another FMU with its line once scripts/build-fmus
packages it.
"""

import os
from pathlib import Path

import pytest

import stimuli

ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = Path(os.environ.get("SRTHS_FMU_DIR", ROOT / "build" / "fmus"))

FMUS = {
    "srths_structure": stimuli.structure_inputs,
    "srths_damper": stimuli.damper_inputs,
    "srths_controller": stimuli.controller_inputs,
}


def fmu_path(name: str) -> Path:
    """The packaged FMU `name`; fails the test (never skips) when it has not been built."""
    path = FMU_DIR / f"{name}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run scripts/build-fmus first (tests/interop/run.sh does)")
    return path
