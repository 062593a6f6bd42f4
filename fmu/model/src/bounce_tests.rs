//! Tests of the bounce model against the thesis's closed forms (E4.2.1A, E4.2.3–E4.2.9,
//! E4.2.11) and of the in-step event location.

use super::*;
use crate::catenary::{contact_from, ContactModel, ContactState, SpanParams};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

fn restitution_params() -> ContactParams {
    ContactParams { model: ContactModel::Restitution, ..ContactParams::default() }
}

#[test]
fn defaults_are_table_3_2_2s_pantograph() {
    let p = BounceParams::default();
    // The head's m4 = 4 kg (E16); k3eq = 3·24000·0.1²/6² = 20 N/m; b3eq = 3·150·0.1²/6² = 0.125.
    assert!(close(p.mass, 4.0, 1e-12) && close(p.k3eq, 20.0, 1e-12));
    assert!(close(p.b3eq, 0.125, 1e-12) && p.k4 == 7000.0 && p.b4 == 30.0);
    // sin θ = (5.5 − 3.5)/6 at H_cw: cos²θ = 8/9.
    assert!(close(p.cos2_theta, 8.0 / 9.0, 1e-12));
    // The table's exact values are what the derivation from Table 3.2.2's pantograph gives (its
    // b3 = 150: the Pantograph's default b3 of E24 acts on the boom behind k4, which the bounce
    // model's head flight does not have).
    let thesis = PantographParams { b3: 150.0, ..PantographParams::default() };
    let derived = BounceParams::of_pantograph(&thesis);
    for (a, b) in [
        (p.mass, derived.mass),
        (p.k3eq, derived.k3eq),
        (p.b3eq, derived.b3eq),
        (p.k4, derived.k4),
        (p.b4, derived.b4),
        (p.cos2_theta, derived.cos2_theta),
        (p.stick_velocity, derived.stick_velocity),
    ] {
        assert!(close(a, b, 1e-12 * b.abs()), "{p:?} vs {derived:?}");
    }
    assert!(p.validate().is_ok());
    let bad = BounceParams { cos2_theta: 1.5, ..p };
    assert_eq!(bad.validate().unwrap_err().message, "bounce_cos2_theta = 1.5: must be <= 1");
    let bad = BounceParams { mass: 0.0, ..p };
    assert_eq!(bad.validate().unwrap_err().message, "bounce_mass = 0: must be finite and > 0");
}

#[test]
fn free_flight_is_e4_2_1a_and_its_parabola() {
    let f = BounceParams::default().flight(88.8);
    let (z0, v0) = (-0.05, 0.3);
    // The closed form solves M·z̈ = F − B·ż − K·z: check the residual by central differences.
    for t in [0.01, 0.1, 0.5, 3.0] {
        let dt = 1e-4;
        let (zm, _) = f.at(z0, v0, t - dt);
        let (z, v) = f.at(z0, v0, t);
        let (zp, _) = f.at(z0, v0, t + dt);
        let acc = (zp - 2.0 * z + zm) / (dt * dt);
        assert!(
            close(acc, f.acceleration(z, v), 1e-5),
            "t = {t}: {acc} vs {}",
            f.acceleration(z, v)
        );
        assert!(close((zp - zm) / (2.0 * dt), v, 1e-7), "t = {t}");
    }
    let (za, va) = f.at(z0, v0, 0.0);
    assert!(close(za, z0, 1e-15) && va == v0, "({za}, {va})");
    // A bounce's flight (0.1 s) is the parabola z0 + v0·t + ½·z̈0·t² plus the K and B terms'
    // third-order share −(K·v0 + B·z̈0)·t³/(6M), to within the fourth order K·|z̈0|·t⁴/(12M).
    let a0 = f.acceleration(z0, v0);
    for t in [0.01, 0.05, 0.1] {
        let parabola = z0 + v0 * t + 0.5 * a0 * t * t;
        let third = -(f.stiffness * v0 + f.damping * a0) * t.powi(3) / (6.0 * f.mass);
        let fourth = f.stiffness * a0.abs() * t.powi(4) / (12.0 * f.mass);
        let (z, _) = f.at(z0, v0, t);
        assert!((z - parabola - third).abs() <= fourth + 1e-15, "t = {t}: {z} vs {parabola}");
        assert!((z - parabola).abs() < 2e-2 * (z - z0).abs(), "t = {t}: a parabola to 2 %");
    }
    // 88.8 N on the 4 kg head: 22.4 m/s² up (E16's sign), with the tiny spring terms.
    assert!(close(a0, (88.8 - f.damping * v0 - f.stiffness * z0) / 4.0, 1e-15));
    assert!(close(a0, 22.4139, 1e-4), "{a0}");
    // Without spring and damper, the exact parabola.
    let p = FreeFlight { mass: 4.0, damping: 0.0, stiffness: 0.0, force: 8.0 };
    assert_eq!(p.at(0.0, 1.0, 2.0), (0.0 + 2.0 + 0.5 * 2.0 * 4.0, 1.0 + 4.0));
}

#[test]
fn contact_duration_and_restitution_are_e4_2_3_to_e4_2_5() {
    let p = BounceParams { oscillator: Oscillator::Thesis, ..BounceParams::default() };
    let kc = 3000.0;
    let i = p.impact(kc, 0.2).unwrap();
    // E4.2.4 by hand: keq = 20·7000/7020, c = 0.125·30/30.125, M = m4 = 4 kg (E16).
    let keq = 20.0 * 7000.0 / 7020.0;
    let c = 0.125 * 30.0 / 30.125;
    let omega_d = (4.0 * (keq + kc) * 4.0 - c * c).sqrt() / 8.0;
    assert!(close(i.omega_d, omega_d, 1e-12), "{} vs {omega_d}", i.omega_d);
    assert!(close(i.omega_d, 27.477, 1e-3), "{}", i.omega_d);
    assert!(close(i.duration, std::f64::consts::PI / omega_d, 1e-12));
    assert!(close(i.duration, 0.114335, 1e-6), "ΔT at a support: {}", i.duration);
    // e = e^(−c·π/(2M·ω_d)): 0.99822; as printed (E16) e^(−b3eq·b4/(2M·ω_d)) = 0.98308.
    assert!(close(i.restitution, (-c * std::f64::consts::PI / (8.0 * omega_d)).exp(), 1e-15));
    assert!(close(i.restitution, 0.998223, 1e-6), "{}", i.restitution);
    assert!(close(p.restitution_as_printed(i.omega_d), 0.983085, 1e-6));
    // E4.2.11: D_c = u₊·ΔT.
    assert!(close(i.d_c, 0.2 * i.duration, 1e-15));
    // Mid-span (1000 N/m): slower.
    assert!(close(p.impact(1000.0, 0.2).unwrap().duration, 0.196740, 1e-6));
    // The thesis's printed mass m3 + m4 = 124 kg: 0.637 s at a support (E16).
    let printed = BounceParams { mass: 124.0, ..p };
    assert!(close(printed.impact(kc, 0.2).unwrap().duration, 0.63659, 1e-5));
    // ω_d > 0 is required: an overdamped contact has no impact.
    let heavy = BounceParams { b3eq: 1e6, b4: 1e6, ..p };
    assert!(heavy.impact(kc, 0.2).is_none());
}

#[test]
fn the_contact_oscillator_ends_with_the_e4_2_9_jump() {
    let p = BounceParams::default();
    for (kc, u) in [(3000.0, 0.2), (1000.0, 0.05), (1750.0, 1.3)] {
        let i = p.impact(kc, u).unwrap();
        assert_eq!(i.deflection(0.0), (0.0, u), "starts at the wire with the approach velocity");
        let (d, rate) = i.deflection(i.duration);
        assert!(close(d, 0.0, 1e-15 * u.max(1.0)), "back at the wire: {d}");
        assert!(close(rate, rebound(u, i.restitution), 1e-12), "{rate} vs −e·u₊");
        // It is the impact oscillator: δ'' = −ω_n²·δ − 2σ·δ' with ω_n² = ω_d² + σ².
        let w2 = i.omega_d * i.omega_d + i.sigma * i.sigma;
        let (tau, dt) = (0.3 * i.duration, 1e-5);
        let (dm, _) = i.deflection(tau - dt);
        let (d0, r0) = i.deflection(tau);
        let (dp, _) = i.deflection(tau + dt);
        let acc = (dp - 2.0 * d0 + dm) / (dt * dt);
        assert!(close(acc, -w2 * d0 - 2.0 * i.sigma * r0, 1e-6 * w2 * u), "{acc}");
    }
}

#[test]
fn v_nv_is_e4_2_7_with_e4_2_8() {
    // tan θn = −1/Zc' (E4.2.8), V_nv = v·tan θn/(1 + tan²θn) (E4.2.7).
    for slope in [-0.013965, 0.005, 0.3, -1.0] {
        let tan = -1.0 / slope;
        let printed = 20.0 * tan / (1.0 + tan * tan);
        assert!(close(v_nv(20.0, slope), printed, 1e-12), "slope {slope}");
    }
    assert_eq!(v_nv(20.0, 0.0), 0.0);
    // Small slopes: the wire point's vertical speed with the opposite sign, −v·Zc'.
    assert!(close(v_nv(20.0, -0.013965), 0.2793, 1e-4));
}

/// A head flying exactly by E4.2.1A from (z0, v0) at t = 0 and x0, stepped through the
/// automaton with communication step `h`: the time of the first impact (from the contact
/// clock) and the clock's end.
fn first_impact(h: f64) -> (f64, f64, BounceState) {
    let line = Line::uniform(SpanParams::default()).unwrap();
    let contact = restitution_params();
    let params = BounceParams::default();
    let (x0, v, f_static) = (14.0, 20.0, 88.9);
    let w0 = line.wire_at(x0);
    let z0 = w0.zc - f_static / w0.kc - 2e-3; // 2 mm below the wire
    let flight = params.flight(f_static);
    let mut state = BounceState { phase: Phase::Flight, ..BounceState::default() };
    let steps = (0.2 / h).round() as usize;
    let mut t_impact = None;
    for n in 0..steps {
        let t = n as f64 * h;
        let (z, vz) = flight.at(z0, 0.05, t);
        let inputs = ContactInputs { x: x0 + v * t, v, z_head: z, v_head: vz, f_static };
        let law = contact_from(&line.wire_at(inputs.x), &contact, &inputs, &ContactState::WIRED);
        let out = advance(&mut state, law, &line, &contact, &params, &inputs, h);
        if let Phase::Contact { clock, .. } = state.phase {
            assert!(out.contact && out.gap == 0.0);
            if t_impact.is_none() {
                t_impact = Some(t + h - clock);
            }
        } else if t_impact.is_none() {
            assert!(!out.contact && out.f_applied == 0.0, "flight: no force");
        }
    }
    let t_impact = t_impact.expect("the head reaches the wire");
    // Independently: bisection of the gap on the exact flight.
    let gap = |t: f64| {
        let w = line.wire_at(x0 + v * t);
        w.zc - f_static / w.kc - flight.at(z0, 0.05, t).0
    };
    let (mut lo, mut hi) = (0.0, 0.2);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if gap(mid) < 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    (t_impact, hi, state)
}

#[test]
fn an_impact_inside_a_step_is_located_independently_of_the_step() {
    let (coarse, exact, state) = first_impact(1e-3);
    let (fine, _, _) = first_impact(1e-4);
    // 2 mm at 0.05 m/s plus 22 m/s², the wire coming down towards mid-span: ≈ 10 ms.
    assert!(coarse > 0.005 && coarse < 0.05, "{coarse}");
    assert!(((coarse / 1e-4).fract() - 0.5).abs() < 0.49, "off the fine grid: {coarse}");
    assert!(close(coarse, fine, 1e-9), "h = 1 ms: {coarse}, h = 0.1 ms: {fine}");
    assert!(close(coarse, exact, 1e-9), "{coarse} vs the exact root {exact}");
    assert_eq!(state.impacts, 1);
    let impact = state.last_impact.unwrap();
    assert!(impact.u_plus > 0.05, "approach velocity (ż4 + V_nv)₊ = {}", impact.u_plus);
}

#[test]
fn a_contact_lasts_pi_over_omega_d_whatever_the_step() {
    // The head is stepped through the contact at the wire's own deflected point; the clock
    // ends the contact ΔT after the impact, located to the root tolerance.
    for h in [1e-3_f64, 1e-4] {
        let line = Line::uniform(SpanParams::default()).unwrap();
        let contact = restitution_params();
        let params = BounceParams::default();
        let (x0, v, f_static) = (14.0, 20.0, 88.9);
        let w0 = line.wire_at(x0);
        let z0 = w0.zc - f_static / w0.kc - 2e-3;
        let flight = params.flight(f_static);
        let mut state = BounceState { phase: Phase::Flight, ..BounceState::default() };
        let (mut t_impact, mut t_end, mut impact) = (None, None, None);
        let mut head = (z0, 0.05);
        let steps = (2.0 / h).round() as usize;
        for n in 0..steps {
            let t = n as f64 * h;
            let inputs =
                ContactInputs { x: x0 + v * t, v, z_head: head.0, v_head: head.1, f_static };
            let law =
                contact_from(&line.wire_at(inputs.x), &contact, &inputs, &ContactState::WIRED);
            let before = state.phase;
            advance(&mut state, law, &line, &contact, &params, &inputs, h);
            match (before, state.phase) {
                (Phase::Flight, Phase::Contact { clock, impact: i }) => {
                    t_impact = Some(t + h - clock);
                    impact = Some(i);
                }
                (Phase::Contact { impact: i, clock }, Phase::Flight | Phase::Sliding) => {
                    t_end = Some(t + (i.duration - clock));
                    break;
                }
                _ => {}
            }
            // The test's head: E4.2.1A in flight; in contact it rides the deflected wire.
            head = match state.phase {
                Phase::Contact { impact: i, clock } => {
                    let w = line.wire_at(x0 + v * (t + h));
                    let (d, r) = i.deflection(clock);
                    (w.zc - f_static / w.kc + d, v * w.slope + r)
                }
                _ => flight.at(head.0, head.1, h),
            };
        }
        let (t0, t1, i) = (t_impact.unwrap(), t_end.unwrap(), impact.unwrap());
        assert!(close(t1 - t0, i.duration, 1e-9), "h = {h}: {} vs ΔT = {}", t1 - t0, i.duration);
        assert!(close(i.duration, std::f64::consts::PI / i.omega_d, 1e-15));
    }
}

#[test]
fn a_slow_approach_sticks_and_an_absent_wire_resets() {
    let line = Line::parse(r#"[{"spans": 1}, {"gap": 10}]"#, SpanParams::default()).unwrap();
    let contact = restitution_params();
    let params = BounceParams::default();
    let w = line.wire_at(15.0);
    let f_static = 89.0;
    // 1 µm below the wire at 5 mm/s, i.e. below stick_velocity: it sticks.
    let inputs = ContactInputs {
        x: 15.0,
        v: 0.0,
        z_head: w.zc - f_static / w.kc - 1e-6,
        v_head: 0.005,
        f_static,
    };
    let mut state = BounceState { phase: Phase::Flight, ..BounceState::default() };
    let law = contact_from(&w, &contact, &inputs, &ContactState::WIRED);
    let out = advance(&mut state, law, &line, &contact, &params, &inputs, 1e-3);
    assert_eq!(state.phase, Phase::Sliding);
    assert_eq!((state.impacts, state.last_impact), (1, None));
    assert!(out.contact && out.f_applied > 0.0, "the §3.3 law at the step's end: {out:?}");
    // In the gap the law's outputs pass unchanged and the automaton restarts sliding.
    state.phase = Phase::Flight;
    let gap_inputs = ContactInputs { x: 35.0, ..inputs };
    let law = contact_from(&line.wire_at(35.0), &contact, &gap_inputs, &ContactState::WIRED);
    let out = advance(&mut state, law, &line, &contact, &params, &gap_inputs, 1e-3);
    assert_eq!(out, law);
    assert_eq!(state.phase, Phase::Sliding);
}

#[test]
fn sliding_is_the_hybrid_law_and_leaving_the_wire_starts_a_flight() {
    let line = Line::uniform(SpanParams::default()).unwrap();
    let contact = restitution_params();
    let hybrid = ContactParams::default();
    let params = BounceParams::default();
    let w = line.wire_at(15.0);
    let pressing =
        ContactInputs { x: 15.0, v: 20.0, z_head: w.zc + 1e-3, v_head: 0.1, f_static: 89.0 };
    let mut state = BounceState::default();
    let law = contact_from(&w, &contact, &pressing, &ContactState::WIRED);
    let out = advance(&mut state, law, &line, &contact, &params, &pressing, 1e-3);
    assert_eq!(out, contact_from(&w, &hybrid, &pressing, &ContactState::WIRED));
    assert_eq!(state.phase, Phase::Sliding);
    // 5 mm below the wire, falling: a flight with no force and the gap of Table 4.4.1.
    let below = ContactInputs { z_head: w.zc - 89.0 / w.kc - 5e-3, v_head: -0.1, ..pressing };
    let law = contact_from(&w, &contact, &below, &ContactState::WIRED);
    let out = advance(&mut state, law, &line, &contact, &params, &below, 1e-3);
    assert_eq!(state.phase, Phase::Flight);
    assert_eq!((out.f_applied, out.f_contact, out.contact), (0.0, 0.0, false));
    assert!(out.gap > 5e-3 && out.gap < 5.2e-3 && out.risk == 2, "{out:?}");
}

#[test]
fn the_state_round_trips() {
    let (_, _, state) = first_impact(1e-3);
    let bytes = serde_json::to_string(&state).unwrap();
    let back: BounceState = serde_json::from_str(&bytes).unwrap();
    assert_eq!(back.phase.code(), state.phase.code());
    assert_eq!(back.impacts, state.impacts);
}

/// `bounce_oscillator` = 1 (E20): the head's own oscillator, m4 on k4 + Kc with b4, integrated
/// here by small explicit steps from the impact (at the wire, moving in at u₊) to its return:
/// the first zero of the deflection is ΔT and the velocity there is −e·u₊, the closed forms'.
#[test]
fn the_heads_own_oscillator_sets_the_contact_time() {
    let p = BounceParams::default();
    assert_eq!(p.oscillator, Oscillator::Head, "the default (E20)");
    for (kc, want) in [(3000.0, 0.063_01), (1000.0, 0.070_48)] {
        let i = p.impact(kc, 0.2).unwrap();
        assert!(close(i.duration, want, 1e-4), "Kc = {kc}: ΔT = {}", i.duration);
        // Semi-implicit Euler at 1e-7 s: x'' = −((k4 + Kc)·x + b4·x')/m4.
        let (k, b, m, dt) = (p.k4 + kc, p.b4, p.mass, 1e-7);
        let (mut x, mut v, mut t) = (0.0f64, 0.2f64, 0.0);
        while x >= 0.0 {
            v -= (k * x + b * v) / m * dt;
            x += v * dt;
            t += dt;
        }
        assert!(close(t, i.duration, 2e-6), "return after {t} s, closed form {}", i.duration);
        assert!(close(v, -i.restitution * 0.2, 1e-5), "{v} vs −e·u₊ = {}", -i.restitution * 0.2);
    }
    // The thesis's formula pairs the head with the whole pantograph's ≈ 20 N/m: twice as long.
    let thesis = BounceParams { oscillator: Oscillator::Thesis, ..p };
    assert!(
        thesis.impact(3000.0, 0.2).unwrap().duration
            > 1.8 * p.impact(3000.0, 0.2).unwrap().duration
    );
    assert_eq!(
        Oscillator::from_integer(2).unwrap_err().message,
        "bounce_oscillator = 2: must be 0 (thesis E4.2.4, keq + Kc) or 1 (the head's own, k4 + Kc)"
    );
}
