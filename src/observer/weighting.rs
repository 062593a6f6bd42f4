//! ISO 2631-1:1997 frequency weighting Wk (vertical, whole body) as a digital filter.
//!
//! The standard (Annex A; parameters also in ISO 8041 Table 3.1) defines Wk as the product of
//! four analogue transfer functions (s = j·2πf, ωi = 2π·fi):
//!
//! | stage | H(s) | parameters |
//! | --- | --- | --- |
//! | band-limiting high-pass | s² / (s² + ω1/Q1·s + ω1²) | f1 = 0.4 Hz, Q1 = 1/√2 |
//! | band-limiting low-pass | ω2² / (s² + ω2/Q2·s + ω2²) | f2 = 100 Hz, Q2 = 1/√2 |
//! | acceleration–velocity transition | (1 + s/ω3) / (1 + s/(Q4·ω4) + s²/ω4²) | f3 = f4 = 12.5 Hz, Q4 = 0.63 |
//! | upward step | (s² + ω5/Q5·s + ω5²) / (s² + ω6/Q6·s + ω6²) | f5 = 2.37, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91 |
//!
//! (the upward step tends to (f5/f6)² ≈ 0.5 at low frequency and to 1 at high frequency; gain K = 1).
//!
//! Each stage is one biquad obtained by the bilinear transform with frequency pre-warping at
//! the stage's characteristic frequency (f1, f2, f4 and, for the upward step, the geometric mean
//! √(f5·f6) of its zero and pole frequencies), so the digital response equals the analogue one
//! exactly at that frequency. A stage whose characteristic frequency is at or above the Nyquist
//! frequency 1/(2·step) cannot be represented and is left out (unity): with the default 1 ms
//! step (Nyquist 500 Hz) nothing is left out; with a step ≥ 5 ms the 100 Hz band-limiting
//! low-pass goes, which changes Wk by less than 0.1 % below 16 Hz (|H_l(16 Hz)| = 0.9997) —
//! the sampling itself then band-limits the signal.

use std::f64::consts::{PI, SQRT_2};

/// Wk parameters (ISO 2631-1:1997 Table A.1 / ISO 8041 Table 3.1).
pub const F1: f64 = 0.4;
pub const F2: f64 = 100.0;
pub const F3: f64 = 12.5;
pub const F4: f64 = 12.5;
pub const Q4: f64 = 0.63;
pub const F5: f64 = 2.37;
pub const Q5: f64 = 0.91;
pub const F6: f64 = 3.35;
pub const Q6: f64 = 0.91;

/// Analogue second-order section: (b2·s² + b1·s + b0) / (a2·s² + a1·s + a0), s in rad/s.
#[derive(Debug, Clone, Copy)]
struct AnalogBiquad {
    b: [f64; 3], // [b0, b1, b2]
    a: [f64; 3], // [a0, a1, a2]
    /// Characteristic frequency (Hz) used for pre-warping.
    f_warp: f64,
}

impl AnalogBiquad {
    fn response(&self, f: f64) -> Complex {
        let s = Complex::new(0.0, 2.0 * PI * f);
        let num = Complex::from(self.b[0]) + s * self.b[1] + s * s * self.b[2];
        let den = Complex::from(self.a[0]) + s * self.a[1] + s * s * self.a[2];
        num / den
    }
}

/// The four analogue stages of Wk.
fn wk_stages() -> [AnalogBiquad; 4] {
    let w = |f: f64| 2.0 * PI * f;
    let (w1, w2, w3, w4, w5, w6) = (w(F1), w(F2), w(F3), w(F4), w(F5), w(F6));
    [
        // high-pass, Q1 = 1/√2
        AnalogBiquad { b: [0.0, 0.0, 1.0], a: [w1 * w1, SQRT_2 * w1, 1.0], f_warp: F1 },
        // low-pass, Q2 = 1/√2
        AnalogBiquad { b: [w2 * w2, 0.0, 0.0], a: [w2 * w2, SQRT_2 * w2, 1.0], f_warp: F2 },
        // acceleration–velocity transition
        AnalogBiquad {
            b: [1.0, 1.0 / w3, 0.0],
            a: [1.0, 1.0 / (Q4 * w4), 1.0 / (w4 * w4)],
            f_warp: F4,
        },
        // upward step
        AnalogBiquad {
            b: [w5 * w5, w5 / Q5, 1.0],
            a: [w6 * w6, w6 / Q6, 1.0],
            f_warp: (F5 * F6).sqrt(),
        },
    ]
}

/// |Wk(j·2πf)| of the analogue weighting of ISO 2631-1 (all four stages).
pub fn wk_analog_magnitude(f: f64) -> f64 {
    wk_stages().iter().fold(Complex::from(1.0), |h, st| h * st.response(f)).abs()
}

/// Digital biquad, transposed direct form II.
#[derive(Debug, Clone, Copy)]
struct Biquad {
    b: [f64; 3],
    a: [f64; 2], // a1, a2 (a0 normalised to 1)
    s1: f64,
    s2: f64,
}

impl Biquad {
    /// Bilinear transform s = c·(1 − z⁻¹)/(1 + z⁻¹) with c = ωc / tan(ωc·T/2).
    fn bilinear(an: &AnalogBiquad, fs: f64) -> Self {
        let wc = 2.0 * PI * an.f_warp;
        let c = wc / (wc / (2.0 * fs)).tan();
        let c2 = c * c;
        let map = |p: &[f64; 3]| {
            [p[2] * c2 + p[1] * c + p[0], 2.0 * (p[0] - p[2] * c2), p[2] * c2 - p[1] * c + p[0]]
        };
        let nb = map(&an.b);
        let na = map(&an.a);
        Biquad {
            b: [nb[0] / na[0], nb[1] / na[0], nb[2] / na[0]],
            a: [na[1] / na[0], na[2] / na[0]],
            s1: 0.0,
            s2: 0.0,
        }
    }

    #[inline]
    fn step(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.s1;
        self.s1 = self.b[1] * x - self.a[0] * y + self.s2;
        self.s2 = self.b[2] * x - self.a[1] * y;
        y
    }

    fn response(&self, f: f64, fs: f64) -> Complex {
        let th = 2.0 * PI * f / fs;
        let z1 = Complex::new(th.cos(), -th.sin()); // z⁻¹
        let z2 = z1 * z1;
        let num = Complex::from(self.b[0]) + z1 * self.b[1] + z2 * self.b[2];
        let den = Complex::from(1.0) + z1 * self.a[0] + z2 * self.a[1];
        num / den
    }
}

/// ISO 2631-1 Wk weighting filter at sample rate 1/step (cascade of up to four biquads).
#[derive(Debug, Clone)]
pub struct WkFilter {
    stages: Vec<Biquad>,
    fs: f64,
    omitted: Vec<f64>,
}

impl WkFilter {
    /// Panics if `step` is not a positive finite number.
    pub fn new(step: f64) -> Self {
        assert!(step.is_finite() && step > 0.0, "WkFilter: step must be > 0, got {step}");
        let fs = 1.0 / step;
        let mut stages = Vec::with_capacity(4);
        let mut omitted = Vec::new();
        for st in wk_stages() {
            if st.f_warp >= 0.5 * fs {
                omitted.push(st.f_warp);
            } else {
                stages.push(Biquad::bilinear(&st, fs));
            }
        }
        WkFilter { stages, fs, omitted }
    }

    /// Filter one sample (call once per communication step, in time order).
    #[inline]
    pub fn filter(&mut self, x: f64) -> f64 {
        self.stages.iter_mut().fold(x, |v, st| st.step(v))
    }

    /// Clear the filter state (as at t = 0).
    pub fn reset(&mut self) {
        for st in &mut self.stages {
            st.s1 = 0.0;
            st.s2 = 0.0;
        }
    }

    /// |H(e^{j2πf/fs})| of the digital filter.
    pub fn magnitude(&self, f: f64) -> f64 {
        self.stages.iter().fold(Complex::from(1.0), |h, st| h * st.response(f, self.fs)).abs()
    }

    /// Characteristic frequencies (Hz) of the stages left out because they are at or above
    /// the Nyquist frequency (empty at the default 1 ms step).
    pub fn omitted_stages(&self) -> &[f64] {
        &self.omitted
    }
}

/// Minimal complex arithmetic (keeps the crate free of a num-complex dependency).
#[derive(Debug, Clone, Copy)]
struct Complex {
    re: f64,
    im: f64,
}

impl Complex {
    fn new(re: f64, im: f64) -> Self {
        Complex { re, im }
    }
    fn abs(self) -> f64 {
        self.re.hypot(self.im)
    }
}

impl From<f64> for Complex {
    fn from(re: f64) -> Self {
        Complex { re, im: 0.0 }
    }
}

impl std::ops::Add for Complex {
    type Output = Complex;
    fn add(self, o: Complex) -> Complex {
        Complex::new(self.re + o.re, self.im + o.im)
    }
}

impl std::ops::Mul for Complex {
    type Output = Complex;
    fn mul(self, o: Complex) -> Complex {
        Complex::new(self.re * o.re - self.im * o.im, self.re * o.im + self.im * o.re)
    }
}

impl std::ops::Mul<f64> for Complex {
    type Output = Complex;
    fn mul(self, k: f64) -> Complex {
        Complex::new(self.re * k, self.im * k)
    }
}

impl std::ops::Div for Complex {
    type Output = Complex;
    fn div(self, o: Complex) -> Complex {
        let d = o.re * o.re + o.im * o.im;
        Complex::new((self.re * o.re + self.im * o.im) / d, (self.im * o.re - self.re * o.im) / d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEST_F: [f64; 6] = [0.5, 1.0, 2.0, 4.0, 8.0, 16.0];

    /// Steady-state RMS gain of `filter()` for a sine of frequency f (whole periods only).
    fn sine_gain(step: f64, f: f64) -> f64 {
        let mut wk = WkFilter::new(step);
        let settle = 30.0; // s; slowest pole (0.4 Hz high-pass, ζ = 0.707) decays in ≈ 0.56 s
        let periods = (20.0 * f).ceil().max(10.0); // ≥ 10 whole periods
        let n_settle = (settle / step).round() as usize;
        let n_meas = (periods / f / step).round() as usize;
        let (mut sx, mut sy) = (0.0, 0.0);
        for i in 0..n_settle + n_meas {
            let x = (2.0 * PI * f * i as f64 * step).sin();
            let y = wk.filter(x);
            if i >= n_settle {
                sx += x * x;
                sy += y * y;
            }
        }
        (sy / sx).sqrt()
    }

    #[test]
    fn digital_matches_analogue_within_2_percent() {
        // 1 ms is the default communication step; 5 ms already drops the 100 Hz low-pass.
        // At 10 ms (fs = 100 Hz) the bilinear warping puts 16 Hz 3 % off (it maps to 16.6 Hz
        // analogue), so that step is checked up to 8 Hz only.
        for (step, f_top) in [(1e-4, 16.0), (1e-3, 16.0), (5e-3, 16.0), (1e-2, 8.0)] {
            let wk = WkFilter::new(step);
            for f in TEST_F.into_iter().filter(|f| *f <= f_top) {
                let a = wk_analog_magnitude(f);
                let d = wk.magnitude(f);
                assert!((d / a - 1.0).abs() < 0.02, "step {step} f {f}: digital {d} analogue {a}");
            }
        }
    }

    #[test]
    fn filtered_sine_gain_matches_analogue() {
        for f in TEST_F {
            let a = wk_analog_magnitude(f);
            let g = sine_gain(1e-3, f);
            assert!((g / a - 1.0).abs() < 0.02, "f {f}: sine gain {g} analogue {a}");
        }
    }

    /// ISO 2631-1:1997 Table 3, Wk column (factor × 1000 in the standard), at the nominal
    /// one-third-octave band centres; the formulas are evaluated at the exact centres
    /// 10^(n/10) Hz as the standard does. The formulas reproduce the table to < 1 %.
    #[test]
    fn analogue_matches_iso_table() {
        let table = [
            (10f64.powf(-0.3), 0.418), // 0.5 Hz
            (1.0, 0.482),
            (10f64.powf(0.3), 0.531), // 2 Hz
            (10f64.powf(0.6), 0.967), // 4 Hz
            (10f64.powf(0.9), 1.036), // 8 Hz
            (10f64.powf(1.2), 0.768), // 16 Hz
        ];
        let wk = WkFilter::new(1e-3);
        for (f, w) in table {
            let a = wk_analog_magnitude(f);
            assert!((a / w - 1.0).abs() < 0.01, "f {f}: analogue {a} table {w}");
            let d = wk.magnitude(f);
            assert!((d / w - 1.0).abs() < 0.01, "f {f}: digital {d} table {w}");
        }
    }

    #[test]
    fn coarse_step_drops_low_pass_only() {
        assert!(WkFilter::new(1e-3).omitted_stages().is_empty());
        assert_eq!(WkFilter::new(5e-3).omitted_stages(), &[F2]);
        assert_eq!(WkFilter::new(1e-2).omitted_stages(), &[F2]);
    }

    #[test]
    fn dc_is_blocked() {
        let mut wk = WkFilter::new(1e-3);
        let mut y = 0.0;
        for _ in 0..60_000 {
            y = wk.filter(9.8);
        }
        assert!(y.abs() < 1e-6, "{y}");
    }
}
