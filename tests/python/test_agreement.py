"""The exported SSP run by libcosim (fixed-step) and by a hand-written FMPy Jacobi loop agrees
with `actccs run --algorithm jacobi` at the same step, to 1e-9 relative on every output of
every instance at every communication point; and `actccs run X.ssp` equals `actccs run X.toml`
bit for bit.

Each scenario is cut to 2 s at h = 1 ms, recording every output variable of every instance (the
outputs of each FMU's modelDescription) at every step.

What libcosim 0.11.2 (libcosimpy 0.0.6) does differently from ours, found by reproducing it with
FMPy call by call (cosim/src/algorithm.rs; libcosim's fixed_step_algorithm.cpp, slave_simulator.cpp,
fmi/v2/fmu.cpp):

* Stepping is the same Jacobi scheme: every instance gets the outputs of t_k, all step, all
  outputs are read. libcosim passes t_k = ns/1e9 and h = t_{k+1} - t_k in double where we pass
  t_k = ns/1e9 and h = h_ns/1e9 (= 1e-3, cosim's `algorithm::seconds`); this changes no output
  bit here (libcosim started on our initial inputs is bitwise equal to ours).
* Initialization differs. Ours: zeros on the signal bus, then passes in Gauss–Seidel order
  (trolleybus -> pantograph -> catenary -> controller) until the bus is bitwise unchanged (5
  passes in active_v20), then fmi2ExitInitializationMode in that order, each with the latest outputs.
  libcosim: fmi2EnterInitializationMode, then exactly N = number of instances Jacobi passes
  (set the values transferred after the previous pass, get, transfer), the first with the
  inputs' modelDescription start values, then every exit with the outputs of the last pass.
  Two visible consequences:
  - Without the controller (N = 3) the passes end one hop short: the pantograph exits with a
    catenary.F_applied computed from v_head = 0 (its own output before it saw v_wire), i.e.
    c_w·(0 - v_wire) too much, so libcosim's pantograph.a_head(0) is off by
    -c_w·(0 - v_wire(0))/m4. Our runs start at a support, where the support fillet
    (docs/model.md E13) makes v_wire(0) = 0, so this is 0 now (−8.379 m/s² with a point
    support). init_static's state does not use
    F_applied, so nothing else changes and from t = h on both runs are bitwise equal.
  - With the controller (N = 4) both reach a bitwise fixed point of the initial algebraic loop
    pantograph.z_head -> catenary.F_contact -> controller.F_act (bumpless start: K_f·e - K_f·e,
    zero up to round-off) -> pantograph.F_act (in init_static's equilibrium), but not the same
    one: ours F_act = 8.5e-14 N, z_head = 2.5e-18 m, libcosim 0 and 0. That round-off persists
    over the 2 s (at most 5e-15 of each signal's largest value), within the tolerance.
  - With the moving pivot (vehicle_bumps_v14) there is no initial loop through the vehicle:
    the pantograph's init_static does not read trolleybus.a_base (docs/model.md E19). When it
    did, libcosim's passes stopped short of our fixed point (z_head(0) off by 4.8e-11 m).
  Like-for-like: libcosim gets our converged inputs as initial values
  (cosim_execution_set_*_initial_value), so its passes start on our fixed point: then it agrees
  at every point, t = 0 included (it is bitwise equal). The run as exported is checked too, with
  exactly the difference above.
* libcosim's observers cannot be read before the first step (the execution initializes lazily):
  Real and Integer outputs at t = 0 come from a time-series observer; Boolean outputs (libcosimc
  has no Boolean time series) are compared from t = h on.

fmpy.ssp.simulation.simulate_ssp reads (and schema-validates) our SSD, but cannot run it: it
exits initialization without passing any connection (the pantograph's init_static then rests on
its inputs' start values, not on the catenary's wire), ignores component ParameterBindings, writes 0 to
every unconnected input connector at every step and advances time by repeated addition. So the required hand loop below
is the FMPy reference; simulate_ssp is only used for its SSD reader.
"""

import csv
import json
import subprocess
import tomllib
import xml.etree.ElementTree as ET
import zipfile
from ctypes import POINTER, c_double, c_int, c_int64, c_size_t, c_uint32
from functools import cached_property

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from libcosimpy.CosimEnums import CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy._internal import libcosimc, wrap_function

from fmu_helpers import FMU_DIR, REPO_ROOT, LogRecorder, make_callbacks

SCENARIOS = ("active_v20", "passive_v20", "vehicle_bumps_v14")
STOP = 2.0
STEP_NS = 1_000_000  # 1 ms
N_STEPS = 2000
# Our Gauss–Seidel order for the standard system (docs/scenario.md); ours also initializes in it.
GS_ORDER = ("trolleybus", "pantograph", "catenary", "controller")

REL = 1e-9
# Absolute floor: 1e-12 x the signal's largest magnitude over the run (= 1e-9 relative to a value
# of 1e-3 of that magnitude). Near a zero crossing, a value computed from terms of the signal's
# size carries round-off of ~1e-16 x that size, so a pure relative test is meaningless there
# (pantograph.a_head starts at -1.7e-15 in one run and at 0 in the other); the floor is 1e4 times
# that round-off and 1e3 times tighter than the tolerance at the signal's own scale. A signal
# that is 0 throughout must match exactly.
FLOOR = 1e-12

SSD_NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
}

# libcosim traces every FMI call by default.
log_output_level(CosimLogLevel.ERROR)


class Series:
    """Recorded values: `time_ns` (one per communication point, t = 0 first) and per column
    `instance.variable` an array of the same length. `first[name]` is the first row that was
    observed (1 for libcosim's Booleans)."""

    def __init__(self, time_ns, columns, first=None):
        self.time_ns = np.asarray(time_ns, dtype=np.int64)
        self.columns = {k: np.asarray(v, dtype=np.float64) for k, v in columns.items()}
        self.first = first or {}


def read_results(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array([[float(x) for x in r] for r in rows[1:]])
    assert header[0] == "time"
    time_ns = np.rint(data[:, 0] * 1e9).astype(np.int64)
    return Series(time_ns, {name: data[:, j] for j, name in enumerate(header) if j > 0})


def relative_differences(ours, other):
    """Per column, max over the compared points of |other - ours| / max(|ours|, 1e-3·max|ours|)
    (0/0 = 0, x/0 = inf): the test is this ≤ REL, i.e. |d| ≤ 1e-9·|ours| + FLOOR·max|ours|
    (taking the larger term)."""
    assert other.time_ns.shape == ours.time_ns.shape
    assert np.array_equal(other.time_ns, ours.time_ns), "different communication points"
    assert set(other.columns) == set(ours.columns)
    out = {}
    for name, a in ours.columns.items():
        k = other.first.get(name, 0)
        a, b = a[k:], other.columns[name][k:]
        assert np.all(np.isfinite(b)), name
        d = np.abs(b - a)
        scale = np.maximum(np.abs(a), FLOOR / REL * np.max(np.abs(a)))
        with np.errstate(divide="ignore", invalid="ignore"):
            r = np.where(d == 0, 0.0, d / scale)
        out[name] = float(np.max(r))
    return out


def per_instance(rel):
    worst = {}
    for name, r in rel.items():
        inst = name.split(".", 1)[0]
        worst[inst] = max(worst.get(inst, 0.0), r)
    return worst


def assert_agree(ours, other, what):
    rel = relative_differences(ours, other)
    bad = {k: v for k, v in rel.items() if not v <= REL}
    assert not bad, f"{what}: beyond {REL:g} relative: {bad}; per instance: {per_instance(rel)}"
    return rel


# ---------------------------------------------------------------------------------------------
# The SSD as the FMPy loop reads it

def read_ssd(ssd_path):
    """Components {name: (source, {parameter: (type, text)})} and connections
    [(from_instance, output, to_instance, input)] of a SystemStructure.ssd."""
    root = ET.parse(ssd_path).getroot()
    components = {}
    for c in root.iter(f"{{{SSD_NS['ssd']}}}Component"):
        params = {}
        for p in c.iter(f"{{{SSD_NS['ssv']}}}Parameter"):
            (value,) = list(p)
            params[p.get("name")] = (value.tag.split("}")[1], value.get("value"))
        components[c.get("name")] = (c.get("source"), params)
    connections = [(e.get("startElement"), e.get("startConnector"), e.get("endElement"),
                    e.get("endConnector")) for e in root.iter(f"{{{SSD_NS['ssd']}}}Connection")]
    return components, connections


def parse_value(kind, text):
    return {"Real": float, "Integer": int, "Boolean": lambda s: s.strip() in ("true", "1"),
            "String": str}[kind](text)


ZERO = {"Real": 0.0, "Integer": 0, "Boolean": False}


class FmpyInstance:
    def __init__(self, name, fmu_path, unzipdir, logger):
        md = read_model_description(fmu_path)
        self.name = name
        self.variables = {v.name: v for v in md.modelVariables}
        self.outputs = [v for v in md.modelVariables if v.causality == "output"]
        self.slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                               modelIdentifier=md.coSimulation.modelIdentifier,
                               instanceName=name)
        self.callbacks = make_callbacks(logger)  # kept alive with the instance
        self.slave.instantiate(callbacks=self.callbacks)

    def set(self, name, value):
        v = self.variables[name]
        setter = {"Real": self.slave.setReal, "Integer": self.slave.setInteger,
                  "Boolean": self.slave.setBoolean, "String": self.slave.setString}[v.type]
        setter([v.valueReference], [value])

    def read_outputs(self, bus):
        for kind, get in (("Real", self.slave.getReal), ("Integer", self.slave.getInteger),
                          ("Boolean", self.slave.getBoolean)):
            vs = [v for v in self.outputs if v.type == kind]
            if vs:
                for v, x in zip(vs, get([v.valueReference for v in vs])):
                    bus[(self.name, v.name)] = x


def run_fmpy_jacobi(package_dir, unzip_root, max_passes):
    """Our algorithm (src/algorithm.rs) in FMPy's low-level API on the FMUs of the unpacked SSP:
    instantiate, setup, parameters; initialization mode; Gauss–Seidel-order passes of
    outputs -> inputs until the bus (every output, starting at zero) is unchanged; exit in that
    order with the latest values; then Jacobi steps at t = k·h (integer ns)."""
    components, connections = read_ssd(package_dir / "SystemStructure.ssd")
    order = [n for n in GS_ORDER if n in components]
    assert sorted(order) == sorted(components), "not the standard instance names"
    logger = LogRecorder()
    instances = {}
    for name in order:
        source, params = components[name]
        fmu_path = str(package_dir / source)
        unzipdir = extract(fmu_path, unzipdir=str(unzip_root / name))
        inst = FmpyInstance(name, fmu_path, unzipdir, logger)
        inst.slave.setupExperiment(startTime=0.0, stopTime=STOP)
        for p, (kind, text) in params.items():
            inst.set(p, parse_value(kind, text))
        instances[name] = inst
    inputs = {}
    for a, x, b, y in connections:
        inputs.setdefault(b, []).append((y, a, x))
    bus = {}

    def write_inputs(name):
        inst = instances[name]
        for y, a, x in inputs.get(name, []):
            default = ZERO[instances[a].variables[x].type]
            inst.set(y, bus.get((a, x), default))

    for name in order:
        instances[name].slave.enterInitializationMode()
    for _ in range(max(max_passes, 1)):
        before = dict(bus)
        for name in order:
            write_inputs(name)
            instances[name].read_outputs(bus)
        if bus == before:
            break
    for name in order:
        write_inputs(name)
        instances[name].slave.exitInitializationMode()
        instances[name].read_outputs(bus)

    names = [(n, v.name) for n in order for v in instances[n].outputs]
    rows = [[float(bus[c]) for c in names]]
    h = STEP_NS * 1e-9
    for k in range(N_STEPS):
        t = (k * STEP_NS) * 1e-9
        for name in order:
            write_inputs(name)
        for name in order:
            instances[name].slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        for name in order:
            instances[name].read_outputs(bus)
        rows.append([float(bus[c]) for c in names])
    for inst in instances.values():
        inst.slave.terminate()
        inst.slave.freeInstance()
    assert not [m for s, _, m in logger.messages if s >= 3], logger.text(3)
    data = np.array(rows)
    return Series(np.arange(N_STEPS + 1) * STEP_NS,
                  {f"{a}.{b}": data[:, j] for j, (a, b) in enumerate(names)})


# ---------------------------------------------------------------------------------------------
# libcosim

_get_samples = {
    kind: wrap_function(lib=libcosimc(), funcname=f"cosim_observer_slave_get_{kind}_samples",
                        argtypes=[POINTER(CosimObserver), c_int, c_uint32, c_int64, c_size_t,
                                  POINTER(ctype), POINTER(c_int64), POINTER(c_int64)],
                        restype=c_int64)
    for kind, ctype in (("real", c_double), ("integer", c_int))
}


def _samples(observer, kind, ctype, slave, vr, count):
    """Time-series samples from step 0 (libcosimpy's wrapper drops the sample of step 0)."""
    values, steps, times = (ctype * count)(), (c_int64 * count)(), (c_int64 * count)()
    n = _get_samples[kind](observer.ptr(), slave, vr, 0, count, values, steps, times)
    assert n == count, f"{n} samples of {count}"
    assert list(steps) == list(range(count))
    return np.array(values[:], dtype=np.float64), np.array(times[:], dtype=np.int64)


def run_libcosim(ssp, outputs, initial_inputs=None):
    """The SSP in libcosim's fixed-step algorithm at 1 ms for N_STEPS steps. `initial_inputs`
    ({(instance, input): value}) become libcosim initial values before initialization."""
    REAL, INTEGER, BOOLEAN = (CosimVariableType.REAL.value, CosimVariableType.INTEGER.value,
                              CosimVariableType.BOOLEAN.value)
    execution = CosimExecution.from_ssp_file(str(ssp), step_size=STEP_NS)
    series = CosimObserver.create_time_series(buffer_size=N_STEPS + 10)
    last = CosimObserver.create_last_value()
    assert execution.add_observer(series) and execution.add_observer(last)
    index = {s.name.decode(): s.index for s in execution.slave_infos()}
    variables = {(inst, v.name.decode()): v for inst, i in index.items()
                 for v in execution.slave_variables(i)}
    for (inst, name), value in (initial_inputs or {}).items():
        v = variables[(inst, name)]
        set_initial = {REAL: (execution.real_initial_value, float),
                       INTEGER: (execution.integer_initial_value, int),
                       BOOLEAN: (execution.boolean_initial_value, bool)}[v.type]
        assert set_initial[0](index[inst], v.reference, set_initial[1](value)), (inst, name)
    wanted = [(name, *name.split(".", 1)) for name in outputs]
    booleans = {}
    for name, inst, var in wanted:
        v = variables[(inst, var)]
        if v.type == BOOLEAN:
            booleans.setdefault(inst, []).append((name, v.reference))
        else:
            kind = CosimVariableType.REAL if v.type == REAL else CosimVariableType.INTEGER
            assert series.start_time_series(index[inst], v.reference, kind), name

    boolean_rows = {name: [np.nan] for refs in booleans.values() for name, _ in refs}
    for _ in range(N_STEPS):
        assert execution.step(), "libcosim step failed"
        for inst, refs in booleans.items():
            values = last.last_boolean_values(index[inst], [r for _, r in refs])
            for (name, _), x in zip(refs, values):
                boolean_rows[name].append(float(x))
    assert execution.status().current_time == N_STEPS * STEP_NS

    columns, time_ns = {}, None
    for name, inst, var in wanted:
        v = variables[(inst, var)]
        if v.type == BOOLEAN:
            columns[name] = boolean_rows[name]
            continue
        kind, ctype = ("real", c_double) if v.type == REAL else ("integer", c_int)
        columns[name], t = _samples(series, kind, ctype, index[inst], v.reference, N_STEPS + 1)
        assert time_ns is None or np.array_equal(t, time_ns)
        time_ns = t
    del execution
    return Series(time_ns, columns, first={n: 1 for n in boolean_rows})


# ---------------------------------------------------------------------------------------------
# One scenario: the package and every run, each made once, when a test first asks for it

class Case:
    def __init__(self, name, actccs, work):
        self.name, self.actccs, self.work = name, actccs, work
        self.toml = REPO_ROOT / "examples" / f"{name}.toml"
        with open(self.toml, "rb") as f:
            self.scenario = tomllib.load(f)
        self.instances = self.scenario["instances"]
        # Every output of every instance, from its FMU's modelDescription.
        self.outputs = []
        for inst, spec in self.instances.items():
            md = read_model_description(str(FMU_DIR / f"{spec['fmu']}.fmu"))
            self.outputs += [f"{inst}.{v.name}" for v in md.modelVariables
                             if v.causality == "output"]

    def _actccs(self, *args):
        done = subprocess.run([str(self.actccs), *map(str, args)], cwd=REPO_ROOT,
                              capture_output=True, text=True)
        assert done.returncode == 0, f"actccs {' '.join(map(str, args))}:\n{done.stderr}"

    def _run(self, source, tag, algorithm="jacobi"):
        out = self.work / tag
        # The statistics window from 0: a run shorter than stats_from has none and exits 3
        # (issue 20); the comparison needs only results.csv, which the window does not change.
        self._actccs("run", source, "--algorithm", algorithm, "--set", f"stop_time={STOP}",
                     "--set", "stats_from=0",
                     "--set", "output_interval=0.001", "--set", "outputs=" + json.dumps(self.outputs),
                     "--out", out, "--no-plots", "--quiet")
        return out / "results.csv"

    @cached_property
    def ssp(self):
        path = self.work / f"{self.name}.ssp"
        self._actccs("export-ssp", self.toml, path, "--set", f"stop_time={STOP}")
        return path

    @cached_property
    def unpacked(self):
        """The package unzipped (SystemStructure.ssd, resources/*.fmu)."""
        target = self.work / "unpacked"
        with zipfile.ZipFile(self.ssp) as z:
            z.extractall(target)
        return target

    @cached_property
    def ours_toml_csv(self):
        return self._run(self.toml, "ours-toml")

    @cached_property
    def ours_ssp_csv(self):
        return self._run(self.ssp, "ours-ssp")

    @cached_property
    def ours(self):
        """Our Jacobi run of the exported package."""
        series = read_results(self.ours_ssp_csv)
        assert list(series.columns) == self.outputs
        assert np.array_equal(series.time_ns, np.arange(N_STEPS + 1) * STEP_NS)
        return series

    @cached_property
    def ours_gauss_seidel(self):
        return read_results(self._run(self.ssp, "ours-gs", algorithm="gauss-seidel"))

    @cached_property
    def libcosim(self):
        return run_libcosim(self.ssp, self.outputs)

    @cached_property
    def libcosim_from_our_initial_inputs(self):
        _, connections = read_ssd(self.unpacked / "SystemStructure.ssd")
        t0 = {name: column[0] for name, column in self.ours.columns.items()}
        initial = {(b, y): t0[f"{a}.{x}"] for a, x, b, y in connections}
        return run_libcosim(self.ssp, self.outputs, initial_inputs=initial)

    @cached_property
    def fmpy(self):
        return run_fmpy_jacobi(self.unpacked, self.work / "fmpy",
                               int(self.scenario.get("init_iterations", 20)))


@pytest.fixture(scope="module", params=SCENARIOS)
def case(request, actccs_bin, fmu_paths, tmp_path_factory):
    return Case(request.param, actccs_bin, tmp_path_factory.mktemp(request.param))


# ---------------------------------------------------------------------------------------------

def test_ssp_run_equals_toml_run_bit_for_bit(case):
    toml_bytes = case.ours_toml_csv.read_bytes()
    assert toml_bytes.count(b"\n") == N_STEPS + 2  # header, t = 0, every step
    assert case.ours_ssp_csv.read_bytes() == toml_bytes


def test_ssd_is_ssp_1_0_and_fmpy_reads_it(case):
    """FMPy's SSD reader validates against the SSP 1.0 schema (SystemStructureDescription.xsd)
    and finds the scenario's components, parameter values and connections."""
    from fmpy.ssp.ssd import read_ssd as fmpy_read_ssd

    ssd = fmpy_read_ssd(str(case.ssp), validate=True)
    assert sorted(c.name for c in ssd.system.elements) == sorted(case.instances)
    assert len(ssd.system.connections) == len(read_ssd(case.unpacked / "SystemStructure.ssd")[1])
    components, _ = read_ssd(case.unpacked / "SystemStructure.ssd")
    for inst, spec in case.instances.items():
        params = components[inst][1]
        for p, value in spec.get("parameters", {}).items():
            kind, text = params[p]
            assert parse_value(kind, text) == value, f"{inst}.{p}"


def test_libcosim_agrees_with_ours(case):
    """Like-for-like: libcosim's initialization passes start on our converged inputs."""
    assert_agree(case.ours, case.libcosim_from_our_initial_inputs,
                 f"{case.name}: libcosim (our initial inputs) vs ours")


def test_libcosim_as_exported_differs_only_in_its_initialization(case):
    """The SSP exactly as exported: equal to 1e-9 everywhere but pantograph.a_head at t = 0,
    which libcosim's N = 3 initialization passes leave one hop short (module docstring)."""
    ours, lc = case.ours, case.libcosim
    a_head = "pantograph.a_head"
    expected = ours.columns[a_head][0]
    if len(case.instances) == 3:
        md = {inst: {v.name: v for v in read_model_description(
            str(FMU_DIR / f"{spec['fmu']}.fmu")).modelVariables}
            for inst, spec in case.instances.items()}
        c_w = float(md["catenary"]["c_w"].start)
        m4 = float(md["pantograph"]["m4"].start)
        v_wire = ours.columns["catenary.v_wire"][0]
        correction = c_w * (0.0 - v_wire) / m4
        expected -= correction
        # The runs start at a support, where the support fillet (docs/model.md E13) has slope
        # 0: v_wire(0) = 0, so the one-hop-short F_applied is the right one and there is no
        # difference at all (it was −8.379 m/s² with the point support's slope kink).
        assert v_wire == 0.0 and correction == 0.0
    assert lc.columns[a_head][0] == pytest.approx(expected, rel=REL, abs=1e-12)
    patched = Series(lc.time_ns, dict(lc.columns), lc.first)
    patched.columns[a_head] = lc.columns[a_head].copy()
    patched.columns[a_head][0] = ours.columns[a_head][0]
    assert_agree(ours, patched, f"{case.name}: libcosim (as exported) vs ours")


def test_fmpy_jacobi_loop_agrees_with_ours(case):
    assert_agree(case.ours, case.fmpy, f"{case.name}: FMPy Jacobi loop vs ours")


def test_the_comparison_detects_gauss_seidel(case):
    """The same comparisons fail against our Gauss–Seidel run: they see an algorithm change."""
    for other, what in ((case.libcosim_from_our_initial_inputs, "libcosim"), (case.fmpy, "FMPy")):
        rel = relative_differences(case.ours_gauss_seidel, other)
        worst = max(rel.values())
        assert worst > 1e3 * REL, f"{case.name}: {what} vs our Gauss–Seidel run: {worst:g}"
