//! The drawing engine: a figure of stacked panels, each a chart with its legend in a column to
//! the right of the data (never over it), limit lines, event markers and alarm strips.

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::{ReportError, FIGURE_HEIGHT_LARGE, FIGURE_HEIGHT_SMALL, FIGURE_WIDTH};

/// DejaVu Sans, embedded so that no font is looked up on the system.
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
/// Font family name used in every text style.
pub(crate) const FAMILY: &str = "sans-serif";

/// Height of the title band on top of the figure [px].
const TITLE_BAND: u32 = 56;
/// Width of the legend column right of every chart [px].
pub(crate) const LEGEND_WIDTH: u32 = 340;
/// Left area for y tick labels and the y-axis label [px].
const Y_LABEL_AREA: u32 = 86;
/// Space for x tick labels below a panel [px] (more with an axis label).
const X_LABEL_AREA: u32 = 28;
const X_LABEL_AREA_DESC: u32 = 50;
/// Height of the alarm/warning strip along the top of a time chart [px].
const STRIP: f64 = 7.0;
/// Legend row height [px].
const LEGEND_ROW: i32 = 19;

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

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Kind {
    /// A polyline (per segment).
    Line,
    /// Dots.
    Points,
}

/// One data series of a panel.
#[derive(Debug, Clone)]
pub(crate) struct Series {
    /// Legend text; `None`: not in the legend.
    pub label: Option<String>,
    pub color: RGBColor,
    pub dashed: bool,
    pub kind: Kind,
    /// Polyline pieces (split at NaN gaps).
    pub segments: Vec<Vec<(f64, f64)>>,
    /// Optional min/max band (x, lo, hi) drawn in a light tint below the line.
    pub band: Vec<(f64, f64, f64)>,
}

impl Series {
    pub(crate) fn line(label: impl Into<String>, color: RGBColor, pts: Vec<(f64, f64)>) -> Self {
        Series {
            label: Some(label.into()),
            color,
            dashed: false,
            kind: Kind::Line,
            segments: vec![pts],
            band: Vec::new(),
        }
    }

    pub(crate) fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }
}

/// A horizontal limit line.
#[derive(Debug, Clone)]
pub(crate) struct HLine {
    pub y: f64,
    pub color: RGBColor,
    pub dashed: bool,
    /// Legend text (one entry per distinct label).
    pub label: String,
}

/// A vertical event marker with a short tag drawn at its top.
#[derive(Debug, Clone)]
pub(crate) struct VLine {
    pub x: f64,
    pub color: RGBColor,
    pub tag: String,
}

/// An interval marked in the strip along the top of the chart.
#[derive(Debug, Clone)]
pub(crate) struct Band {
    pub x0: f64,
    pub x1: f64,
    pub color: RGBColor,
    pub label: String,
    /// `Some((lo, hi))`: a rectangle between these y values instead of the top strip.
    pub rows: Option<(f64, f64)>,
}

/// One chart.
#[derive(Debug, Clone)]
pub(crate) struct PlotPanel {
    pub title: String,
    /// Unit of the y data (empty when mixed or not a logged unit).
    pub unit: String,
    pub y_label: String,
    /// Axis label under this panel (`None`: none, e.g. shared time axis above the last).
    pub x_label: Option<String>,
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
    /// The y values are log10 of the quantity; ticks read 10^k.
    pub y_log: bool,
    /// The x values are log10 of the quantity.
    pub x_log: bool,
    pub series: Vec<Series>,
    pub hlines: Vec<HLine>,
    pub vlines: Vec<VLine>,
    pub bands: Vec<Band>,
    /// Extra grey lines of text at the end of the legend.
    pub notes: Vec<String>,
    /// No y tick labels (rows of a timeline).
    pub y_ticks_hidden: bool,
    /// Text drawn in the chart at data coordinates (left aligned, above the point).
    pub texts: Vec<(f64, f64, String)>,
}

impl PlotPanel {
    pub(crate) fn new(title: impl Into<String>, y_label: impl Into<String>) -> Self {
        PlotPanel {
            title: title.into(),
            unit: String::new(),
            y_label: y_label.into(),
            x_label: None,
            x_range: (0.0, 1.0),
            y_range: (0.0, 1.0),
            y_log: false,
            x_log: false,
            series: Vec::new(),
            hlines: Vec::new(),
            vlines: Vec::new(),
            bands: Vec::new(),
            notes: Vec::new(),
            texts: Vec::new(),
            y_ticks_hidden: false,
        }
    }
}

/// A figure ready to draw.
#[derive(Debug, Clone)]
pub(crate) struct Figure {
    pub file_stem: String,
    pub title: String,
    pub panels: Vec<PlotPanel>,
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Figure height for a number of panels: one of the two sizes of the family.
pub(crate) fn figure_height(panels: usize) -> u32 {
    if panels <= 1 {
        FIGURE_HEIGHT_SMALL
    } else {
        FIGURE_HEIGHT_LARGE
    }
}

impl Figure {
    /// Figure size [px].
    pub(crate) fn size(&self) -> (u32, u32) {
        (FIGURE_WIDTH, figure_height(self.panels.len()))
    }

    /// Renders to PNG bytes.
    pub(crate) fn png(&self, path: &Path) -> Result<Vec<u8>, ReportError> {
        let (w, h) = self.size();
        let mut rgb = vec![255u8; w as usize * h as usize * 3];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
            self.draw(&root, true)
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
    pub(crate) fn svg(&self, path: &Path) -> Result<String, ReportError> {
        let mut s = String::new();
        {
            let root = SVGBackend::with_string(&mut s, self.size()).into_drawing_area();
            self.draw(&root, false)
                .and_then(|()| root.present())
                .map_err(|e| draw_err(path, e))?;
        }
        Ok(s)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        brush: bool,
    ) -> DrawResult<DB> {
        root.fill(&WHITE)?;
        let (top, body) = root.split_vertically(TITLE_BAND);
        let (w, _) = top.dim_in_pixel();
        let title_style = TextStyle::from((FAMILY, 26).into_font())
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Center));
        top.draw_text(
            &self.title,
            &title_style,
            (w as i32 / 2, TITLE_BAND as i32 / 2 + 2),
        )?;
        if self.panels.is_empty() {
            return Ok(());
        }
        let areas = body.split_evenly((self.panels.len(), 1));
        for (panel, area) in self.panels.iter().zip(&areas) {
            draw_panel(panel, area, brush)?;
        }
        Ok(())
    }
}

fn draw_panel<DB: DrawingBackend>(
    panel: &PlotPanel,
    area: &DrawingArea<DB, Shift>,
    brush: bool,
) -> DrawResult<DB> {
    let (aw, _) = area.dim_in_pixel();
    let (chart_area, legend_area) = area.split_horizontally(aw.saturating_sub(LEGEND_WIDTH));
    let (x0, x1) = panel.x_range;
    let (y0, y1) = panel.y_range;
    let mut chart = ChartBuilder::on(&chart_area)
        .caption(&panel.title, (FAMILY, 18).into_font().color(&BLACK))
        .margin_left(12)
        .margin_right(16)
        .margin_top(2)
        .margin_bottom(4)
        .x_label_area_size(if panel.x_label.is_some() {
            X_LABEL_AREA_DESC
        } else {
            X_LABEL_AREA
        })
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(x0..x1, y0..y1)?;

    let x_span = x1 - x0;
    let y_span = y1 - y0;
    let (x_mag, y_mag) = (x0.abs().max(x1.abs()), y0.abs().max(y1.abs()));
    let (x_log, y_log, y_hidden) = (panel.x_log, panel.y_log, panel.y_ticks_hidden);
    let fx = move |v: &f64| {
        if x_log {
            log_tick(*v)
        } else {
            format_tick(*v, x_span, x_mag)
        }
    };
    let fy = move |v: &f64| {
        if y_hidden {
            String::new()
        } else if y_log {
            log_tick(*v)
        } else {
            format_tick(*v, y_span, y_mag)
        }
    };
    let grey = RGBColor(80, 80, 80);
    let mut mesh = chart.configure_mesh();
    mesh.light_line_style(RGBColor(244, 244, 244))
        .bold_line_style(RGBColor(220, 220, 220))
        .axis_style(grey)
        .label_style((FAMILY, 14).into_font().color(&grey))
        .axis_desc_style((FAMILY, 15).into_font().color(&BLACK))
        .x_labels(if x_log { 24 } else { 14 })
        .y_labels(if y_log { 16 } else { 8 })
        .max_light_lines(4)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .y_desc(panel.y_label.as_str());
    if let Some(x) = &panel.x_label {
        mesh.x_desc(x.as_str());
    }
    mesh.draw()?;
    let (pw, ph) = chart.plotting_area().dim_in_pixel();
    let (dx, dy) = (x_span / pw.max(1) as f64, y_span / ph.max(1) as f64);

    // Limit lines below the data.
    for h in &panel.hlines {
        if h.y < y0 || h.y > y1 {
            continue;
        }
        let pts = vec![(x0, h.y), (x1, h.y)];
        draw_polyline(&mut chart, &pts, h.color, h.dashed, brush, (dx, dy))?;
    }
    // Event markers.
    for v in &panel.vlines {
        if v.x < x0 || v.x > x1 {
            continue;
        }
        let pts = vec![(v.x, y0), (v.x, y1)];
        draw_polyline(&mut chart, &pts, v.color, true, brush, (dx, dy))?;
    }
    // Min/max bands, then lines, the first series last (on top); dashed series (coinciding
    // with another) above all.
    for s in &panel.series {
        if s.band.is_empty() {
            continue;
        }
        let tint = tint(s.color, 0.8);
        let up = s.band.iter().map(|&(x, _, hi)| (x, hi));
        let down = s.band.iter().rev().map(|&(x, lo, _)| (x, lo));
        let poly: Vec<(f64, f64)> = up.chain(down).collect();
        chart.draw_series(std::iter::once(Polygon::new(poly, tint.filled())))?;
    }
    let order: Vec<usize> = (0..panel.series.len())
        .rev()
        .filter(|&i| !panel.series[i].dashed)
        .chain((0..panel.series.len()).filter(|&i| panel.series[i].dashed))
        .collect();
    for i in order {
        let s = &panel.series[i];
        match s.kind {
            Kind::Points => {
                let pts = s.segments.iter().flatten().copied();
                chart.draw_series(pts.map(|p| Circle::new(p, 2, s.color.filled())))?;
            }
            Kind::Line => {
                for seg in &s.segments {
                    if let [p] = seg.as_slice() {
                        chart.draw_series(std::iter::once(Circle::new(*p, 2, s.color.filled())))?;
                        continue;
                    }
                    draw_polyline(&mut chart, seg, s.color, s.dashed, brush, (dx, dy))?;
                }
            }
        }
    }
    // Alarm and warning strip along the top.
    for b in &panel.bands {
        let (a, z) = (b.x0.max(x0), b.x1.min(x1).max(b.x0.max(x0) + dx));
        if a > x1 {
            continue;
        }
        let (lo, hi) = b.rows.unwrap_or((y1 - STRIP * dy, y1));
        let r = Rectangle::new([(a, lo), (z, hi)], b.color.filled());
        chart.draw_series(std::iter::once(r))?;
    }
    for (x, y, text) in &panel.texts {
        chart.draw_series(std::iter::once(Text::new(
            text.clone(),
            (*x, *y),
            (FAMILY, 13).into_font().color(&RGBColor(40, 40, 40)),
        )))?;
    }
    // Marker tags.
    let tag_font = (FAMILY, 12).into_font().color(&RGBColor(60, 60, 60));
    let plot = chart.plotting_area();
    let mut last_px = i32::MIN;
    for v in &panel.vlines {
        if v.x < x0 || v.x > x1 || v.tag.is_empty() {
            continue;
        }
        let (px, py) = plot.map_coordinate(&(v.x, y1));
        if px - last_px < 70 {
            continue;
        }
        last_px = px;
        let cb = chart_area.get_base_pixel();
        chart_area.draw_text(&v.tag, &tag_font, (px - cb.0 + 3, py - cb.1 + 9))?;
    }
    draw_legend(panel, &legend_area, plot.get_base_pixel())
}

fn draw_polyline<DB: DrawingBackend, CT: plotters::coord::CoordTranslate<From = (f64, f64)>>(
    chart: &mut ChartContext<'_, DB, CT>,
    pts: &[(f64, f64)],
    color: RGBColor,
    dashed: bool,
    brush: bool,
    (dx, dy): (f64, f64),
) -> DrawResult<DB> {
    if brush {
        // plotters' bitmap backend polygonises wide lines with miter joins that spike out of the
        // plot on noisy data; a 2x2 px brush of 1 px lines has no joins at all.
        for (ox, oy) in [(0.0, 0.0), (dx, 0.0), (0.0, dy), (dx, dy)] {
            let it = pts.iter().map(move |&(x, y)| (x + ox, y + oy));
            if dashed {
                chart.draw_series(DashedLineSeries::new(it, 9, 6, color.stroke_width(1)))?;
            } else {
                chart.draw_series(LineSeries::new(it, color.stroke_width(1)))?;
            }
        }
    } else if dashed {
        let it = pts.iter().copied();
        chart.draw_series(DashedLineSeries::new(it, 9, 6, color.stroke_width(2)))?;
    } else {
        let it = pts.iter().copied();
        chart.draw_series(LineSeries::new(it, color.stroke_width(2)))?;
    }
    Ok(())
}

/// A legend sample: colour, dashed, filled box (instead of a line).
type Sample = (RGBColor, bool, bool);

/// The legend in the column right of the chart: series, limit lines, bands, notes.
fn draw_legend<DB: DrawingBackend>(
    panel: &PlotPanel,
    area: &DrawingArea<DB, Shift>,
    plot_base: (i32, i32),
) -> DrawResult<DB> {
    let font = (FAMILY, 14).into_font().color(&BLACK);
    let note_font = (FAMILY, 13).into_font().color(&RGBColor(90, 90, 90));
    let base = area.get_base_pixel();
    let (_, ah) = area.dim_in_pixel();
    let mut y = (plot_base.1 - base.1).max(0) + 6;
    let x = 4;
    let bottom = ah as i32 - 8;
    let mut entries: Vec<(Option<Sample>, String)> = Vec::new();
    for s in &panel.series {
        if let Some(l) = &s.label {
            entries.push((Some((s.color, s.dashed, false)), l.clone()));
        }
    }
    let mut seen = Vec::<String>::new();
    for h in &panel.hlines {
        if !seen.contains(&h.label) {
            seen.push(h.label.clone());
            entries.push((Some((h.color, h.dashed, false)), h.label.clone()));
        }
    }
    for b in &panel.bands {
        if !seen.contains(&b.label) {
            seen.push(b.label.clone());
            entries.push((Some((b.color, false, true)), b.label.clone()));
        }
    }
    for (sample, text) in &entries {
        if y + LEGEND_ROW > bottom {
            area.draw_text("…", &font, (x + 34, y))?;
            return Ok(());
        }
        if let Some((color, dashed, bar)) = *sample {
            let cy = y + 8;
            if bar {
                area.draw(&Rectangle::new(
                    [(x, cy - 5), (x + 26, cy + 5)],
                    color.filled(),
                ))?;
            } else if dashed {
                for k in 0..3 {
                    let a = x + k * 10;
                    area.draw(&PathElement::new(
                        vec![(a, cy), (a + 6, cy)],
                        color.stroke_width(3),
                    ))?;
                }
            } else {
                area.draw(&PathElement::new(
                    vec![(x, cy), (x + 26, cy)],
                    color.stroke_width(3),
                ))?;
            }
        }
        for (k, line) in wrap(text, 36).iter().enumerate() {
            if k > 0 {
                y += LEGEND_ROW - 3;
            }
            area.draw_text(line, &font, (x + 34, y))?;
        }
        y += LEGEND_ROW;
    }
    for n in &panel.notes {
        for line in wrap(n, 42) {
            if y + LEGEND_ROW > bottom {
                return Ok(());
            }
            area.draw_text(&line, &note_font, (x, y))?;
            y += LEGEND_ROW - 2;
        }
    }
    Ok(())
}

/// Word-wraps `text` at spaces to lines of at most `width` characters (a longer word stands
/// alone on its line); an empty text is one empty line. Used by the run, campaign and study
/// figures' legends.
pub fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut cur = String::new();
    for word in text.split(' ') {
        if !cur.is_empty() && cur.chars().count() + 1 + word.chars().count() > width {
            lines.push(std::mem::take(&mut cur));
        }
        if !cur.is_empty() {
            cur.push(' ');
        }
        cur.push_str(word);
    }
    if !cur.is_empty() || lines.is_empty() {
        lines.push(cur);
    }
    lines
}

/// `c` mixed with white: 0 = `c`, 1 = white.
pub(crate) fn tint(c: RGBColor, white: f64) -> RGBColor {
    let m = |v: u8| (f64::from(v) + (255.0 - f64::from(v)) * white).round() as u8;
    RGBColor(m(c.0), m(c.1), m(c.2))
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

/// Tick label on a log10 axis: `10^k` at integer k, nothing between.
fn log_tick(v: f64) -> String {
    let r = v.round();
    if (v - r).abs() < 1e-6 {
        let k = r as i32;
        match k {
            0 => "1".into(),
            1 => "10".into(),
            -1 => "0.1".into(),
            -2 => "0.01".into(),
            _ => format!("1e{}", k).replace('-', "\u{2212}"),
        }
    } else {
        String::new()
    }
}

/// Tick label for value `v` on an axis spanning `span` whose largest magnitude is `mag`:
/// enough decimals for about 4 significant digits of the span, trailing zeros removed, a
/// typographic minus, never `-0`. Very large (≥ 10⁶) or very small (< 10⁻⁴) magnitudes use
/// an exponent (`2.5e13`) so labels stay short.
pub(crate) fn format_tick(v: f64, span: f64, mag: f64) -> String {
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
        assert_eq!(log_tick(-3.0), "1e\u{2212}3");
        assert_eq!(log_tick(-2.5), "");
        assert_eq!(log_tick(0.0), "1");
    }

    #[test]
    fn wraps() {
        assert_eq!(wrap("a b c", 3), vec!["a b", "c"]);
        assert_eq!(wrap("", 3), vec![""]);
    }
}
