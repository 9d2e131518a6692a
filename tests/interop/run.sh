#!/usr/bin/env bash
# Interoperability tests of the srths FMUs (issues 2-4): builds the FMUs (scripts/build-fmus) and the
# in-process Rust references, creates the pinned Python venv (scripts/venv), runs pytest on
# tests/interop. Exit status: pytest's, with "no tests collected" (5) counted as a failure.
# Extra arguments go to pytest (e.g. -k libcosim).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
scripts/build-fmus
cargo build --release --quiet -p fmu-structure -p fmu-damper -p fmu-controller \
    --example structure_reference --example damper_reference --example controller_reference
python="$(scripts/venv)"
status=0
"$python" -m pytest tests/interop -rP "$@" || status=$?
if [[ $status -eq 5 ]]; then
    echo "tests/interop: pytest collected no tests (exit 5): failing" >&2
    exit 1
fi
exit "$status"
