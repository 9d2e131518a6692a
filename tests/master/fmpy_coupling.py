"""The srths hybrid loop driven from Python by fmpy (fmpy.fmi2.FMU2Slave): the units, wiring and
recorded signals of a study file (studies/README.md) and the same Jacobi scheme as the Rust master
(docs/model.md sections 5 to 7): at t_k read every output, set every input, then step every FMU from t_k to
t_k + h.

As a script it times the loop for the benchmark (`srths` master/benches/hybrid.rs):
    python fmpy_coupling.py --fmu-dir build/fmus --series series.csv --time [--study F]
prints one JSON line {"steps": n, "wall_time_s": s, "cpu_time_s": s} for the ground motion in series.csv.
"""

import argparse
import csv
import json
import time
import tomllib
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

DEFAULT_STUDY = Path(__file__).resolve().parents[2] / "studies" / "paper.toml"

#: The ground motion: the output a_g of the pseudo-unit "excitation".
EXCITATION = ("excitation", "a_g")

#: The fmpy setter of each model-description type.
SETTERS = {"Real": "setReal", "Integer": "setInteger", "Enumeration": "setInteger",
           "Boolean": "setBoolean", "String": "setString"}


def port(text):
    """("unit", "var") of "unit.var" (a unit name has no dot; a variable name may)."""
    unit, var = text.strip().split(".", 1)
    return unit, var


class Study:
    """What the loop needs of a study file: its units as {name: (FMU path, parameters)},
    connections (the excitation's `drives` included) as (from port, to port) pairs, recorded
    signals as {column: port} and the column that records the excitation."""

    def __init__(self, path, fmu_dir):
        with open(path, "rb") as f:
            s = tomllib.load(f)
        fmu_dir = str(Path(fmu_dir).absolute())
        # Relative FMU paths are relative to the study's folder.
        self.units = {u["name"]: (Path(path).parent / u["fmu"].replace("{fmu_dir}", fmu_dir),
                                  u.get("parameters", {}))
                      for u in s["system"]["units"]}
        self.connections = [tuple(map(port, c.split("->"))) for c in s["system"]["connections"]]
        self.connections += [(EXCITATION, port(d)) for d in s["excitation"]["drives"]]
        self.signals = {x["column"]: port(x["from"]) for x in s["output"]["signals"]}
        self.excitation_column = {p: c for c, p in self.signals.items()}[EXCITATION]


class Unit:
    """One FMU instance, initialised at t = 0 after its parameters are set."""

    def __init__(self, name, path, parameters):
        md = read_model_description(str(path))
        variables = {v.name: v for v in md.modelVariables}
        self.refs = {n: v.valueReference for n, v in variables.items()}
        self.unzipdir = extract(str(path))
        self.slave = FMU2Slave(
            guid=md.guid,
            unzipDirectory=self.unzipdir,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.slave.instantiate()
        self.slave.setupExperiment(startTime=0.0)
        for p, x in parameters.items():
            v = variables[p]
            getattr(self.slave, SETTERS[v.type])([v.valueReference], [x])
        self.slave.enterInitializationMode()
        self.slave.exitInitializationMode()

    def close(self):
        self.slave.terminate()
        self.slave.freeInstance()


def run(study, a_g, step):
    """Runs len(a_g) - 1 Jacobi steps of `step` seconds; returns {column: array} at t_k."""
    units = {name: Unit(name, path, params) for name, (path, params) in study.units.items()}
    # Per unit: the output references to read (connection sources and signals), resolved by name.
    reads = {name: [] for name in units}
    for u, v in [*study.signals.values(), *(f for f, _ in study.connections)]:
        if u != EXCITATION[0] and v not in reads[u]:
            reads[u].append(v)
    read_refs = {u: [units[u].refs[v] for v in vs] for u, vs in reads.items()}
    writes = {name: [] for name in units}
    for f, (tu, tv) in study.connections:
        writes[tu].append((f, units[tu].refs[tv]))
    write_refs = {u: [r for _, r in ws] for u, ws in writes.items()}

    n = len(a_g) - 1
    out = {c: np.empty(n + 1) for c in study.signals}
    values = {}
    for k in range(n + 1):
        t = k * step
        for u, unit in units.items():
            for v, x in zip(reads[u], unit.slave.getReal(read_refs[u])):
                values[(u, v)] = x
        values[EXCITATION] = a_g[k]
        for c, key in study.signals.items():
            out[c][k] = values[key]
        if k == n:
            break
        for u, unit in units.items():
            unit.slave.setReal(write_refs[u], [values[f] for f, _ in writes[u]])
        for unit in units.values():
            unit.slave.doStep(currentCommunicationPoint=t, communicationStepSize=step)
    for unit in units.values():
        unit.close()
    return out


def read_series(path):
    """The columns of a `srths run` series.csv as float arrays."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    return {name: data[:, i] for i, name in enumerate(header)}


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--fmu-dir", required=True, help="the folder {fmu_dir} stands for in the study")
    p.add_argument("--study", default=DEFAULT_STUDY, help="study file (default: %(default)s)")
    p.add_argument("--series", required=True,
                   help="series.csv of `srths run` (its excitation.a_g column is replayed)")
    p.add_argument("--time", action="store_true", help="print the wall time as JSON")
    a = p.parse_args()
    study = Study(a.study, a.fmu_dir)
    s = read_series(a.series)
    step = s["t_s"][1] - s["t_s"][0]
    start, cpu = time.perf_counter(), time.process_time()
    run(study, s[study.excitation_column], step)
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu
    print(json.dumps({"steps": len(s["t_s"]) - 1, "wall_time_s": wall, "cpu_time_s": cpu}))


if __name__ == "__main__":
    main()
