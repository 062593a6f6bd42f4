//! A taut string discretized by linear finite elements with lumped masses, on point springs and
//! dashpots, integrated by the leapfrog (symplectic Euler, velocities at half steps).
//!
//! Why this discretization: a lumped-mass linear element string is the classical central
//! difference of the wave equation, second order in space and time, and exact at the nodes for
//! point loads applied at nodes; its stiffness matrix is tridiagonal, so a step costs a few
//! flops per node and a static solve is one Thomas sweep. Its frequencies are
//! ω_n = (2c/dx)·sin(nπ·dx/(2L)): 0.07 % low for n = 5 with dx = L/120, within the 0.5 % the
//! spec asks for far beyond the modes a pantograph excites.
//!
//! Displacements `u` are measured from the static shape of the wire under its own weight (the
//! sag of model.md §3.1); the string is linear, so gravity does not enter here.

use serde::{Deserialize, Serialize};

use super::support::Rayleigh;

/// Nodes and elements of a string along x.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Mesh {
    /// Node positions along the line (m), increasing.
    pub x: Vec<f64>,
    /// Lumped node masses (kg).
    pub mass: Vec<f64>,
    /// Spring to ground at each node (N/m): the elastic supports.
    pub ground: Vec<f64>,
    /// Dashpot to ground at each node (N·s/m), not part of the Rayleigh damping: the absorbing
    /// ends of a window.
    pub dashpot: Vec<f64>,
    /// Nodes held at u = 0: anchors where the wire ends.
    pub fixed: Vec<bool>,
    /// Stiffness T/dx of the element from node i to node i+1 (N/m); 0 across a wire-free gap.
    pub link: Vec<f64>,
}

impl Mesh {
    pub fn len(&self) -> usize {
        self.x.len()
    }

    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Appends a node at `x` (the first one, or the far end of a new element or gap).
    fn push_node(&mut self, x: f64) {
        self.x.push(x);
        self.mass.push(0.0);
        self.ground.push(0.0);
        self.dashpot.push(0.0);
        self.fixed.push(false);
    }

    /// Starts the mesh at `x` if it is empty.
    pub fn start(&mut self, x: f64) {
        if self.is_empty() {
            self.push_node(x);
        }
    }

    /// Appends `n` ≥ 1 equal elements of string up to `x_end`, at tension `tension` (N) and mass
    /// `rho` (kg/m); `stiffen(x_mid)` multiplies the tension of the element centred at x_mid
    /// (rigid hardware). The mesh must have been started.
    pub fn push_string(
        &mut self,
        x_end: f64,
        n: usize,
        tension: f64,
        rho: f64,
        stiffen: impl Fn(f64) -> f64,
    ) {
        let x0 = *self.x.last().expect("push_string on an empty mesh");
        let dx = (x_end - x0) / n as f64;
        for i in 0..n {
            let a = x0 + i as f64 * dx;
            let b = if i + 1 == n { x_end } else { a + dx };
            let last = self.len() - 1;
            self.mass[last] += 0.5 * rho * (b - a);
            self.push_node(b);
            self.mass[last + 1] += 0.5 * rho * (b - a);
            self.link.push(tension * stiffen(0.5 * (a + b)) / (b - a));
        }
    }

    /// Appends a wire-free stretch to `x_end`: the wire ends at anchors on both sides.
    pub fn push_gap(&mut self, x_end: f64) {
        let last = self.len() - 1;
        self.fixed[last] = true;
        self.push_node(x_end);
        self.fixed[last + 1] = true;
        // Anchors carry no wire mass on the gap side; a tiny mass keeps every division defined.
        self.mass[last + 1] = f64::MIN_POSITIVE.max(self.mass[last + 1]);
        self.link.push(0.0);
    }

    /// (K·u)_i: the elastic force the string and the springs exert at node i, with sign reversed.
    #[inline]
    fn stiffness_times(&self, u: &[f64], i: usize) -> f64 {
        let mut f = self.ground[i] * u[i];
        if i > 0 {
            f += self.link[i - 1] * (u[i] - u[i - 1]);
        }
        if i + 1 < u.len() {
            f += self.link[i] * (u[i] - u[i + 1]);
        }
        f
    }

    /// The element [i, i+1] that holds `x` and the weight ξ of node i+1 (linear shape functions);
    /// `None` outside the mesh.
    pub fn locate(&self, x: f64) -> Option<(usize, f64)> {
        let n = self.len();
        if n < 2 || !(x >= self.x[0] && x <= self.x[n - 1]) {
            return None;
        }
        let i = (self.x.partition_point(|&xi| xi <= x)).clamp(1, n - 1) - 1;
        let xi = (x - self.x[i]) / (self.x[i + 1] - self.x[i]);
        Some((i, xi.clamp(0.0, 1.0)))
    }

    /// The largest leapfrog step that is stable with an extra spring `k_extra` and dashpot
    /// `c_extra` at any node (the contact), times 0.9. Per node, ω² from Gershgorin's bound and
    /// γ the damping rate; the scheme is stable for ω²dt² + 2γdt ≤ 4.
    pub fn stable_step(&self, damping: &Rayleigh, k_extra: f64, c_extra: f64) -> f64 {
        let mut dt = f64::INFINITY;
        for i in 0..self.len() {
            if self.fixed[i] {
                continue;
            }
            let mut k = self.ground[i] + k_extra;
            if i > 0 {
                k += 2.0 * self.link[i - 1];
            }
            if i < self.link.len() {
                k += 2.0 * self.link[i];
            }
            let w2 = k / self.mass[i];
            let gamma =
                damping.alpha + damping.beta * w2 + (self.dashpot[i] + c_extra) / self.mass[i];
            let limit = (-gamma + (gamma * gamma + 4.0 * w2).sqrt()) / w2;
            dt = dt.min(limit);
        }
        0.9 * dt
    }
}

/// The motion of a string: displacements at the step and velocities half a step earlier.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Motion {
    /// u_n (m), upward from the static shape.
    pub u: Vec<f64>,
    /// v_{n−1/2} (m/s).
    pub v: Vec<f64>,
}

impl Motion {
    pub fn at_rest(n: usize) -> Motion {
        Motion { u: vec![0.0; n], v: vec![0.0; n] }
    }

    /// u at `x` by linear interpolation; 0 outside the mesh.
    pub fn displacement_at(&self, mesh: &Mesh, x: f64) -> f64 {
        mesh.locate(x).map_or(0.0, |(i, xi)| (1.0 - xi) * self.u[i] + xi * self.u[i + 1])
    }

    /// v at `x` by linear interpolation; 0 outside the mesh.
    pub fn velocity_at(&self, mesh: &Mesh, x: f64) -> f64 {
        mesh.locate(x).map_or(0.0, |(i, xi)| (1.0 - xi) * self.v[i] + xi * self.v[i + 1])
    }

    /// Node i's net force: `load` minus the elastic, Rayleigh and dashpot forces.
    #[inline]
    fn net_force(&self, mesh: &Mesh, damping: &Rayleigh, load: f64, i: usize) -> f64 {
        load - mesh.stiffness_times(&self.u, i)
            - damping.alpha * mesh.mass[i] * self.v[i]
            - damping.beta * mesh.stiffness_times(&self.v, i)
            - mesh.dashpot[i] * self.v[i]
    }

    /// One leapfrog step of `dt` under the nodal forces `loads` (N, one per node):
    /// v_{n+1/2} = v_{n−1/2} + dt·M⁻¹·(f − K·u_n − C·v_{n−1/2}), u_{n+1} = u_n + dt·v_{n+1/2}.
    /// Damping is taken at v_{n−1/2}: first order in the damping, exact without it.
    pub fn step(&mut self, mesh: &Mesh, damping: &Rayleigh, loads: &[f64], dt: f64) {
        let n = self.u.len();
        // The new velocities need the old ones of the neighbours (β·K·v): compute all first.
        let mut dv = vec![0.0; n];
        for (i, d) in dv.iter_mut().enumerate() {
            if !mesh.fixed[i] {
                *d = dt * self.net_force(mesh, damping, loads[i], i) / mesh.mass[i];
            }
        }
        for ((u, v), d) in self.u.iter_mut().zip(self.v.iter_mut()).zip(&dv) {
            *v += d;
            *u += dt * *v;
        }
    }

    /// The velocities at the step, v_n ≈ v_{n−1/2} + (dt/2)·a_n, for the energy.
    pub fn velocities_at_step(
        &self,
        mesh: &Mesh,
        damping: &Rayleigh,
        loads: &[f64],
        dt: f64,
    ) -> Vec<f64> {
        (0..self.u.len())
            .map(|i| {
                if mesh.fixed[i] {
                    0.0
                } else {
                    self.v[i] + 0.5 * dt * self.net_force(mesh, damping, loads[i], i) / mesh.mass[i]
                }
            })
            .collect()
    }

    /// Kinetic energy with velocities `v` plus the strain energy of the string and the springs (J).
    pub fn energy(&self, mesh: &Mesh, v: &[f64]) -> f64 {
        let kinetic: f64 = mesh.mass.iter().zip(v).map(|(m, v)| 0.5 * m * v * v).sum();
        let springs: f64 = mesh.ground.iter().zip(&self.u).map(|(k, u)| 0.5 * k * u * u).sum();
        let string: f64 = mesh
            .link
            .iter()
            .enumerate()
            .map(|(i, k)| 0.5 * k * (self.u[i + 1] - self.u[i]).powi(2))
            .sum();
        kinetic + springs + string
    }
}

/// Adds a point force `f` at `x` to the nodal loads by the linear shape functions; nothing
/// outside the mesh.
pub fn add_point_load(mesh: &Mesh, loads: &mut [f64], x: f64, f: f64) {
    if let Some((i, xi)) = mesh.locate(x) {
        loads[i] += (1.0 - xi) * f;
        loads[i + 1] += xi * f;
    }
}

/// The static displacement K⁻¹·f (fixed nodes held at 0), by one Thomas sweep of the
/// tridiagonal stiffness. The mesh must be held (springs or anchors) so that K is regular.
pub fn static_displacement(mesh: &Mesh, loads: &[f64]) -> Vec<f64> {
    let n = mesh.len();
    // Row i: lower·u[i−1] + diag·u[i] + upper·u[i+1] = rhs.
    let row = |i: usize| -> (f64, f64, f64, f64) {
        if mesh.fixed[i] {
            return (0.0, 1.0, 0.0, 0.0);
        }
        let left = if i > 0 { mesh.link[i - 1] } else { 0.0 };
        let right = if i + 1 < n { mesh.link[i] } else { 0.0 };
        (-left, mesh.ground[i] + left + right, -right, loads[i])
    };
    let mut c = vec![0.0; n];
    let mut d = vec![0.0; n];
    for i in 0..n {
        let (a, b, up, r) = row(i);
        let (c_prev, d_prev) = if i > 0 { (c[i - 1], d[i - 1]) } else { (0.0, 0.0) };
        let denominator = b - a * c_prev;
        c[i] = up / denominator;
        d[i] = (r - a * d_prev) / denominator;
    }
    let mut u = vec![0.0; n];
    for i in (0..n).rev() {
        u[i] = d[i] - if i + 1 < n { c[i] * u[i + 1] } else { 0.0 };
    }
    u
}
