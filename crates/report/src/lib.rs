//! PNG and SVG plots of a gangway simulator run.
//!
//! A [`View`] is one figure: one or more stacked [`Panel`]s sharing the x axis (the channel
//! `time`, in s). Each panel draws [`Trace`]s, columns of a [`Table`] looked up by channel
//! name. [`standard_views`] gives the figures of the thesis's results chapter; [`render`]
//! draws views into PNG and/or SVG files.
//!
//! Drawing uses the embedded DejaVu Sans font (see `assets/DejaVuSans-LICENSE.txt`), so no
//! system font lookup takes place and output is byte-for-byte reproducible.
#![deny(missing_docs)]

mod draw;
mod views;

use std::path::{Path, PathBuf};

pub use gw_record::Table;
pub use views::standard_views;

/// Width of every figure (px).
pub const FIGURE_WIDTH: u32 = 1400;
/// Height of one panel (px).
pub const PANEL_HEIGHT: u32 = 300;
/// Extra figure height for the title band and the bottom time axis (px).
pub const TITLE_HEIGHT: u32 = 80;
/// A trace with more points than this is reduced to a min/max envelope per pixel column
/// before drawing (peaks survive).
pub const MAX_POINTS_PER_TRACE: usize = 4000;
/// Name of the x-axis channel (time, s).
pub const TIME_CHANNEL: &str = "time";

/// One line in a panel: a channel of the table, optionally scaled and relabelled.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// Channel name (without unit), e.g. `Luff angle`.
    pub channel: String,
    /// Legend label. `None`: `name [unit]` (with the table's unit), `−name [unit]` when
    /// `scale` is −1, `scale·name [unit]` for other scales. In a given label, `{unit}` is
    /// replaced by the channel's unit.
    pub label: Option<String>,
    /// Factor applied to the data before drawing [-] (1 = as logged, −1 = inverted).
    pub scale: f64,
}

impl Trace {
    /// The channel as logged (scale 1, default label).
    pub fn new(channel: impl Into<String>) -> Self {
        Trace {
            channel: channel.into(),
            label: None,
            scale: 1.0,
        }
    }

    /// The channel multiplied by `scale` [-].
    pub fn scaled(channel: impl Into<String>, scale: f64) -> Self {
        Trace {
            scale,
            ..Trace::new(channel)
        }
    }

    /// Sets the legend label (`{unit}` is replaced by the channel's unit).
    pub fn with_label(mut self, label: impl Into<String>) -> Self {
        self.label = Some(label.into());
        self
    }

    /// The legend label for a channel with the given unit.
    pub fn legend_label(&self, unit: &str) -> String {
        if let Some(l) = &self.label {
            return l.replace("{unit}", unit);
        }
        let name = if self.scale == 1.0 {
            self.channel.clone()
        } else if self.scale == -1.0 {
            format!("\u{2212}{}", self.channel)
        } else {
            format!("{}\u{b7}{}", self.scale, self.channel)
        };
        if unit.is_empty() {
            name
        } else {
            format!("{name} [{unit}]")
        }
    }
}

/// One plot of a figure: a title, a y-axis label and its traces.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Title drawn above the panel.
    pub title: String,
    /// Y-axis label, e.g. `angle [deg]`. `{unit}` is replaced by the unit of the panel's first
    /// drawn trace, so the axis always states the logged unit.
    pub y_label: String,
    /// The lines, drawn in order (the last on top), coloured from a fixed palette.
    pub traces: Vec<Trace>,
}

impl Panel {
    /// A panel with the given title, y-axis label and traces.
    pub fn new(title: impl Into<String>, y_label: impl Into<String>, traces: Vec<Trace>) -> Self {
        Panel {
            title: title.into(),
            y_label: y_label.into(),
            traces,
        }
    }
}

/// One figure (one output file per format): stacked panels sharing the time axis.
#[derive(Debug, Clone, PartialEq)]
pub struct View {
    /// File name without extension, e.g. `luffing` → `luffing.png`.
    pub file_stem: String,
    /// Figure title, drawn on top.
    pub title: String,
    /// Panels from top to bottom.
    pub panels: Vec<Panel>,
}

impl View {
    /// A view with the given file stem, title and panels.
    pub fn new(file_stem: impl Into<String>, title: impl Into<String>, panels: Vec<Panel>) -> Self {
        View {
            file_stem: file_stem.into(),
            title: title.into(),
            panels,
        }
    }
}

/// Output file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// 8-bit RGB PNG, [`FIGURE_WIDTH`] × ([`PANEL_HEIGHT`] · panels + [`TITLE_HEIGHT`]) px.
    Png,
    /// SVG of the same size (text as `<text>` elements, font family `sans-serif`).
    Svg,
}

impl Format {
    /// File name extension without dot: `png` or `svg`.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Svg => "svg",
        }
    }
}

/// What can go wrong while rendering.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// The table has no `time` channel to use as x axis.
    #[error("the table has no `{TIME_CHANNEL}` channel")]
    NoTime,
    /// The output directory could not be created.
    #[error("cannot create output directory {}: {source}", path.display())]
    CreateDir {
        /// The directory.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// Drawing a figure failed.
    #[error("cannot draw {}: {what}", path.display())]
    Draw {
        /// The file being drawn.
        path: PathBuf,
        /// What went wrong.
        what: String,
    },
    /// Encoding the PNG failed.
    #[error("cannot encode {}: {what}", path.display())]
    Encode {
        /// The file being encoded.
        path: PathBuf,
        /// What went wrong.
        what: String,
    },
    /// Writing a file failed.
    #[error(transparent)]
    Write(#[from] gw_record::RecordError),
}

/// Draws `views` of `table` into `out_dir` (created if missing), one file
/// `<out_dir>/<file_stem>.<ext>` per view and format, each written atomically (rendered in
/// memory, then temp file + rename).
///
/// A trace whose channel is not in the table is skipped, so is a panel left without traces and
/// a view left without panels (none of these is an error). Returns the files written, in the
/// order views × formats.
///
/// Errors: the table has no `time` channel, a directory or file cannot be written.
pub fn render(
    table: &Table,
    views: &[View],
    out_dir: &Path,
    formats: &[Format],
) -> Result<Vec<PathBuf>, ReportError> {
    let time = table.column(TIME_CHANNEL).ok_or(ReportError::NoTime)?;
    draw::register_font();
    let mut written = Vec::new();
    let mut dir_made = false;
    for view in views {
        let Some(mut figure) = draw::Figure::resolve(table, time, view) else {
            continue;
        };
        if !dir_made {
            std::fs::create_dir_all(out_dir).map_err(|source| ReportError::CreateDir {
                path: out_dir.to_path_buf(),
                source,
            })?;
            dir_made = true;
        }
        for &format in formats {
            let path = out_dir.join(format!("{}.{}", view.file_stem, format.extension()));
            let bytes = match format {
                Format::Png => figure.png(&path)?,
                Format::Svg => figure.svg(&path)?.into_bytes(),
            };
            gw_record::write_atomic(&path, &bytes)?;
            written.push(path);
        }
    }
    Ok(written)
}
