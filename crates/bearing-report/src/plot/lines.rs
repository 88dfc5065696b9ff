//! Line charts in a grid of panels: main effects, time series, spectra.
//!
//! A logarithmic y axis is drawn as the base-10 logarithm of the values on
//! a linear axis, labelled with the values themselves: one code path for
//! both scales. Values under the round-off floor are not data (a healthy
//! bearing's response is numerical noise there), so they are drawn as
//! open triangles on the axis, outside the lines, and the axis spans the
//! values above the floor only: no six-decade cliff down to round-off.
//! Categories (defect kinds) have no order, so their points are not
//! joined. Legends sit under the chart, never over the data.

use super::{FAMILY, Figure, color, text_error};
use crate::format::tick;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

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
    /// Dashed, for a harmonic or a sideband of a labelled line.
    pub dashed: bool,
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

    /// Whether `v` is under the round-off floor of a logarithmic panel.
    fn under_floor(&self, v: f64) -> bool {
        self.log_floor.is_some_and(|floor| v.abs() < floor)
    }

    /// Whether any point is drawn as under the floor.
    fn any_under_floor(&self) -> bool {
        self.lines
            .iter()
            .flat_map(|l| &l.points)
            .any(|p| self.under_floor(p.1))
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
                .filter(|p| p.0 >= x.0 && p.0 <= x.1 && !self.under_floor(p.1))
                .map(|p| self.y(p.1))
        });
        let (lo, hi) = pad(bounds(ys), 0.08);
        // A logarithmic axis is labelled at whole decades: it spans two at
        // least, so that it has labels.
        let (lo, hi) = match self.log_floor {
            Some(_) if hi - lo < 2.0 => ((lo + hi) / 2.0 - 1.0, (lo + hi) / 2.0 + 1.0),
            _ => (lo, hi),
        };
        // Room under the data for the triangles of values under the floor.
        let lo = if self.any_under_floor() {
            lo - (hi - lo) * 0.06
        } else {
            lo
        };
        (x, (lo, hi))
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

/// Points of a line, in data coordinates.
type Points = Vec<(f64, f64)>;

/// Height in pixels of one row of a legend under a chart.
const LEGEND_ROW: u32 = 18;

/// One entry of a legend: a line, dots, or the under-floor triangle.
enum Key {
    Line {
        color: usize,
        width: u32,
        dots: bool,
    },
    UnderFloor,
}

fn legend(panel: &Panel) -> Vec<(Key, String)> {
    let mut keys: Vec<(Key, String)> = panel
        .lines
        .iter()
        .filter(|l| !l.label.is_empty())
        .map(|l| {
            let width = if l.secondary { 1 } else { l.width.max(1) };
            let dots = l.secondary || matches!(panel.x, XAxis::Categories(_));
            let key = Key::Line {
                color: l.color,
                width,
                dots,
            };
            (key, l.label.clone())
        })
        .collect();
    if let (true, Some(floor)) = (panel.any_under_floor(), panel.log_floor) {
        let text = format!("under {}: round-off, not a response", tick(floor));
        keys.push((Key::UnderFloor, text));
    }
    keys
}

/// An open triangle pointing down, `size` pixels across, at a pixel offset.
fn down_triangle(size: i32) -> Vec<(i32, i32)> {
    let h = size / 2;
    vec![(-h, -h), (h, -h), (0, h), (-h, -h)]
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
) -> Result<(), String> {
    let keys = legend(panel);
    let rows = keys.len().div_ceil(2) as u32;
    let (chart_area, legend_area) = if rows > 0 {
        let height = area.dim_in_pixel().1;
        let (top, bottom) = area.split_vertically(height.saturating_sub(rows * LEGEND_ROW + 6));
        (top, Some(bottom))
    } else {
        (area.clone(), None)
    };
    let ((x0, x1), (y0, y1)) = panel.ranges();
    // A linear axis of very small or very large values is drawn in units
    // of a power of ten, said in its label, so that its ticks read.
    let exponent = match panel.log_floor {
        None => linear_exponent(y0, y1),
        Some(_) => 0,
    };
    let factor = 10f64.powi(exponent);
    let (y0, y1) = (y0 / factor, y1 / factor);
    let y = |v: f64| panel.y(v) / factor;
    let y_label = match exponent {
        0 => panel.y_label.clone(),
        e => format!("{} ×1e{e}", panel.y_label),
    };
    let mut chart = ChartBuilder::on(&chart_area)
        .caption(&panel.title, (FAMILY, 15))
        .margin(8)
        .x_label_area_size(38)
        .y_label_area_size(72)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(text_error)?;

    let log = panel.log_floor.is_some();
    let y_format = move |y: &f64| {
        if !log {
            return tick(*y);
        }
        // Label whole decades only; plotters may place ticks between.
        let r = y.round();
        if (y - r).abs() < 1e-9 {
            format!("1e{r}")
        } else {
            String::new()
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
        .y_desc(y_label.as_str())
        .x_label_formatter(&x_format)
        .y_label_formatter(&y_format)
        .label_style((FAMILY, 12))
        .axis_desc_style((FAMILY, 13))
        .light_line_style(WHITE.mix(0.0));
    if let Some(names) = &categories {
        mesh.x_labels(names.len() + 1);
    }
    mesh.draw().map_err(text_error)?;

    let under_y = y0 + (y1 - y0) * 0.03;
    let n = panel.lines.len();
    for (i, line) in panel.lines.iter().enumerate() {
        let c = color(line.color);
        let style = c.stroke_width(if line.secondary { 1 } else { line.width.max(1) });
        // Categories side by side around their tick, so that no point hides
        // another.
        let dx = match categories {
            Some(_) => (i as f64 - (n as f64 - 1.0) / 2.0) * (0.5 / n.max(1) as f64).min(0.08),
            None => 0.0,
        };
        let (under, over): (Points, Points) = line
            .points
            .iter()
            .map(|&(x, y)| (x + dx, y))
            .partition(|p| panel.under_floor(p.1));
        let points: Vec<(f64, f64)> = over.iter().map(|&(x, v)| (x, y(v))).collect();
        if categories.is_none() {
            // A line through the points above the floor, broken where the
            // values drop under it.
            let mut run: Vec<(f64, f64)> = Vec::new();
            for &(x, v) in &line.points {
                if panel.under_floor(v) {
                    if run.len() > 1 {
                        chart
                            .draw_series(LineSeries::new(run.clone(), style))
                            .map_err(text_error)?;
                    }
                    run.clear();
                } else {
                    run.push((x, y(v)));
                }
            }
            if run.len() > 1 {
                chart
                    .draw_series(LineSeries::new(run, style))
                    .map_err(text_error)?;
            }
        }
        if categories.is_some() || line.secondary || points.len() < 30 {
            let radius = match (categories.is_some(), line.secondary) {
                (true, false) => 5,
                (true, true) => 3,
                (false, true) => 2,
                (false, false) => 3,
            };
            chart
                .draw_series(points.iter().map(|&p| Circle::new(p, radius, c.filled())))
                .map_err(text_error)?;
        }
        chart
            .draw_series(under.iter().map(|&(x, _)| {
                EmptyElement::at((x, under_y))
                    + PathElement::new(down_triangle(10), c.stroke_width(2))
            }))
            .map_err(text_error)?;
    }

    let levels = label_levels(&panel.markers, (x0, x1), chart_area.dim_in_pixel().0);
    for (marker, level) in panel.markers.iter().zip(levels) {
        let c = color(marker.color);
        let stroke = c.stroke_width(1);
        let vertical = vec![(marker.x, y0), (marker.x, y1)];
        if marker.dashed {
            chart
                .draw_series(DashedLineSeries::new(vertical, 4, 4, stroke))
                .map_err(text_error)?;
        } else {
            chart
                .draw_series(LineSeries::new(vertical, stroke))
                .map_err(text_error)?;
        }
        if marker.label.is_empty() {
            continue;
        }
        let y = y1 - (y1 - y0) * (0.02 + 0.06 * level as f64);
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

    if let Some(legend_area) = legend_area {
        draw_legend(&legend_area, &keys)?;
    }
    Ok(())
}

/// The legend in two columns under the chart, in pixel coordinates.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    keys: &[(Key, String)],
) -> Result<(), String> {
    let (width, _) = area.dim_in_pixel();
    let left = 80i32;
    let column = (width as i32 - left) / 2;
    for (i, (key, text)) in keys.iter().enumerate() {
        let x = left + column * (i % 2) as i32;
        let y = 4 + LEGEND_ROW as i32 * (i / 2) as i32 + LEGEND_ROW as i32 / 2;
        match *key {
            Key::Line {
                color: c,
                width,
                dots,
            } => {
                let c = color(c);
                area.draw(&PathElement::new(
                    vec![(x, y), (x + 22, y)],
                    c.stroke_width(width),
                ))
                .map_err(text_error)?;
                if dots {
                    area.draw(&Circle::new((x + 11, y), 3, c.filled()))
                        .map_err(text_error)?;
                }
            }
            Key::UnderFloor => {
                let shape = down_triangle(10)
                    .into_iter()
                    .map(|(dx, dy)| (x + 11 + dx, y + dy))
                    .collect::<Vec<_>>();
                area.draw(&PathElement::new(shape, BLACK.stroke_width(2)))
                    .map_err(text_error)?;
            }
        }
        let style = TextStyle::from((FAMILY, 12).into_font())
            .color(&BLACK)
            .pos(Pos::new(HPos::Left, VPos::Center));
        area.draw(&Text::new(text.clone(), (x + 28, y), style))
            .map_err(text_error)?;
    }
    Ok(())
}

/// The row (0 at the top) of each marker's label: the first row where it
/// does not run into the label before it, labels laid out from the left.
/// Widths are estimated at 7 pixels a character of the 12-pixel font.
fn label_levels(markers: &[Marker], (x0, x1): (f64, f64), width_px: u32) -> Vec<usize> {
    const ROWS: usize = 6;
    let per_px = (x1 - x0) / f64::from(width_px.saturating_sub(90).max(1));
    let mut order: Vec<usize> = (0..markers.len()).collect();
    order.sort_by(|&a, &b| markers[a].x.total_cmp(&markers[b].x));
    let mut ends = [f64::NEG_INFINITY; ROWS];
    let mut levels = vec![0; markers.len()];
    for i in order {
        let marker = &markers[i];
        if marker.label.is_empty() {
            continue;
        }
        let start = marker.x;
        let end = start + (marker.label.chars().count() as f64 * 7.0 + 8.0) * per_px;
        let row = (0..ROWS).find(|&r| ends[r] < start).unwrap_or(0);
        ends[row] = end;
        levels[i] = row;
    }
    levels
}

/// The power of ten a linear axis from `lo` to `hi` is drawn in: 0 for
/// values a person reads as they are, else the decade of the largest.
fn linear_exponent(lo: f64, hi: f64) -> i32 {
    let largest = lo.abs().max(hi.abs());
    if largest == 0.0 || !largest.is_finite() || (1e-3..1e6).contains(&largest) {
        0
    } else {
        largest.log10().floor() as i32
    }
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
    fn tiny_and_huge_linear_axes_are_drawn_in_a_power_of_ten() {
        assert_eq!(linear_exponent(-4.7e-23, 3.1e-22), -22);
        assert_eq!(linear_exponent(0.0, 2.5e7), 7);
        assert_eq!(linear_exponent(-15.0, 12.0), 0);
        assert_eq!(linear_exponent(0.0, 0.0), 0);
    }

    #[test]
    fn values_under_the_floor_are_not_data() {
        let mut panel = Panel::new("p", "x", "y");
        panel.log_floor = Some(1e-6);
        let points = vec![(0.0, 1e-12), (1.0, 1e-2), (2.0, 1.0)];
        panel.lines.push(Line {
            label: "a".into(),
            points,
            color: 0,
            secondary: false,
            width: 2,
        });
        let (_, (lo, hi)) = panel.ranges();
        // The axis spans the two values above the floor (1e-2 to 1), with
        // room under them for the triangle, not down to 1e-6.
        assert!(lo > -3.0 && lo < -2.0 && hi > 0.0, "{lo} {hi}");
        assert!(panel.any_under_floor());
        assert!(
            legend(&panel)
                .iter()
                .any(|(k, _)| matches!(k, Key::UnderFloor))
        );
    }

    #[test]
    fn marker_labels_do_not_overlap() {
        let marker = |x: f64, label: &str| Marker {
            x,
            label: label.into(),
            color: 0,
            dashed: false,
        };
        // Three labels within a few pixels of each other, one far away.
        let markers = [
            marker(100.0, "BPFI-fs"),
            marker(101.0, "BPFO 143.2 Hz"),
            marker(500.0, "3xBPFI"),
            marker(102.0, "2xBSF"),
        ];
        assert_eq!(label_levels(&markers, (0.0, 800.0), 890), vec![0, 1, 0, 2]);
    }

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
