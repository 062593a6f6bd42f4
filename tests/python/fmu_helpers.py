"""Small helpers around FMPy for the tests: value references by name, input tables, and a
low-level FMU2Slave with a logger callback that records the FMU's messages."""

from ctypes import byref
from pathlib import Path

import numpy as np
import pytest
from fmpy import calloc, free, read_model_description
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)


REPO_ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = REPO_ROOT / "target" / "fmu"
FMU_NAMES = ("Catenary", "Pantograph", "HalfTrolleybus", "PAIController")


def fmu_file(name: str) -> Path:
    """Path of target/fmu/<name>.fmu; fails the test with instructions when it is missing."""
    path = FMU_DIR / f"{name}.fmu"
    if not path.is_file():
        pytest.fail(
            f"{path} is missing: build and package the FMUs first with "
            f"`cargo build --release` in {REPO_ROOT}",
            pytrace=False,
        )
    return path


def value_references(path):
    """{variable name: value reference} from the FMU's modelDescription.xml."""
    return {v.name: v.valueReference for v in read_model_description(path).modelVariables}


def input_table(columns):
    """A structured array for simulate_fmu(input=...): columns is {name: array}, 'time' first.
    Booleans become np.bool_ columns, everything else float."""
    names = list(columns)
    assert names[0] == "time"
    dtype = [(k, np.bool_ if np.asarray(columns[k]).dtype == bool else np.float64) for k in names]
    length = len(np.atleast_1d(columns["time"]))
    table = np.zeros(length, dtype=dtype)
    for k in names:
        table[k] = columns[k]
    return table


class LogRecorder:
    """An FMI 2.0 logger callback that keeps (status, category, message) of every call."""

    def __init__(self):
        self.messages = []

    def __call__(self, component, instance_name, status, category, message):
        self.messages.append((status, category.decode(), message.decode()))

    def text(self, min_status=0):
        return "\n".join(m for s, _, m in self.messages if s >= min_status)


def make_callbacks(logger):
    """fmi2CallbackFunctions with `logger` behind FMPy's native proxy, which formats the
    variadic message before it reaches Python (the same construction as
    fmpy.simulation.instantiate_fmu uses for simulate_fmu(logger=...))."""
    from fmpy.logging import addLoggerProxy

    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(logger)
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(byref(callbacks))
    return callbacks


def open_slave(path, unzipdir, instance_name, logger=None, logging_on=False):
    """An instantiated FMU2Slave (not yet initialized). With `logger`, its messages go there."""
    md = read_model_description(path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName=instance_name)
    callbacks = make_callbacks(logger) if logger is not None else None
    fmu.instantiate(loggingOn=logging_on, callbacks=callbacks)
    # Keep the ctypes callback objects alive as long as the instance.
    fmu._test_callbacks = callbacks
    return fmu, value_references(path)
