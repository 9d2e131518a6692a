#!/usr/bin/env bash
# The master's Python interop test: builds the FMUs and the release `srths`, creates the pinned
# venv (scripts/venv), runs pytest on tests/master. "No tests collected" (5) counts as failure.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
scripts/build-fmus
cargo build --release --quiet -p srths
export SRTHS_BIN="${CARGO_TARGET_DIR:-$root/target}/release/srths"
python="$(scripts/venv)"
status=0
"$python" -m pytest tests/master -rP "$@" || status=$?
if [[ $status -eq 5 ]]; then
    echo "tests/master: pytest collected no tests (exit 5): failing" >&2
    exit 1
fi
exit "$status"
