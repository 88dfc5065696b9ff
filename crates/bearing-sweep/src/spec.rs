//! The sweep spec: serde structs that deny unknown fields, turned into a
//! validated [`SweepSpec`] (the two stages of ripgrep's `LowArgs` and
//! `HiArgs`). Every error names the field as written and its line.
//! `docs/sweep-spec.md` documents the format.

use crate::axis::{AxisError, AxisValues, Number};
use crate::path::FieldPath;
use crate::series::parse_series;
use crate::source::{SpecSource, document};
use crate::spans::Located;
use bearing_case::FieldError;
use serde::Deserialize;

/// Plans larger than this are refused unless `max_cases` raises the cap.
pub const DEFAULT_MAX_CASES: u64 = 1_000_000;
/// Results reach disk at least every this many cases... (a part file costs
/// its writer, which shares the cores with the workers, about 5 ms
/// whatever its rows: at 64 cases of 2 ms that was 1.5 % of a sweep)
pub const DEFAULT_BATCH_CASES: u64 = 256;
/// ... or this many seconds, whichever comes first.
pub const DEFAULT_BATCH_SECONDS: f64 = 2.0;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SpecFile {
    #[serde(default)]
    name: Option<String>,
    #[serde(default)]
    description: Option<String>,
    #[serde(default)]
    max_cases: Option<u64>,
    base: toml::Value,
    #[serde(default)]
    axes: Vec<AxisFile>,
    #[serde(default)]
    design: DesignFile,
    #[serde(default)]
    series: Option<SeriesFile>,
    #[serde(default)]
    output: OutputFile,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AxisFile {
    path: String,
    #[serde(default)]
    values: Option<Vec<toml::Value>>,
    #[serde(default)]
    range: Option<RangeFile>,
    #[serde(default)]
    linspace: Option<SpacedFile>,
    #[serde(default)]
    logspace: Option<SpacedFile>,
    #[serde(default)]
    uniform: Option<IntervalFile>,
    #[serde(default)]
    log_uniform: Option<IntervalFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RangeFile {
    start: Number,
    stop: Number,
    step: Number,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SpacedFile {
    start: f64,
    stop: f64,
    num: u64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct IntervalFile {
    low: f64,
    high: f64,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct DesignFile {
    #[serde(default)]
    kind: DesignKind,
    #[serde(default)]
    samples: Option<u64>,
    #[serde(default)]
    seed: Option<u64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SeriesFile {
    channels: Vec<String>,
    #[serde(default)]
    every: Option<u64>,
    #[serde(default)]
    case_ids: Option<Vec<String>>,
    #[serde(default)]
    dir: Option<String>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct OutputFile {
    #[serde(default)]
    batch_cases: Option<u64>,
    #[serde(default)]
    batch_seconds: Option<f64>,
}

/// How the axes combine into cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DesignKind {
    /// Every combination; the first axis varies slowest.
    #[default]
    Factorial,
    /// Case `i` takes value `i` of every axis; all axes have one length.
    Zip,
    /// Latin hypercube over the continuous axes.
    Lhs,
    /// Independent uniform samples over the continuous axes.
    Random,
}

impl DesignKind {
    pub fn name(self) -> &'static str {
        match self {
            DesignKind::Factorial => "factorial",
            DesignKind::Zip => "zip",
            DesignKind::Lhs => "lhs",
            DesignKind::Random => "random",
        }
    }
}

/// A validated design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Design {
    pub kind: DesignKind,
    /// Points sampled over the continuous axes (lhs, random); 0 otherwise.
    pub samples: u64,
    pub seed: u64,
}

/// One axis: a case field and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub path: FieldPath,
    pub values: AxisValues,
    /// How the values were given: `values`, `range`, `linspace`,
    /// `logspace`, `uniform` or `log_uniform`.
    pub form: &'static str,
}

/// Where the base case came from, to place errors found in it.
#[derive(Debug, Clone)]
pub(crate) enum BaseOrigin {
    Inline,
    File { path: String, located: Located },
}

/// The `[series]` option: which recorded series are written for which
/// cases.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesOptions {
    pub selected: Vec<crate::series::Series>,
    /// Every case whose `case_index` is a multiple of this.
    pub every: u64,
    /// Only these cases, when given.
    pub case_ids: Option<Vec<String>>,
    /// The folder of the series files, relative to the table's folder;
    /// `None`: the table's own, `<table stem>.series` (see
    /// [`crate::series_name::series_dir`]).
    pub dir: Option<String>,
}

/// When results are written: after this many cases or seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutputOptions {
    pub batch_cases: u64,
    pub batch_seconds: f64,
}

/// A validated sweep spec.
#[derive(Debug, Clone)]
pub struct SweepSpec {
    pub name: Option<String>,
    pub description: Option<String>,
    pub max_cases: u64,
    /// The base case as a table; axes set fields in copies of it.
    pub base: toml::Value,
    pub axes: Vec<Axis>,
    pub design: Design,
    pub series: Option<SeriesOptions>,
    pub output: OutputOptions,
    pub(crate) located: Located,
    pub(crate) base_origin: BaseOrigin,
    /// Whether `max_cases` was written, for the message of a refused plan.
    pub(crate) max_cases_given: bool,
}

impl SweepSpec {
    /// Parses and validates a spec (and its base case file).
    pub fn parse(source: &SpecSource) -> Result<SweepSpec, FieldError> {
        let located = document(&source.text, source.format)?;
        let deserializer =
            toml::de::Deserializer::parse(&located.toml).map_err(|e| serde_error(&located, &e))?;
        let file = SpecFile::deserialize(deserializer).map_err(|e| serde_error(&located, &e))?;
        let at = |error: FieldError| located.locate(error);
        let max_cases = match file.max_cases {
            Some(0) => return Err(at(FieldError::new("max_cases", "must be at least 1"))),
            Some(n) => n,
            None => DEFAULT_MAX_CASES,
        };
        let (base, base_origin) = base_case(source, &file.base, &located)?;
        let mut axes: Vec<Axis> = Vec::with_capacity(file.axes.len());
        for (i, axis) in file.axes.iter().enumerate() {
            let axis = parse_axis(axis, max_cases).map_err(|(field, message)| {
                at(FieldError::new(format!("axes[{i}].{field}"), message))
            })?;
            if let Some(j) = axes.iter().position(|a| a.path == axis.path) {
                return Err(at(FieldError::new(
                    format!("axes[{i}].path"),
                    format!("`{}` is already swept by axes[{j}]", axis.path),
                )));
            }
            if let Some(j) = axes.iter().position(|a| a.path.overlaps(&axis.path)) {
                return Err(at(FieldError::new(
                    format!("axes[{i}].path"),
                    format!(
                        "`{}` sets what `{}` (axes[{j}]) sets: sweep one of them",
                        axis.path, axes[j].path
                    ),
                )));
            }
            axes.push(axis);
        }
        let design = design(&file.design, &axes, max_cases).map_err(at)?;
        let series = match &file.series {
            Some(series) => Some(series_options(series).map_err(at)?),
            None => None,
        };
        let output = output_options(&file.output).map_err(at)?;
        Ok(SweepSpec {
            name: file.name,
            description: file.description,
            max_cases,
            base,
            axes,
            design,
            series,
            output,
            located,
            base_origin,
            max_cases_given: file.max_cases.is_some(),
        })
    }

    /// The line of a spec field, for errors found after parsing.
    pub(crate) fn locate(&self, error: FieldError) -> FieldError {
        self.located.locate(error)
    }

    /// An error found at `field` of the base case, placed in the spec (an
    /// inline base) or in the base case file.
    pub(crate) fn base_error(&self, field: &str, message: &str) -> FieldError {
        match &self.base_origin {
            BaseOrigin::Inline => {
                let full = if field.is_empty() {
                    "base".to_string()
                } else {
                    format!("base.{field}")
                };
                self.locate(FieldError::new(full, message))
            }
            BaseOrigin::File { path, located } => {
                let line = located
                    .line_of(field)
                    .map(|l| format!(" line {l}:"))
                    .unwrap_or_default();
                self.locate(FieldError::new(
                    "base",
                    format!("{path}:{line} {field}: {message}"),
                ))
            }
        }
    }
}

/// A serde error with the field found from its span.
fn serde_error(located: &Located, e: &toml::de::Error) -> FieldError {
    let missing = e
        .message()
        .strip_prefix("missing field `")
        .and_then(|rest| rest.strip_suffix('`'));
    // "missing field `x`" spans the table that lacks it; other errors
    // point at the offending key or value.
    let (mut field, mut line) = match e.span() {
        // An empty span is the document's own.
        Some(span) if missing.is_some() && span.is_empty() => (String::new(), None),
        Some(span) if missing.is_some() => located.at_span(&span),
        Some(span) => located.at_span(&(span.start..span.start + 1)),
        None => (String::new(), None),
    };
    if let Some(name) = missing {
        field = if field.is_empty() {
            name.to_string()
        } else {
            format!("{field}.{name}")
        };
        if line.is_none() {
            line = located.line_of(&field);
        }
    }
    FieldError::new(field, plain_types(e.message())).at_line(line)
}

/// serde's Rust type names, in words a user knows.
pub(crate) fn plain_types(message: &str) -> String {
    let mut out = message
        .replace("expected f64", "expected a number")
        .replace("expected u64", "expected a whole number, zero or more")
        .replace("expected usize", "expected a whole number, zero or more")
        .replace("expected a string", "expected a string (in quotes)")
        .replace("a sequence", "a list");
    for name in [
        "SpecFile",
        "AxisFile",
        "RangeFile",
        "SpacedFile",
        "IntervalFile",
        "DesignFile",
        "SeriesFile",
        "OutputFile",
        "CaseFile",
        "BearingSpec",
        "OperatingSpec",
        "SupportSpec",
        "DefectSpec",
        "SimulationSpec",
        "SolverSpec",
        "EnvelopeSpec",
    ] {
        out = out.replace(&format!("struct {name}"), "a table");
    }
    out
}

fn base_case(
    source: &SpecSource,
    base: &toml::Value,
    located: &Located,
) -> Result<(toml::Value, BaseOrigin), FieldError> {
    match base {
        toml::Value::Table(_) => Ok((base.clone(), BaseOrigin::Inline)),
        toml::Value::String(path) => {
            let file = source
                .base
                .as_ref()
                .filter(|b| &b.path == path)
                .ok_or_else(|| {
                    located.locate(FieldError::new(
                        "base",
                        format!(
                            "the base case `{path}` was not read; load the spec from its file (SpecSource::load) or name its folder (SpecSource::from_text)"
                        ),
                    ))
                })?;
            let base_located = document(&file.text, file.format)
                .map_err(|e| located.locate(FieldError::new("base", format!("{path}: {e}"))))?;
            let table: toml::Table = toml::from_str(&base_located.toml).map_err(|e| {
                located.locate(FieldError::new("base", format!("{path}: {}", e.message())))
            })?;
            Ok((
                toml::Value::Table(table),
                BaseOrigin::File {
                    path: path.clone(),
                    located: base_located,
                },
            ))
        }
        other => Err(located.locate(FieldError::new(
            "base",
            format!(
                "expected the path of a case file (a string) or a case table, got a {}",
                other.type_str()
            ),
        ))),
    }
}

fn parse_axis(axis: &AxisFile, max: u64) -> Result<Axis, (String, String)> {
    let path = FieldPath::parse(&axis.path).map_err(|m| ("path".to_string(), m))?;
    let given: Vec<&'static str> = [
        ("values", axis.values.is_some()),
        ("range", axis.range.is_some()),
        ("linspace", axis.linspace.is_some()),
        ("logspace", axis.logspace.is_some()),
        ("uniform", axis.uniform.is_some()),
        ("log_uniform", axis.log_uniform.is_some()),
    ]
    .into_iter()
    .filter(|(_, present)| *present)
    .map(|(name, _)| name)
    .collect();
    if given.len() != 1 {
        let field = given.get(1).copied().unwrap_or("path");
        return Err((
            field.to_string(),
            format!(
                "an axis takes exactly one of values, range, linspace, logspace, uniform, log_uniform; {}",
                if given.is_empty() {
                    "none is given".to_string()
                } else {
                    format!("{} are given", given.join(" and "))
                }
            ),
        ));
    }
    let values = if let Some(values) = &axis.values {
        AxisValues::list(values.clone(), max)
    } else if let Some(r) = &axis.range {
        AxisValues::range(r.start, r.stop, r.step, max)
    } else if let Some(s) = &axis.linspace {
        AxisValues::linspace(s.start, s.stop, s.num, max)
    } else if let Some(s) = &axis.logspace {
        AxisValues::logspace(s.start, s.stop, s.num, max)
    } else if let Some(u) = &axis.uniform {
        AxisValues::uniform(u.low, u.high, false)
    } else {
        let u = axis.log_uniform.as_ref().expect("one kind is given");
        AxisValues::uniform(u.low, u.high, true)
    }
    .map_err(|AxisError { field, message }| (field.to_string(), message))?;
    Ok(Axis {
        path,
        values,
        form: given[0],
    })
}

fn design(file: &DesignFile, axes: &[Axis], max: u64) -> Result<Design, FieldError> {
    let sampling = matches!(file.kind, DesignKind::Lhs | DesignKind::Random);
    let kind = file.kind.name();
    if sampling {
        let samples = file.samples.ok_or_else(|| {
            FieldError::new(
                "design.samples",
                format!("the {kind} design needs the number of samples"),
            )
        })?;
        if samples == 0 {
            return Err(FieldError::new("design.samples", "must be at least 1"));
        }
        if samples > max {
            return Err(FieldError::new(
                "design.samples",
                format!("{samples} is more than the plan's cap of {max} cases"),
            ));
        }
        if !axes.iter().any(|a| a.values.count().is_none()) {
            return Err(FieldError::new(
                "design.kind",
                format!("the {kind} design samples uniform or log_uniform axes, and there is none"),
            ));
        }
        return Ok(Design {
            kind: file.kind,
            samples,
            seed: file.seed.unwrap_or(0),
        });
    }
    for (field, given) in [
        ("design.samples", file.samples.is_some()),
        ("design.seed", file.seed.is_some()),
    ] {
        if given {
            return Err(FieldError::new(
                field,
                format!(
                    "the {kind} design takes no {}; only lhs and random do",
                    &field[7..]
                ),
            ));
        }
    }
    if let Some(i) = axes.iter().position(|a| a.values.count().is_none()) {
        return Err(FieldError::new(
            format!("axes[{i}]"),
            format!(
                "a uniform or log_uniform axis needs design.kind = \"lhs\" or \"random\", not \"{kind}\""
            ),
        ));
    }
    if file.kind == DesignKind::Zip {
        let first = axes.first().and_then(|a| a.values.count());
        for (i, axis) in axes.iter().enumerate() {
            if axis.values.count() != first {
                return Err(FieldError::new(
                    format!("axes[{i}]"),
                    format!(
                        "the zip design needs axes of one length: axes[0] has {} values, axes[{i}] has {}",
                        first.unwrap_or(0),
                        axis.values.count().unwrap_or(0)
                    ),
                ));
            }
        }
    }
    Ok(Design {
        kind: file.kind,
        samples: 0,
        seed: 0,
    })
}

fn series_options(file: &SeriesFile) -> Result<SeriesOptions, FieldError> {
    if file.channels.is_empty() {
        return Err(FieldError::new(
            "series.channels",
            "name at least one series, such as \"pedestal_y_acceleration\"",
        ));
    }
    let mut selected = Vec::new();
    for (i, name) in file.channels.iter().enumerate() {
        let series = parse_series(name).ok_or_else(|| {
            FieldError::new(
                format!("series.channels[{i}]"),
                format!("unknown series `{name}`; {}", crate::series::known_series()),
            )
        })?;
        for s in series {
            if !selected.contains(&s) {
                selected.push(s);
            }
        }
    }
    let every = file.every.unwrap_or(1);
    if every == 0 {
        return Err(FieldError::new("series.every", "must be at least 1"));
    }
    if file.every.is_some() && file.case_ids.is_some() {
        return Err(FieldError::new(
            "series.case_ids",
            "give either every or case_ids, not both",
        ));
    }
    let dir = file.dir.clone();
    if dir.as_deref() == Some("") {
        return Err(FieldError::new("series.dir", "must not be empty"));
    }
    // The series belong with their table: a folder under the table's
    // folder, so a sweep writes nowhere its --out does not name.
    if let Some(text) = &dir {
        let path = std::path::Path::new(text);
        let inside = path.components().all(|c| {
            matches!(
                c,
                std::path::Component::Normal(_) | std::path::Component::CurDir
            )
        });
        if !inside {
            return Err(FieldError::new(
                "series.dir",
                format!(
                    "`{text}` leaves the table's folder: give a folder under it (no `..`, not absolute)"
                ),
            ));
        }
    }
    Ok(SeriesOptions {
        selected,
        every,
        case_ids: file.case_ids.clone(),
        dir,
    })
}

fn output_options(file: &OutputFile) -> Result<OutputOptions, FieldError> {
    let batch_cases = file.batch_cases.unwrap_or(DEFAULT_BATCH_CASES);
    if batch_cases == 0 {
        return Err(FieldError::new("output.batch_cases", "must be at least 1"));
    }
    let batch_seconds = file.batch_seconds.unwrap_or(DEFAULT_BATCH_SECONDS);
    if !(batch_seconds.is_finite() && batch_seconds > 0.0) {
        return Err(FieldError::new(
            "output.batch_seconds",
            format!("must be positive, got {batch_seconds}"),
        ));
    }
    Ok(OutputOptions {
        batch_cases,
        batch_seconds,
    })
}
