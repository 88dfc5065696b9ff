//! The values an axis takes, validated where they are made (hyperfine's
//! parameter ranges are the model): an empty list or range, a zero step or
//! one that points away from `stop`, `num = 0`, non-finite ends and more
//! values than the plan may hold are refused here, each with the name of
//! the offending key.

use serde::Deserialize;
use std::fmt;

/// A number as written: TOML keeps integers apart from floats, and a range
/// of integers stays integers (an axis over `defects[0].ball` needs them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Number {
    Int(i64),
    Float(f64),
}

impl Number {
    pub fn as_f64(self) -> f64 {
        match self {
            Number::Int(i) => i as f64,
            Number::Float(f) => f,
        }
    }
}

impl fmt::Display for Number {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Number::Int(i) => write!(f, "{i}"),
            Number::Float(x) => write!(f, "{x}"),
        }
    }
}

impl<'de> Deserialize<'de> for Number {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = Number;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number")
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Number, E> {
                Ok(Number::Int(v))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Number, E> {
                i64::try_from(v)
                    .map(Number::Int)
                    .map_err(|_| E::custom(format!("{v} is too large")))
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Number, E> {
                Ok(Number::Float(v))
            }
        }
        deserializer.deserialize_any(Visitor)
    }
}

/// What is wrong with an axis: `field` is the key inside the axis
/// (`range.step`), `message` says why.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisError {
    pub field: &'static str,
    pub message: String,
}

fn fail<T>(field: &'static str, message: impl Into<String>) -> Result<T, AxisError> {
    Err(AxisError {
        field,
        message: message.into(),
    })
}

/// The values of one axis.
#[derive(Debug, Clone, PartialEq)]
pub enum AxisValues {
    /// A finite list, taken in order by the factorial and zip designs.
    Discrete(Vec<toml::Value>),
    /// An interval that the Latin hypercube and random designs sample;
    /// `log` samples it uniformly in the logarithm.
    Continuous { low: f64, high: f64, log: bool },
}

impl AxisValues {
    /// A list given value by value.
    pub fn list(values: Vec<toml::Value>, max: u64) -> Result<Self, AxisError> {
        if values.is_empty() {
            return fail("values", "the list is empty: give at least one value");
        }
        check_count("values", values.len() as u64, max)?;
        let values = values
            .into_iter()
            .enumerate()
            .map(|(j, v)| {
                as_written(v).map_err(|x| AxisError {
                    field: "values",
                    message: format!(
                        "values[{j}] holds {x}: an axis value must be a finite number"
                    ),
                })
            })
            .collect::<Result<_, _>>()?;
        Ok(AxisValues::Discrete(values))
    }

    /// `start, start + step, ...` up to and including `stop` (within a
    /// relative 1e-9 of a step, so that 0.1 steps reach 1.0). Integers stay
    /// integers when all three are integers.
    pub fn range(start: Number, stop: Number, step: Number, max: u64) -> Result<Self, AxisError> {
        for (field, n) in [
            ("range.start", start),
            ("range.stop", stop),
            ("range.step", step),
        ] {
            if !n.as_f64().is_finite() {
                return fail(field, format!("must be finite, got {n}"));
            }
        }
        if step.as_f64() == 0.0 {
            return fail("range.step", "must not be zero");
        }
        let (a, b, h) = (start.as_f64(), stop.as_f64(), step.as_f64());
        if (b - a) * h < 0.0 {
            return fail(
                "range",
                format!(
                    "the range is empty: a step of {step} goes from start = {start} away from stop = {stop}"
                ),
            );
        }
        if let (Number::Int(a), Number::Int(b), Number::Int(h)) = (start, stop, step) {
            let count = (i128::from(b) - i128::from(a)) / i128::from(h) + 1;
            check_count("range", u64::try_from(count).unwrap_or(u64::MAX), max)?;
            let values = (0..count as i64)
                .map(|k| toml::Value::Integer(a + k * h))
                .collect();
            return Ok(AxisValues::Discrete(values));
        }
        let steps = ((b - a) / h + 1e-9).floor();
        if steps >= max as f64 {
            return fail(
                "range",
                format!(
                    "gives {} values, more than the plan's cap of {max} cases",
                    steps + 1.0
                ),
            );
        }
        let count = steps as u64 + 1;
        let values = (0..count).map(|k| round12(a + k as f64 * h)).collect();
        generated("range", values)
    }

    /// `num` evenly spaced values from `start` to `stop`, both included.
    pub fn linspace(start: f64, stop: f64, num: u64, max: u64) -> Result<Self, AxisError> {
        spaced("linspace", start, stop, num, max, false)
    }

    /// `num` values from `start` to `stop`, both included, evenly spaced
    /// in the logarithm (numpy's `geomspace`: the ends are values, not
    /// exponents); both ends must be positive.
    pub fn logspace(start: f64, stop: f64, num: u64, max: u64) -> Result<Self, AxisError> {
        spaced("logspace", start, stop, num, max, true)
    }

    /// The interval `[low, high)` for sampling designs.
    pub fn uniform(low: f64, high: f64, log: bool) -> Result<Self, AxisError> {
        let (kind_low, kind_high) = if log {
            ("log_uniform.low", "log_uniform.high")
        } else {
            ("uniform.low", "uniform.high")
        };
        if !low.is_finite() {
            return fail(kind_low, format!("must be finite, got {low}"));
        }
        if !high.is_finite() {
            return fail(kind_high, format!("must be finite, got {high}"));
        }
        if log && low <= 0.0 {
            return fail(
                kind_low,
                format!("must be positive on a log scale, got {low}"),
            );
        }
        if high <= low {
            return fail(
                kind_high,
                format!("the interval is empty: high = {high} is not above low = {low}"),
            );
        }
        if !(high - low).is_finite() {
            return fail(
                kind_high,
                format!(
                    "the interval [{low}, {high}) is wider than floating point holds: its samples would overflow"
                ),
            );
        }
        Ok(AxisValues::Continuous { low, high, log })
    }

    /// Number of values of a discrete axis; `None` for a continuous one.
    pub fn count(&self) -> Option<usize> {
        match self {
            AxisValues::Discrete(values) => Some(values.len()),
            AxisValues::Continuous { .. } => None,
        }
    }

    /// The value at the fraction `u` in `[0, 1)` of a continuous axis.
    pub fn at_fraction(&self, u: f64) -> Option<f64> {
        match *self {
            AxisValues::Continuous { low, high, log } => Some(if log {
                (low.ln() + u * (high.ln() - low.ln())).exp()
            } else {
                low + u * (high - low)
            }),
            AxisValues::Discrete(_) => None,
        }
    }
}

fn spaced(
    kind: &'static str,
    start: f64,
    stop: f64,
    num: u64,
    max: u64,
    log: bool,
) -> Result<AxisValues, AxisError> {
    let (f_start, f_stop, f_num) = if log {
        ("logspace.start", "logspace.stop", "logspace.num")
    } else {
        ("linspace.start", "linspace.stop", "linspace.num")
    };
    if !start.is_finite() {
        return fail(f_start, format!("must be finite, got {start}"));
    }
    if !stop.is_finite() {
        return fail(f_stop, format!("must be finite, got {stop}"));
    }
    if log && start <= 0.0 {
        return fail(
            f_start,
            format!("must be positive on a log scale, got {start}"),
        );
    }
    if log && stop <= 0.0 {
        return fail(
            f_stop,
            format!("must be positive on a log scale, got {stop}"),
        );
    }
    if num == 0 {
        return fail(f_num, "must be at least 1");
    }
    check_count(kind, num, max)?;
    let value = |k: u64| {
        if k + 1 == num && num > 1 {
            return stop;
        }
        let u = if num == 1 {
            0.0
        } else {
            k as f64 / (num - 1) as f64
        };
        if log {
            (start.ln() + u * (stop.ln() - start.ln())).exp()
        } else {
            start + u * (stop - start)
        }
    };
    generated(kind, (0..num).map(|k| round12(value(k))).collect())
}

/// A generated grid as axis values: refused if a value overflowed (a
/// `linspace` from -1e308 to 1e308 steps through infinity), with `-0.0`
/// folded into `0.0`, which is the same case.
fn generated(kind: &'static str, values: Vec<f64>) -> Result<AxisValues, AxisError> {
    if let Some(x) = values.iter().find(|x| !x.is_finite()) {
        return fail(
            kind,
            format!("generates {x}: the ends are too far apart for floating point"),
        );
    }
    Ok(AxisValues::Discrete(
        values
            .into_iter()
            .map(|x| toml::Value::Float(x + 0.0))
            .collect(),
    ))
}

/// A listed value as the plan takes it: `-0.0` folded into `0.0` (one
/// case, not two), a non-finite number refused (the error is the number),
/// inside tables and arrays too.
fn as_written(value: toml::Value) -> Result<toml::Value, f64> {
    Ok(match value {
        toml::Value::Float(x) if !x.is_finite() => return Err(x),
        toml::Value::Float(x) => toml::Value::Float(x + 0.0),
        toml::Value::Array(items) => toml::Value::Array(
            items
                .into_iter()
                .map(as_written)
                .collect::<Result<_, _>>()?,
        ),
        toml::Value::Table(table) => toml::Value::Table(
            table
                .into_iter()
                .map(|(k, v)| Ok::<_, f64>((k, as_written(v)?)))
                .collect::<Result<_, _>>()?,
        ),
        other => other,
    })
}

fn check_count(field: &'static str, count: u64, max: u64) -> Result<(), AxisError> {
    if count > max {
        return fail(
            field,
            format!("gives {count} values, more than the plan's cap of {max} cases"),
        );
    }
    Ok(())
}

/// `x` rounded to 12 significant digits, so that generated grids read as
/// written (`0.3`, not `0.30000000000000004`) in tables and case ids.
pub fn round12(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    format!("{x:.11e}").parse().unwrap_or(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use toml::Value;

    fn floats(v: &AxisValues) -> Vec<f64> {
        match v {
            AxisValues::Discrete(values) => values.iter().map(|v| v.as_float().unwrap()).collect(),
            _ => panic!("not discrete"),
        }
    }

    #[test]
    fn ranges() {
        let r = AxisValues::range(
            Number::Float(0.1),
            Number::Float(1.0),
            Number::Float(0.1),
            100,
        )
        .unwrap();
        assert_eq!(
            floats(&r),
            [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
        );
        let down =
            AxisValues::range(Number::Int(10), Number::Int(4), Number::Int(-3), 100).unwrap();
        assert_eq!(
            down,
            AxisValues::Discrete(vec![
                Value::Integer(10),
                Value::Integer(7),
                Value::Integer(4)
            ])
        );
        let one = AxisValues::range(Number::Int(5), Number::Int(5), Number::Int(1), 100).unwrap();
        assert_eq!(one.count(), Some(1));
    }

    #[test]
    fn range_errors() {
        let e = AxisValues::range(Number::Int(0), Number::Int(5), Number::Int(0), 100).unwrap_err();
        assert_eq!(
            (e.field, e.message.as_str()),
            ("range.step", "must not be zero")
        );
        let e = AxisValues::range(Number::Int(5), Number::Int(0), Number::Int(1), 100).unwrap_err();
        assert_eq!(e.field, "range");
        assert!(e.message.contains("empty"), "{}", e.message);
        let e =
            AxisValues::range(Number::Int(0), Number::Int(1000), Number::Int(1), 100).unwrap_err();
        assert!(e.message.contains("1001 values"), "{}", e.message);
        let e = AxisValues::range(
            Number::Float(0.0),
            Number::Float(1e12),
            Number::Float(1e-3),
            100,
        )
        .unwrap_err();
        assert!(
            e.message.contains("more than the plan's cap"),
            "{}",
            e.message
        );
    }

    #[test]
    fn spaces() {
        let l = AxisValues::linspace(0.2, 2.0, 10, 100).unwrap();
        assert_eq!(
            floats(&l),
            [0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0]
        );
        let g = AxisValues::logspace(100.0, 10000.0, 3, 100).unwrap();
        assert_eq!(floats(&g), [100.0, 1000.0, 10000.0]);
        assert_eq!(
            floats(&AxisValues::linspace(3.0, 9.0, 1, 10).unwrap()),
            [3.0]
        );
        assert_eq!(
            AxisValues::linspace(0.0, 1.0, 0, 10).unwrap_err().field,
            "linspace.num"
        );
        assert_eq!(
            AxisValues::logspace(0.0, 1.0, 3, 10).unwrap_err().field,
            "logspace.start"
        );
        assert_eq!(AxisValues::list(vec![], 10).unwrap_err().field, "values");
        assert_eq!(
            AxisValues::uniform(1.0, 1.0, false).unwrap_err().field,
            "uniform.high"
        );
    }
}
