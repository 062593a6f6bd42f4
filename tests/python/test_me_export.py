"""The Model Exchange side of our FMUs (issue 25, export), checked with what we did not write.

* FMPy 0.3.32's validate_fmu reports no problem for each FMU that declares <ModelExchange>.
* FMPy's CVode integrates the FMU as Model Exchange and agrees with the FMU's own
  Co-Simulation run (its fixed-step RK4) with the same start values: the states at every
  communication point within 1e-6 of their magnitude, the event times within 1e-6 s.
* `actccs simulate --fmi-type model-exchange` (our importer's BDF) agrees with FMPy's CVode to
  the same tolerances.

The pantograph case: the head loses the wire (K_wire = 0, F_applied = 0, starting from the
unloaded states, init_static = false), flies up under its static uplift, and its boom tip and
head hit the end stop at H_od and leave it again (four state events before 2.5 s).

The Co-Simulation run's own error. RK4 steps over the stops' switch (a jump of the damper
force b_stop·v when the stop is entered), so its error is first order in solver_step there,
not fourth: measured at the communication points, |CS(1e-5) - CS(1e-6)| is 3e-5 m in the
positions and 1.7e-3 m/s in v_head, |CS(1e-6) - CS(1e-7)| one tenth of that. Before the first
event both sides are smooth and the states must agree within 1e-6 of their magnitude with
CS at solver_step 1e-6 (measured 2e-8); over the whole run the tolerance is 1e-6 of the
magnitude plus the CS run's own error, estimated pointwise by |CS(1e-5) - CS(1e-6)| (which
is about nine times CS(1e-6)'s error for a first-order method, so the bound holds with room,
and a Model Exchange error of the order of the CS one's still fails it).
"""

import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.model_description import read_model_description
from fmpy.util import read_csv
from fmpy.validation import validate_fmu

from fmu_helpers import fmu_file

RTOL = 1e-10
STEP = 1e-3
REL = 1e-6
EVENT_TIME = 1e-6

#: The FMUs with a Model Exchange side, their states, and their test case: start values and
#: stop time. The others are Co-Simulation only (docs/model.md says why).
CASES = {
    "Pantograph": {
        "states": ["z_head", "v_head", "z_boom", "v_boom"],
        # Table 3.2.2's b3 = 150, the least damped boom: the freed boom reaches its stops within
        # the run (with the default b3 of docs/model.md E24: no stop event by 2.5 s, measured).
        "start": {"init_static": False, "K_wire": 0.0, "F_applied": 0.0, "b3": 150.0},
        "stop": 2.5,
    },
    "HalfTrolleybus": {
        "states": ["x", "v2", "beta2", "z1f", "v1f", "z1r", "v1r", "z2", "w2"],
        "start": {"road": 2},
        "stop": 1.0,
    },
}
CO_SIMULATION_ONLY = ("Catenary", "PAIController")


def on_grid(result, names, stop):
    """The values at the communication points k·STEP; at an event time the row after it."""
    rows = {}
    for r in result:
        rows[round(float(r["time"]), 9)] = r
    times = np.round(np.arange(0.0, stop + STEP / 2, STEP), 9)
    missing = [t for t in times if t not in rows]
    assert not missing, f"no result row at t = {missing[:5]}"
    return times, {n: np.array([rows[t][n] for t in times]) for n in names}


def event_times(result):
    """The state events of a Model Exchange result: FMPy and actccs write two rows there."""
    t = np.asarray(result["time"], dtype=float)
    return t[1:][np.diff(t) == 0.0]


def crossings(times, g, dg):
    """Where g (with its time derivative dg) crosses 0 between grid points: cubic Hermite
    interpolation of the grid values, refined by bisection (exact to far below 1e-9 s for the
    smooth free flight before a stop)."""
    found = []
    for k in range(len(times) - 1):
        if np.sign(g[k]) == np.sign(g[k + 1]) or g[k] == 0.0:
            continue
        t0, t1 = times[k], times[k + 1]
        h = t1 - t0

        def p(t):
            s = (t - t0) / h
            h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s
            h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
            return h00 * g[k] + h10 * h * dg[k] + h01 * g[k + 1] + h11 * h * dg[k + 1]

        lo, hi = t0, t1
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            if np.sign(p(mid)) == np.sign(p(lo)):
                lo = mid
            else:
                hi = mid
        found.append(0.5 * (lo + hi))
    return found


def cs_run(path, case, solver_step, names):
    return simulate_fmu(path, fmi_type="CoSimulation", start_values=dict(case["start"], solver_step=solver_step),
                        stop_time=case["stop"], output_interval=STEP, output=names)


def me_run(path, case, names):
    return simulate_fmu(path, fmi_type="ModelExchange", solver="CVode", start_values=case["start"],
                        stop_time=case["stop"], output_interval=STEP, relative_tolerance=RTOL,
                        output=names)


@pytest.mark.parametrize("name", list(CASES))
def test_fmpy_validates_the_model_exchange_fmu(name):
    path = str(fmu_file(name))
    md = read_model_description(path)
    assert md.modelExchange is not None and md.modelExchange.modelIdentifier == name
    assert md.coSimulation is not None, "Model Exchange beside Co-Simulation, not instead"
    states = [d.variable.derivative.name for d in md.derivatives]
    assert states == CASES[name]["states"]
    assert validate_fmu(path) == []


@pytest.mark.parametrize("name", CO_SIMULATION_ONLY)
def test_the_others_stay_co_simulation_only(name):
    md = read_model_description(str(fmu_file(name)))
    assert md.modelExchange is None and md.coSimulation is not None
    assert md.numberOfEventIndicators == 0


@pytest.fixture(scope="module")
def pantograph_runs():
    path = str(fmu_file("Pantograph"))
    case = CASES["Pantograph"]
    names = case["states"] + ["h_head", "H_od"]
    return {
        "path": path,
        "case": case,
        "names": names,
        "me": me_run(path, case, names),
        "cs_fine": cs_run(path, case, 1e-6, names),
        "cs_coarse": cs_run(path, case, 1e-5, names),
    }


def assert_pantograph_matches_co_simulation(me_result, r):
    """A Model Exchange run of the pantograph case against the CS runs of `r`: four events,
    within REL of the states' magnitude before the first, and within REL plus the CS run's own
    error over the whole run (the module's doc says why)."""
    case, states = r["case"], r["case"]["states"]
    times, me = on_grid(me_result, states, case["stop"])
    _, fine = on_grid(r["cs_fine"], states, case["stop"])
    _, coarse = on_grid(r["cs_coarse"], states, case["stop"])
    events = event_times(me_result)
    assert len(events) == 4, f"the stops' events: {events}"
    smooth = times < events[0]
    for n in states:
        scale = np.max(np.abs(fine[n]))
        assert scale > 1.0, f"{n} moves: max |{n}| = {scale}"
        before = np.abs(me[n] - fine[n])[smooth]
        assert np.max(before) <= REL * scale, f"{n} before the first event: {np.max(before)}"
        allowed = REL * scale + np.abs(coarse[n] - fine[n])
        excess = np.abs(me[n] - fine[n]) - allowed
        k = int(np.argmax(excess))
        assert excess[k] <= 0.0, (
            f"{n} at t = {times[k]}: ME {me[n][k]}, CS {fine[n][k]}, allowed {allowed[k]}")


def test_pantograph_cvode_matches_co_simulation(pantograph_runs):
    assert_pantograph_matches_co_simulation(pantograph_runs["me"], pantograph_runs)


def test_pantograph_events_are_the_co_simulation_crossings(pantograph_runs):
    r = pantograph_runs
    cs = r["cs_fine"]
    t = np.asarray(cs["time"], dtype=float)
    h_od = float(cs["H_od"][-1])
    head = h_od - cs["h_head"]
    tip = h_od - (cs["h_head"] + cs["z_boom"] - cs["z_head"])
    expected = sorted(crossings(t, head, -cs["v_head"]) + crossings(t, tip, -cs["v_boom"]))
    got = event_times(r["me"])
    assert len(expected) == len(got) == 4, f"CS crossings {expected}, ME events {got}"
    assert np.max(np.abs(np.array(expected) - got)) <= EVENT_TIME, f"{expected} vs {got}"


def assert_actccs_matches_cvode(r, actccs_bin, tmp_path, n_events):
    """`actccs simulate --fmi-type model-exchange` on the case of `r` against FMPy's CVode run
    of it: the states within REL of their scale, the same `n_events` events within EVENT_TIME."""
    case, states = r["case"], r["case"]["states"]
    csv = tmp_path / "ours.csv"
    sets = []
    for k, v in case["start"].items():
        sets += ["--set", f"{k}={str(v).lower() if isinstance(v, bool) else v}"]
    p = subprocess.run([str(actccs_bin), "simulate", r["path"], "--fmi-type", "model-exchange",
                        "--rtol", str(RTOL), "--stop-time", str(case["stop"]), "--step", str(STEP),
                        "--outputs", ",".join(states), "--output-file", str(csv), "--quiet", *sets],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    ours = read_csv(str(csv))
    _, a = on_grid(ours, states, case["stop"])
    _, b = on_grid(r["me"], states, case["stop"])
    for n in states:
        scale = np.max(np.abs(b[n]))
        worst = np.max(np.abs(a[n] - b[n]))
        assert worst <= REL * scale, f"{n}: actccs vs CVode differ by {worst} (scale {scale})"
    ev_a, ev_b = event_times(ours), event_times(r["me"])
    assert len(ev_a) == len(ev_b) == n_events, f"{ev_a} vs {ev_b}"
    assert np.max(np.abs(ev_a - ev_b)) <= EVENT_TIME


def test_actccs_model_exchange_matches_cvode(pantograph_runs, actccs_bin, tmp_path):
    assert_actccs_matches_cvode(pantograph_runs, actccs_bin, tmp_path, 4)


def test_pantograph_with_an_input_step_matches_co_simulation():
    """F_act steps from 0 to 200 N at 0.5 s (a repeated time in FMPy's input table: an input
    event for Model Exchange, the new value from that communication point on for
    Co-Simulation): the head rises under the wire of the start values, away from the stops, so
    both sides are smooth between the steps' switch and must agree within 1e-6 of the states'
    magnitude with CS at solver_step 1e-5 (measured 1.7e-9)."""
    path = str(fmu_file("Pantograph"))
    states = CASES["Pantograph"]["states"]
    signal = np.array([(0.0, 0.0), (0.5, 0.0), (0.5, 200.0), (2.0, 200.0)],
                      dtype=[("time", float), ("F_act", float)])
    me = simulate_fmu(path, fmi_type="ModelExchange", solver="CVode", input=signal, stop_time=2.0,
                      output_interval=STEP, relative_tolerance=RTOL, output=states)
    cs = simulate_fmu(path, fmi_type="CoSimulation", input=signal, stop_time=2.0,
                      output_interval=STEP, start_values={"solver_step": 1e-5}, output=states)
    assert list(event_times(me)) == [0.5], "the input event, and no stop reached"
    _, a = on_grid(me, states, 2.0)
    _, b = on_grid(cs, states, 2.0)
    for n in states:
        scale = np.max(np.abs(b[n]))
        assert scale > 1e-3, f"{n} moves: max |{n}| = {scale}"
        worst = np.max(np.abs(a[n] - b[n]))
        assert worst <= REL * scale, f"{n}: ME and CS differ by {worst} (scale {scale})"


@pytest.fixture(scope="module")
def trolleybus_runs():
    path = str(fmu_file("HalfTrolleybus"))
    case = CASES["HalfTrolleybus"]
    names = case["states"]
    return {
        "path": path,
        "case": case,
        "me": me_run(path, case, names),
        "cs_fine": cs_run(path, case, 1e-6, names),
        "cs_coarse": cs_run(path, case, 1e-5, names),
    }


def bump_corner_events(md, stop):
    """When the tyres reach the corners of the bumps (the ramps' ends, every bump_spacing from
    bump_x) at the travel speed v, in closed form from the FMU's own start values."""
    start = {v.name: float(v.start) for v in md.modelVariables if v.start is not None
             and v.type == "Real"}
    v, x0, front = start["v"], start["x0"], start["d_head_front"]
    first, length, spacing = start["bump_x"], start["bump_length"], start["bump_spacing"]
    times = []
    for tyre in (front, front - start["Lf"] - start["Lr"]):
        for k in range(int((x0 + tyre + v * stop - first) // spacing) + 1):
            for o in (0.0, length / 3, 2 * length / 3, length):
                t = (first + k * spacing + o - tyre - x0) / v
                if 0.0 < t < stop:
                    times.append(t)
    return sorted(times)


def test_trolleybus_events_are_the_tyres_at_the_road_corners(trolleybus_runs):
    """The bumps' ramps start and end under each tyre: a state event at each (the road's
    slope jumps there), where the closed form puts it."""
    r = trolleybus_runs
    expected = bump_corner_events(read_model_description(r["path"]), r["case"]["stop"])
    got = event_times(r["me"])
    assert len(expected) == 8 and len(got) == len(expected), f"{expected} vs {got}"
    assert np.max(np.abs(np.array(expected) - got)) <= EVENT_TIME, f"{expected} vs {got}"


def test_trolleybus_cvode_matches_co_simulation(trolleybus_runs):
    assert_trolleybus_matches_co_simulation(trolleybus_runs["me"], trolleybus_runs)


def assert_trolleybus_matches_co_simulation(me_result, r):
    """A Model Exchange run of the trolleybus case against the CS runs of `r`. Over the run
    the tolerance is 1e-6 of
    each state's magnitude plus the CS run's own error where RK4 steps over a corner (first
    order there: |CS(1e-5) - CS(1e-6)| measured ten times |CS(1e-6) - ME|), estimated as for
    the pantograph by |CS(1e-5) - CS(1e-6)|."""
    case, states = r["case"], r["case"]["states"]
    times, me = on_grid(me_result, states, case["stop"])
    _, fine = on_grid(r["cs_fine"], states, case["stop"])
    _, coarse = on_grid(r["cs_coarse"], states, case["stop"])
    for n in states:
        scale = np.max(np.abs(fine[n]))
        assert scale > 1e-3, f"{n} moves: max |{n}| = {scale}"
        allowed = REL * scale + np.abs(coarse[n] - fine[n])
        excess = np.abs(me[n] - fine[n]) - allowed
        k = int(np.argmax(excess))
        assert excess[k] <= 0.0, (
            f"{n} at t = {times[k]}: ME {me[n][k]}, CS {fine[n][k]}, allowed {allowed[k]}")
        # The CS error bound is not what lets ME pass: the fine CS run alone is within 1e-6.
        worst = np.max(np.abs(me[n] - fine[n]))
        assert worst <= REL * scale, f"{n}: ME and CS(1e-6) differ by {worst} (scale {scale})"


def test_trolleybus_actccs_model_exchange_matches_cvode(trolleybus_runs, actccs_bin, tmp_path):
    assert_actccs_matches_cvode(trolleybus_runs, actccs_bin, tmp_path, 8)
