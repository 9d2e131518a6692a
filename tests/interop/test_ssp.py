"""SSP archives written by `srths export-ssp`, checked by code that is not srths: the SSP 1.0
schemas shipped by pyssp-standard (XML Schema 1.0 and 1.1 forms of SystemStructureDescription,
SystemStructureParameterValues), and pyssp-standard's reader, which must find the study's
components, connections, experiment and parameter values.

The study is master/tests/data/ssp/noise-driven.toml (the three FMUs in a loop; the master's
excitation, not an FMU, drives nothing). The srths binary is the release build that scripts/test
makes ($CARGO_TARGET_DIR or target/).
"""

import os
import re
import subprocess
import tomllib
import zipfile
from pathlib import Path

import pytest
import xmlschema
from lxml import etree
from pyssp_standard.ssd import SSD
from pyssp_standard.ssp import SSP
from pyssp_standard.ssv import SSV

from fmus import FMU_DIR, ROOT
from ssp_runs import SRTHS
STUDY = ROOT / "master" / "tests" / "data" / "ssp" / "noise-driven.toml"


@pytest.fixture(scope="module")
def archive(tmp_path_factory):
    """The exported archive and its unpacked folder."""
    assert SRTHS.is_file(), f"{SRTHS} is missing: build it with `cargo build --release -p srths`"
    d = tmp_path_factory.mktemp("ssp")
    out = d / "model.ssp"
    run = subprocess.run([SRTHS, "export-ssp", "--study", STUDY, "--out", out],
                         capture_output=True, text=True, env={**os.environ, "SRTHS_FMU_DIR": str(FMU_DIR)})
    assert run.returncode == 0, run.stderr
    unpacked = d / "unpacked"
    with zipfile.ZipFile(out) as z:
        z.extractall(unpacked)
    return out, unpacked


def _validate(path: Path, schema_key: str):
    """Validates `path` against pyssp-standard's schema `schema_key` (through its own call)."""
    cls = SSV if path.suffix == ".ssv" else SSD
    with cls(path) as f:
        f.check_compliance(f.schemas[schema_key], f.namespaces)


def test_ssd_and_ssv_files_validate_against_the_ssp_1_0_schemas(archive):
    _, root = archive
    _validate(root / "SystemStructure.ssd", "ssd")
    _validate(root / "SystemStructure.ssd", "ssd11")
    ssvs = sorted((root / "resources").glob("*.ssv"))
    assert [p.name for p in ssvs] == ["damper.ssv", "structure.ssv"]
    for p in ssvs:
        _validate(p, "ssv")


def test_the_schema_check_rejects_a_misordered_ssd(archive, tmp_path):
    """The validation above can fail: <ssd:Units> after <ssd:DefaultExperiment> is invalid."""
    _, root = archive
    text = (root / "SystemStructure.ssd").read_text()
    units = re.search(r"  <ssd:Units>.*?</ssd:Units>\n", text, re.S).group(0)
    experiment = re.search(r"  <ssd:DefaultExperiment.*?</ssd:DefaultExperiment>\n", text, re.S).group(0)
    bad = tmp_path / "SystemStructure.ssd"
    bad.write_text(text.replace(units, "").replace(experiment, experiment + units))
    with pytest.raises(xmlschema.XMLSchemaValidationError):
        _validate(bad, "ssd")


def test_pyssp_standard_reads_the_study_from_the_archive(archive):
    out, root = archive
    study = tomllib.loads(STUDY.read_text())
    with SSP(out, mode="r") as ssp:
        ssd = ssp.system_structure
        assert [c.name for c in ssd.system.elements] == [u["name"] for u in study["system"]["units"]]
        assert [c.source for c in ssd.system.elements] == [
            "resources/" + Path(u["fmu"]).name for u in study["system"]["units"]]
        connections = [(c.start_element, c.start_connector, c.end_element, c.end_connector)
                       for c in ssd.connections()]
        want = []
        for c in study["system"]["connections"]:
            a, b = (s.strip() for s in c.split("->"))
            want.append((*a.split(".", 1), *b.split(".", 1)))
        assert connections == want
        assert (ssd.default_experiment.start_time, ssd.default_experiment.stop_time) == (
            0.0, study["excitation"]["duration"] + study["excitation"]["tail"])
        assert sorted(p.name for p in (root / "resources").glob("*.fmu")) == sorted(
            Path(u["fmu"]).name for u in study["system"]["units"])
    # The fixed step, as libcosim reads it (exactly the study's, written 0.000244140625).
    tree = etree.parse(str(root / "SystemStructure.ssd"))
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
          "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
          "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations"}
    steps = tree.xpath("/ssd:SystemStructureDescription/ssd:DefaultExperiment/ssd:Annotations/"
                       "ssc:Annotation[@type='com.opensimulationplatform']/osp:Algorithm/"
                       "osp:FixedStepAlgorithm/@baseStepSize", namespaces=ns)
    assert steps == ["0.000244140625"] and float(steps[0]) == study["system"]["step"] == 2.0**-12
    # Every unit's parameter values in the .ssv bound to its component, read back by pyssp.
    for unit in study["system"]["units"]:
        values = unit.get("parameters", {})
        if not values:
            continue
        with SSV(root / "resources" / f"{unit['name']}.ssv") as ssv:
            got = {p["name"]: _typed(p["type_name"], p["type_value"].parameter["value"])
                   for p in ssv.parameters}
        assert got == values and all(type(got[k]) is type(v) for k, v in values.items()), (got, values)


def _typed(type_name: str, text: str):
    """An .ssv value as the Python value TOML gives it."""
    return {"Real": float, "Integer": int, "Boolean": lambda t: {"true": True, "false": False}[t]}[type_name](text)
