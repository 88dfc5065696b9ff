//! Units at the edges: how a unit is written in field metadata and
//! messages (`m/s^2`), how it ends a key or a column name (`_m_per_s2`),
//! and how a value in it becomes SI.
//!
//! Decimal conversions are exact to the decimal the user wrote: `7.94 /
//! 1000.0` is one ulp away from `7.94e-3`, since the division rounds the
//! binary 7.94, not the decimal the user typed. Moving the decimal exponent
//! of the value's shortest representation instead gives the double nearest
//! the true SI value, the one a literal in the core would give. A round
//! trip SI -> user -> SI can still move a value by an ulp (the user-unit
//! value may print shorter than the SI one did).

use std::f64::consts::PI;

/// A unit of a case field or a table column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    /// As written in a column's `unit` metadata and in messages (`N s/m`);
    /// `1` for a dimensionless number, empty for a value without a unit
    /// (a name, an index, a seed).
    pub symbol: &'static str,
    /// How a key or column name in this unit ends, without the `_`
    /// (`ns_per_m`); empty when names carry no unit.
    pub suffix: &'static str,
    conversion: Conversion,
}

/// From the unit to SI.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Conversion {
    /// The unit is SI (or has no unit).
    Same,
    /// Times `10^exponent`, on the decimal the value prints as.
    Decimal(i32),
    Degree,
    RevolutionsPerMinute,
}

const fn unit(symbol: &'static str, suffix: &'static str, conversion: Conversion) -> Unit {
    Unit {
        symbol,
        suffix,
        conversion,
    }
}

/// No unit: names, indices, seeds.
pub const NONE: Unit = unit("", "", Conversion::Same);
/// A dimensionless number: a ratio, a tolerance, a count.
pub const ONE: Unit = unit("1", "", Conversion::Same);
pub const M: Unit = unit("m", "m", Conversion::Same);
pub const MM: Unit = unit("mm", "mm", Conversion::Decimal(-3));
pub const UM: Unit = unit("um", "um", Conversion::Decimal(-6));
pub const DEG: Unit = unit("deg", "deg", Conversion::Degree);
pub const RPM: Unit = unit("rpm", "rpm", Conversion::RevolutionsPerMinute);
pub const GPA: Unit = unit("GPa", "gpa", Conversion::Decimal(9));
pub const KG: Unit = unit("kg", "kg", Conversion::Same);
pub const N: Unit = unit("N", "n", Conversion::Same);
pub const N_PER_M: Unit = unit("N/m", "n_per_m", Conversion::Same);
pub const NS_PER_M: Unit = unit("N s/m", "ns_per_m", Conversion::Same);
/// Hertzian contact stiffness.
pub const N_PER_M1_5: Unit = unit("N/m^1.5", "n_per_m1_5", Conversion::Same);
pub const S: Unit = unit("s", "s", Conversion::Same);
pub const HZ: Unit = unit("Hz", "hz", Conversion::Same);
/// Shaft orders: cycles per revolution of the shaft.
pub const ORDER: Unit = unit("order", "order", Conversion::Same);
pub const M_PER_S: Unit = unit("m/s", "m_per_s", Conversion::Same);
pub const M_PER_S2: Unit = unit("m/s^2", "m_per_s2", Conversion::Same);
/// A squared envelope spectrum of an acceleration.
pub const M2_PER_S4: Unit = unit("m^2/s^4", "m2_per_s4", Conversion::Same);
/// An unbalance, mass times radius: 1 g mm = 1e-6 kg m.
pub const G_MM: Unit = unit("g mm", "g_mm", Conversion::Decimal(-6));
/// A level ratio, as a signal-to-noise ratio is given.
pub const DB: Unit = unit("dB", "db", Conversion::Same);

/// An angular position (a defect's place, a phase, the cage's start) in
/// degrees, in radians: reduced modulo 360 first, which `%` does exactly,
/// so `1e17` is the angle it is equivalent to rather than a radian value
/// whose `sin` has lost every digit; a value inside (-360, 360) is
/// unchanged, bit for bit. Not for angles that are not positions (a
/// contact angle of 370 degrees is an error, not 10 degrees).
pub fn position_angle_to_si(degrees: f64) -> f64 {
    DEG.to_si(degrees % 360.0)
}

impl Unit {
    /// A value in this unit, in SI.
    pub fn to_si(self, x: f64) -> f64 {
        match self.conversion {
            Conversion::Same => x,
            Conversion::Decimal(exponent) => shift_decimal(x, exponent),
            Conversion::Degree => x.to_radians(),
            // The same expression as the core's benchmark constructors, so
            // the shipped cases reproduce them bit for bit.
            Conversion::RevolutionsPerMinute => x * 2.0 * PI / 60.0,
        }
    }

    /// An SI value in this unit.
    pub fn from_si(self, x: f64) -> f64 {
        match self.conversion {
            Conversion::Same => x,
            Conversion::Decimal(exponent) => shift_decimal(x, -exponent),
            Conversion::Degree => x.to_degrees(),
            Conversion::RevolutionsPerMinute => x * 60.0 / (2.0 * PI),
        }
    }

    /// Whether values in this unit are SI values as they stand.
    pub fn is_si(self) -> bool {
        self.conversion == Conversion::Same
    }

    /// Whether the unit goes into a column's metadata (`NONE` does not).
    pub fn is_some(self) -> bool {
        !self.symbol.is_empty()
    }

    /// `value` with this unit for a message: `-500 N`, or `0.4` for a
    /// dimensionless or unitless value.
    pub fn show(self, value: f64) -> String {
        match self.symbol {
            "" | "1" => format!("{value}"),
            symbol => format!("{value} {symbol}"),
        }
    }

    /// `stem` with this unit's suffix: `pedestal_y_velocity_peak` becomes
    /// `pedestal_y_velocity_peak_m_per_s`; a stem in a unit without a
    /// suffix is left as it is.
    pub fn name(self, stem: &str) -> String {
        if self.suffix.is_empty() {
            stem.to_string()
        } else {
            format!("{stem}_{}", self.suffix)
        }
    }
}

/// `x * 10^exp10`, on the decimal `x` prints as.
///
/// Printing and parsing cost a few hundred nanoseconds, about a sixth of
/// planning a sweep case, and a sweep converts the same few values in every
/// case (the base case's, the axes' own), so each thread remembers the
/// last [`SHIFT_MEMO`] conversions it made, by the bits of `x`: the result
/// is the printed one, bit for bit, whether remembered or not.
fn shift_decimal(x: f64, exp10: i32) -> f64 {
    if !x.is_finite() || x == 0.0 {
        return x * 10f64.powi(exp10);
    }
    let slot = memo_slot(x, exp10);
    let key = (x.to_bits(), exp10);
    if let Some(y) = SHIFTS.with(|memo| {
        let memo = memo.borrow();
        memo.get(slot)
            .filter(|entry| entry.0 == key)
            .map(|entry| entry.1)
    }) {
        return y;
    }
    let y = shift_decimal_printed(x, exp10);
    SHIFTS.with(|memo| {
        let mut memo = memo.borrow_mut();
        if memo.is_empty() {
            memo.resize(SHIFT_MEMO, ((0, i32::MIN), 0.0));
        }
        memo[slot] = (key, y);
    });
    y
}

/// Conversions each thread remembers: a direct-mapped table, a power of
/// two.
const SHIFT_MEMO: usize = 1024;

type ShiftEntry = ((u64, i32), f64);

thread_local! {
    static SHIFTS: std::cell::RefCell<Vec<ShiftEntry>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// The memo slot of a conversion: a multiplicative hash of its bits.
fn memo_slot(x: f64, exp10: i32) -> usize {
    let bits = x.to_bits() ^ (exp10 as u64).rotate_left(32);
    (bits.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> (64 - SHIFT_MEMO.trailing_zeros())) as usize
}

/// [`shift_decimal`] by printing `x` and reading it back.
fn shift_decimal_printed(x: f64, exp10: i32) -> f64 {
    // `{:e}` prints the shortest representation that reads back as `x`,
    // such as `7.94e0`.
    let text = format!("{x:e}");
    let shifted = text.split_once('e').and_then(|(mantissa, exponent)| {
        let exponent: i32 = exponent.parse().ok()?;
        format!("{mantissa}e{}", exponent + exp10).parse().ok()
    });
    shifted.unwrap_or(x * 10f64.powi(exp10))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversions_land_on_the_literal() {
        assert_eq!(MM.to_si(7.94), 7.94e-3);
        assert_ne!(7.94 / 1000.0, 7.94e-3, "the reason this module exists");
        assert_eq!(MM.to_si(13.494), 13.494e-3);
        assert_eq!(UM.to_si(10.0), 10e-6);
        assert_eq!(GPA.to_si(200.0), 2.0e11);
        assert_eq!(MM.to_si(-0.5), -0.5e-3);
        assert_eq!(MM.to_si(0.0), 0.0);
        assert!(MM.to_si(f64::NAN).is_nan());
        assert_eq!(MM.to_si(f64::INFINITY), f64::INFINITY);
        assert!((RPM.to_si(60.0) - 2.0 * PI).abs() < 1e-15);
        assert_eq!(DEG.to_si(180.0), PI);
        assert_eq!(N.to_si(-500.0), -500.0);
    }

    #[test]
    fn remembered_conversions_are_the_printed_ones() {
        // More values than the memo has slots, twice over: every slot is
        // taken, overwritten and read back under another value's key.
        let values: Vec<f64> = (1..=4 * SHIFT_MEMO)
            .map(|i| i as f64 * 0.013 + 1.0 / i as f64)
            .collect();
        for round in 0..2 {
            for &x in &values {
                for exp10 in [-9, -6, -3, 3, 9] {
                    let (memo, printed) =
                        (shift_decimal(x, exp10), shift_decimal_printed(x, exp10));
                    assert_eq!(
                        memo.to_bits(),
                        printed.to_bits(),
                        "{x} e{exp10}, round {round}"
                    );
                }
            }
        }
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
            for unit in [MM, UM, GPA, DEG, RPM] {
                let back = unit.to_si(unit.from_si(x));
                assert!(
                    (back - x).abs() <= 2.0 * f64::EPSILON * x.abs(),
                    "{x} -> {back} in {}",
                    unit.symbol
                );
            }
        }
    }

    #[test]
    fn names_and_messages() {
        assert_eq!(
            M_PER_S2.name("pedestal_y_acceleration_rms"),
            "pedestal_y_acceleration_rms_m_per_s2"
        );
        assert_eq!(
            ONE.name("pedestal_y_acceleration_crest"),
            "pedestal_y_acceleration_crest"
        );
        assert_eq!(N.show(-500.0), "-500 N");
        assert_eq!(ONE.show(0.4), "0.4");
        assert_eq!(NONE.show(3.0), "3");
        assert!(!NONE.is_some() && ONE.is_some());
    }
}
