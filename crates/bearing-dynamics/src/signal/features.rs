//! The features a fit compares (docs/fit.md): what a record and a
//! simulated case are held to each other by. They are the quantities a
//! diagnostician reads and each answers to one part of the model: the
//! level (`rms`) and impulsiveness (`kurtosis`) grow with the defect's
//! size, the power spectrum's shape in twelfth-octave bands places the rig's
//! resonances, and the fault lines over the envelope's median say which
//! defect it is and how clearly it repeats. Every feature is positive and
//! compared in its logarithm, so a distance is a relative mismatch
//! whatever the units.

use super::diagnosis::{Analysis, analyze};
use crate::FaultFrequencies;
use realfft::RealFftPlanner;
use serde::Serialize;

/// The features of one signal (record or case).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Features {
    /// `sqrt(mean(s^2))`, the signal's unit.
    pub rms: f64,
    /// `mean((s - mean)^4) / var^2`.
    pub kurtosis: f64,
    /// The power spectrum in twelfth-octave bands from
    /// [`SPECTRUM_FLOOR_HZ`] up to 0.8 times the Nyquist frequency
    /// ([`band_powers`]).
    pub band_powers: Vec<f64>,
    /// Each band power's relative standard error, from its spread over
    /// the spectrum's segments.
    pub band_errors: Vec<f64>,
    /// The BPFO, BPFI and BSF lines of the squared envelope spectrum (each
    /// sought with slip and summed over harmonics) over its median.
    pub bpfo_over_median: f64,
    pub bpfi_over_median: f64,
    pub bsf_over_median: f64,
}

/// Each scalar feature's name (its column in a fit's table) and its
/// scale: the relative mismatch that counts one in the distance.
pub const FEATURE_SCALES: [(&str, f64); 5] = [
    ("rms", 0.05),
    ("kurtosis", 0.10),
    ("bpfo_over_median", 1.0),
    ("bpfi_over_median", 1.0),
    ("bsf_over_median", 1.0),
];

/// A fault line under this many times the envelope's median is compared
/// as if it were this: below it a line is the noise of one realisation,
/// and absent lines must not weigh in the distance.
pub const LINE_FLOOR: f64 = 3.0;

/// The least relative standard error a band's power is given in the
/// spectrum's term: two bands whose segments all agree still differ by
/// the model's own approximations.
pub const SPECTRUM_SCALE: f64 = 0.02;
/// The lowest band's lower edge (Hz): below it lie the supports' modes,
/// which every case of a rig shares.
pub const SPECTRUM_FLOOR_HZ: f64 = 1000.0;
/// Bands an octave: twelfth octaves, 5.9 % wide, a fraction of a rig
/// resonance's width.
pub const BANDS_PER_OCTAVE: f64 = 12.0;
/// Welch segments of the power spectrum: samples, halved overlap.
pub const WELCH_SEGMENT: usize = 2048;

impl Features {
    /// The scalar features, in the order of [`FEATURE_SCALES`].
    pub fn values(&self) -> [f64; 5] {
        [
            self.rms,
            self.kurtosis,
            self.bpfo_over_median,
            self.bpfi_over_median,
            self.bsf_over_median,
        ]
    }

    /// The features of an [`Analysis`] of `signal` at `sample_rate` (Hz).
    pub fn of_analysis(analysis: &Analysis, signal: &[f64], sample_rate: f64) -> Features {
        let line = |name: &str| {
            analysis
                .lines
                .iter()
                .find(|l| l.0 == name)
                .map_or(0.0, |l| l.2)
        };
        let (band_powers, band_errors) = band_powers(signal, sample_rate);
        Features {
            rms: analysis.stats.rms,
            kurtosis: analysis.stats.kurtosis,
            band_powers,
            band_errors,
            bpfo_over_median: line("bpfo"),
            bpfi_over_median: line("bpfi"),
            bsf_over_median: line("bsf"),
        }
    }
}

/// The features of `signal` at `sample_rate` (Hz), its envelope taken in
/// `band` (Hz; the record's, so that every case is read in the same band)
/// for a bearing of kinematic frequencies `kinematic`.
pub fn features(
    signal: &[f64],
    sample_rate: f64,
    kinematic: &FaultFrequencies,
    band: (f64, f64),
) -> Features {
    let analysis = analyze(signal, sample_rate, kinematic, Some(band), None);
    Features::of_analysis(&analysis, signal, sample_rate)
}

/// The distance between two feature sets: the root mean square, over the
/// scalar features ([`FEATURE_SCALES`]; a line under [`LINE_FLOOR`] is
/// taken at it) and the spectrum as one more, of `ln(case / record) /
/// scale`; the spectrum's term is
/// [`spectrum_mismatch`]. A feature that is not positive and finite in
/// both counts as a mismatch of 10 scales.
pub fn distance(record: &Features, case: &Features) -> f64 {
    let (a, b) = (record.values(), case.values());
    let mut sum: f64 = FEATURE_SCALES
        .iter()
        .enumerate()
        .map(|(i, &(name, scale))| {
            let (a, b) = if name.ends_with("_over_median") {
                (a[i].max(LINE_FLOOR), b[i].max(LINE_FLOOR))
            } else {
                (a[i], b[i])
            };
            let z = log_ratio(a, b).map_or(10.0, |r| r / scale);
            z * z
        })
        .sum();
    sum += spectrum_mismatch(record, case).powi(2);
    (sum / (FEATURE_SCALES.len() + 1) as f64).sqrt()
}

/// The spectrum's term of [`distance`]: its shape, the level being
/// `rms`'s. Each band's log ratio `ln(case / record)`, less their mean,
/// over its standard error (record's and case's together, at least
/// [`SPECTRUM_SCALE`]), root mean square over the bands both have; the
/// mean weighted by the inverse variances. A band the noise fills varies
/// from segment to segment and weighs little; a band the impacts fill
/// alike in every segment (a resonance) weighs much. At the record's own
/// parameters the term is about 1.
pub fn spectrum_mismatch(record: &Features, case: &Features) -> f64 {
    let bands = record
        .band_powers
        .len()
        .min(case.band_powers.len())
        .min(record.band_errors.len())
        .min(case.band_errors.len());
    let mut terms = Vec::with_capacity(bands);
    for k in 0..bands {
        let Some(ratio) = log_ratio(record.band_powers[k], case.band_powers[k]) else {
            return 10.0;
        };
        let variance =
            record.band_errors[k].powi(2) + case.band_errors[k].powi(2) + SPECTRUM_SCALE.powi(2);
        terms.push((ratio, 1.0 / variance));
    }
    if terms.is_empty() {
        return 10.0;
    }
    let total: f64 = terms.iter().map(|&(_, w)| w).sum();
    let mean = terms.iter().map(|&(r, w)| r * w).sum::<f64>() / total;
    let sum: f64 = terms.iter().map(|&(r, w)| w * (r - mean).powi(2)).sum();
    (sum / terms.len() as f64).sqrt()
}

fn log_ratio(record: f64, case: f64) -> Option<f64> {
    let ratio = case / record;
    (ratio.is_finite() && ratio > 0.0).then(|| ratio.ln())
}

/// Welch's estimate of the power spectrum of `signal` at `sample_rate`
/// (Hz), summed over twelfth-octave bands from [`SPECTRUM_FLOOR_HZ`] to 0.8
/// times the Nyquist frequency, and each band's relative standard error:
/// Hann-windowed periodograms of [`WELCH_SEGMENT`] samples overlapping by
/// half (a shorter signal is one segment), each band's bins wholly inside
/// it; the error is the spread of the band's power over the segments over
/// the root of half their number (overlapping halves are about half as
/// many independent ones). Band `k` runs from `floor 2^(k/12)` to `floor
/// 2^((k+1)/12)`.
pub fn band_powers(signal: &[f64], sample_rate: f64) -> (Vec<f64>, Vec<f64>) {
    let n = WELCH_SEGMENT.min(signal.len());
    if n < 16 {
        return (Vec::new(), Vec::new());
    }
    let width = sample_rate / n as f64;
    let top = 0.4 * sample_rate;
    let mut edges = Vec::new();
    let mut k = 0;
    loop {
        let low = SPECTRUM_FLOOR_HZ * 2f64.powf(k as f64 / BANDS_PER_OCTAVE);
        let high = SPECTRUM_FLOOR_HZ * 2f64.powf((k + 1) as f64 / BANDS_PER_OCTAVE);
        if high > top {
            break;
        }
        let first = (low / width).ceil() as usize;
        let last = ((high / width).ceil() as usize).min(n / 2 + 1);
        edges.push((first, last));
        k += 1;
    }
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(n);
    let window: Vec<f64> = (0..n)
        .map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / n as f64).cos())
        .collect();
    let mut input = fft.make_input_vec();
    let mut output = fft.make_output_vec();
    let (mut sums, mut squares) = (vec![0.0; edges.len()], vec![0.0; edges.len()]);
    let (mut start, mut segments) = (0, 0usize);
    while start + n <= signal.len() {
        let segment = &signal[start..start + n];
        let mean = segment.iter().sum::<f64>() / n as f64;
        for ((x, &s), &w) in input.iter_mut().zip(segment).zip(&window) {
            *x = (s - mean) * w;
        }
        fft.process(&mut input, &mut output)
            .expect("sizes from the plan");
        for (b, &(first, last)) in edges.iter().enumerate() {
            let power: f64 = output[first..last].iter().map(|c| c.norm_sqr()).sum();
            sums[b] += power;
            squares[b] += power * power;
        }
        segments += 1;
        start += n / 2;
    }
    let count = segments as f64;
    let independent = (count / 2.0).max(1.0);
    let errors = sums
        .iter()
        .zip(&squares)
        .map(|(&sum, &square)| {
            let mean = sum / count;
            let variance = (square / count - mean * mean).max(0.0);
            (variance / independent).sqrt() / mean
        })
        .collect();
    (sums, errors)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn the_bands_place_a_resonance() {
        // Decaying rings, one a half segment (so that every segment holds
        // the same two), over a 293 Hz hum (six periods a half segment).
        let rate = 50_000.0;
        let ring = |f: f64| -> Vec<f64> {
            (0..25_000)
                .map(|k| {
                    let t = k as f64 / rate;
                    let period = (WELCH_SEGMENT / 2) as f64 / rate;
                    let since = t % period;
                    (-since * 2.0 * PI * f * 0.03).exp() * (2.0 * PI * f * since).sin()
                        + 3.0 * (2.0 * PI * 6.0 / period * t).sin()
                })
                .collect()
        };
        let (bands, errors) = band_powers(&ring(5300.0), rate);
        // Up to 20 kHz: 1000 2^(k/12) for k to 51.
        assert_eq!(bands.len(), 51);
        let loudest = (0..bands.len())
            .max_by(|&a, &b| bands[a].total_cmp(&bands[b]))
            .unwrap();
        // 5.3 kHz lies in band 28, 5.04 to 5.34 kHz.
        assert_eq!(loudest, 28, "{bands:?}");
        // Every segment holds the same rings: the errors are small.
        assert!(errors[loudest] < 1e-6, "{errors:?}");
        // A 2 % shift moves power between bands by several errors.
        let (powers, shifted_errors) = band_powers(&ring(5300.0 * 1.02), rate);
        let shifted = Features {
            band_powers: powers,
            band_errors: shifted_errors,
            ..plain()
        };
        let base = Features {
            band_powers: bands,
            band_errors: errors,
            ..plain()
        };
        assert!(spectrum_mismatch(&base, &shifted) > 1.0);
    }

    fn plain() -> Features {
        Features {
            rms: 2.0,
            kurtosis: 3.0,
            band_powers: vec![1.0, 2.0, 3.0],
            band_errors: vec![0.0; 3],
            bpfo_over_median: 20.0,
            bpfi_over_median: 2.0,
            bsf_over_median: 1.5,
        }
    }

    #[test]
    fn the_distance_counts_scales_of_relative_mismatch() {
        let a = plain();
        assert_eq!(distance(&a, &a), 0.0);
        let louder = Features {
            rms: 2.0 * (0.05f64).exp(),
            ..plain()
        };
        // One feature one scale off: sqrt(1 / 6).
        assert!((distance(&a, &louder) - (1.0f64 / 6.0).sqrt()).abs() < 1e-12);
        let broken = Features {
            rms: 0.0,
            ..plain()
        };
        assert!((distance(&a, &broken) - (100.0f64 / 6.0).sqrt()).abs() < 1e-12);
        // The spectrum's shape counts, not its level: every band brighter
        // alike is no mismatch; one band of three one scale (exact bands:
        // the error is SPECTRUM_SCALE) brighter is deviations of 2/3, 1/3
        // and 1/3 scales.
        let brighter = Features {
            band_powers: a.band_powers.iter().map(|p| p * 3.0).collect(),
            ..plain()
        };
        assert!(spectrum_mismatch(&a, &brighter) < 1e-12);
        let mut one = plain();
        one.band_powers[0] *= SPECTRUM_SCALE.exp();
        let expected = ((4.0 + 1.0 + 1.0) / 9.0f64 / 3.0).sqrt();
        assert!((spectrum_mismatch(&a, &one) - expected).abs() < 1e-12);
    }
}
