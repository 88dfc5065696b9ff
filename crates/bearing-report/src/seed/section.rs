//! The seed comparison as a report section: its tables (each also as
//! CSV), its figure and its discussion.

use super::{
    ComparisonRow, SEED_STATS, SHORT, SeedComparison, SeedStudy, SeedValue, compare, outcome,
    seed_values,
};
use crate::beside::Labelled;
use crate::error::ReportError;
use crate::format::{Cell, Header, TextTable};
use crate::summary::Ratio;
use bearing_dynamics::Quantity;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The report section and its files.
pub struct SeedSection {
    pub markdown: String,
    pub files: Vec<PathBuf>,
}

impl SeedStudy {
    /// Each table laid out as the seed's study; the first error names the
    /// table's file.
    pub fn comparisons(&self, tables: &[Labelled]) -> Result<Vec<SeedComparison>, ReportError> {
        tables
            .iter()
            .map(|t| {
                compare(t.table)
                    .map_err(|m| ReportError::option("--compare", format!("{}: {m}", t.source)))
            })
            .collect()
    }

    /// The section for the report's own table and those beside it: each
    /// table of the comparison once per table, right after one another and
    /// headed by the table's model, then one table of the findings with a
    /// verdict per model, and a figure and a discussion per model.
    pub fn section(&self, tables: &[Labelled], out: &Path) -> Result<SeedSection, ReportError> {
        let comparisons = self.comparisons(tables)?;
        let pairs: Vec<(&Labelled, &SeedComparison)> = tables.iter().zip(&comparisons).collect();
        let mut md = String::new();
        let mut files = Vec::new();
        let mut write = |stem: &str, t: &TextTable, md: &mut String| -> Result<(), ReportError> {
            *md += &t.markdown();
            let path = out.join(format!("{stem}.csv"));
            std::fs::write(&path, t.csv()).map_err(|e| ReportError::io(&path, e))?;
            let _ = writeln!(md, "\n(CSV: [`{stem}.csv`]({stem}.csv))\n");
            files.push(path);
            Ok(())
        };
        md += "## Comparison with the seed paper\n\n";
        md += &super::text::intro(tables);
        for (t, c) in &pairs {
            let _ = writeln!(
                md,
                "\n### Maximum pedestal (outer ring) velocity and acceleration: `{}`\n",
                t.label
            );
            write(
                &format!("seed-values{}", t.suffix),
                &values_table(c),
                &mut md,
            )?;
        }
        md += super::text::VALUES_NOTE;
        for (t, c) in &pairs {
            let _ = writeln!(md, "\n### Ratios to the healthy bearing: `{}`\n", t.label);
            write(
                &format!("seed-ratios{}", t.suffix),
                &ratios_table(c),
                &mut md,
            )?;
        }
        for (t, c) in &pairs {
            let _ = writeln!(
                md,
                "\n### Rolling element over outer ring, same radius: `{}`\n",
                t.label
            );
            write(
                &format!("seed-ball-over-outer{}", t.suffix),
                &ball_table(c),
                &mut md,
            )?;
        }
        md += "\n### The seed's findings on our data\n\n";
        write("seed-findings", &findings_table(&pairs), &mut md)?;
        for (t, c) in &pairs {
            if pairs.len() > 1 {
                let _ = writeln!(md, "In `{}`:\n", t.label);
            }
            for f in &c.findings {
                let _ = writeln!(md, "- **{}**: {}.", f.claim, outcome(f));
                for line in f.evidence.iter().take(f.failures.max(2)) {
                    let _ = writeln!(md, "  - {line}");
                }
            }
            if pairs.len() > 1 {
                md += "\n";
            }
        }
        md += "\n### Our magnitudes over the seed's\n\n";
        md += super::text::MAGNITUDES_NOTE;
        for (t, c) in &pairs {
            if pairs.len() > 1 {
                let _ = writeln!(md, "`{}`:\n", t.label);
            }
            write(
                &format!("seed-magnitudes{}", t.suffix),
                &super::text::magnitudes_table(c),
                &mut md,
            )?;
        }
        for (t, c) in &pairs {
            let _ = writeln!(md, "\n### Figure: `{}`\n", t.label);
            let stem = format!("seed-comparison{}", t.suffix);
            let paths = crate::plot::render(&comparison_figure(c, &t.label), out, &stem)?;
            let _ = writeln!(
                md,
                "![ours ({}) and the seed's maxima against the defect radius]({stem}.png)\n\n([SVG]({stem}.svg))\n",
                t.label
            );
            files.extend(paths);
        }
        for (t, c) in &pairs {
            let _ = writeln!(md, "### Discussion: `{}`\n", t.label);
            md += &super::text::discussion(c, t);
        }
        Ok(SeedSection {
            markdown: md,
            files,
        })
    }
}

/// Our maxima against the radius, per kind and axis, with the seed's
/// printed values as dotted pairs (healthy to 0.6 mm).
fn comparison_figure(c: &SeedComparison, label: &str) -> crate::plot::PanelFigure {
    use crate::plot::{Line, Panel, PanelFigure};
    let mut panels = Vec::new();
    for (quantity, stats, unit) in [
        (Quantity::Velocity, [0, 1], "mm/s"),
        (Quantity::Acceleration, [2, 3], "mm/s²"),
    ] {
        let floor = crate::columns::floor(quantity) * 1e3;
        let quantity = quantity.name();
        let mut panel = Panel::new(
            format!("maximum pedestal {quantity}"),
            "defect radius (mm)",
            format!("{quantity} ({unit})"),
        );
        panel.log_floor = Some(floor);
        let mut color = 0;
        for kind in ["outer", "ball"] {
            for (axis, &i) in ["x", "y"].iter().zip(&stats) {
                let mut points: Vec<(f64, f64)> = c
                    .value("none", 0.0, i)
                    .map(|v| (0.0, v * 1e3))
                    .into_iter()
                    .collect();
                points.extend(
                    c.rows
                        .iter()
                        .filter(|r| r.kind == kind)
                        .filter_map(|r| Some((r.radius_mm, r.values[i]? * 1e3))),
                );
                panel.lines.push(Line {
                    label: format!("ours, {kind} {axis}"),
                    points,
                    color,
                    secondary: false,
                    width: 2,
                });
                let printed =
                    |v: SeedValue| v.value * if v.printed_unit.is_some() { 1e3 } else { 1.0 };
                let seed_points: Vec<(f64, f64)> = [
                    (0.0, seed_values("none", 0.0)[i]),
                    (0.6, seed_values(kind, 0.6)[i]),
                ]
                .into_iter()
                .filter_map(|(r, v)| Some((r, printed(v?))))
                .collect();
                if seed_points.len() == 2 {
                    panel.lines.push(Line {
                        label: format!("seed, {kind} {axis}"),
                        points: seed_points,
                        color,
                        secondary: true,
                        width: 1,
                    });
                }
                color += 1;
            }
        }
        panels.push(panel);
    }
    PanelFigure {
        title: format!(
            "Maximum pedestal response, ours in {label} (thick), the seed's (thin, as printed)"
        ),
        grid: (1, 2),
        size: (900, 500),
        panels,
    }
}

fn kind_cells(row: &ComparisonRow) -> Vec<Cell> {
    vec![
        Cell::text(row.kind.clone()),
        Cell::text(if row.kind == "none" {
            "—".to_string()
        } else {
            crate::format::plain(row.radius_mm)
        }),
    ]
}

fn kind_headers() -> Vec<Header> {
    vec![
        Header::same("kind"),
        Header::new("radius (mm)", "radius_mm"),
    ]
}

fn seed_cell(value: Option<SeedValue>) -> Cell {
    match value {
        None => Cell::Empty,
        Some(SeedValue {
            value,
            printed_unit: None,
        }) => Cell::text(crate::format::plain(value)),
        Some(SeedValue {
            value,
            printed_unit: Some(unit),
        }) => Cell::text(format!(
            "{} (printed as {unit})",
            crate::format::plain(value)
        )),
    }
}

/// How the seed's velocities (mm/s) and accelerations (mm/s²) end a column
/// name.
const SEED_UNIT_SUFFIX: [&str; 2] = ["mm_per_s", "mm_per_s2"];

fn values_table(c: &SeedComparison) -> TextTable {
    let mut headers = kind_headers();
    headers.push(Header::same("cases"));
    for (i, s) in SEED_STATS.iter().enumerate() {
        let unit = if i < 2 { "mm/s" } else { "mm/s²" };
        headers.push(Header::new(
            format!("ours: max {} ({unit})", SHORT[i]),
            s.column(),
        ));
        headers.push(Header::new(
            format!("seed ({unit})"),
            format!("seed_{}_{}", s.stem(), SEED_UNIT_SUFFIX[i / 2]),
        ));
    }
    let mut t = TextTable::new(headers);
    for row in &c.rows {
        let mut cells = kind_cells(row);
        cells.push(Cell::text(row.cases.to_string()));
        for i in 0..4 {
            cells.push(Cell::num(row.values[i], 1e3));
            cells.push(seed_cell(row.seed[i]));
        }
        t.push(cells);
    }
    t
}

/// The seed's own ratio of the 0.6 mm value to the healthy one, where it
/// prints both (in the units it prints).
fn seed_ratio(row: &ComparisonRow, healthy: [Option<SeedValue>; 4], i: usize) -> Cell {
    match (row.seed[i], healthy[i]) {
        (Some(v), Some(h)) if row.kind != "none" => {
            let r = v.value / h.value;
            match v.printed_unit {
                None => Cell::text(crate::format::significant(r, 3)),
                Some(_) => Cell::text(format!(
                    "{} (as printed; {} if m/s²)",
                    crate::format::significant(r, 3),
                    crate::format::significant(r * 1e3, 3)
                )),
            }
        }
        _ => Cell::Empty,
    }
}

fn ratios_table(c: &SeedComparison) -> TextTable {
    let mut headers = kind_headers();
    for (i, s) in SEED_STATS.iter().enumerate() {
        headers.push(Header::new(
            format!("ours: {}", SHORT[i]),
            format!("{}_ratio", s.stem()),
        ));
    }
    for (i, s) in SEED_STATS.iter().enumerate() {
        headers.push(Header::new(
            format!("seed: {}", SHORT[i]),
            format!("seed_{}_ratio", s.stem()),
        ));
    }
    let healthy = seed_values("none", 0.0);
    let mut t = TextTable::new(headers);
    for row in c.rows.iter().filter(|r| r.kind != "none") {
        let mut cells = kind_cells(row);
        cells.extend(row.ratios.iter().map(|r| Cell::Ratio(*r)));
        cells.extend((0..4).map(|i| seed_ratio(row, healthy, i)));
        t.push(cells);
    }
    t
}

fn ball_table(c: &SeedComparison) -> TextTable {
    let mut headers = vec![Header::new("radius (mm)", "radius_mm")];
    for (i, s) in SEED_STATS.iter().enumerate() {
        headers.push(Header::new(
            format!("ours: {}", SHORT[i]),
            format!("{}_ball_over_outer", s.stem()),
        ));
    }
    headers.push(Header::new(
        "seed: acceleration x",
        "seed_acceleration_x_ball_over_outer",
    ));
    headers.push(Header::new(
        "seed: acceleration y",
        "seed_acceleration_y_ball_over_outer",
    ));
    let mut t = TextTable::new(headers);
    for row in c.rows.iter().filter(|r| r.kind == "ball") {
        let mut cells = vec![Cell::text(crate::format::plain(row.radius_mm))];
        cells.extend(row.ball_over_outer.iter().map(|r| match r {
            Some(r) => Cell::Ratio(Ratio::Value(*r)),
            None => Cell::Empty,
        }));
        let outer = seed_values("outer", row.radius_mm);
        for i in [2, 3] {
            cells.push(match (row.seed[i], outer[i]) {
                (Some(b), Some(o)) => Cell::text(format!(
                    "{} (as printed; {} if m/s²)",
                    crate::format::significant(b.value / o.value, 3),
                    crate::format::significant(b.value * 1e3 / o.value, 3)
                )),
                _ => Cell::Empty,
            });
        }
        t.push(cells);
    }
    t
}

/// One row per finding: the seed's verdict, then each table's.
fn findings_table(pairs: &[(&Labelled, &SeedComparison)]) -> TextTable {
    let mut headers = vec![Header::same("finding"), Header::same("seed")];
    for (t, _) in pairs {
        match pairs.len() {
            1 => headers.extend(["ours", "comparisons", "failing"].map(Header::same)),
            _ => headers.extend([
                Header::new(
                    format!("ours: `{}`", t.label),
                    format!("ours_{}", t.column()),
                ),
                Header::new("comparisons", format!("comparisons_{}", t.column())),
                Header::new("failing", format!("failing_{}", t.column())),
            ]),
        }
    }
    let mut t = TextTable::new(headers);
    let Some((_, first)) = pairs.first() else {
        return t;
    };
    for (i, f) in first.findings.iter().enumerate() {
        let mut row = vec![Cell::text(f.claim), Cell::text("holds")];
        for (_, c) in pairs {
            let f = &c.findings[i];
            row.extend([
                Cell::text(if f.holds { "holds" } else { "disagrees" }),
                Cell::text(f.evidence.len().to_string()),
                Cell::text(f.failures.to_string()),
            ]);
        }
        t.push(row);
    }
    t
}
