//! Post-processing of the recorded vibration, kept apart from the dynamics
//! so the integrator never waits on analysis it does not need.
//!
//! Statistics are accumulated in one streaming pass ([`RunningStats`]): a
//! sweep of thousands of cases then reports peak, RMS and kurtosis per
//! channel without ever storing a time series.
//!
//! The squared envelope spectrum ([`EnvelopeAnalyzer`]) is the standard
//! bearing diagnostic. A localized defect strikes at its kinematic repetition
//! frequency (BPFO, BPFI, ...) and each strike rings the structural
//! resonances; that repetition is hidden in the raw spectrum, smeared across
//! the resonance band, but it is the modulation of that band. Demodulating
//! the band and taking the spectrum of the envelope brings it back as a line
//! at the fault frequency, which [`summarize`] reads off.

pub mod acquisition;
pub mod antialias;
pub mod bands;
pub mod diagnosis;
pub mod envelope;
pub mod features;
pub mod mounting;
pub mod orders;
pub mod stats;

pub use acquisition::{Acquisition, AntiAlias, AppliedAcquisition, Mounting};
pub use bands::{BandAnalyzer, BandRms, ISO_15242_BANDS_HZ};
pub use envelope::{
    EnvelopeAnalyzer, EnvelopeSummary, SEARCH_BAND_HZ, amplitude_at, summarize, summarize_in,
};
pub use orders::{
    MeasuredAngle, OrderSummary, ShaftAngle, fault_orders, order_spectrum, orders_of_envelope,
    summarize_orders,
};
pub use stats::{BlockStats, ChannelStats, RunningStats};

/// Deterministic test noise shared by the submodules' tests.
#[cfg(test)]
pub(crate) mod testing {
    /// Uniform samples in [0, 1) from SplitMix64: reproducible, and no
    /// dev-dependency needed.
    pub fn uniform(seed: u64, count: usize) -> Vec<f64> {
        let mut state = seed;
        (0..count)
            .map(|_| {
                state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
                let mut z = state;
                z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
                z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
                // The top 53 bits fill an f64 mantissa exactly.
                ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
            })
            .collect()
    }
}
