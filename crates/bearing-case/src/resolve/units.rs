//! Unit conversions at the edge, exact to the decimal the user wrote.
//!
//! `7.94 / 1000.0` is one ulp away from `7.94e-3`: the division rounds the
//! binary 7.94, not the decimal the user typed. Moving the decimal exponent
//! of the value's shortest representation instead gives the double nearest
//! the true SI value, the one a literal in the core would give. A round
//! trip SI -> user -> SI can still move a value by an ulp (the user-unit
//! value may print shorter than the SI one did).

/// `x * 10^exp10`, on the decimal `x` prints as.
fn shift_decimal(x: f64, exp10: i32) -> f64 {
    if !x.is_finite() || x == 0.0 {
        return x * 10f64.powi(exp10);
    }
    // `{:e}` prints the shortest representation that reads back as `x`,
    // such as `7.94e0`.
    let text = format!("{x:e}");
    let shifted = text.split_once('e').and_then(|(mantissa, exponent)| {
        let exponent: i32 = exponent.parse().ok()?;
        format!("{mantissa}e{}", exponent + exp10).parse().ok()
    });
    shifted.unwrap_or(x * 10f64.powi(exp10))
}

pub(super) fn mm_to_m(x: f64) -> f64 {
    shift_decimal(x, -3)
}

pub(super) fn m_to_mm(x: f64) -> f64 {
    shift_decimal(x, 3)
}

pub(super) fn um_to_m(x: f64) -> f64 {
    shift_decimal(x, -6)
}

pub(super) fn m_to_um(x: f64) -> f64 {
    shift_decimal(x, 6)
}

pub(super) fn gpa_to_pa(x: f64) -> f64 {
    shift_decimal(x, 9)
}

pub(super) fn pa_to_gpa(x: f64) -> f64 {
    shift_decimal(x, -9)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversions_land_on_the_literal() {
        assert_eq!(mm_to_m(7.94), 7.94e-3);
        assert_ne!(7.94 / 1000.0, 7.94e-3, "the reason this module exists");
        assert_eq!(mm_to_m(13.494), 13.494e-3);
        assert_eq!(um_to_m(10.0), 10e-6);
        assert_eq!(gpa_to_pa(200.0), 2.0e11);
        assert_eq!(mm_to_m(-0.5), -0.5e-3);
        assert_eq!(mm_to_m(0.0), 0.0);
        assert!(mm_to_m(f64::NAN).is_nan());
        assert_eq!(mm_to_m(f64::INFINITY), f64::INFINITY);
    }

    #[test]
    fn conversions_round_trip_to_an_ulp() {
        for x in [
            0.3126 * 0.0254,
            1.537 * 0.0254,
            1.0 / 3.0,
            123456.789e-300,
            6.02e23,
        ] {
            for back in [
                mm_to_m(m_to_mm(x)),
                um_to_m(m_to_um(x)),
                gpa_to_pa(pa_to_gpa(x)),
            ] {
                assert!(
                    (back - x).abs() <= 2.0 * f64::EPSILON * x.abs(),
                    "{x} -> {back}"
                );
            }
        }
    }
}
