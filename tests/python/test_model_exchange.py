"""`actccs simulate` on Model Exchange FMUs of another exporter against FMPy 0.3.32's CVode.

The FMUs are built here from C (tests/fixtures/me: a bouncing ball with state events and
event iterations, Dahlquist's test equation, a stair of time events, Van der Pol's
oscillator, stiff for large mu); pythonfmu cannot make Model Exchange FMUs. Both importers
integrate each with a tight tolerance, and must agree: event times within 1e-6 s, the states
at the output times within 1e-6 relative (to max(|x|, 1)); Dahlquist also with its closed
form, and the bouncing ball's impacts with theirs.

Every test runs on both editions of each model: FMI 2.0 (me_fmu.h, <model>.xml) and FMI 3.0
(the same C built with -DFMI3 against the FMI 3.0 headers: me3_fmu.h, <model>3.xml).
"""

import math
import os
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.util import read_csv

from fmu_helpers import REPO_ROOT

FIXTURES = REPO_ROOT / "tests" / "fixtures" / "me"
RTOL = 1e-10


# The editions: (compiler flags, the description's file suffix, the binaries folder).
EDITIONS = {
    "2.0": ([], "", "linux64"),
    "3.0": (["-DFMI3", "-I", str(REPO_ROOT / "fmi-sys" / "headers" / "fmi3")], "3", "x86_64-linux"),
}


def build_me_fmu(out, ident, edition):
    """The .fmu of C model `ident` of tests/fixtures/me in `edition`, compiled with the
    system's cc into `out`."""
    flags, suffix, platform = EDITIONS[edition]
    so = out / f"{ident}.so"
    subprocess.run([os.environ.get("CC", "cc"), "-shared", "-fPIC", "-O2", *flags, "-o", str(so),
                    str(FIXTURES / f"{ident}.c")], check=True)
    fmu = out / f"{ident}.fmu"
    with zipfile.ZipFile(fmu, "w") as z:
        z.write(FIXTURES / f"{ident}{suffix}.xml", "modelDescription.xml")
        z.write(so, f"binaries/{platform}/{ident}.so")
    return fmu


@pytest.fixture(scope="module", params=sorted(EDITIONS))
def me_fmus(request, tmp_path_factory):
    """{model identifier: .fmu path} of the four C models, in each FMI edition."""
    out = tmp_path_factory.mktemp(f"me_fmus_{request.param}")
    return {ident: build_me_fmu(out, ident, request.param)
            for ident in ("BouncingBall", "Dahlquist", "Stair", "VanDerPol")}


def actccs(bin, fmu, out, *args):
    """`actccs simulate FMU --fmi-type model-exchange ARGS` into out; the rows as FMPy reads."""
    csv = out / f"{Path(fmu).stem}_actccs.csv"
    r = subprocess.run([str(bin), "simulate", str(fmu), "--fmi-type", "model-exchange",
                        "--output-file", str(csv), *map(str, args)],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    return read_csv(str(csv)), r.stdout


def fmpy(fmu, **kwargs):
    return simulate_fmu(str(fmu), fmi_type="ModelExchange", solver="CVode",
                        relative_tolerance=RTOL, **kwargs)


def event_times(result):
    """The times recorded twice in a row (before and after an event)."""
    t = result["time"]
    return t[1:][np.diff(t) == 0]


def regular_rows(result):
    """The rows of times recorded once (the output times that are no event)."""
    t = result["time"]
    twice = np.zeros(len(t), dtype=bool)
    twice[1:] |= np.diff(t) == 0
    twice[:-1] |= np.diff(t) == 0
    return result[~twice]


def assert_states_agree(ours, theirs, names):
    a, b = regular_rows(ours), regular_rows(theirs)
    assert np.allclose(a["time"], b["time"], rtol=0, atol=1e-12), (a["time"], b["time"])
    for name in names:
        scale = np.maximum(np.abs(b[name]), 1.0)
        worst = np.max(np.abs(a[name] - b[name]) / scale)
        assert worst <= 1e-6, f"{name}: relative difference {worst:.3g}"


def test_bouncing_ball_events_and_states_match_fmpy_and_the_closed_form(me_fmus, actccs_bin,
                                                                        tmp_path):
    fmu = me_fmus["BouncingBall"]
    ours, _ = actccs(actccs_bin, fmu, tmp_path, "--rtol", RTOL, "--step", 0.01)
    theirs = fmpy(fmu, output_interval=0.01)
    e_ours, e_theirs = event_times(ours), event_times(theirs)
    assert len(e_ours) == len(e_theirs) >= 5, (e_ours, e_theirs)
    assert np.max(np.abs(e_ours - e_theirs)) <= 1e-6, (e_ours, e_theirs)
    # Impacts in closed form: the first after sqrt(2 h0 / g), each next one 2 e^k v1 / g later.
    g, e, h0 = 9.81, 0.7, 1.0
    v1 = math.sqrt(2 * g * h0)
    exact = [v1 / g]
    while len(exact) < len(e_ours):
        exact.append(exact[-1] + 2 * e ** len(exact) * v1 / g)
    assert np.max(np.abs(e_ours - np.array(exact))) <= 1e-6, (e_ours, exact)
    assert_states_agree(ours, theirs, ["h", "v"])


def test_dahlquist_matches_fmpy_and_its_closed_form(me_fmus, actccs_bin, tmp_path):
    fmu = me_fmus["Dahlquist"]
    ours, _ = actccs(actccs_bin, fmu, tmp_path, "--rtol", 1e-12, "--atol", 1e-14,
                     "--step", 0.1)
    theirs = fmpy(fmu, output_interval=0.1)
    assert np.max(np.abs(ours["x"] - np.exp(-ours["time"]))) <= 1e-8
    assert_states_agree(ours, theirs, ["x"])
    # RK4 at a fixed 1 ms step, too.
    rk4, _ = actccs(actccs_bin, fmu, tmp_path, "--solver", "rk4", "--step", 0.001,
                    "--output-interval", 0.1)
    assert np.max(np.abs(rk4["x"] - np.exp(-rk4["time"]))) <= 1e-8


def test_stair_time_events_match_fmpy(me_fmus, actccs_bin, tmp_path):
    fmu = me_fmus["Stair"]
    ours, _ = actccs(actccs_bin, fmu, tmp_path, "--step", 0.2)
    theirs = fmpy(fmu, output_interval=0.2)
    # Every second, the stop time too (its time event is due there, as FMPy finds).
    assert list(event_times(ours)) == pytest.approx(list(range(1, 11)), abs=1e-9)
    assert np.max(np.abs(event_times(ours) - event_times(theirs))) <= 1e-6
    assert list(ours["counter"]) == list(theirs["counter"])


def test_stair_ends_when_the_fmu_asks(me_fmus, actccs_bin, tmp_path):
    ours, stdout = actccs(actccs_bin, me_fmus["Stair"], tmp_path, "--step", 0.2,
                          "--set", "stop_at=4")
    assert "terminated" in stdout and "at t = 3 s" in stdout, stdout
    # As FMPy: the last row is the one before the event iteration that asked to end.
    assert ours["time"][-1] == 3.0 and ours["counter"][-1] == 3


@pytest.mark.parametrize("mu", [1.0, 100.0])
def test_van_der_pol_matches_fmpy(me_fmus, actccs_bin, tmp_path, mu):
    fmu = me_fmus["VanDerPol"]
    ours, _ = actccs(actccs_bin, fmu, tmp_path, "--rtol", RTOL, "--step", 0.1,
                     "--set", f"mu={mu}")
    theirs = fmpy(fmu, output_interval=0.1, start_values={"mu": mu})
    assert_states_agree(ours, theirs, ["x0", "x1"])


INPUT_TABLE = [(0.0, 0.0), (0.55, 1.0), (0.55, -1.0), (1.0, 0.5), (2.0, 0.5)]


def input_csv(tmp_path):
    """INPUT_TABLE as `actccs simulate --input` reads it: u ramps, steps at 0.55 s (a time
    given twice, off the 0.1 s output grid), ramps again."""
    inp = tmp_path / "u.csv"
    inp.write_text("time,u\n" + "".join(f"{t},{u}\n" for t, u in INPUT_TABLE))
    return inp


def test_an_input_table_is_set_as_fmpy_sets_it(me_fmus, actccs_bin, tmp_path):
    """Dahlquist's input u from INPUT_TABLE, with FMPy's Euler (one step per communication
    point, deterministic): as FMPy's simulateME, the ramp's value at each communication point
    is set there and held over the next step, and the step in u is an input event, a
    communication point of its own with two rows. Every row agrees with FMPy's."""
    fmu = me_fmus["Dahlquist"]
    ours, _ = actccs(actccs_bin, fmu, tmp_path, "--input", input_csv(tmp_path),
                     "--solver", "euler", "--step", 0.1, "--stop-time", 2)
    signals = np.array(INPUT_TABLE, dtype=[("time", np.double), ("u", np.double)])
    theirs = simulate_fmu(str(fmu), fmi_type="ModelExchange", solver="Euler", step_size=0.1,
                          output_interval=0.1, stop_time=2, input=signals)
    assert list(event_times(ours)) == list(event_times(theirs)) == [0.55]
    assert np.allclose(ours["time"], theirs["time"], rtol=0, atol=1e-12)
    assert np.max(np.abs(ours["x"] - theirs["x"])) <= 1e-12


def test_an_input_table_is_held_between_communication_points_in_closed_form(me_fmus, actccs_bin,
                                                                          tmp_path):
    """The same table with the BDF: u(t_k) held over each stretch [t_k, t_k+1] between the
    communication points (the output times and the input event) gives, in closed form,
    x(t_k+1) = u_k + (x_k - u_k) exp(-(t_k+1 - t_k)) (k = 1), the step's second row u after
    it. (FMPy's CVode is no reference here: it steps past each communication point with the
    input it had, so what it sees depends on its own steps.)"""
    fmu = me_fmus["Dahlquist"]
    ours, _ = actccs(actccs_bin, fmu, tmp_path, "--input", input_csv(tmp_path), "--rtol", 1e-12,
                     "--atol", 1e-14, "--step", 0.1, "--stop-time", 2)
    assert list(event_times(ours)) == [0.55]
    t_table, u_table = np.array(INPUT_TABLE).T
    t = ours["time"]
    x = 1.0
    for k in range(1, len(t)):
        if t[k] == t[k - 1]:
            assert ours["x"][k] == ours["x"][k - 1]
            continue
        # u at the stretch's start, after a step there (the last of the rows at that time).
        i = np.searchsorted(t_table, t[k - 1], side="right") - 1
        u = u_table[i] if t_table[i] == t[k - 1] or i + 1 == len(t_table) else np.interp(
            t[k - 1], t_table[i:i + 2], u_table[i:i + 2])
        x = u + (x - u) * math.exp(-(t[k] - t[k - 1]))
        assert abs(ours["x"][k] - x) <= 1e-8, (t[k], ours["x"][k], x)
