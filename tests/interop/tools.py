"""The command-line tools of the pinned venv and how their logs report errors."""

import subprocess
import sys
from pathlib import Path

#: The venv's bin folder (fmpy, fmutool, fmucontainer live next to its python).
BIN = Path(sys.executable).parent


def run_tool(*args) -> tuple[int, str]:
    """Runs the venv tool `args[0]` with the rest as arguments; returns (exit status, stdout+stderr)."""
    run = subprocess.run([BIN / args[0], *map(str, args[1:])], capture_output=True, text=True)
    return run.returncode, run.stdout + run.stderr


def error_lines(log: str) -> list[str]:
    """The lines the fmu-manipulation-toolbox logger writes at ERROR level or above."""
    return [line for line in log.splitlines() if line.startswith(("ERROR", "FATAL", "CRITICAL"))]
