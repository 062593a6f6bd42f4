//! Road profiles under the tyres of the half trolleybus (docs/model.md §5.3, erratum E11).
//!
//! A [`Road`] is a pure function of the distance along the road: its height (m, upward) and its
//! slope d height/dx (unit 1). The vehicle turns the slope into the tyre input rate
//! ż0 = v·road'(x) (§5.3). Four profiles:
//!
//! - smooth: 0 everywhere;
//! - step: `step_height` from `step_x` on; the slope is 0 everywhere, also across the step, so
//!   the tyre spring alone takes the jump (§5.3);
//! - bumps: trapezoids (ramp, plateau, ramp in three equal parts) every `bump_spacing` from
//!   `bump_x` on, the assumed shape of Fig. 3.3.4 (E11);
//! - random: an ISO 8608 profile synthesized as a sum of 200 cosines (E11 replaces the thesis's
//!   unreadable "gain 0.45"); the cosines are computed once, at construction.

use serde::{Deserialize, Serialize};

use crate::error::{ModelError, Num};
use crate::param_table::{Param, ParamDefault, ParamField, ParamType};
use crate::params::Lookup;

/// Number of cosines of the random road (§5.3).
pub const RANDOM_WAVES: usize = 200;
/// Lowest spatial frequency of the random road, cycles/m (§5.3).
pub const N_MIN: f64 = 0.011;
/// Highest spatial frequency of the random road, cycles/m (§5.3).
pub const N_MAX: f64 = 2.83;
/// Reference spatial frequency of ISO 8608, cycles/m (§5.3).
pub const N0: f64 = 0.1;

/// Which profile the road has; the Integer parameter `road` of §5.3.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum RoadKind {
    #[default]
    Smooth = 0,
    Step = 1,
    Bumps = 2,
    Random = 3,
}

impl RoadKind {
    /// The profile for the Integer parameter `road`; anything but 0..=3 is an error naming it.
    pub fn from_i32(value: i32) -> Result<RoadKind, ModelError> {
        match value {
            0 => Ok(RoadKind::Smooth),
            1 => Ok(RoadKind::Step),
            2 => Ok(RoadKind::Bumps),
            3 => Ok(RoadKind::Random),
            _ => Err(ModelError::new(format!(
                "road = {value}: must be 0 (smooth), 1 (step), 2 (bumps) or 3 (random)"
            ))),
        }
    }
}

/// `road` is an FMU Integer; a value without a profile is an error naming it.
impl ParamField for RoadKind {
    const TYPE: ParamType = ParamType::Integer;
    fn read(get: &mut dyn Lookup, name: &str) -> Result<RoadKind, ModelError> {
        RoadKind::from_i32(get.integer(name)?)
    }
    fn from_default(default: ParamDefault) -> Option<RoadKind> {
        match default {
            ParamDefault::Integer(v) => RoadKind::from_i32(v).ok(),
            _ => None,
        }
    }
    /// A `RoadKind` is one of the profiles by construction.
    fn check(&self, _: &Param) -> Result<(), ModelError> {
        Ok(())
    }
}

/// The seed is an FMU Integer >= 0, a u64 for the stream; a negative one is an error naming it.
impl ParamField for u64 {
    const TYPE: ParamType = ParamType::Integer;
    fn read(get: &mut dyn Lookup, name: &str) -> Result<u64, ModelError> {
        let value = get.integer(name)?;
        u64::try_from(value).map_err(|_| ModelError::new(format!("{name} = {value}: must be >= 0")))
    }
    fn from_default(default: ParamDefault) -> Option<u64> {
        match default {
            ParamDefault::Integer(v) => u64::try_from(v).ok(),
            _ => None,
        }
    }
    /// Every u64 that an i32 gave is acceptable.
    fn check(&self, _: &Param) -> Result<(), ModelError> {
        Ok(())
    }
}

crate::parameters! {
    /// The road parameters of §5.3, with its defaults (smooth; step 0.05 m at 10 m; bumps
    /// 0.05 m × 3 m every 20 m from 10 m; class A, seed 1).
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    pub struct RoadParams {
        /// The profile.
        pub kind: RoadKind = Param::integer("road", RoadKind::Smooth as i32).min(0.0).max(3.0).describe("Road profile: 0 smooth, 1 step, 2 bumps, 3 ISO 8608 random"),
        /// Height of the step, m (may be negative: a step down).
        pub step_height: f64 = Param::real("step_height", 0.05).unit("m").describe("Height of the step (road = 1)"),
        /// Position of the step, m.
        pub step_x: f64 = Param::real("step_x", 10.0).unit("m").describe("Position of the step"),
        /// Height of each bump's plateau, m (may be negative: a dip).
        pub bump_height: f64 = Param::real("bump_height", 0.05).unit("m").describe("Height of each trapezoidal bump (road = 2)"),
        /// Total length of one bump (ramp + plateau + ramp, equal thirds), m.
        pub bump_length: f64 = Param::real("bump_length", 3.0).unit("m").positive().describe("Length of a bump: ramp, plateau, ramp in equal thirds"),
        /// Distance from the start of one bump to the start of the next, m; > `bump_length`.
        pub bump_spacing: f64 = Param::real("bump_spacing", 20.0).unit("m").positive().describe("Distance between bump starts"),
        /// Start of the first bump, m.
        pub bump_x: f64 = Param::real("bump_x", 10.0).unit("m").describe("Start of the first bump"),
        /// ISO 8608 class, 1 = A … 8 = H.
        pub road_class: i32 = Param::integer("road_class", 1).min(1.0).max(8.0).describe("ISO 8608 class, 1 = A ... 8 = H (road = 3)"),
        /// Seed of the SplitMix64 stream that draws the random phases.
        pub seed: u64 = Param::integer("seed", 1).min(0.0).describe("Seed of the random road's phases (SplitMix64)"),
    }
}

impl RoadParams {
    /// Checks every road parameter, also those the selected profile does not use, so that a
    /// bad value is reported at once rather than when the profile is switched.
    pub fn validate(&self) -> Result<(), ModelError> {
        // The class's own message (the ISO letters) before the table's bounds.
        if !(1..=8).contains(&self.road_class) {
            return Err(ModelError::new(format!(
                "road_class = {}: must be 1 (ISO 8608 class A) … 8 (class H)",
                self.road_class
            )));
        }
        // bump_spacing's bound is relative to bump_length: its own message before the table's.
        if !(self.bump_spacing.is_finite() && self.bump_spacing > self.bump_length) {
            return Err(ModelError::new(format!(
                "bump_spacing = {}: must be finite and > bump_length = {}",
                Num(self.bump_spacing),
                Num(self.bump_length)
            )));
        }
        self.check_bounds()
    }
}

/// SplitMix64 (Steele, Lea & Flood 2014; Vigna's reference `splitmix64.c`), bit for bit, so that
/// the same seed gives the same random road on every platform (§5.3).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    pub fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// The next 64-bit output.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// The next output as a uniform number in [0, 1): its top 53 bits times 2⁻⁵³ (§5.3), which
    /// is exact in an f64.
    pub fn next_unit(&mut self) -> f64 {
        const TWO_POW_MINUS_53: f64 = 1.0 / 9_007_199_254_740_992.0;
        (self.next_u64() >> 11) as f64 * TWO_POW_MINUS_53
    }
}

/// ISO 8608 displacement PSD Gd(n) = Gd(n0)·(n/n0)⁻², Gd(n0) = 16·4^(class−1)·10⁻⁶ m³ (§5.3).
/// `class` must be 1..=8 (checked by [`RoadParams::validate`]).
pub fn iso8608_psd(class: i32, n: f64) -> f64 {
    let gd0 = 16e-6 * 4f64.powi(class - 1);
    gd0 * (N0 / n).powi(2)
}

/// One cosine of the random road: amplitude·cos(wavenumber·x + phase).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Wave {
    /// m
    pub amplitude: f64,
    /// Spatial angular frequency 2π·n, rad/m.
    pub wavenumber: f64,
    /// rad
    pub phase: f64,
}

/// Rotations of the random road's cosines by a fixed distance (see [`Road::shift`]); derived
/// from the road, the speed and the step, never part of an FMU state.
#[derive(Debug, Clone)]
pub struct Shift {
    d: f64,
    lag: f64,
    /// Per cosine: cos, sin of δ, 2δ and −λ, with δ = wavenumber·d and λ = wavenumber·lag.
    rotation: [[f64; 6]; RANDOM_WAVES],
}

/// The last [`Shift`] a vehicle step used, kept while its distances stay the same: at constant
/// speed and step, for the whole run. A Shift is 9.6 kB and, for a random road, 600 `sin_cos`;
/// building one in every fmi2DoStep was half of the trolleybus step's instructions.
#[derive(Debug, Clone, Default)]
pub struct ShiftCache {
    last: Option<Box<Shift>>,
}

impl ShiftCache {
    /// `road.shift(d, lag)`, bit-identical, computed only when `d` or `lag` differ from the
    /// last call's; overwritten in place, so only the first call allocates.
    pub fn get(&mut self, road: &Road, d: f64, lag: f64) -> &Shift {
        let fresh = |s: &Shift| s.d.to_bits() == d.to_bits() && s.lag.to_bits() == lag.to_bits();
        match &mut self.last {
            Some(s) if fresh(s) => {}
            Some(s) => **s = road.shift(d, lag),
            None => self.last = Some(Box::new(road.shift(d, lag))),
        }
        self.last.as_deref().expect("set above")
    }
}

/// A road profile, ready to evaluate (no allocation after construction).
///
/// Serialized (FMU states) as its parameters alone and rebuilt by [`Road::new`]: the cosines
/// come out bit-identical (seeded), and parameters that bytes no FMU wrote may carry are
/// validated like the FMU's own.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(into = "RoadParams", try_from = "RoadParams")]
pub struct Road {
    params: RoadParams,
    /// The random road's cosines, in the order of increasing frequency; empty for other kinds.
    waves: Vec<Wave>,
}

impl From<Road> for RoadParams {
    fn from(road: Road) -> Self {
        road.params
    }
}

impl TryFrom<RoadParams> for Road {
    type Error = ModelError;

    fn try_from(p: RoadParams) -> Result<Road, ModelError> {
        Road::new(&p)
    }
}

impl Road {
    /// Validates `p` and, for the random road, computes its 200 cosines.
    pub fn new(p: &RoadParams) -> Result<Road, ModelError> {
        p.validate()?;
        let waves = if p.kind == RoadKind::Random {
            random_waves(p.road_class, p.seed)
        } else {
            Vec::new()
        };
        Ok(Road { params: p.clone(), waves })
    }

    pub fn params(&self) -> &RoadParams {
        &self.params
    }

    /// The random road's cosines (empty for the other profiles).
    pub fn waves(&self) -> &[Wave] {
        &self.waves
    }

    /// Road height at `x`, m.
    pub fn height(&self, x: f64) -> f64 {
        self.height_and_slope(x).0
    }

    /// d height/dx at `x` (unit 1); 0 across the step (§5.3), right-continuous at the
    /// corners of a bump.
    pub fn slope(&self, x: f64) -> f64 {
        self.height_and_slope(x).1
    }

    /// Height and slope together: the random road then costs one `sin_cos` per cosine for both.
    pub fn height_and_slope(&self, x: f64) -> (f64, f64) {
        let p = &self.params;
        match p.kind {
            RoadKind::Smooth => (0.0, 0.0),
            RoadKind::Step => (if x >= p.step_x { p.step_height } else { 0.0 }, 0.0),
            RoadKind::Bumps => self.bump(x),
            RoadKind::Random => {
                let (mut z, mut dz) = (0.0, 0.0);
                for w in &self.waves {
                    let (s, c) = (w.wavenumber * x + w.phase).sin_cos();
                    z += w.amplitude * c;
                    dz -= w.amplitude * w.wavenumber * s;
                }
                (z, dz)
            }
        }
    }

    /// The per-cosine rotations for [`Road::height_and_slope6`]: by `d`, `2·d` and `−lag`.
    /// Computed once per vehicle step (its RK4 stages are d = v·Δt/2 apart, its rear tyre
    /// `lag` = Lf + Lr behind the front one); empty and free for the profiles that are not random.
    pub fn shift(&self, d: f64, lag: f64) -> Shift {
        let mut rotation = [[0.0; 6]; RANDOM_WAVES];
        for (r, w) in rotation.iter_mut().zip(&self.waves) {
            let (s1, c1) = (w.wavenumber * d).sin_cos();
            let (s2, c2) = (w.wavenumber * 2.0 * d).sin_cos();
            let (sl, cl) = (-w.wavenumber * lag).sin_cos();
            *r = [c1, s1, c2, s2, cl, sl];
        }
        Shift { d, lag, rotation }
    }

    /// Height and slope at x + {0, d, 2·d} and x − lag + {0, d, 2·d} (`d`, `lag` of the
    /// shift): the three distinct RK4 stage positions of both tyres. For the random road all six
    /// follow from one `sin_cos` per cosine by the angle-addition formulas
    /// cos(θ + δ) = cos θ·cos δ − sin θ·sin δ, sin(θ + δ) = sin θ·cos δ + cos θ·sin δ, instead
    /// of six; the other profiles are evaluated directly.
    pub fn height_and_slope6(&self, x: f64, shift: &Shift) -> [[(f64, f64); 3]; 2] {
        let Shift { d, lag, .. } = *shift;
        if self.params.kind != RoadKind::Random {
            return [x, x - lag]
                .map(|x0| [x0, x0 + d, x0 + 2.0 * d].map(|x| self.height_and_slope(x)));
        }
        // Two passes: the sin_cos calls first (a libm call clobbers every vector register), then
        // plain arithmetic on twelve scalar accumulators (height and slope at 3 points × 2 tyres).
        let mut phasors = [(0.0, 0.0); RANDOM_WAVES];
        for (ph, w) in phasors.iter_mut().zip(&self.waves) {
            *ph = (w.wavenumber * x + w.phase).sin_cos();
        }
        let (mut f0, mut f1, mut f2, mut r0, mut r1, mut r2) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let (mut df0, mut df1, mut df2, mut dr0, mut dr1, mut dr2) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for ((w, &[c1, s1, c2, s2, cl, sl]), &(s, c)) in
            self.waves.iter().zip(&shift.rotation).zip(&phasors)
        {
            let (a, ak) = (w.amplitude, w.amplitude * w.wavenumber);
            // Front tyre at x, x + d, x + 2d.
            f0 += a * c;
            df0 += ak * s;
            f1 += a * (c * c1 - s * s1);
            df1 += ak * (s * c1 + c * s1);
            f2 += a * (c * c2 - s * s2);
            df2 += ak * (s * c2 + c * s2);
            // Rear tyre: the same cosine `lag` earlier, then the same three points.
            let (c, s) = (c * cl - s * sl, s * cl + c * sl);
            r0 += a * c;
            dr0 += ak * s;
            r1 += a * (c * c1 - s * s1);
            dr1 += ak * (s * c1 + c * s1);
            r2 += a * (c * c2 - s * s2);
            dr2 += ak * (s * c2 + c * s2);
        }
        // d/dx of a·cos(kx + φ) is −a·k·sin(kx + φ).
        [[(f0, -df0), (f1, -df1), (f2, -df2)], [(r0, -dr0), (r1, -dr1), (r2, -dr2)]]
    }

    /// The corners of the profile around `x`: (the last at or before `x`, the first after it),
    /// −∞/+∞ where there is none. A corner is a position where the height or the slope jumps
    /// (the step; each bump's four ramp ends); between two corners the profile is smooth, so
    /// a Model Exchange importer's solver is told to stop there (docs/model.md §5.4). The
    /// smooth and random roads have none.
    pub fn corners_around(&self, x: f64) -> (f64, f64) {
        let p = &self.params;
        let none = (f64::NEG_INFINITY, f64::INFINITY);
        match p.kind {
            RoadKind::Smooth | RoadKind::Random => none,
            RoadKind::Step if x < p.step_x => (f64::NEG_INFINITY, p.step_x),
            RoadKind::Step => (p.step_x, f64::INFINITY),
            RoadKind::Bumps if x < p.bump_x => (f64::NEG_INFINITY, p.bump_x),
            RoadKind::Bumps => {
                // The same period and offsets as `bump`, so that its switches and these
                // corners are one rounding apart at most.
                let s = (x - p.bump_x).rem_euclid(p.bump_spacing);
                let start = x - s;
                let third = p.bump_length / 3.0;
                let offsets = [0.0, third, 2.0 * third, p.bump_length, p.bump_spacing];
                let next = offsets.iter().position(|&o| o > s).unwrap_or(offsets.len() - 1);
                (start + offsets[next - 1], start + offsets[next])
            }
        }
    }

    /// Trapezoid train (E11): within a period starting at bump_x + i·spacing, with s the
    /// distance into it and l = bump_length/3: up-ramp on [0, l), plateau on [l, 2l), down-ramp
    /// on [2l, 3l), flat road from 3l to the next bump. Nothing before bump_x.
    fn bump(&self, x: f64) -> (f64, f64) {
        let p = &self.params;
        if x < p.bump_x {
            return (0.0, 0.0);
        }
        let s = (x - p.bump_x).rem_euclid(p.bump_spacing);
        let third = p.bump_length / 3.0;
        let rate = p.bump_height / third;
        if s < third {
            (rate * s, rate)
        } else if s < 2.0 * third {
            (p.bump_height, 0.0)
        } else if s < p.bump_length {
            (rate * (p.bump_length - s), -rate)
        } else {
            (0.0, 0.0)
        }
    }
}

/// The 200 cosines of §5.3: n_i log-spaced over [N_MIN, N_MAX] (both ends included), amplitude
/// √(2·Gd(n_i)·Δn_i), wavenumber 2π·n_i, phase 2π·u_i with u_i the i-th SplitMix64 unit draw.
///
/// Δn_i runs between the geometric midpoints √(n_{i−1}·n_i) and √(n_i·n_{i+1}) of its
/// neighbours. At the two ends, where a neighbour is missing, the band edge itself (N_MIN,
/// N_MAX) is the bound, so the first and last widths are half-cells and ΣΔn_i = N_MAX − N_MIN
/// exactly: the profile's variance Σ Gd(n_i)·Δn_i approximates ∫ Gd dn over the band, neither
/// more nor less.
fn random_waves(class: i32, seed: u64) -> Vec<Wave> {
    let last = (RANDOM_WAVES - 1) as f64;
    let ratio = N_MAX / N_MIN;
    let n = |i: usize| N_MIN * ratio.powf(i as f64 / last);
    let mut rng = SplitMix64::new(seed);
    (0..RANDOM_WAVES)
        .map(|i| {
            let ni = n(i);
            let lower = if i == 0 { N_MIN } else { (n(i - 1) * ni).sqrt() };
            let upper = if i == RANDOM_WAVES - 1 { N_MAX } else { (ni * n(i + 1)).sqrt() };
            Wave {
                amplitude: (2.0 * iso8608_psd(class, ni) * (upper - lower)).sqrt(),
                wavenumber: 2.0 * std::f64::consts::PI * ni,
                phase: 2.0 * std::f64::consts::PI * rng.next_unit(),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn road(kind: RoadKind) -> Road {
        Road::new(&RoadParams { kind, ..RoadParams::default() }).unwrap()
    }

    #[test]
    fn splitmix64_matches_the_published_algorithm() {
        // Seed 1: computed with an independent (Python, arbitrary-precision) implementation.
        let mut r = SplitMix64::new(1);
        assert_eq!(r.next_u64(), 0x910A_2DEC_8902_5CC1);
        assert_eq!(r.next_u64(), 0xBEEB_8DA1_658E_EC67);
        assert_eq!(r.next_u64(), 0xF893_A2EE_FB32_555E);
        // Seed 1234567: the reference values of Rosetta Code's "Pseudo-random numbers/Splitmix64".
        let mut r = SplitMix64::new(1_234_567);
        for want in [
            6_457_827_717_110_365_317u64,
            3_203_168_211_198_807_973,
            9_817_491_932_198_370_423,
            4_593_380_528_125_082_431,
            16_408_922_859_458_223_821,
        ] {
            assert_eq!(r.next_u64(), want);
        }
        // Unit draws: (out >> 11)·2⁻⁵³.
        let mut r = SplitMix64::new(1);
        assert_eq!(r.next_unit(), (0x910A_2DEC_8902_5CC1u64 >> 11) as f64 / 2f64.powi(53));
    }

    #[test]
    fn smooth_road_is_flat() {
        let r = road(RoadKind::Smooth);
        assert_eq!(r.height_and_slope(-3.0), (0.0, 0.0));
        assert_eq!(r.height_and_slope(1234.5), (0.0, 0.0));
    }

    #[test]
    fn step_has_its_height_from_step_x_and_no_slope() {
        let r = road(RoadKind::Step);
        assert_eq!(r.height(9.999_999), 0.0);
        assert_eq!(r.height(10.0), 0.05);
        assert_eq!(r.height(500.0), 0.05);
        for x in [0.0, 9.999_999, 10.0, 10.000_001, 50.0] {
            assert_eq!(r.slope(x), 0.0, "slope at {x}");
        }
    }

    #[test]
    fn bumps_are_trapezoids_in_thirds_every_spacing() {
        let r = road(RoadKind::Bumps);
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
        // Defaults: 0.05 m high, 3 m long (1 m ramps), every 20 m from 10 m.
        assert_eq!(r.height(9.99), 0.0);
        assert!(close(r.height(10.5), 0.025), "middle of the up-ramp");
        assert!(close(r.height(11.0), 0.05));
        assert!(close(r.height(11.5), 0.05), "plateau");
        assert!(close(r.height(12.5), 0.025), "middle of the down-ramp");
        assert!(close(r.height(13.0), 0.0));
        assert_eq!(r.height(20.0), 0.0, "flat between bumps");
        assert!(close(r.height(30.5), 0.025), "next bump, 20 m on");
        assert!(close(r.height(10_011.5), 0.05), "500 periods on");
        // Slopes: ±h/(L/3) = ±0.05 on the ramps, 0 on the plateau and between bumps.
        assert!(close(r.slope(10.5), 0.05));
        assert_eq!(r.slope(11.5), 0.0);
        assert!(close(r.slope(12.5), -0.05));
        assert_eq!(r.slope(15.0), 0.0);
        assert_eq!(r.slope(5.0), 0.0);
        // Right-continuous at the corners.
        assert!(close(r.slope(10.0), 0.05));
        assert_eq!(r.slope(11.0), 0.0);
        assert!(close(r.slope(12.0), -0.05));
        assert_eq!(r.slope(13.0), 0.0);
    }

    #[test]
    fn corners_are_where_the_profile_switches() {
        let inf = f64::INFINITY;
        assert_eq!(road(RoadKind::Smooth).corners_around(3.0), (-inf, inf));
        assert_eq!(road(RoadKind::Random).corners_around(3.0), (-inf, inf));
        let step = road(RoadKind::Step);
        assert_eq!(step.corners_around(9.9), (-inf, 10.0));
        assert_eq!(step.corners_around(10.0), (10.0, inf));
        let bumps = road(RoadKind::Bumps);
        assert_eq!(bumps.corners_around(5.0), (-inf, 10.0));
        assert_eq!(bumps.corners_around(10.0), (10.0, 11.0));
        assert_eq!(bumps.corners_around(11.5), (11.0, 12.0));
        assert_eq!(bumps.corners_around(12.5), (12.0, 13.0));
        assert_eq!(bumps.corners_around(20.0), (13.0, 30.0));
        assert_eq!(bumps.corners_around(30.0), (30.0, 31.0));
        // Between two corners the slope is one value: the profile is smooth there.
        for x in [5.0, 10.2, 11.3, 12.9, 17.0, 30.5, 10_011.5] {
            let (a, b) = bumps.corners_around(x);
            let ends = [a.max(x - 50.0) + 1e-9, b.min(x + 50.0) - 1e-9];
            assert_eq!(bumps.slope(ends[0]), bumps.slope(ends[1]), "x = {x}: [{a}, {b})");
            assert!(a <= x && x < b);
        }
    }

    #[test]
    fn bad_parameters_are_errors_naming_the_variable() {
        let bad = |p: RoadParams| Road::new(&p).unwrap_err().message;
        let d = RoadParams::default();
        assert_eq!(
            bad(RoadParams { bump_spacing: 3.0, ..d.clone() }),
            "bump_spacing = 3: must be finite and > bump_length = 3"
        );
        assert_eq!(
            bad(RoadParams { road_class: 9, ..d.clone() }),
            "road_class = 9: must be 1 (ISO 8608 class A) … 8 (class H)"
        );
        assert!(bad(RoadParams { road_class: 0, ..d.clone() }).starts_with("road_class = 0"));
        assert_eq!(
            bad(RoadParams { bump_length: 0.0, ..d.clone() }),
            "bump_length = 0: must be finite and > 0"
        );
        assert_eq!(bad(RoadParams { step_x: f64::NAN, ..d }), "step_x = NaN: must be finite");
        assert_eq!(
            RoadKind::from_i32(4).unwrap_err().message,
            "road = 4: must be 0 (smooth), 1 (step), 2 (bumps) or 3 (random)"
        );
        assert_eq!(RoadKind::from_i32(3), Ok(RoadKind::Random));
    }

    fn random(seed: u64, class: i32) -> Road {
        Road::new(&RoadParams {
            kind: RoadKind::Random,
            seed,
            road_class: class,
            ..RoadParams::default()
        })
        .unwrap()
    }

    #[test]
    fn random_road_is_deterministic_per_seed() {
        let (a, b, c) = (random(1, 1), random(1, 1), random(2, 1));
        let mut differs = false;
        for i in 0..1000 {
            let x = i as f64 * 0.37;
            assert_eq!(a.height(x).to_bits(), b.height(x).to_bits());
            differs |= (a.height(x) - c.height(x)).abs() > 1e-4;
        }
        assert!(differs, "seed 2 must give another road");
        // The phases are 2π·u_i of the seed's stream, in order.
        let mut rng = SplitMix64::new(1);
        for w in a.waves() {
            assert_eq!(w.phase, 2.0 * std::f64::consts::PI * rng.next_unit());
        }
    }

    #[test]
    fn random_road_frequencies_and_widths() {
        let r = random(1, 1);
        let w = r.waves();
        assert_eq!(w.len(), 200);
        let two_pi = 2.0 * std::f64::consts::PI;
        assert!((w[0].wavenumber / two_pi - N_MIN).abs() < 1e-15);
        assert!((w[199].wavenumber / two_pi - N_MAX).abs() < 1e-14);
        // Σ A_i²/2 = Σ Gd(n_i)·Δn_i with ΣΔn_i = the band: rebuild the widths from the amplitudes.
        let band: f64 = w
            .iter()
            .map(|w| w.amplitude.powi(2) / (2.0 * iso8608_psd(1, w.wavenumber / two_pi)))
            .sum();
        assert!((band - (N_MAX - N_MIN)).abs() < 1e-12, "ΣΔn = {band}");
    }

    #[test]
    fn random_road_rms_matches_the_iso8608_integral() {
        // ∫ Gd dn over [n_min, n_max] = Gd(n0)·n0²·(1/n_min − 1/n_max); class A: 1.4489e-5 m²,
        // RMS 3.806 mm. Each class multiplies the variance by 4 (RMS by 2).
        for class in [1, 3] {
            let gd0 = 16e-6 * 4f64.powi(class - 1);
            let variance = gd0 * N0 * N0 * (1.0 / N_MIN - 1.0 / N_MAX);
            let r = random(1, class);
            // The discrete spectrum itself: Σ A²/2 within 0.1 % of the integral (it is 1.0002×).
            let discrete: f64 = r.waves().iter().map(|w| w.amplitude.powi(2) / 2.0).sum();
            assert!((discrete / variance - 1.0).abs() < 1e-3, "{discrete} vs {variance}");
            // A 20 km sample of the profile (the longest wavelength is 91 m).
            let (dx, count) = (0.0731, 273_598);
            let mean_square =
                (0..count).map(|i| r.height(i as f64 * dx).powi(2)).sum::<f64>() / count as f64;
            let ratio = mean_square.sqrt() / variance.sqrt();
            assert!((ratio - 1.0).abs() < 0.2, "class {class}: RMS ratio {ratio}");
        }
        assert!((16e-6 * 0.01 * (1.0 / N_MIN - 1.0 / N_MAX) - 1.448_891_744e-5).abs() < 1e-13);
    }

    #[test]
    fn six_point_evaluation_matches_the_direct_one() {
        for kind in [RoadKind::Step, RoadKind::Bumps, RoadKind::Random] {
            let r = Road::new(&RoadParams { kind, ..RoadParams::default() }).unwrap();
            let (d, lag) = (1e-3, 6.0);
            let shift = r.shift(d, lag);
            for i in 0..400 {
                let x = -5.0 + i as f64 * 0.173;
                let six = r.height_and_slope6(x, &shift);
                for (k, x0) in [x, x - lag].into_iter().enumerate() {
                    for (j, &(z, dz)) in six[k].iter().enumerate() {
                        let (zd, dzd) = r.height_and_slope(x0 + j as f64 * d);
                        assert!(
                            (z - zd).abs() < 1e-15 && (dz - dzd).abs() < 1e-13,
                            "{kind:?} at {x0} + {j}·d: {z} vs {zd}, {dz} vs {dzd}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn random_slope_is_the_derivative_of_the_height() {
        let r = random(7, 2);
        for i in 0..50 {
            let x = -20.0 + i as f64 * 1.93;
            let d = 1e-6;
            let fd = (r.height(x + d) - r.height(x - d)) / (2.0 * d);
            assert!((fd - r.slope(x)).abs() < 1e-7 * (1.0 + r.slope(x).abs()), "at {x}");
        }
    }
}
