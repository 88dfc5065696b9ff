//! Measurement noise on the recorded series, as pure functions of the
//! case.
//!
//! A simulated record is the model's response to the integrator's
//! tolerance and nothing else: strictly periodic, with a floor set by the
//! step-size control, a part in 10^4 or less of the defect's envelope line.
//! A measured one carries the instrument's broadband floor. A data set for
//! fault diagnosis built from clean records teaches a classifier features
//! no measured record has (an envelope-spectrum median that is an
//! integrator artefact, the kurtosis of a healthy bearing's pure tones), so
//! the noise a sensor would add is part of the case, added to every
//! recorded series before its statistics and envelope are taken. It never
//! enters the dynamics.
//!
//! The noise is white and Gaussian at the sample rate, independent between
//! series. Each series draws from its own ChaCha8 stream (stream number =
//! the series' index, so one series' noise does not depend on which others
//! are drawn), keyed by [`stream_key`]: a hash of the whole case, the seed
//! included. The same case with the same seed gives the same noise bit for
//! bit; cases that differ in anything (a defect size, a speed, the seed of
//! a replicate) get independent noise, without a seed axis for it.

use crate::case::{Case, NoiseLevel};
use crate::record::{Channel, Quantity, SERIES_COUNT, Sample, series_index};
use crate::signal::{BlockStats, RunningStats};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;
use rand_distr::{Distribution, StandardNormal};

/// The key of a case's noise streams: 64-bit FNV-1a of the case's JSON
/// (every field, SI units, the noise's seed and level included).
pub fn stream_key(case: &Case) -> u64 {
    let json = serde_json::to_vec(case).expect("a case serializes to JSON");
    json.iter().fold(0xcbf2_9ce4_8422_2325_u64, |hash, &byte| {
        (hash ^ u64::from(byte)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Standard deviation of every series of `samples` about its mean
/// (population), in [`Sample`] order: the statistics' own accumulator, exact
/// under a static offset.
pub fn standard_deviations(samples: &[Sample]) -> [f64; SERIES_COUNT] {
    let mut stats = BlockStats::<SERIES_COUNT>::new();
    for s in samples {
        stats.push(&s.values);
    }
    stats
        .totals()
        .each_ref()
        .map(RunningStats::standard_deviation)
}

/// The noise's standard deviation for every series, in [`Sample`] order:
/// from each clean series' own standard deviation for a signal-to-noise
/// ratio, from the quantity for a floor.
pub fn noise_levels(level: &NoiseLevel, clean: &[Sample]) -> [f64; SERIES_COUNT] {
    match *level {
        NoiseLevel::SignalToNoise { snr_db } => {
            let ratio = 10f64.powf(-snr_db / 20.0);
            standard_deviations(clean).map(|std| std * ratio)
        }
        NoiseLevel::Floor {
            displacement,
            velocity,
            acceleration,
        } => {
            let mut levels = [0.0; SERIES_COUNT];
            for channel in Channel::ALL {
                for (quantity, value) in [
                    (Quantity::Displacement, displacement),
                    (Quantity::Velocity, velocity),
                    (Quantity::Acceleration, acceleration),
                ] {
                    levels[series_index(channel, quantity)] = value;
                }
            }
            levels
        }
    }
}

/// Adds to series `k` of `samples` white Gaussian noise of standard
/// deviation `levels[k]`, drawn from stream `k` of `key`. A series whose
/// level is 0 is left exactly as it was.
pub fn add_noise(samples: &mut [Sample], levels: &[f64; SERIES_COUNT], key: u64) {
    let mut streams: Vec<(usize, f64, ChaCha8Rng)> = levels
        .iter()
        .enumerate()
        .filter(|&(_, &level)| level != 0.0)
        .map(|(k, &level)| {
            let mut stream = ChaCha8Rng::seed_from_u64(key);
            stream.set_stream(k as u64);
            (k, level, stream)
        })
        .collect();
    // Row by row, every stream in turn: one pass over a record that is
    // larger than the cache, rather than one per series.
    for s in samples.iter_mut() {
        for (k, level, stream) in streams.iter_mut() {
            let z: f64 = StandardNormal.sample(stream);
            s.values[*k] += *level * z;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine_samples(n: usize) -> Vec<Sample> {
        (0..n)
            .map(|i| {
                let t = i as f64 / 50_000.0;
                let mut values = [0.0; SERIES_COUNT];
                for (k, v) in values.iter_mut().enumerate() {
                    // Amplitude 10^-k on a static offset of 5 amplitudes.
                    let a = 10f64.powi(-(k as i32));
                    *v = a * (5.0 + (2.0 * std::f64::consts::PI * 157.0 * t).sin());
                }
                Sample { values }
            })
            .collect()
    }

    #[test]
    fn a_signal_to_noise_ratio_sets_each_series_noise_from_its_own_vibration() {
        let clean = sine_samples(20_000);
        let levels = noise_levels(&NoiseLevel::SignalToNoise { snr_db: 20.0 }, &clean);
        for (k, level) in levels.iter().enumerate() {
            // A unit sine has standard deviation 1/sqrt(2); the offset is
            // not signal. 20 dB is a tenth of it.
            let expected = 10f64.powi(-(k as i32)) / 2f64.sqrt() / 10.0;
            assert!(
                (level / expected - 1.0).abs() < 1e-3,
                "series {k}: {level} against {expected}"
            );
        }
    }

    #[test]
    fn a_floor_sets_each_quantity_its_own_level() {
        let levels = noise_levels(
            &NoiseLevel::Floor {
                displacement: 1e-9,
                velocity: 0.0,
                acceleration: 0.05,
            },
            &[],
        );
        for channel in Channel::ALL {
            assert_eq!(levels[series_index(channel, Quantity::Displacement)], 1e-9);
            assert_eq!(levels[series_index(channel, Quantity::Velocity)], 0.0);
            assert_eq!(levels[series_index(channel, Quantity::Acceleration)], 0.05);
        }
    }

    #[test]
    fn the_added_noise_has_the_asked_level_and_is_independent_between_series() {
        let clean = sine_samples(25_000);
        let mut noisy = clean.clone();
        let levels = [0.5; SERIES_COUNT];
        add_noise(&mut noisy, &levels, 42);
        let noise: Vec<Sample> = noisy
            .iter()
            .zip(&clean)
            .map(|(n, c)| Sample {
                values: std::array::from_fn(|k| n.values[k] - c.values[k]),
            })
            .collect();
        let std = standard_deviations(&noise);
        // The standard deviation of a sample's standard deviation is
        // sigma / sqrt(2 n), 0.45 % here: 2 % is more than 4 of those.
        for (k, s) in std.iter().enumerate() {
            assert!((s / 0.5 - 1.0).abs() < 0.02, "series {k}: {s}");
        }
        // Correlation between two streams: under 4 / sqrt(n).
        let correlation = noise.iter().map(|s| s.values[0] * s.values[1]).sum::<f64>()
            / (noise.len() as f64 * std[0] * std[1]);
        assert!(
            correlation.abs() < 4.0 / (noise.len() as f64).sqrt(),
            "{correlation}"
        );
        // Gaussian: kurtosis 3 within its sampling error (sqrt(24 / n)).
        let m4 = noise.iter().map(|s| s.values[3].powi(4)).sum::<f64>() / noise.len() as f64;
        let kurtosis = m4 / std[3].powi(4);
        assert!((kurtosis - 3.0).abs() < 0.15, "kurtosis {kurtosis}");
    }

    #[test]
    fn noise_is_reproducible_and_keyed() {
        let clean = sine_samples(1000);
        let levels = [1.0; SERIES_COUNT];
        let noisy = |key| {
            let mut s = clean.clone();
            add_noise(&mut s, &levels, key);
            s
        };
        assert_eq!(noisy(7), noisy(7));
        assert_ne!(noisy(7)[10].values[0], noisy(8)[10].values[0]);
        // A series of level 0 is untouched, and the others' draws do not
        // depend on it.
        let mut some = levels;
        some[0] = 0.0;
        let mut partial = clean.clone();
        add_noise(&mut partial, &some, 7);
        assert_eq!(partial[10].values[0], clean[10].values[0]);
        assert_eq!(partial[10].values[5], noisy(7)[10].values[5]);
    }

    #[test]
    fn the_stream_key_follows_every_field_of_the_case() {
        let case = Case::cwru_6205_outer();
        let mut seeded = case.clone();
        seeded.noise = Some(crate::case::MeasurementNoise {
            level: NoiseLevel::SignalToNoise { snr_db: 10.0 },
            seed: 0,
        });
        let mut reseeded = seeded.clone();
        reseeded.noise.as_mut().unwrap().seed = 1;
        let mut faster = seeded.clone();
        faster.operating.shaft_speed *= 1.0 + 1e-12;
        let keys = [&case, &seeded, &reseeded, &faster].map(stream_key);
        for i in 0..keys.len() {
            for j in 0..i {
                assert_ne!(keys[i], keys[j], "cases {i} and {j}");
            }
        }
        assert_eq!(stream_key(&seeded), stream_key(&seeded.clone()));
    }
}
