//! One span of wire (docs/model.md §3.1, §3.5): its parameters, the Table 4.4.3 hardware
//! stiffness, and its shape — sag Zc (E3.2.1), slope, stiffness Kc (E3.2.2) and the support
//! fillet (E13) — as [`WirePoint`]s.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use crate::error::{ModelError, Num};
use crate::param_table::Param;
use crate::G;

// ---------------------------------------------------------------------------------------------
// Span parameters
// ---------------------------------------------------------------------------------------------

crate::parameters! {
    /// The parameters of one span of wire (docs/model.md §3.1, defaults §3.5 from Table 3.2.2).
    #[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
    pub struct SpanParams {
        /// L, distance between two supports (m).
        pub span_length: f64 = Param::real("span_length", 30.0).unit("m").positive().describe("Span length L between supports (Table 3.2.2)"),
        /// Tc, wire tension (N); 1.0e4 per erratum E2 (the table's "104" is 10^4).
        pub tension: f64 = Param::real("tension", 1.0e4).unit("N").positive().describe("Contact wire tension Tc (E2: 1.0e4 N)"),
        /// ρ, linear mass of the wire (kg/m).
        pub rho: f64 = Param::real("rho", 0.95).unit("kg/m").positive().describe("Wire linear mass density"),
        /// Wire stiffness at mid-span (N/m), unless `hardware_length` > 0.
        pub k_min: f64 = Param::real("k_min", 1000.0).unit("N/m").positive().describe("Wire stiffness at mid-span"),
        /// Wire stiffness at the supports (N/m).
        pub k_max: f64 = Param::real("k_max", 3000.0).unit("N/m").positive().describe("Wire stiffness at the supports"),
        /// L_rh, equivalent length of rigid hardware in the span (m, thesis 4.4.3); > 0 replaces
        /// `k_min` by [`hardware_k_min`].
        pub hardware_length: f64 = Param::real("hardware_length", 0.0).unit("m").non_negative().describe("Equivalent rigid-hardware length L_rh; > 0 replaces k_min by Table 4.4.3"),
        /// Length over which the wire bends across a support (m, §3.1, E13): the clamp and the
        /// wire's own bending stiffness turn the parabolas' slope kink into a fillet. 0: the kink.
        #[serde(default)]
        pub support_width: f64 = Param::real("support_width", DEFAULT_SUPPORT_WIDTH).unit("m").non_negative().describe("Length over which the wire bends across a support (docs/model.md E13); 0: a point support with a slope kink"),
        /// Where E3.2.2's cosine puts k_max (§3.1, E1, E21): 0 at the supports, as E1 reads the
        /// thesis's text; 1 at mid-span, E3.2.2 as printed (k_min at the supports). The whole
        /// line's: a `line` section cannot override it.
        #[serde(default)]
        pub stiffness_phase: i32 = Param::integer("stiffness_phase", 0).min(0.0).max(1.0).describe("E3.2.2's phase (docs/model.md 3.1, E1, E21): 0 k_max at the supports (E1, the text), 1 as printed (k_min at the supports)"),
    }
}

/// The default [`SpanParams::support_width`] (m): a suspension clamp of a few decimetres plus
/// the wire's bending length √(EI/Tc) ≈ 0.1 m on each side (E13, an assumption: the thesis
/// models the support as a point).
pub const DEFAULT_SUPPORT_WIDTH: f64 = 0.5;

impl SpanParams {
    /// Checks §3.5's requirements: span_length, tension, rho, k_min, k_max finite and > 0,
    /// k_min ≤ k_max, hardware_length finite and ≥ 0, and the stiffness that hardware imposes
    /// (Table 4.4.3) not above k_max (else Kc of E3.2.2 would be lowest at the supports).
    /// `context` is prefixed to the message (e.g. `""` or `"line section 1 (...): "`).
    pub fn validate(&self, context: &str) -> Result<(), ModelError> {
        let prefix = |e: ModelError| ModelError::new(format!("{context}{}", e.message));
        self.check_bounds().map_err(prefix)?;
        if self.support_width >= self.span_length {
            return Err(ModelError::new(format!(
                "{context}support_width = {}: must be < span_length = {}",
                Num(self.support_width),
                Num(self.span_length)
            )));
        }
        if self.k_min > self.k_max {
            return Err(ModelError::new(format!(
                "{context}k_min = {}: must be <= k_max = {}",
                Num(self.k_min),
                Num(self.k_max)
            )));
        }
        let k_min = self.effective_k_min();
        if k_min > self.k_max {
            return Err(ModelError::new(format!(
                "{context}hardware_length = {}: its k_min = {} (Table 4.4.3) exceeds k_max = {}",
                Num(self.hardware_length),
                Num(k_min),
                Num(self.k_max)
            )));
        }
        Ok(())
    }

    /// The mid-span stiffness actually used: rigid hardware (L_rh > 0) replaces `k_min` by the
    /// absolute Table 4.4.3 value, it is not an increment (§3.5).
    pub fn effective_k_min(&self) -> f64 {
        if self.hardware_length > 0.0 {
            hardware_k_min(self.hardware_length)
        } else {
            self.k_min
        }
    }

    /// g·ρ/(2·Tc) (1/m), the coefficient of the parabolic sag E3.2.1.
    pub fn sag_coefficient(&self) -> f64 {
        G * self.rho / (2.0 * self.tension)
    }

    /// E3.2.1 of this span with point supports, (Zc, Zc') at `s` ∈ [0, L] from a support: the
    /// parabola [`Line::wire_at`](super::Line::wire_at) follows away from the support fillet
    /// (E13). For closed forms that need the bare parabola (the report's slope at a support).
    pub fn parabola_at(&self, s: f64) -> (f64, f64) {
        parabola(self.sag_coefficient(), self.span_length, s)
    }

    /// The depth of the sag at mid-span, gρL²/(8Tc) (m, > 0; E3.2.1, 104.7 mm by default).
    pub fn mid_span_sag(&self) -> f64 {
        -self.parabola_at(0.5 * self.span_length).0
    }
}

/// E3.2.1: Zc(s) = (gρ/2Tc)(s² − sL) and its slope at `s` ∈ [0, L] from a support, `sag` =
/// gρ/(2Tc): 0 at both supports, −gρL²/(8Tc) at mid-span. The one place the parabola is written.
#[inline]
fn parabola(sag: f64, l: f64, s: f64) -> (f64, f64) {
    (sag * s * (s - l), sag * (2.0 * s - l))
}

/// The fillet's height at the support, −gρ·b·L/(8Tc) (m; 0 for b = 0): C¹ with the parabolas
/// at d = ±b/2 with a slope that turns linearly, so the wire passes b·L·gρ/(8Tc) below the
/// support point (1.7 mm with the defaults), as a wire bent over a clamp does.
fn fillet_zc0(sag: f64, l: f64, b: f64) -> f64 {
    -sag * b * l / 4.0
}

/// Table 4.4.3: the mid-span stiffness (N/m) of a span carrying rigid hardware of equivalent
/// length `l_rh` (m); linear between the table's points, 2000 N/m beyond 15 m, 1000 N/m for
/// `l_rh` ≤ 0 (and NaN, which [`SpanParams::validate`] rejects before it gets here).
pub fn hardware_k_min(l_rh: f64) -> f64 {
    const TABLE: [(f64, f64); 6] = [
        (0.0, 1000.0),
        (1.5, 1050.0),
        (6.5, 1250.0),
        (10.0, 1500.0),
        (12.5, 1750.0),
        (15.0, 2000.0),
    ];
    if l_rh.is_nan() || l_rh <= TABLE[0].0 {
        return TABLE[0].1;
    }
    for pair in TABLE.windows(2) {
        let ((l0, k0), (l1, k1)) = (pair[0], pair[1]);
        if l_rh <= l1 {
            return k0 + (k1 - k0) * (l_rh - l0) / (l1 - l0);
        }
    }
    TABLE[TABLE.len() - 1].1
}

// ---------------------------------------------------------------------------------------------
// The free wire
// ---------------------------------------------------------------------------------------------

/// The free (unloaded) wire at one x.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct WirePoint {
    /// Whether there is wire here (false in a `gap` section).
    pub present: bool,
    /// Zc, sag below the support level (m, ≤ 0; E3.2.1). 0 in a gap.
    pub zc: f64,
    /// Zc' = dZc/dx (1). 0 in a gap.
    pub slope: f64,
    /// Kc, wire stiffness (N/m; E3.2.2 with E1). 0 in a gap.
    pub kc: f64,
}

impl WirePoint {
    /// No wire (a gap section): everything 0 (§3.3).
    pub const ABSENT: WirePoint = WirePoint { present: false, zc: 0.0, slope: 0.0, kc: 0.0 };
}

/// One span shape with everything `wire_at` needs precomputed (no division or table look-up in
/// the hot path beyond one floor and one cosine).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(super) struct SpanShape {
    pub(super) params: SpanParams,
    pub(super) length: f64,
    /// g·ρ/(2·Tc).
    sag: f64,
    /// k_mean = (k_max + k_min)/2.
    k_mean: f64,
    /// a = ±(k_max − k_min)/(k_max + k_min): + with E1's phase, − as printed.
    a: f64,
    /// 2π/L.
    wavenumber: f64,
    /// Half the support width b/2 (m).
    half_width: f64,
    /// The fillet across a support (E13): Zc = fillet_zc0 − fillet_curv·d² for |d| < b/2,
    /// d the signed distance from the support; tangent to both parabolas at d = ±b/2.
    fillet_zc0: f64,
    fillet_curv: f64,
}

impl SpanShape {
    /// `params` must have passed [`SpanParams::validate`].
    pub(super) fn new(params: SpanParams) -> Self {
        let k_min = params.effective_k_min();
        let k_max = params.k_max;
        SpanShape {
            params,
            length: params.span_length,
            sag: params.sag_coefficient(),
            k_mean: 0.5 * (k_max + k_min),
            // E3.2.2 as printed (phase 1) is E1's cosine with the opposite sign.
            a: if params.stiffness_phase == 1 { -1.0 } else { 1.0 } * (k_max - k_min)
                / (k_max + k_min),
            wavenumber: 2.0 * PI / params.span_length,
            half_width: 0.5 * params.support_width,
            fillet_zc0: fillet_zc0(
                params.sag_coefficient(),
                params.span_length,
                params.support_width,
            ),
            fillet_curv: if params.support_width > 0.0 {
                params.sag_coefficient() * (params.span_length - params.support_width)
                    / params.support_width
            } else {
                0.0
            },
        }
    }

    /// The wire at distance `d` from a support of a periodic run of these spans (any sign).
    #[inline]
    pub(super) fn at(&self, d: f64) -> WirePoint {
        let l = self.length;
        let s = self.within_span(d);
        // Signed distance from the nearest support, for the fillet (E13).
        let d = if s < self.half_width {
            s
        } else if l - s < self.half_width {
            s - l
        } else {
            f64::NAN
        };
        let (zc, slope) = if d.is_nan() {
            parabola(self.sag, l, s)
        } else {
            (self.fillet_zc0 - self.fillet_curv * d * d, -2.0 * self.fillet_curv * d)
        };
        WirePoint {
            present: true,
            zc,
            slope,
            // E3.2.2: Kc = k_mean(1 + a·cos(2πs/L)); with E1's sign of a, k_max at the supports.
            kc: self.k_mean * (1.0 + self.a * (self.wavenumber * s).cos()),
        }
    }

    /// `d` mod L in [0, L): the distance from the span's first support.
    #[inline]
    fn within_span(&self, d: f64) -> f64 {
        let l = self.length;
        // The corrections catch the rounding of floor at a support.
        let mut s = d - (d / l).floor() * l;
        if s >= l {
            s -= l;
        }
        if s < 0.0 {
            s = 0.0;
        }
        s
    }

    /// dKc/dx at distance `d` from a support (N/m²): the derivative of [`SpanShape::at`]'s Kc.
    pub(super) fn kc_slope(&self, d: f64) -> f64 {
        let s = self.within_span(d);
        -self.k_mean * self.a * self.wavenumber * (self.wavenumber * s).sin()
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use crate::catenary::*;

    // --- span parameters -------------------------------------------------------------------

    #[test]
    fn validate_names_the_variable_and_value() {
        let p = SpanParams { k_min: -5.0, ..SpanParams::default() };
        assert_eq!(p.validate("").unwrap_err().message, "k_min = -5: must be finite and > 0");
        let p = SpanParams { tension: f64::NAN, ..SpanParams::default() };
        assert_eq!(
            p.validate("ctx: ").unwrap_err().message,
            "ctx: tension = NaN: must be finite and > 0"
        );
        let p = SpanParams { k_min: 3500.0, ..SpanParams::default() };
        assert_eq!(p.validate("").unwrap_err().message, "k_min = 3500: must be <= k_max = 3000");
        let p = SpanParams { hardware_length: -1.0, ..SpanParams::default() };
        assert_eq!(
            p.validate("").unwrap_err().message,
            "hardware_length = -1: must be finite and >= 0"
        );
        let p = SpanParams { hardware_length: 15.0, k_max: 1800.0, ..SpanParams::default() };
        assert!(p
            .validate("")
            .unwrap_err()
            .message
            .contains("hardware_length = 15: its k_min = 2000"));
        assert!(SpanParams::default().validate("").is_ok());
        let equal = SpanParams { k_min: 3000.0, ..SpanParams::default() };
        assert!(equal.validate("").is_ok(), "k_min = k_max is allowed");
    }

    #[test]
    fn hardware_table_and_interpolation() {
        for (l, k) in [
            (0.0, 1000.0),
            (1.5, 1050.0),
            (6.5, 1250.0),
            (10.0, 1500.0),
            (12.5, 1750.0),
            (15.0, 2000.0),
        ] {
            assert_eq!(hardware_k_min(l), k, "L_rh = {l}");
        }
        assert!(close(hardware_k_min(4.0), 1150.0, 1e-9));
        assert!(close(hardware_k_min(0.75), 1025.0, 1e-9));
        assert!(close(hardware_k_min(11.25), 1625.0, 1e-9));
        assert_eq!(hardware_k_min(40.0), 2000.0);
        let p = SpanParams { hardware_length: 4.0, k_min: 1200.0, ..SpanParams::default() };
        assert!(close(p.effective_k_min(), 1150.0, 1e-9), "absolute, not an increment");
        assert_eq!(SpanParams { k_min: 1200.0, ..SpanParams::default() }.effective_k_min(), 1200.0);
    }

    // --- the wire --------------------------------------------------------------------------

    /// `stiffness_phase` = 1 is E3.2.2 exactly as printed, Kc = k_mean·(1 − a·cos(2πs/L)) with
    /// a = (k_max − k_min)/(k_max + k_min) > 0: k_min at the supports, k_max at mid-span; the
    /// sag does not change.
    #[test]
    fn the_printed_phase_puts_k_min_at_the_supports() {
        let e1 = Line::uniform(point()).unwrap();
        let printed = Line::uniform(SpanParams { stiffness_phase: 1, ..point() }).unwrap();
        for s in [0.0, 3.0, 7.5, 15.0, 22.0, 30.0] {
            let (a, b) = (e1.wire_at(s), printed.wire_at(s));
            let cos = (2.0 * std::f64::consts::PI * s / 30.0).cos();
            assert!(close(b.kc, 2000.0 * (1.0 - 0.5 * cos), 1e-9), "s = {s}: {}", b.kc);
            assert!(close(a.kc + b.kc, 4000.0, 1e-9), "mirror images about k_mean");
            assert_eq!((a.zc, a.slope), (b.zc, b.slope));
        }
        assert!(close(printed.wire_at(0.0).kc, 1000.0, 1e-9));
        assert!(close(printed.wire_at(15.0).kc, 3000.0, 1e-9));
    }

    #[test]
    fn sag_and_stiffness_of_the_default_span() {
        let line = Line::uniform(point()).unwrap();
        let mid = line.wire_at(15.0);
        // −gρL²/(8Tc) = −9.8·0.95·900/80000 = −0.1047375 m (the thesis's 104 mm, E2).
        assert!(close(mid.zc, -0.1047, 1e-4), "{}", mid.zc);
        assert!(close(mid.zc, -0.1047375, 1e-12));
        assert!(close(mid.slope, 0.0, 1e-15));
        assert!(close(mid.kc, 1000.0, 1e-9), "k_min at mid-span (E1)");
        for x in [0.0, 30.0, 60.0, 300.0] {
            let w = line.wire_at(x);
            assert!(w.present);
            assert!(close(w.zc, 0.0, 1e-12), "x = {x}: {}", w.zc);
            assert!(close(w.kc, 3000.0, 1e-9), "k_max at the support x = {x}: {}", w.kc);
            // Leaving the support the wire goes down: Zc' = −gρL/(2Tc).
            assert!(close(w.slope, -0.013965, 1e-9), "{}", w.slope);
        }
        // A quarter span: Zc = c·(7.5² − 7.5·30), Kc = k_mean = 2000.
        let q = line.wire_at(7.5);
        assert!(close(q.zc, 4.655e-4 * (56.25 - 225.0), 1e-12));
        assert!(close(q.kc, 2000.0, 1e-9));
        // Just before a support the slope is +gρL/(2Tc).
        assert!(close(line.wire_at(30.0 - 1e-9).slope, 0.013965, 1e-9));
        // The bare parabola the validate report reads is the one wire_at follows, to the bit.
        assert!(close(point().mid_span_sag(), 0.1047375, 1e-12));
        for s in [0.0, 3.0, 7.5, 15.0, 29.9] {
            let w = line.wire_at(s);
            assert_eq!(point().parabola_at(s), (w.zc, w.slope), "s = {s}");
        }
    }

    #[test]
    fn the_support_fillet_is_smooth_and_meets_the_parabolas() {
        // E13: over b = 0.5 m around each support the slope turns linearly from +gρ(L − b)/(2Tc)
        // to −gρ(L − b)/(2Tc); the wire passes gρ·b·L/(8Tc) = 1.746 mm below the support point.
        let line = Line::uniform(SpanParams::default()).unwrap();
        let exact = Line::uniform(point()).unwrap();
        let c = 9.8 * 0.95 / 2.0e4;
        for support in [0.0, 30.0, -30.0, 300.0] {
            let w = line.wire_at(support);
            assert!(close(w.zc, -c * 0.5 * 30.0 / 4.0, 1e-12), "{}", w.zc);
            assert!(close(w.zc, -1.74562e-3, 1e-8) && close(w.slope, 0.0, 1e-12));
            assert!(close(w.kc, 3000.0, 1e-9), "the stiffness is E3.2.2's");
        }
        // Beyond b/2 the parabola, exactly; at b/2 the fillet meets it in value and slope.
        for x in [0.25, 0.3, 7.0, 15.0, 29.75] {
            let (a, b) = (line.wire_at(x), exact.wire_at(x));
            assert!(close(a.zc, b.zc, 1e-12) && close(a.slope, b.slope, 1e-12), "x = {x}");
        }
        let inside = line.wire_at(0.25 - 1e-9);
        assert!(close(inside.zc, exact.wire_at(0.25).zc, 1e-10));
        assert!(close(inside.slope, exact.wire_at(0.25).slope, 1e-8));
        // Continuous slope everywhere: no step bigger than the curvature allows, and the
        // fillet's curvature 2·gρ(L − b)/(2Tc·b) = 0.0549 1/m.
        let mut x = -1.0;
        let mut worst: f64 = 0.0;
        while x < 31.0 {
            worst = worst.max((line.wire_at(x + 1e-4).slope - line.wire_at(x).slope).abs());
            x += 1e-4;
        }
        assert!(worst < 0.0549 * 1e-4 * 1.01, "largest slope step {worst}");
        assert!((exact.wire_at(1e-9).slope - exact.wire_at(-1e-9).slope).abs() > 0.027);
        // b must be below the span.
        let bad = SpanParams { support_width: 30.0, ..SpanParams::default() };
        assert_eq!(
            bad.validate("").unwrap_err().message,
            "support_width = 30: must be < span_length = 30"
        );
    }

    #[test]
    fn wire_is_periodic_and_continues_backwards() {
        let line = Line::uniform(point()).unwrap();
        for x in [0.3, 7.0, 14.9, 22.2, 29.7] {
            let w = line.wire_at(x);
            for k in [-3.0, -1.0, 1.0, 5.0, 100.0] {
                let v = line.wire_at(x + k * 30.0);
                assert!(
                    close(v.zc, w.zc, 1e-9)
                        && close(v.slope, w.slope, 1e-9)
                        && close(v.kc, w.kc, 1e-6),
                    "x = {x}, k = {k}"
                );
            }
        }
        let w = line.wire_at(-15.0);
        assert!(close(w.zc, -0.1047375, 1e-12) && close(w.kc, 1000.0, 1e-9));
        assert!(close(line.wire_at(-30.0).zc, 0.0, 1e-12));
        assert!(line.wire_at(-1e-12).zc <= 0.0);
        let nan = line.wire_at(f64::NAN);
        assert!(nan.zc.is_nan(), "NaN in, NaN out, no panic");
    }

    #[test]
    fn zc_is_never_positive() {
        let line = line(
            r#"[{"spans": 2, "span_length": 25}, {"gap": 7.3}, {"spans": 1, "span_length": 33.3}]"#,
        );
        let mut x = -100.0;
        while x < 300.0 {
            let w = line.wire_at(x);
            assert!(w.zc <= 0.0 && (!w.present || w.kc >= 1000.0 - 1e-9), "x = {x}: {w:?}");
            x += 0.0137;
        }
    }
}
