//! The checks of a spec against the case file's schema, before any case is
//! resolved: every axis value must land on a case field of the right type,
//! and bearing and model names must exist. These are spec errors, with the
//! line of the axis value or of the base case's field; what the values do
//! together (a defect too wide for one bearing) is left to each case.

use crate::axis::AxisValues;
use crate::compose::build_case;
use crate::path::FieldPath;
use crate::spans::path_holding;
use crate::spec::{SweepSpec, plain_types};
use bearing_case::CaseFile;
use bearing_case::FieldError;
use bearing_dynamics::ModelKind;
use serde::Deserialize;

/// Axis values to check, and the axis and spec field of the one under test.
type Trial = (Vec<toml::Value>, Option<(usize, String)>);

/// The values an axis is checked with: the first value of each TOML type,
/// and every table or array value (those may differ in their fields).
fn probes(spec: &SweepSpec, i: usize) -> Vec<(toml::Value, String)> {
    let axis = &spec.axes[i];
    match &axis.values {
        AxisValues::Discrete(values) => {
            let mut types: Vec<&str> = Vec::new();
            let mut out = Vec::new();
            // Names are checked one by one against the catalogue.
            let named = matches!(axis.path.to_string().as_str(), "bearing.name" | "model");
            for (j, v) in values.iter().enumerate() {
                let compound = v.is_table() || v.is_array();
                if named || compound || !types.contains(&v.type_str()) {
                    types.push(v.type_str());
                    let field = if axis.form == "values" {
                        format!("axes[{i}].values[{j}]")
                    } else {
                        format!("axes[{i}].{}", axis.form)
                    };
                    out.push((v.clone(), field));
                }
            }
            out
        }
        AxisValues::Continuous { low, .. } => {
            vec![(
                toml::Value::Float(*low),
                format!("axes[{i}].{}.low", axis.form),
            )]
        }
    }
}

/// Checks that every axis value lands on a case field of the right type,
/// and that bearing and model names exist: one case with every axis at its
/// first value, then each other value of each axis in that case.
pub(crate) fn check_fields(spec: &SweepSpec) -> Result<(), FieldError> {
    let all: Vec<Vec<(toml::Value, String)>> =
        (0..spec.axes.len()).map(|i| probes(spec, i)).collect();
    let first: Vec<toml::Value> = all.iter().map(|p| p[0].0.clone()).collect();
    let mut trials: Vec<Trial> = vec![(first.clone(), None)];
    for (i, probes) in all.iter().enumerate() {
        for (value, field) in probes.iter().skip(1) {
            let mut values = first.clone();
            values[i] = value.clone();
            trials.push((values, Some((i, field.clone()))));
        }
    }
    for (values, probe) in trials {
        let case = build_case(spec, &values).map_err(|(i, message)| {
            spec.locate(FieldError::new(format!("axes[{i}].path"), message))
        })?;
        let Err((field, message)) = check_case(&case) else {
            continue;
        };
        // Blame the axis that set the field, else the base case.
        let owner = spec
            .axes
            .iter()
            .position(|a| FieldPath::parse(&field).is_ok_and(|f| f.starts_with(&a.path)));
        let error = match owner {
            Some(a) if message.starts_with("unknown field") => FieldError::new(
                format!("axes[{a}].path"),
                format!("`{}` is not a case field: {message}", spec.axes[a].path),
            ),
            Some(a) => {
                let at = match &probe {
                    Some((i, f)) if *i == a => f.clone(),
                    _ => all[a][0].1.clone(),
                };
                FieldError::new(at, format!("{field}: {message}"))
            }
            None => return Err(spec.base_error(&field, &message)),
        };
        return Err(spec.locate(error));
    }
    Ok(())
}

/// The schema and name errors of one case table, as (field, message).
fn check_case(case: &toml::Value) -> Result<(), (String, String)> {
    let text = toml::to_string(case).map_err(|e| (String::new(), e.to_string()))?;
    let deserializer = toml::de::Deserializer::parse(&text)
        .map_err(|e| (String::new(), e.message().to_string()))?;
    let file = match CaseFile::deserialize(deserializer) {
        Ok(file) => file,
        Err(e) => {
            let missing = e
                .message()
                .strip_prefix("missing field `")
                .and_then(|rest| rest.strip_suffix('`'));
            let mut field = e
                .span()
                .filter(|span| missing.is_none() || !span.is_empty())
                .and_then(|span| {
                    let root = toml::de::DeTable::parse(&text).ok()?;
                    let span = if missing.is_some() {
                        span
                    } else {
                        span.start..span.start + 1
                    };
                    path_holding(root.get_ref(), &span)
                })
                .unwrap_or_default();
            if let Some(name) = missing {
                field = if field.is_empty() {
                    name.to_string()
                } else {
                    format!("{field}.{name}")
                };
            }
            return Err((field, plain_types(e.message())));
        }
    };
    if let Some(name) = &file.bearing.name
        && bearing_dynamics::catalogue::lookup(name).is_none()
    {
        return Err((
            "bearing.name".into(),
            format!(
                "unknown bearing `{name}`; the catalogue knows {}",
                bearing_dynamics::catalogue::names().join(", ")
            ),
        ));
    }
    if let Some(model) = &file.model
        && ModelKind::from_name(model).is_none()
    {
        return Err((
            "model".into(),
            format!(
                "unknown model `{model}`; known models: {}",
                ModelKind::NAMES.join(", ")
            ),
        ));
    }
    Ok(())
}
