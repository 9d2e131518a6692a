"""The srths hybrid loop driven from Python by fmpy (fmpy.fmi2.FMU2Slave): the three FMUs, the
same wiring and the same Jacobi scheme as the Rust master (MODEL.md section 4): at t_k read every
output, set every input, then step every FMU from t_k to t_k + h.

As a script it times the loop for the benchmark (`srths` master/benches/hybrid.rs):
    python fmpy_coupling.py --fmu-dir build/fmus --series series.csv --time
prints one JSON line {"steps": n, "wall_time_s": s, "cpu_time_s": s} for the ground motion in series.csv.
"""

import argparse
import csv
import json
import time
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

#: The wiring of master/src/wiring.rs: (from unit, from variable, to unit, to variable).
CONNECTIONS = [
    ("ground", "a_g", "structure", "a_g"),
    ("structure", "x[1]", "controller", "x_ref"),
    ("damper", "x_m", "controller", "x_meas"),
    ("controller", "u", "damper", "u"),
    ("damper", "f_measured", "structure", "f"),
]

#: Recorded signals, named as the columns of `srths run`'s series.csv.
PROBES = {
    "x1_m": ("structure", "x[1]"),
    "x2_m": ("structure", "x[2]"),
    "x3_m": ("structure", "x[3]"),
    "x_m_m": ("damper", "x_m"),
    "u_m": ("controller", "u"),
    "f_N": ("damper", "f"),
    "f_measured_N": ("damper", "f_measured"),
    "voltage_V": ("damper", "voltage"),
}

UNITS = ("structure", "damper", "controller")


class Unit:
    """One FMU instance, initialised at t = 0 with its default parameters."""

    def __init__(self, fmu_dir, name):
        path = str(Path(fmu_dir) / f"srths_{name}.fmu")
        md = read_model_description(path)
        self.refs = {v.name: v.valueReference for v in md.modelVariables}
        self.unzipdir = extract(path)
        self.slave = FMU2Slave(
            guid=md.guid,
            unzipDirectory=self.unzipdir,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.slave.instantiate()
        self.slave.setupExperiment(startTime=0.0)
        self.slave.enterInitializationMode()
        self.slave.exitInitializationMode()

    def close(self):
        self.slave.terminate()
        self.slave.freeInstance()


def run(fmu_dir, a_g, step):
    """Runs len(a_g) - 1 Jacobi steps of `step` seconds; returns {column: array} at t_k."""
    units = {name: Unit(fmu_dir, name) for name in UNITS}
    # Per unit: the output references to read (connection sources and probes), resolved by name.
    reads = {name: [] for name in UNITS}
    for _, (u, v) in PROBES.items():
        if v not in reads[u]:
            reads[u].append(v)
    for fu, fv, _, _ in CONNECTIONS:
        if fu != "ground" and fv not in reads[fu]:
            reads[fu].append(fv)
    read_refs = {u: [units[u].refs[v] for v in vs] for u, vs in reads.items()}
    writes = {name: [] for name in UNITS}
    for fu, fv, tu, tv in CONNECTIONS:
        writes[tu].append((fu, fv, units[tu].refs[tv]))
    write_refs = {u: [r for _, _, r in ws] for u, ws in writes.items()}

    n = len(a_g) - 1
    out = {c: np.empty(n + 1) for c in PROBES}
    values = {}
    for k in range(n + 1):
        t = k * step
        for u in UNITS:
            for v, x in zip(reads[u], units[u].slave.getReal(read_refs[u])):
                values[(u, v)] = x
        values[("ground", "a_g")] = a_g[k]
        for c, key in PROBES.items():
            out[c][k] = values[key]
        if k == n:
            break
        for u in UNITS:
            units[u].slave.setReal(write_refs[u], [values[(fu, fv)] for fu, fv, _ in writes[u]])
        for u in UNITS:
            units[u].slave.doStep(currentCommunicationPoint=t, communicationStepSize=step)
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
    p.add_argument("--fmu-dir", required=True)
    p.add_argument("--series", required=True, help="series.csv of `srths run` (its a_g column is replayed)")
    p.add_argument("--time", action="store_true", help="print the wall time as JSON")
    a = p.parse_args()
    s = read_series(a.series)
    step = s["t_s"][1] - s["t_s"][0]
    start, cpu = time.perf_counter(), time.process_time()
    run(a.fmu_dir, s["a_g_m_s2"], step)
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu
    print(json.dumps({"steps": len(s["t_s"]) - 1, "wall_time_s": wall, "cpu_time_s": cpu}))


if __name__ == "__main__":
    main()
