//! The line layout along x (docs/model.md §3.2): sections of spans and wire-free gaps, the free
//! wire at any x, the supports and gaps in a range, and the serialized form [`LineLayout`] that
//! FMU states carry.

use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::span::{SpanParams, SpanShape, WirePoint};
use crate::error::{require_positive, ModelError};
use crate::param_table::Param;
use crate::params::Lookup;

crate::parameters! {
    /// The `line` parameter: the layout's sections as JSON ([`Line::parse`]); the spans'
    /// defaults are [`SpanParams`].
    #[derive(Debug, Clone, PartialEq)]
    pub struct LineParams {
        pub line: String = Param::string("line", "").describe("Line layout (JSON list of {\"spans\":N,...overrides} and {\"gap\":m}); empty: identical spans"),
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
    /// validated) and the `line` string ([`LineParams`], [`Line::parse`]).
    pub fn from_lookup(get: &mut dyn Lookup) -> Result<Line, ModelError> {
        let spans = SpanParams::from_lookup(get)?;
        spans.validate("")?;
        Line::parse(&LineParams::from_lookup(get)?.line, spans)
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
        match self.shape_at(x) {
            Some((shape, d)) => shape.at(d),
            None => WirePoint::ABSENT,
        }
    }

    /// dKc/dx at `x` (N/m²; 0 in a gap): E3.2.2's cosine differentiated, for Model Exchange's
    /// indicator of the gap's rate (docs/model.md §3.8).
    pub fn stiffness_slope(&self, x: f64) -> f64 {
        self.shape_at(x).map_or(0.0, |(shape, d)| shape.kc_slope(d))
    }

    /// The span shape that holds `x` and the distance of `x` from the support it counts from;
    /// `None` in a gap. The same [start, end) rule as [`Line::piece_at`].
    #[inline]
    fn shape_at(&self, x: f64) -> Option<(&SpanShape, f64)> {
        // NaN goes here too, where `partition_point` could not place it.
        if x.is_nan() || x < 0.0 {
            return Some((&self.default, x));
        }
        if x >= self.end {
            return Some((&self.default, x - self.end));
        }
        // sections[0].start = 0 <= x < end, so there is at least one section and i >= 1.
        let i = self.sections.partition_point(|s| s.start <= x);
        let section = &self.sections[i - 1];
        match &section.kind {
            SectionKind::Spans { shape, .. } => Some((shape, x - section.start)),
            SectionKind::Gap { .. } => None,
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

impl Line {
    /// The stretch [a, b) of the line around `x` (finite) over which the free wire is smooth:
    /// a gap, or the part of a span between its support fillets' ends (E13), where Zc's
    /// curvature jumps, and the supports, where the span (and so Kc, Zc) may change or the
    /// wire end. For a head moving backwards (`v` < 0) exactly at a corner, the stretch behind
    /// it. Model Exchange's event indicators are the head's distances to both ends
    /// (docs/model.md §3.8).
    pub fn smooth_stretch(&self, x: f64, v: f64) -> (f64, f64) {
        let around = |x: f64| {
            let piece = self.piece_at(x);
            let (start, end) = (piece.start(), piece.end());
            let half = match piece {
                Piece::Span { params, .. } => 0.5 * params.support_width,
                Piece::Gap { .. } => 0.0,
            };
            let corners = [start, start + half, end - half, end];
            let next = corners[1..].iter().position(|&c| c > x).map_or(3, |i| i + 1);
            (corners[next - 1].min(x), corners[next].max(x))
        };
        let (a, b) = around(x);
        if v < 0.0 && x == a {
            (around(a - a.abs().max(1.0) * f64::EPSILON).0, a)
        } else {
            (a, b)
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

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use crate::catenary::*;

    // --- serialized lines (FMU states) -----------------------------------------------------

    #[test]
    fn smooth_stretches_end_at_every_corner_of_the_wire() {
        // A span (support fillets 0.25 m either side of a support), a 5 m gap, a span again;
        // point supports (support_width 0) after it.
        let l = line(
            r#"[{"spans": 1, "support_width": 0.5}, {"gap": 5}, {"spans": 1, "support_width": 0.5}]"#,
        );
        let cases = [
            (10.0, 1.0, (0.25, 29.75)),
            (0.1, 1.0, (0.0, 0.25)),
            (29.9, 1.0, (29.75, 30.0)),
            (31.0, 1.0, (30.0, 35.0)),
            (35.0, 1.0, (35.0, 35.25)),
            // Backwards exactly at a corner: the stretch behind the head.
            (35.0, -1.0, (30.0, 35.0)),
            (0.25, -1.0, (0.0, 0.25)),
            // Point supports: the whole span is one stretch.
            (80.0, 1.0, (65.0, 95.0)),
        ];
        for (x, v, expected) in cases {
            assert_eq!(l.smooth_stretch(x, v), expected, "x = {x}, v = {v}");
        }
        // Between two corners Zc' is one smooth function: its finite-difference curvature does
        // not jump (it does across a fillet's end).
        let curvature = |x: f64| {
            let h = 1e-4;
            (l.wire_at(x + h).slope - l.wire_at(x - h).slope) / (2.0 * h)
        };
        assert!((curvature(0.1) - curvature(0.2)).abs() < 1e-9);
        assert!((curvature(0.2) - curvature(0.3)).abs() > 1e-4);
    }

    #[test]
    fn stiffness_slope_is_the_derivative_of_kc() {
        let l = line(r#"[{"spans": 1}, {"gap": 5}, {"spans": 2, "k_max": 2500}]"#);
        for x in [-7.0, 3.0, 14.0, 22.0, 40.0, 71.0, 200.0] {
            let h = 1e-5;
            let numeric = (l.wire_at(x + h).kc - l.wire_at(x - h).kc) / (2.0 * h);
            assert!((l.stiffness_slope(x) - numeric).abs() < 1e-4, "x = {x}: {numeric}");
        }
        assert_eq!(l.stiffness_slope(32.0), 0.0, "no wire in the gap");
        assert!(l.stiffness_slope(7.5) < -100.0, "Kc falls from the support to mid-span");
    }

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
}
