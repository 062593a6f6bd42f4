"""Pantograph FMU (docs/model.md §4) through FMPy's low-level API (fmpy.fmi2.FMU2Slave).

The pantograph under a constant wire needs F_applied fed back from its own z_head, which
simulate_fmu cannot do; the few lines of master loop below do it with a 1 ms step, F_applied
computed from the previous step's outputs (as a co-simulation master would).
"""

import math

import numpy as np
import pytest

import model_spec as spec
from fmu_helpers import open_slave

H = 1e-3  # communication step (s)
H_CW = spec.CATENARY["H_cw"]


def wire_at(s):
    """(h_wire, Z_wire, K_wire) of the default catenary s metres into a span."""
    zc, _, kc = (float(a) for a in spec.span_wire(s))
    return H_CW + zc, zc, kc


def start(path, unzipdir, inputs, start_values=None):
    """Instantiate, set parameters and inputs in initialization mode, exit it."""
    fmu, vr = open_slave(path, unzipdir, "pantograph")
    fmu.setupExperiment(startTime=0.0)
    for name, value in (start_values or {}).items():
        if isinstance(value, bool):
            fmu.setBoolean([vr[name]], [value])
        else:
            fmu.setReal([vr[name]], [value])
    fmu.enterInitializationMode()
    fmu.setReal([vr[k] for k in inputs], list(inputs.values()))
    fmu.exitInitializationMode()
    return fmu, vr


def get(fmu, vr, *names):
    return fmu.getReal([vr[n] for n in names])


def test_calculated_parameters(pantograph_fmu, unzipped):
    h_wire, z_wire, k_wire = wire_at(15.0)
    fmu, vr = start(pantograph_fmu, unzipped(pantograph_fmu),
                    {"h_wire": h_wire, "Z_wire": z_wire, "K_wire": k_wire})
    try:
        theta_i, theta_max, h_od = get(fmu, vr, "theta_i", "theta_max", "H_od")
    finally:
        fmu.terminate()
        fmu.freeInstance()
    d = spec.pantograph_derived()
    # Closed-form expressions evaluated in double precision on both sides: round-off only.
    assert theta_i == pytest.approx(d["theta_i"], rel=1e-12)
    assert theta_max == pytest.approx(d["theta_max"], rel=1e-12)
    assert h_od == pytest.approx(d["H_od"], rel=1e-12)
    # docs/model.md §4.2 quotes them rounded: θi ≈ 77.3°, θmax ≈ 72.6°, H_od ≈ 9.23 m (so the
    # tolerance is half a unit of the last quoted digit).
    assert math.degrees(d["theta_i"]) == pytest.approx(77.3, abs=0.05)
    assert math.degrees(d["theta_max"]) == pytest.approx(72.6, abs=0.05)
    assert d["H_od"] == pytest.approx(9.23, abs=0.005)
    assert d["theta0"] == d["theta_max"]  # the restriction, not the spring, limits the lift


@pytest.mark.parametrize("s", [15.0, 7.5, 0.0], ids=["mid-span", "quarter-span", "support"])
def test_static_uplift_output(pantograph_fmu, unzipped, s):
    h_wire, z_wire, k_wire = wire_at(s)
    fmu, vr = start(pantograph_fmu, unzipped(pantograph_fmu),
                    {"h_wire": h_wire, "Z_wire": z_wire, "K_wire": k_wire})
    try:
        f_init = get(fmu, vr, "F_static")[0]
        fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=H)
        f_step = get(fmu, vr, "F_static")[0]
    finally:
        fmu.terminate()
        fmu.freeInstance()
    expected = spec.f_static(h_wire, k_wire)
    # A closed form: 1e-9 relative is far above round-off (~1e-15) and far below any modelling
    # change (E3.2.18 as printed differs by 15 N of 89).
    assert f_init == pytest.approx(expected, rel=1e-9)
    assert f_step == pytest.approx(expected, rel=1e-9)
    if s == 0.0:
        assert expected == pytest.approx(88.80, abs=0.005)  # docs/model.md §4.2


def test_static_uplift_without_wire(pantograph_fmu, unzipped):
    """K_wire = 0 (no wire): F_static = F_uplift (§4.2); the start values apply here
    (init_static would rest the head on its end stop, §4.4)."""
    fmu, vr = start(pantograph_fmu, unzipped(pantograph_fmu),
                    {"h_wire": H_CW, "Z_wire": 0.0, "K_wire": 0.0},
                    start_values={"init_static": False})
    try:
        f = get(fmu, vr, "F_static")[0]
    finally:
        fmu.terminate()
        fmu.freeInstance()
    assert f == pytest.approx(spec.PANTOGRAPH["F_uplift"], rel=1e-9)


def test_static_equilibrium_holds_for_two_seconds(pantograph_fmu, unzipped):
    """init_static = true under the wire at mid-span with F_applied = F_static +
    K_wire·(z_head - Z_wire) fed back every 1 ms: the head does not move (§4.4)."""
    h_wire, z_wire, k_wire = wire_at(15.0)
    assert k_wire == pytest.approx(spec.CATENARY["k_min"], rel=1e-12)
    fmu, vr = start(pantograph_fmu, unzipped(pantograph_fmu),
                    {"h_wire": h_wire, "Z_wire": z_wire, "K_wire": k_wire, "v_wire": 0.0})
    try:
        z_head0, z_boom0, f_static = get(fmu, vr, "z_head", "z_boom", "F_static")
        z_head = z_head0
        heads = []
        for k in range(2000):
            f_applied = f_static + k_wire * (z_head - z_wire)
            fmu.setReal([vr["F_applied"]], [f_applied])
            fmu.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
            z_head, f_static = get(fmu, vr, "z_head", "F_static")
            heads.append(z_head)
        v_head, h_head = get(fmu, vr, "v_head", "h_head")
    finally:
        fmu.terminate()
        fmu.freeInstance()

    # The initial state is the §4.4 force balance (a 2x2 linear solve here): 1e-9 relative
    # is round-off plus the FMU's 1e-12 m fixed-point stop on θ.
    z3, z4 = spec.pantograph_equilibrium(z_wire, k_wire)
    assert z_head0 == pytest.approx(z4, rel=1e-9)
    assert z_boom0 == pytest.approx(z3, rel=1e-9)
    assert f_static == pytest.approx(spec.f_static(h_wire, k_wire), rel=1e-9)
    # Equilibrium: every derivative is zero up to round-off, so over 2 s the head stays put.
    # 1e-6 m is the brief's bound (a lost preload or a wrong sign moves it by centimetres).
    heads = np.asarray(heads)
    assert np.max(np.abs(heads - z_head0)) < 1e-6
    assert abs(v_head) < 1e-6
    # And the head is where §4.2 puts it: h_head = h_wire - Z_wire + z_head + F_static/K_wire.
    assert h_head == pytest.approx(h_wire - z_wire + z4 + f_static / k_wire, abs=1e-9)


def test_simulates_standalone_with_its_default_experiment(pantograph_fmu):
    """Issue 13: the inputs' start values are a static wire at a support (docs/model.md §4.1),
    so FMPy's plain simulate_fmu (DefaultExperiment, no inputs given) runs 30 s at rest on it."""
    from fmpy import simulate_fmu
    r = simulate_fmu(pantograph_fmu, output=["z_head", "v_head", "F_static", "h_head"])
    assert r["time"][-1] == pytest.approx(30.0)
    k_wire = spec.CATENARY["k_max"]
    assert r["F_static"][0] == pytest.approx(spec.f_static(H_CW, k_wire), rel=1e-12)
    # At rest: the head stays on the wire, lifted by F_static/K above H_cw.
    assert np.max(np.abs(r["v_head"])) < 1e-9
    assert np.ptp(r["z_head"]) < 1e-9
    assert r["h_head"][0] == pytest.approx(H_CW + r["F_static"][0] / k_wire, abs=1e-9)
