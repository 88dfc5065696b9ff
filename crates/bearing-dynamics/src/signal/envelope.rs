//! Squared envelope spectrum: band-pass around a resonance, demodulate,
//! and look at the spectrum of the envelope, where a defect shows up as a
//! line at its kinematic repetition frequency.
//!
//! The band-pass and the Hilbert transform are done together in the
//! frequency domain (keep the positive-frequency bins of the band, doubled)
//! because that is one FFT pair for both, with no filter design or transient
//! to worry about. The *squared* envelope `|z|^2` is used rather than `|z|`:
//! the square root is a nonlinearity that smears extra components into the
//! spectrum once the band carries noise (Randall & Antoni, "Rolling element
//! bearing diagnostics - a tutorial", 2011), and it costs a `sqrt` per sample.
//!
//! An [`EnvelopeAnalyzer`] is built once per record length: FFT planning and
//! buffers are the expensive part, and a sweep analyses thousands of records
//! of the same length.

use crate::kinematics::FaultFrequencies;
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::sync::Arc;

/// Where [`summarize`] looks for the dominant envelope line (Hz): where the
/// outer-race, inner-race and ball lines fall at the shaft speeds of the
/// catalogue cases (CWRU 6205 at 1797 rpm: BPFO 107, BPFI 162, 2 BSF 141 Hz),
/// while the low end keeps shaft and cage lines from posing as the peak.
pub const SEARCH_BAND_HZ: (f64, f64) = (20.0, 500.0);

/// FFT plans and buffers for squared envelope spectra of one record length.
#[derive(Clone)]
pub struct EnvelopeAnalyzer {
    sample_rate_hz: f64,
    forward: Arc<dyn Fft<f64>>,
    inverse: Arc<dyn Fft<f64>>,
    /// Holds the spectrum, then the analytic signal, then the envelope's
    /// spectrum: one buffer for the whole chain.
    buffer: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
    /// One-sided amplitude spectrum handed out by reference.
    spectrum: Vec<f64>,
    /// Hann window for the envelope's spectrum, pre-divided by its coherent
    /// gain so that a line keeps its amplitude.
    window: Vec<f64>,
}

/// The periodic Hann window divided by its mean (the coherent gain, 1/2).
fn hann_window(len: usize) -> Vec<f64> {
    let raw: Vec<f64> = (0..len)
        .map(|k| 0.5 * (1.0 - (2.0 * std::f64::consts::PI * k as f64 / len as f64).cos()))
        .collect();
    let gain = raw.iter().sum::<f64>() / len as f64;
    raw.into_iter().map(|w| w / gain).collect()
}

impl fmt::Debug for EnvelopeAnalyzer {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("EnvelopeAnalyzer")
            .field("len", &self.len())
            .field("sample_rate_hz", &self.sample_rate_hz)
            .finish_non_exhaustive()
    }
}

impl EnvelopeAnalyzer {
    /// Plans the FFTs for records of `len` samples taken at `sample_rate_hz`.
    ///
    /// # Panics
    /// If `len` is 0 or the sample rate is not a positive finite number.
    pub fn new(len: usize, sample_rate_hz: f64) -> Self {
        assert!(len > 0, "envelope analysis needs at least one sample");
        assert!(
            sample_rate_hz.is_finite() && sample_rate_hz > 0.0,
            "sample rate must be positive and finite, got {sample_rate_hz}"
        );
        let mut planner = FftPlanner::new();
        let forward = planner.plan_fft_forward(len);
        let inverse = planner.plan_fft_inverse(len);
        let scratch_len = forward
            .get_inplace_scratch_len()
            .max(inverse.get_inplace_scratch_len());
        Self {
            sample_rate_hz,
            forward,
            inverse,
            buffer: vec![Complex::default(); len],
            scratch: vec![Complex::default(); scratch_len],
            spectrum: vec![0.0; len / 2 + 1],
            window: hann_window(len),
        }
    }

    /// Record length in samples (never 0, so there is no `is_empty`).
    #[allow(clippy::len_without_is_empty)]
    pub fn len(&self) -> usize {
        self.buffer.len()
    }

    /// Frequency spacing of the spectrum bins (Hz).
    pub fn bin_width_hz(&self) -> f64 {
        self.sample_rate_hz / self.len() as f64
    }

    /// One-sided amplitude spectrum of the squared envelope of `signal`
    /// demodulated in `band_hz = (low, high)` (inclusive, Hz).
    ///
    /// Bin `k` (of `len / 2 + 1`) is at `k * bin_width_hz()`. Amplitudes are
    /// calibrated so that a squared envelope containing `A cos(2 pi f t)`,
    /// `f` on a bin, reads `A` there; the DC bin is ~0 since the envelope's
    /// mean is removed. Allocates nothing.
    ///
    /// # Panics
    /// If `signal.len() != self.len()`.
    pub fn squared_envelope_spectrum(&mut self, signal: &[f64], band_hz: (f64, f64)) -> &[f64] {
        let n = self.len();
        assert_eq!(
            signal.len(),
            n,
            "signal length does not match the analyzer's planned length"
        );
        let inv_n = 1.0 / n as f64;
        let df = self.bin_width_hz();
        let (low, high) = band_hz;

        let mean = signal.iter().sum::<f64>() * inv_n;
        for (z, &s) in self.buffer.iter_mut().zip(signal) {
            *z = Complex::new(s - mean, 0.0);
        }
        self.forward
            .process_with_scratch(&mut self.buffer, &mut self.scratch);

        // Analytic signal of the band-passed record: negative frequencies
        // and out-of-band bins go, positive in-band bins are doubled. For even
        // n the Nyquist bin is its own mirror image, so it keeps weight 1.
        for (k, x) in self.buffer.iter_mut().enumerate() {
            let f = k as f64 * df;
            let weight = if k == 0 || 2 * k > n || !(low..=high).contains(&f) {
                0.0
            } else if 2 * k == n {
                1.0
            } else {
                2.0
            };
            *x *= weight;
        }
        self.inverse
            .process_with_scratch(&mut self.buffer, &mut self.scratch);

        // rustfft does not normalise: z = ifft / n, so |z|^2 = |ifft|^2 / n^2.
        let scale = inv_n * inv_n;
        let mut sum = 0.0;
        for z in &mut self.buffer {
            let envelope = z.norm_sqr() * scale;
            sum += envelope;
            *z = Complex::new(envelope, 0.0);
        }
        // The envelope's mean is the band power, large next to the
        // modulation we want; removing it keeps its leakage off the low bins.
        // The Hann window keeps a line's leakage off the bins between the
        // lines: defect spectra are dense combs (harmonics and cage-rate
        // sidebands), and a rectangular window's slowly decaying sidelobes
        // would fill the gaps and raise the median the lines are judged by.
        let envelope_mean = sum * inv_n;
        for (z, w) in self.buffer.iter_mut().zip(&self.window) {
            z.re = (z.re - envelope_mean) * w;
        }
        self.forward
            .process_with_scratch(&mut self.buffer, &mut self.scratch);

        // A real cosine splits its amplitude between bins k and n - k, hence
        // the factor 2 for every bin except DC and (even n) Nyquist.
        for (k, (amplitude, x)) in self.spectrum.iter_mut().zip(&self.buffer).enumerate() {
            let sides = if k == 0 || 2 * k == n { 1.0 } else { 2.0 };
            *amplitude = sides * x.norm() * inv_n;
        }
        &self.spectrum
    }
}

/// What a sweep keeps of an envelope spectrum: the dominant line and the
/// amplitudes at the kinematic fault frequencies, against the median as the
/// noise floor (a ratio to the median is what makes a line "visible").
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct EnvelopeSummary {
    /// Frequency of the largest line in [`SEARCH_BAND_HZ`] (Hz).
    pub peak_frequency_hz: f64,
    /// Median amplitude in [`SEARCH_BAND_HZ`].
    pub median: f64,
    /// Amplitude (see [`amplitude_at`]) at the cage frequency.
    pub ftf: f64,
    /// ... at the outer-race ball pass frequency.
    pub bpfo: f64,
    /// ... at the inner-race ball pass frequency.
    pub bpfi: f64,
    /// ... at the ball spin frequency.
    pub bsf: f64,
    /// ... at twice the ball spin frequency, where a ball defect mostly
    /// shows, since it strikes both races once per spin.
    pub bsf2: f64,
}

/// Amplitude of `spectrum` at `frequency_hz`: the largest of the nearest bin
/// and its two neighbours, because a kinematic frequency rarely falls on a
/// bin and its line leaks into the adjacent one. 0 if the nearest bin is
/// outside the spectrum.
pub fn amplitude_at(spectrum: &[f64], bin_width_hz: f64, frequency_hz: f64) -> f64 {
    let nearest = (frequency_hz / bin_width_hz).round();
    // Written so that NaN and infinities also land in the "outside" branch.
    if !(nearest >= 0.0 && nearest < spectrum.len() as f64) {
        return 0.0;
    }
    let k = nearest as usize;
    let neighbours = k.saturating_sub(1)..(k + 2).min(spectrum.len());
    spectrum[neighbours].iter().copied().fold(0.0, f64::max)
}

/// Reduces an envelope spectrum (bin `k` at `k * bin_width_hz`) to an
/// [`EnvelopeSummary`]. Allocates a copy of the search band for the median;
/// it runs once per record, not per sample.
pub fn summarize(
    spectrum: &[f64],
    bin_width_hz: f64,
    frequencies: &FaultFrequencies,
) -> EnvelopeSummary {
    let (low, high) = SEARCH_BAND_HZ;
    let in_band = |k: usize| (low..=high).contains(&(k as f64 * bin_width_hz));
    // Bin frequencies increase with k, so the band is a contiguous range.
    let first = (0..spectrum.len()).find(|&k| in_band(k));
    let band = match first {
        Some(first) => {
            let count = (first..spectrum.len()).take_while(|&k| in_band(k)).count();
            first..first + count
        }
        None => 0..0,
    };

    let mut peak_frequency_hz = 0.0;
    let mut peak = f64::NEG_INFINITY;
    for k in band.clone() {
        if spectrum[k] > peak {
            peak = spectrum[k];
            peak_frequency_hz = k as f64 * bin_width_hz;
        }
    }

    let amplitude = |f: f64| amplitude_at(spectrum, bin_width_hz, f);
    EnvelopeSummary {
        peak_frequency_hz,
        median: median(&spectrum[band]),
        ftf: amplitude(frequencies.ftf),
        bpfo: amplitude(frequencies.bpfo),
        bpfi: amplitude(frequencies.bpfi),
        bsf: amplitude(frequencies.bsf),
        bsf2: amplitude(2.0 * frequencies.bsf),
    }
}

/// Median (mean of the middle pair for an even count), 0 for no values.
fn median(values: &[f64]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    let mut sorted = values.to_vec();
    sorted.sort_unstable_by(f64::total_cmp);
    let mid = sorted.len() / 2;
    if sorted.len() % 2 == 1 {
        sorted[mid]
    } else {
        0.5 * (sorted[mid - 1] + sorted[mid])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::signal::testing::uniform;
    use std::f64::consts::PI;

    const SAMPLE_RATE_HZ: f64 = 50_000.0;
    const LEN: usize = 25_000;
    const RESONANCE_BAND_HZ: (f64, f64) = (3000.0, 6500.0);

    fn times() -> impl Iterator<Item = f64> {
        (0..LEN).map(|i| i as f64 / SAMPLE_RATE_HZ)
    }

    fn frequencies(line_hz: f64) -> FaultFrequencies {
        FaultFrequencies {
            shaft: 10.0,
            ftf: 4.0,
            bpfo: line_hz,
            bpfi: 300.0,
            bsf: 70.0,
        }
    }

    /// Bins of the search band, for the tests' own checks.
    fn search_band(spectrum: &[f64], df: f64) -> impl Iterator<Item = f64> + '_ {
        spectrum
            .iter()
            .enumerate()
            .filter(move |&(k, _)| (SEARCH_BAND_HZ.0..=SEARCH_BAND_HZ.1).contains(&(k as f64 * df)))
            .map(|(_, &a)| a)
    }

    #[test]
    fn amplitude_modulation_shows_its_rate() {
        let modulation_hz = 107.0; // between two 2 Hz bins, on purpose
        let signal: Vec<f64> = times()
            .map(|t| {
                (1.0 + 0.5 * (2.0 * PI * modulation_hz * t).cos()) * (2.0 * PI * 4700.0 * t).cos()
            })
            .collect();
        let mut analyzer = EnvelopeAnalyzer::new(LEN, SAMPLE_RATE_HZ);
        assert_eq!(analyzer.len(), LEN);
        let df = analyzer.bin_width_hz();
        assert_eq!(df, 2.0);
        let spectrum = analyzer.squared_envelope_spectrum(&signal, RESONANCE_BAND_HZ);
        assert_eq!(spectrum.len(), LEN / 2 + 1);

        let summary = summarize(spectrum, df, &frequencies(modulation_hz));
        assert!(
            (summary.peak_frequency_hz - modulation_hz).abs() <= df,
            "{summary:?}"
        );
        assert!(summary.bpfo >= 10.0 * summary.median, "{summary:?}");
        // amplitude_at sees the same line the peak search found.
        let peak = search_band(spectrum, df).fold(0.0, f64::max);
        assert_eq!(summary.bpfo, peak);
    }

    #[test]
    fn impulse_train_shows_its_repetition_rate() {
        // Each strike rings a 4.7 kHz mode with 5 % damping; by the next
        // strike (9.3 ms later) the ring has decayed by ~e^-14.
        let rate_hz = 107.36;
        let omega_n = 2.0 * PI * 4700.0;
        let zeta = 0.05_f64;
        let omega_d = omega_n * (1.0 - zeta * zeta).sqrt();
        let ring = |tau: f64| (-zeta * omega_n * tau).exp() * (omega_d * tau).sin();
        let signal: Vec<f64> = times()
            .map(|t| {
                let strike = (t * rate_hz).floor();
                let since = t - strike / rate_hz;
                ring(since) + ring(since + 1.0 / rate_hz)
            })
            .collect();
        let mut analyzer = EnvelopeAnalyzer::new(LEN, SAMPLE_RATE_HZ);
        let df = analyzer.bin_width_hz();
        let spectrum = analyzer.squared_envelope_spectrum(&signal, RESONANCE_BAND_HZ);
        let summary = summarize(spectrum, df, &frequencies(rate_hz));

        let harmonic = (summary.peak_frequency_hz / rate_hz).round();
        assert!(harmonic >= 1.0, "{summary:?}");
        assert!(
            (summary.peak_frequency_hz - harmonic * rate_hz).abs() <= df,
            "{summary:?}"
        );
        assert!(summary.bpfo >= 10.0 * summary.median, "{summary:?}");
    }

    #[test]
    fn white_noise_has_a_floor_and_no_line() {
        let signal: Vec<f64> = uniform(11, LEN).into_iter().map(|u| u - 0.5).collect();
        let mut analyzer = EnvelopeAnalyzer::new(LEN, SAMPLE_RATE_HZ);
        let df = analyzer.bin_width_hz();
        let spectrum = analyzer.squared_envelope_spectrum(&signal, RESONANCE_BAND_HZ);
        let summary = summarize(spectrum, df, &frequencies(107.0));
        assert!(
            summary.median.is_finite() && summary.median > 0.0,
            "{summary:?}"
        );
        // Rayleigh-distributed bins: the largest of ~240 is ~3x the median.
        let peak = search_band(spectrum, df).fold(0.0, f64::max);
        assert!(peak < 10.0 * summary.median, "{peak} vs {summary:?}");
    }

    #[test]
    fn repeated_calls_reuse_buffers_cleanly() {
        let first: Vec<f64> = uniform(3, LEN).into_iter().map(|u| u - 0.5).collect();
        let other: Vec<f64> = uniform(4, LEN).into_iter().map(|u| 10.0 * u).collect();
        let mut analyzer = EnvelopeAnalyzer::new(LEN, SAMPLE_RATE_HZ);
        let once = analyzer
            .squared_envelope_spectrum(&first, RESONANCE_BAND_HZ)
            .to_vec();
        analyzer.squared_envelope_spectrum(&other, (100.0, 20_000.0));
        let again = analyzer.squared_envelope_spectrum(&first, RESONANCE_BAND_HZ);
        assert_eq!(once, again);
    }

    #[test]
    fn amplitude_is_calibrated() {
        // |z|^2 = 1 + m cos(2 pi f t) exactly, with f on bin 50.
        let (m, modulation_hz, carrier_hz) = (0.5, 100.0, 5000.0);
        let signal: Vec<f64> = times()
            .map(|t| {
                (1.0 + m * (2.0 * PI * modulation_hz * t).cos()).sqrt()
                    * (2.0 * PI * carrier_hz * t).cos()
            })
            .collect();
        let mut analyzer = EnvelopeAnalyzer::new(LEN, SAMPLE_RATE_HZ);
        let df = analyzer.bin_width_hz();
        // The square root spreads sidebands; the band keeps ~20 of them.
        let spectrum = analyzer.squared_envelope_spectrum(&signal, (3000.0, 7000.0));
        let k = (modulation_hz / df) as usize;
        assert!((spectrum[k] - m).abs() <= 0.01 * m, "{}", spectrum[k]);
        assert!(spectrum[0].abs() < 1e-12);
        assert_eq!(
            amplitude_at(spectrum, df, modulation_hz + 0.7 * df),
            spectrum[k]
        );
    }

    #[test]
    fn odd_length_and_nyquist_handling() {
        // Odd n has no Nyquist bin; a cosine on a bin still reads its amplitude.
        let (len, rate) = (1001, 1001.0);
        let signal: Vec<f64> = (0..len)
            .map(|i| {
                let t = i as f64 / rate;
                (1.0 + 0.2 * (2.0 * PI * 10.0 * t).cos()).sqrt() * (2.0 * PI * 300.0 * t).cos()
            })
            .collect();
        let mut analyzer = EnvelopeAnalyzer::new(len, rate);
        let spectrum = analyzer.squared_envelope_spectrum(&signal, (200.0, 400.0));
        assert_eq!(spectrum.len(), 501);
        assert!((spectrum[10] - 0.2).abs() < 0.002, "{}", spectrum[10]);
    }

    #[test]
    fn amplitude_at_and_summarize_on_a_made_up_spectrum() {
        let df = 2.0;
        let mut spectrum = vec![1.0; 301]; // 0..=600 Hz
        spectrum[54] = 5.0; // 108 Hz
        spectrum[150] = 9.0; // 300 Hz
        spectrum[5] = 50.0; // 10 Hz: below the search band, ignored by the peak
        assert_eq!(amplitude_at(&spectrum, df, 107.2), 5.0); // neighbour of 106
        assert_eq!(amplitude_at(&spectrum, df, 104.0), 1.0); // two bins away
        assert_eq!(amplitude_at(&spectrum, df, 600.9), 1.0); // last bin
        assert_eq!(amplitude_at(&spectrum, df, 601.1), 0.0);
        assert_eq!(amplitude_at(&spectrum, df, -5.0), 0.0);
        assert_eq!(amplitude_at(&spectrum, df, f64::NAN), 0.0);
        assert_eq!(amplitude_at(&[], df, 0.0), 0.0);

        let summary = summarize(&spectrum, df, &frequencies(107.0));
        assert_eq!(summary.peak_frequency_hz, 300.0);
        assert_eq!(summary.median, 1.0);
        assert_eq!(summary.bpfo, 5.0);
        assert_eq!(summary.bpfi, 9.0);
        assert_eq!(summary.ftf, 1.0);
        assert_eq!(summary.bsf2, 1.0);

        assert_eq!(
            summarize(&[], df, &frequencies(107.0)),
            EnvelopeSummary::default()
        );
    }
}
