//! Assembles `report.md` and writes it with its CSV tables and figures.

use crate::axes;
use crate::beside::{self, BesideTable, Labelled};
use crate::columns::{self, StatColumn};
use crate::effects::{self, value_cell};
use crate::error::ReportError;
use crate::format::{Cell, Header, NO_HEALTHY, ROUND_OFF, TextTable, number};
use crate::plot::{self, slug};
use crate::seed::SeedStudy;
use crate::series::{CaseSeries, SERIES};
use crate::summary::{Summary, summarize};
use crate::table::Table;
use bearing_dynamics::{Channel, Quantity};
use bearing_table::{CASE_ID, CASE_INDEX, ERROR, Stat, Statistic, keys};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The statistic of the default heat map: the peak vertical pedestal
/// acceleration.
pub const DEFAULT_HEATMAP_STAT: Statistic = Statistic {
    channel: Channel::PedestalY,
    quantity: Quantity::Acceleration,
    stat: Stat::Peak,
};

/// What to put in a report besides what every report has.
#[derive(Debug, Clone, Default)]
pub struct ReportOptions {
    /// The report's heading; from the spec name in the metadata, else the
    /// file name.
    pub title: Option<String>,
    /// How the table was named on the command line, shown in the report.
    pub source: String,
    /// Group the summary by these columns; the swept axes when `None`.
    pub by: Option<Vec<String>>,
    /// The two axes of the heat map; the first two swept axes when `None`.
    pub heatmap: Option<(String, String)>,
    /// The heat map's statistic; [`DEFAULT_HEATMAP_STAT`] when `None`.
    pub heatmap_stat: Option<String>,
    /// Re-simulated cases to draw.
    pub series: Vec<CaseSeries>,
    /// A published study to compare with.
    pub seed: Option<SeedStudy>,
    /// Tables of the same study run another way (another model), reported
    /// beside this one: labelled by model in the seed comparison, and
    /// compared group by group in "Models side by side".
    pub beside: Vec<BesideTable>,
}

/// What was written.
#[derive(Debug, Clone)]
pub struct ReportOutput {
    pub markdown: String,
    /// Every file written, `report.md` first.
    pub files: Vec<PathBuf>,
    pub summary: Summary,
}

struct Writer<'a> {
    out: &'a Path,
    md: String,
    files: Vec<PathBuf>,
}

impl Writer<'_> {
    fn table(&mut self, stem: &str, table: &TextTable) -> Result<(), ReportError> {
        self.md += &table.markdown();
        let path = self.out.join(format!("{stem}.csv"));
        std::fs::write(&path, table.csv()).map_err(|e| ReportError::io(&path, e))?;
        let _ = writeln!(self.md, "\n(CSV: [`{stem}.csv`]({stem}.csv))\n");
        self.files.push(path);
        Ok(())
    }

    fn figure(
        &mut self,
        figure: &impl plot::Figure,
        stem: &str,
        alt: &str,
    ) -> Result<(), ReportError> {
        let paths = plot::render(figure, self.out, stem)?;
        let _ = writeln!(self.md, "![{alt}]({stem}.png)\n\n([SVG]({stem}.svg))\n");
        self.files.extend(paths);
        Ok(())
    }
}

/// Checks the options against the table, and the tables beside it against
/// it, as [`write_report`] does before it writes anything; a caller with
/// slow work to do first (simulating `--series` cases) calls it earlier.
pub fn check_options(table: &Table, options: &ReportOptions) -> Result<(), ReportError> {
    let parameters: Vec<&String> = table
        .names()
        .iter()
        .filter(|n| columns::role(n).describes_case())
        .collect();
    let known = || {
        parameters
            .iter()
            .map(|s| s.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    for column in options.by.iter().flatten() {
        if table.index(column).is_none() {
            return Err(ReportError::option(
                "--by",
                format!(
                    "the table has no column `{column}`; parameter columns: {}",
                    known()
                ),
            ));
        }
    }
    if let Some((x, y)) = &options.heatmap {
        for column in [x, y] {
            if table.index(column).is_none() {
                return Err(ReportError::option(
                    "--heatmap",
                    format!(
                        "the table has no column `{column}`; parameter columns: {}",
                        known()
                    ),
                ));
            }
        }
    }
    if let Some(stat) = &options.heatmap_stat
        && (StatColumn::parse(stat).is_none() || table.index(stat).is_none())
    {
        let stats: Vec<String> = columns::stat_columns(table)
            .into_iter()
            .map(|c| c.name)
            .collect();
        return Err(ReportError::option(
            "--heatmap-stat",
            format!(
                "`{stat}` is not a statistic column of the table; it has: {}",
                stats.join(", ")
            ),
        ));
    }
    let by = options
        .by
        .clone()
        .unwrap_or_else(|| axes::swept_axes(table));
    let stats = columns::summary_stats(table);
    for other in &options.beside {
        beside::check(table, &options.source, other, &by, &stats)?;
    }
    if let Some(seed) = &options.seed {
        seed.comparisons(&beside::labelled(table, &options.source, &options.beside))?;
    }
    Ok(())
}

/// Writes `out/report.md` with its tables (as CSV too) and figures.
pub fn write_report(
    table: &Table,
    options: &ReportOptions,
    out: &Path,
) -> Result<ReportOutput, ReportError> {
    check_options(table, options)?;
    std::fs::create_dir_all(out).map_err(|e| ReportError::io(out, e))?;
    let mut w = Writer {
        out,
        md: String::new(),
        files: Vec::new(),
    };

    let swept = axes::swept_axes(table);
    let by = options.by.clone().unwrap_or_else(|| swept.clone());
    let stats = columns::summary_stats(table);
    let ok = (0..table.rows())
        .filter(|&r| columns::row_ok(table, r))
        .count();
    let failed = table.rows() - ok;

    let title = options
        .title
        .clone()
        .or_else(|| spec_name(table))
        .unwrap_or_else(|| options.source.clone());
    let _ = writeln!(w.md, "# Report: {title}\n");
    let _ = writeln!(
        w.md,
        "Generated by `bearing report` from `{}`: {} cases, {ok} ran, {failed} failed.",
        options.source,
        table.rows()
    );
    if let Some(model) = table
        .metadata
        .get(keys::MODEL)
        .or(table.metadata.get("model"))
    {
        let _ = writeln!(w.md, "Model: `{model}`.");
    }
    let mut tables = beside::labelled(table, &options.source, &options.beside);
    tables[0].healthy_series = options.series.iter().any(|s| {
        (0..table.rows()).any(|r| {
            table.text(columns::KIND, r).as_deref() == Some("none")
                && table.text(CASE_ID, r).as_deref() == Some(s.label.as_str())
        })
    });
    for t in &tables[1..] {
        let ok = (0..t.table.rows())
            .filter(|&r| columns::row_ok(t.table, r))
            .count();
        let _ = writeln!(
            w.md,
            "Beside it, {}: `{}`, model `{}`, {} cases, {ok} ran, {} failed. The other \
             sections are of `{}` only.",
            match options.seed {
                Some(_) =>
                    "in the comparison with the seed paper and under \"Models side by side\"",
                None => "under \"Models side by side\"",
            },
            t.source,
            t.model,
            t.table.rows(),
            t.table.rows() - ok,
            options.source
        );
    }
    let _ = writeln!(
        w.md,
        "\nUnits: velocity in mm/s, acceleration in mm/s², as the seed paper prints them \
         (the table and the CSV files keep SI: m/s, m/s²). \"Pedestal\" is the outer ring \
         and its housing (docs/model.md section 6). A value under the round-off floor of \
         docs/model.md section 6 (1e-9 m/s, 1e-6 m/s²) counts as zero.\n"
    );

    axes_section(&mut w, table, &swept)?;
    // A comparison with a study is what such a report is for: it comes first.
    if let Some(seed) = &options.seed {
        let section = seed.section(&tables, out)?;
        w.md += &section.markdown;
        w.files.extend(section.files);
    }
    models_section(&mut w, &tables, &by, &stats)?;
    let summary = summarize(table, &by, &stats);
    summary_section(&mut w, &summary)?;
    effects_section(&mut w, table, &swept, &stats)?;
    heatmap_section(&mut w, table, &swept, options)?;
    failed_section(&mut w, table, &by)?;
    series_section(&mut w, table, &options.series)?;

    let report = out.join("report.md");
    std::fs::write(&report, &w.md).map_err(|e| ReportError::io(&report, e))?;
    w.files.insert(0, report);
    Ok(ReportOutput {
        markdown: w.md,
        files: w.files,
        summary,
    })
}

/// The spec's `name`, if the sweep stored its spec in the metadata.
fn spec_name(table: &Table) -> Option<String> {
    let spec = table.metadata.get(keys::SPEC)?;
    let value: toml::Table = spec.parse().ok()?;
    value.get("name")?.as_str().map(str::to_string)
}

fn axes_section(w: &mut Writer, table: &Table, swept: &[String]) -> Result<(), ReportError> {
    w.md += "## Swept axes\n\n";
    if swept.is_empty() {
        w.md += "No parameter varies: the table holds one case (or copies of one).\n\n";
        return Ok(());
    }
    w.md += "Parameter columns whose value varies across the cases, leaving out those the \
             earlier ones determine (`defect0_kind` when `defect_kind` is listed).\n\n";
    let mut t = TextTable::new(vec![
        Header::same("axis"),
        Header::same("levels"),
        Header::same("values"),
    ]);
    for axis in swept {
        let levels = axes::levels(table, axis);
        let shown: Vec<String> = levels.iter().map(|v| v.to_string()).collect();
        t.push(vec![
            Cell::text(axis.clone()),
            Cell::text(levels.len().to_string()),
            Cell::text(shown.join(", ")),
        ]);
    }
    w.table("axes", &t)
}

fn stat_header(stat: &StatColumn, suffix: &str) -> Header {
    let (_, unit) = stat.display();
    match suffix {
        "" => Header::new(format!("{} ({unit})", stat.title()), stat.name.clone()),
        _ => Header::new(
            format!("{} {suffix}", stat.title()),
            format!("{}_{suffix}", stat.stem()),
        ),
    }
}

fn models_section(
    w: &mut Writer,
    tables: &[Labelled],
    by: &[String],
    stats: &[StatColumn],
) -> Result<(), ReportError> {
    let Some((own, others)) = tables.split_first() else {
        return Ok(());
    };
    if others.is_empty() || stats.is_empty() {
        return Ok(());
    }
    w.md += "## Models side by side\n\n";
    for other in others {
        let _ = writeln!(
            w.md,
            "### `{}` beside `{}`\n\nPer group of {}, the mean over the cases that ran in \
             `{}` (`{}`) and in `{}` (`{}`), and their ratio `{}` / `{}`; \"{}\" where either \
             value is under the round-off floor.",
            other.label,
            own.label,
            match by.is_empty() {
                true => "nothing (one group)".to_string(),
                false => by.join(", "),
            },
            own.source,
            own.label,
            other.source,
            other.label,
            other.label,
            own.label,
            crate::format::AT_ROUND_OFF
        );
        let s = beside::side_by_side(own, other, by, stats);
        let _ = writeln!(w.md, "\n{}\n", s.summary);
        w.table(&format!("beside{}", other.suffix), &s.table)?;
    }
    Ok(())
}

fn summary_section(w: &mut Writer, summary: &Summary) -> Result<(), ReportError> {
    let by = if summary.by.is_empty() {
        "nothing (one group)".to_string()
    } else {
        summary.by.join(", ")
    };
    let _ = writeln!(w.md, "## Summary by {by}\n");
    if summary.stats.is_empty() {
        w.md += "The table has no pedestal velocity or acceleration statistics to summarize.\n\n";
        return Ok(());
    }
    w.md += "Mean over the cases of each group that ran; `cases` counts them all, failed ones included.\n\n";
    let mut headers: Vec<Header> = summary.by.iter().map(|b| Header::same(b.clone())).collect();
    headers.push(Header::same("cases"));
    headers.push(Header::same("failed"));
    headers.extend(summary.stats.iter().map(|s| stat_header(s, "")));
    let mut t = TextTable::new(headers);
    for g in &summary.groups {
        let mut row: Vec<Cell> = g.values.iter().map(value_cell).collect();
        row.push(Cell::text(g.rows.len().to_string()));
        row.push(Cell::text(g.failed().to_string()));
        row.extend(
            summary
                .stats
                .iter()
                .zip(&g.means)
                .map(|(s, m)| Cell::num(*m, s.display().0)),
        );
        t.push(row);
    }
    w.table("summary", &t)?;

    w.md += "### Ratio to the healthy case\n\n";
    if !summary.has_healthy {
        w.md += "The sweep has no healthy case (`defect_kind = none`) that ran, so there are no ratios.\n\n";
        return Ok(());
    }
    let _ = writeln!(
        w.md,
        "Each group's mean over the mean of its healthy twins: the `defect_kind = none` cases \
         with the same value of every varying parameter except the defect ones. \
         \"{NO_HEALTHY}\" means a case of the group has no such twin; \"{ROUND_OFF}\" means the \
         healthy value is under the round-off floor, where a ratio would only measure \
         floating-point noise.\n"
    );
    let mut headers: Vec<Header> = summary.by.iter().map(|b| Header::same(b.clone())).collect();
    headers.extend(summary.stats.iter().map(|s| stat_header(s, "ratio")));
    let mut t = TextTable::new(headers);
    for g in &summary.groups {
        let mut row: Vec<Cell> = g.values.iter().map(value_cell).collect();
        row.extend(g.ratios.iter().map(|r| Cell::Ratio(*r)));
        t.push(row);
    }
    w.table("ratios", &t)
}

fn effects_section(
    w: &mut Writer,
    table: &Table,
    swept: &[String],
    stats: &[StatColumn],
) -> Result<(), ReportError> {
    if swept.is_empty() || stats.is_empty() {
        return Ok(());
    }
    w.md += "## Main effects\n\n";
    w.md += "For each swept axis, the mean of each statistic at each of its values over all \
             other axes (cases that ran). Thick lines: peak; thin lines with dots: RMS. A \
             logarithmic axis is used when the values span more than a factor of 20; values \
             under the round-off floor are drawn at the floor.\n\n";
    for axis in swept {
        let effect = effects::main_effect(table, axis, stats);
        let stem = format!("main-effect-{}", slug(axis));
        let _ = writeln!(w.md, "### {axis}\n");
        w.figure(&effect.figure(), &stem, &format!("main effect of {axis}"))?;
        w.table(&stem, &effect.table())?;
    }
    Ok(())
}

fn heatmap_section(
    w: &mut Writer,
    table: &Table,
    swept: &[String],
    options: &ReportOptions,
) -> Result<(), ReportError> {
    let pair = options.heatmap.clone().or_else(|| match swept {
        [x, y, ..] => Some((x.clone(), y.clone())),
        _ => None,
    });
    let Some((x, y)) = pair else {
        return Ok(());
    };
    let stat_name = options
        .heatmap_stat
        .clone()
        .unwrap_or_else(|| DEFAULT_HEATMAP_STAT.column());
    let Some(stat) = StatColumn::parse(&stat_name).filter(|s| table.index(&s.name).is_some())
    else {
        return Ok(());
    };
    w.md += "## Heat map\n\n";
    let _ = writeln!(
        w.md,
        "{} over `{x}` and `{y}` (mean of the cases that ran in each cell; \"no case\" where the \
         sweep has none). Choose others with `--heatmap A,B` and `--heatmap-stat`.\n",
        stat.title()
    );
    let map = effects::heat_map(table, &x, &y, &stat);
    let stem = format!("heatmap-{}-{}-{}", slug(&x), slug(&y), slug(&stat.name));
    w.figure(
        &map,
        &stem,
        &format!("heat map of {} over {x} and {y}", stat.name),
    )?;
    w.table(&stem, &map.table(&stat))
}

fn failed_section(w: &mut Writer, table: &Table, by: &[String]) -> Result<(), ReportError> {
    w.md += "## Failed cases\n\n";
    let failed: Vec<usize> = (0..table.rows())
        .filter(|&r| !columns::row_ok(table, r))
        .collect();
    if failed.is_empty() {
        w.md += "None: every case ran.\n\n";
        return Ok(());
    }
    let mut headers = vec![Header::same(CASE_INDEX), Header::same(CASE_ID)];
    headers.extend(by.iter().map(|b| Header::same(b.clone())));
    headers.push(Header::same(ERROR));
    let mut t = TextTable::new(headers);
    for row in failed {
        let mut cells = vec![
            value_cell(&table.value(CASE_INDEX, row)),
            value_cell(&table.value(CASE_ID, row)),
        ];
        cells.extend(by.iter().map(|b| value_cell(&table.value(b, row))));
        cells.push(value_cell(&table.value(ERROR, row)));
        t.push(cells);
    }
    w.table("failed", &t)
}

fn series_section(w: &mut Writer, table: &Table, series: &[CaseSeries]) -> Result<(), ReportError> {
    if series.is_empty() {
        return Ok(());
    }
    w.md += "## Time series and envelope spectra\n\n";
    w.md += "Each case simulated again for its figures. Pedestal velocity and acceleration \
             in x and y over the recorded time (each figure pixel column keeps the minimum \
             and maximum of its samples), and the squared envelope spectrum of the \
             resonator's acceleration with the kinematic fault frequencies marked.\n\n";
    for s in series {
        let _ = writeln!(w.md, "### {}: {}\n", s.label, s.description);
        if let Some(note) = consistency_note(table, s) {
            let _ = writeln!(w.md, "{note}\n");
        }
        let stem = slug(&s.label);
        w.figure(
            &s.time_figure(),
            &format!("series-{stem}"),
            &format!("time series of {}", s.label),
        )?;
        w.figure(
            &s.spectrum_figure(),
            &format!("envelope-{stem}"),
            &format!("envelope spectrum of {}", s.label),
        )?;
        let f = &s.frequencies;
        let _ = writeln!(
            w.md,
            "Fault frequencies: FTF {:.2} Hz, BPFO {:.2} Hz, BPFI {:.2} Hz, BSF {:.2} Hz, 2xBSF {:.2} Hz; \
             largest envelope line in 20-500 Hz at {:.2} Hz.\n",
            f.ftf,
            f.bpfo,
            f.bpfi,
            f.bsf,
            2.0 * f.bsf,
            s.report.envelope.peak_frequency_hz
        );
    }
    Ok(())
}

/// Whether the re-simulation reproduced the table's row of the same case.
fn consistency_note(table: &Table, s: &CaseSeries) -> Option<String> {
    let row =
        (0..table.rows()).find(|&r| table.text(CASE_ID, r).as_deref() == Some(s.label.as_str()))?;
    let mut worst: f64 = 0.0;
    for (channel, quantity) in SERIES {
        for stat in [Stat::Peak, Stat::Rms] {
            let statistic = Statistic::new(channel, quantity, stat);
            let value = statistic.value(&s.report);
            let Some(in_table) = table.num(&statistic.column(), row) else {
                continue;
            };
            let floor = columns::floor(quantity);
            if in_table.abs().max(value.abs()) < floor {
                continue;
            }
            worst = worst.max((value - in_table).abs() / in_table.abs().max(floor));
        }
    }
    Some(if worst <= 1e-9 {
        "The re-simulation reproduces the table's pedestal peaks and RMS values exactly."
            .to_string()
    } else {
        format!(
            "The re-simulation differs from the table's pedestal statistics by up to {} (relative): \
             the table was made by another build or model version.",
            number(worst)
        )
    })
}
