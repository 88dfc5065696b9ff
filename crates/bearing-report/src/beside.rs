//! Other tables beside the report's own: the same study run another way,
//! typically in another model (`sweeps/paper-6307-ball-resolved.toml`
//! beside `sweeps/paper-6307.toml`).
//!
//! Every table is labelled with the model its rows ran with (the `model`
//! column), so the report can say which numbers are whose. For each table
//! beside the report's own, [`side_by_side`] lays out both tables' means per
//! group of the summary's columns and their ratio; with `--compare` the seed
//! comparison shows each table's findings too ([`crate::seed`]).
//!
//! [`check`] refuses, before anything is written, a table that is not a
//! sweep's results table or not of the same study: one whose parameters
//! other than the model, the defect and the grouping columns take other
//! values than the report's own table. Comparing a 1500 rpm sweep with a
//! 3000 rpm one group by group would put different cases side by side.

use crate::axes;
use crate::columns::{self, StatColumn};
use crate::effects::value_cell;
use crate::error::ReportError;
use crate::format::{Cell, Header, TextTable, significant};
use crate::plot::slug;
use crate::summary::{Ratio, mean};
use crate::table::{Table, Value};
use bearing_dynamics::{Channel, Quantity};
use bearing_table::{Stat, keys};
use std::collections::{BTreeSet, HashMap};
use std::path::{Path, PathBuf};

/// A results table read from a file, to report beside the report's own.
#[derive(Debug, Clone)]
pub struct BesideTable {
    /// The file as given; errors name it.
    pub path: PathBuf,
    pub table: Table,
}

impl BesideTable {
    pub fn read(path: &Path) -> Result<BesideTable, ReportError> {
        Ok(BesideTable {
            path: path.to_path_buf(),
            table: Table::read_parquet(path)?,
        })
    }

    /// The file name, as the report shows it (no directories, so that the
    /// report does not depend on where it was made).
    pub fn name(&self) -> String {
        self.path.file_name().map_or_else(
            || self.path.display().to_string(),
            |n| n.to_string_lossy().to_string(),
        )
    }
}

/// The models a table's rows ran with, in order of first appearance, from
/// the `model` column; the metadata's when the column is absent.
pub fn model_name(table: &Table) -> String {
    let mut models: Vec<String> = Vec::new();
    for row in 0..table.rows() {
        if let Some(m) = table.text("model", row).filter(|m| !m.is_empty())
            && !models.contains(&m)
        {
            models.push(m);
        }
    }
    if models.is_empty() {
        return table
            .metadata
            .get(keys::MODEL)
            .or(table.metadata.get("model"))
            .cloned()
            .unwrap_or_else(|| "unknown model".to_string());
    }
    models.join(", ")
}

/// A table with the names the report gives it.
#[derive(Debug, Clone)]
pub struct Labelled<'a> {
    pub table: &'a Table,
    /// The file name.
    pub source: String,
    /// [`model_name`].
    pub model: String,
    /// How headings name the table: its model, with the file name when
    /// another table has the same model.
    pub label: String,
    /// The label as a file-name and CSV-column part (`ball-resolved`).
    pub slug: String,
    /// Appended to the stems of the files written for this table: empty
    /// for the report's own table, `-SLUG` for a table beside it.
    pub suffix: String,
    /// Whether the report draws this table's healthy case (`--series`), so
    /// that the discussion may point at its figure.
    pub healthy_series: bool,
}

impl Labelled<'_> {
    /// The label as a CSV column-name part: `ball_resolved`, so that SQL
    /// needs no quotes.
    pub fn column(&self) -> String {
        self.slug.replace(['-', '.'], "_")
    }
}

/// The report's own table first, then the tables beside it, each with a
/// label and a file suffix no other has.
pub fn labelled<'a>(
    table: &'a Table,
    source: &str,
    beside: &'a [BesideTable],
) -> Vec<Labelled<'a>> {
    let mut all: Vec<(&Table, String)> = vec![(table, source.to_string())];
    all.extend(beside.iter().map(|b| (&b.table, b.name())));
    let models: Vec<String> = all.iter().map(|(t, _)| model_name(t)).collect();
    let mut labels: Vec<String> = Vec::new();
    let mut slugs: Vec<String> = Vec::new();
    for (i, ((_, source), model)) in all.iter().zip(&models).enumerate() {
        let shared = models.iter().filter(|m| *m == model).count() > 1;
        let stem = source.strip_suffix(".parquet").unwrap_or(source);
        let (mut label, mut s) = match shared {
            true => (
                format!("{model}, {source}"),
                slug(&format!("{model}-{stem}")),
            ),
            false => (model.clone(), slug(model)),
        };
        if labels.contains(&label) {
            label = format!("{label}, #{}", i + 1);
        }
        if s.is_empty() || slugs.contains(&s) {
            s = format!("{s}-{}", i + 1).trim_start_matches('-').to_string();
        }
        labels.push(label);
        slugs.push(s);
    }
    all.into_iter()
        .zip(models)
        .zip(labels.into_iter().zip(slugs))
        .enumerate()
        .map(|(i, (((table, source), model), (label, slug)))| Labelled {
            table,
            source,
            model,
            label,
            suffix: if i == 0 {
                String::new()
            } else {
                format!("-{slug}")
            },
            slug,
            healthy_series: false,
        })
        .collect()
}

/// The columns a sweep's results table always has.
const REQUIRED: [&str; 2] = [bearing_table::CASE_ID, bearing_table::STATUS];

/// Checks a table beside `main` (named `main_source`): a sweep's results
/// table, with the grouping columns `by` and the statistics `stats`, of the
/// same study, sharing at least one group. Errors name the file.
pub fn check(
    main: &Table,
    main_source: &str,
    beside: &BesideTable,
    by: &[String],
    stats: &[StatColumn],
) -> Result<(), ReportError> {
    let fail = |message: String| {
        ReportError::option("--beside", format!("{}: {message}", beside.path.display()))
    };
    let other = &beside.table;
    let missing: Vec<String> = REQUIRED
        .iter()
        .filter(|c| other.index(c).is_none())
        .map(|c| format!("`{c}`"))
        .collect();
    if !missing.is_empty() || other.rows() == 0 {
        return Err(fail(format!(
            "not a results table of `bearing sweep`: {}",
            match missing.is_empty() {
                true => "it has no rows".to_string(),
                false => format!("it has no column {}", missing.join(", ")),
            }
        )));
    }
    let missing: Vec<&str> = by
        .iter()
        .filter(|c| other.index(c).is_none())
        .map(String::as_str)
        .collect();
    if !missing.is_empty() {
        return Err(fail(format!(
            "the table has no column {} to group by, as `{main_source}` is grouped",
            quoted(&missing)
        )));
    }
    let missing: Vec<&str> = stats
        .iter()
        .filter(|s| other.index(&s.name).is_none())
        .map(|s| s.name.as_str())
        .collect();
    if !missing.is_empty() {
        return Err(fail(format!(
            "the table lacks the statistics {} of `{main_source}`",
            quoted(&missing)
        )));
    }
    let differences = study_differences(main, main_source, other, &beside.name(), by);
    if !differences.is_empty() {
        return Err(fail(format!(
            "not the same study as `{main_source}`: {}; --beside puts the same sweep run \
             another way (another model) next to the report's table",
            differences.join("; ")
        )));
    }
    let keys = |t: &Table| -> BTreeSet<Vec<String>> {
        (0..t.rows()).map(|r| axes::row_key(t, by, r)).collect()
    };
    if keys(main).is_disjoint(&keys(other)) {
        return Err(fail(format!(
            "no group of {} is in both tables: `{main_source}` has {}, this one {}",
            quoted(&by.iter().map(String::as_str).collect::<Vec<_>>()),
            groups_shown(main, by),
            groups_shown(other, by)
        )));
    }
    Ok(())
}

fn quoted(names: &[&str]) -> String {
    names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The distinct values of a column, in group order, as text.
fn distinct(table: &Table, column: &str) -> Vec<Value> {
    axes::levels(table, column)
}

fn shown(values: &[Value]) -> String {
    let mut parts: Vec<String> = values.iter().take(5).map(|v| v.to_string()).collect();
    if values.len() > 5 {
        parts.push(format!("... ({} values)", values.len()));
    }
    parts.join(", ")
}

fn groups_shown(table: &Table, by: &[String]) -> String {
    let groups = axes::group_rows(table, by);
    let mut parts: Vec<String> = groups
        .iter()
        .take(4)
        .map(|g| {
            let values: Vec<String> = g.values.iter().map(|v| v.to_string()).collect();
            format!("({})", values.join(", "))
        })
        .collect();
    if groups.len() > 4 {
        parts.push(format!("... ({} groups)", groups.len()));
    }
    parts.join(", ")
}

/// The parameters on which two tables disagree, leaving out the model, the
/// defect columns and the grouping columns (groups are matched on those).
/// A column that one table lacks counts only if it varies in the other.
fn study_differences(
    main: &Table,
    main_source: &str,
    other: &Table,
    other_source: &str,
    by: &[String],
) -> Vec<String> {
    let mut names: Vec<&String> = main.names().iter().collect();
    names.extend(other.names().iter().filter(|n| main.index(n).is_none()));
    let mut out = Vec::new();
    for name in names {
        if !columns::role(name).describes_case()
            || columns::is_defect_column(name)
            || name == "model"
            || by.contains(name)
        {
            continue;
        }
        let (a, b) = (distinct(main, name), distinct(other, name));
        let differs = match (main.index(name), other.index(name)) {
            (Some(_), Some(_)) => {
                let keys = |v: &[Value]| v.iter().map(Value::key).collect::<BTreeSet<_>>();
                keys(&a) != keys(&b)
            }
            (Some(_), None) => a.len() > 1,
            _ => b.len() > 1,
        };
        if differs {
            let side = |t: &Table, values: &[Value], source: &str| match t.index(name) {
                Some(_) => format!("{} in `{source}`", shown(values)),
                None => format!("absent from `{source}`"),
            };
            out.push(format!(
                "`{name}` is {} but {}",
                side(main, &a, main_source),
                side(other, &b, other_source)
            ));
        }
        if out.len() == 3 {
            break;
        }
    }
    out
}

/// Both tables' means and their ratio, one row per group of `by` and
/// channel.
pub struct SideBySide {
    pub table: TextTable,
    /// One sentence on the spread of the ratios, from the data.
    pub summary: String,
}

/// Mean over the rows of a group that ran.
fn group_mean(table: &Table, rows: &[usize], stat: &str) -> Option<f64> {
    mean(
        table,
        stat,
        rows.iter().copied().filter(|&r| columns::row_ok(table, r)),
    )
}

/// The means of `stats` per group of `by` in `a` and in `b`, and `b / a`.
/// A ratio is "at round-off" when either mean is under the floor.
pub fn side_by_side(a: &Labelled, b: &Labelled, by: &[String], stats: &[StatColumn]) -> SideBySide {
    // Channels become rows, (quantity, statistic) pairs columns.
    let mut channels: Vec<Channel> = Vec::new();
    let mut measures: Vec<(Quantity, Stat)> = Vec::new();
    for s in stats {
        if !channels.contains(&s.channel) {
            channels.push(s.channel);
        }
        if !measures.contains(&(s.quantity, s.stat)) {
            measures.push((s.quantity, s.stat));
        }
    }
    let mut headers: Vec<Header> = by.iter().map(|c| Header::same(c.clone())).collect();
    headers.push(Header::new("axis", "channel"));
    for &(quantity, stat) in &measures {
        let (_, unit) = columns::display_unit(quantity);
        let what = format!("{} {}", stat.name(), quantity.name());
        let csv = format!("{}_{}", quantity.name(), stat.name());
        // The CSV keeps SI values, and says so: `velocity_peak_MODEL_m_per_s`.
        let si = match stat.has_unit() {
            true => bearing_table::quantity_unit(quantity),
            false => bearing_case::units::ONE,
        };
        headers.push(Header::new(
            format!("{what}: {} ({unit})", a.label),
            si.name(&format!("{csv}_{}", a.column())),
        ));
        headers.push(Header::new(
            format!("{} ({unit})", b.label),
            si.name(&format!("{csv}_{}", b.column())),
        ));
        headers.push(Header::new("ratio", format!("{csv}_ratio")));
    }
    let groups_a = axes::group_rows(a.table, by);
    let groups_b = axes::group_rows(b.table, by);
    let key = |values: &[Value]| values.iter().map(Value::key).collect::<Vec<_>>();
    let index_b: HashMap<Vec<String>, usize> = groups_b
        .iter()
        .enumerate()
        .map(|(i, g)| (key(&g.values), i))
        .collect();
    // Groups of `a` in its order, then those only `b` has.
    let mut pairs: Vec<(Vec<Value>, &[usize], &[usize])> = Vec::new();
    for g in &groups_a {
        let rows_b = index_b
            .get(&key(&g.values))
            .map_or(&[][..], |&i| groups_b[i].rows.as_slice());
        pairs.push((g.values.clone(), &g.rows, rows_b));
    }
    let keys_a: BTreeSet<Vec<String>> = groups_a.iter().map(|g| key(&g.values)).collect();
    for g in groups_b
        .iter()
        .filter(|g| !keys_a.contains(&key(&g.values)))
    {
        pairs.push((g.values.clone(), &[], &g.rows));
    }

    let mut table = TextTable::new(headers);
    // (ratio, where) of every ratio above the floor, and how many cells.
    let mut ratios: Vec<(f64, String)> = Vec::new();
    let mut cells = 0;
    for (values, rows_a, rows_b) in &pairs {
        for channel in &channels {
            let mut row: Vec<Cell> = values.iter().map(value_cell).collect();
            row.push(Cell::text(match channel.name().strip_prefix("pedestal_") {
                Some(axis) => axis.to_string(),
                None => channel.name().to_string(),
            }));
            for &(quantity, stat) in &measures {
                let column = StatColumn::new(*channel, quantity, stat);
                let (scale, _) = column.display();
                let va = group_mean(a.table, rows_a, &column.name);
                let vb = group_mean(b.table, rows_b, &column.name);
                row.push(Cell::num(va, scale));
                row.push(Cell::num(vb, scale));
                row.push(match (va, vb) {
                    (Some(x), Some(y)) => {
                        cells += 1;
                        match Ratio::of(y, x, column.floor()) {
                            Ratio::Value(r) if y.abs() >= column.floor() => {
                                let place: Vec<String> = by
                                    .iter()
                                    .zip(values)
                                    .map(|(c, v)| format!("{c} {v}"))
                                    .collect();
                                ratios
                                    .push((r, format!("{}, {}", column.title(), place.join(", "))));
                                Cell::Ratio(Ratio::Value(r))
                            }
                            _ => Cell::AtRoundOff,
                        }
                    }
                    _ => Cell::Empty,
                });
            }
            table.push(row);
        }
    }
    SideBySide {
        table,
        summary: spread(&ratios, cells, a, b),
    }
}

fn spread(ratios: &[(f64, String)], cells: usize, a: &Labelled, b: &Labelled) -> String {
    let Some(lo) = ratios.iter().min_by(|x, y| x.0.total_cmp(&y.0)) else {
        return format!(
            "No value is above the round-off floor in both tables, so there is no ratio of \
             `{}` to `{}`.",
            b.label, a.label
        );
    };
    let hi = ratios
        .iter()
        .max_by(|x, y| x.0.total_cmp(&y.0))
        .expect("not empty");
    let near = ratios.iter().filter(|r| (r.0 - 1.0).abs() <= 0.1).count();
    let mut sorted: Vec<f64> = ratios.iter().map(|r| r.0).collect();
    sorted.sort_by(f64::total_cmp);
    let median = match sorted.len() % 2 {
        1 => sorted[sorted.len() / 2],
        _ => (sorted[sorted.len() / 2 - 1] + sorted[sorted.len() / 2]) / 2.0,
    };
    format!(
        "Where both values are above the round-off floor ({} of {cells} pairs), `{}` over \
         `{}` runs from {} ({}) to {} ({}), median {}; {near} of the {} ratios are within 10 % \
         of 1.",
        ratios.len(),
        b.label,
        a.label,
        significant(lo.0, 3),
        lo.1,
        significant(hi.0, 3),
        hi.1,
        significant(median, 3),
        ratios.len()
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::Column;

    fn study(model: &str, scale: f64, speed: f64) -> Table {
        study_of(["none", "outer", "outer"], model, scale, speed)
    }

    fn study_of(kinds: [&str; 3], model: &str, scale: f64, speed: f64) -> Table {
        let mut t = Table::new();
        t.push(
            "case_id",
            Column::Text((0..3).map(|i| Some(format!("{model}{i}"))).collect()),
        )
        .push("status", Column::Text(vec![Some("ok".into()); 3]))
        .push(
            "defect_kind",
            Column::Text(kinds.iter().map(|k| Some(k.to_string())).collect()),
        )
        .push(
            "size_mm",
            Column::Num(vec![Some(0.0), Some(0.4), Some(0.8)]),
        )
        .push("model", Column::Text(vec![Some(model.into()); 3]))
        .push("speed_rpm", Column::Num(vec![Some(speed); 3]))
        .push(
            "pedestal_y_velocity_peak_m_per_s",
            Column::Num(vec![Some(1e-12), Some(1e-3 * scale), Some(2e-3 * scale)]),
        );
        t
    }

    fn by() -> Vec<String> {
        vec!["defect_kind".into(), "size_mm".into()]
    }

    fn stats() -> Vec<StatColumn> {
        vec![StatColumn::parse("pedestal_y_velocity_peak_m_per_s").unwrap()]
    }

    #[test]
    fn tables_are_labelled_by_model_and_by_file_when_models_repeat() {
        let (a, b) = (
            study("rigid-ring-6dof", 1.0, 3000.0),
            study("ball-resolved", 1.5, 3000.0),
        );
        let beside = [BesideTable {
            path: "x/b.parquet".into(),
            table: b.clone(),
        }];
        let l = labelled(&a, "a.parquet", &beside);
        assert_eq!(
            (l[0].label.as_str(), l[0].suffix.as_str()),
            ("rigid-ring-6dof", "")
        );
        assert_eq!(
            (
                l[1].label.as_str(),
                l[1].suffix.as_str(),
                l[1].source.as_str()
            ),
            ("ball-resolved", "-ball-resolved", "b.parquet")
        );
        let same = [BesideTable {
            path: "b.parquet".into(),
            table: a.clone(),
        }];
        let l = labelled(&a, "a.parquet", &same);
        assert_eq!(l[0].label, "rigid-ring-6dof, a.parquet");
        assert_eq!(l[1].label, "rigid-ring-6dof, b.parquet");
        assert_ne!(l[0].slug, l[1].slug);
    }

    #[test]
    fn the_side_by_side_table_holds_both_means_and_their_ratio() {
        let (a, b) = (
            study("rigid-ring-6dof", 1.0, 3000.0),
            study("ball-resolved", 1.5, 3000.0),
        );
        let beside = [BesideTable {
            path: "b.parquet".into(),
            table: b,
        }];
        let l = labelled(&a, "a.parquet", &beside);
        let s = side_by_side(&l[0], &l[1], &by(), &stats());
        let md = s.table.markdown();
        assert!(md.starts_with(
            "| defect_kind | size_mm | axis | peak velocity: rigid-ring-6dof (mm/s) | ball-resolved (mm/s) | ratio |"
        ), "{md}");
        assert!(
            md.contains("| none | 0 | y | 1.000e-9 | 1.000e-9 | n/a (at round-off) |"),
            "{md}"
        );
        assert!(
            md.contains("| outer | 0.8 | y | 2.000 | 3.000 | 1.50 |"),
            "{md}"
        );
        let csv_row = format!("\nouter,0.4,y,{:e},{:e},", 1e-3, 1e-3 * 1.5);
        assert!(s.table.csv().contains(&csv_row), "{}", s.table.csv());
        assert!(s.summary.contains("(2 of 3 pairs)"), "{}", s.summary);
        assert!(s.summary.contains("median 1.50"), "{}", s.summary);
    }

    #[test]
    fn another_study_or_no_sweep_table_is_refused_naming_the_file() {
        let a = study("rigid-ring-6dof", 1.0, 3000.0);
        let check_with = |table: Table| {
            let beside = BesideTable {
                path: "dir/b.parquet".into(),
                table,
            };
            check(&a, "a.parquet", &beside, &by(), &stats())
                .err()
                .map(|e| e.to_string())
        };
        assert_eq!(check_with(study("ball-resolved", 2.0, 3000.0)), None);
        let e = check_with(study("ball-resolved", 2.0, 1500.0)).unwrap();
        assert!(
            e.starts_with("--beside: dir/b.parquet: not the same study as `a.parquet`: `speed_rpm` is 3000 in `a.parquet` but 1500 in `b.parquet`"),
            "{e}"
        );
        let mut no_status = Table::new();
        no_status.push("x", Column::Num(vec![Some(1.0)]));
        let e = check_with(no_status).unwrap();
        assert!(
            e.contains("dir/b.parquet: not a results table of `bearing sweep`: it has no column `case_id`, `status`"),
            "{e}"
        );
        let e = check_with(study_of(["ball"; 3], "ball-resolved", 1.0, 3000.0)).unwrap();
        assert!(
            e.contains("no group of `defect_kind`, `size_mm` is in both tables"),
            "{e}"
        );
    }
}
