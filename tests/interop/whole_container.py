"""The whole vRTHS as one FMU: an FMU container (fmucontainer of fmu-manipulation-toolbox 2.0)
of the four FMUs of an SSP archive written by `srths export-ssp`, with the archive's
connections as the container's internal links.

The description handed to fmucontainer comes from the archive alone: its components (the FMUs
of resources/), connections, the .ssv parameter values (start values of the embedded FMUs) and
the OSP FixedStepAlgorithm step (the container's internal step). Every output of every
component is an output of the container, named `<component>.<variable>`; nothing is wired
automatically. fmucontainer reads .ssp archives itself, but drops the .ssv parameter values, so
the description is written here as JSON.

Usage (scripts/export-container runs it in the pinned venv): whole_container.py ARCHIVE.ssp OUT.fmu
"""

import json
import shutil
import sys
import tempfile
import zipfile
from pathlib import Path

from lxml import etree

NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
      "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
      "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
      "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations"}
VALUE = {"Real": float, "Integer": int, "Boolean": lambda t: {"true": True, "false": False}[t], "String": str}


def description(archive: zipfile.ZipFile, name: str, sequential=False) -> dict:
    """The fmucontainer JSON description of the archive's system, the container named `name`.

    fmucontainer's default (parallel) schedule steps every FMU from the values of t_k and then
    copies the links: the Jacobi scheme of srths. `sequential` asks for its other schedule, each
    FMU stepped in turn after the links from those before it were copied (Gauss-Seidel)."""
    ssd = etree.fromstring(archive.read("SystemStructure.ssd"))
    fmu_of = {}
    outputs, start = [], []
    for c in ssd.xpath("/ssd:SystemStructureDescription/ssd:System/ssd:Elements/ssd:Component", namespaces=NS):
        fmu = Path(c.get("source")).name
        assert fmu not in fmu_of.values(), f"{fmu}: a container holds each FMU once"
        fmu_of[c.get("name")] = fmu
        for out in c.xpath("ssd:Connectors/ssd:Connector[@kind='output']/@name", namespaces=NS):
            outputs.append([fmu, out, f"{c.get('name')}.{out}"])
        for source in c.xpath("ssd:ParameterBindings/ssd:ParameterBinding/@source", namespaces=NS):
            ssv = etree.fromstring(archive.read(source))
            for p in ssv.xpath("ssv:Parameters/ssv:Parameter", namespaces=NS):
                value = p[0]
                start.append([fmu, p.get("name"), VALUE[etree.QName(value).localname](value.get("value"))])
    links = [[fmu_of[c.get("startElement")], c.get("startConnector"), fmu_of[c.get("endElement")], c.get("endConnector")]
             for c in ssd.xpath("/ssd:SystemStructureDescription/ssd:System/ssd:Connections/ssd:Connection",
                                namespaces=NS)]
    step = ssd.xpath("/ssd:SystemStructureDescription/ssd:DefaultExperiment/ssd:Annotations/"
                     "ssc:Annotation[@type='com.opensimulationplatform']/osp:Algorithm/"
                     "osp:FixedStepAlgorithm/@baseStepSize", namespaces=NS)
    assert len(step) == 1, "the archive declares no OSP FixedStepAlgorithm baseStepSize"
    return {
        "name": name,
        "step_size": float(step[0]),
        "auto_input": False,
        "auto_output": False,
        "auto_link": False,
        "auto_parameter": False,
        "sequential": sequential,
        "fmu": list(fmu_of.values()),
        "link": links,
        "output": outputs,
        "start": start,
    }


def build(ssp: Path, out: Path, sequential=False) -> Path:
    """Writes the container of the archive `ssp` to `out` (`sequential`: see `description`);
    raises on an fmucontainer failure."""
    from tools import error_lines, run_tool

    with tempfile.TemporaryDirectory() as tmp, zipfile.ZipFile(ssp) as archive:
        work = Path(tmp)
        desc = description(archive, out.name, sequential)
        for member in archive.namelist():
            if member.startswith("resources/") and member.endswith(".fmu"):
                (work / Path(member).name).write_bytes(archive.read(member))
        (work / "container.json").write_text(json.dumps(desc, indent=2))
        status, log = run_tool("fmucontainer", "-container", "container.json", "-fmu-directory", work)
        errors = error_lines(log)
        if status != 0 or errors or not (work / out.name).is_file():
            raise RuntimeError(f"fmucontainer failed ({status}) on {ssp}:\n{log}")
        out.parent.mkdir(parents=True, exist_ok=True)
        shutil.move(work / out.name, out)
    return out


if __name__ == "__main__":
    if len(sys.argv) != 3 or not sys.argv[2].endswith(".fmu"):
        sys.exit("usage: whole_container.py ARCHIVE.ssp OUT.fmu")
    print(f"wrote {build(Path(sys.argv[1]), Path(sys.argv[2]).resolve())}")
