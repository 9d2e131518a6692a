"""scripts/paper-comparison: the paper's numbers beside srths's (docs/paper-comparison.md).

1. A short-record run (5 s of El Centro + 1 s tail, 40 campaign samples per study) must produce
   exactly the committed reference tests/docs/paper-comparison-short.md. Every number comes from
   deterministic seeded runs, and the document holds no paths or timings, so a difference means
   the code's numbers (or the document's format) changed. To accept a change, regenerate it:

       scripts/paper-comparison --out out/pc-short --doc out/pc-short/doc.md \\
           --duration 5 --tail 1 --samples 40 && cp out/pc-short/doc.md tests/docs/paper-comparison-short.md

2. The committed full artefact docs/paper-comparison.md must come from the current version of the
   script (its header holds the sha256 of the script's text), must be a full run (not
   shortened, 200 samples), and every image it embeds must exist. Regenerate it with
   `scripts/paper-comparison` (a few minutes).
"""

import hashlib
import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "paper-comparison"
REFERENCE = ROOT / "tests" / "docs" / "paper-comparison-short.md"
FULL = ROOT / "docs" / "paper-comparison.md"
SHORT_ARGS = ["--duration", "5", "--tail", "1", "--samples", "40"]
HASH_LINE = re.compile(r"script sha256 `([0-9a-f]{64})`")


def script_hash() -> str:
    return hashlib.sha256(SCRIPT.read_bytes()).hexdigest()


def test_short_run_matches_reference(tmp_path):
    doc = tmp_path / "doc" / "paper-comparison.md"
    proc = subprocess.run(
        [str(SCRIPT), "--out", str(tmp_path / "work"), "--doc", str(doc), *SHORT_ARGS],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr[-4000:]
    produced = doc.read_text()
    assert str(tmp_path) not in produced, "the document must hold no absolute paths"
    assert "SHORTENED TEST RUN" in produced
    for link in re.findall(r"\]\((img/[^)]+\.png)\)", produced):
        assert (doc.parent / link).is_file(), link
    expected = REFERENCE.read_text()
    if produced != expected:
        import difflib

        diff = "".join(
            difflib.unified_diff(
                expected.splitlines(True),
                produced.splitlines(True),
                "tests/docs/paper-comparison-short.md",
                "produced",
            )
        )
        raise AssertionError(
            "the short-record paper comparison changed (see the module docstring to accept "
            "it):\n" + diff[:8000]
        )


def test_full_document_is_current():
    text = FULL.read_text()
    m = HASH_LINE.search(text)
    assert m, "docs/paper-comparison.md has no script hash line"
    assert m.group(1) == script_hash(), (
        "docs/paper-comparison.md was produced by another version of scripts/paper-comparison: "
        "rerun scripts/paper-comparison"
    )
    assert "full run, the paper's setting" in text
    assert "SHORTENED" not in text
    assert "200 Latin Hypercube samples per study" in text
    links = re.findall(r"\]\((img/[^)]+\.png)\)", text)
    assert links
    for link in links:
        assert (FULL.parent / link).is_file(), link


def test_reference_is_from_current_script():
    m = HASH_LINE.search(REFERENCE.read_text())
    assert m and m.group(1) == script_hash(), (
        "tests/docs/paper-comparison-short.md is from another version of the script: regenerate it"
    )
