//! Line charts in a grid of panels: main effects, time series, spectra.
//!
//! A logarithmic y axis is drawn as the base-10 logarithm of the values on
//! a linear axis, labelled with the values themselves: one code path for
//! both scales, and values under the round-off floor are clamped to it
//! rather than sent to minus infinity.

use super::{FAMILY, Figure, color, text_error};
use crate::format::tick;
use plotters::coord::Shift;
use plotters::prelude::*;

/// What the x axis holds.
#[derive(Debug, Clone, PartialEq)]
pub enum XAxis {
    Numeric,
    /// Evenly spaced categories at x = 0, 1, 2, ...
    Categories(Vec<String>),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub color: usize,
    /// Thin lines with dots, for a second statistic of the same channel.
    pub secondary: bool,
    /// Stroke width in pixels (secondary lines are always 1).
    pub width: u32,
}

/// A vertical line with a label (a fault frequency on a spectrum).
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    pub x: f64,
    pub label: String,
    pub color: usize,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x: XAxis,
    /// `Some(floor)`: logarithmic y, values under `floor` drawn at it.
    pub log_floor: Option<f64>,
    /// Fixed x range; from the data when `None`.
    pub x_range: Option<(f64, f64)>,
    pub lines: Vec<Line>,
    pub markers: Vec<Marker>,
}

impl Panel {
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Panel {
        Panel {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x: XAxis::Numeric,
            log_floor: None,
            x_range: None,
            lines: Vec::new(),
            markers: Vec::new(),
        }
    }

    fn y(&self, v: f64) -> f64 {
        match self.log_floor {
            Some(floor) => v.abs().max(floor).log10(),
            None => v,
        }
    }

    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let xs = self.lines.iter().flat_map(|l| l.points.iter().map(|p| p.0));
        let x = match (&self.x, self.x_range) {
            (_, Some(range)) => range,
            (XAxis::Categories(c), None) => (-0.5, c.len().max(1) as f64 - 0.5),
            (XAxis::Numeric, None) => pad(bounds(xs.chain(self.markers.iter().map(|m| m.x))), 0.03),
        };
        let ys = self.lines.iter().flat_map(|l| {
            l.points
                .iter()
                .filter(|p| p.0 >= x.0 && p.0 <= x.1)
                .map(|p| self.y(p.1))
        });
        (x, pad(bounds(ys), 0.08))
    }
}

fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values
        .filter(|v| v.is_finite())
        .fold(None, |acc: Option<(f64, f64)>, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
        .unwrap_or((0.0, 1.0))
}

fn pad((lo, hi): (f64, f64), fraction: f64) -> (f64, f64) {
    let span = hi - lo;
    if span > 0.0 {
        (lo - span * fraction, hi + span * fraction)
    } else {
        let d = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
        (lo - d, hi + d)
    }
}

/// A figure title over a grid of panels, filled row by row.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelFigure {
    pub title: String,
    pub grid: (usize, usize),
    pub size: (u32, u32),
    pub panels: Vec<Panel>,
}

impl Figure for PanelFigure {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let area = root.titled(&self.title, (FAMILY, 20)).map_err(text_error)?;
        let cells = area.split_evenly(self.grid);
        for (panel, cell) in self.panels.iter().zip(&cells) {
            draw_panel(cell, panel)?;
        }
        Ok(())
    }
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
) -> Result<(), String> {
    let ((x0, x1), (y0, y1)) = panel.ranges();
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, (FAMILY, 15))
        .margin(8)
        .x_label_area_size(38)
        .y_label_area_size(72)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(text_error)?;

    let log = panel.log_floor.is_some();
    let decades = y1 - y0;
    let y_format = move |y: &f64| {
        if !log {
            tick(*y)
        } else if decades >= 2.0 {
            // Label whole decades only; plotters may place ticks between.
            let r = y.round();
            if (y - r).abs() < 1e-9 {
                format!("1e{r}")
            } else {
                String::new()
            }
        } else {
            tick(10f64.powf(*y))
        }
    };
    let categories = match &panel.x {
        XAxis::Categories(c) => Some(c.clone()),
        XAxis::Numeric => None,
    };
    let x_format = |x: &f64| match &categories {
        Some(names) => {
            let r = x.round();
            let inside = r >= 0.0 && (r as usize) < names.len();
            if (x - r).abs() < 1e-9 && inside {
                names[r as usize].clone()
            } else {
                String::new()
            }
        }
        None => tick(*x),
    };
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .x_label_formatter(&x_format)
        .y_label_formatter(&y_format)
        .label_style((FAMILY, 12))
        .axis_desc_style((FAMILY, 13))
        .light_line_style(WHITE.mix(0.0));
    if let Some(names) = &categories {
        mesh.x_labels(names.len() + 1);
    }
    mesh.draw().map_err(text_error)?;

    for line in &panel.lines {
        let c = color(line.color);
        let style = c.stroke_width(if line.secondary { 1 } else { line.width.max(1) });
        let points: Vec<(f64, f64)> = line.points.iter().map(|&(x, y)| (x, panel.y(y))).collect();
        let series = chart
            .draw_series(LineSeries::new(points.clone(), style))
            .map_err(text_error)?;
        if !line.label.is_empty() {
            series
                .label(line.label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
        }
        if line.secondary || points.len() < 30 {
            let radius = if line.secondary { 2 } else { 3 };
            chart
                .draw_series(points.iter().map(|&p| Circle::new(p, radius, c.filled())))
                .map_err(text_error)?;
        }
    }

    for (i, marker) in panel.markers.iter().enumerate() {
        let c = color(marker.color);
        chart
            .draw_series(LineSeries::new(
                vec![(marker.x, y0), (marker.x, y1)],
                c.stroke_width(1),
            ))
            .map_err(text_error)?;
        let y = y1 - (y1 - y0) * (0.02 + 0.06 * (i % 4) as f64);
        // Just right of the line, so the line does not cross the text.
        let x = marker.x + (x1 - x0) * 0.004;
        let style = TextStyle::from((FAMILY, 12).into_font()).color(&c);
        chart
            .draw_series(std::iter::once(Text::new(
                marker.label.clone(),
                (x, y),
                style,
            )))
            .map_err(text_error)?;
    }

    if panel.lines.iter().any(|l| !l.label.is_empty()) {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .label_font((FAMILY, 12))
            .draw()
            .map_err(text_error)?;
    }
    Ok(())
}

/// At most `2 * buckets` points that keep each bucket's minimum and
/// maximum, in time order: a line through them looks like the full series
/// at the resolution of a figure, impulses included.
pub fn decimate(t: &[f64], v: &[f64], buckets: usize) -> Vec<(f64, f64)> {
    let n = t.len().min(v.len());
    if n <= 2 * buckets.max(1) {
        return t.iter().copied().zip(v.iter().copied()).take(n).collect();
    }
    let per = n.div_ceil(buckets.max(1));
    let mut out = Vec::with_capacity(2 * buckets);
    for start in (0..n).step_by(per) {
        let end = (start + per).min(n);
        let (mut lo, mut hi) = (start, start);
        for i in start..end {
            if v[i] < v[lo] {
                lo = i;
            }
            if v[i] > v[hi] {
                hi = i;
            }
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push((t[a], v[a]));
        if b != a {
            out.push((t[b], v[b]));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_the_extremes() {
        let t: Vec<f64> = (0..10_000).map(|i| i as f64).collect();
        let mut v = vec![0.0; 10_000];
        v[4321] = 5.0;
        v[777] = -3.0;
        let d = decimate(&t, &v, 100);
        assert!(d.len() <= 200);
        assert!(d.contains(&(4321.0, 5.0)));
        assert!(d.contains(&(777.0, -3.0)));
        assert!(d.windows(2).all(|w| w[0].0 < w[1].0));
    }
}
