//! A refining sweep: the spec rewritten around the best case so far.
//! Every numeric axis the spec sweeps gets evenly spaced values between
//! the best value's two neighbours among the values run so far (the best
//! value among them); every other axis is held at the best case's value. Only a factorial design's
//! grid has neighbours: a sampled design (`lhs`, `random`) or a `zip` is
//! not refined.

use crate::{FitError, ScoredCase};
use bearing_sweep::{AxisValues, DesignKind, Format, Plan, SpecSource, round12};

/// The refining sweep's spec around `cases[best]`, or `None` when the
/// design has no grid.
pub(crate) fn refined_source(
    source: &SpecSource,
    plan: &Plan,
    cases: &[ScoredCase],
    best: usize,
    points: usize,
) -> Result<Option<SpecSource>, FitError> {
    let best_case = &cases[best];
    let spec = plan.spec();
    if spec.design.kind != DesignKind::Factorial {
        return Ok(None);
    }
    let invalid = |message: String| FitError::Spec(source.name.clone(), message);
    let mut root: toml::Table = match source.format {
        Format::Json => serde_json::from_str(&source.text).map_err(|e| invalid(e.to_string()))?,
        _ => toml::from_str(&source.text).map_err(|e| invalid(e.to_string()))?,
    };
    let Some(toml::Value::Array(entries)) = root.get_mut("axes") else {
        return Ok(None);
    };
    if entries.len() != spec.axes.len() {
        return Ok(None);
    }
    let mut refined_any = false;
    for (k, (entry, axis)) in entries.iter_mut().zip(&spec.axes).enumerate() {
        let chosen = &best_case.assignment[k].1;
        let run: Vec<toml::Value> = cases.iter().map(|c| c.assignment[k].1.clone()).collect();
        let values = match &axis.values {
            AxisValues::Discrete(_) => refined_values(&run, chosen, points),
            _ => None,
        };
        refined_any |= values.is_some();
        let values = values.unwrap_or_else(|| vec![chosen.clone()]);
        let mut table = toml::Table::new();
        table.insert("path".into(), toml::Value::String(axis.path.to_string()));
        table.insert("values".into(), toml::Value::Array(values));
        *entry = toml::Value::Table(table);
    }
    if !refined_any {
        return Ok(None);
    }
    let text = toml::to_string(&root).map_err(|e| invalid(e.to_string()))?;
    Ok(Some(SpecSource {
        name: source.name.clone(),
        text,
        format: Format::Toml,
        base: source.base.clone(),
    }))
}

/// `points` values from the chosen value's lower to its upper neighbour
/// in `list` (numbers, at least two distinct), rounded to 12 digits;
/// integers stay integers when the list holds only integers.
fn refined_values(
    list: &[toml::Value],
    chosen: &toml::Value,
    points: usize,
) -> Option<Vec<toml::Value>> {
    let number = |v: &toml::Value| match v {
        toml::Value::Float(x) => Some(*x),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    };
    let mut numbers: Vec<f64> = list.iter().map(number).collect::<Option<_>>()?;
    numbers.sort_by(f64::total_cmp);
    numbers.dedup();
    if numbers.len() < 2 {
        return None;
    }
    let at = number(chosen)?;
    let j = numbers.iter().position(|&x| x == at)?;
    let low = numbers[j.saturating_sub(1)];
    let high = numbers[(j + 1).min(numbers.len() - 1)];
    let integers = list.iter().all(|v| matches!(v, toml::Value::Integer(_)));
    let step = (high - low) / (points - 1) as f64;
    let mut values: Vec<toml::Value> = Vec::with_capacity(points);
    for k in 0..points {
        let x = round12(low + k as f64 * step);
        let value = if integers {
            toml::Value::Integer(x.round() as i64)
        } else {
            toml::Value::Float(x)
        };
        if !values.contains(&value) {
            values.push(value);
        }
    }
    Some(values)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_values_run_between_the_best_value_s_neighbours() {
        let list: Vec<toml::Value> = [0.2, 0.4, 0.6, 0.8].map(toml::Value::Float).to_vec();
        let values = refined_values(&list, &toml::Value::Float(0.4), 5).unwrap();
        assert_eq!(values, [0.2, 0.3, 0.4, 0.5, 0.6].map(toml::Value::Float));
        // At an end, from the end to its one neighbour.
        let values = refined_values(&list, &toml::Value::Float(0.8), 3).unwrap();
        assert_eq!(values, [0.6, 0.7, 0.8].map(toml::Value::Float));
        let integers: Vec<toml::Value> = [1000, 2000].map(toml::Value::Integer).to_vec();
        let values = refined_values(&integers, &toml::Value::Integer(1000), 3).unwrap();
        assert_eq!(values, [1000, 1500, 2000].map(toml::Value::Integer));
        let names = vec![toml::Value::String("outer".into())];
        assert!(refined_values(&names, &names[0], 5).is_none());
    }
}
