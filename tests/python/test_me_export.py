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

from fmu_helpers import FMU_NAMES, fmu_file

RTOL = 1e-10
STEP = 1e-3
REL = 1e-6
EVENT_TIME = 1e-6

#: Our four FMUs, each with a Model Exchange side: their states and their test case (start
#: values and stop time).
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
    # One span, a 5 m gap, then spans again; the monitors count from 0.2 s. The head's path
    # (HEAD_KNOTS, at 10 m/s) separates, flies past mid-span, re-contacts, enters the gap in
    # contact and arrives 89 mm above the wire where it begins (de-wired), comes down under it
    # and rises into contact again.
    "Catenary": {
        "states": ["t_loss", "t_arcing"],
        "start": {"line": '[{"spans": 1}, {"gap": 5}]', "monitor_from": 0.1},
        "stop": 5.0,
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


def test_every_fmu_of_ours_has_a_model_exchange_case():
    """All four FMUs declare Model Exchange, and each has its case here."""
    assert set(CASES) == set(FMU_NAMES)
    for name in FMU_NAMES:
        assert read_model_description(str(fmu_file(name))).modelExchange is not None, name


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


def actccs_model_exchange(r, actccs_bin, tmp_path, signal=None):
    """`actccs simulate --fmi-type model-exchange` on the case of `r`, with the input table
    `signal` if any: its result."""
    case, states = r["case"], r["case"]["states"]
    csv = tmp_path / "ours.csv"
    sets = []
    for k, v in case["start"].items():
        sets += ["--set", f"{k}={str(v).lower() if isinstance(v, bool) else v}"]
    if signal is not None:
        table = tmp_path / "input.csv"
        np.savetxt(table, np.column_stack([signal[n] for n in signal.dtype.names]), delimiter=",",
                   header=",".join(signal.dtype.names), comments="", fmt="%.17g")
        sets += ["--input", str(table)]
    p = subprocess.run([str(actccs_bin), "simulate", r["path"], "--fmi-type", "model-exchange",
                        "--rtol", str(RTOL), "--stop-time", str(case["stop"]), "--step", str(STEP),
                        "--outputs", ",".join(states), "--output-file", str(csv), "--quiet", *sets],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    return read_csv(str(csv))


def assert_states_agree(ours, cvode, case):
    """The states of two Model Exchange results within REL of their scale at the grid."""
    states = case["states"]
    _, a = on_grid(ours, states, case["stop"])
    _, b = on_grid(cvode, states, case["stop"])
    for n in states:
        scale = np.max(np.abs(b[n]))
        worst = np.max(np.abs(a[n] - b[n]))
        assert worst <= REL * scale, f"{n}: actccs vs CVode differ by {worst} (scale {scale})"


def assert_actccs_matches_cvode(r, actccs_bin, tmp_path, n_events):
    """`actccs simulate --fmi-type model-exchange` on the case of `r` against FMPy's CVode run
    of it: the states within REL of their scale, the same `n_events` events within EVENT_TIME."""
    ours = actccs_model_exchange(r, actccs_bin, tmp_path)
    assert_states_agree(ours, r["me"], r["case"])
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
    assert_cvode_matches_co_simulation(r, me_result)


def assert_cvode_matches_co_simulation(r, me_result=None, before_events=False, start=0.0,
                                       kinked=()):
    """The CVode run `me_result` (default `r["me"]`) against the CS runs of `r` at solver_step
    1e-6 and 1e-5: each state within 1e-6 of its magnitude plus the CS run's own error
    |CS(1e-5) - CS(1e-6)|, and, but for the states in `kinked` (where CS(1e-6)'s own error
    alone is more), within 1e-6 of its magnitude of CS(1e-6) alone; at the communication
    points from `start` on."""
    states, stop = r["case"]["states"], r["case"]["stop"]
    times, me = on_grid(r["me"] if me_result is None else me_result, states, stop, before_events)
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


#: The Catenary case's head: (time, z_head) knots, linear between them, at V_TRAVEL along x.
HEAD_KNOTS = [(0.0, 0.0), (0.6, -0.2), (2.0, -0.2), (2.8, 0.0), (3.6, 0.1), (4.5, -0.15),
              (5.0, -0.05)]
V_TRAVEL = 10.0
F_STATIC = 75.0
#: Table 4.4.1's band limits (m): the arcing gap and the ranks 2 to 4.
RISK_GAPS = (0.035e-3, 7.5e-3, 12.5e-3, 17.5e-3)
#: The gravity of docs/model.md's E3.2.1 (m/s²).
G = 9.8


def catenary_signal():
    """The inputs: x = V_TRAVEL·t, z_head through HEAD_KNOTS with v_head its slope (a repeated
    time at each knot: an input event for Model Exchange), F_static constant."""
    rows = []
    for (t0, z0), (t1, z1) in zip(HEAD_KNOTS, HEAD_KNOTS[1:]):
        slope = (z1 - z0) / (t1 - t0)
        rows += [(t, V_TRAVEL * t, V_TRAVEL, z, slope, F_STATIC) for t, z in ((t0, z0), (t1, z1))]
    return np.array(rows, dtype=[("time", float), ("x", float), ("v", float), ("z_head", float),
                                 ("v_head", float), ("F_static", float)])


def wire(md, x):
    """(Zc, Kc) at x in closed form: E3.2.1's parabola and E3.2.2's stiffness of the span under
    the head (the Catenary case's line: a span, a 5 m gap, spans), from the FMU's start values,
    for x on a span away from the supports' fillets."""
    p = {v.name: float(v.start) for v in md.modelVariables if v.start is not None
         and v.type == "Real"}
    span, gap = p["span_length"], 5.0
    s = x if x < span else (x - span - gap) % span
    zc = G * p["rho"] / (2.0 * p["tension"]) * s * (s - span)
    k_mean, a = 0.5 * (p["k_max"] + p["k_min"]), (p["k_max"] - p["k_min"]) / (p["k_max"] + p["k_min"])
    return zc, k_mean * (1.0 + a * np.cos(2.0 * np.pi * s / span))


def touch_distance(md, t):
    """z_touch − z_head at time t (m), z_touch = Zc − F_static/Kc (docs/model.md 3.3)."""
    zc, kc = wire(md, V_TRAVEL * t)
    return zc - F_STATIC / kc - np.interp(t, *zip(*HEAD_KNOTS))


def roots(f, lo, hi, step=1e-4):
    """The zeros of f on [lo, hi], bracketed on a grid and bisected to 1e-13 s."""
    found = []
    ts = np.arange(lo, hi, step)
    for a, b in zip(ts, ts[1:]):
        if np.sign(f(a)) != np.sign(f(b)):
            for _ in range(60):
                m = 0.5 * (a + b)
                a, b = (m, b) if np.sign(f(m)) == np.sign(f(a)) else (a, m)
            found.append(0.5 * (a + b))
    return found


def catenary_expected_events(md):
    """Every event of the Catenary case in closed form: the line's corners at x = V·t (the
    supports' fillet ends at ±support_width/2, the wire's end at 30 m and start at 35 m), the
    monitors' start, the input's knots, the head crossing the touch point and each band limit
    below it, above it while de-wired (from 3.5 s until it is under the wire again), and the
    gap's minimum at mid-span (x = 15 m, where Zc' = Kc' = 0)."""
    start = {v.name: v.start for v in md.modelVariables}
    half = 0.5 * float(start["support_width"])
    corners = [half, 30.0 - half, 30.0, 35.0, 35.0 + half]
    monitor_from = CASES["Catenary"]["start"]["monitor_from"]
    knots = [t for t, _ in HEAD_KNOTS[1:-1]]
    times = [x / V_TRAVEL for x in corners] + [monitor_from, 1.5] + knots
    d = lambda t: touch_distance(md, t)
    on_wire = [(0.03, 2.97), (3.53, 4.99)]
    back_under = roots(d, 3.53, 4.99)[0]
    for lo, hi in on_wire:
        times += roots(d, lo, hi)
        for band in RISK_GAPS:
            times += roots(lambda t: d(t) - band, lo, hi)
    for band in RISK_GAPS:
        times += roots(lambda t: d(t) + band, 3.53, back_under)
    return np.array(sorted(times))


@pytest.fixture(scope="module")
def catenary_runs():
    path = str(fmu_file("Catenary"))
    case = CASES["Catenary"]
    signal = catenary_signal()
    names = case["states"] + ["n_separations", "n_arcs", "gap_max", "F_s", "F_contact", "gap",
                              "risk", "contact", "dewired", "wire_present"]
    common = dict(input=signal, start_values=case["start"], stop_time=case["stop"],
                  output_interval=STEP, output=names)
    return {
        "path": path,
        "case": case,
        "signal": signal,
        "names": names,
        "me": simulate_fmu(path, fmi_type="ModelExchange", solver="CVode",
                           relative_tolerance=RTOL, **common),
        "cs": simulate_fmu(path, fmi_type="CoSimulation", **common),
    }


def distinct(times):
    """Event times with the repeats of one instant (an input event at a state event) merged."""
    out = []
    for t in times:
        if not out or t - out[-1] > 1e-9:
            out.append(t)
    return np.array(out)


def test_catenary_events_are_where_the_closed_forms_put_them(catenary_runs):
    """The separation, the bands, the wire's end and start (de-wirement), the corners of the
    line, monitor_from: each Model Exchange event within 1e-6 s of its closed form, none
    missing and none more."""
    r = catenary_runs
    expected = catenary_expected_events(read_model_description(r["path"]))
    got = distinct(event_times(r["me"]))
    assert len(got) == len(expected), f"ME events {list(got)}\nclosed forms {list(expected)}"
    assert np.max(np.abs(got - expected)) <= EVENT_TIME, f"{list(got)} vs {list(expected)}"
    me = r["me"]
    assert int(me["n_separations"][-1]) == 1 and int(me["n_arcs"][-1]) == 3
    assert bool(np.any(me["dewired"])) and not bool(me["dewired"][-1])


def test_catenary_cvode_matches_co_simulation(catenary_runs):
    """The contact law is algebraic, so at the communication points away from the events the
    outputs agree within 1e-6 relative, Co-Simulation one step behind: its fmi2DoStep holds
    the inputs of the step's start (docs/model.md 3.8). The monitors: Model Exchange locates
    each switch, Co-Simulation samples it at the communication points, so t_loss and t_arcing
    differ by at most one step per event so far, the counts by none one step after an event,
    and gap_max by at most the gap's change over one step."""
    r = catenary_runs
    stop = r["case"]["stop"]
    times, me = on_grid(r["me"], r["names"], stop)
    _, cs = on_grid(r["cs"], r["names"], stop)
    events = distinct(event_times(r["me"]))
    near = np.zeros(len(times), dtype=bool)
    for e in events:
        near |= np.abs(times - e) <= 1.5 * STEP
    ahead = ~near[:-1]
    for n in ("F_s", "F_contact", "gap"):
        scale = np.max(np.abs(cs[n]))
        assert scale > 1e-2, f"{n} moves: max |{n}| = {scale}"
        worst = np.max(np.abs(me[n][:-1] - cs[n][1:])[ahead])
        assert worst <= REL * scale, f"{n}: ME and CS differ by {worst} (scale {scale})"
    for n in ("risk", "contact", "dewired", "wire_present", "n_separations", "n_arcs"):
        differ = (me[n][:-1] != cs[n][1:]) & ahead
        assert not np.any(differ), f"{n} differs at t = {times[:-1][differ][:5]}"
    so_far = np.searchsorted(events, times, side="right")
    for n in ("t_loss", "t_arcing"):
        excess = np.abs(me[n][:-1] - cs[n][1:]) - STEP * so_far[:-1] * (1 + 1e-9)
        k = int(np.argmax(excess))
        assert excess[k] <= 0.0, f"{n} at t = {times[k]}: ME {me[n][k]}, CS {cs[n][k + 1]}"
    assert me["t_loss"][-1] > 1.0 and me["t_arcing"][-1] > 0.0
    one_step = np.max(np.abs(np.diff(cs["gap"])))
    assert np.max(np.abs(me["gap_max"][:-1] - cs["gap_max"][1:])) <= one_step


def held_on_grid(signal, stop):
    """`signal` sampled at the communication points and held until the next (a repeated time
    at each: FMPy's input events): the inputs as `actccs simulate` applies a table to a Model
    Exchange FMU (held over each output interval, cosim/src/model_exchange/simulate.rs)."""
    grid = np.round(np.arange(0.0, stop + STEP / 2, STEP), 9)
    names = [n for n in signal.dtype.names if n != "time"]
    values = np.column_stack([np.interp(grid, signal["time"], signal[n]) for n in names])
    rows = [(grid[0], *values[0])]
    for k in range(1, len(grid)):
        rows += [(grid[k], *values[k - 1]), (grid[k], *values[k])]
    return np.array(rows, dtype=signal.dtype)


def test_catenary_actccs_model_exchange_matches_cvode(catenary_runs, actccs_bin, tmp_path):
    """`actccs simulate` holds a table's inputs over each output interval, so it is compared
    with CVode on the same held inputs (an input event at every communication point, where
    the indicators switch): t_loss and t_arcing within 1e-6 of their scale; its events (the
    time event at monitor_from) among CVode's."""
    r = catenary_runs
    case = r["case"]
    held = held_on_grid(r["signal"], case["stop"])
    cvode = simulate_fmu(r["path"], fmi_type="ModelExchange", solver="CVode", input=held,
                         start_values=case["start"], stop_time=case["stop"], output_interval=STEP,
                         relative_tolerance=RTOL, output=case["states"])
    ours = actccs_model_exchange(r, actccs_bin, tmp_path, r["signal"])
    assert_states_agree(ours, cvode, case)
    _, a = on_grid(ours, case["states"], case["stop"])
    # (Held inputs jump over the 35 µm arcing band: t_arcing stays 0 on both sides.)
    assert a["t_loss"][-1] > 1.0, "the monitors count"
    ev_ours, ev_cvode = event_times(ours), event_times(cvode)
    assert len(ev_ours) >= 1
    assert all(np.min(np.abs(ev_cvode - e)) <= EVENT_TIME for e in ev_ours), f"{ev_ours}"


def test_catenary_restitution_phases_in_model_exchange(catenary_runs):
    """contact_model 2 as Model Exchange (docs/model.md 3.8): the head is the input, so the
    automaton's phases switch where the closed forms put them: flight where the head leaves the
    wire (and where the de-wired head comes back under it), the impact where the gap closes,
    the contact's end pi/omega_d after it with E4.2.4's head oscillator (bounce_mass on
    bounce_k4 + Kc at the impact, damping bounce_b4) — within 1e-6 s; the impact's outputs
    are its closed forms."""
    r = catenary_runs
    md = read_model_description(r["path"])
    start = {v.name: float(v.start) for v in md.modelVariables if v.start is not None
             and v.type == "Real"}
    names = ["bounce_phase", "n_impacts", "bounce_duration", "u_impact"]
    me = simulate_fmu(r["path"], fmi_type="ModelExchange", solver="CVode", input=r["signal"],
                      start_values=dict(r["case"]["start"], contact_model=2),
                      stop_time=r["case"]["stop"], output_interval=STEP,
                      relative_tolerance=RTOL, output=names)
    t, phase = np.asarray(me["time"]), np.asarray(me["bounce_phase"])
    switches = [(t[i + 1], int(phase[i]), int(phase[i + 1])) for i in np.nonzero(np.diff(phase))[0]]
    d = lambda tt: touch_distance(md, tt)
    leave, meet = roots(d, 0.03, 2.97), roots(d, 3.53, 4.99)
    m, k4, b4 = start["bounce_mass"], start["bounce_k4"], start["bounce_b4"]
    expected, durations = [], []
    for t_leave, t_impact in ((leave[0], leave[1]), (meet[0], meet[1])):
        kc = wire(md, V_TRAVEL * t_impact)[1]
        duration = np.pi / (np.sqrt(4.0 * (k4 + kc) * m - b4 * b4) / (2.0 * m))
        durations.append(duration)
        expected += [(t_leave, 0, 1), (t_impact, 1, 2), (t_impact + duration, 2, 0)]
    assert [s[1:] for s in switches] == [e[1:] for e in expected], f"{switches}"
    worst = max(abs(a[0] - b[0]) for a, b in zip(switches, expected))
    assert worst <= EVENT_TIME, f"{switches} vs {expected}"
    assert int(me["n_impacts"][-1]) == 2
    assert abs(float(me["bounce_duration"][-1]) - durations[-1]) <= 1e-12
    # E4.2.9's approach velocity at the last impact: the head's rise (-0.15 m to -0.05 m over
    # 0.5 s) plus V_nv = -v*Zc'/(1 + Zc'^2), Zc' = sag*(2s - L).
    zc_slope = (wire(md, V_TRAVEL * meet[1] + 1e-6)[0] - wire(md, V_TRAVEL * meet[1] - 1e-6)[0]) / 2e-6
    u_plus = 0.2 - V_TRAVEL * zc_slope / (1.0 + zc_slope**2)
    assert abs(float(me["u_impact"][-1]) - u_plus) <= 1e-6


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
