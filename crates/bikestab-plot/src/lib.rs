//! # bikestab-plot
//!
//! Pictures of data that `bikestab-model` computed: root loci, eigenvalues against speed,
//! Bode plots, time responses, the design-rule chart and design-space maps. This crate draws;
//! it computes no physics. Every figure is a plain data structure ([`Figure`]) rendered to an
//! SVG string ([`render_svg`]) or to an SVG or PNG file chosen by extension ([`render_file`]),
//! the file written whole or not at all.
//!
//! Text is drawn with DejaVu Sans, embedded (`fonts/`), so figures render the same on any
//! machine. Colours are the Okabe–Ito palette (safe for colour-blind readers) and viridis
//! for maps.
#![warn(missing_docs)]

mod draw;

use std::path::Path;

pub use draw::{contour_segments, PALETTE};

/// Why a figure could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The output file's extension is not one we write.
    #[error("cannot tell the image format of {path}: use a file name ending in .svg or .png")]
    UnknownFormat {
        /// The path given.
        path: String,
    },
    /// The size is out of range.
    #[error("image size {width} x {height} px is not allowed: width and height must be from 200 to 8000 px")]
    InvalidSize {
        /// Width (px).
        width: u32,
        /// Height (px).
        height: u32,
    },
    /// Nothing to draw.
    #[error("nothing to plot: {0}")]
    Empty(String),
    /// The drawing library failed.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// The file could not be written.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The path.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
}

/// A line with a label.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// Legend label.
    pub label: String,
    /// Points (x, y); `None` breaks the line.
    pub points: Vec<Option<(f64, f64)>>,
    /// Palette index (0–7).
    pub colour: usize,
    /// Dashed instead of solid.
    pub dashed: bool,
}

/// A labelled marker.
#[derive(Clone, Debug, PartialEq)]
pub struct Marker {
    /// Position.
    pub at: (f64, f64),
    /// Text beside it.
    pub label: String,
    /// Palette index.
    pub colour: usize,
}

/// Root locus (the report's Figure B-1): roots in the complex plane as speed rises.
#[derive(Clone, Debug, PartialEq)]
pub struct RootLocus {
    /// Title.
    pub title: String,
    /// One curve per root track (several per bicycle); arrows point along the curve order.
    pub tracks: Vec<Curve>,
    /// Markers at chosen speeds.
    pub markers: Vec<Marker>,
    /// View (x range, y range).
    pub view: ((f64, f64), (f64, f64)),
    /// A note under the plot (e.g. which modes lie off the view).
    pub note: String,
}

/// A vertical line at a speed, labelled.
#[derive(Clone, Debug, PartialEq)]
pub struct SpeedMark {
    /// Speed (display unit).
    pub at: f64,
    /// Label (with the value).
    pub label: String,
}

/// Eigenvalues against speed: real parts and frequencies, in two panels.
#[derive(Clone, Debug, PartialEq)]
pub struct Eigenvalues {
    /// Title.
    pub title: String,
    /// x-axis label, with unit.
    pub speed_label: String,
    /// Real parts against speed.
    pub real: Vec<Curve>,
    /// Frequencies against speed.
    pub frequency: Vec<Curve>,
    /// Speed intervals to shade (stable ranges).
    pub shaded: Vec<(f64, f64)>,
    /// Crossing speeds to mark.
    pub marks: Vec<SpeedMark>,
    /// Speed range.
    pub speed_range: (f64, f64),
    /// Real-part range shown.
    pub real_range: (f64, f64),
    /// Frequency range shown (Hz).
    pub frequency_range: (f64, f64),
    /// Note.
    pub note: String,
}

/// A Bode plot: magnitude and phase against frequency.
#[derive(Clone, Debug, PartialEq)]
pub struct Bode {
    /// Title.
    pub title: String,
    /// Magnitude label with unit.
    pub magnitude_label: String,
    /// Magnitude (dB) curves against frequency (Hz).
    pub magnitude: Vec<Curve>,
    /// Phase (deg) curves against frequency (Hz).
    pub phase: Vec<Curve>,
    /// Frequency range (Hz).
    pub frequency_range: (f64, f64),
}

/// One panel of a time response.
#[derive(Clone, Debug, PartialEq)]
pub struct ResponsePanel {
    /// y label with unit.
    pub label: String,
    /// The response.
    pub curve: Curve,
    /// The steady state, where the system is stable.
    pub steady_state: Option<f64>,
}

/// A time response: one panel per output.
#[derive(Clone, Debug, PartialEq)]
pub struct Response {
    /// Title.
    pub title: String,
    /// Panels.
    pub panels: Vec<ResponsePanel>,
    /// Time range (s).
    pub time_range: (f64, f64),
    /// Note.
    pub note: String,
}

/// A placed bicycle on the design chart.
#[derive(Clone, Debug, PartialEq)]
pub struct PlacedBicycle {
    /// Label.
    pub label: String,
    /// (head angle deg, trail in the display unit).
    pub at: (f64, f64),
    /// Passes the rule.
    pub pass: bool,
}

/// The design-rule chart (the report's Figure 4).
#[derive(Clone, Debug, PartialEq)]
pub struct DesignChart {
    /// Title.
    pub title: String,
    /// y label (which trail, unit).
    pub trail_label: String,
    /// The rule's region as a polygon (head angle deg, trail).
    pub region: Vec<(f64, f64)>,
    /// Legend label of the region.
    pub region_label: String,
    /// Bicycles.
    pub bicycles: Vec<PlacedBicycle>,
    /// View.
    pub view: ((f64, f64), (f64, f64)),
    /// Note.
    pub note: String,
}

/// A design-space map.
#[derive(Clone, Debug, PartialEq)]
pub struct Map {
    /// Title.
    pub title: String,
    /// x label with unit.
    pub x_label: String,
    /// y label with unit.
    pub y_label: String,
    /// Colour-bar label with unit.
    pub value_label: String,
    /// Grid x values (display unit), ascending.
    pub xs: Vec<f64>,
    /// Grid y values, ascending.
    pub ys: Vec<f64>,
    /// `values[j][i]` at `(xs[i], ys[j])`; `None` where undefined.
    pub values: Vec<Vec<Option<f64>>>,
    /// What an undefined cell means (legend).
    pub undefined_label: String,
    /// Contour levels.
    pub contours: Vec<f64>,
    /// Bicycles to place (x, y, label).
    pub bicycles: Vec<Marker>,
}

/// Any figure.
#[derive(Clone, Debug, PartialEq)]
pub enum Figure {
    /// Root locus.
    RootLocus(RootLocus),
    /// Eigenvalues against speed.
    Eigenvalues(Eigenvalues),
    /// Bode plot.
    Bode(Bode),
    /// Time response.
    Response(Response),
    /// Design-rule chart.
    DesignChart(DesignChart),
    /// Design-space map.
    Map(Map),
}

/// Image formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageFormat {
    /// Scalable vector graphics.
    Svg,
    /// Portable network graphics.
    Png,
}

impl ImageFormat {
    /// The format of a path, by its extension.
    pub fn of_path(path: &Path) -> Result<ImageFormat, PlotError> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase())
            .as_deref()
        {
            Some("svg") => Ok(ImageFormat::Svg),
            Some("png") => Ok(ImageFormat::Png),
            _ => Err(PlotError::UnknownFormat {
                path: path.display().to_string(),
            }),
        }
    }
}

fn check_size(width: u32, height: u32) -> Result<(), PlotError> {
    if (200..=8000).contains(&width) && (200..=8000).contains(&height) {
        Ok(())
    } else {
        Err(PlotError::InvalidSize { width, height })
    }
}

/// The figure as an SVG document of `width` × `height` px.
pub fn render_svg(fig: &Figure, width: u32, height: u32) -> Result<String, PlotError> {
    check_size(width, height)?;
    draw::register_fonts();
    let mut out = String::new();
    {
        let backend = plotters::backend::SVGBackend::with_string(&mut out, (width, height));
        draw::draw(fig, backend)?;
    }
    Ok(out)
}

/// Writes the figure to `path` (SVG or PNG by extension), whole or not at all: it is drawn
/// into a temporary file beside `path` and renamed over it only when complete.
pub fn render_file(fig: &Figure, width: u32, height: u32, path: &Path) -> Result<(), PlotError> {
    let format = ImageFormat::of_path(path)?;
    check_size(width, height)?;
    let io = |source| PlotError::Io {
        path: path.display().to_string(),
        source,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    if !dir.is_dir() {
        return Err(io(std::io::Error::new(
            std::io::ErrorKind::NotFound,
            "the folder does not exist",
        )));
    }
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let ext = if format == ImageFormat::Png {
        "png"
    } else {
        "svg"
    };
    let tmp = dir.join(format!(".{name}.{}.tmp.{ext}", std::process::id()));
    let result = (|| -> Result<(), PlotError> {
        match format {
            ImageFormat::Svg => {
                let svg = render_svg(fig, width, height)?;
                std::fs::write(&tmp, svg).map_err(io)?;
            }
            ImageFormat::Png => {
                draw::register_fonts();
                let backend = plotters::backend::BitMapBackend::new(&tmp, (width, height));
                draw::draw(fig, backend)?;
            }
        }
        std::fs::rename(&tmp, path).map_err(io)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
