"""`srths` runs of SSP archives for the SSP interop tests (libcosim, Ecos, the one-FMU container).

The srths binary is the release build that scripts/test makes ($CARGO_TARGET_DIR or target/);
the FMUs are those of build/fmus (fmus.FMU_DIR).
"""

import csv
import os
import subprocess
import time
import tomllib
from pathlib import Path

import numpy as np

from fmus import FMU_DIR, ROOT

SRTHS = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "release" / "srths"
#: The whole vRTHS: the paper's study with the ground motion played by srths_ground_motion.fmu.
WHOLE_VRTHS_STUDY = ROOT / "studies" / "ground-motion-fmu.toml"


def srths(*args) -> str:
    """Runs `srths args...` with the FMUs of FMU_DIR; fails on a non-zero exit; returns stdout."""
    assert SRTHS.is_file(), f"{SRTHS} is missing: build it with `cargo build --release -p srths`"
    run = subprocess.run([SRTHS, *map(str, args)], capture_output=True, text=True,
                         env={**os.environ, "SRTHS_FMU_DIR": str(FMU_DIR)})
    assert run.returncode == 0, run.stderr
    return run.stdout


def series(path: Path) -> dict[str, np.ndarray]:
    """The columns of a series.csv by header name."""
    with open(path) as f:
        rows = list(csv.reader(f))
    return {name: np.array([float(r[i]) for r in rows[1:]]) for i, name in enumerate(rows[0])}


def srths_run(ssp: Path, out: Path, step=None):
    """`srths run --system ssp [--step step]`: (its series.csv columns, wall time in s)."""
    args = ["run", "--system", ssp, "--out", out] + (["--step", step] if step else [])
    start = time.perf_counter()
    srths(*args)
    return series(out / "series.csv"), time.perf_counter() - start


def signals(study_text: str) -> dict[str, tuple[str, str]]:
    """The study's recorded signals of FMU units: column -> (unit, variable)."""
    recorded = tomllib.loads(study_text)["output"]["signals"]
    return {s["column"]: tuple(s["from"].split(".", 1)) for s in recorded
            if not s["from"].startswith("excitation.")}
