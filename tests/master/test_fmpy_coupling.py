"""The coupled hybrid run of the paper's study (studies/paper.toml) driven from Python by fmpy
(fmpy_coupling.py: FMU2Slave, the same Jacobi loop) agrees with the Rust master's `srths run`
through the same FMUs to 1e-10 of each signal's peak, on the first 5 s (PGA at 4.3 s) of the
built-in El Centro N-S record at 40 % plus a 0.5 s tail. The excitation itself is rebuilt here
independently (numpy.interp of master/data's record).
"""

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import fmpy_coupling

ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = Path(os.environ.get("SRTHS_FMU_DIR", ROOT / "build" / "fmus"))
STEP = 1.0 / 4096.0
G = 9.80665
STUDY = fmpy_coupling.Study(fmpy_coupling.DEFAULT_STUDY, FMU_DIR)


def srths_binary():
    """$SRTHS_BIN, else the release binary of the target folder (scripts/test builds it)."""
    if "SRTHS_BIN" in os.environ:
        return os.environ["SRTHS_BIN"]
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    binary = target / "release" / "srths"
    assert binary.is_file(), f"{binary} is missing: build it with `cargo build --release -p srths`"
    return str(binary)


@pytest.fixture(scope="module")
def rust_series(tmp_path_factory):
    for path, _ in STUDY.units.values():
        assert path.is_file(), "run scripts/build-fmus first"
    out = tmp_path_factory.mktemp("run")
    subprocess.run(
        [srths_binary(), "run", "--study", str(fmpy_coupling.DEFAULT_STUDY),
         "--backend", "fmu", "--fmu-dir", str(FMU_DIR),
         "--duration", "5", "--tail", "0.5", "--out", str(out)],
        check=True,
    )
    return fmpy_coupling.read_series(out / "series.csv")


def test_excitation_matches_an_independent_resampling(rust_series):
    rec = np.loadtxt(ROOT / "master" / "data" / "elcentro_1940_ns.txt")
    rec = rec[rec[:, 0] <= 5.0]
    # 0.5 s zero tail: one record interval of ramp to zero, then zeros.
    t_rec = np.concatenate([rec[:, 0], [rec[-1, 0] + 0.02, rec[-1, 0] + 0.5]])
    a_rec = np.concatenate([0.4 * G * rec[:, 1], [0.0, 0.0]])
    t = rust_series["t_s"]
    assert t[1] - t[0] == STEP and len(t) == 5.5 * 4096 + 1
    a = np.interp(t, t_rec, a_rec)
    peak = np.abs(a).max()
    assert peak > 1.2  # 40 % of the 0.313 g PGA at 4.3 s
    np.testing.assert_allclose(rust_series[STUDY.excitation_column], a, rtol=0, atol=1e-12 * peak)


def test_fmpy_jacobi_loop_matches_the_rust_master(rust_series):
    py = fmpy_coupling.run(STUDY, rust_series[STUDY.excitation_column], STEP)
    for name in STUDY.signals:
        ref = rust_series[name]
        peak = np.abs(ref).max()
        assert peak > 0, f"{name} is identically zero"
        err = np.abs(py[name] - ref).max()
        assert err <= 1e-10 * peak, f"{name}: max |fmpy - rust| = {err:e} (peak {peak:e})"
