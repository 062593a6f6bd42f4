"""HalfTrolleybus FMU standalone in FMPy (docs/model.md §5): travel, the step road, suspension off."""

import numpy as np
import pytest
from fmpy import simulate_fmu

import model_spec as spec
from fmu_helpers import input_table

H = 1e-3  # communication step (s)
V = 20.0  # travel speed (m/s)
P = spec.TROLLEYBUS
OUTPUTS = ["x", "v_travel", "z_base", "v_base", "z2", "beta2", "z1f", "z1r", "z0f", "z0r"]


def run(path, stop, start_values):
    t = np.array([0.0, stop])
    table = input_table({"time": t, "v": [V, V], "F_pantograph": [0.0, 0.0]})
    return simulate_fmu(path, start_time=0.0, stop_time=stop, output_interval=H, input=table,
                        start_values=start_values, output=OUTPUTS)


def check_travel(r):
    # x = x0 + ∫v dt with v constant: V·t up to the round-off of summing 1e4 steps of 0.02 m
    # (≲ 1e4·eps·200 m ≈ 4e-10 m); 1e-8 m bounds it.
    np.testing.assert_allclose(r["x"], V * r["time"], rtol=0, atol=1e-8)
    np.testing.assert_array_equal(r["v_travel"], V)


def check_road(r):
    """z0f = road(x + d_head_front), z0r = road(x + d_head_front - (Lf + Lr)) (§5.3), away from
    the instants where a tyre is within 1e-6 m of the step (which side is x's last bit)."""
    front = r["x"] + P["d_head_front"]
    rear = front - (P["Lf"] + P["Lr"])
    for name, at in (("z0f", front), ("z0r", rear)):
        clear = np.abs(at - P["step_x"]) > 1e-6
        np.testing.assert_array_equal(r[name][clear], spec.step_road(at[clear]), err_msg=name)
        assert r[name][-1] == P["step_height"]


def test_step_road_settles(trolleybus_fmu):
    r = run(trolleybus_fmu, 10.0, {"road": 1})
    check_travel(r)
    check_road(r)
    last = r[-1]
    # 0.05 m step; bounce ≈ 1 Hz with ≈ 27 % damping (k2 = 2·2.4e5 N/m, b2 = 2·2e4 N·s/m,
    # m2 = 1.15e4 kg), so 9.7 s after the rear tyre's step the transient has decayed by many
    # orders of magnitude; 1e-3 m is a settling bound that still catches a missing tyre or
    # suspension spring, a wrong sign or a lost step (each leaves the body cm away).
    h = P["step_height"]
    assert last["z2"] == pytest.approx(h, abs=1e-3)
    assert last["z1f"] == pytest.approx(h, abs=1e-3)
    assert last["z1r"] == pytest.approx(h, abs=1e-3)
    assert last["z_base"] == pytest.approx(h, abs=1e-3)
    assert last["beta2"] == pytest.approx(0.0, abs=1e-3 / P["Lf"])  # 1 mm over the wheelbase arm
    # ... and it did move: the body rose through the step (not a frozen state).
    assert r["z2"].max() > 0.9 * h


def test_suspension_off_keeps_body_still(trolleybus_fmu):
    r = run(trolleybus_fmu, 2.0, {"road": 1, "suspension": False})
    check_travel(r)
    # §2 / §5.1: travel only, all displacements held at 0 (exactly), though the road steps.
    for name in ["z_base", "v_base", "z2", "beta2", "z1f", "z1r"]:
        np.testing.assert_array_equal(r[name], 0.0, err_msg=name)
