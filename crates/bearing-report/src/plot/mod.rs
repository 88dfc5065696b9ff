//! Figures, drawn once and written twice: PNG for reading, SVG for
//! printing. plotters is built without fontconfig or FreeType, so the
//! figures need no system fonts: DejaVu Sans is embedded in the crate
//! (`assets/`, with its licence) and registered before the first figure.

mod heatmap;
mod lines;

pub use heatmap::{HeatCell, HeatMap};
pub use lines::{Line, Marker, Panel, PanelFigure, XAxis, decimate};

use crate::error::ReportError;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// The family every figure asks for; the embedded font answers to it.
pub(crate) const FAMILY: &str = "sans-serif";

fn ensure_font() -> Result<(), String> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            register_font(FAMILY, FontStyle::Normal, FONT)
                .map_err(|_| "the embedded DejaVu Sans font does not load".to_string())
        })
        .clone()
}

/// Something drawable on any plotters backend.
pub trait Figure {
    /// Pixels for PNG, user units for SVG.
    fn size(&self) -> (u32, u32) {
        (900, 600)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

/// plotters' errors as text: a figure error is reported, never matched.
pub(crate) fn text_error(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// Writes `DIR/STEM.png` and `DIR/STEM.svg`; returns their paths.
pub fn render(figure: &impl Figure, dir: &Path, stem: &str) -> Result<[PathBuf; 2], ReportError> {
    let png = dir.join(format!("{stem}.png"));
    let svg = dir.join(format!("{stem}.svg"));
    let fail = |path: &Path| {
        let path = path.to_path_buf();
        move |message| ReportError::Figure { path, message }
    };
    ensure_font().map_err(fail(&png))?;
    let size = figure.size();
    let mut pixels = vec![0u8; size.0 as usize * size.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, size).into_drawing_area();
        root.fill(&WHITE).map_err(text_error).map_err(fail(&png))?;
        figure.draw(&root).map_err(fail(&png))?;
        root.present().map_err(text_error).map_err(fail(&png))?;
    }
    write_png(&png, size, &pixels).map_err(fail(&png))?;
    {
        let root = SVGBackend::new(&svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(text_error).map_err(fail(&svg))?;
        figure.draw(&root).map_err(fail(&svg))?;
        root.present().map_err(text_error).map_err(fail(&svg))?;
    }
    Ok([png, svg])
}

/// Encodes RGB pixels at the best compression: figures are committed with
/// reports, and this halves them against the encoder's default.
fn write_png(path: &Path, (width, height): (u32, u32), rgb: &[u8]) -> Result<(), String> {
    let file = std::fs::File::create(path).map_err(text_error)?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Best);
    encoder.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
    let mut writer = encoder.write_header().map_err(text_error)?;
    writer.write_image_data(rgb).map_err(text_error)?;
    writer.finish().map_err(text_error)
}

/// Ten colours that stay apart in print (the "tab10" set).
pub(crate) fn color(i: usize) -> RGBColor {
    const TAB10: [(u8, u8, u8); 10] = [
        (31, 119, 180),
        (255, 127, 14),
        (44, 160, 44),
        (214, 39, 40),
        (148, 103, 189),
        (140, 86, 75),
        (227, 119, 194),
        (127, 127, 127),
        (188, 189, 34),
        (23, 190, 207),
    ];
    let (r, g, b) = TAB10[i % TAB10.len()];
    RGBColor(r, g, b)
}

/// A file name part from free text: `defect_kind` stays, `a/b c` becomes
/// `a-b-c`.
pub fn slug(text: &str) -> String {
    let mut out = String::new();
    for c in text.chars() {
        if c.is_ascii_alphanumeric() || c == '_' || c == '.' {
            out.push(c.to_ascii_lowercase());
        } else if !out.ends_with('-') {
            out.push('-');
        }
    }
    out.trim_matches('-').to_string()
}
