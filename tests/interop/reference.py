"""Runs the in-process Rust reference (fmu-structure/examples/reference.rs) on an input CSV."""

import subprocess
from pathlib import Path

import numpy as np

from fmus import ROOT
from stimuli import write_reference_input

COMMAND = ["cargo", "run", "--release", "-q", "-p", "fmu-structure", "--example", "reference", "--"]


def run_reference(workdir: Path, times, a_g, f) -> np.ndarray:
    """Writes (t, a_g, f) to `workdir/input.csv`, runs the reference, returns its outputs as a
    structured array with columns t, x[1..3], v[1..3], a[1..3]."""
    source = workdir / "input.csv"
    target = workdir / "reference.csv"
    write_reference_input(source, times, a_g, f)
    run = subprocess.run(COMMAND + [str(source), str(target)], cwd=ROOT, capture_output=True, text=True)
    assert run.returncode == 0, f"the Rust reference failed ({run.returncode}):\n{run.stderr}"
    data = np.genfromtxt(target, delimiter=",", names=True, deletechars="", dtype=np.float64)
    assert data.size == times.size, f"the reference wrote {data.size} rows for {times.size} inputs"
    return data
