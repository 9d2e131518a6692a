"""Simulation runs of one FMU under its stimulus, by fmpy and by libcosim (libcosimpy 0.0.6).

Both masters use the same loop order: set the inputs of t_k, doStep(t_k, h), read the outputs at
t_k+1 (before the inputs of t_k+1 are set); the outputs at t_0 are read after initialisation
with the inputs of t_0 set.
"""

from pathlib import Path

import numpy as np
from fmpy import read_model_description, simulate_fmu

#: Nanoseconds per second (libcosim's clock counts integer nanoseconds).
NS = 1_000_000_000


def outputs_of(fmu: Path) -> list[tuple[str, str]]:
    """(name, type) of every output variable of `fmu`, in model-description order."""
    md = read_model_description(str(fmu))
    return [(v.name, v.type) for v in md.modelVariables if v.causality == "output"]


def start_values_of(fmu: Path) -> dict[str, float]:
    """The start value of every variable of `fmu` that has one, by name (Real, Integer and
    Boolean as float, int and bool)."""
    md = read_model_description(str(fmu))
    convert = {"Real": float, "Integer": int, "Enumeration": int,
               "Boolean": lambda text: text in ("true", "1")}
    return {v.name: convert[v.type](v.start) for v in md.modelVariables
            if v.start is not None and v.type in convert}


def default_step(fmu: Path) -> float:
    """The DefaultExperiment stepSize of `fmu` (s)."""
    md = read_model_description(str(fmu))
    step = md.defaultExperiment.stepSize if md.defaultExperiment else None
    assert step is not None, f"{fmu.name} declares no DefaultExperiment stepSize"
    return float(step)


def fmpy_run(fmu: Path, times: np.ndarray, inputs: dict[str, np.ndarray], start_values=None) -> np.ndarray:
    """fmpy.simulate_fmu from times[0] to times[-1], one communication step per sample (the
    samples must be equally spaced), recording every output at every communication point;
    `start_values` (name -> value) are set before initialisation.

    fmpy's communication points are start + k * step; they must equal `times` to rounding
    (exactly when the step is a power of two)."""
    from stimuli import fmpy_signal

    step = float(times[1] - times[0])
    result = simulate_fmu(
        str(fmu),
        start_time=float(times[0]),
        stop_time=float(times[-1]),
        output_interval=step,
        input=fmpy_signal(times, inputs),
        output=[name for name, _ in outputs_of(fmu)],
        start_values=start_values or {},
    )
    assert result["time"].shape == times.shape, f"fmpy made {result.size - 1} steps, not {times.size - 1}"
    drift = np.max(np.abs(result["time"] - times))
    assert drift <= 1e-15 * times[-1], f"fmpy's communication points differ from the input's by {drift} s"
    return result


def libcosim_times(step_ns: int, steps: int) -> np.ndarray:
    """libcosim's communication points as the FMU sees them: k * step_ns nanoseconds converted
    to seconds by one division (cosim::to_double_time_point), k = 0..steps."""
    return np.array([k * step_ns / NS for k in range(steps + 1)])


def input_columns(inputs: dict[str, np.ndarray], points: int) -> np.ndarray:
    """The inputs as a (points, number of inputs) array, in `inputs` order (an FMU may have
    none)."""
    if not inputs:
        return np.zeros((points, 0))
    return np.column_stack([np.asarray(v, dtype=np.float64) for v in inputs.values()])


def libcosim_run(fmu: Path, step_ns: int, steps: int, inputs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """libcosim with the FMU as its only slave for `steps` fixed steps of `step_ns` nanoseconds
    (`inputs` has steps + 1 samples of each input; an FMU may have none).

    The inputs of t_0 are set as initial values; before step k the override manipulator sets
    the inputs of t_k (held by the FMU over the step). A time-series observer records the Real
    and Integer outputs at every step, t_0 included. libcosim has no Boolean time series, so
    Boolean outputs are read from a last-value observer after every step: t_1 on only (the
    last values cannot be read between initialisation and the first step). Returns the outputs
    by name plus `time` (s)."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.WARNING)
    assert all(len(v) == steps + 1 for v in inputs.values()), "one input sample per point"
    execution = CosimExecution.from_step_size(step_size=step_ns)
    slave = CosimLocalSlave(fmu_path=str(fmu), instance_name="slave")
    index = execution.add_local_slave(local_slave=slave)
    assert index >= 0, f"libcosim could not load {fmu}"
    references = {v.name.decode(): v.reference for v in execution.slave_variables(index)}

    manipulator = CosimManipulator.create_override()
    assert execution.add_manipulator(manipulator=manipulator)
    series = CosimObserver.create_time_series(buffer_size=steps + 1)
    assert execution.add_observer(observer=series)
    last = CosimObserver.create_last_value()
    assert execution.add_observer(observer=last)
    kinds = {"Real": CosimVariableType.REAL, "Integer": CosimVariableType.INTEGER}
    outputs = outputs_of(fmu)
    unsupported = [f"{name} ({kind})" for name, kind in outputs if kind not in kinds and kind != "Boolean"]
    assert not unsupported, f"outputs libcosim cannot observe here: {unsupported}"
    for name, kind in outputs:
        if kind in kinds:
            assert series.start_time_series(index, references[name], kinds[kind])
    booleans = [references[name] for name, kind in outputs if kind == "Boolean"]
    boolean_rows = []

    input_refs = [references[name] for name in inputs]
    columns = input_columns(inputs, steps + 1)
    for ref, value in zip(input_refs, columns[0]):
        assert execution.real_initial_value(index, ref, float(value))
    for k in range(steps):
        if input_refs:
            assert manipulator.slave_real_values(index, input_refs, columns[k].tolist())
        assert execution.step(step_count=1), f"libcosim step {k} failed"
        if booleans:
            boolean_rows.append(last.last_boolean_values(index, booleans))

    result = {"time": libcosim_times(step_ns, steps)}
    for name, kind in outputs:
        if kind == "Boolean":
            continue
        samples = series.time_series_real_samples if kind == "Real" else series.time_series_integer_samples
        # The samples call trims as many trailing samples as there are step numbers equal to 0,
        # so step 0 itself costs one: fetch it alone (2 slots give the 1 sample), then 1..steps.
        t0, s0, v0 = samples(index, references[name], from_step=0, sample_count=2)
        t1, s1, v1 = samples(index, references[name], from_step=1, sample_count=steps)
        assert np.array_equal(np.array(s0 + s1), np.arange(steps + 1)), f"{name}: step numbers"
        assert np.array_equal(np.array(t0 + t1), step_ns * np.arange(steps + 1)), f"{name}: sample times"
        result[name] = np.array(v0 + v1, dtype=np.float64 if kind == "Real" else np.int32)
    for column, (name, kind) in enumerate((n, k) for n, k in outputs if k == "Boolean"):
        result[name] = np.array([row[column] for row in boolean_rows], dtype=np.bool_)
    return result


def fmpy_master_run(fmu: Path, times: np.ndarray, inputs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The FMU driven through fmpy's FMI 2.0 binding (fmpy.fmi2.FMU2Slave) by a master loop that
    steps exactly from times[k] to times[k+1], for grids fmpy.simulate_fmu cannot reproduce
    (it computes its points as start + k * step). Same order as `fmpy_run`: the inputs of t_0
    set in initialisation mode, then for every k set the inputs of t_k, doStep, read."""
    import shutil

    from fmpy import extract
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(str(fmu))
    variables = {v.name: v for v in md.modelVariables}
    outputs = outputs_of(fmu)
    by_kind = {kind: [variables[n].valueReference for n, k in outputs if k == kind] for _, kind in outputs}
    input_refs = [variables[name].valueReference for name in inputs]
    columns = input_columns(inputs, times.size)
    unzipped = extract(str(fmu))
    slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="slave")
    getters = {"Real": slave.getReal, "Integer": slave.getInteger, "Boolean": slave.getBoolean}
    rows = {kind: [] for kind in by_kind}

    def read():
        for kind, refs in by_kind.items():
            rows[kind].append(getters[kind](refs))

    try:
        slave.instantiate()
        slave.setupExperiment(startTime=float(times[0]))
        slave.enterInitializationMode()
        if input_refs:
            slave.setReal(input_refs, columns[0].tolist())
        slave.exitInitializationMode()
        read()
        for k in range(times.size - 1):
            if input_refs:
                slave.setReal(input_refs, columns[k].tolist())
            slave.doStep(currentCommunicationPoint=float(times[k]),
                         communicationStepSize=float(times[k + 1] - times[k]))
            read()
        slave.terminate()
        slave.freeInstance()
    finally:
        shutil.rmtree(unzipped, ignore_errors=True)
    dtypes = {"Real": np.float64, "Integer": np.int32, "Boolean": np.bool_}
    result = {"time": times}
    for kind, refs in by_kind.items():
        table = np.array(rows[kind], dtype=dtypes[kind])
        names = [n for n, k in outputs if k == kind]
        for column, name in enumerate(names):
            result[name] = table[:, column]
    return result
