"""The FMI 3.0 Model Exchange side of our FMUs (issue 25, export in FMI 3.0), checked with FMPy
0.3.32, an importer we did not write. For every FMU whose FMI 2.0 archive declares
<ModelExchange> (target/fmu), its FMI 3.0 archive (target/fmu3) must too, and:

* FMPy's validate_fmu reports no problem; the FMI 3.0 ModelStructure lists the same states
  (ContinuousStateDerivative) and as many event indicators as FMI 2.0 declares.
* FMPy's CVode integrates the FMI 3.0 FMU as Model Exchange equal to its CVode run of the FMI 2.0
  FMU, with the same tolerance (relative_tolerance 1e-10 on both; the states within 1e-9 of
  their magnitude at every communication point, the events at the same times within 1e-9 s):
  the same model code under the other standard's calls.
* That FMI 3.0 run agrees with the FMU's own Co-Simulation run within the tolerance
  test_me_export.py allows the FMI 2.0 run (1e-6 of the magnitude plus the CS run's own error).
"""

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from fmu_helpers import FMU_NAMES, fmu_file
from test_fmi3 import fmu3_file
from test_me_export import (CASES, RTOL, STEP, assert_cvode_matches_co_simulation,
                            assert_pantograph_matches_co_simulation, catenary_signal, cs_run,
                            event_times, me_run, on_grid)

#: The two standards' CVode runs of the same model: equal to this of the states' magnitude.
SAME = 1e-9

WITH_MODEL_EXCHANGE = [n for n in FMU_NAMES
                       if read_model_description(str(fmu_file(n))).modelExchange is not None]


def test_the_model_exchange_fmus_are_the_ones_test_me_export_checks():
    assert set(CASES) <= set(WITH_MODEL_EXCHANGE), WITH_MODEL_EXCHANGE


@pytest.mark.parametrize("name", WITH_MODEL_EXCHANGE)
def test_fmpy_validates_the_fmi3_model_exchange_fmu(name):
    path2, path3 = str(fmu_file(name)), str(fmu3_file(name))
    md2, md3 = read_model_description(path2), read_model_description(path3)
    assert md3.fmiVersion == "3.0"
    assert md3.modelExchange is not None and md3.modelExchange.modelIdentifier == name
    assert md3.coSimulation is not None, "Model Exchange beside Co-Simulation, not instead"
    states2 = [d.variable.derivative.name for d in md2.derivatives]
    states3 = [d.variable.derivative.name for d in md3.derivatives]
    assert states3 == states2
    assert len(md3.eventIndicators) == md2.numberOfEventIndicators > 0
    problems = validate_fmu(path3)
    assert problems == [], f"{name}.fmu (FMI 3.0): " + "\n".join(problems)


#: The cases whose FMI 2.0 Model Exchange run test_me_export.py compares with the Co-Simulation
#: run without inputs, and how (the Catenary's case needs its input table: its FMI 3.0 run is
#: compared with its FMI 2.0 one, which test_me_export.py compares with Co-Simulation).
AGAINST_CO_SIMULATION = {
    "Pantograph": assert_pantograph_matches_co_simulation,
    "HalfTrolleybus": lambda me, r: assert_cvode_matches_co_simulation(r, me),
    "PAIController": lambda me, r: assert_cvode_matches_co_simulation(
        r, me, before_events=True, start=STEP, kinked=("v_ff",)),
}
#: The input tables of the cases that have one.
INPUTS = {"Catenary": catenary_signal}


def cvode_run(path, name):
    case = CASES[name]
    if name not in INPUTS:
        return me_run(path, case, case["states"])
    return simulate_fmu(path, fmi_type="ModelExchange", solver="CVode", input=INPUTS[name](),
                        start_values=case["start"], stop_time=case["stop"], output_interval=STEP,
                        relative_tolerance=RTOL, output=case["states"])


@pytest.fixture(scope="module", params=list(CASES))
def runs(request):
    name = request.param
    return {
        "case": CASES[name],
        "me2": cvode_run(str(fmu_file(name)), name),
        "me3": cvode_run(str(fmu3_file(name)), name),
    }


@pytest.fixture(scope="module", params=list(AGAINST_CO_SIMULATION))
def co_simulation_runs(request):
    name = request.param
    case = CASES[name]
    return {
        "name": name,
        "case": case,
        "me3": cvode_run(str(fmu3_file(name)), name),
        "cs_fine": cs_run(str(fmu_file(name)), case, 1e-6, case["states"]),
        "cs_coarse": cs_run(str(fmu_file(name)), case, 1e-5, case["states"]),
    }


def test_every_case_is_compared_with_co_simulation_here_or_through_fmi2():
    assert set(AGAINST_CO_SIMULATION) | set(INPUTS) == set(CASES)


def test_fmi3_cvode_equals_the_fmi2_cvode_run(runs):
    case, states = runs["case"], runs["case"]["states"]
    _, a = on_grid(runs["me3"], states, case["stop"])
    _, b = on_grid(runs["me2"], states, case["stop"])
    for n in states:
        scale = np.max(np.abs(b[n]))
        # Not a state that stays 0 (the Catenary's t_arcing reaches 0.95 ms: it moves).
        assert scale > 1e-6, f"{n} moves: max |{n}| = {scale}"
        worst = np.max(np.abs(a[n] - b[n]))
        assert worst <= SAME * scale, f"{n}: FMI 3.0 and 2.0 differ by {worst} (scale {scale})"
    ev3, ev2 = event_times(runs["me3"]), event_times(runs["me2"])
    assert len(ev3) == len(ev2) > 0, f"{ev3} vs {ev2}"
    assert np.max(np.abs(ev3 - ev2)) <= SAME, f"{ev3} vs {ev2}"


def test_fmi3_cvode_matches_co_simulation(co_simulation_runs):
    r = co_simulation_runs
    AGAINST_CO_SIMULATION[r["name"]](r["me3"], r)
