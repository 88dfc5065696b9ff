//! The sampling loop shared by every integrator: advance to each sample
//! time, evaluate the recorded sample there, and push it to the block
//! statistics, the kept envelope signal and the caller's sink.
//!
//! The loop is compiled twice, for the baseline and for AVX2 with FMA
//! ([`InstructionSet`]). Everything it runs per step and per sample is
//! `#[inline(always)]`, down through the stepper and the model's
//! right-hand side to the contact kernel, so that the AVX2 copy holds all
//! of it: a function left out of line is compiled once, for the baseline.

use super::dynamics::FastPath;
use super::instruction_set::InstructionSet;
use super::steppers::{IntegrationError, Stepper};
use crate::case::Recording;
use crate::record::{
    ChannelTable, ENVELOPE_SERIES, SERIES_COUNT, Sample, SampleSink, SolverStats, series_index,
};
use crate::signal::BlockStats;

/// What the integrator reports of a record: its statistics and its work.
#[derive(Debug, Clone, PartialEq)]
pub struct Integrated {
    pub channels: ChannelTable,
    pub solver: SolverStats,
}

/// The record of `dynamics` at the sample times of `recording`, in
/// `instruction_set` where the processor runs it.
pub(super) fn record<D: FastPath>(
    dynamics: &D,
    stepper: &mut impl Stepper<D>,
    recording: Recording,
    instruction_set: InstructionSet,
    sink: &mut dyn SampleSink,
    envelope_signal: &mut Vec<f64>,
) -> Result<Integrated, IntegrationError> {
    #[cfg(target_arch = "x86_64")]
    if instruction_set == InstructionSet::Avx2Fma && InstructionSet::Avx2Fma.is_available() {
        // SAFETY: the processor has AVX2 and FMA, checked just above.
        return unsafe { record_avx2_fma(dynamics, stepper, recording, sink, envelope_signal) };
    }
    record_with::<D, false>(dynamics, stepper, recording, sink, envelope_signal)
}

/// [`record_with`] compiled for AVX2 and FMA, with the kernels written out
/// for them.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn record_avx2_fma<D: FastPath>(
    dynamics: &D,
    stepper: &mut impl Stepper<D>,
    recording: Recording,
    sink: &mut dyn SampleSink,
    envelope_signal: &mut Vec<f64>,
) -> Result<Integrated, IntegrationError> {
    record_with::<D, true>(dynamics, stepper, recording, sink, envelope_signal)
}

/// The sampling loop; `AVX2` true only inside [`record_avx2_fma`]. The
/// envelope's series ([`ENVELOPE_SERIES`]) is kept whole in
/// `envelope_signal`; every other series only in the statistics.
#[inline(always)]
fn record_with<D: FastPath, const AVX2: bool>(
    dynamics: &D,
    stepper: &mut impl Stepper<D>,
    recording: Recording,
    sink: &mut dyn SampleSink,
    envelope_signal: &mut Vec<f64>,
) -> Result<Integrated, IntegrationError> {
    let sample_count = recording.sample_count();
    let mut stats = BlockStats::<SERIES_COUNT>::new();
    envelope_signal.clear();
    envelope_signal.reserve(sample_count);
    let envelope_series = series_index(ENVELOPE_SERIES.0, ENVELOPE_SERIES.1);
    let mut y = dynamics.initial_state();
    for k in 0..sample_count {
        let t = recording.sample_time(k);
        stepper.advance_to::<AVX2>(dynamics, t, &mut y)?;
        let step = stepper.sampling_context(dynamics, t);
        // Written straight into the statistics' block (`next_row`).
        let sample = Sample::in_place(stats.next_row());
        dynamics.sample_in::<AVX2>(&step, t, &y, sample);
        envelope_signal.push(sample.values[envelope_series]);
        sink.record(k, t, sample);
        stats.commit_row();
    }
    let ode = stepper.stats();
    Ok(Integrated {
        channels: ChannelTable {
            stats: stats.summaries(),
        },
        solver: SolverStats {
            steps: ode.accepted_steps,
            rejected_steps: ode.rejected_steps,
            rhs_evals: ode.rhs_evals + sample_count,
        },
    })
}
