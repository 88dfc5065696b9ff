//! Checks between fields, in the user's units, with messages that show
//! the values (a field's own rule is `fields::check_fields`).

use crate::error::FieldError;

pub(crate) fn err(field: impl Into<String>, message: impl Into<String>) -> FieldError {
    FieldError::new(field, message)
}

/// A derived number to 6 significant digits, so a message says 317.6, not
/// 317.60000000000025. Values the user typed are shown as typed.
pub(crate) fn short(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let digits = 5 - x.abs().log10().floor() as i32;
    if digits >= 0 {
        let scale = 10f64.powi(digits);
        (x * scale).round() / scale
    } else {
        let scale = 10f64.powi(-digits);
        (x / scale).round() * scale
    }
}

pub(crate) fn got(value: f64, unit: &str) -> String {
    if unit.is_empty() {
        format!("{value}")
    } else {
        format!("{value} {unit}")
    }
}

/// `value` must be finite and satisfy `ok`; otherwise "`rule`, got `value unit`".
pub(crate) fn check(
    field: &str,
    value: f64,
    ok: bool,
    rule: &str,
    unit: &str,
) -> Result<(), FieldError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(err(field, format!("{rule}, got {}", got(value, unit))))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derived_numbers_are_shown_to_six_digits() {
        assert_eq!(short(317.60000000000025), 317.6);
        assert_eq!(short(16.399083), 16.3991);
        assert_eq!(short(1.234567e9), 1.23457e9);
        assert_eq!(short(-0.000123456789), -0.000123457);
        assert_eq!(short(0.0), 0.0);
    }
}
