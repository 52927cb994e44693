//! The campaign figures, drawn with plotters in the style of `gw-report` (embedded DejaVu
//! Sans, 1400 px wide, legends outside the data, the Okabe–Ito colours): PNG and SVG of each,
//! byte-for-byte reproducible.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::input::CampaignError;

/// Font family (registered by `gw_report::register_font`).
const FAMILY: &str = gw_report::FONT_FAMILY;
/// Figure width [px].
pub const WIDTH: u32 = 1400;
/// Figure height [px].
pub const HEIGHT: u32 = 700;

/// The report palette (Okabe & Ito, then Tol's muted colours), shared with the run reports.
pub use gw_report::PALETTE;
/// Grey of the Hs-threshold comparison and of cells not simulated.
pub const GREY: RGBColor = RGBColor(150, 150, 150);
/// Dark red of failed simulations.
pub const FAILED: RGBColor = RGBColor(140, 20, 30);

/// Viridis anchors (matplotlib's colour map at 0, ¼, ½, ¾, 1): perceptually uniform and
/// colour-blind safe.
const VIRIDIS: [(u8, u8, u8); 5] = [
    (68, 1, 84),
    (59, 82, 139),
    (33, 145, 140),
    (94, 201, 98),
    (253, 231, 37),
];

/// The colour of operability `v` ∈ [0, 1].
pub fn scale(v: f64) -> RGBColor {
    let v = if v.is_finite() {
        v.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = v * 4.0;
    let i = (x.floor() as usize).min(3);
    let f = x - i as f64;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    let m = |p: u8, q: u8| (f64::from(p) + (f64::from(q) - f64::from(p)) * f).round() as u8;
    RGBColor(m(a.0, b.0), m(a.1, b.1), m(a.2, b.2))
}

fn text_on(c: RGBColor) -> &'static RGBColor {
    let l = 0.299 * f64::from(c.0) + 0.587 * f64::from(c.1) + 0.114 * f64::from(c.2);
    if l < 140.0 {
        &WHITE
    } else {
        &BLACK
    }
}

/// Grey of axis captions of the roses.
const AXIS_GREY: RGBColor = RGBColor(90, 90, 90);

/// A class of a grid figure.
#[derive(Clone, Debug)]
pub struct GridBox {
    /// Centre on x (period) and y (Hs), and the class widths.
    pub x: f64,
    /// Centre on y.
    pub y: f64,
    /// Width on x.
    pub w: f64,
    /// Height on y.
    pub h: f64,
    /// Fill colour.
    pub color: RGBColor,
    /// Text in the box.
    pub label: String,
}

/// A series of a bar figure.
#[derive(Clone, Debug)]
pub struct BarSeries {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// Value per group.
    pub values: Vec<f64>,
    /// Interval per group.
    pub interval: Vec<Option<(f64, f64)>>,
}

/// A line of a line figure, with an optional band.
#[derive(Clone, Debug)]
pub struct LineSeries {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// Points.
    pub points: Vec<(f64, f64)>,
    /// Band (x, lo, hi).
    pub band: Vec<(f64, f64, f64)>,
    /// Dashed.
    pub dashed: bool,
}

/// A wedge of a rose.
#[derive(Clone, Debug)]
pub struct Wedge {
    /// Screen angle of its centre, clockwise from up [deg].
    pub angle: f64,
    /// Angular width [deg].
    pub width: f64,
    /// Radius as a fraction of the full circle (operability) [-].
    pub value: f64,
    /// Label at its tip.
    pub label: String,
}

/// A panel of a rose figure.
#[derive(Clone, Debug)]
pub struct RosePanel {
    /// Title.
    pub title: String,
    /// Label of up / right / down / left (empty: none).
    pub axes: [String; 4],
    /// Wedges.
    pub wedges: Vec<Wedge>,
}

/// What a figure shows.
#[derive(Clone, Debug)]
pub enum Content {
    /// Boxes on an Hs × period plane with a legend (colour scale or categories).
    Grid {
        /// x-axis label.
        x_label: String,
        /// y-axis label.
        y_label: String,
        /// Boxes.
        boxes: Vec<GridBox>,
        /// Legend: (text, colour); empty: the operability colour scale.
        legend: Vec<(String, RGBColor)>,
    },
    /// Grouped bars with intervals.
    Bars {
        /// Group labels.
        groups: Vec<String>,
        /// y-axis label.
        y_label: String,
        /// Upper end of the y axis.
        y_max: f64,
        /// Series.
        series: Vec<BarSeries>,
    },
    /// Lines.
    Lines {
        /// x-axis label.
        x_label: String,
        /// y-axis label.
        y_label: String,
        /// x range.
        x_range: (f64, f64),
        /// y range.
        y_range: (f64, f64),
        /// Series.
        series: Vec<LineSeries>,
    },
    /// Roses side by side.
    Rose(Vec<RosePanel>),
}

/// A campaign figure.
#[derive(Clone, Debug)]
pub struct Figure {
    /// File stem.
    pub stem: String,
    /// Title.
    pub title: String,
    /// Content.
    pub content: Content,
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

fn font(size: u32) -> TextStyle<'static> {
    TextStyle::from((FAMILY, size).into_font()).color(&BLACK)
}

fn centred(size: u32, c: &RGBColor) -> TextStyle<'_> {
    TextStyle::from((FAMILY, size).into_font())
        .color(c)
        .pos(Pos::new(HPos::Center, VPos::Center))
}

/// Legend column right of the data [px].
const LEGEND: u32 = 300;

fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    items: &[(String, RGBColor, bool)],
) -> DrawResult<DB> {
    let mut y = 40;
    for (t, c, line) in items {
        if *line {
            area.draw(&PathElement::new(vec![(8, y), (38, y)], c.stroke_width(3)))?;
        } else {
            area.draw(&Rectangle::new([(8, y - 8), (34, y + 8)], c.filled()))?;
        }
        let mut row = y;
        for part in gw_report::wrap_words(t, 30) {
            area.draw_text(&part, &font(15), (46, row - 8))?;
            row += 19;
        }
        y = row + 8;
    }
    Ok(())
}

fn tick(v: f64) -> String {
    let r = (v * 1000.0).round() / 1000.0;
    if r == r.round() {
        format!("{r:.0}")
    } else {
        format!("{r}")
    }
}

impl Figure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        root.fill(&WHITE)?;
        let (top, body) = root.split_vertically(56);
        top.draw_text(&self.title, &centred(24, &BLACK), (WIDTH as i32 / 2, 30))?;
        match &self.content {
            Content::Grid {
                x_label,
                y_label,
                boxes,
                legend,
            } => {
                let (chart_area, leg) = body.split_horizontally(WIDTH - LEGEND);
                let x0 = boxes
                    .iter()
                    .map(|b| b.x - b.w / 2.0)
                    .fold(f64::INFINITY, f64::min);
                let x1 = boxes
                    .iter()
                    .map(|b| b.x + b.w / 2.0)
                    .fold(f64::NEG_INFINITY, f64::max);
                let y0 = boxes
                    .iter()
                    .map(|b| b.y - b.h / 2.0)
                    .fold(f64::INFINITY, f64::min)
                    .min(0.0);
                let y1 = boxes
                    .iter()
                    .map(|b| b.y + b.h / 2.0)
                    .fold(f64::NEG_INFINITY, f64::max);
                let (x0, x1, y1) = if boxes.is_empty() {
                    (0.0, 1.0, 1.0)
                } else {
                    (x0, x1, y1)
                };
                let mut chart = ChartBuilder::on(&chart_area)
                    .margin(12)
                    .x_label_area_size(50)
                    .y_label_area_size(70)
                    .build_cartesian_2d(x0..x1, y0..y1)?;
                chart
                    .configure_mesh()
                    .disable_mesh()
                    .x_desc(x_label.as_str())
                    .y_desc(y_label.as_str())
                    .label_style((FAMILY, 15).into_font().color(&RGBColor(70, 70, 70)))
                    .axis_desc_style((FAMILY, 16).into_font().color(&BLACK))
                    .x_label_formatter(&|v| tick(*v))
                    .y_label_formatter(&|v| tick(*v))
                    .draw()?;
                let plot = chart.plotting_area();
                for b in boxes {
                    let r = [
                        (b.x - b.w / 2.0, b.y - b.h / 2.0),
                        (b.x + b.w / 2.0, b.y + b.h / 2.0),
                    ];
                    plot.draw(&Rectangle::new(r, b.color.filled()))?;
                    plot.draw(&Rectangle::new(r, WHITE.stroke_width(1)))?;
                }
                // labels only where they fit (boxes at least 26 px high and 40 px wide)
                let px = |x: f64, y: f64| plot.map_coordinate(&(x, y));
                for b in boxes {
                    let (a, c) = (
                        px(b.x - b.w / 2.0, b.y - b.h / 2.0),
                        px(b.x + b.w / 2.0, b.y + b.h / 2.0),
                    );
                    if (c.0 - a.0).abs() >= 40 && (a.1 - c.1).abs() >= 22 && !b.label.is_empty() {
                        plot.draw(&Text::new(
                            b.label.clone(),
                            (b.x, b.y),
                            centred(15, text_on(b.color)),
                        ))?;
                    }
                }
                if legend.is_empty() {
                    // colour scale
                    let (lx, ly, lh) = (20, 40, 400);
                    for i in 0..lh {
                        let v = 1.0 - f64::from(i) / f64::from(lh - 1);
                        leg.draw(&Rectangle::new(
                            [(lx, ly + i), (lx + 30, ly + i + 1)],
                            scale(v).filled(),
                        ))?;
                    }
                    for k in 0..=4 {
                        let v = f64::from(k) / 4.0;
                        let y = ly + ((1.0 - v) * f64::from(lh - 1)) as i32;
                        leg.draw_text(&format!("{:.0} %", v * 100.0), &font(15), (lx + 40, y - 8))?;
                    }
                    leg.draw_text("operability", &font(16), (lx, ly + lh + 16))?;
                } else {
                    let items: Vec<(String, RGBColor, bool)> =
                        legend.iter().map(|(t, c)| (t.clone(), *c, false)).collect();
                    draw_legend(&leg, &items)?;
                }
            }
            Content::Bars {
                groups,
                y_label,
                y_max,
                series,
            } => {
                let (chart_area, leg) = body.split_horizontally(WIDTH - LEGEND);
                let n = groups.len().max(1) as f64;
                let mut chart = ChartBuilder::on(&chart_area)
                    .margin(12)
                    .x_label_area_size(50)
                    .y_label_area_size(70)
                    .build_cartesian_2d(-0.5..n - 0.5, 0.0..*y_max)?;
                let g = groups.clone();
                chart
                    .configure_mesh()
                    .disable_x_mesh()
                    .x_labels(groups.len().max(1))
                    .x_label_formatter(&move |v: &f64| {
                        let r = v.round();
                        if (v - r).abs() < 1e-6 && r >= 0.0 {
                            g.get(r as usize).cloned().unwrap_or_default()
                        } else {
                            String::new()
                        }
                    })
                    .y_desc(y_label.as_str())
                    .y_label_formatter(&|v| tick(*v))
                    .label_style((FAMILY, 15).into_font().color(&RGBColor(70, 70, 70)))
                    .axis_desc_style((FAMILY, 16).into_font().color(&BLACK))
                    .bold_line_style(RGBColor(225, 225, 225))
                    .light_line_style(RGBColor(245, 245, 245))
                    .draw()?;
                let k = series.len().max(1) as f64;
                let bw = 0.8 / k;
                for (j, s) in series.iter().enumerate() {
                    for (i, v) in s.values.iter().enumerate() {
                        let x0 = i as f64 - 0.4 + j as f64 * bw;
                        if v.is_finite() {
                            chart.draw_series(std::iter::once(Rectangle::new(
                                [(x0 + 0.01, 0.0), (x0 + bw - 0.01, *v)],
                                s.color.filled(),
                            )))?;
                        }
                        if let Some(Some((lo, hi))) = s.interval.get(i) {
                            let xc = x0 + bw / 2.0;
                            let st = BLACK.stroke_width(2);
                            chart.draw_series(std::iter::once(PathElement::new(
                                vec![(xc, *lo), (xc, *hi)],
                                st,
                            )))?;
                            for y in [*lo, *hi] {
                                chart.draw_series(std::iter::once(PathElement::new(
                                    vec![(xc - bw / 5.0, y), (xc + bw / 5.0, y)],
                                    st,
                                )))?;
                            }
                        }
                    }
                }
                let items: Vec<(String, RGBColor, bool)> = series
                    .iter()
                    .map(|s| (s.label.clone(), s.color, false))
                    .collect();
                draw_legend(&leg, &items)?;
            }
            Content::Lines {
                x_label,
                y_label,
                x_range,
                y_range,
                series,
            } => {
                let (chart_area, leg) = body.split_horizontally(WIDTH - LEGEND);
                let mut chart = ChartBuilder::on(&chart_area)
                    .margin(12)
                    .x_label_area_size(50)
                    .y_label_area_size(70)
                    .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)?;
                chart
                    .configure_mesh()
                    .x_desc(x_label.as_str())
                    .y_desc(y_label.as_str())
                    .x_label_formatter(&|v| tick(*v))
                    .y_label_formatter(&|v| tick(*v))
                    .label_style((FAMILY, 15).into_font().color(&RGBColor(70, 70, 70)))
                    .axis_desc_style((FAMILY, 16).into_font().color(&BLACK))
                    .bold_line_style(RGBColor(225, 225, 225))
                    .light_line_style(RGBColor(245, 245, 245))
                    .draw()?;
                for s in series {
                    if !s.band.is_empty() {
                        let mut poly: Vec<(f64, f64)> = s.band.iter().map(|b| (b.0, b.2)).collect();
                        poly.extend(s.band.iter().rev().map(|b| (b.0, b.1)));
                        chart.draw_series(std::iter::once(Polygon::new(
                            poly,
                            s.color.mix(0.2).filled(),
                        )))?;
                    }
                    if s.dashed {
                        chart.draw_series(DashedLineSeries::new(
                            s.points.clone(),
                            10,
                            6,
                            s.color.stroke_width(3),
                        ))?;
                    } else {
                        chart.draw_series(plotters::series::LineSeries::new(
                            s.points.clone(),
                            s.color.stroke_width(3),
                        ))?;
                    }
                    chart.draw_series(
                        s.points
                            .iter()
                            .map(|p| Circle::new(*p, 4, s.color.filled())),
                    )?;
                }
                let items: Vec<(String, RGBColor, bool)> = series
                    .iter()
                    .map(|s| (s.label.clone(), s.color, true))
                    .collect();
                draw_legend(&leg, &items)?;
            }
            Content::Rose(panels) => {
                let (rose_area, leg) = body.split_horizontally(WIDTH - LEGEND);
                let areas = rose_area.split_evenly((1, panels.len().max(1)));
                for (p, a) in panels.iter().zip(&areas) {
                    let (w, h) = a.dim_in_pixel();
                    let (cx, cy) = (w as f64 / 2.0, h as f64 / 2.0 + 18.0);
                    let r = (w.min(h) as f64 / 2.0 - 95.0).max(40.0);
                    a.draw_text(&p.title, &centred(18, &BLACK), (cx as i32, 16))?;
                    let pt = |ang: f64, rho: f64| {
                        let t = ang.to_radians();
                        (
                            (cx + rho * t.sin()).round() as i32,
                            (cy - rho * t.cos()).round() as i32,
                        )
                    };
                    for k in 1..=4 {
                        let rr = r * f64::from(k) / 4.0;
                        a.draw(&Circle::new(
                            (cx as i32, cy as i32),
                            rr as i32,
                            RGBColor(215, 215, 215).stroke_width(1),
                        ))?;
                    }
                    for (wi, wd) in p.wedges.iter().enumerate() {
                        let rho = r * wd.value.clamp(0.0, 1.0);
                        let mut poly = vec![(cx.round() as i32, cy.round() as i32)];
                        let steps = 24;
                        for s in 0..=steps {
                            let ang = wd.angle - wd.width / 2.0
                                + wd.width * f64::from(s) / f64::from(steps);
                            poly.push(pt(ang, rho));
                        }
                        a.draw(&Polygon::new(poly.clone(), scale(wd.value).filled()))?;
                        poly.push((cx.round() as i32, cy.round() as i32));
                        a.draw(&PathElement::new(
                            poly,
                            RGBColor(60, 60, 60).stroke_width(1),
                        ))?;
                        // neighbouring labels alternate between three radii
                        let lp = pt(wd.angle, r + 22.0 + 17.0 * (wi % 3) as f64);
                        a.draw_text(&wd.label, &centred(13, &BLACK), lp)?;
                    }
                    for k in 1..=4 {
                        let rr = r * f64::from(k) / 4.0;
                        let lp = pt(225.0, rr);
                        a.draw_text(&format!("{} %", 25 * k), &centred(12, &AXIS_GREY), lp)?;
                    }
                    let ax = [(0.0, 0), (90.0, 1), (180.0, 2), (270.0, 3)];
                    for (ang, i) in ax {
                        if p.axes[i].is_empty() {
                            continue;
                        }
                        let lp = pt(ang, r + if i % 2 == 1 { 62.0 } else { 76.0 });
                        a.draw_text(&p.axes[i], &centred(14, &AXIS_GREY), lp)?;
                    }
                }
                let items = vec![
                    (
                        "radius and colour: operability".to_string(),
                        scale(0.75),
                        false,
                    ),
                    (
                        "wedges at the direction the waves come from".to_string(),
                        RGBColor(255, 255, 255),
                        false,
                    ),
                ];
                draw_legend(&leg, &items)?;
            }
        }
        Ok(())
    }

    /// The figure as PNG bytes (8-bit RGB).
    pub fn png(&self) -> Result<Vec<u8>, CampaignError> {
        let mut rgb = vec![255u8; WIDTH as usize * HEIGHT as usize * 3];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, (WIDTH, HEIGHT)).into_drawing_area();
            self.draw(&root)
                .and_then(|()| root.present())
                .map_err(|e| CampaignError::Output(format!("cannot draw {}: {e}", self.stem)))?;
        }
        let mut out = Vec::new();
        let mut enc = png::Encoder::new(&mut out, WIDTH, HEIGHT);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Default);
        let e = |e: png::EncodingError| {
            CampaignError::Output(format!("cannot encode {}: {e}", self.stem))
        };
        let mut w = enc.write_header().map_err(e)?;
        w.write_image_data(&rgb).map_err(e)?;
        w.finish().map_err(e)?;
        Ok(out)
    }

    /// The figure as SVG text.
    pub fn svg(&self) -> Result<String, CampaignError> {
        let mut s = String::new();
        {
            let root = SVGBackend::with_string(&mut s, (WIDTH, HEIGHT)).into_drawing_area();
            self.draw(&root)
                .and_then(|()| root.present())
                .map_err(|e| CampaignError::Output(format!("cannot draw {}: {e}", self.stem)))?;
        }
        Ok(s)
    }
}
