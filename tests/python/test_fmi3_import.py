"""FMI 3.0 FMUs no one here wrote, through `actccs simulate` and `actccs run`, against FMPy
0.3.32 to 1e-9: pythonfmu3's (tests/fixtures/pythonfmu3, every type it supports, arrays) and a
C FMU built here from tests/fixtures/arrays3_fmu.c with the FMI 3.0 headers (the types
pythonfmu3 lacks, a 2-D array, an array sized by a structural parameter). Array elements are
columns of their own, named as FMPy names them (`v[0]`, `m[1,0]`).
"""

import csv
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

from fmu_helpers import REPO_ROOT, input_table

FIXTURES = REPO_ROOT / "tests" / "fixtures"
REL = 1e-9


@pytest.fixture(scope="session")
def host_env():
    """A shell with this venv activated (its libpython is what actccs loads for pythonfmu3's
    runtime), with the venv's packages on PYTHONPATH for the embedded interpreter (numpy)."""
    import sysconfig
    env = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
    env["PATH"] = str(Path(sys.executable).parent) + os.pathsep + env.get("PATH", "")
    env["PYTHONPATH"] = sysconfig.get_paths()["purelib"]
    return env


def pythonfmu3_build(out, script, *project_files):
    subprocess.run([sys.executable, "-m", "pythonfmu3", "build", "-f",
                    str(FIXTURES / "pythonfmu3" / script),
                    *(str(FIXTURES / "pythonfmu3" / f) for f in project_files),
                    "-d", str(out), "--no-external-tool"], check=True, stdout=subprocess.DEVNULL)
    return out / script.replace(".py", ".fmu")


@pytest.fixture(scope="session")
def types3(tmp_path_factory):
    """Every type pythonfmu3 supports, scalars and arrays (its arrays import numpy)."""
    return pythonfmu3_build(tmp_path_factory.mktemp("types3"), "Types3.py", "Scalars3.py")


@pytest.fixture(scope="session")
def scalars3(tmp_path_factory):
    """Every scalar type pythonfmu3 supports, without numpy (for `actccs run`: see
    Scalars3.py)."""
    return pythonfmu3_build(tmp_path_factory.mktemp("scalars3"), "Scalars3.py")


@pytest.fixture(scope="session")
def arrays3(tmp_path_factory):
    work = tmp_path_factory.mktemp("arrays3")
    so = work / "Arrays3.so"
    cc = os.environ.get("CC", "cc")
    subprocess.run([cc, "-shared", "-fPIC", "-O0", "-I", str(REPO_ROOT / "fmi-sys" / "headers" / "fmi3"),
                    "-o", str(so), str(FIXTURES / "arrays3_fmu.c")], check=True)
    fmu = work / "Arrays3.fmu"
    with zipfile.ZipFile(fmu, "w") as z:
        z.write(FIXTURES / "arrays3_fmu.xml", "modelDescription.xml")
        z.write(so, "binaries/x86_64-linux/Arrays3.so")
    return fmu


def actccs(bin, env, *args, expect=0):
    r = subprocess.run([str(bin), *map(str, args)], env=env, capture_output=True, text=True,
                       timeout=300)
    assert expect is None or r.returncode == expect, f"exit {r.returncode}\n{r.stdout}\n{r.stderr}"
    return r


def read_rows(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def close(a, b):
    return abs(a - b) <= REL * max(abs(a), abs(b), 1e-300) or a == b


def fmpy_columns(result):
    """FMPy's result as {column: values}, an array's elements as `name[i,j]` columns."""
    columns = {}
    for name in result.dtype.names:
        values = result[name]
        if values.ndim == 1:
            columns[name] = values
        else:
            for index in np.ndindex(values.shape[1:]):
                columns[f"{name}[{','.join(map(str, index))}]"] = values[(slice(None), *index)]
    return columns


def compare(header, rows, reference, prefix=""):
    """Every column of `reference` but time against ours at every row; returns the count."""
    col = {name: i for i, name in enumerate(header)}
    assert len(rows) == len(reference["time"]), (len(rows), len(reference["time"]))
    compared = 0
    for name, values in reference.items():
        if name == "time":
            continue
        assert prefix + name in col, (prefix + name, header)
        for r, v in zip(rows, values):
            mine = float(r[col[prefix + name]])
            assert close(mine, float(v)), (name, r[0], mine, v)
            compared += 1
    return compared


def test_simulate_pythonfmu3_every_type_matches_fmpy(types3, actccs_bin, host_env, tmp_path):
    from fmpy import simulate_fmu

    inp = tmp_path / "in.csv"
    inp.write_text("time,u\n0,1\n0.5,-1\n1,3\n")
    out = tmp_path / "out"
    actccs(actccs_bin, host_env, "simulate", types3, "--input", inp, "--set", "mode=Square",
           "--set", "offset=3", "--set", "big=7000000000", "--out", out)
    header, rows = read_rows(out / "Types3_out.csv")
    # FMPy's default outputs (no String), each array element a column, in document order.
    assert header == ["time", "y", "count", "ticks", "total", "positive", "mode_out",
                      "v[0]", "v[1]", "v[2]", "k[0]", "k[1]"], header
    signal = np.genfromtxt(inp, delimiter=",", names=True)
    ref = simulate_fmu(str(types3), start_values={"mode": 2, "offset": 3, "big": 7000000000},
                       input=input_table({"time": signal["time"], "u": signal["u"]}))
    reference = fmpy_columns(ref)
    assert set(reference) == set(header), (sorted(reference), header)
    n = compare(header, rows, reference)
    assert n == 11 * len(rows) and len(rows) == 11, n
    # The Int64 beyond 2^32 and the UInt64 counter are exact.
    col = {name: i for i, name in enumerate(header)}
    assert rows[-1][col["total"]] == "7000000010" and rows[-1][col["ticks"]] == "10"


def test_simulate_c_fmu_arrays_and_the_other_types_match_fmpy(arrays3, actccs_bin, host_env,
                                                              tmp_path):
    from fmpy import simulate_fmu

    inp = tmp_path / "in.csv"
    inp.write_text("time,u\n0,2\n0.5,-2\n")
    out = tmp_path / "out"
    actccs(actccs_bin, host_env, "simulate", arrays3, "--input", inp, "--set", "scale=0.25",
           "--out", out)
    header, rows = read_rows(out / "Arrays3_out.csv")
    assert header == ["time", "f32", "i8", "u8", "i16", "u16", "u32", "m[0,0]", "m[0,1]",
                      "m[1,0]", "m[1,1]", "w[0]", "w[1]", "w[2]", "uo[0]", "uo[1]"], header
    signal = np.genfromtxt(inp, delimiter=",", names=True)
    ref = simulate_fmu(str(arrays3), start_values={"scale": 0.25},
                       input=input_table({"time": signal["time"], "u": signal["u"]}))
    reference = fmpy_columns(ref)
    assert set(reference) == set(header), (sorted(reference), header)
    assert compare(header, rows, reference) == 15 * len(rows) == 15 * 6
    # The Binary output is a String to the master: left out as FMPy leaves it out, recorded
    # in hexadecimal with --keep-strings.
    out2 = tmp_path / "strings"
    actccs(actccs_bin, host_env, "simulate", arrays3, "--keep-strings", "--out", out2)
    header, rows = read_rows(out2 / "Arrays3_out.csv")
    assert rows[1][header.index("bin")] == "01fe" and rows[-1][header.index("bin")] == "05fa"


SCENARIO = """
name = "fmi2-fmi3"
stop_time = 0.5
step = 0.01
algorithm = "jacobi"
outputs = ["trolleybus.x", "scalars3.y", "scalars3.total", "arrays3.w[2]", "arrays3.m[1,0]"]
connections = [["trolleybus.x", "scalars3.u"], ["scalars3.y", "arrays3.u"]]
[instances.trolleybus]
fmu = "HalfTrolleybus"
parameters = {{ suspension = false }}
[instances.scalars3]
fmu = "{scalars3}"
parameters = {{ mode = "Linear", gain = 3.0 }}
[instances.arrays3]
fmu = "{arrays3}"
"""


def test_run_mixes_fmi2_and_fmi3_fmus_with_fmpys_values(scalars3, arrays3, actccs_bin, host_env,
                                                       tmp_path):
    """Our FMI 2.0 trolleybus drives pythonfmu3's FMI 3.0 FMU (Scalars3; Real -> Float64), whose output
    drives the C FMI 3.0 FMU (Float64 -> Float64). Jacobi: each FMI 3.0 FMU steps from t_k
    with the value its source had at t_k, which is what FMPy gives it from the recorded
    table; both against FMPy at every row."""
    from fmpy import simulate_fmu

    scenario = tmp_path / "mixed.toml"
    scenario.write_text(SCENARIO.format(scalars3=scalars3, arrays3=arrays3))
    out = tmp_path / "out"
    actccs(actccs_bin, host_env, "run", scenario, "--out", out, "--no-plots", "--quiet")
    header, rows = read_rows(out / "results.csv")
    col = {name: i for i, name in enumerate(header)}
    time = np.array([float(r[0]) for r in rows])
    x = np.array([float(r[col["trolleybus.x"]]) for r in rows])
    y = np.array([float(r[col["scalars3.y"]]) for r in rows])
    assert x[-1] > 0 and y[-1] > 0, "the inputs really vary"
    t3 = fmpy_columns(simulate_fmu(str(scalars3), stop_time=0.5, output_interval=0.01,
                                   start_values={"mode": 1, "gain": 3.0},
                                   input=input_table({"time": time, "u": x}),
                                   output=["y", "total"]))
    a3 = fmpy_columns(simulate_fmu(str(arrays3), stop_time=0.5, output_interval=0.01,
                                   input=input_table({"time": time, "u": y}), output=["w", "m"]))
    compared = 0
    for ref, pairs in ((t3, ["y", "total"]), (a3, ["w[2]", "m[1,0]"])):
        for name in pairs:
            prefix = "scalars3." if ref is t3 else "arrays3."
            for r, v in zip(rows, ref[name]):
                assert close(float(r[col[prefix + name]]), float(v)), (name, r[0])
                compared += 1
    assert compared == 4 * len(rows) == 4 * 51


@pytest.mark.parametrize("source, target, why", [
    ("scalars3.count", "arrays3.u", "scalars3.count is Int32 but arrays3.u is Float64"),
    ("trolleybus.x", "arrays3.scale", "arrays3.scale is not an input"),
    ("scalars3.total", "arrays3.u", "scalars3.total is Int64 but arrays3.u is Float64"),
    ("arrays3.f32", "scalars3.u", "arrays3.f32 is Float32 but scalars3.u is Float64"),
])
def test_connections_that_do_not_map_are_refused_naming_both(scalars3, arrays3, actccs_bin,
                                                            host_env, tmp_path, source, target,
                                                            why):
    scenario = tmp_path / "bad.toml"
    text = SCENARIO.format(scalars3=scalars3, arrays3=arrays3).replace(
        '["scalars3.y", "arrays3.u"]', f'["{source}", "{target}"]')
    if target == "scalars3.u":
        text = text.replace('["trolleybus.x", "scalars3.u"], ', "")
    scenario.write_text(text)
    r = actccs(actccs_bin, host_env, "run", scenario, "--out", tmp_path / "out", "--no-plots",
               expect=None)
    assert r.returncode != 0 and why in r.stderr, r.stderr


def test_unsupported_fmi3_features_are_refused_by_name(arrays3, actccs_bin, host_env, tmp_path):
    """A Clock variable is refused by name before anything runs; the Co-Simulation FMU's
    description turned Model Exchange is imported as Model Exchange, and fails at
    fmi3InstantiateModelExchange (the library's returns NULL), named."""
    xml = zipfile.ZipFile(arrays3).read("modelDescription.xml").decode()
    cases = {
        "clock": (xml.replace("</ModelVariables>", '<Clock name="tick" valueReference="99" '
                              'causality="input" intervalVariability="triggered"/></ModelVariables>'),
                  "clocks are not supported: variable 'tick' is a Clock"),
        "me": (xml.replace("<CoSimulation ", "<ModelExchange "),
               "fmi3InstantiateModelExchange returned NULL"),
    }
    for name, (text, message) in cases.items():
        fmu = tmp_path / f"{name}.fmu"
        with zipfile.ZipFile(arrays3) as src, zipfile.ZipFile(fmu, "w") as dst:
            for info in src.infolist():
                data = text.encode() if info.filename == "modelDescription.xml" else src.read(info)
                dst.writestr(info, data)
        r = actccs(actccs_bin, host_env, "simulate", fmu, "--out", tmp_path / name, expect=None)
        assert r.returncode != 0 and message in r.stderr, r.stderr
        assert not (tmp_path / name).exists() or not any((tmp_path / name).rglob("*.csv"))


def test_cross_check_run_imports_an_fmi3_tree(arrays3, actccs_bin, host_env, tmp_path):
    """`actccs cross-check run` finds fmus/3.0/cs/x86_64-linux/... and judges the FMU against a
    _ref.csv that FMPy wrote, writing results/3.0/cs/x86_64-linux/..."""
    from fmpy import simulate_fmu

    model = tmp_path / "tree" / "fmus" / "3.0" / "cs" / "x86_64-linux" / "CTool" / "1.0" / "Arrays3"
    model.mkdir(parents=True)
    shutil.copy(arrays3, model / "Arrays3.fmu")
    (model / "Arrays3_ref.opt").write_text("StartTime,0.0\nStopTime,0.5\nStepSize,0.1\nRelTol,1e-4\n")
    ref = fmpy_columns(simulate_fmu(str(arrays3), stop_time=0.5, output_interval=0.1,
                                    output=["u8", "m", "w"]))
    names = ["u8", "m[1,0]", "w[2]"]
    with open(model / "Arrays3_ref.csv", "w") as f:
        f.write(",".join(["time", *(f'"{n}"' for n in names)]) + "\n")
        for k, t in enumerate(ref["time"]):
            f.write(",".join([repr(float(t)), *(repr(float(ref[n][k])) for n in names)]) + "\n")
    out = tmp_path / "out"
    r = actccs(actccs_bin, host_env, "cross-check", "run", tmp_path / "tree", "--out", out)
    result = out / "results" / "3.0" / "cs" / "x86_64-linux" / "actccs"
    passed = list(result.rglob("passed"))
    assert len(passed) == 1 and passed[0].parent.name == "Arrays3", (r.stdout, r.stderr)


def test_info_lists_what_fmpy_reads(types3, arrays3, actccs_bin, host_env):
    """`actccs info --json` of FMI 3.0 FMUs: the version, interface and every variable with the
    causality, variability and type FMPy's reader gives."""
    import json

    from fmpy import read_model_description

    for fmu in (types3, arrays3):
        info = json.loads(actccs(actccs_bin, host_env, "info", fmu, "--json").stdout)
        md = read_model_description(str(fmu))
        assert info["fmi_version"] == "3.0" and info["kinds"] == ["Co-Simulation"]
        assert info["model_name"] == md.modelName
        ours = [(v["name"], v["causality"], v["variability"], v["type"]) for v in info["variables"]]
        theirs = [(v.name, v.causality, v.variability, v.type) for v in md.modelVariables]
        assert ours == theirs
