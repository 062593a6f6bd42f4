//! The report's figures: stacked panels of line series over a common x axis (plotters, the
//! font of [`crate::observer::plots::ensure_font`]).

use std::path::Path;

use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::observer::plots::{ensure_font, PlotError, FONT, PALETTE};

const WIDTH: u32 = 1200;
const PANEL_HEIGHT: u32 = 330;
const TITLE_HEIGHT: u32 = 40;

/// One series: label and points (x, y).
pub struct Line {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

impl Line {
    /// The points of `x`, `y` with x in [x0, x1], shifted by −`shift` in x.
    pub fn cropped(label: &str, x: &[f64], y: &[f64], x0: f64, x1: f64, shift: f64) -> Line {
        let points = x
            .iter()
            .zip(y)
            .filter(|(a, _)| **a >= x0 && **a <= x1)
            .map(|(a, b)| (a - shift, *b))
            .collect();
        Line { label: label.into(), points }
    }
}

/// One panel.
pub struct Panel {
    pub y_label: String,
    pub lines: Vec<Line>,
}

/// A figure: title, x label, panels stacked, dashed vertical markers and shaded x bands.
pub struct Stack<'a> {
    pub title: &'a str,
    pub x_label: &'a str,
    pub panels: Vec<Panel>,
    pub markers: Vec<f64>,
    pub shaded: Vec<(f64, f64)>,
}

/// At most ~4 points per pixel column (first, min, max, last), peaks kept.
fn decimate(points: &[(f64, f64)], x0: f64, x1: f64, columns: usize) -> Vec<(f64, f64)> {
    if points.len() <= 4 * columns || x1 <= x0 {
        return points.to_vec();
    }
    let scale = columns as f64 / (x1 - x0);
    let mut out = Vec::with_capacity(4 * columns + 4);
    let mut start = 0;
    while start < points.len() {
        let c = ((points[start].0 - x0) * scale) as i64;
        let mut end = start;
        while end + 1 < points.len() && ((points[end + 1].0 - x0) * scale) as i64 == c {
            end += 1;
        }
        let slice = &points[start..=end];
        let (mut lo, mut hi) = (0, 0);
        for (k, p) in slice.iter().enumerate() {
            if p.1 < slice[lo].1 {
                lo = k;
            }
            if p.1 > slice[hi].1 {
                hi = k;
            }
        }
        let mut idx = [0, lo, hi, slice.len() - 1];
        idx.sort_unstable();
        let mut last = usize::MAX;
        for k in idx {
            if k != last {
                out.push(slice[k]);
                last = k;
            }
        }
        start = end + 1;
    }
    out
}

fn range(it: impl Iterator<Item = f64>) -> (f64, f64) {
    let (a, b) = it
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !a.is_finite() {
        (0.0, 1.0)
    } else if b > a {
        let m = 0.05 * (b - a);
        (a - m, b + m)
    } else {
        let m = if a == 0.0 { 1.0 } else { 0.05 * a.abs() };
        (a - m, a + m)
    }
}

/// Draws the figure into `path` (PNG, 1200 px wide, 330 px per panel).
pub fn stack(path: &Path, fig: &Stack) -> Result<(), PlotError> {
    ensure_font()?;
    draw(path, fig).map_err(|e| PlotError(format!("{}: {e}", path.display())))
}

fn draw(path: &Path, fig: &Stack) -> Result<(), PlotError> {
    let height = TITLE_HEIGHT + PANEL_HEIGHT * fig.panels.len().max(1) as u32;
    let root = BitMapBackend::new(path, (WIDTH, height)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(fig.title, (FONT, 24).into_font().style(FontStyle::Bold))?;
    let areas = root.split_evenly((fig.panels.len().max(1), 1));
    let (x0, x1) = {
        let (a, b) = range(
            fig.panels
                .iter()
                .flat_map(|p| p.lines.iter())
                .flat_map(|l| l.points.iter().map(|p| p.0)),
        );
        let pad = 0.05 / 1.1 * (b - a);
        (a + pad, b - pad)
    };
    for (k, (panel, area)) in fig.panels.iter().zip(areas.iter()).enumerate() {
        let data: Vec<Vec<(f64, f64)>> =
            panel.lines.iter().map(|l| decimate(&l.points, x0, x1, 1100)).collect();
        let (y0, y1) = range(data.iter().flatten().map(|p| p.1));
        let last = k + 1 == fig.panels.len();
        let mut chart = ChartBuilder::on(area)
            .margin(10)
            .margin_right(24)
            .x_label_area_size(if last { 48 } else { 26 })
            .y_label_area_size(86)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        let mut mesh = chart.configure_mesh();
        mesh.y_desc(panel.y_label.as_str())
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 17))
            .x_labels(14)
            .y_labels(7)
            .bold_line_style(RGBColor(210, 210, 210))
            .light_line_style(RGBColor(240, 240, 240));
        if last {
            mesh.x_desc(fig.x_label);
        }
        mesh.draw()?;
        let band = RGBAColor(255, 140, 0, 0.16);
        for &(a, b) in &fig.shaded {
            let (a, b) = (a.max(x0), b.min(x1));
            if b > a {
                chart.draw_series(std::iter::once(Rectangle::new(
                    [(a, y0), (b, y1)],
                    band.filled(),
                )))?;
            }
        }
        for &m in fig.markers.iter().filter(|m| **m >= x0 && **m <= x1) {
            chart.draw_series(DashedLineSeries::new(
                vec![(m, y0), (m, y1)],
                6,
                5,
                RGBColor(150, 150, 150).stroke_width(1),
            ))?;
        }
        for (i, (line, pts)) in panel.lines.iter().zip(&data).enumerate() {
            let style = PALETTE[i % PALETTE.len()].stroke_width(2);
            chart
                .draw_series(LineSeries::new(pts.iter().copied(), style))?
                .label(line.label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], style));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(120, 120, 120))
            .label_font((FONT, 15))
            .draw()?;
    }
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_extremes() {
        let pts: Vec<(f64, f64)> = (0..100_000)
            .map(|i| (i as f64, if i == 4321 { 9.0 } else { (i as f64 * 0.01).sin() }))
            .collect();
        let d = decimate(&pts, 0.0, 99_999.0, 1000);
        assert!(d.len() <= 4100);
        assert!(d.iter().any(|p| p.1 == 9.0));
        assert!(d.windows(2).all(|w| w[1].0 >= w[0].0));
    }
}
