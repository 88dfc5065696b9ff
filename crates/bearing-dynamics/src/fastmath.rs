//! Inlined elementary functions for the hot paths, each tested against the
//! library's.
//!
//! [`sin_cos`]: every right-hand-side evaluation needs the cage angle's sine and cosine;
//! the library's `sin_cos` is an out-of-line call with a general argument
//! reduction and sat at a tenth of a simulation's profile. Orbital angles
//! stay far below 2^20 pi/2 rad (a cage at 10^4 rad/s reaches that after
//! half an hour of simulated time), where a three-part Cody-Waite reduction
//! by pi/2 is exact enough and the kernels on [-pi/4, pi/4] are fdlibm's
//! minimax polynomials (error under 2^-58). Larger arguments go to the
//! library.
//!
//! [`ln_positive`], [`exp_moderate`]: the step-size controller raises the
//! error norms to fractional powers every step, on the path from one
//! step's error to the next step's first stage, and `powf` was 4 % of a
//! simulation. A step factor needs six digits, not sixteen.

// The constants are written as fdlibm publishes them, digits beyond f64's
// precision included, so they can be checked against its source.
#![allow(clippy::excessive_precision)]

use std::f64::consts::FRAC_2_PI;

/// pi/2 in three parts: the first two carry 33 bits each, so `k * part` is
/// exact for `|k| < 2^20`.
const PIO2_1: f64 = 1.570_796_326_734_125_614_17;
const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
const PIO2_3: f64 = 2.022_266_248_795_950_631_54e-21;

const ROUNDING_SHIFT: f64 = 1.5 * (1u64 << 52) as f64;

/// Beyond this the reduction's products are no longer exact.
const REDUCTION_LIMIT: f64 = (1u64 << 20) as f64 * std::f64::consts::FRAC_PI_2;

const S1: f64 = -1.666_666_666_666_663_243_48e-1;
const S2: f64 = 8.333_333_333_322_489_461_24e-3;
const S3: f64 = -1.984_126_982_985_794_931_34e-4;
const S4: f64 = 2.755_731_370_707_006_767_89e-6;
const S5: f64 = -2.505_076_025_340_686_341_95e-8;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;

const C1: f64 = 4.166_666_666_666_660_190_37e-2;
const C2: f64 = -1.388_888_888_887_410_957_49e-3;
const C3: f64 = 2.480_158_728_947_672_941_78e-5;
const C4: f64 = -2.755_731_435_139_066_330_35e-7;
const C5: f64 = 2.087_572_321_298_174_827_90e-9;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// `(sin x, cos x)`, within a few units in the last place of the library's.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    // NaN fails the comparison and goes to the library too.
    if x.abs() >= REDUCTION_LIMIT || x.is_nan() {
        return x.sin_cos();
    }
    // Adding and removing 1.5 * 2^52 rounds to the nearest integer in the
    // FPU's own rounding: `round` is a library call on baseline x86-64.
    let quadrant = (x * FRAC_2_PI + ROUNDING_SHIFT) - ROUNDING_SHIFT;
    let r = ((x - quadrant * PIO2_1) - quadrant * PIO2_2) - quadrant * PIO2_3;
    // Estrin's scheme rather than Horner's: the terms pair up
    // independently, so the dependency chain is half as long, and every
    // evaluation waits on this one angle.
    let z = r * r;
    let z2 = z * z;
    let z4 = z2 * z2;
    let sin_tail = (S1 + z * S2) + z2 * (S3 + z * S4) + z4 * (S5 + z * S6);
    let cos_tail = (C1 + z * C2) + z2 * (C3 + z * C4) + z4 * (C5 + z * C6);
    let sin = r + z * r * sin_tail;
    let cos = 1.0 - 0.5 * z + z2 * cos_tail;
    match (quadrant as i64) & 3 {
        0 => (sin, cos),
        1 => (cos, -sin),
        2 => (-sin, -cos),
        _ => (-cos, sin),
    }
}

/// Largest `|x|` that [`small_angle_sin_cos`] takes.
pub const SMALL_ANGLE: f64 = 1.0 / 16.0;

/// Up to this `|x|` [`small_angle_sin_cos`] takes three terms fewer: the
/// turns inside a step of the docs/model.md cases (a cage at 75-120 rad/s,
/// steps under 100 us) stay below it.
const TINY_ANGLE: f64 = 1.0 / 64.0;

/// `(sin x, cos x)` for `|x| <=` [`SMALL_ANGLE`] by their Taylor series to
/// degrees 9 and 10 (7 and 6 up to [`TINY_ANGLE`]): the first terms left
/// out are under `2.5e-20 |x|` and `1e-19`, far below the last place. The angle the cage turns
/// through within one integrator step is a hundredth of a radian; a sine
/// and cosine turned by it (four products) replace a full [`sin_cos`].
#[inline]
pub fn small_angle_sin_cos(x: f64) -> (f64, f64) {
    debug_assert!(x.abs() <= SMALL_ANGLE, "{x} is not a small angle");
    let z = x * x;
    if x.abs() <= TINY_ANGLE {
        // Degrees 7 and 6: the first terms left out are under `1e-20 |x|`
        // and `1e-19`.
        let sin = x * (1.0 + z * (-1.0 / 6.0 + z * (1.0 / 120.0 + z * (-1.0 / 5040.0))));
        let cos = 1.0 + z * (-0.5 + z * (1.0 / 24.0 + z * (-1.0 / 720.0)));
        return (sin, cos);
    }
    let sin = x
        * (1.0
            + z * (-1.0 / 6.0 + z * (1.0 / 120.0 + z * (-1.0 / 5040.0 + z * (1.0 / 362_880.0)))));
    let cos = 1.0
        + z * (-0.5
            + z * (1.0 / 24.0
                + z * (-1.0 / 720.0 + z * (1.0 / 40_320.0 + z * (-1.0 / 3_628_800.0)))));
    (sin, cos)
}

/// `ln x` for `x > 0`, to an absolute error under 1e-9: `ln` from the
/// exponent bits and an atanh series on the mantissa. Zero, subnormal,
/// infinite and NaN arguments go to the library.
#[inline]
pub fn ln_positive(x: f64) -> f64 {
    if x <= f64::MIN_POSITIVE || x >= f64::MAX || x.is_nan() {
        return x.ln();
    }
    use std::f64::consts::{LN_2, SQRT_2};
    let bits = x.to_bits();
    let mut exponent = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let mut mantissa = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    // Centre the mantissa on 1 so the series argument stays below 0.172.
    if mantissa > SQRT_2 {
        mantissa *= 0.5;
        exponent += 1;
    }
    let s = (mantissa - 1.0) / (mantissa + 1.0);
    let s2 = s * s;
    // `1 + s2/3 + s2^2/5 + s2^3/7 + s2^4/9` by Estrin's scheme: the pairs
    // side by side, a shorter chain than Horner's (this sits between a
    // step's error and the next step's size).
    let s4 = s2 * s2;
    let series =
        (1.0 + s2 * (1.0 / 3.0)) + s4 * ((1.0 / 5.0 + s2 * (1.0 / 7.0)) + s4 * (1.0 / 9.0));
    exponent as f64 * LN_2 + 2.0 * s * series
}

/// `e^y` to a relative error under 1e-8 for `|y| <= 700`: `y = k ln 2 + r`,
/// a Taylor polynomial on `r`, `2^k` from the exponent bits. Beyond that
/// range (and for NaN) the library's.
#[inline]
pub fn exp_moderate(y: f64) -> f64 {
    use std::f64::consts::{LN_2, LOG2_E};
    if y.is_nan() || y.abs() > 700.0 {
        return y.exp();
    }
    let k = (y * LOG2_E + ROUNDING_SHIFT) - ROUNDING_SHIFT;
    let r = y - k * LN_2;
    // The Taylor polynomial of degree 7 by Estrin's scheme, as in
    // `ln_positive`.
    let r2 = r * r;
    let r4 = r2 * r2;
    let low = (1.0 + r) + r2 * (0.5 + r * (1.0 / 6.0));
    let high = (1.0 / 24.0 + r * (1.0 / 120.0)) + r2 * (1.0 / 720.0 + r * (1.0 / 5040.0));
    let exp_r = low + r4 * high;
    exp_r * f64::from_bits(((k as i64 + 1023) as u64) << 52)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn controller_powers_are_good_to_six_digits() {
        // `x^p` as the step-size controller takes it, `exp(p ln x)`.
        let power = |x: f64, p: f64| exp_moderate(p * ln_positive(x));
        let mut worst: f64 = 0.0;
        for k in 0..100_000 {
            let x = 10f64.powf(-12.0 + 24.0 * k as f64 / 100_000.0);
            for p in [0.2, 0.17, 0.04, -0.2, 1.5] {
                let want = x.powf(p);
                worst = worst.max((power(x, p) - want).abs() / want);
            }
        }
        assert!(worst < 1e-6, "worst relative error {worst:e}");
        assert_eq!(power(0.0, 0.2), 0.0);
        assert!(power(f64::INFINITY, 0.2).is_infinite());
    }

    #[test]
    fn ln_and_exp_agree_with_the_library() {
        let (mut worst_ln, mut worst_exp): (f64, f64) = (0.0, 0.0);
        for k in 0..100_000 {
            let x = 10f64.powf(-300.0 + 600.0 * k as f64 / 100_000.0);
            worst_ln = worst_ln.max((ln_positive(x) - x.ln()).abs());
            let y = -700.0 + 1400.0 * k as f64 / 100_000.0;
            worst_exp = worst_exp.max((exp_moderate(y) - y.exp()).abs() / y.exp());
        }
        assert!(worst_ln < 1e-9, "worst absolute error of ln {worst_ln:e}");
        assert!(
            worst_exp < 1e-8,
            "worst relative error of exp {worst_exp:e}"
        );
        assert_eq!(ln_positive(0.0), f64::NEG_INFINITY);
        assert_eq!(exp_moderate(f64::INFINITY), f64::INFINITY);
        assert_eq!(exp_moderate(f64::NEG_INFINITY), 0.0);
        assert!(exp_moderate(f64::NAN).is_nan() && ln_positive(f64::NAN).is_nan());
    }

    #[test]
    fn agrees_with_the_library() {
        let mut worst: f64 = 0.0;
        // Dense near zero and the quadrant edges, then out to large angles.
        for k in -200_000..200_000 {
            for x in [k as f64 * 1e-4, k as f64 * 0.0137, k as f64 * 7.31] {
                let (s, c) = sin_cos(x);
                let (s_ref, c_ref) = x.sin_cos();
                worst = worst.max((s - s_ref).abs()).max((c - c_ref).abs());
            }
        }
        assert!(worst <= 4.0 * f64::EPSILON, "worst error {worst:e}");
        let huge = 1e12;
        assert_eq!(sin_cos(huge), huge.sin_cos());
        assert!(sin_cos(f64::NAN).0.is_nan());
    }

    #[test]
    fn small_angles_agree_with_the_library() {
        let mut worst: f64 = 0.0;
        for k in -100_000..=100_000 {
            let x = SMALL_ANGLE * k as f64 / 100_000.0;
            let (s, c) = small_angle_sin_cos(x);
            let (s_ref, c_ref) = x.sin_cos();
            worst = worst
                .max((s - s_ref).abs() / s_ref.abs().max(f64::MIN_POSITIVE))
                .max((c - c_ref).abs());
        }
        assert!(
            worst <= 2.0 * f64::EPSILON,
            "worst relative error {worst:e}"
        );
        assert_eq!(small_angle_sin_cos(0.0), (0.0, 1.0));
    }
}
