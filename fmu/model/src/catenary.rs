//! The trolleybus contact wire and the pantograph–wire contact law (docs/model.md §3).
//!
//! * [`SpanParams`], [`hardware_k_min`]: one span's parameters (§3.1, §3.5, Table 4.4.3).
//! * [`Line`]: the layout along x (§3.2) and the free wire at any x ([`Line::wire_at`]).
//! * [`contact`]: the spring–damper contact law, hybrid or normal (§3.3), with the gap and the
//!   de-wirement risk rank (§3.4, Table 4.4.1); [`Monitors`]: the running counts of §3.4.
//!
//! Coordinates (docs/model.md §1): x along the line, 0 at a support; vertical displacements positive
//! upward, so the sag Zc is ≤ 0.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::error::{require_non_negative, require_positive, ModelError};
use crate::params::Lookup;
use crate::G;

// ---------------------------------------------------------------------------------------------
// Span parameters
// ---------------------------------------------------------------------------------------------

/// The parameters of one span of wire (docs/model.md §3.1, defaults §3.5 from Table 3.2.2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpanParams {
    /// L, distance between two supports (m).
    pub span_length: f64,
    /// Tc, wire tension (N); 1.0e4 per erratum E2 (the table's "104" is 10^4).
    pub tension: f64,
    /// ρ, linear mass of the wire (kg/m).
    pub rho: f64,
    /// Wire stiffness at mid-span (N/m), unless `hardware_length` > 0.
    pub k_min: f64,
    /// Wire stiffness at the supports (N/m).
    pub k_max: f64,
    /// L_rh, equivalent length of rigid hardware in the span (m, thesis 4.4.3); > 0 replaces
    /// `k_min` by [`hardware_k_min`].
    pub hardware_length: f64,
    /// Length over which the wire bends across a support (m, §3.1, E13): the clamp and the
    /// wire's own bending stiffness turn the parabolas' slope kink into a fillet. 0: the kink.
    #[serde(default)]
    pub support_width: f64,
}

impl Default for SpanParams {
    /// docs/model.md §3.5.
    fn default() -> Self {
        SpanParams {
            span_length: 30.0,
            tension: 1.0e4,
            rho: 0.95,
            k_min: 1000.0,
            k_max: 3000.0,
            hardware_length: 0.0,
            support_width: DEFAULT_SUPPORT_WIDTH,
        }
    }
}

/// The default [`SpanParams::support_width`] (m): a suspension clamp of a few decimetres plus
/// the wire's bending length √(EI/Tc) ≈ 0.1 m on each side (E13, an assumption: the thesis
/// models the support as a point).
pub const DEFAULT_SUPPORT_WIDTH: f64 = 0.5;

impl SpanParams {
    /// Reads the span parameters by their FMU variable names (docs/model.md §3.5); not validated.
    pub fn from_lookup(get: &mut dyn Lookup) -> Result<SpanParams, ModelError> {
        Ok(SpanParams {
            span_length: get.real("span_length")?,
            tension: get.real("tension")?,
            rho: get.real("rho")?,
            k_min: get.real("k_min")?,
            k_max: get.real("k_max")?,
            hardware_length: get.real("hardware_length")?,
            support_width: get.real("support_width")?,
        })
    }

    /// Checks §3.5's requirements: span_length, tension, rho, k_min, k_max finite and > 0,
    /// k_min ≤ k_max, hardware_length finite and ≥ 0, and the stiffness that hardware imposes
    /// (Table 4.4.3) not above k_max (else Kc of E3.2.2 would be lowest at the supports).
    /// `context` is prefixed to the message (e.g. `""` or `"line section 1 (...): "`).
    pub fn validate(&self, context: &str) -> Result<(), ModelError> {
        let prefix = |e: ModelError| ModelError::new(format!("{context}{}", e.message));
        require_positive("span_length", self.span_length).map_err(prefix)?;
        require_positive("tension", self.tension).map_err(prefix)?;
        require_positive("rho", self.rho).map_err(prefix)?;
        require_positive("k_min", self.k_min).map_err(prefix)?;
        require_positive("k_max", self.k_max).map_err(prefix)?;
        require_non_negative("hardware_length", self.hardware_length).map_err(prefix)?;
        require_non_negative("support_width", self.support_width).map_err(prefix)?;
        if self.support_width >= self.span_length {
            return Err(ModelError::new(format!(
                "{context}support_width = {}: must be < span_length = {}",
                self.support_width, self.span_length
            )));
        }
        if self.k_min > self.k_max {
            return Err(ModelError::new(format!(
                "{context}k_min = {}: must be <= k_max = {}",
                self.k_min, self.k_max
            )));
        }
        let k_min = self.effective_k_min();
        if k_min > self.k_max {
            return Err(ModelError::new(format!(
                "{context}hardware_length = {}: its k_min = {k_min} (Table 4.4.3) exceeds k_max = {}",
                self.hardware_length, self.k_max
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
struct SpanShape {
    params: SpanParams,
    length: f64,
    /// g·ρ/(2·Tc).
    sag: f64,
    /// k_mean = (k_max + k_min)/2.
    k_mean: f64,
    /// a = (k_max − k_min)/(k_max + k_min).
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
    fn new(params: SpanParams) -> Self {
        let k_min = params.effective_k_min();
        let k_max = params.k_max;
        SpanShape {
            params,
            length: params.span_length,
            sag: params.sag_coefficient(),
            k_mean: 0.5 * (k_max + k_min),
            a: (k_max - k_min) / (k_max + k_min),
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
    fn at(&self, d: f64) -> WirePoint {
        let l = self.length;
        // s = d mod L in [0, L); the corrections catch the rounding of floor at a support.
        let mut s = d - (d / l).floor() * l;
        if s >= l {
            s -= l;
        }
        if s < 0.0 {
            s = 0.0;
        }
        // Signed distance from the nearest support, for the fillet (E13).
        let d = if s < self.half_width {
            s
        } else if l - s < self.half_width {
            s - l
        } else {
            f64::NAN
        };
        let (zc, slope) = if d.is_nan() {
            // E3.2.1: Zc(s) = (gρ/2Tc)(s² − sL), 0 at both supports, −gρL²/(8Tc) at mid-span.
            (self.sag * s * (s - l), self.sag * (2.0 * s - l))
        } else {
            (self.fillet_zc0 - self.fillet_curv * d * d, -2.0 * self.fillet_curv * d)
        };
        WirePoint {
            present: true,
            zc,
            slope,
            // E3.2.2 with the sign of E1: Kc = k_mean(1 + a·cos(2πs/L)), k_max at the supports.
            kc: self.k_mean * (1.0 + self.a * (self.wavenumber * s).cos()),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
enum SectionKind {
    /// `count` spans of one shape.
    Spans { shape: SpanShape, count: u64 },
    /// A wire-free stretch, `length` as given (end − start may differ from it by rounding).
    Gap { length: f64 },
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Section {
    start: f64,
    /// = the next section's `start`, bit for bit (computed once), so that supports shared by two
    /// sections compare equal.
    end: f64,
    kind: SectionKind,
}

/// The line layout of docs/model.md §3.2: sections laid end to end from x = 0; after the last,
/// default spans continue forever; for x < 0 default spans continue backwards, periodic with a
/// support at 0 (so a run may start before the first section).
///
/// Serialized (FMU states) as its [`LineLayout`], and rebuilt from it through the same
/// validating [`Line::push`] as [`Line::parse`]: bytes no FMU wrote (a forged state) cannot
/// break the invariants `wire_at` relies on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(into = "LineLayout", try_from = "LineLayout")]
pub struct Line {
    /// Contiguous, increasing, the first starting at 0.
    sections: Vec<Section>,
    /// Where the default spans resume (0 with no sections).
    end: f64,
    default: SpanShape,
}

/// The keys a `{"spans": N, ...}` section may override.
const OVERRIDES: [&str; 7] =
    ["span_length", "tension", "rho", "k_min", "k_max", "hardware_length", "support_width"];

impl Line {
    /// The layout of the FMU parameters: the default spans ([`SpanParams::from_lookup`],
    /// validated) and the `line` string ([`Line::parse`]).
    pub fn from_lookup(get: &mut dyn Lookup) -> Result<Line, ModelError> {
        let spans = SpanParams::from_lookup(get)?;
        spans.validate("")?;
        Line::parse(&get.string("line")?, spans)
    }

    /// Identical spans forever (the default layout).
    pub fn uniform(spans: SpanParams) -> Result<Line, ModelError> {
        spans.validate("")?;
        Ok(Line { sections: Vec::new(), end: 0.0, default: SpanShape::new(spans) })
    }

    /// Parses the `line` parameter (§3.2): empty or whitespace is [`Line::uniform`]; otherwise a
    /// JSON array of sections, each `{"spans": N, ...overrides}` (N an integer ≥ 1, overrides
    /// among span_length, tension, rho, k_min, k_max, hardware_length, applying to that section
    /// only, the rest taken from `defaults`) or `{"gap": length_m}` (> 0). Errors name the
    /// section as "line section N (its JSON): ...", N counted from 1.
    pub fn parse(json: &str, defaults: SpanParams) -> Result<Line, ModelError> {
        let mut line = Line::uniform(defaults)?;
        if json.trim().is_empty() {
            return Ok(line);
        }
        let value: Value = serde_json::from_str(json)
            .map_err(|e| ModelError::new(format!("line: not valid JSON ({e}): {json}")))?;
        let Value::Array(items) = &value else {
            return Err(ModelError::new(format!(
                "line: must be a JSON array of sections like [{{\"spans\": 3}}, {{\"gap\": 20}}], got {value}"
            )));
        };
        for (index, item) in items.iter().enumerate() {
            let context = format!("line section {} ({item}): ", index + 1);
            let fail = |msg: String| ModelError::new(format!("{context}{msg}"));
            let Value::Object(map) = item else {
                return Err(fail(
                    "must be an object {\"spans\": N, ...} or {\"gap\": length_m}".into(),
                ));
            };
            let section = match (map.get("spans"), map.get("gap")) {
                (Some(_), Some(_)) => return Err(fail("has both \"spans\" and \"gap\"".into())),
                (None, None) => return Err(fail("needs \"spans\": N or \"gap\": length_m".into())),
                (None, Some(gap)) => {
                    if let Some(key) = map.keys().find(|k| *k != "gap") {
                        return Err(fail(format!(
                            "unknown key \"{key}\" (a gap takes only \"gap\")"
                        )));
                    }
                    let length = gap
                        .as_f64()
                        .ok_or_else(|| fail(format!("gap = {gap}: must be a number (m)")))?;
                    SectionLayout::Gap { length }
                }
                (Some(spans), None) => {
                    let count = span_count(spans).map_err(&fail)?;
                    let mut params = defaults;
                    for (key, v) in map {
                        if key == "spans" {
                            continue;
                        }
                        let field = match key.as_str() {
                            "span_length" => &mut params.span_length,
                            "tension" => &mut params.tension,
                            "rho" => &mut params.rho,
                            "k_min" => &mut params.k_min,
                            "k_max" => &mut params.k_max,
                            "hardware_length" => &mut params.hardware_length,
                            "support_width" => &mut params.support_width,
                            _ => {
                                return Err(fail(format!(
                                    "unknown key \"{key}\" (expected \"spans\" or \"gap\" and the overrides {})",
                                    OVERRIDES.join(", ")
                                )))
                            }
                        };
                        *field = v
                            .as_f64()
                            .ok_or_else(|| fail(format!("{key} = {v}: must be a number")))?;
                    }
                    SectionLayout::Spans { params, count }
                }
            };
            line.push(section, &context)?;
        }
        Ok(line)
    }

    /// Appends a section after the last one, validated like the `line` parameter (§3.2): a gap
    /// finite and > 0, spans with [`SpanParams::validate`]'s parameters and a count ≥ 1, the
    /// line's total length finite. `context` starts every error message.
    fn push(&mut self, section: SectionLayout, context: &str) -> Result<(), ModelError> {
        let fail = |msg: String| ModelError::new(format!("{context}{msg}"));
        let (length, kind) = match section {
            SectionLayout::Gap { length } => {
                require_positive("gap", length).map_err(|e| fail(e.message))?;
                (length, SectionKind::Gap { length })
            }
            SectionLayout::Spans { params, count } => {
                if count == 0 {
                    return Err(fail("spans = 0: must be an integer >= 1".into()));
                }
                params.validate(context)?;
                let shape = SpanShape::new(params);
                (count as f64 * shape.length, SectionKind::Spans { shape, count })
            }
        };
        let start = self.end;
        let end = start + length;
        if !end.is_finite() {
            return Err(fail(format!("the line's length {end} m is not finite")));
        }
        self.sections.push(Section { start, end, kind });
        self.end = end;
        Ok(())
    }

    /// The free wire at `x` (m). O(log n) in the number of sections, no allocation. A point on a
    /// section boundary belongs to the section that starts there (sections are [start, end)).
    /// NaN gives NaN values, never a panic.
    #[inline]
    pub fn wire_at(&self, x: f64) -> WirePoint {
        // NaN goes here too, where `partition_point` could not place it.
        if x.is_nan() || x < 0.0 {
            return self.default.at(x);
        }
        if x >= self.end {
            return self.default.at(x - self.end);
        }
        // sections[0].start = 0 <= x < end, so there is at least one section and i >= 1.
        let i = self.sections.partition_point(|s| s.start <= x);
        let section = &self.sections[i - 1];
        match section.kind {
            SectionKind::Spans { shape, .. } => shape.at(x - section.start),
            SectionKind::Gap { .. } => WirePoint::ABSENT,
        }
    }

    /// Positions of the supports (every span end, and both ends of each gap) in [x0, x1],
    /// increasing, without duplicates; for plots. Empty if x0 or x1 is not finite or x1 < x0.
    /// The cost is proportional to the number of supports returned.
    pub fn supports_in(&self, x0: f64, x1: f64) -> Vec<f64> {
        let mut out = Vec::new();
        if !(x0.is_finite() && x1.is_finite()) || x1 < x0 {
            return out;
        }
        let l = self.default.length;
        // Default spans before 0: supports at k·L, k ≤ 0.
        if x0 <= 0.0 {
            let mut k = (x0 / l).ceil();
            while k <= 0.0 && k * l <= x1 {
                out.push(k * l);
                k += 1.0;
            }
        }
        let first = self.sections.partition_point(|s| s.end < x0);
        for section in &self.sections[first..] {
            if section.start > x1 {
                break;
            }
            match section.kind {
                SectionKind::Spans { shape, count } => {
                    let lo = ((x0 - section.start) / shape.length).ceil().max(0.0);
                    let hi = ((x1 - section.start) / shape.length).floor().min(count as f64);
                    let mut i = lo;
                    while i <= hi {
                        // i == count reproduces `end` exactly (same expression as in `parse`).
                        out.push(section.start + i * shape.length);
                        i += 1.0;
                    }
                }
                SectionKind::Gap { .. } => out.extend([section.start, section.end]),
            }
        }
        // Default spans after the last section.
        if x1 >= self.end {
            let mut j = ((x0 - self.end) / l).ceil().max(0.0);
            while self.end + j * l <= x1 {
                out.push(self.end + j * l);
                j += 1.0;
            }
        }
        out.retain(|&x| x >= x0 && x <= x1);
        out.dedup();
        out
    }

    /// The wire-free stretches (start, end) that overlap [x0, x1], whole (not clipped), in order.
    /// A gap is [start, end): one that ends at x0 does not overlap.
    pub fn gaps_in(&self, x0: f64, x1: f64) -> Vec<(f64, f64)> {
        if x0.is_nan() || x1.is_nan() {
            return Vec::new();
        }
        let first = self.sections.partition_point(|s| s.end <= x0);
        self.sections[first..]
            .iter()
            .take_while(|s| s.start <= x1)
            .filter(|s| matches!(s.kind, SectionKind::Gap { .. }))
            .map(|s| (s.start, s.end))
            .collect()
    }
}

/// One piece of a [`Line`]: a span between two supports or a wire-free gap (for the dynamic
/// wire, which meshes the line piece by piece).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Piece {
    Span { start: f64, params: SpanParams },
    Gap { start: f64, end: f64 },
}

impl Piece {
    pub fn start(&self) -> f64 {
        match *self {
            Piece::Span { start, .. } | Piece::Gap { start, .. } => start,
        }
    }

    pub fn end(&self) -> f64 {
        match *self {
            Piece::Span { start, params } => start + params.span_length,
            Piece::Gap { end, .. } => end,
        }
    }
}

impl Line {
    /// The span or gap that holds `x` (finite), with the same [start, end) rule as
    /// [`Line::wire_at`].
    pub fn piece_at(&self, x: f64) -> Piece {
        let periodic = |origin: f64, shape: &SpanShape| {
            let k = ((x - origin) / shape.length).floor();
            Piece::Span { start: origin + k * shape.length, params: shape.params }
        };
        if x < 0.0 {
            return periodic(0.0, &self.default);
        }
        if x >= self.end {
            return periodic(self.end, &self.default);
        }
        let i = self.sections.partition_point(|s| s.start <= x);
        let section = &self.sections[i - 1];
        match section.kind {
            SectionKind::Spans { shape, count } => {
                let k = ((x - section.start) / shape.length).floor().clamp(0.0, count as f64 - 1.0);
                Piece::Span { start: section.start + k * shape.length, params: shape.params }
            }
            SectionKind::Gap { .. } => Piece::Gap { start: section.start, end: section.end },
        }
    }
}

/// `"spans"`: an integer ≥ 1 (2.0 is accepted as 2: JSON does not tell integers from reals).
fn span_count(v: &Value) -> Result<u64, String> {
    let bad = || format!("spans = {v}: must be an integer >= 1");
    if let Some(n) = v.as_u64() {
        return if n >= 1 { Ok(n) } else { Err(bad()) };
    }
    match v.as_f64() {
        Some(f) if f >= 1.0 && f.fract() == 0.0 && f < 9.0e15 => Ok(f as u64),
        _ => Err(bad()),
    }
}

/// What a [`Line`] is made of, without what is derived from it: its serialized form.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LineLayout {
    /// The spans before the first section and after the last.
    pub default: SpanParams,
    pub sections: Vec<SectionLayout>,
}

/// One section of a [`LineLayout`], as the `line` parameter gives it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum SectionLayout {
    Spans { params: SpanParams, count: u64 },
    Gap { length: f64 },
}

impl From<Line> for LineLayout {
    fn from(line: Line) -> Self {
        let sections = line
            .sections
            .iter()
            .map(|s| match s.kind {
                SectionKind::Spans { shape, count } => {
                    SectionLayout::Spans { params: shape.params, count }
                }
                SectionKind::Gap { length } => SectionLayout::Gap { length },
            })
            .collect();
        LineLayout { default: line.default.params, sections }
    }
}

impl TryFrom<LineLayout> for Line {
    type Error = ModelError;

    /// Rebuilds the line exactly as [`Line::parse`] built it (same sums, so bit-identical
    /// section ends), refusing any layout `parse` would refuse.
    fn try_from(layout: LineLayout) -> Result<Line, ModelError> {
        let mut line = Line::uniform(layout.default)?;
        for (index, section) in layout.sections.into_iter().enumerate() {
            line.push(section, &format!("line section {}: ", index + 1))?;
        }
        Ok(line)
    }
}

// ---------------------------------------------------------------------------------------------
// Contact law
// ---------------------------------------------------------------------------------------------

/// `contact_model` (§3.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ContactModel {
    /// Bilateral (thesis chapter 3): the head stays glued to the wire.
    Normal = 0,
    /// Unilateral Kelvin–Voigt (thesis chapter 4, E10): separation, flight and re-impact.
    Hybrid = 1,
}

impl ContactModel {
    /// The FMU's Integer parameter `contact_model`.
    pub fn from_i32(v: i32) -> Result<ContactModel, ModelError> {
        match v {
            0 => Ok(ContactModel::Normal),
            1 => Ok(ContactModel::Hybrid),
            _ => Err(ModelError::new(format!(
                "contact_model = {v}: must be 0 (normal) or 1 (hybrid)"
            ))),
        }
    }
}

/// Contact parameters (§3.5).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactParams {
    /// Contact damping (N·s/m), not in the thesis (E7).
    pub c_w: f64,
    /// H_cw, installation height of the wire at the supports (m).
    pub h_cw: f64,
    pub model: ContactModel,
    /// How far above its static contact point (z_head − Zc) a head may arrive where the wire
    /// begins and still catch it (m, §3.4): higher, it passes above the wire and is de-wired.
    pub capture_height: f64,
}

/// The default [`ContactParams::capture_height`] (m): the depth of a trolley shoe's groove, a
/// few centimetres (an assumption, §3.4).
pub const DEFAULT_CAPTURE_HEIGHT: f64 = 0.05;

impl Default for ContactParams {
    fn default() -> Self {
        ContactParams {
            c_w: 120.0,
            h_cw: 5.5,
            model: ContactModel::Hybrid,
            capture_height: DEFAULT_CAPTURE_HEIGHT,
        }
    }
}

impl ContactParams {
    /// Reads `c_w`, `H_cw` and `contact_model` (0 or 1, else an error); not validated.
    pub fn from_lookup(get: &mut dyn Lookup) -> Result<ContactParams, ModelError> {
        Ok(ContactParams {
            c_w: get.real("c_w")?,
            h_cw: get.real("H_cw")?,
            model: ContactModel::from_i32(get.integer("contact_model")?)?,
            capture_height: get.real("capture_height")?,
        })
    }

    /// c_w finite and ≥ 0 (0 is the thesis's undamped wire, E7), h_cw finite and > 0,
    /// capture_height finite and ≥ 0.
    pub fn validate(&self) -> Result<(), ModelError> {
        require_non_negative("c_w", self.c_w)?;
        require_non_negative("capture_height", self.capture_height)?;
        require_positive("H_cw", self.h_cw)
    }
}

/// The catenary FMU's inputs (§3.3).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ContactInputs {
    /// Position of the head along the line (m).
    pub x: f64,
    /// Travel speed (m/s).
    pub v: f64,
    /// Head displacement z4 (m, perturbation coordinate of §4.3).
    pub z_head: f64,
    /// Head velocity ż4 (m/s).
    pub v_head: f64,
    /// Static uplift of the pantograph at this wire point (N, E3.2.18).
    pub f_static: f64,
}

/// The catenary FMU's outputs (§3.3, §3.4).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ContactOutputs {
    /// Force of the wire on the head, fed back to the pantograph (N).
    pub f_applied: f64,
    /// Physical contact force, ≥ 0 (N).
    pub f_contact: f64,
    /// Spring + damper force before any clipping (N).
    pub f_raw: f64,
    /// Spring part F_static + Kc·(z_head − Zc) (N); > 0 means penetration.
    pub f_s: f64,
    /// Zc (m).
    pub z_wire: f64,
    /// Zc' (1).
    pub dz_wire: f64,
    /// v·Zc' (m/s), the vertical speed of the wire point under the moving head.
    pub v_wire: f64,
    /// Kc (N/m).
    pub k_wire: f64,
    /// Free wire height H_cw + Zc (m).
    pub h_wire: f64,
    /// Head coordinate at which contact begins here, Zc − F_static/Kc (m).
    pub z_touch: f64,
    pub wire_present: bool,
    /// F_contact > 0.
    pub contact: bool,
    /// Distance from the head to the free wire (m): max(0, −F_s/Kc) below it; F_s/Kc, the
    /// head's height above the free wire, when de-wired.
    pub gap: f64,
    /// Table 4.4.1 rank, see [`risk_rank`]; 5 when de-wired.
    pub risk: i32,
    /// The head is above the wire where there is wire (§3.4): no force, risk 5.
    pub dewired: bool,
}

/// What the contact remembers from one evaluation to the next (§3.4): whether the wire was
/// present (so that the point where it begins is seen) and whether the head is de-wired.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ContactState {
    pub wire_before: bool,
    pub dewired: bool,
}

impl ContactState {
    /// On the wire and wired: what a run that starts under the wire starts with (a pantograph
    /// initialized on the wire is at its static contact point).
    pub const WIRED: ContactState = ContactState { wire_before: true, dewired: false };

    /// The state to start from given the first outputs: wired, with the wire as found.
    pub fn start(out: &ContactOutputs) -> ContactState {
        ContactState { wire_before: out.wire_present, dewired: false }
    }

    /// The state after an evaluation that gave `out`.
    pub fn after(out: &ContactOutputs) -> ContactState {
        ContactState { wire_before: out.wire_present, dewired: out.dewired }
    }
}

/// The free wire under the head as the catenary reports it to the pantograph (§3.3): what does
/// not depend on the head. Where the wire is absent: all 0 and h_wire = H_cw.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct FreeWire {
    /// Zc (m).
    pub z_wire: f64,
    /// Zc' (1).
    pub dz_wire: f64,
    /// v·Zc' (m/s).
    pub v_wire: f64,
    /// Kc (N/m; 0 without wire).
    pub k_wire: f64,
    /// H_cw + Zc (m).
    pub h_wire: f64,
    /// The contact damping c_w where the wire is present, 0 where it is absent (N·s/m).
    pub c_wire: f64,
}

/// [`FreeWire`] at `wire` for a head travelling at `v`.
#[inline]
pub fn free_wire(wire: &WirePoint, params: &ContactParams, v: f64) -> FreeWire {
    if !wire.present {
        return FreeWire { h_wire: params.h_cw, ..FreeWire::default() };
    }
    FreeWire {
        z_wire: wire.zc,
        dz_wire: wire.slope,
        v_wire: v * wire.slope,
        k_wire: wire.kc,
        h_wire: params.h_cw + wire.zc,
        c_wire: params.c_w,
    }
}

/// The forces of the contact law (§3.3), N.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ContactForces {
    /// Spring part F_static + Kc·(z_head − Zc); > 0 means penetration.
    pub f_s: f64,
    /// F_s plus the damper c·(v_head − v_wire), before any clipping.
    pub f_raw: f64,
    /// Force of the wire on the head.
    pub f_applied: f64,
    /// Physical contact force, ≥ 0.
    pub f_contact: f64,
}

/// The contact law of §3.3 at a wire point where the wire is present (`wire.k_wire` > 0): the
/// head at `z_head`, `v_head` with static uplift `f_static`; unilateral (`Hybrid`) or bilateral
/// (`Normal`). Only `z_wire`, `k_wire`, `c_wire` and `v_wire` of `wire` are used. [`contact`]
/// and the pantograph's in-step contact coupling both evaluate the law here.
#[inline]
pub fn contact_forces(
    model: ContactModel,
    wire: &FreeWire,
    f_static: f64,
    z_head: f64,
    v_head: f64,
) -> ContactForces {
    // E3.2.20 with E4: the preload plus the wire spring; its sign is that of the penetration.
    let f_s = f_static + wire.k_wire * (z_head - wire.z_wire);
    // The damper acts on the relative normal velocity, wire slope included (E4.2.6–E4.2.9).
    let f_raw = f_s + wire.c_wire * (v_head - wire.v_wire);
    let (f_applied, f_contact) = match model {
        // Unilateral: no force at a distance (F_s ≤ 0), and the damper never pulls (max(0, ·)).
        ContactModel::Hybrid => {
            let f = if f_s > 0.0 { f_raw.max(0.0) } else { 0.0 };
            (f, f)
        }
        // Bilateral: the wire holds the head even under tension; only the push is reported.
        ContactModel::Normal => (f_raw, f_raw.max(0.0)),
    };
    ContactForces { f_s, f_raw, f_applied, f_contact }
}

/// The contact law of docs/model.md §3.3 and the gap/risk of §3.4 at one wire point, for a head
/// that is wired ([`ContactState::WIRED`]).
///
/// `wire` must come from [`Line::wire_at`] (Kc > 0 where the wire is present).
#[inline]
pub fn contact(wire: &WirePoint, params: &ContactParams, inputs: &ContactInputs) -> ContactOutputs {
    contact_from(wire, params, inputs, &ContactState::WIRED)
}

/// [`contact`] from the state of the previous evaluation (§3.4): where the wire begins, a head
/// more than `capture_height` above its static contact point (z_head − Zc) passes above the
/// wire and is de-wired; a de-wired head stays so while it is above the free wire (F_s > 0) and
/// gets no force from it: the wire never pushes a head from above. Back below the free wire it
/// is under the wire again and may rise into contact.
#[inline]
pub fn contact_from(
    wire: &WirePoint,
    params: &ContactParams,
    inputs: &ContactInputs,
    state: &ContactState,
) -> ContactOutputs {
    if !wire.present {
        // §3.3, "where the wire is absent": every force and wire quantity 0, h_wire = H_cw.
        return ContactOutputs { h_wire: params.h_cw, ..ContactOutputs::default() };
    }
    let free = free_wire(wire, params, inputs.v);
    let (zc, kc, v_wire) = (free.z_wire, free.k_wire, free.v_wire);
    let ContactForces { f_s, f_raw, mut f_applied, mut f_contact } =
        contact_forces(params.model, &free, inputs.f_static, inputs.z_head, inputs.v_head);
    let dewired = if state.wire_before {
        state.dewired && f_s > 0.0
    } else {
        inputs.z_head - zc > params.capture_height
    };
    let (gap, contact) = if dewired {
        (f_applied, f_contact) = (0.0, 0.0);
        (f_s / kc, false)
    } else {
        let contact = match params.model {
            // The head touches the wire while it presses it (F_s > 0, gap 0), even where the
            // damper's pull is clipped: separation is the head leaving the wire (§3.4).
            ContactModel::Hybrid => f_s > 0.0,
            ContactModel::Normal => f_contact > 0.0,
        };
        ((-f_s / kc).max(0.0), contact)
    };
    ContactOutputs {
        f_applied,
        f_contact,
        f_raw,
        f_s,
        z_wire: zc,
        dz_wire: free.dz_wire,
        v_wire,
        k_wire: kc,
        h_wire: free.h_wire,
        z_touch: zc - inputs.f_static / kc,
        wire_present: true,
        contact,
        gap,
        risk: if dewired { 5 } else { risk_rank(gap, contact, true) },
        dewired,
    }
}

/// Gap below which an arc is struck (thesis 4.4.2: 35 µm at trolleybus voltages), m.
pub const ARCING_GAP: f64 = 0.035e-3;

/// Table 4.4.1 as §3.4 ranks it: 0 in contact or where there is no wire; otherwise by the gap
/// (m): 1 for ≤ 0.035 mm (arcing), 2 for ≤ 7.5 mm, 3 for ≤ 12.5 mm (possible de-wirement),
/// 4 for ≤ 17.5 mm (critical), 5 above (extreme; also a NaN gap).
pub fn risk_rank(gap: f64, contact: bool, wire_present: bool) -> i32 {
    if contact || !wire_present {
        0
    } else if gap <= ARCING_GAP {
        1
    } else if gap <= 7.5e-3 {
        2
    } else if gap <= 12.5e-3 {
        3
    } else if gap <= 17.5e-3 {
        4
    } else {
        5
    }
}

// ---------------------------------------------------------------------------------------------
// Running monitors
// ---------------------------------------------------------------------------------------------

/// The running monitors of §3.4, sampled once per communication step.
///
/// Only samples with `t_end >= monitor_from` and wire present count. A wire-free stretch breaks
/// the chain of samples: entering a gap in contact is not a separation and touching down after
/// it is not a re-contact (there is no wire to separate from; the head meets the wire again at a
/// support, and the pantograph's own transient there is not an arc of the kind Table 4.4.1
/// counts). Likewise the first sample of the window only sets the reference state.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Monitors {
    /// Transitions contact → no contact.
    pub n_separations: i32,
    /// Every change of contact (each separation and each re-contact crosses the arcing band).
    pub n_arcs: i32,
    /// Time without contact (s).
    pub t_loss: f64,
    /// Time without contact with gap ≤ [`ARCING_GAP`] (s).
    pub t_arcing: f64,
    /// Largest gap (m).
    pub gap_max: f64,
    /// Contact flag of the previous counted sample; None before the window or after a gap.
    previous_contact: Option<bool>,
}

impl Monitors {
    /// Takes the outputs `out` at the end `t_end` of a communication step of length `h`. The
    /// times are sample-and-hold: the state at `t_end` stands for the whole step.
    pub fn sample(&mut self, t_end: f64, h: f64, monitor_from: f64, out: &ContactOutputs) {
        let counting = t_end >= monitor_from && out.wire_present;
        if !counting {
            self.previous_contact = None;
            return;
        }
        if let Some(previous) = self.previous_contact {
            if previous != out.contact {
                self.n_arcs += 1;
                if previous {
                    self.n_separations += 1;
                }
            }
        }
        if !out.contact {
            self.t_loss += h;
            if out.gap <= ARCING_GAP {
                self.t_arcing += h;
            }
        }
        self.gap_max = self.gap_max.max(out.gap);
        self.previous_contact = Some(out.contact);
    }
}

// ---------------------------------------------------------------------------------------------
// Tests
// ---------------------------------------------------------------------------------------------

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    /// The default span with point supports (support_width 0): E3.2.1 exactly, kinks included.
    fn point() -> SpanParams {
        SpanParams { support_width: 0.0, ..SpanParams::default() }
    }

    fn line(json: &str) -> Line {
        Line::parse(json, point()).unwrap()
    }

    fn err(json: &str) -> String {
        Line::parse(json, point()).unwrap_err().message
    }

    // --- serialized lines (FMU states) -----------------------------------------------------

    #[test]
    fn a_line_round_trips_through_its_layout_bit_for_bit() {
        let l = line(
            r#"[{"spans": 3, "span_length": 0.1}, {"gap": 0.2}, {"spans": 2, "k_max": 2500}, {"gap": 0.7}]"#,
        );
        let json = serde_json::to_string(&l).unwrap();
        let back: Line = serde_json::from_str(&json).unwrap();
        assert_eq!(back, l, "every section end rebuilt by the same sums");
        for x in [0.0, 0.15, 0.3, 0.4, 0.5, 60.0, 61.0, 1e4] {
            assert_eq!(back.wire_at(x), l.wire_at(x), "x = {x}");
        }
    }

    #[test]
    fn a_forged_layout_is_refused_not_trusted() {
        let l = line(r#"[{"spans": 2}, {"gap": 5}]"#);
        let mut layout = LineLayout::from(l);
        let refuse = |layout: &LineLayout| {
            let json = serde_json::to_string(layout).unwrap();
            serde_json::from_str::<Line>(&json).unwrap_err().to_string()
        };
        layout.sections[1] = SectionLayout::Gap { length: -1.0 };
        assert!(refuse(&layout).contains("line section 2: gap = -1: must be finite and > 0"));
        layout.sections[1] = SectionLayout::Spans { params: SpanParams::default(), count: 0 };
        assert!(refuse(&layout).contains("line section 2: spans = 0"));
        layout.sections[1] = SectionLayout::Gap { length: f64::MAX };
        layout.sections.push(SectionLayout::Gap { length: f64::MAX });
        assert!(refuse(&layout).contains("line section 3: the line's length inf m is not finite"));
        layout.sections.clear();
        layout.default.span_length = 0.0;
        assert!(refuse(&layout).contains("span_length = 0: must be finite and > 0"));
        layout.default = SpanParams { k_min: 5000.0, ..SpanParams::default() };
        assert!(refuse(&layout).contains("k_min = 5000: must be <= k_max = 3000"));
    }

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

    // --- line layout -----------------------------------------------------------------------

    #[test]
    fn layout_with_sections_gaps_and_overrides() {
        // 0–50: 2 spans of 25 m; 50–70: gap; 70–130: 2 default spans with 6.5 m of hardware;
        // 130–170: 1 span of 40 m at 2e4 N; then default spans from 170.
        let l = line(
            r#"[{"spans": 2, "span_length": 25},
                {"gap": 20},
                {"spans": 2, "hardware_length": 6.5},
                {"spans": 1, "span_length": 40, "tension": 2e4, "k_max": 2500}]"#,
        );
        let c = 9.8 * 0.95 / 2.0e4;
        assert!(close(l.wire_at(12.5).zc, -c * 12.5 * 12.5, 1e-12), "mid of a 25 m span");
        assert!(close(l.wire_at(37.5).zc, -c * 12.5 * 12.5, 1e-12));
        assert!(close(l.wire_at(25.0).kc, 3000.0, 1e-9));
        for x in [50.0, 55.0, 69.999] {
            assert_eq!(l.wire_at(x), WirePoint::ABSENT, "x = {x} is in the gap");
        }
        let w = l.wire_at(70.0);
        assert!(
            w.present && close(w.zc, 0.0, 1e-12) && close(w.kc, 3000.0, 1e-9),
            "support ends the gap"
        );
        let hw = l.wire_at(85.0);
        assert!(close(hw.kc, 1250.0, 1e-9), "hardware 6.5 m → k_min 1250 (Table 4.4.3): {}", hw.kc);
        assert!(close(l.wire_at(115.0).kc, 1250.0, 1e-9));
        assert!(close(hw.zc, -0.1047375, 1e-12), "hardware does not change the sag");
        let long = l.wire_at(150.0);
        assert!(close(long.zc, -(9.8 * 0.95 / 4.0e4) * 400.0, 1e-12), "{}", long.zc);
        assert!(close(long.kc, 1000.0, 1e-9));
        assert!(close(l.wire_at(130.0).kc, 2500.0, 1e-9), "k_max override at its support");
        // Overrides apply to their section only: defaults resume at 170.
        let after = l.wire_at(185.0);
        assert!(close(after.zc, -0.1047375, 1e-12) && close(after.kc, 1000.0, 1e-9));
        assert!(close(l.wire_at(170.0).kc, 3000.0, 1e-9));
        assert!(close(l.wire_at(-15.0).zc, -0.1047375, 1e-12), "default spans before 0");
        // Interpolated hardware (Table 4.4.3 between 1.5 and 6.5 m): 4 m → 1150 N/m, absolute.
        let hw4 = line(r#"[{"spans": 1, "hardware_length": 4, "k_min": 1200}]"#);
        assert!(
            close(hw4.wire_at(15.0).kc, 1150.0, 1e-9) && close(hw4.wire_at(45.0).kc, 1000.0, 1e-9)
        );

        assert_eq!(
            l.supports_in(-31.0, 200.0),
            vec![-30.0, 0.0, 25.0, 50.0, 70.0, 100.0, 130.0, 170.0, 200.0]
        );
        assert_eq!(l.supports_in(26.0, 99.0), vec![50.0, 70.0]);
        assert_eq!(l.supports_in(51.0, 69.0), Vec::<f64>::new());
        assert_eq!(l.supports_in(1.0, 0.0), Vec::<f64>::new());
        assert_eq!(l.supports_in(f64::NEG_INFINITY, 0.0), Vec::<f64>::new());
        assert_eq!(l.gaps_in(0.0, 1000.0), vec![(50.0, 70.0)]);
        assert_eq!(l.gaps_in(60.0, 60.0), vec![(50.0, 70.0)]);
        assert_eq!(l.gaps_in(70.0, 80.0), Vec::<(f64, f64)>::new());
        assert_eq!(l.gaps_in(0.0, 49.0), Vec::<(f64, f64)>::new());
        assert_eq!(l.gaps_in(-10.0, 50.0), vec![(50.0, 70.0)]);
    }

    #[test]
    fn a_line_starting_or_ending_with_a_gap() {
        let l = line(r#"[{"gap": 5}, {"spans": 1}, {"gap": 2.5}]"#);
        assert!(!l.wire_at(0.0).present && !l.wire_at(4.9).present);
        assert!(l.wire_at(5.0).present && l.wire_at(34.9).present);
        assert!(!l.wire_at(35.0).present && !l.wire_at(37.4).present);
        assert!(l.wire_at(37.5).present && close(l.wire_at(52.5).zc, -0.1047375, 1e-12));
        assert_eq!(l.supports_in(-1.0, 70.0), vec![0.0, 5.0, 35.0, 37.5, 67.5]);
        assert_eq!(l.gaps_in(-100.0, 100.0), vec![(0.0, 5.0), (35.0, 37.5)]);
    }

    #[test]
    fn empty_and_trivial_lines_are_uniform() {
        let uniform = Line::uniform(point()).unwrap();
        assert_eq!(line(""), uniform);
        assert_eq!(line("  \n\t"), uniform);
        assert_eq!(line("[]").wire_at(15.0), uniform.wire_at(15.0));
        assert_eq!(line(r#"[{"spans": 2.0}]"#).supports_in(0.0, 60.0), vec![0.0, 30.0, 60.0]);
        // Defaults with hardware carry it into the default spans too.
        let d = SpanParams { hardware_length: 10.0, ..SpanParams::default() };
        assert!(close(Line::parse("", d).unwrap().wire_at(15.0).kc, 1500.0, 1e-9));
    }

    #[test]
    fn malformed_lines_name_the_section() {
        let e = err(r#"[{"spans": 1}, {"spans": 0}]"#);
        assert_eq!(e, r#"line section 2 ({"spans":0}): spans = 0: must be an integer >= 1"#);
        assert!(
            err(r#"[{"spans": 1.5}]"#).starts_with("line section 1 ({\"spans\":1.5}): spans = 1.5")
        );
        assert!(err(r#"[{"spans": -2}]"#).contains("line section 1"));
        assert!(err(r#"[{"spans": "3"}]"#).contains("spans = \"3\": must be an integer >= 1"));
        let e = err(r#"[{"spans": 1}, {"spans": 2, "gap": 3}]"#);
        assert!(e.starts_with("line section 2 (") && e.contains("both"), "{e}");
        let e = err(r#"[{"span_length": 20}]"#);
        assert!(e.starts_with("line section 1 ({\"span_length\":20}): needs"), "{e}");
        let e = err(r#"[{"spans": 1}, {"spans": 1}, {"spans": 1, "tensoin": 5}]"#);
        assert!(e.starts_with("line section 3 (") && e.contains("unknown key \"tensoin\""), "{e}");
        let e = err(r#"[{"gap": 10, "k_min": 5}]"#);
        assert!(e.contains("unknown key \"k_min\""), "{e}");
        let e = err(r#"[{"gap": 0}]"#);
        assert_eq!(e, r#"line section 1 ({"gap":0}): gap = 0: must be finite and > 0"#);
        let e = err(r#"[{"gap": "wide"}]"#);
        assert!(e.contains("gap = \"wide\": must be a number"), "{e}");
        let e = err(r#"[{"spans": 1, "k_min": -5}]"#);
        assert_eq!(
            e,
            r#"line section 1 ({"k_min":-5,"spans":1}): k_min = -5: must be finite and > 0"#
        );
        let e = err(r#"[{"spans": 1}, {"spans": 1, "k_min": 4000}]"#);
        assert!(
            e.starts_with("line section 2") && e.contains("k_min = 4000: must be <= k_max = 3000"),
            "{e}"
        );
        let e = err(r#"[{"spans": 1, "rho": null}]"#);
        assert!(e.contains("rho = null: must be a number"), "{e}");
        assert!(err(r#"[{"spans": 1}, 7]"#).starts_with("line section 2 (7): must be an object"));
        assert!(err(r#"{"spans": 1}"#).starts_with("line: must be a JSON array"));
        assert!(err(r#"[{"spans": 1"#).starts_with("line: not valid JSON"));
        // Bad defaults are reported even for an empty line.
        let bad = SpanParams { rho: 0.0, ..SpanParams::default() };
        assert_eq!(Line::parse("", bad).unwrap_err().message, "rho = 0: must be finite and > 0");
    }

    // --- contact law -----------------------------------------------------------------------

    fn mid_span() -> WirePoint {
        Line::uniform(SpanParams::default()).unwrap().wire_at(15.0)
    }

    fn inputs(z_head: f64, v_head: f64) -> ContactInputs {
        ContactInputs { x: 15.0, v: 20.0, z_head, v_head, f_static: 75.0 }
    }

    #[test]
    fn hybrid_in_contact_is_spring_plus_damper() {
        let w = mid_span();
        let p = ContactParams::default();
        // 1 mm above the free-wire sag, moving up at 0.1 m/s; mid-span slope 0 → v_wire = 0.
        let o = contact(&w, &p, &inputs(w.zc + 1e-3, 0.1));
        assert!(close(o.f_s, 75.0 + 1000.0 * 1e-3, 1e-9));
        assert!(close(o.f_raw, 76.0 + 120.0 * 0.1, 1e-9));
        assert_eq!((o.f_applied, o.f_contact), (o.f_raw, o.f_raw));
        assert!(o.contact && o.wire_present && o.risk == 0 && o.gap == 0.0);
        assert!(close(o.h_wire, 5.5 - 0.1047375, 1e-12));
        assert!(close(o.z_touch, w.zc - 0.075, 1e-12));
        assert_eq!((o.z_wire, o.k_wire), (w.zc, w.kc));
    }

    #[test]
    fn slope_enters_the_relative_velocity() {
        let w = Line::uniform(point()).unwrap().wire_at(0.0);
        let p = ContactParams::default();
        let o = contact(
            &w,
            &p,
            &ContactInputs { x: 0.0, v: 20.0, z_head: 0.0, v_head: 0.0, f_static: 75.0 },
        );
        assert!(close(o.dz_wire, -0.013965, 1e-9));
        assert!(close(o.v_wire, -0.2793, 1e-9));
        // Head at rest while the wire point drops at 0.279 m/s: the damper presses.
        assert!(close(o.f_raw, 75.0 + 120.0 * 0.2793, 1e-9));
    }

    #[test]
    fn hybrid_releases_and_normal_holds() {
        let w = mid_span();
        let hybrid = ContactParams::default();
        let normal = ContactParams { model: ContactModel::Normal, ..ContactParams::default() };
        // Head 5 cm below z_touch, falling: F_s = 75 − 1000·0.125 = −50 N.
        let i = inputs(w.zc - 0.125, -0.2);
        let h = contact(&w, &hybrid, &i);
        assert!(close(h.f_s, -50.0, 1e-9) && close(h.f_raw, -74.0, 1e-9));
        assert_eq!((h.f_applied, h.f_contact), (0.0, 0.0), "no force at a distance");
        assert!(!h.contact && close(h.gap, 0.05, 1e-12) && h.risk == 5);
        let n = contact(&w, &normal, &i);
        assert!(close(n.f_applied, -74.0, 1e-9), "bilateral: the wire pulls the head");
        assert_eq!(n.f_contact, 0.0);
        assert!(!n.contact && close(n.gap, 0.05, 1e-12));
        // Touching (F_s > 0) but separating fast enough that F_raw < 0: hybrid gives 0, no
        // tension; the head still presses the wire (gap 0), so it is in contact: no separation,
        // no arc, no loss (§3.4, issue 15 item 4).
        let i = inputs(w.zc, -1.0);
        let h = contact(&w, &hybrid, &i);
        assert!(close(h.f_s, 75.0, 1e-9) && close(h.f_raw, -45.0, 1e-9));
        assert_eq!((h.f_applied, h.f_contact, h.gap, h.risk), (0.0, 0.0, 0.0, 0));
        assert!(h.contact);
        let n = contact(&w, &normal, &i);
        assert!(close(n.f_applied, -45.0, 1e-9) && n.f_contact == 0.0 && n.risk == 1);
        // In contact both models agree.
        let i = inputs(w.zc + 0.01, 0.3);
        assert_eq!(contact(&w, &hybrid, &i), contact(&w, &normal, &i));
    }

    #[test]
    fn a_head_arriving_above_the_wire_is_dewired_and_never_pushed_down() {
        // The wire begins at a support after a gap (x = 30): the head arrives 1.8 m above it.
        let l = line(r#"[{"gap": 30}]"#);
        let p = ContactParams::default();
        let w = l.wire_at(30.0);
        let mut state = ContactState { wire_before: false, dewired: false };
        let high = ContactInputs { x: 30.0, v: 14.0, z_head: 1.8, v_head: 0.0, f_static: 88.8 };
        let o = contact_from(&w, &p, &high, &state);
        assert!(o.dewired && !o.contact && o.risk == 5, "{o:?}");
        assert_eq!((o.f_applied, o.f_contact), (0.0, 0.0), "the wire never pushes from above");
        // gap: the head's height above the free wire, F_s/Kc = 1.8 + 88.8/3000.
        assert!(close(o.gap, 1.8 + 88.8 / 3000.0, 1e-12), "{}", o.gap);
        assert!(o.f_raw > 5000.0, "the raw law would have pushed it down with {} N", o.f_raw);
        state = ContactState::after(&o);
        // It stays de-wired while above the free wire, even coming down to touch it...
        let lower = ContactInputs { z_head: 0.0, x: 31.0, ..high };
        let o = contact_from(&l.wire_at(31.0), &p, &lower, &state);
        assert!(o.dewired && o.f_applied == 0.0 && o.risk == 5);
        state = ContactState::after(&o);
        // ...and is under the wire again once below it (F_s ≤ 0): then ordinary contact.
        let under = ContactInputs { z_head: -0.2, x: 32.0, ..high };
        let o = contact_from(&l.wire_at(32.0), &p, &under, &state);
        assert!(!o.dewired && !o.contact && o.gap > 0.1 && o.risk == 5, "{o:?}");
        state = ContactState::after(&o);
        let w33 = l.wire_at(33.0);
        let touching = ContactInputs { z_head: w33.zc + 0.001, x: 33.0, ..high };
        let o = contact_from(&w33, &p, &touching, &state);
        assert!(!o.dewired && o.contact && o.f_applied > 88.0);
        // A head arriving within capture_height of its static contact point catches the wire.
        let fresh = ContactState { wire_before: false, dewired: false };
        let near = ContactInputs { z_head: 0.049, ..high };
        assert!(!contact_from(&w, &p, &near, &fresh).dewired);
        let above = ContactInputs { z_head: 0.051, ..high };
        assert!(contact_from(&w, &p, &above, &fresh).dewired);
        // Without wire nothing is de-wired, and the state says so.
        let gap = contact_from(&l.wire_at(10.0), &p, &high, &ContactState::WIRED);
        assert!(!gap.dewired && ContactState::after(&gap) == fresh);
        // The bilateral model is de-wired the same way (no wire holds a head above it).
        let normal = ContactParams { model: ContactModel::Normal, ..p };
        assert!(contact_from(&w, &normal, &high, &fresh).dewired);
    }

    #[test]
    fn z_touch_is_where_the_spring_force_vanishes() {
        let line = Line::uniform(SpanParams::default()).unwrap();
        let p = ContactParams::default();
        for x in [0.0, 4.0, 15.0, 29.0] {
            let w = line.wire_at(x);
            let i = ContactInputs { x, v: 0.0, z_head: 0.0, v_head: 0.0, f_static: 74.3 };
            let z_touch = contact(&w, &p, &i).z_touch;
            let at = contact(&w, &p, &ContactInputs { z_head: z_touch, ..i });
            assert!(close(at.f_s, 0.0, 1e-12), "x = {x}: {}", at.f_s);
            assert!(at.gap < 1e-15);
            // A micrometre below: no force; a micrometre above: Kc·1e-6 of contact force.
            let below = contact(&w, &p, &ContactInputs { z_head: z_touch - 1e-6, ..i });
            assert!(below.f_applied == 0.0 && !below.contact && close(below.gap, 1e-6, 1e-12));
            let above = contact(&w, &p, &ContactInputs { z_head: z_touch + 1e-6, ..i });
            assert!(above.contact && close(above.f_contact, w.kc * 1e-6, 1e-9));
        }
    }

    #[test]
    fn gap_stretch_outputs_exactly_as_specified() {
        let l = line(r#"[{"spans": 1}, {"gap": 10}]"#);
        let w = l.wire_at(35.0);
        for model in [ContactModel::Hybrid, ContactModel::Normal] {
            let p = ContactParams { model, ..ContactParams::default() };
            let o = contact(
                &w,
                &p,
                &ContactInputs { x: 35.0, v: 20.0, z_head: -0.3, v_head: 2.0, f_static: 74.3 },
            );
            let expected = ContactOutputs {
                f_applied: 0.0,
                f_contact: 0.0,
                f_raw: 0.0,
                f_s: 0.0,
                z_wire: 0.0,
                dz_wire: 0.0,
                v_wire: 0.0,
                k_wire: 0.0,
                h_wire: 5.5,
                z_touch: 0.0,
                wire_present: false,
                contact: false,
                gap: 0.0,
                risk: 0,
                dewired: false,
            };
            assert_eq!(o, expected);
        }
    }

    #[test]
    fn risk_bands_at_each_threshold() {
        assert_eq!(risk_rank(0.0, true, true), 0);
        assert_eq!(risk_rank(1.0, true, true), 0, "in contact");
        assert_eq!(risk_rank(1.0, false, false), 0, "no wire");
        for (gap, rank) in [
            (0.0, 1),
            (0.035e-3, 1),
            (0.0351e-3, 2),
            (7.5e-3, 2),
            (7.5001e-3, 3),
            (12.5e-3, 3),
            (12.5001e-3, 4),
            (17.5e-3, 4),
            (17.5001e-3, 5),
            (0.3, 5),
        ] {
            assert_eq!(risk_rank(gap, false, true), rank, "gap {gap} m");
        }
        assert_eq!(risk_rank(ARCING_GAP, false, true), 1);
        // The band reaches the contact output: 10 mm below z_touch at mid-span.
        let w = mid_span();
        let o = contact(&w, &ContactParams::default(), &inputs(w.zc - 0.075 - 0.010, 0.0));
        assert!(close(o.gap, 0.010, 1e-12) && o.risk == 3, "{o:?}");
    }

    #[test]
    fn contact_model_from_integer() {
        assert_eq!(ContactModel::from_i32(0).unwrap(), ContactModel::Normal);
        assert_eq!(ContactModel::from_i32(1).unwrap(), ContactModel::Hybrid);
        assert_eq!(
            ContactModel::from_i32(2).unwrap_err().message,
            "contact_model = 2: must be 0 (normal) or 1 (hybrid)"
        );
        assert_eq!(ContactModel::Hybrid as i32, 1);
        assert!(ContactParams::default().validate().is_ok());
        assert_eq!(
            ContactParams { c_w: -1.0, ..ContactParams::default() }.validate().unwrap_err().message,
            "c_w = -1: must be finite and >= 0"
        );
    }

    // --- monitors --------------------------------------------------------------------------

    fn out(contact: bool, gap: f64, wire_present: bool) -> ContactOutputs {
        ContactOutputs { contact, gap, wire_present, ..ContactOutputs::default() }
    }

    #[test]
    fn monitors_count_a_scripted_sequence() {
        let h = 1e-3;
        // (contact, gap): C C S(arc band) S S C C S C
        let script = [
            (true, 0.0),
            (true, 0.0),
            (false, 0.0),
            (false, 0.004),
            (false, 0.013),
            (true, 0.0),
            (true, 0.0),
            (false, 2e-5),
            (true, 0.0),
        ];
        let mut m = Monitors::default();
        for (i, &(c, g)) in script.iter().enumerate() {
            m.sample((i + 1) as f64 * h, h, 0.0, &out(c, g, true));
        }
        assert_eq!(m.n_separations, 2);
        assert_eq!(m.n_arcs, 4);
        assert!(close(m.t_loss, 4.0 * h, 1e-15), "{}", m.t_loss);
        assert!(close(m.t_arcing, 2.0 * h, 1e-15), "{}", m.t_arcing);
        assert_eq!(m.gap_max, 0.013);
    }

    #[test]
    fn monitors_ignore_before_monitor_from_and_gaps() {
        let h = 1e-3;
        let mut m = Monitors::default();
        // Before monitor_from = 0.005: separations and huge gaps do not count.
        for (i, c) in [true, false, true, false].into_iter().enumerate() {
            m.sample((i + 1) as f64 * h, h, 0.005, &out(c, if c { 0.0 } else { 0.5 }, true));
        }
        assert_eq!(m, Monitors::default());
        // From t = 5 ms: the first sample (no contact) only sets the reference, but its step is
        // time without contact.
        m.sample(0.005, h, 0.005, &out(false, 0.001, true));
        assert_eq!((m.n_separations, m.n_arcs), (0, 0));
        assert!(close(m.t_loss, h, 1e-15));
        m.sample(0.006, h, 0.005, &out(true, 0.0, true)); // re-contact: an arc
        assert_eq!((m.n_separations, m.n_arcs), (0, 1));
        // In contact into a gap, out of contact on the wire after it: neither a separation nor
        // an arc, and the wire-free time is not contact loss.
        m.sample(0.007, h, 0.005, &out(false, 0.0, false));
        m.sample(0.008, h, 0.005, &out(false, 0.0, false));
        m.sample(0.009, h, 0.005, &out(false, 0.002, true));
        assert_eq!((m.n_separations, m.n_arcs), (0, 1));
        assert!(close(m.t_loss, 2.0 * h, 1e-15) && m.t_arcing == 0.0);
        m.sample(0.010, h, 0.005, &out(true, 0.0, true)); // a real re-contact after the gap
        m.sample(0.011, h, 0.005, &out(true, 0.0, false)); // gap again, contact flag ignored
        m.sample(0.012, h, 0.005, &out(true, 0.0, true)); // wire again, in contact: nothing
        assert_eq!((m.n_separations, m.n_arcs), (0, 2));
        assert_eq!(m.gap_max, 0.002);
    }

    #[test]
    fn state_survives_serialization() {
        let mut m = Monitors::default();
        m.sample(1.0, 1e-3, 0.0, &out(true, 0.0, true));
        let json = serde_json::to_string(&m).unwrap();
        let mut back: Monitors = serde_json::from_str(&json).unwrap();
        back.sample(1.001, 1e-3, 0.0, &out(false, 0.001, true));
        assert_eq!(back.n_separations, 1, "the previous contact flag is part of the state");
        let l = line(r#"[{"spans": 1}, {"gap": 3}]"#);
        // serde_json may round the last bit of a float (postcard, used for FMU states, does not).
        let back: Line = serde_json::from_str(&serde_json::to_string(&l).unwrap()).unwrap();
        for x in [-7.0, 0.0, 12.0, 31.0, 40.0, 1e4] {
            let (a, b) = (back.wire_at(x), l.wire_at(x));
            assert!(
                a.present == b.present && close(a.zc, b.zc, 1e-15) && close(a.kc, b.kc, 1e-9),
                "x = {x}"
            );
        }
        assert_eq!(back.supports_in(-30.0, 100.0), l.supports_in(-30.0, 100.0));
    }
}
