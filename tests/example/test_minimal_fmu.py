"""The minimal example FMU (examples/minimal-fmu/, the template for a new FMU written with
srths-fmi): builds and packages it with cargo into a temporary folder (never build/fmus, the
product's FMUs), validates the archive with fmpy (FMPy 0.3.32, fmpy.validation.validate_fmu:
the XML schema, naming, start values, causality/variability/initial, units, ModelStructure),
and checks fmpy's step response against the analytic solution of T dy/dt + y = K u.
"""

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
TARGET = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
ID = "srths_example_lag"


@pytest.fixture(scope="module")
def fmu(tmp_path_factory) -> Path:
    """The example FMU, packaged as its README says (scripts/test builds the release library
    and the packager: `cargo build --release -p example-lag-fmu -p example-lag`)."""
    out = tmp_path_factory.mktemp("example-fmu")
    packager = TARGET / "release" / "package-example-lag"
    for binary in (TARGET / "release" / f"lib{ID}.so", packager):
        assert binary.is_file(), (f"{binary} is missing: build it with `cargo build --release "
                                  "-p example-lag-fmu -p example-lag`")
    subprocess.run([str(packager), str(TARGET), str(out)], cwd=ROOT, check=True)
    path = out / f"{ID}.fmu"
    assert path.is_file(), f"the packager did not write {path}"
    return path


def test_fmpy_validates_the_example(fmu):
    from fmpy.validation import validate_fmu

    problems = validate_fmu(str(fmu))
    assert not problems, "fmpy validate:\n" + "\n".join(problems)


def test_model_description_is_the_committed_one(fmu):
    import zipfile

    with zipfile.ZipFile(fmu) as z:
        packaged = z.read("modelDescription.xml").decode()
    committed = (ROOT / "examples" / "minimal-fmu" / "modelDescription.xml").read_text()
    assert packaged == committed


@pytest.mark.parametrize("T, K, y0, u", [(0.5, 2.0, 0.0, 1.0), (0.125, -0.5, 0.3, 0.02)])
def test_step_response_matches_the_analytic_solution(fmu, T, K, y0, u):
    """A step of height u at t = 0 from y(0) = y0: y(t) = K u + (y0 - K u) exp(-t / T) and
    dy/dt = (K u - y) / T. The model steps by the exact solution for a held input, so fmpy's
    outputs agree to rounding at every communication point, here at the default step."""
    from fmpy import read_model_description, simulate_fmu

    md = read_model_description(str(fmu))
    step = md.defaultExperiment.stepSize
    assert float(step) == 1.0 / 64.0
    stop = 2.0
    signal = np.array([(0.0, u), (stop, u)], dtype=[("time", np.float64), ("u", np.float64)])
    result = simulate_fmu(
        str(fmu),
        start_time=0.0,
        stop_time=stop,
        step_size=float(step),
        output_interval=float(step),
        start_values={"T": T, "K": K, "y0": y0},
        input=signal,
        output=["y", "dy", "omega_c"],
    )
    t = result["time"]
    assert t.size == round(stop * 64) + 1
    y = K * u + (y0 - K * u) * np.exp(-t / T)
    np.testing.assert_allclose(result["y"], y, rtol=0, atol=1e-12 * max(abs(y0), abs(K * u)))
    # dy/dt from the reported y, at every point where fmpy has set the step's input.
    np.testing.assert_allclose(result["dy"][1:], (K * u - result["y"][1:]) / T, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(result["omega_c"], 1.0 / T, rtol=1e-15)
    # It is a step response: y moves monotonically from y0 towards K u.
    assert np.all(np.diff(result["y"]) * np.sign(K * u - y0) > 0)
