"""Catenary FMU standalone in FMPy (docs/model.md §3), inputs given as structured numpy arrays.

Timing convention (docs/model.md §2): the catenary evaluates its outputs inside fmi2DoStep from the
inputs held over that step. FMPy sets the inputs at t_k, calls doStep(t_k, h) and records at
t_k+1, so the row recorded at t_k+1 belongs to the inputs at t_k; row 0 is the initialization
with the inputs at t = 0. Every check below compares row k+1 with the formulas evaluated at the
input of t_k. The inputs are linear ramps, which FMPy's linear interpolation reproduces to
round-off (~1e-14 relative), so the input at t_k is known exactly enough.
"""

import numpy as np
import pytest
from fmpy import simulate_fmu

import model_spec as spec
from fmu_helpers import input_table

H = 1e-3  # communication step (s), the docs/model.md §2 default
V = 20.0  # travel speed (m/s)
L = spec.CATENARY["span_length"]
H_CW = spec.CATENARY["H_cw"]

WIRE_OUTPUTS = ["Z_wire", "dZ_wire", "v_wire", "K_wire", "h_wire", "wire_present"]
CONTACT_OUTPUTS = ["F_s", "F_raw", "F_applied", "F_contact", "contact", "gap", "risk", "z_touch",
                   "v_wire", "Z_wire", "K_wire"]


def run(path, stop, columns, start_values=None, output=WIRE_OUTPUTS):
    result = simulate_fmu(path, start_time=0.0, stop_time=stop, output_interval=H,
                          input=input_table(columns), start_values=start_values or {},
                          output=output)
    # Row k+1 was computed from the inputs at t_k (see the module docstring).
    return result, result["time"][:-1], result[1:]


def travel_ramp(stop, z_head=0.0, v_head=0.0, f_static=0.0):
    """x = V·t from 0 to V·stop, the other inputs constant."""
    t = np.array([0.0, stop])
    return {"time": t, "x": V * t, "v": [V, V], "z_head": [z_head] * 2, "v_head": [v_head] * 2,
            "F_static": [f_static] * 2}


G_RHO = spec.G * spec.CATENARY["rho"]


def test_sag_and_stiffness_profile_over_two_spans(catenary_fmu):
    stop = 3.0  # two 30 m spans at 20 m/s
    result, t_in, out = run(catenary_fmu, stop, travel_ramp(stop))
    x_in = V * t_in
    zc, dzc, kc = spec.uniform_wire(x_in)

    # Round-off only: the formulas are evaluated in double precision on both sides and x differs
    # by ~1e-14 m from V·t (interpolation), i.e. |Zc'|·1e-14 < 1e-15 m and
    # |dKc/dx|·1e-14 < 1e-11 N/m. 1e-12 m and 1e-12 relative leave room for the order of the
    # floating-point operations.
    np.testing.assert_allclose(out["Z_wire"], zc, rtol=0, atol=1e-12)
    np.testing.assert_allclose(out["h_wire"], H_CW + zc, rtol=0, atol=1e-12)
    np.testing.assert_allclose(out["K_wire"], kc, rtol=1e-12, atol=0)
    assert np.all(out["wire_present"])

    # The slope jumps at each support (x = 0, 30, 60): skip points within 1e-9 m of one, where
    # x's last bit decides which span the FMU (sections are [start, end)) and we pick.
    s = np.mod(x_in, L)
    smooth = np.minimum(s, L - s) > 1e-9
    np.testing.assert_allclose(out["dZ_wire"][smooth], dzc[smooth], rtol=0, atol=1e-12)
    np.testing.assert_allclose(out["v_wire"][smooth], V * dzc[smooth], rtol=0, atol=1e-11)

    # Initialization row: x = 0 is a support, Kc = k_max; the support fillet (docs/model.md E13)
    # puts the wire g·ρ·b·L/(8·Tc) below the support point, slope 0.
    first = result[0]
    dip = -G_RHO * spec.CATENARY["support_width"] * L / (8.0 * spec.CATENARY["tension"])
    assert dip == pytest.approx(-1.746e-3, abs=1e-6)
    assert first["Z_wire"] == pytest.approx(dip, abs=1e-15)
    assert first["h_wire"] == pytest.approx(H_CW + dip, abs=1e-15)
    assert first["dZ_wire"] == pytest.approx(0.0, abs=1e-15)
    assert first["K_wire"] == pytest.approx(spec.CATENARY["k_max"], rel=1e-15)

    # Mid-span: the row computed from x = 15 m (t_in = 0.75 s) carries the whole sag.
    mid = np.flatnonzero(np.isclose(x_in, 15.0, rtol=0, atol=1e-9))
    assert mid.size == 1
    z_mid = spec.span_wire(15.0)[0]
    assert out["Z_wire"][mid[0]] == pytest.approx(z_mid, abs=1e-12)
    assert out["K_wire"][mid[0]] == pytest.approx(spec.CATENARY["k_min"], rel=1e-12)
    # ... and the formula gives the thesis's 104-105 mm (docs/model.md E2; -0.1047 m to 4 digits).
    assert z_mid == pytest.approx(-0.1047, abs=5e-5)
    assert out["Z_wire"].min() == pytest.approx(z_mid, abs=1e-12)

    # The output really is one step behind the input (docs/model.md §2): against the input of the
    # same row the sag is off by up to |Zc'|·V·h ≈ 2.8e-4 m, far above the tolerance above.
    same_row = spec.uniform_wire(V * result["time"][1:])[0]
    assert np.max(np.abs(out["Z_wire"] - same_row)) > 1e-5


def test_gap_section_has_no_wire(catenary_fmu):
    line = '[{"spans":1},{"gap":10}]'
    stop = 3.0  # x from 0 to 60 m: span [0, 30), gap [30, 40), default spans from 40 m on
    f_static = 75.0  # nonzero, so that a forgotten gap would show a force
    outputs = WIRE_OUTPUTS + ["F_s", "F_raw", "F_applied", "F_contact", "z_touch", "gap", "risk",
                              "contact"]
    _, t_in, out = run(catenary_fmu, stop, travel_ramp(stop, f_static=f_static),
                       start_values={"line": line}, output=outputs)
    x_in = V * t_in
    present, zc, dzc, kc = spec.layout_wire(x_in, line)
    # Skip the two section boundaries (30 and 40 m are on the sampling grid; their last bit
    # decides the side).
    clear = (np.abs(x_in - 30.0) > 1e-9) & (np.abs(x_in - 40.0) > 1e-9)
    gap = clear & ~present
    wire = clear & present
    assert gap.sum() > 400 and wire.sum() > 2000  # both stretches are really sampled

    np.testing.assert_array_equal(out["wire_present"][clear], present[clear])
    # §3.3 "where the wire is absent": exactly these values, no tolerance.
    for name in ["K_wire", "Z_wire", "dZ_wire", "v_wire", "F_s", "F_raw", "F_applied",
                 "F_contact", "z_touch", "gap"]:
        np.testing.assert_array_equal(out[name][gap], 0.0, err_msg=name)
    np.testing.assert_array_equal(out["h_wire"][gap], H_CW)
    np.testing.assert_array_equal(out["risk"][gap], 0)
    assert not out["contact"][gap].any()
    # Around the gap the wire follows its own spans (the one after the gap restarts at 40 m);
    # tolerances as in the profile test.
    np.testing.assert_allclose(out["Z_wire"][wire], zc[wire], rtol=0, atol=1e-12)
    np.testing.assert_allclose(out["K_wire"][wire], kc[wire], rtol=1e-12, atol=0)
    np.testing.assert_allclose(out["h_wire"][wire], H_CW + zc[wire], rtol=0, atol=1e-12)


@pytest.mark.parametrize("contact_model", [1, 0], ids=["hybrid", "normal"])
@pytest.mark.parametrize("x", [15.0, 7.5], ids=["mid-span", "quarter-span"])
def test_contact_law_gap_and_risk(catenary_fmu, x, contact_model):
    """Head rising through the contact point at a fixed x while its velocity sweeps from -0.5
    to +0.5 m/s: every branch of §3.3 (no force at a distance, F_s > 0 with F_raw < 0, contact)
    and every risk band of §3.4 is crossed. At 7.5 m the slope term v·Zc' is -0.14 m/s."""
    zc, dzc, kc = (float(a) for a in spec.span_wire(x))
    f_static = spec.f_static(H_CW + zc, kc)  # the pantograph's E3.2.18 value at this point
    z_touch = zc - f_static / kc
    stop = 1.0
    # An odd start offset keeps the band limits and z_touch off the 1 ms sampling grid.
    z0, z1 = z_touch - 0.0301234, z_touch + 0.07
    w0, w1 = -0.5, 0.5
    t = np.array([0.0, stop])
    columns = {"time": t, "x": [x, x], "v": [V, V], "z_head": [z0, z1], "v_head": [w0, w1],
               "F_static": [f_static, f_static]}
    # E7's damper c_w = 120 (an option, default 0 since docs/model.md E24): the branch
    # F_s > 0 with F_raw < 0 needs it.
    c_w = 120.0
    _, t_in, out = run(catenary_fmu, stop, columns,
                       start_values={"contact_model": contact_model, "c_w": c_w},
                       output=CONTACT_OUTPUTS)
    z_in = z0 + (z1 - z0) * t_in / stop
    w_in = w0 + (w1 - w0) * t_in / stop
    hybrid = contact_model == 1
    exp = spec.contact_law(zc, dzc, kc, z_in, w_in, f_static, V, c_w=c_w, hybrid=hybrid)

    # Samples where a last-bit difference could flip a branch or a risk band: F_s or F_raw
    # within 1e-7 N of 0, or the gap within 1e-10 m of a band limit. There are at most a couple.
    limits = np.asarray(spec.RISK_LIMITS)
    ambiguous = ((np.abs(exp["F_s"]) < 1e-7) | (np.abs(exp["F_raw"]) < 1e-7)
                 | (np.min(np.abs(exp["gap"][:, None] - limits[None, :]), axis=1) < 1e-10))
    assert ambiguous.sum() <= 2
    ok = ~ambiguous

    # Forces: inputs are exact to ~1e-16 m, times Kc ≤ 3000 N/m and c_w = 120 N·s/m, and a few
    # operations on ~100 N values: round-off ~1e-13 N; 1e-9 N is a generous bound.
    for name in ["F_s", "F_raw", "F_applied", "F_contact"]:
        np.testing.assert_allclose(out[name][ok], exp[name][ok], rtol=0, atol=1e-9,
                                   err_msg=name)
    # Lengths: the same round-off divided by Kc ≥ 1000 N/m.
    np.testing.assert_allclose(out["gap"][ok], exp["gap"][ok], rtol=0, atol=1e-12)
    np.testing.assert_allclose(out["z_touch"], z_touch, rtol=0, atol=1e-12)
    np.testing.assert_allclose(out["v_wire"], exp["v_wire"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(out["Z_wire"], zc, rtol=0, atol=1e-12)
    np.testing.assert_allclose(out["K_wire"], kc, rtol=1e-12, atol=0)
    np.testing.assert_array_equal(out["contact"][ok], exp["contact"][ok])
    np.testing.assert_array_equal(out["risk"][ok], exp["risk"][ok])

    # The sweep really covers what it is meant to (else the checks above prove little).
    touching_but_separating = (exp["F_s"] > 0) & (exp["F_raw"] < 0)
    assert touching_but_separating.sum() > 10
    if hybrid:
        # E14: the head pressing the wire is in contact even where the damper's pull is
        # clipped (F_contact = 0): rank 0, not the arcing band; rank 1 needs a real gap
        # ≤ 0.035 mm, which the 0.1 mm-per-sample sweep steps over.
        assert set(np.unique(exp["risk"])) >= {0, 2, 3, 4, 5}
        assert np.all(out["contact"][touching_but_separating & ok])
        assert np.all(out["risk"][touching_but_separating & ok] == 0)
        assert np.all(out["F_contact"][touching_but_separating & ok] == 0.0)
    else:
        assert set(np.unique(exp["risk"])) == {0, 1, 2, 3, 4, 5}
    if hybrid:
        # Unilateral: no tension and no force at a distance.
        assert np.all(out["F_applied"] >= 0.0)
        assert np.all(out["F_applied"][exp["F_s"] < -1e-7] == 0.0)
    else:
        # Bilateral: the wire pulls the head where F_raw < 0; only the push is reported.
        assert np.any(out["F_applied"][ok] < -1.0)
        assert np.all(out["F_contact"] >= 0.0)
