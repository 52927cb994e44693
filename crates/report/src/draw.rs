//! Turning a view into pixels: data preparation (ranges, NaN gaps, envelopes) and drawing.

use std::path::Path;
use std::sync::Once;

use plotters::chart::SeriesAnno;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::{
    ReportError, Table, View, FIGURE_WIDTH, MAX_POINTS_PER_TRACE, PANEL_HEIGHT, TITLE_HEIGHT,
};

/// DejaVu Sans, embedded so that no font is looked up on the system.
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
/// Font family name used in every text style.
const FAMILY: &str = "sans-serif";

/// Colour-blind friendly palette (Okabe & Ito), in the order traces get them.
const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(230, 159, 0),   // orange
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(0, 0, 0),       // black
    RGBColor(240, 228, 66),  // yellow
];

/// Height of the title band on top of the figure [px].
const TITLE_BAND: u32 = 50;
/// Left area for y tick labels and the y-axis label [px].
const Y_LABEL_AREA: u32 = 82;
/// Space for x tick labels below a panel [px] (more below the last, for the axis label).
const X_LABEL_AREA: u32 = 30;
const X_LABEL_AREA_LAST: u32 = 52;
/// Legend: width of the line sample and inner margin [px].
const LEGEND_ICON: u32 = 32;
const LEGEND_MARGIN: u32 = 6;
/// Pixel columns used for envelope downsampling (about the plot width).
const ENVELOPE_COLUMNS: usize = 1300;

/// Registers the embedded font with plotters (once per process).
pub(crate) fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The embedded font is a valid TrueType file; a failure here would be a build defect.
        if plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_err() {
            panic!("embedded DejaVu Sans font could not be parsed");
        }
    });
}

/// A trace ready to draw: its legend label and its polyline pieces (split at NaN).
struct Line {
    label: String,
    segments: Vec<Vec<(f64, f64)>>,
}

/// A panel ready to draw.
struct PanelData {
    title: String,
    y_label: String,
    y_range: (f64, f64),
    lines: Vec<Line>,
}

/// A view with its channels resolved against a table.
pub(crate) struct Figure {
    title: String,
    x_range: (f64, f64),
    panels: Vec<PanelData>,
    /// Draw lines with a 2x2 px brush of 1 px lines (bitmap) instead of 2 px strokes (SVG).
    brush: bool,
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

impl Figure {
    /// Resolves `view` against `table` (x axis `time`); `None` when no panel has any trace.
    pub(crate) fn resolve(table: &Table, time: &[f64], view: &View) -> Option<Figure> {
        let x_range = x_range(time);
        let mut panels = Vec::new();
        for panel in &view.panels {
            let mut lines = Vec::new();
            let mut first_unit = None;
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for trace in &panel.traces {
                let (Some(info), Some(col)) =
                    (table.channel(&trace.channel), table.column(&trace.channel))
                else {
                    continue;
                };
                first_unit.get_or_insert_with(|| info.unit.clone());
                let mut segments = split_at_nan(time, col, trace.scale);
                let n: usize = segments.iter().map(Vec::len).sum();
                for seg in &segments {
                    for &(_, y) in seg {
                        lo = lo.min(y);
                        hi = hi.max(y);
                    }
                }
                if n > MAX_POINTS_PER_TRACE {
                    segments = segments
                        .iter()
                        .map(|s| envelope(s, x_range, ENVELOPE_COLUMNS))
                        .collect();
                }
                lines.push(Line {
                    label: trace.legend_label(&info.unit),
                    segments,
                });
            }
            if lines.is_empty() {
                continue;
            }
            panels.push(PanelData {
                title: panel.title.clone(),
                y_label: panel
                    .y_label
                    .replace("{unit}", first_unit.as_deref().unwrap_or("-")),
                y_range: y_range(lo, hi),
                lines,
            });
        }
        if panels.is_empty() {
            return None;
        }
        Some(Figure {
            title: view.title.clone(),
            x_range,
            panels,
            brush: false,
        })
    }

    /// Figure size [px].
    pub(crate) fn size(&self) -> (u32, u32) {
        (
            FIGURE_WIDTH,
            PANEL_HEIGHT * self.panels.len() as u32 + TITLE_HEIGHT,
        )
    }

    /// Renders to PNG bytes.
    pub(crate) fn png(&mut self, path: &Path) -> Result<Vec<u8>, ReportError> {
        self.brush = true;
        let (w, h) = self.size();
        let mut rgb = vec![255u8; w as usize * h as usize * 3];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
            self.draw(&root)
                .and_then(|()| root.present())
                .map_err(|e| draw_err(path, e))?;
        }
        let mut out = Vec::new();
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Default);
        let encode_err = |e: png::EncodingError| ReportError::Encode {
            path: path.to_path_buf(),
            what: e.to_string(),
        };
        let mut writer = enc.write_header().map_err(encode_err)?;
        writer.write_image_data(&rgb).map_err(encode_err)?;
        writer.finish().map_err(encode_err)?;
        Ok(out)
    }

    /// Renders to an SVG document.
    pub(crate) fn svg(&mut self, path: &Path) -> Result<String, ReportError> {
        self.brush = false;
        let mut s = String::new();
        {
            let root = SVGBackend::with_string(&mut s, self.size()).into_drawing_area();
            self.draw(&root)
                .and_then(|()| root.present())
                .map_err(|e| draw_err(path, e))?;
        }
        Ok(s)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        root.fill(&WHITE)?;
        let (top, body) = root.split_vertically(TITLE_BAND);
        let (w, _) = top.dim_in_pixel();
        let title_style = TextStyle::from((FAMILY, 26).into_font())
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Center));
        top.draw_text(
            &self.title,
            &title_style,
            (w as i32 / 2, TITLE_BAND as i32 / 2 + 4),
        )?;
        let areas = body.split_evenly((self.panels.len(), 1));
        let last = self.panels.len() - 1;
        for (k, (panel, area)) in self.panels.iter().zip(&areas).enumerate() {
            self.draw_panel(panel, area, k == last)?;
        }
        Ok(())
    }

    fn draw_panel<DB: DrawingBackend>(
        &self,
        panel: &PanelData,
        area: &DrawingArea<DB, Shift>,
        last: bool,
    ) -> DrawResult<DB> {
        let (x0, x1) = self.x_range;
        let (y0, y1) = panel.y_range;
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, (FAMILY, 18).into_font().color(&BLACK))
            .margin_left(12)
            .margin_right(30)
            .margin_top(4)
            .margin_bottom(4)
            .x_label_area_size(if last {
                X_LABEL_AREA_LAST
            } else {
                X_LABEL_AREA
            })
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(x0..x1, y0..y1)?;

        let x_span = x1 - x0;
        let y_span = y1 - y0;
        let (x_mag, y_mag) = (x0.abs().max(x1.abs()), y0.abs().max(y1.abs()));
        let fx = move |v: &f64| format_tick(*v, x_span, x_mag);
        let fy = move |v: &f64| format_tick(*v, y_span, y_mag);
        let grey = RGBColor(80, 80, 80);
        let mut mesh = chart.configure_mesh();
        mesh.light_line_style(RGBColor(242, 242, 242))
            .bold_line_style(RGBColor(218, 218, 218))
            .axis_style(grey)
            .label_style((FAMILY, 14).into_font().color(&grey))
            .axis_desc_style((FAMILY, 15).into_font().color(&BLACK))
            .x_labels(16)
            .y_labels(9)
            .max_light_lines(4)
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .y_desc(panel.y_label.as_str());
        if last {
            mesh.x_desc("time [s]");
        }
        mesh.draw()?;

        let font = (FAMILY, 14).into_font().color(&BLACK);
        let (pw, ph) = chart.plotting_area().dim_in_pixel();
        // Legend entries first, in listing order (the data is drawn below, in reverse).
        for (k, line) in panel.lines.iter().enumerate() {
            let color = PALETTE[k % PALETTE.len()];
            let series = chart.draw_series(LineSeries::new(std::iter::empty(), color))?;
            add_legend(series, &line.label, color);
        }
        // The first trace is the main signal: draw it last, on top.
        for (k, line) in panel.lines.iter().enumerate().rev() {
            let color = PALETTE[k % PALETTE.len()];
            for seg in &line.segments {
                if let [p] = seg.as_slice() {
                    // An isolated sample (NaN on both sides, or a one-row log) as a dot.
                    chart.draw_series(std::iter::once(Circle::new(*p, 2, color.filled())))?;
                    continue;
                }
                if self.brush {
                    // plotters' bitmap backend polygonises wide lines with miter joins that
                    // spike out of the plot on noisy data; a 2x2 px brush of 1 px lines
                    // has no joins at all.
                    let (dx, dy) = (x_span / pw.max(1) as f64, y_span / ph.max(1) as f64);
                    for (ox, oy) in [(0.0, 0.0), (dx, 0.0), (0.0, dy), (dx, dy)] {
                        let pts = seg.iter().map(|&(x, y)| (x + ox, y + oy));
                        chart.draw_series(LineSeries::new(pts, color.stroke_width(1)))?;
                    }
                } else {
                    let pts = seg.iter().copied();
                    chart.draw_series(LineSeries::new(pts, color.stroke_width(2)))?;
                }
            }
        }
        let position = legend_position(panel, &font, self.x_range, (pw, ph));
        chart
            .configure_series_labels()
            .position(position)
            .background_style(WHITE.mix(0.8))
            .border_style(RGBColor(170, 170, 170))
            .label_font(font)
            .legend_area_size(LEGEND_ICON)
            .margin(LEGEND_MARGIN)
            .draw()?;
        Ok(())
    }
}

/// The legend corner: upper right, unless another corner hides fewer data points.
fn legend_position(
    panel: &PanelData,
    font: &TextStyle<'_>,
    (x0, x1): (f64, f64),
    (pw, ph): (u32, u32),
) -> SeriesLabelPosition {
    let mut text = MultiLineText::<_, &str>::new((0, 0), font);
    for line in &panel.lines {
        text.push_line(line.label.as_str());
    }
    let Ok((tw, th)) = text.estimate_dimension() else {
        return SeriesLabelPosition::UpperRight;
    };
    // Box size as plotters lays it out (see `SeriesLabelStyle::draw`), plus its 5 px offset.
    let w = f64::from(tw + LEGEND_ICON as i32 + 2 * LEGEND_MARGIN as i32 + 5);
    let h = f64::from(th + 2 * LEGEND_MARGIN as i32 + 5);
    let (pw, ph) = (f64::from(pw), f64::from(ph));
    let (y0, y1) = panel.y_range;
    let corners = [
        (SeriesLabelPosition::UpperRight, true, true),
        (SeriesLabelPosition::UpperLeft, false, true),
        (SeriesLabelPosition::LowerRight, true, false),
        (SeriesLabelPosition::LowerLeft, false, false),
    ];
    let mut counts = [0usize; 4];
    for seg in panel.lines.iter().flat_map(|l| &l.segments) {
        for &(x, y) in seg {
            let px = (x - x0) / (x1 - x0) * pw;
            let py = (y1 - y) / (y1 - y0) * ph;
            for (c, &(_, right, upper)) in counts.iter_mut().zip(&corners) {
                let in_x = if right { px >= pw - w } else { px <= w };
                let in_y = if upper { py <= h } else { py >= ph - h };
                if in_x && in_y {
                    *c += 1;
                }
            }
        }
    }
    let best = (0..4).min_by_key(|&i| (counts[i], i)).unwrap_or(0);
    corners[best].0.clone()
}

fn add_legend<DB: DrawingBackend>(series: &mut SeriesAnno<'_, DB>, label: &str, color: RGBColor) {
    series
        .label(label)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], color.stroke_width(3)));
}

fn draw_err<E: std::error::Error + Send + Sync>(
    path: &Path,
    e: DrawingAreaErrorKind<E>,
) -> ReportError {
    ReportError::Draw {
        path: path.to_path_buf(),
        what: e.to_string(),
    }
}

/// x range: first..last finite time (±0.5 s around a single instant, 0..1 without any).
fn x_range(time: &[f64]) -> (f64, f64) {
    let first = time.iter().copied().find(|t| t.is_finite());
    let last = time.iter().rev().copied().find(|t| t.is_finite());
    match (first, last) {
        (Some(a), Some(b)) if b > a => (a, b),
        (Some(a), Some(b)) if a > b => (b, a),
        (Some(a), _) => (a - 0.5, a + 0.5),
        _ => (0.0, 1.0),
    }
}

/// y range from the data's finite extremes with 5 % margin; ±1 around a constant; −1..1
/// without any finite value.
fn y_range(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-9 * hi.abs().max(lo.abs()).max(1e-300) || span == 0.0 {
        return (lo - 1.0, hi + 1.0);
    }
    (lo - 0.05 * span, hi + 0.05 * span)
}

/// Splits the trace `(time, scale·values)` into runs of finite points; NaN (or infinite)
/// values end a run, so the line is not drawn through them.
fn split_at_nan(time: &[f64], values: &[f64], scale: f64) -> Vec<Vec<(f64, f64)>> {
    let mut segments = Vec::new();
    let mut current = Vec::new();
    for (&t, &v) in time.iter().zip(values) {
        let y = v * scale;
        if t.is_finite() && y.is_finite() {
            current.push((t, y));
        } else if !current.is_empty() {
            segments.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        segments.push(current);
    }
    segments
}

/// Reduces a polyline to at most 4 points per pixel column (first, min, max, last, in their
/// original order), so that peaks survive downsampling.
fn envelope(seg: &[(f64, f64)], (x0, x1): (f64, f64), columns: usize) -> Vec<(f64, f64)> {
    let span = x1 - x0;
    if span <= 0.0 || seg.len() <= 4 * columns {
        return seg.to_vec();
    }
    let bucket = |x: f64| (((x - x0) / span) * columns as f64).floor() as i64;
    let mut out = Vec::with_capacity(4 * columns + 4);
    let mut i = 0;
    while i < seg.len() {
        let b = bucket(seg[i].0);
        let start = i;
        let (mut imin, mut imax) = (i, i);
        while i < seg.len() && bucket(seg[i].0) == b {
            if seg[i].1 < seg[imin].1 {
                imin = i;
            }
            if seg[i].1 > seg[imax].1 {
                imax = i;
            }
            i += 1;
        }
        let mut idx = [start, imin, imax, i - 1];
        idx.sort_unstable();
        let mut prev = usize::MAX;
        for j in idx {
            if j != prev {
                out.push(seg[j]);
                prev = j;
            }
        }
    }
    out
}

/// Tick label for value `v` on an axis spanning `span` whose largest magnitude is `mag`:
/// enough decimals for about 4 significant digits of the span, trailing zeros removed, a
/// typographic minus, never `-0`. Very large (≥ 10⁶) or very small (< 10⁻⁴) magnitudes use
/// an exponent (`2.5e13`) so labels stay short.
fn format_tick(v: f64, span: f64, mag: f64) -> String {
    let span_exp = if span > 0.0 && span.is_finite() {
        span.log10().floor() as i32
    } else {
        -3
    };
    let use_exp = mag.is_finite() && mag > 0.0 && !(1e-4..1e6).contains(&mag);
    let mut s = if use_exp {
        let e = mag.log10().floor() as i32;
        let decimals = (e - span_exp + 1).clamp(0, 12) as usize;
        let m = trim_zeros(format!("{:.decimals$}", v / 10f64.powi(e)));
        if m == "0" || m == "-0" {
            "0".to_string()
        } else {
            format!("{m}e{e}")
        }
    } else {
        let decimals = (3 - span_exp).clamp(0, 12) as usize;
        trim_zeros(format!("{v:.decimals$}"))
    };
    if s == "-0" {
        s = "0".into();
    }
    if let Some(rest) = s.strip_prefix('-') {
        s = format!("\u{2212}{rest}");
    }
    s
}

fn trim_zeros(mut s: String) -> String {
    if s.contains('.') {
        let trimmed = s.trim_end_matches('0').trim_end_matches('.').len();
        s.truncate(trimmed);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks() {
        assert_eq!(format_tick(2.5, 18.0, 9.9), "2.5");
        assert_eq!(format_tick(10.0, 18.0, 9.9), "10");
        assert_eq!(format_tick(-5.0, 18.0, 9.9), "\u{2212}5");
        assert_eq!(format_tick(-1e-17, 18.0, 9.9), "0");
        assert_eq!(format_tick(0.004, 0.02, 0.01), "0.004");
        assert_eq!(format_tick(0.00012, 0.0003, 0.0003), "0.00012");
        assert_eq!(format_tick(250.0, 200.0, 260.0), "250");
        assert_eq!(format_tick(0.30000000000000004, 1.0, 1.0), "0.3");
        assert_eq!(format_tick(-2.5e13, 6e13, 3e13), "\u{2212}2.5e13");
        assert_eq!(format_tick(0.0, 6e13, 3e13), "0");
        assert_eq!(format_tick(5e-10, 2e-9, 1e-9), "0.5e-9");
        assert_eq!(format_tick(1_500_000.0, 1e6, 2e6), "1.5e6");
    }

    #[test]
    fn ranges() {
        assert_eq!(y_range(5.0, 5.0), (4.0, 6.0));
        assert_eq!(y_range(f64::INFINITY, f64::NEG_INFINITY), (-1.0, 1.0));
        let (a, b) = y_range(0.0, 10.0);
        assert!((a + 0.5).abs() < 1e-12 && (b - 10.5).abs() < 1e-12);
        assert_eq!(x_range(&[f64::NAN, 1.0, 2.0, 41.0, f64::NAN]), (1.0, 41.0));
        assert_eq!(x_range(&[3.0]), (2.5, 3.5));
    }

    #[test]
    fn nan_splits_lines() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let v = [1.0, f64::NAN, 2.0, 3.0, f64::NAN, f64::NAN];
        let s = split_at_nan(&t, &v, -1.0);
        assert_eq!(s, vec![vec![(0.0, -1.0)], vec![(2.0, -2.0), (3.0, -3.0)]]);
    }

    #[test]
    fn envelope_keeps_peaks() {
        let n = 100_000;
        let seg: Vec<(f64, f64)> = (0..n)
            .map(|i| {
                let y = if i == 54_321 {
                    100.0
                } else if i == 12_345 {
                    -50.0
                } else {
                    0.0
                };
                (i as f64, y)
            })
            .collect();
        let e = envelope(&seg, (0.0, (n - 1) as f64), 1000);
        assert!(e.len() <= 4 * 1000 + 4);
        assert!(e.contains(&(54_321.0, 100.0)));
        assert!(e.contains(&(12_345.0, -50.0)));
        assert_eq!(e.first(), seg.first());
        assert_eq!(e.last(), seg.last());
        assert!(e.windows(2).all(|w| w[0].0 < w[1].0));
    }
}
