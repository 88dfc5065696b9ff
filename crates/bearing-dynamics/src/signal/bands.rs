//! Velocity rms in frequency bands: the measure of ISO 15242-2 for
//! deep-groove ball bearings, the rms of the radial velocity in the low
//! (50-300 Hz), medium (300-1,800 Hz) and high (1,800-10,000 Hz) bands, and
//! any other band a case asks for.
//!
//! A band's rms is the record's power in the band by Parseval's theorem:
//! with `X_k` the discrete Fourier transform of the `N` samples,
//! `rms^2 = (1 / N^2) sum_k w_k |X_k|^2` over the bins `k` with
//! `low <= k df < high` (`df = f_sample / N`), `w_k = 2` for a bin with a
//! negative-frequency twin and 1 for the DC and Nyquist bins. The bands of
//! one record add up, without window or overlap, to its rms about zero.

use realfft::{RealFftPlanner, RealToComplex};
use rustfft::num_complex::Complex;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// The bands of ISO 15242-2 (Hz): low, medium, high.
pub const ISO_15242_BANDS_HZ: [[f64; 2]; 3] = [[50.0, 300.0], [300.0, 1800.0], [1800.0, 10000.0]];

/// The rms of a series in one band.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BandRms {
    pub low_hz: f64,
    pub high_hz: f64,
    /// In the series' own unit (SI).
    pub rms: f64,
}

/// The Fourier transform of one record length, planned once and reused.
pub struct BandAnalyzer {
    forward: Arc<dyn RealToComplex<f64>>,
    record: Vec<f64>,
    spectrum: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
    sample_rate_hz: f64,
}

impl BandAnalyzer {
    /// # Panics
    /// If `len` is 0.
    pub fn new(len: usize, sample_rate_hz: f64) -> Self {
        assert!(len > 0, "band analysis needs at least one sample");
        let forward = RealFftPlanner::new().plan_fft_forward(len);
        Self {
            record: forward.make_input_vec(),
            spectrum: forward.make_output_vec(),
            scratch: forward.make_scratch_vec(),
            forward,
            sample_rate_hz,
        }
    }

    /// Record length in samples (never 0).
    #[allow(clippy::len_without_is_empty)]
    pub fn len(&self) -> usize {
        self.record.len()
    }

    pub fn sample_rate_hz(&self) -> f64 {
        self.sample_rate_hz
    }

    /// The rms of `signal` (length [`Self::len`]) in each of `bands_hz`;
    /// NaN for a band that ends above the Nyquist frequency.
    pub fn band_rms(&mut self, signal: &[f64], bands_hz: &[[f64; 2]]) -> Vec<BandRms> {
        let n = self.record.len();
        assert_eq!(signal.len(), n, "a record of the planned length");
        self.record.copy_from_slice(signal);
        self.forward
            .process_with_scratch(&mut self.record, &mut self.spectrum, &mut self.scratch)
            .expect("buffers from the plan");
        let bin_width = self.sample_rate_hz / n as f64;
        let last = self.spectrum.len() - 1;
        let scale = 1.0 / (n as f64 * n as f64);
        bands_hz
            .iter()
            .map(|&[low, high]| {
                let power: f64 = self
                    .spectrum
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| {
                        let f = *k as f64 * bin_width;
                        low <= f && f < high
                    })
                    .map(|(k, x)| {
                        // DC and (for even N) Nyquist have no twin.
                        let twin = if k == 0 || (k == last && n.is_multiple_of(2)) {
                            1.0
                        } else {
                            2.0
                        };
                        twin * x.norm_sqr()
                    })
                    .sum();
                // A band past the Nyquist frequency cannot be measured.
                let rms = if high > 0.5 * self.sample_rate_hz {
                    f64::NAN
                } else {
                    (power * scale).sqrt()
                };
                BandRms {
                    low_hz: low,
                    high_hz: high,
                    rms,
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn a_sine_lands_in_its_band_with_its_rms_and_the_bands_add_up() {
        let (n, rate) = (10_000, 25_000.0);
        // 1 mm/s at 160 Hz and 0.5 mm/s at 2,500 Hz, both on bins.
        let signal: Vec<f64> = (0..n)
            .map(|k| {
                let t = k as f64 / rate;
                1e-3 * (2.0 * PI * 160.0 * t).sin() + 0.5e-3 * (2.0 * PI * 2500.0 * t + 0.4).cos()
            })
            .collect();
        let mut analyzer = BandAnalyzer::new(n, rate);
        let bands = analyzer.band_rms(&signal, &ISO_15242_BANDS_HZ);
        let want = [1e-3 / 2f64.sqrt(), 0.0, 0.5e-3 / 2f64.sqrt()];
        for (band, want) in bands.iter().zip(want) {
            assert!((band.rms - want).abs() <= 1e-12, "{band:?}: want {want}");
        }
        let everything = analyzer.band_rms(&signal, &[[0.0, rate / 2.0]])[0].rms;
        let direct = (signal.iter().map(|s| s * s).sum::<f64>() / n as f64).sqrt();
        assert!(
            (everything - direct).abs() <= 1e-12 * direct,
            "{everything} vs {direct}"
        );
    }
}
