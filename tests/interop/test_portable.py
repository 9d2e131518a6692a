"""The shipped FMU binaries are portable: every binary in every FMU of build/fmus needs at most
glibc 2.17 (scripts/build-fmus links them with cargo-zigbuild against glibc 2.17), so the FMUs
load on RHEL/Rocky 7 and 8, Ubuntu 20.04 and Debian 11; they link only libraries every glibc
system has, and they are stripped.

Read from the ELF file with binutils' readelf: the version needs (`.gnu.version_r`, what the
dynamic loader checks before it loads the binary) and the version of every undefined dynamic
symbol (which symbol asks for a version, for the message). Bit-for-bit results of these
binaries are the business of test_fmpy.py (fmpy on the FMUs against the in-process Rust runs,
a native build) and of the master's default_study test (the FMU backend on build/fmus).
"""

import re
import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest

from fmus import ALL_FMUS, FMU_DIR

#: The oldest glibc the FMUs support.
GLIBC = (2, 17)
#: The shared libraries a glibc 2.17 system has (glibc's own and GCC's unwinder).
SYSTEM_LIBRARIES = {"libc.so.6", "libm.so.6", "libpthread.so.0", "libdl.so.2", "librt.so.1",
                    "ld-linux-x86-64.so.2", "libgcc_s.so.1"}


def readelf(binary: Path, *options: str) -> str:
    tool = shutil.which("readelf")
    assert tool, "readelf (binutils) is not on PATH"
    run = subprocess.run([tool, "--wide", *options, str(binary)], capture_output=True, text=True)
    assert run.returncode == 0, f"readelf {' '.join(options)} {binary} failed:\n{run.stderr}"
    return run.stdout


def version_needs(binary: Path) -> dict[str, list[str]]:
    """The versions the binary needs, by library (`.gnu.version_r`)."""
    needs = {}
    library = None
    for line in readelf(binary, "--version-info").splitlines():
        if m := re.search(r"File: (\S+)\s+Cnt:", line):
            library = m[1]
            needs[library] = []
        elif (m := re.search(r"Name: (\S+)\s+Flags:", line)) and library is not None:
            needs[library].append(m[1])
    return needs


def undefined_symbols(binary: Path) -> list[tuple[str, str]]:
    """(symbol, version) of every undefined versioned dynamic symbol."""
    symbols = []
    for line in readelf(binary, "--dyn-syms").splitlines():
        fields = line.split()
        if len(fields) >= 8 and fields[6] == "UND" and "@" in fields[7]:
            name, _, version = fields[7].partition("@")
            symbols.append((name, version.lstrip("@")))
    return symbols


def glibc_version(version: str) -> tuple[int, ...] | None:
    """(2, 34) for GLIBC_2.34; None for a version of another library (GCC_3.0)."""
    m = re.fullmatch(r"GLIBC_(\d+(?:\.\d+)*)", version)
    return tuple(int(part) for part in m[1].split(".")) if m else None


def shipped_binaries(tmp_path: Path) -> dict[str, Path]:
    """Every binaries/linux64/*.so of every FMU in FMU_DIR, extracted, by `<fmu>/<binary>`;
    fails unless each FMU of fmus.ALL_FMUS (fmus.toml) is there."""
    fmus = sorted(FMU_DIR.glob("*.fmu"))
    missing = sorted(set(ALL_FMUS) - {fmu.stem for fmu in fmus})
    if missing:
        pytest.fail(f"{missing} missing in {FMU_DIR}: run scripts/build-fmus first (scripts/test does)")
    binaries = {}
    for fmu in fmus:
        with zipfile.ZipFile(fmu) as archive:
            for name in archive.namelist():
                if name.startswith("binaries/linux64/") and name.endswith(".so"):
                    target = tmp_path / fmu.stem / Path(name).name
                    target.parent.mkdir(parents=True, exist_ok=True)
                    target.write_bytes(archive.read(name))
                    binaries[f"{fmu.name}/{name}"] = target
        assert any(key.startswith(f"{fmu.name}/") for key in binaries), f"{fmu} has no linux64 binary"
    return binaries


def test_shipped_binaries_need_at_most_glibc_2_17(tmp_path):
    problems = []
    for what, binary in shipped_binaries(tmp_path).items():
        needs = version_needs(binary)
        glibc = [v for versions in needs.values() for v in versions if glibc_version(v)]
        assert glibc, f"{what}: no GLIBC version need found (is it a dynamically linked ELF binary?)"
        too_new = {v for v in glibc if glibc_version(v) > GLIBC}
        if too_new:
            symbols = sorted(f"{name}@{version}" for name, version in undefined_symbols(binary)
                             if version in too_new)
            problems.append(f"{what} needs {sorted(too_new, key=glibc_version)}: {', '.join(symbols)}")
        unknown = set(needs) - SYSTEM_LIBRARIES
        if unknown:
            problems.append(f"{what} needs versions of libraries outside glibc and libgcc_s: {sorted(unknown)}")
    assert not problems, "binaries that do not load on glibc 2.17:\n" + "\n".join(problems)


def test_shipped_binaries_link_only_system_libraries_and_are_stripped(tmp_path):
    problems = []
    for what, binary in shipped_binaries(tmp_path).items():
        needed = re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", readelf(binary, "--dynamic"))
        assert needed, f"{what}: no NEEDED entry (is it a dynamically linked ELF binary?)"
        if set(needed) - SYSTEM_LIBRARIES:
            problems.append(f"{what} links {sorted(set(needed) - SYSTEM_LIBRARIES)}")
        sections = readelf(binary, "--section-headers")
        for section in (".symtab", ".debug_info"):
            if re.search(rf"\s{re.escape(section)}\s", sections):
                problems.append(f"{what} is not stripped: it has a {section} section")
    assert not problems, "\n".join(problems)
