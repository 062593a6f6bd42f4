"""The formulas of docs/model.md, written out independently of the Rust sources,
so that the tests compute their expectations from the specification (never from FMU output).

Section numbers refer to docs/model.md; E-numbers to the thesis equations it cites.
"""

import json
import math

import numpy as np

G = 9.8  # m/s², docs/model.md §1 (E2: the table's 9.18 is a misprint)

# --- §3 Catenary ------------------------------------------------------------------------------

#: §3.5 defaults.
CATENARY = dict(span_length=30.0, tension=1.0e4, rho=0.95, k_min=1000.0, k_max=3000.0,
                H_cw=5.5, c_w=0.0, support_width=0.5)


def sag_coefficient(rho=CATENARY["rho"], tension=CATENARY["tension"]):
    """g·ρ/(2·Tc) of E3.2.1 (1/m)."""
    return G * rho / (2.0 * tension)


def span_wire(s, L=CATENARY["span_length"], rho=CATENARY["rho"], tension=CATENARY["tension"],
              k_min=CATENARY["k_min"], k_max=CATENARY["k_max"], b=CATENARY["support_width"]):
    """(Zc, Zc', Kc) at s metres into a span of length L (§3.1, E3.2.1, E3.2.2 with E1, and
    the support fillet of E13 over b metres around each support)."""
    s = np.asarray(s, dtype=float)
    c = sag_coefficient(rho, tension)
    zc = c * (s * s - s * L)
    dzc = c * (2.0 * s - L)
    if b > 0.0:
        d = np.where(s < b / 2.0, s, s - L)  # signed distance from the nearest support
        near = np.abs(d) < b / 2.0
        zc = np.where(near, -c * b * L / 4.0 - c * (L - b) / b * d * d, zc)
        dzc = np.where(near, -2.0 * c * (L - b) / b * d, dzc)
    k_mean = 0.5 * (k_max + k_min)
    a = (k_max - k_min) / (k_max + k_min)
    kc = k_mean * (1.0 + a * np.cos(2.0 * np.pi * s / L))
    return zc, dzc, kc


def uniform_wire(x, L=CATENARY["span_length"]):
    """The default line (identical spans from x = 0): (Zc, Zc', Kc) at x."""
    return span_wire(np.mod(np.asarray(x, dtype=float), L), L)


def layout_wire(x, line_json, L=CATENARY["span_length"]):
    """(present, Zc, Zc', Kc) at x for a `line` made of {"spans": N} and {"gap": m} sections
    with default span parameters (§3.2: after the last section default spans continue)."""
    sections = []  # (start, end, is_gap)
    start = 0.0
    for section in json.loads(line_json):
        if "gap" in section:
            end = start + float(section["gap"])
            sections.append((start, end, True))
        else:
            end = start + int(section["spans"]) * L
            sections.append((start, end, False))
        start = end
    line_end = start
    x = np.asarray(x, dtype=float)
    present = np.ones(x.shape, dtype=bool)
    s = np.mod(x, L)
    for a, b, is_gap in sections:
        inside = (x >= a) & (x < b)
        if is_gap:
            present[inside] = False
        else:
            s[inside] = np.mod(x[inside] - a, L)
    after = x >= line_end
    s[after] = np.mod(x[after] - line_end, L)
    zc, dzc, kc = span_wire(s, L)
    zero = np.zeros_like(x)
    return (present, np.where(present, zc, zero), np.where(present, dzc, zero),
            np.where(present, kc, zero))


#: Table 4.4.1 bands as §3.4 ranks them: upper gap limit (m) of ranks 1..4; 5 above.
RISK_LIMITS = (0.035e-3, 7.5e-3, 12.5e-3, 17.5e-3)


def risk_rank(gap, contact, present=True):
    """§3.4: 0 in contact or without wire, else 1..5 by the gap."""
    gap = np.asarray(gap, dtype=float)
    rank = 1 + np.searchsorted(np.asarray(RISK_LIMITS), gap, side="left")
    return np.where(np.asarray(contact) | ~np.asarray(present), 0, rank)


def contact_law(zc, dzc, kc, z_head, v_head, f_static, v, c_w=CATENARY["c_w"], hybrid=True):
    """§3.3 at a wire point (wire present): dict of F_s, F_raw, F_applied, F_contact, contact,
    gap, risk, z_touch, v_wire."""
    v_wire = v * dzc
    f_s = f_static + kc * (z_head - zc)
    f_raw = f_s + c_w * (v_head - v_wire)
    f_contact = np.where(f_s > 0.0, np.maximum(0.0, f_raw), 0.0) if hybrid else np.maximum(0.0, f_raw)
    f_applied = f_contact if hybrid else f_raw
    # E14: in the hybrid model the head is in contact while it presses the wire (F_s > 0).
    contact = f_s > 0.0 if hybrid else f_contact > 0.0
    gap = np.maximum(0.0, -f_s / kc)
    return dict(F_s=f_s, F_raw=f_raw, F_applied=f_applied, F_contact=f_contact, contact=contact,
                gap=gap, risk=risk_rank(gap, contact), z_touch=zc - f_static / kc, v_wire=v_wire)


# --- §4 Pantograph ----------------------------------------------------------------------------

#: §4.1 defaults.
PANTOGRAPH = dict(m3=120.0, k3=24000.0, b3=432000.0, m4=4.0, k4=7000.0, b4=30.0, L_pb=6.0,
                  d_kp=0.1, d_bp=0.1, d_ap=0.5, H_pt=3.5, L_prl=0.125, L_prv=0.40, H_cw=5.5,
                  F_uplift=89.0)


def pantograph_derived(p=PANTOGRAPH):
    """§4.2: k3eq, keq, k_head, θi (E3.2.7 as printed, thesis line ~448), θmax (E3.2.3), θ0,
    H_od."""
    k3eq = 3.0 * p["k3"] * p["d_kp"] ** 2 / p["L_pb"] ** 2
    keq = k3eq * p["k4"] / (k3eq + p["k4"])
    k_head = (k3eq / 3.0) * p["k4"] / (k3eq / 3.0 + p["k4"])
    b = 3.0 * p["k3"] * p["d_kp"] ** 2
    w = (p["m4"] + p["m3"]) * G * p["L_pb"]
    theta_i = math.asin((-b + math.sqrt(b * b + 16.0 * w * w)) / (4.0 * w))
    theta_max = math.pi / 2.0 - math.atan(p["L_prl"] / p["L_prv"])
    theta0 = min(theta_i, theta_max)
    h_od = p["H_pt"] + p["L_pb"] * math.sin(theta0)
    return dict(k3eq=k3eq, keq=keq, k_head=k_head, theta_i=theta_i, theta_max=theta_max,
                theta0=theta0, H_od=h_od)


def f_static(h_wire, k_wire, p=PANTOGRAPH):
    """§4.2 with E12: F_uplift/(1 + k_head/K_wire); F_uplift where K_wire ≤ 0. The free wire
    height does not enter (the §4.3 springs carry the sag); `h_wire` is kept for the callers."""
    del h_wire
    d = pantograph_derived(p)
    return p["F_uplift"] / (1.0 + d["k_head"] / k_wire) if k_wire > 0 else p["F_uplift"]


def pantograph_equilibrium(z_wire, k_wire, p=PANTOGRAPH):
    """§4.4 with z_base = 0, F_act = 0 and the end stop not engaged: (z3, z4) from
    boom −k3eq·z3 + 3·k4·(z4 − z3) = 0 and head −k4·(z4 − z3) − K_wire·(z4 − Z_wire) = 0."""
    d = pantograph_derived(p)
    k4 = p["k4"]
    a = np.array([[-(d["k3eq"] + 3.0 * k4), 3.0 * k4], [k4, -(k4 + k_wire)]])
    rhs = np.array([0.0, -k_wire * z_wire])
    z3, z4 = np.linalg.solve(a, rhs)
    return float(z3), float(z4)


# --- §5 Half trolleybus -----------------------------------------------------------------------

TROLLEYBUS = dict(Lf=3.8, Lr=2.2, d_head_front=9.4, step_height=0.05, step_x=10.0)


def step_road(x, height=TROLLEYBUS["step_height"], at=TROLLEYBUS["step_x"]):
    """§5.3 road = 1: a step of `height` at `at`."""
    return np.where(np.asarray(x) >= at, height, 0.0)


# --- §6 PA-I controller -----------------------------------------------------------------------

CONTROLLER = dict(F_ref=110.0, K_f=6.5, Kr_f=12.0, Tl_f=0.029, Ti_f=0.73, F_act_max=3000.0,
                  tau_act=0.005)


def first_order_lag_of_ramp(t, slope, tau):
    """The actuator's force lag tau·Ḟ = F_target − F (§6.4) from F(0) = 0 driven by the ramp
    F_target = slope·t: F(t) = slope·(t − tau + tau·exp(−t/tau)) (tau = 0: the ramp itself)."""
    t = np.asarray(t, dtype=float)
    if tau == 0.0:
        return slope * t
    return slope * (t - tau + tau * np.exp(-t / tau))


def pai_from_rest(t, e, K, Kr, Tl, Ti):
    """F_act(t) of C(s) = K(1 + Kr·Tl·s)/(1 + Tl·s)·(1 + 1/(Ti·s)) for an error step of height e
    applied at t = 0 to the realization of §6.1 at rest (ℓ = ι = 0): inverse Laplace of
    C(s)·e/s. The lead part is u1(t) = K·e·[1 + (Kr − 1)·exp(−t/Tl)], the integrator adds
    ∫u1/Ti = (K·e/Ti)·[t + (Kr − 1)·Tl·(1 − exp(−t/Tl))]."""
    t = np.asarray(t, dtype=float)
    decay = np.exp(-t / Tl)
    u1 = K * e * (1.0 + (Kr - 1.0) * decay)
    integral = K * e / Ti * (t + (Kr - 1.0) * Tl * (1.0 - decay))
    return u1 + integral


def pai_bumpless_constant_error(t, e, K, Ti):
    """F_act(t) for an error e that is already present at the start (§6.1 "Start": ℓ(0) = e,
    ι(0) = −K·e). With e constant ℓ stays at e (Tl·ℓ̇ = e − ℓ = 0), so u1 = K·(Kr·e + (1 − Kr)·e)
    = K·e for any Kr, Tl, and ι = −K·e + K·e·t/Ti: F_act = u1 + ι = K·e·t/Ti. The lead's initial
    jump K·(Kr − 1)·e and its decay never appear: it is the step response with the lead already
    settled and the proportional jump K·e cancelled by ι(0)."""
    return K * e * np.asarray(t, dtype=float) / Ti
