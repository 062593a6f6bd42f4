//! PNG figures: time/position series and the risk map.
//!
//! Drawn with `plotters` (bitmap backend, PNG encoder) and its `ab_glyph` text renderer, so no
//! system font library (fontconfig/freetype) is needed at build or run time. The TrueType font
//! is loaded once at run time from `$ACTCCS_FONT` if set, else from
//! `/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf` (Debian package `fonts-dejavu-core`);
//! a missing font is a [`PlotError`] saying so.

use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{register_font, FontStyle};

/// Environment variable naming a .ttf file to use instead of DejaVu Sans.
pub const FONT_ENV: &str = "ACTCCS_FONT";
/// Where Debian's fonts-dejavu-core puts its fonts.
pub const DEJAVU_DIR: &str = "/usr/share/fonts/truetype/dejavu";

/// The font family every figure uses (registered by `ensure_font`).
pub const FONT: &str = "sans-serif";
const LINE_SIZE: (u32, u32) = (1200, 600);
const HEAT_SIZE: (u32, u32) = (1200, 700);

/// Distinct series colours (the "tab10" palette).
pub const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlotError(pub String);

impl fmt::Display for PlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for PlotError {}

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for PlotError {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        PlotError(e.to_string())
    }
}

pub struct Series<'a> {
    pub label: &'a str,
    pub x: &'a [f64],
    pub y: &'a [f64],
}

pub struct Figure<'a> {
    pub title: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub series: Vec<Series<'a>>,
    /// e.g. support positions, drawn as thin dashed grey lines
    pub vertical_markers: &'a [f64],
    /// e.g. wire-free stretches (x_from, x_to), drawn as light bands
    pub shaded: &'a [(f64, f64)],
}

/// Register the font with plotters once per process.
pub fn ensure_font() -> Result<(), PlotError> {
    static LOADED: OnceLock<Result<(), String>> = OnceLock::new();
    LOADED.get_or_init(load_fonts).clone().map_err(PlotError)
}

fn load_fonts() -> Result<(), String> {
    let from_env = std::env::var_os(FONT_ENV).map(PathBuf::from);
    let regular = from_env.clone().unwrap_or_else(|| Path::new(DEJAVU_DIR).join("DejaVuSans.ttf"));
    register(&regular, FontStyle::Normal).map_err(|e| {
        format!(
            "{e}; install the Debian package fonts-dejavu-core (apt-get install fonts-dejavu-core) \
             or set {FONT_ENV} to a TrueType font file"
        )
    })?;
    if from_env.is_none() {
        // Bold titles when available; plotters falls back to the regular face otherwise.
        let _ = register(&Path::new(DEJAVU_DIR).join("DejaVuSans-Bold.ttf"), FontStyle::Bold);
    }
    Ok(())
}

fn register(path: &Path, style: FontStyle) -> Result<(), String> {
    let bytes = std::fs::read(path)
        .map_err(|e| format!("cannot read the plot font {}: {e}", path.display()))?;
    // plotters keeps fonts for the life of the process; this runs at most once per style.
    let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
    register_font(FONT, style, bytes)
        .map_err(|_| format!("{} is not a usable TrueType/OpenType font", path.display()))
}

fn with_path<T>(path: &Path, r: Result<T, PlotError>) -> Result<T, PlotError> {
    r.map_err(|e| PlotError(format!("{}: {e}", path.display())))
}

/// Finite (min, max) of an iterator, None if it has no finite value.
fn finite_range(it: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    it.filter(|v| v.is_finite())
        .fold(None, |acc, v| Some(acc.map_or((v, v), |(a, b): (f64, f64)| (a.min(v), b.max(v)))))
}

/// Widen a degenerate range and add a relative margin.
fn padded(r: Option<(f64, f64)>, pad: f64) -> (f64, f64) {
    let (a, b) = r.unwrap_or((0.0, 1.0));
    if b > a {
        let m = (b - a) * pad;
        (a - m, b + m)
    } else {
        let m = if a == 0.0 { 1.0 } else { 0.05 * a.abs() };
        (a - m, b + m)
    }
}

/// Reduce a series to at most ~4 points per pixel column (first, min, max, last, in time
/// order), which keeps every peak. Non-finite y become breaks (NaN) in the output. Series that
/// are short or whose x is not non-decreasing are returned unchanged.
fn decimate(x: &[f64], y: &[f64], x0: f64, x1: f64, columns: usize) -> Vec<(f64, f64)> {
    let n = x.len().min(y.len());
    let monotonic = x[..n].windows(2).all(|w| w[1] >= w[0]);
    if n <= 4 * columns || !monotonic || x1 <= x0 {
        return (0..n).map(|i| (x[i], y[i])).collect();
    }
    let scale = columns as f64 / (x1 - x0);
    let mut out = Vec::with_capacity(4 * columns + 16);
    let mut bucket: Option<(usize, usize, usize, usize, usize)> = None; // col, first, min, max, last
    let flush = |b: (usize, usize, usize, usize, usize), out: &mut Vec<(f64, f64)>| {
        let mut idx = [b.1, b.2, b.3, b.4];
        idx.sort_unstable();
        let mut last = usize::MAX;
        for i in idx {
            if i != last {
                out.push((x[i], y[i]));
                last = i;
            }
        }
    };
    for i in 0..n {
        if !y[i].is_finite() || !x[i].is_finite() {
            if let Some(b) = bucket.take() {
                flush(b, &mut out);
            }
            out.push((x[i], f64::NAN));
            continue;
        }
        let col = (((x[i] - x0) * scale) as usize).min(columns - 1);
        match bucket.as_mut() {
            Some(b) if b.0 == col => {
                if y[i] < y[b.2] {
                    b.2 = i;
                }
                if y[i] > y[b.3] {
                    b.3 = i;
                }
                b.4 = i;
            }
            _ => {
                if let Some(b) = bucket.take() {
                    flush(b, &mut out);
                }
                bucket = Some((col, i, i, i, i));
            }
        }
    }
    if let Some(b) = bucket {
        flush(b, &mut out);
    }
    out
}

/// Split at non-finite points into drawable runs.
fn segments(points: &[(f64, f64)]) -> Vec<&[(f64, f64)]> {
    points.split(|p| !(p.0.is_finite() && p.1.is_finite())).filter(|s| !s.is_empty()).collect()
}

/// A line chart of several series, 1200×600 px.
pub fn line_chart(path: &Path, fig: &Figure) -> Result<(), PlotError> {
    with_path(path, ensure_font().and_then(|_| draw_line_chart(path, fig)))
}

fn draw_line_chart(path: &Path, fig: &Figure) -> Result<(), PlotError> {
    for s in &fig.series {
        if s.x.len() != s.y.len() {
            return Err(PlotError(format!(
                "series '{}': {} x values but {} y values",
                s.label,
                s.x.len(),
                s.y.len()
            )));
        }
    }
    let xr = finite_range(fig.series.iter().flat_map(|s| s.x.iter().copied()));
    let (x0, x1) = match xr {
        Some((a, b)) if b > a => (a, b),
        _ => padded(xr, 0.0),
    };

    let root = BitMapBackend::new(path, LINE_SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    // Pixel columns of the plotting area, for decimation (≈ width less label area/margins).
    let columns = (LINE_SIZE.0 as usize).saturating_sub(130).max(100);
    let data: Vec<Vec<(f64, f64)>> =
        fig.series.iter().map(|s| decimate(s.x, s.y, x0, x1, columns)).collect();
    let (y0, y1) =
        padded(finite_range(data.iter().flatten().filter(|p| p.0.is_finite()).map(|p| p.1)), 0.05);

    let mut chart = ChartBuilder::on(&root)
        .caption(fig.title, (FONT, 26).into_font().style(FontStyle::Bold))
        .margin(18)
        .x_label_area_size(56)
        .y_label_area_size(84)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(fig.x_label)
        .y_desc(fig.y_label)
        .label_style((FONT, 16))
        .axis_desc_style((FONT, 19))
        .x_labels(14)
        .y_labels(10)
        .bold_line_style(RGBColor(205, 205, 205))
        .light_line_style(RGBColor(238, 238, 238))
        .axis_style(RGBColor(60, 60, 60))
        .draw()?;

    let band = RGBAColor(255, 140, 0, 0.16);
    let bands: Vec<_> = fig
        .shaded
        .iter()
        .map(|&(a, b)| (a.min(b).max(x0), a.max(b).min(x1)))
        .filter(|(a, b)| b > a)
        .collect();
    if !bands.is_empty() {
        chart
            .draw_series(
                bands.iter().map(|&(a, b)| Rectangle::new([(a, y0), (b, y1)], band.filled())),
            )?
            .label("wire-free")
            .legend(move |(x, y)| Rectangle::new([(x, y - 7), (x + 22, y + 7)], band.filled()));
    }

    let grey = RGBColor(140, 140, 140).stroke_width(1);
    for &m in fig.vertical_markers.iter().filter(|m| **m >= x0 && **m <= x1) {
        chart.draw_series(DashedLineSeries::new(vec![(m, y0), (m, y1)], 6, 5, grey))?;
    }

    let mut any_label = !bands.is_empty();
    for (k, (s, pts)) in fig.series.iter().zip(&data).enumerate() {
        let style = PALETTE[k % PALETTE.len()].stroke_width(2);
        let mut labelled = false;
        for seg in segments(pts) {
            let drawn = chart.draw_series(LineSeries::new(seg.iter().copied(), style))?;
            if !labelled && !s.label.is_empty() {
                drawn
                    .label(s.label)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], style));
                labelled = true;
                any_label = true;
            }
        }
    }
    if any_label {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.88))
            .border_style(RGBColor(120, 120, 120))
            .label_font((FONT, 16))
            .margin(12)
            .draw()?;
    }
    root.present()?;
    Ok(())
}

/// Cell edges around cell centres: midpoints inside, half a spacing outside.
fn edges(c: &[f64]) -> Vec<f64> {
    if c.len() == 1 {
        return vec![c[0] - 0.5, c[0] + 0.5];
    }
    let n = c.len();
    let mut e = Vec::with_capacity(n + 1);
    e.push(c[0] - 0.5 * (c[1] - c[0]));
    e.extend(c.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    e.push(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
    e
}

/// Contour segments of `level` over the grid of cell centres (marching squares; saddles
/// resolved by the cell-centre mean; squares with a non-finite corner are skipped).
pub fn contour_segments(x: &[f64], y: &[f64], z: &[Vec<f64>], level: f64) -> Vec<[(f64, f64); 2]> {
    let mut out = Vec::new();
    for iy in 0..y.len().saturating_sub(1) {
        for ix in 0..x.len().saturating_sub(1) {
            // corners counter-clockwise from (ix, iy)
            let c = [
                (x[ix], y[iy], z[iy][ix]),
                (x[ix + 1], y[iy], z[iy][ix + 1]),
                (x[ix + 1], y[iy + 1], z[iy + 1][ix + 1]),
                (x[ix], y[iy + 1], z[iy + 1][ix]),
            ];
            if c.iter().any(|p| !p.2.is_finite()) {
                continue;
            }
            let above = |v: f64| v >= level;
            // crossing point on edge k (corner k → corner k+1), if any
            let cross = |k: usize| {
                let (a, b) = (c[k], c[(k + 1) % 4]);
                (above(a.2) != above(b.2)).then(|| {
                    let t = (level - a.2) / (b.2 - a.2);
                    (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
                })
            };
            let p: Vec<(usize, (f64, f64))> =
                (0..4).filter_map(|k| cross(k).map(|q| (k, q))).collect();
            match p.len() {
                2 => out.push([p[0].1, p[1].1]),
                4 => {
                    let centre = 0.25 * c.iter().map(|q| q.2).sum::<f64>();
                    let q = |k: usize| p[k].1;
                    if above(centre) == above(c[0].2) {
                        // corners 1 and 3 are cut off
                        out.push([q(0), q(1)]);
                        out.push([q(2), q(3)]);
                    } else {
                        // corners 0 and 2 are cut off
                        out.push([q(3), q(0)]);
                        out.push([q(1), q(2)]);
                    }
                }
                _ => {}
            }
        }
    }
    out
}

/// Short number for labels: integers plainly, otherwise 3 significant digits.
fn fmt_num(v: f64) -> String {
    if !v.is_finite() {
        return "–".into();
    }
    if v == v.round() && v.abs() < 1e6 {
        return format!("{v:.0}");
    }
    let mag = v.abs().log10().floor() as i32;
    let dec = (2 - mag).clamp(0, 6) as usize;
    let s = format!("{v:.dec$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

fn luminance(c: RGBColor) -> f64 {
    0.299 * c.0 as f64 + 0.587 * c.1 as f64 + 0.114 * c.2 as f64
}

/// A heat map of z[iy][ix] over cell centres x (columns) and y (rows), 1200×700 px, with
/// contour lines of `contour_levels`, a colour bar and (for grids with room) cell values.
#[allow(clippy::too_many_arguments)]
pub fn heat_map(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    x: &[f64],
    y: &[f64],
    z: &[Vec<f64>],
    contour_levels: &[f64],
    colorbar_label: &str,
) -> Result<(), PlotError> {
    with_path(
        path,
        ensure_font().and_then(|_| {
            draw_heat_map(path, title, x_label, y_label, x, y, z, contour_levels, colorbar_label)
        }),
    )
}

#[allow(clippy::too_many_arguments)]
fn draw_heat_map(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    x: &[f64],
    y: &[f64],
    z: &[Vec<f64>],
    contour_levels: &[f64],
    colorbar_label: &str,
) -> Result<(), PlotError> {
    let increasing =
        |v: &[f64]| v.iter().all(|a| a.is_finite()) && v.windows(2).all(|w| w[1] > w[0]);
    if x.is_empty() || y.is_empty() || !increasing(x) || !increasing(y) {
        return Err(PlotError("heat map: x and y must be non-empty, finite and increasing".into()));
    }
    if z.len() != y.len() || z.iter().any(|row| row.len() != x.len()) {
        return Err(PlotError(format!(
            "heat map: z must have {} rows of {} values (z[iy][ix])",
            y.len(),
            x.len()
        )));
    }
    let (z0, z1) = padded(finite_range(z.iter().flatten().copied()), 0.0);
    let colour = |v: f64| -> RGBColor {
        if v.is_finite() {
            ViridisRGB::get_color_normalized(v.clamp(z0, z1), z0, z1)
        } else {
            RGBColor(215, 215, 215)
        }
    };
    let xe = edges(x);
    let ye = edges(y);
    let (xe0, xe1) = (xe[0], xe[xe.len() - 1]);
    let (ye0, ye1) = (ye[0], ye[ye.len() - 1]);

    let root = BitMapBackend::new(path, HEAT_SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let root =
        root.margin(14, 0, 0, 0).titled(title, (FONT, 26).into_font().style(FontStyle::Bold))?;
    let (main, bar) = root.split_horizontally(HEAT_SIZE.0 - 190);

    let mut chart = ChartBuilder::on(&main)
        .margin(18)
        .x_label_area_size(56)
        .y_label_area_size(84)
        .build_cartesian_2d(xe0..xe1, ye0..ye1)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style((FONT, 16))
        .axis_desc_style((FONT, 19))
        .axis_style(RGBColor(60, 60, 60))
        .draw()?;

    let mut cells = Vec::with_capacity(x.len() * y.len());
    for (iy, row) in z.iter().enumerate() {
        for (ix, &v) in row.iter().enumerate() {
            cells.push(Rectangle::new(
                [(xe[ix], ye[iy]), (xe[ix + 1], ye[iy + 1])],
                colour(v).filled(),
            ));
        }
    }
    chart.draw_series(cells)?;

    // Cell values where every cell has room for them.
    let px = |p: (f64, f64)| chart.backend_coord(&p);
    let min_w = xe.windows(2).map(|w| px((w[1], ye0)).0 - px((w[0], ye0)).0).min().unwrap_or(0);
    let min_h = ye.windows(2).map(|w| px((xe0, w[0])).1 - px((xe0, w[1])).1).min().unwrap_or(0);
    if min_w >= 44 && min_h >= 24 {
        let centre = Pos::new(HPos::Center, VPos::Center);
        let mut labels = Vec::new();
        for (iy, row) in z.iter().enumerate() {
            for (ix, &v) in row.iter().enumerate() {
                let text_colour: &RGBColor =
                    if luminance(colour(v)) > 140.0 { &BLACK } else { &WHITE };
                let style = TextStyle::from((FONT, 15).into_font()).color(text_colour).pos(centre);
                labels.push(Text::new(fmt_num(v), (x[ix], y[iy]), style));
            }
        }
        chart.draw_series(labels)?;
    }

    // Contours, each labelled once with its level.
    let line = RGBColor(20, 20, 20).stroke_width(2);
    for &level in contour_levels {
        let segs = contour_segments(x, y, z, level);
        if segs.is_empty() {
            continue;
        }
        chart.draw_series(segs.iter().map(|s| PathElement::new(s.to_vec(), line)))?;
        let s = segs[segs.len() / 2];
        let mid = (0.5 * (s[0].0 + s[1].0), 0.5 * (s[0].1 + s[1].1));
        let style = TextStyle::from((FONT, 14).into_font())
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Center));
        let label = fmt_num(level);
        chart.draw_series(std::iter::once(
            EmptyElement::at(mid)
                + Rectangle::new(
                    [(-(4 + 4 * label.len() as i32), -9), (4 + 4 * label.len() as i32, 9)],
                    WHITE.mix(0.85).filled(),
                )
                + Text::new(label, (0, 0), style),
        ))?;
    }

    draw_colour_bar(&bar, z0, z1, &colour, contour_levels, colorbar_label)?;
    root.present()?;
    Ok(())
}

fn draw_colour_bar(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    z0: f64,
    z1: f64,
    colour: &dyn Fn(f64) -> RGBColor,
    levels: &[f64],
    label: &str,
) -> Result<(), PlotError> {
    let mut bar = ChartBuilder::on(area)
        .margin_top(18)
        .margin_bottom(18 + 56)
        .margin_left(24)
        .margin_right(50)
        .y_label_area_size(0)
        .right_y_label_area_size(86)
        .build_cartesian_2d(0.0..1.0, z0..z1)?;
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(label)
        .label_style((FONT, 16))
        .axis_desc_style((FONT, 19))
        .axis_style(RGBColor(60, 60, 60))
        .draw()?;
    let n = 200;
    let dz = (z1 - z0) / n as f64;
    bar.draw_series((0..n).map(|i| {
        let a = z0 + i as f64 * dz;
        Rectangle::new([(0.0, a), (1.0, a + dz)], colour(a + 0.5 * dz).filled())
    }))?;
    bar.draw_series(levels.iter().filter(|l| **l >= z0 && **l <= z1).map(|&l| {
        PathElement::new(vec![(0.0, l), (1.0, l)], RGBColor(20, 20, 20).stroke_width(2))
    }))?;
    bar.draw_series(std::iter::once(Rectangle::new([(0.0, z0), (1.0, z1)], RGBColor(60, 60, 60))))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Width and height from a PNG file's IHDR chunk, after checking the signature.
    fn png_size(path: &Path) -> (u32, u32) {
        let b = std::fs::read(path).unwrap();
        assert!(b.len() > 1000, "{} is only {} bytes", path.display(), b.len());
        assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
        assert_eq!(&b[12..16], b"IHDR");
        let be = |i: usize| u32::from_be_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
        (be(16), be(20))
    }

    fn out_dir() -> PathBuf {
        let d = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/test-plots");
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn decimation_keeps_peaks_and_order() {
        let n = 30_000;
        let x: Vec<f64> = (0..n).map(|i| i as f64 * 1e-3).collect();
        let mut y: Vec<f64> = x.iter().map(|t| (2.0 * std::f64::consts::PI * t).sin()).collect();
        y[12_345] = 9.0;
        y[20_000] = -7.0;
        y[25_000] = f64::NAN;
        let d = decimate(&x, &y, 0.0, x[n - 1], 1000);
        assert!(d.len() <= 4 * 1000 + 2, "{}", d.len());
        assert!(d.iter().any(|p| p.1 == 9.0) && d.iter().any(|p| p.1 == -7.0));
        assert!(d.windows(2).all(|w| w[1].0 >= w[0].0));
        assert_eq!(d.iter().filter(|p| p.1.is_nan()).count(), 1);
        assert_eq!(segments(&d).len(), 2);
        assert_eq!(d.first().unwrap().0, 0.0);
        assert_eq!(d.last().unwrap().0, x[n - 1]);
    }

    #[test]
    fn contour_of_a_plane() {
        // z = x on a 3×2 grid: the level 0.5 contour is the line x = 0.5.
        let x = [0.0, 1.0, 2.0];
        let y = [0.0, 1.0];
        let z = vec![vec![0.0, 1.0, 2.0], vec![0.0, 1.0, 2.0]];
        let s = contour_segments(&x, &y, &z, 0.5);
        assert_eq!(s.len(), 1);
        for p in s[0] {
            assert!((p.0 - 0.5).abs() < 1e-12);
        }
        // saddle: two segments
        let z = vec![vec![1.0, 0.0], vec![0.0, 1.0]];
        assert_eq!(contour_segments(&[0.0, 1.0], &[0.0, 1.0], &z, 0.5).len(), 2);
    }

    #[test]
    fn line_chart_writes_png() {
        // 30 s at 1 kHz, contact force with supports every 30 m at 20 m/s and a wire-free band.
        let n = 30_001;
        let t: Vec<f64> = (0..n).map(|i| i as f64 * 1e-3).collect();
        let f: Vec<f64> = t
            .iter()
            .map(|&t| {
                let ph = (20.0 * t / 30.0).fract();
                110.0
                    + 35.0 * (2.0 * std::f64::consts::PI * ph).cos()
                    + 8.0 * (2.0 * std::f64::consts::PI * 9.0 * t).sin()
            })
            .zip(&t)
            .map(|(v, t)| if (18.0..21.0).contains(t) { 0.0 } else { v })
            .collect();
        let f_act: Vec<f64> =
            t.iter().map(|&t| 60.0 * (2.0 * std::f64::consts::PI * 0.67 * t).sin()).collect();
        let supports: Vec<f64> = (0..21).map(|k| k as f64 * 1.5).collect();
        let fig = Figure {
            title: "Contact force, PA-I control, v = 20 m/s",
            x_label: "t (s)",
            y_label: "force (N)",
            series: vec![
                Series { label: "catenary.F_contact", x: &t, y: &f },
                Series { label: "controller.F_act", x: &t, y: &f_act },
            ],
            vertical_markers: &supports,
            shaded: &[(18.0, 21.0)],
        };
        let path = out_dir().join("line_chart.png");
        let start = std::time::Instant::now();
        line_chart(&path, &fig).unwrap();
        let took = start.elapsed();
        assert_eq!(png_size(&path), LINE_SIZE);
        assert!(took.as_secs_f64() < 10.0, "took {took:?}");
    }

    #[test]
    fn heat_map_writes_png() {
        let v: Vec<f64> = (14..=22).map(|v| v as f64).collect();
        let l = [0.0, 1.5, 6.5, 10.0, 12.5, 15.0];
        let z: Vec<Vec<f64>> = l
            .iter()
            .map(|&l| {
                v.iter().map(|&v| ((v - 16.0) * 0.6 + l * 0.2).clamp(0.0, 5.0).floor()).collect()
            })
            .collect();
        let path = out_dir().join("heat_map.png");
        heat_map(
            &path,
            "De-wirement risk rank",
            "v (m/s)",
            "L_rh (m)",
            &v,
            &l,
            &z,
            &[0.5, 2.5],
            "risk rank",
        )
        .unwrap();
        assert_eq!(png_size(&path), HEAT_SIZE);
    }

    #[test]
    fn heat_map_rejects_bad_shapes() {
        let e = heat_map(
            &out_dir().join("bad.png"),
            "t",
            "x",
            "y",
            &[0.0, 1.0],
            &[0.0],
            &[vec![1.0]],
            &[],
            "z",
        )
        .unwrap_err();
        assert!(e.to_string().contains("rows"), "{e}");
    }
}
