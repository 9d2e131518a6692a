"""FMI cross-check artefacts of the srths FMUs, in the layout and formats of the FMI Cross-Check
rules (modelica/fmi-cross-check, FMI-CROSS-CHECK-RULES.md 4.1, sections 9.1.4 and 9.1.5 and
appendix B). `scripts/cross-check` runs this module; `test_crosscheck.py` replays the artefacts.

For each FMU of `fmus.FMUS`, `<out>/fmus/2.0/cs/linux64/srths/<version>/<Model>/` holds:
- `<Model>.fmu`: the FMU of build/fmus as shipped;
- `<Model>_in.csv`: the inputs of the FMU's default case (`fmus.default_case`, stimuli.py), one
  row per communication point, so that an importer's linear interpolation gives the FMU exactly
  the tabulated value at each point;
- `<Model>_ref.csv`: the outputs of the FMU's in-process Rust run on those inputs
  (`reference.run_reference`: the plain-Rust substructure stepped in the master order, no FMI,
  no FMU binary), every OUTPUT_EVERY-th communication point, StartTime and StopTime included;
- `<Model>_ref.opt`: StartTime, StopTime, StepSize (the FMU's default step), RelTol (the margin
  relative to each signal's peak left to an importer on x86_64; FMPy matches bit for bit,
  test_crosscheck.py), SolverType, OutputIntervalLength;
- `ReadMe.md` and `LICENSE.txt`.

CSV files: comma-separated, header of double-quoted names with `time` first, numbers as the
shortest decimal that parses back to the same double (C float literals), Booleans as 0 and 1,
at most 1 MB each.
"""

import math
import shutil
import sys
import tempfile
from pathlib import Path

import numpy as np
from fmpy import read_model_description

import runs
from fmus import FMUS, ROOT, default_case, fmu_path
from reference import run_reference

#: The rules' folder of an FMI 2.0 co-simulation FMU for Linux x86_64, and the tool's name.
PLATFORM = ("2.0", "cs", "linux64")
TOOL = "srths"
#: Simulated window (s): El Centro's strong motion (PGA at 2.12 s; the structure's first-floor
#: drift reaches 2.3 mm by 3.5 s) in at most 1 MB of inputs at every step.
START_TIME = 0.0
STOP_TIME = 3.5
#: The reference keeps every OUTPUT_EVERY-th communication point (1/512 s at 1/4096 s steps).
OUTPUT_EVERY = 8
#: Largest difference from the reference, relative to the signal's peak, an importer may show.
REL_TOL = 1e-12
#: Largest CSV file the rules allow (bytes).
MAX_CSV_BYTES = 1_000_000


def model_dir(out: Path, fmu: str) -> Path:
    """The folder of `fmu`'s artefacts under `out` (fmus/2.0/cs/linux64/srths/<version>/<Model>)."""
    version = read_model_description(str(fmu_path(fmu))).version
    return out.joinpath("fmus", *PLATFORM, TOOL, version, fmu)


def literal(value) -> str:
    """A CSV number: a bool as 0 or 1, an integer as such, a float as the shortest decimal that
    parses back to it."""
    if isinstance(value, (bool, np.bool_)):
        return "1" if value else "0"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{value} has no CSV literal")
    return repr(value)


def write_csv(path: Path, columns: dict[str, np.ndarray]) -> None:
    """`columns` (time first) as a cross-check CSV; fails past MAX_CSV_BYTES."""
    names = list(columns)
    assert names[0] == "time", f"{path.name}: the first column must be time, not {names[0]}"
    lines = [",".join(f'"{name}"' for name in names)]
    lines += [",".join(literal(v) for v in row) for row in zip(*columns.values())]
    text = "\n".join(lines) + "\n"
    if len(text) > MAX_CSV_BYTES:
        raise ValueError(f"{path}: {len(text)} bytes, more than the {MAX_CSV_BYTES} a cross-check CSV may have")
    path.write_text(text)


def readme(fmu: str, step: float, case_name: str, inputs: list[str], outputs: list[str]) -> str:
    md = read_model_description(str(fmu_path(fmu)))
    return f"""# {fmu} (srths {md.version})

{md.description}

FMI 2.0 co-simulation, linux64 (x86_64, glibc 2.17 or later), exported by srths
({md.generationTool}), licence {md.license} (LICENSE.txt).

## Experiment

- `{fmu}_in.csv`: the inputs {', '.join(inputs)} of the srths interoperability case
  "{case_name}" (tests/interop/stimuli.py), one row per communication point.
- Fixed communication step {step!r} s from {START_TIME!r} s to {STOP_TIME!r} s, all parameters at
  their start values; set the inputs of t_k, do the step from t_k, read the outputs at t_(k+1).
- `{fmu}_ref.csv`: the outputs {', '.join(outputs)} every {OUTPUT_EVERY} steps
  ({OUTPUT_EVERY * step!r} s). They come from the in-process Rust run of the model (the plain-Rust
  substructure stepped in the same master order, without FMI and without this FMU's binary), not
  from a run of the FMU.
- `{fmu}_ref.opt`: an importer on x86_64 should match every output to RelTol ({REL_TOL:g}) of
  the signal's peak; FMPy 0.3.32 matches it bit for bit (tests/interop/test_crosscheck.py of srths).

Made by `scripts/cross-check` of srths.
"""


def licence() -> str:
    """The dual licence of srths: both texts."""
    texts = [(ROOT / name).read_text() for name in ("LICENSE-MIT", "LICENSE-APACHE")]
    return ("srths is licensed under either of the MIT licence or the Apache License 2.0, at your "
            "option. Both texts follow.\n\n" + "\n\n".join(texts))


def write_artefacts(out: Path) -> list[Path]:
    """Writes the artefacts of every FMU under `out`; returns the model folders."""
    written = []
    for fmu in FMUS:
        case = default_case(fmu)
        path = fmu_path(fmu)
        step = runs.default_step(path)
        steps = round((STOP_TIME - START_TIME) / step)
        assert steps % OUTPUT_EVERY == 0, f"{steps} steps is not a multiple of {OUTPUT_EVERY}"
        times = START_TIME + step * np.arange(steps + 1)
        inputs = case.inputs(times)
        with tempfile.TemporaryDirectory() as work:
            ref = run_reference(fmu, Path(work), times, inputs)
        outputs = [name for name, _ in runs.outputs_of(path)]

        folder = model_dir(out, fmu)
        if folder.exists():
            shutil.rmtree(folder)
        folder.mkdir(parents=True)
        shutil.copyfile(path, folder / f"{fmu}.fmu")
        write_csv(folder / f"{fmu}_in.csv", {"time": times, **inputs})
        kept = slice(None, None, OUTPUT_EVERY)
        write_csv(folder / f"{fmu}_ref.csv", {"time": ref["t"][kept], **{n: ref[n][kept] for n in outputs}})
        (folder / f"{fmu}_ref.opt").write_text(
            f"StartTime, {START_TIME!r}\nStopTime, {STOP_TIME!r}\nStepSize, {step!r}\nRelTol, {REL_TOL!r}\n"
            f"SolverType, FixedStep\nOutputIntervalLength, {OUTPUT_EVERY * step!r}\n")
        (folder / "ReadMe.md").write_text(readme(fmu, step, case.name, list(inputs), outputs))
        (folder / "LICENSE.txt").write_text(licence())
        written.append(folder)
    return written


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(f"usage: {sys.argv[0]} <output folder>")
    for folder in write_artefacts(Path(sys.argv[1]).resolve()):
        print(f"wrote {folder}")
