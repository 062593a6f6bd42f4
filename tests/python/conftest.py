"""Fixtures for the Python checks of the packaged FMUs (FMPy and libcosimpy).

The FMUs are looked up relative to the repository root, in target/fmu/<Name>.fmu, where
`cargo build --release` packages them.
"""

from pathlib import Path

import pytest

from fmu_helpers import FMU_NAMES, REPO_ROOT, fmu_file


#: FMPy's default logger's thunk, alive for the session (see `fmpy_logger_proxy_outlives_each_test`).
_SESSION_CALLBACKS = []


@pytest.fixture(autouse=True)
def fmpy_logger_proxy_outlives_each_test():
    """After every test, FMPy's native logger proxy forwards to a logger that lives for the
    session. The proxy (FMPy 0.3.32's logging library, behind addLoggerProxy) keeps the logger
    of its last registration in one C global and forwards every FMU's message there, those of
    simulate_fmu without a logger included; simulate_fmu(logger=...) and
    fmu_helpers.make_callbacks register a logger that is freed with its test, so a later FMU
    logging anything called freed memory (a SIGSEGV in the proxy's logMessage: the Catenary's
    Model Exchange de-wirement warning after test_fmi_errors or test_agreement)."""
    yield
    from ctypes import byref

    from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, printLogMessage
    from fmpy.logging import addLoggerProxy

    if not _SESSION_CALLBACKS:
        # The ctypes thunk itself is kept: a function pointer read back from a Structure field
        # does not own the thunk it points to.
        _SESSION_CALLBACKS.append(fmi2CallbackLoggerTYPE(printLogMessage))
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = _SESSION_CALLBACKS[0]
    addLoggerProxy(byref(callbacks))


@pytest.fixture(scope="session")
def fmu_paths():
    """All four FMUs by model identifier (fails if any is missing)."""
    return {name: str(fmu_file(name)) for name in FMU_NAMES}


@pytest.fixture(scope="session")
def actccs_bin():
    """The master binary target/release/actccs (fails with instructions when it is missing)."""
    path = REPO_ROOT / "target" / "release" / "actccs"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run cargo build --release in {REPO_ROOT}", pytrace=False)
    return path


@pytest.fixture(scope="session")
def catenary_fmu():
    return str(fmu_file("Catenary"))


@pytest.fixture(scope="session")
def pantograph_fmu():
    return str(fmu_file("Pantograph"))


@pytest.fixture(scope="session")
def trolleybus_fmu():
    return str(fmu_file("HalfTrolleybus"))


@pytest.fixture(scope="session")
def controller_fmu():
    return str(fmu_file("PAIController"))


@pytest.fixture(scope="session")
def unzipped(tmp_path_factory):
    """Extracts an FMU once per session for FMPy's low-level API: unzipped(path) -> directory."""
    from fmpy import extract

    cache = {}

    def get(path):
        if path not in cache:
            target = tmp_path_factory.mktemp(Path(path).stem)
            cache[path] = extract(path, unzipdir=str(target))
        return cache[path]

    return get
