//! The string against closed forms we did not write: statics of a string, its natural
//! frequencies, the speed of a pulse, the classical modal series of a moving load, and energy.

use std::f64::consts::PI;

use super::string::{add_point_load, static_displacement, Mesh, Motion};
use super::support::{compliance, Rayleigh};

const T: f64 = 1.0e4;
const RHO: f64 = 0.95;
const L: f64 = 30.0;

fn wave_speed() -> f64 {
    (T / RHO).sqrt()
}

/// One span [0, L] of `n` elements; ends fixed, or on springs `k_end`.
fn span(n: usize, k_end: Option<f64>) -> Mesh {
    let mut m = Mesh::default();
    m.start(0.0);
    m.push_string(L, n, T, RHO, |_| 1.0);
    let last = m.len() - 1;
    match k_end {
        None => {
            m.fixed[0] = true;
            m.fixed[last] = true;
        }
        Some(k) => {
            m.ground[0] = k;
            m.ground[last] = k;
        }
    }
    m
}

fn point_load(mesh: &Mesh, x: f64, f: f64) -> Vec<f64> {
    let mut loads = vec![0.0; mesh.len()];
    add_point_load(mesh, &mut loads, x, f);
    loads
}

#[test]
fn static_deflection_between_rigid_supports_is_f_a_l_minus_a_over_t_l() {
    let mesh = span(120, None);
    let f = 150.0;
    for a in [7.5, 12.25, 15.0, 22.0] {
        let u = static_displacement(&mesh, &point_load(&mesh, a, f));
        let w = Motion { v: vec![0.0; u.len()], u }.displacement_at(&mesh, a);
        let exact = f * a * (L - a) / (T * L);
        assert!((w - exact).abs() < 1e-12, "a = {a}: {w} vs {exact}");
    }
}

#[test]
fn static_deflection_on_elastic_end_supports() {
    // Superposition: the span on rigid supports (reactions R0 = F(L−a)/L, RL = F·a/L, the
    // deflection F·a(L−a)/(TL)), plus the reactions applied to the straight string on its
    // springs: k·(u0 + uL) = F, (k + 2T/L)·(u0 − uL) = R0 − RL.
    let k = 2000.0;
    let mesh = span(120, Some(k));
    let f = 150.0;
    for a in [5.0, 15.0, 26.5] {
        let u = static_displacement(&mesh, &point_load(&mesh, a, f));
        let w = Motion { v: vec![0.0; u.len()], u: u.clone() }.displacement_at(&mesh, a);
        let (r0, rl) = (f * (L - a) / L, f * a / L);
        let (sum, diff) = (f / k, (r0 - rl) / (k + 2.0 * T / L));
        let (u0, ul) = (0.5 * (sum + diff), 0.5 * (sum - diff));
        let exact = (1.0 - a / L) * u0 + (a / L) * ul + f * a * (L - a) / (T * L);
        let (e0, el) = ((u[0] - u0).abs(), (u[u.len() - 1] - ul).abs());
        assert!(e0 < 1e-9 * u0 && el < 1e-9 * ul, "support displacements off by {e0}, {el}");
        assert!((w - exact).abs() < 1e-12, "a = {a}: {w} vs {exact}");
    }
}

#[test]
fn a_long_line_on_springs_has_the_closed_form_stiffness_everywhere() {
    // 15 spans, springs k_s at every support, fixed far ends: the middle span sees the periodic
    // line of support::compliance up to r^7 ≈ 1e-7.
    let k_s = 2406.5;
    let mut mesh = Mesh::default();
    mesh.start(0.0);
    for j in 1..=15 {
        mesh.push_string(j as f64 * L, 60, T, RHO, |_| 1.0);
        let last = mesh.len() - 1;
        mesh.ground[last] = k_s;
    }
    let last = mesh.len() - 1;
    mesh.fixed[0] = true;
    mesh.fixed[last] = true;
    for xi in [0.0, 0.25, 0.5, 0.8] {
        let x = 7.0 * L + xi * L;
        let u = static_displacement(&mesh, &point_load(&mesh, x, 1.0));
        let w = Motion { v: vec![0.0; u.len()], u }.displacement_at(&mesh, x);
        let c = compliance(L / T, k_s, xi);
        assert!((w - c).abs() < 1e-6 * c, "ξ = {xi}: {w} vs {c}");
    }
}

/// Times at which `signal` crosses zero upward, linearly interpolated.
fn upward_crossings(signal: &[(f64, f64)]) -> Vec<f64> {
    signal
        .windows(2)
        .filter(|p| p[0].1 < 0.0 && p[1].1 >= 0.0)
        .map(|p| p[0].0 + (p[1].0 - p[0].0) * (-p[0].1) / (p[1].1 - p[0].1))
        .collect()
}

#[test]
fn natural_frequencies_of_a_span_are_n_c_over_2l() {
    let mesh = span(120, None);
    let none = Rayleigh::default();
    let dt = mesh.stable_step(&none, 0.0, 0.0);
    let loads = vec![0.0; mesh.len()];
    for n in 1..=5 {
        let exact = n as f64 * wave_speed() / (2.0 * L);
        let mut m = Motion::at_rest(mesh.len());
        for (i, &x) in mesh.x.iter().enumerate() {
            m.u[i] = -(n as f64 * PI * x / L).sin() * 1e-3;
        }
        // From rest: v_{−1/2} = −(dt/2)·a_0.
        let v0 = m.velocities_at_step(&mesh, &none, &loads, -dt);
        m.v = v0;
        let probe = L / (2.0 * n as f64);
        let mut trace = Vec::new();
        let steps = (12.0 / exact / dt) as usize;
        for k in 0..steps {
            trace.push((k as f64 * dt, m.displacement_at(&mesh, probe)));
            m.step(&mesh, &none, &loads, dt);
        }
        let crossings = upward_crossings(&trace);
        let periods = crossings.len() - 1;
        let f = periods as f64 / (crossings[periods] - crossings[0]);
        assert!((f / exact - 1.0).abs() < 0.005, "n = {n}: {f} Hz vs {exact} Hz");
    }
}

#[test]
fn a_pulse_travels_at_the_square_root_of_t_over_rho() {
    let mut mesh = Mesh::default();
    mesh.start(0.0);
    mesh.push_string(300.0, 3000, T, RHO, |_| 1.0);
    let last = mesh.len() - 1;
    mesh.fixed[0] = true;
    mesh.fixed[last] = true;
    let c = wave_speed();
    let none = Rayleigh::default();
    let dt = mesh.stable_step(&none, 0.0, 0.0);
    // A right-going Gaussian: u = g(x − ct), so u̇ = −c·g'.
    let (x0, sigma) = (60.0, 1.5);
    let g = |x: f64| (-((x - x0) / sigma).powi(2) / 2.0).exp() * 1e-2;
    let dg = |x: f64| -(x - x0) / (sigma * sigma) * g(x);
    let mut m = Motion::at_rest(mesh.len());
    for (i, &x) in mesh.x.iter().enumerate() {
        m.u[i] = g(x);
        // v at −dt/2 of the travelling wave.
        m.v[i] = -c * dg(x + 0.5 * c * dt);
    }
    let loads = vec![0.0; mesh.len()];
    let steps = (1.5 / dt).round() as usize;
    for _ in 0..steps {
        m.step(&mesh, &none, &loads, dt);
    }
    let t = steps as f64 * dt;
    // The peak by a parabola through the largest node and its neighbours.
    let (k, _) =
        m.u.iter().enumerate().fold((0, f64::MIN), |b, (i, &u)| if u > b.1 { (i, u) } else { b });
    let (a, b, cc) = (m.u[k - 1], m.u[k], m.u[k + 1]);
    let peak = mesh.x[k] + 0.5 * (a - cc) / (a - 2.0 * b + cc) * (mesh.x[k + 1] - mesh.x[k]);
    let speed = (peak - x0) / t;
    assert!((speed / c - 1.0).abs() < 0.002, "pulse speed {speed} m/s vs c = {c} m/s");
}

/// The classical solution of a string fixed at 0 and L under a force P entering at t = 0 with
/// speed v: q̈_n + ω_n²·q_n = (2P/(ρL))·sin(Ω_n t), Ω_n = nπv/L, from rest, summed at x.
fn modal_series(p: f64, v: f64, t: f64, x: f64, terms: usize) -> f64 {
    let c = wave_speed();
    (1..=terms)
        .map(|n| {
            let k = n as f64 * PI / L;
            let (w, big_w) = (k * c, k * v);
            let q = 2.0 * p / (RHO * L) / (w * w - big_w * big_w)
                * ((big_w * t).sin() - big_w / w * (w * t).sin());
            q * (k * x).sin()
        })
        .sum()
}

#[test]
fn a_moving_constant_force_matches_the_modal_series() {
    let mesh = span(600, None);
    let none = Rayleigh::default();
    let dt = mesh.stable_step(&none, 0.0, 0.0);
    let p = 120.0;
    for v in [20.0, 0.5 * wave_speed()] {
        let mut m = Motion::at_rest(mesh.len());
        let mut loads = vec![0.0; mesh.len()];
        let (mut worst, mut largest) = (0.0f64, 0.0f64);
        let steps = (L / v / dt) as usize;
        for k in 0..steps {
            let t = k as f64 * dt;
            let x = v * t;
            if k % 20 == 0 && t > 0.0 {
                let fe = m.displacement_at(&mesh, x);
                let exact = modal_series(p, v, t, x, 3000);
                worst = worst.max((fe - exact).abs());
                largest = largest.max(exact.abs());
            }
            loads.iter_mut().for_each(|l| *l = 0.0);
            // The force at mid-step, where the leapfrog's velocity update sits.
            add_point_load(&mesh, &mut loads, x, p);
            m.step(&mesh, &none, &loads, dt);
        }
        assert!(largest > 0.9 * p * L / (4.0 * T) * 0.5, "v = {v}: {largest}");
        assert!(worst < 0.01 * largest, "v = {v}: error {worst} m of {largest} m");
    }
}

#[test]
fn without_damping_the_energy_is_conserved_to_second_order() {
    // Two spans on springs, a spring in the middle, started from a lopsided shape.
    let mut mesh = Mesh::default();
    mesh.start(0.0);
    mesh.push_string(L, 60, T, RHO, |_| 1.0);
    let mid = mesh.len() - 1;
    mesh.push_string(2.0 * L, 60, T, RHO, |_| 1.0);
    let last = mesh.len() - 1;
    mesh.ground[0] = 2400.0;
    mesh.ground[mid] = 2400.0;
    mesh.ground[last] = 2400.0;
    let none = Rayleigh::default();
    let loads = vec![0.0; mesh.len()];
    let drift = |dt: f64| {
        let mut m = Motion::at_rest(mesh.len());
        for (i, &x) in mesh.x.iter().enumerate() {
            m.u[i] = 0.01 * (-((x - 20.0) / 3.0).powi(2)).exp();
        }
        m.v = m.velocities_at_step(&mesh, &none, &loads, -dt);
        let e0 = m.energy(&mesh, &m.velocities_at_step(&mesh, &none, &loads, dt));
        let mut worst = 0.0f64;
        for _ in 0..(2.0 / dt) as usize {
            m.step(&mesh, &none, &loads, dt);
            let e = m.energy(&mesh, &m.velocities_at_step(&mesh, &none, &loads, dt));
            worst = worst.max((e / e0 - 1.0).abs());
        }
        worst
    };
    let dt = mesh.stable_step(&none, 0.0, 0.0) / 2.0;
    let (coarse, fine) = (drift(dt), drift(dt / 2.0));
    assert!(coarse < 0.02, "{coarse}");
    let order = (coarse / fine).log2();
    assert!((order - 2.0).abs() < 0.3, "energy error {coarse} then {fine}: order {order}");
}

#[test]
fn rayleigh_damping_gives_the_fitted_ratio_in_free_decay() {
    let mesh = span(120, None);
    let f1 = wave_speed() / (2.0 * L);
    let damping = Rayleigh::fit(0.02, 2.0 * PI * f1, 2.0 * PI * 10.0 * f1);
    let dt = mesh.stable_step(&damping, 0.0, 0.0);
    let loads = vec![0.0; mesh.len()];
    let mut m = Motion::at_rest(mesh.len());
    for (i, &x) in mesh.x.iter().enumerate() {
        m.u[i] = (PI * x / L).sin() * 1e-2;
    }
    let mut peaks = Vec::new();
    let mut previous = (0.0, 0.0);
    for _ in 0..(10.0 / f1 / dt) as usize {
        let u = m.displacement_at(&mesh, L / 2.0);
        if previous.1 > previous.0 && previous.1 > u {
            peaks.push(previous.1);
        }
        previous = (previous.1, u);
        m.step(&mesh, &damping, &loads, dt);
    }
    // Logarithmic decrement over the recorded cycles: δ = 2πζ/√(1 − ζ²).
    let cycles = (peaks.len() - 1) as f64;
    let delta = (peaks[0] / peaks[peaks.len() - 1]).ln() / cycles;
    let zeta = delta / (4.0 * PI * PI + delta * delta).sqrt();
    assert!((zeta / 0.02 - 1.0).abs() < 0.02, "ζ = {zeta}");
}
