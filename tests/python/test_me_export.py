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
    # Inputs held at their start values: a manual lowering from t = 0 (dewire_request already
    # true at the start is a rising edge) from z_head = 0.02 m, the stroke driven out at
    # 0.47 m/s (on the speed limit's line): the force limit, the ramp's end and the stroke's
    # end stop (three events).
    "PAIController": {
        "states": ["lead", "integral", "F_meas", "F_drive", "s_act", "v_ff", "z_d"],
        "start": {"dewire_request": True, "v_act": 0.47, "F_contact": 100.0, "z_head": 0.02},
        "stop": 2.0,
    },
}
CO_SIMULATION_ONLY = ("Catenary",)


def on_grid(result, names, stop, before_events=False):
    """The values at the communication points k·STEP; at an event time the row after it (or,
    `before_events`, the row before it: where the Co-Simulation side switches at the step's
    start, its row at that time is the one before the switch)."""
    rows = {}
    for r in result:
        t = round(float(r["time"]), 9)
        if not (before_events and t in rows):
            rows[t] = r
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


def test_pantograph_cvode_matches_co_simulation(pantograph_runs):
    r = pantograph_runs
    case, states = r["case"], r["case"]["states"]
    times, me = on_grid(r["me"], states, case["stop"])
    _, fine = on_grid(r["cs_fine"], states, case["stop"])
    _, coarse = on_grid(r["cs_coarse"], states, case["stop"])
    events = event_times(r["me"])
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
    """Over the run the tolerance is 1e-6 of
    each state's magnitude plus the CS run's own error where RK4 steps over a corner (first
    order there: |CS(1e-5) - CS(1e-6)| measured ten times |CS(1e-6) - ME|), estimated as for
    the pantograph by |CS(1e-5) - CS(1e-6)|."""
    assert_cvode_matches_co_simulation(trolleybus_runs)


def assert_cvode_matches_co_simulation(r, before_events=False, start=0.0, kinked=()):
    """The CVode run of `r` against its CS runs at solver_step 1e-6 and 1e-5: each state
    within 1e-6 of its magnitude plus the CS run's own error |CS(1e-5) - CS(1e-6)|, and, but
    for the states in `kinked` (where CS(1e-6)'s own error alone is more), within 1e-6 of its
    magnitude of CS(1e-6) alone; at the communication points from `start` on."""
    states, stop = r["case"]["states"], r["case"]["stop"]
    times, me = on_grid(r["me"], states, stop, before_events)
    _, fine = on_grid(r["cs_fine"], states, stop)
    _, coarse = on_grid(r["cs_coarse"], states, stop)
    kept = times >= start
    times = times[kept]
    me, fine, coarse = ({n: v[kept] for n, v in d.items()} for d in (me, fine, coarse))
    for n in states:
        scale = np.max(np.abs(fine[n]))
        assert scale > 1e-3, f"{n} moves: max |{n}| = {scale}"
        allowed = REL * scale + np.abs(coarse[n] - fine[n])
        excess = np.abs(me[n] - fine[n]) - allowed
        k = int(np.argmax(excess))
        assert excess[k] <= 0.0, (
            f"{n} at t = {times[k]}: ME {me[n][k]}, CS {fine[n][k]}, allowed {allowed[k]}")
        if n not in kinked:
            # The CS error bound is not what lets ME pass: the fine CS run alone is within 1e-6.
            worst = np.max(np.abs(me[n] - fine[n]))
            assert worst <= REL * scale, f"{n}: ME and CS(1e-6) differ by {worst} (scale {scale})"


def test_trolleybus_actccs_model_exchange_matches_cvode(trolleybus_runs, actccs_bin, tmp_path):
    assert_actccs_matches_cvode(trolleybus_runs, actccs_bin, tmp_path, 8)


#: The PAIController's crafted inputs: (from time, F_contact, z_head, x, v_act, z_touch), each
#: held until the next row's time (a repeated time in FMPy's input table: an input event for
#: Model Exchange, the new value from that communication point on for Co-Simulation). FMPy's
#: CVode sets the inputs in every right-hand side evaluation, so they are piecewise constant
#: (FMPy would set a Boolean input in Continuous-Time Mode, which FMI 2.0 forbids: the wire
#: stays present and the mode switches come from x and z_touch).
#: - x reaches the window [5, 15] at 0.5 s (lowering: 1 -> 2) and passes it at 1.5 s (raising:
#:   2 -> 3); z_touch drops at 2.25 s below the raising ramp (z_d >= z_touch - G_ia: 3 -> 1).
#: - The lowering ramp ends at 0.5 + D_de/v_a = 1.2 s; the head does not follow (open loop),
#:   so the position loop drives the demand into the force limit and out again (anti-windup).
#: - v_act runs on the speed limit's line (0.47 m/s), beyond v_max (0.55: no force upwards) and
#:   backwards; the stroke reaches its upper end (0.4 m) at 1.0 + 0.0275/0.3 s and leaves it at
#:   1.25 + 0.0475/0.47 s, its reaction clipped (it would pull) from 1.25 s on.
CONTROLLER_INPUTS = [
    (0.0, 100.0, 0.0, 0.0, 0.0, 0.0),
    (0.25, 130.0, 0.0, 0.0, 0.47, 0.0),
    (0.5, 80.0, 0.0, 6.0, 0.47, 0.0),
    (0.75, 115.0, -0.05, 6.0, 0.55, 0.0),
    (1.0, 100.0, -0.2, 6.0, 0.3, 0.0),
    (1.25, 100.0, -0.3, 6.0, -0.47, 0.0),
    (1.5, 90.0, -0.3, 16.0, -0.2, 0.3),
    (1.75, 100.0, -0.2, 16.0, 0.0, 0.3),
    (2.25, 120.0, -0.05, 16.0, 0.1, 0.0),
    (2.5, 95.0, 0.0, 16.0, -0.1, 0.0),
]
CONTROLLER_WINDOW = {"x_dewire": 5.0, "x_rewire": 15.0}
CONTROLLER_STOP = 3.0


def controller_signal():
    rows = []
    for k, (t0, *values) in enumerate(CONTROLLER_INPUTS):
        t1 = CONTROLLER_INPUTS[k + 1][0] if k + 1 < len(CONTROLLER_INPUTS) else CONTROLLER_STOP
        rows += [(t0, *values), (t1, *values)]
    names = ["time", "F_contact", "z_head", "x", "v_act", "z_touch"]
    return np.array(rows, dtype=[(n, float) for n in names])


@pytest.fixture(scope="module")
def controller_runs():
    path = str(fmu_file("PAIController"))
    case = dict(CASES["PAIController"], stop=CONTROLLER_STOP)
    names = case["states"] + ["mode", "saturated"]
    signal = controller_signal()

    def cs(solver_step):
        return simulate_fmu(path, fmi_type="CoSimulation", input=signal, stop_time=CONTROLLER_STOP,
                            start_values=dict(CONTROLLER_WINDOW, solver_step=solver_step),
                            output_interval=STEP, output=names)

    me = simulate_fmu(path, fmi_type="ModelExchange", solver="CVode", input=signal,
                      start_values=CONTROLLER_WINDOW, stop_time=CONTROLLER_STOP,
                      output_interval=STEP, relative_tolerance=RTOL, output=names)
    return {"path": path, "case": case, "me": me, "cs_fine": cs(1e-6), "cs_coarse": cs(1e-5)}


def switches(result, name):
    """(time, value) where the discrete output `name` takes a new value, the first row included."""
    values, times = result[name], result["time"]
    return [(round(float(times[k]), 9), int(values[k])) for k in range(len(values))
            if k == 0 or values[k] != values[k - 1]]


def test_controller_cvode_matches_co_simulation(controller_runs):
    """Modes 1 -> 2 -> 3 -> 1 at the inputs' events on both sides, the force limit reached and
    left (saturated toggles), and the seven states agreeing at the communication points as
    for the trolleybus. At a switch the Co-Simulation side's row is the one before it (it
    switches at the start of the next step), so the CVode run's row before its event is taken.
    CS(1e-6) alone is not within 1e-6 here: its own error in v_ff, first order where RK4 steps
    over the ramp's ends (v_ff's rate jumps there), is 7.4e-7 (a tenth of |CS(1e-5) - CS(1e-6)|,
    7.4e-6), more than 1e-6 of v_ff's 0.5 m/s; every state is within 1e-6 of its magnitude plus
    that error, and the others within 1e-6 of CS(1e-6) alone (measured 6.3e-7 in F_drive)."""
    r = controller_runs
    modes = [(0.0, 1), (0.5, 2), (1.5, 3), (2.25, 1)]
    assert switches(r["me"], "mode") == modes
    assert switches(r["cs_fine"], "mode") == [(0.0, 1), (0.501, 2), (1.501, 3), (2.251, 1)], (
        "the CS side switches in the step from the input's event (its row at the step's end)")
    assert len(switches(r["me"], "saturated")) >= 6, switches(r["me"], "saturated")
    assert_cvode_matches_co_simulation(r, before_events=True, kinked=("v_ff",))


def test_controller_events_are_the_closed_forms(controller_runs):
    """The state events where the inputs' table puts them: the lowering ramp's end, the stroke
    entering and leaving its upper end."""
    got = event_times(controller_runs["me"])
    for t in (0.5 + 0.35 / 0.5, 1.0 + 0.0275 / 0.3, 1.25 + 0.0475 / 0.47):
        assert np.min(np.abs(got - t)) <= EVENT_TIME, f"no event at {t}: {got}"


@pytest.fixture(scope="module")
def controller_held_runs():
    path = str(fmu_file("PAIController"))
    case = CASES["PAIController"]
    return {
        "path": path,
        "case": case,
        "me": me_run(path, case, case["states"]),
        "cs_fine": cs_run(path, case, 1e-6, case["states"]),
        "cs_coarse": cs_run(path, case, 1e-5, case["states"]),
    }


def test_controller_with_held_inputs_matches_co_simulation(controller_held_runs):
    """The lowering from t = 0 with the inputs held: the demand reaches the force limit, the
    ramp its end ((0.02 + D_de)/v_a = 0.74 s), the stroke its end stop (0.4/0.47 s)."""
    got = event_times(controller_held_runs["me"])
    assert len(got) == 3, got
    assert np.max(np.abs(got[1:] - [0.74, 0.4 / 0.47])) <= EVENT_TIME, got
    # From the first step on: the CS run's row at t = 0 is its start, before the first step's
    # switch; the CVode run's is after the event iteration that ends its initialization.
    assert_cvode_matches_co_simulation(controller_held_runs, before_events=True, start=STEP,
                                       kinked=("v_ff",))


def test_controller_actccs_model_exchange_matches_cvode(controller_held_runs, actccs_bin,
                                                        tmp_path):
    assert_actccs_matches_cvode(controller_held_runs, actccs_bin, tmp_path, 3)
