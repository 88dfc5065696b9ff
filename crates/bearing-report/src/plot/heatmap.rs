//! A heat map of one statistic over two axes. Cells are coloured by the
//! logarithm of the value (defect responses span decades), carry the value
//! itself, and a colour bar beside the map gives the scale in the table's
//! display unit. Values under the round-off floor get a colour outside the
//! scale and say so.

use super::{FAMILY, Figure, text_error};
use crate::format::number;

/// One cell of a heat map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HeatCell {
    /// Mean of the cases that ran, SI.
    Value(f64),
    /// The sweep has cases here, but none ran.
    Failed,
    /// The sweep has no case here.
    Empty,
}
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

#[derive(Debug, Clone, PartialEq)]
pub struct HeatMap {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x_levels: Vec<String>,
    pub y_levels: Vec<String>,
    /// `cells[y][x]`.
    pub cells: Vec<Vec<HeatCell>>,
    /// Display factor from SI, as in the tables.
    pub scale: f64,
    /// Values under this are at round-off and coloured as the floor.
    pub floor: f64,
    /// The display unit of the values, for the colour bar.
    pub unit: String,
}

/// Width in pixels of the colour bar's strip, labels included.
const BAR_STRIP: u32 = 120;

/// Viridis, by linear interpolation between five of its colours.
fn viridis(u: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let u = u.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (u.floor() as usize).min(STOPS.len() - 2);
    let f = u - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |p: f64, q: f64| (p + (q - p) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

impl Figure for HeatMap {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let nx = self.x_levels.len().max(1);
        let ny = self.y_levels.len().max(1);
        // The colour scale spans the values above the round-off floor; those
        // under it get a colour of their own.
        let logs: Vec<f64> = self
            .cells
            .iter()
            .flatten()
            .filter_map(|c| match c {
                HeatCell::Value(v) if v.abs() >= self.floor && *v != 0.0 => Some(v.abs().log10()),
                _ => None,
            })
            .collect();
        let lo = logs.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = logs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let span = if hi > lo { hi - lo } else { 1.0 };

        let (width, _) = root.dim_in_pixel();
        let (map_area, bar_area) = root.split_horizontally(width.saturating_sub(BAR_STRIP));
        if lo.is_finite() {
            self.draw_bar(&bar_area, lo, lo + span)?;
        }
        let mut chart = ChartBuilder::on(&map_area)
            .caption(&self.title, (FAMILY, 18))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(90)
            .build_cartesian_2d(-0.5..nx as f64 - 0.5, -0.5..ny as f64 - 0.5)
            .map_err(text_error)?;
        let label = |levels: &[String], v: f64| {
            let r = v.round();
            let inside = r >= 0.0 && (r as usize) < levels.len();
            if (v - r).abs() < 1e-9 && inside {
                levels[r as usize].clone()
            } else {
                String::new()
            }
        };
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(nx + 1)
            .y_labels(ny + 1)
            .x_label_formatter(&|x| label(&self.x_levels, *x))
            .y_label_formatter(&|y| label(&self.y_levels, *y))
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .label_style((FAMILY, 13))
            .axis_desc_style((FAMILY, 14))
            .draw()
            .map_err(text_error)?;

        for (yi, row) in self.cells.iter().enumerate() {
            for (xi, cell) in row.iter().enumerate() {
                let (x, y) = (xi as f64, yi as f64);
                let corners = [(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)];
                let (fill, text, ink) = match *cell {
                    HeatCell::Value(v) if v.abs() < self.floor || v == 0.0 => (
                        RGBColor(205, 215, 235),
                        format!("{} (round-off)", number(v * self.scale)),
                        BLACK,
                    ),
                    HeatCell::Value(v) => {
                        let u = (v.abs().log10() - lo) / span;
                        let ink = if u > 0.6 { BLACK } else { WHITE };
                        (viridis(u), number(v * self.scale), ink)
                    }
                    HeatCell::Failed => (RGBColor(240, 200, 200), "all failed".to_string(), BLACK),
                    HeatCell::Empty => (RGBColor(230, 230, 230), "no case".to_string(), BLACK),
                };
                chart
                    .draw_series(std::iter::once(Rectangle::new(corners, fill.filled())))
                    .map_err(text_error)?;
                let style = TextStyle::from((FAMILY, 14).into_font())
                    .color(&ink)
                    .pos(Pos::new(HPos::Center, VPos::Center));
                chart
                    .draw_series(std::iter::once(Text::new(text, (x, y), style)))
                    .map_err(text_error)?;
            }
        }
        Ok(())
    }
}

/// Where a colour bar from `10^lo` to `10^hi` is labelled: the whole
/// decades, or 1-2-5 steps when it spans less than about two decades, or
/// its two ends when even those miss it. Base-10 logarithms.
fn bar_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let decades = (lo.floor() as i32)..=(hi.ceil() as i32);
    let steps: &[f64] = if hi - lo >= 2.0 {
        &[1.0]
    } else {
        &[1.0, 2.0, 5.0]
    };
    let ticks: Vec<f64> = decades
        .flat_map(|d| steps.iter().map(move |m| (m * 10f64.powi(d)).log10()))
        .filter(|t| *t >= lo - 1e-9 && *t <= hi + 1e-9)
        .collect();
    if ticks.len() >= 2 {
        ticks
    } else {
        vec![lo, hi]
    }
}

impl HeatMap {
    /// A vertical colour bar from `10^lo` to `10^hi` (SI), labelled in the
    /// display unit.
    fn draw_bar<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        lo: f64,
        hi: f64,
    ) -> Result<(), String> {
        let shift = self.scale.log10();
        let (lo, hi) = (lo + shift, hi + shift);
        let mut chart = ChartBuilder::on(area)
            .margin_top(40)
            .margin_bottom(57)
            .margin_left(10)
            .margin_right(80)
            .caption(self.unit.as_str(), (FAMILY, 13))
            .build_cartesian_2d(0.0..1.0, lo..hi)
            .map_err(text_error)?;
        let steps = 64;
        chart
            .draw_series((0..steps).map(|i| {
                let a = lo + (hi - lo) * i as f64 / steps as f64;
                let b = lo + (hi - lo) * (i + 1) as f64 / steps as f64;
                let u = (i as f64 + 0.5) / steps as f64;
                Rectangle::new([(0.0, a), (1.0, b)], viridis(u).filled())
            }))
            .map_err(text_error)?;
        let style = TextStyle::from((FAMILY, 12).into_font())
            .color(&BLACK)
            .pos(Pos::new(HPos::Left, VPos::Center));
        chart
            .draw_series(bar_ticks(lo, hi).into_iter().map(|t| {
                EmptyElement::at((1.0, t))
                    + PathElement::new(vec![(0, 0), (5, 0)], BLACK.stroke_width(1))
                    + Text::new(number(10f64.powf(t)), (8, 0), style.clone())
            }))
            .map_err(text_error)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::bar_ticks;

    #[test]
    fn a_colour_bar_has_labels_at_any_span() {
        let at = |lo: f64, hi: f64| -> Vec<f64> {
            bar_ticks(lo.log10(), hi.log10())
                .into_iter()
                .map(|t| (10f64.powf(t) * 1e6).round() / 1e6)
                .collect()
        };
        assert_eq!(
            at(31_000.0, 352_000.0),
            vec![50_000.0, 100_000.0, 200_000.0]
        );
        assert_eq!(at(0.9, 2_000.0), vec![1.0, 10.0, 100.0, 1000.0]);
        // Less than a 1-2-5 step: the two ends.
        assert_eq!(at(1.1, 1.9), vec![1.1, 1.9]);
    }
}
