//! Channel statistics in one streaming pass with O(1) memory, so a sweep
//! never has to keep a recorded series just to summarise it.
//!
//! The central moments are updated incrementally (Welford, extended to the
//! 3rd and 4th order by Terriberry) rather than from raw power sums: the
//! recorded accelerations and displacements often sit on a large static
//! offset (a loaded ring is displaced by microns, the vibration is
//! nanometres), and power sums would cancel catastrophically there. Two
//! accumulators can be combined exactly ([`RunningStats::merge`], Pébay's
//! pairwise formulas), so a series can be split across chunks or workers.

use serde::{Deserialize, Serialize};

/// Summary of one recorded channel (docs/model.md definitions, population
/// moments: a sine has kurtosis 1.5, Gaussian noise 3).
///
/// Degenerate inputs give zeros rather than NaN (`crest = 0` when
/// `rms == 0`, `kurtosis = 0` when the variance is 0, everything 0 for an
/// empty series) because the summaries go to JSON and Parquet, which carry
/// NaN poorly or not at all.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ChannelStats {
    /// `max |s|`.
    pub peak: f64,
    /// `sqrt(mean(s^2))`.
    pub rms: f64,
    /// Peak to peak, `max s - min s`.
    pub p2p: f64,
    /// Crest factor `peak / rms`.
    pub crest: f64,
    /// `mean((s - mean)^4) / var^2`.
    pub kurtosis: f64,
}

/// Streaming accumulator behind [`ChannelStats`].
#[derive(Debug, Clone, Default)]
pub struct RunningStats {
    count: u64,
    mean: f64,
    /// Sums of the 2nd, 3rd and 4th powers of deviations from the mean.
    m2: f64,
    m3: f64,
    m4: f64,
    min: f64,
    max: f64,
}

impl RunningStats {
    /// An empty accumulator.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds one sample (Terriberry's online update of the central moments).
    #[inline]
    pub fn push(&mut self, x: f64) {
        if self.count == 0 {
            self.min = x;
            self.max = x;
        } else {
            self.min = self.min.min(x);
            self.max = self.max.max(x);
        }
        let n_prev = self.count as f64;
        self.count += 1;
        let n = self.count as f64;
        let delta = x - self.mean;
        let delta_n = delta / n;
        let delta_n2 = delta_n * delta_n;
        let term = delta * delta_n * n_prev;
        self.mean += delta_n;
        // Order matters: each update uses the previous lower moments.
        self.m4 += term * delta_n2 * (n * n - 3.0 * n + 3.0) + 6.0 * delta_n2 * self.m2
            - 4.0 * delta_n * self.m3;
        self.m3 += term * delta_n * (n - 2.0) - 3.0 * delta_n * self.m2;
        self.m2 += term;
    }

    /// Number of samples pushed (or merged) so far.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// Mean of the samples, 0 if there are none.
    pub fn mean(&self) -> f64 {
        self.mean
    }

    /// Population standard deviation of the samples, 0 if there are none.
    pub fn standard_deviation(&self) -> f64 {
        if self.count == 0 {
            return 0.0;
        }
        (self.m2 / self.count as f64).sqrt()
    }

    /// The statistics of everything pushed so far.
    pub fn summary(&self) -> ChannelStats {
        if self.count == 0 {
            return ChannelStats::default();
        }
        let n = self.count as f64;
        let variance = self.m2 / n;
        // mean(s^2) = var + mean^2: both terms are non-negative, so this
        // stays accurate under a large offset where a raw sum of squares
        // would not.
        let rms = (variance + self.mean * self.mean).sqrt();
        let peak = self.min.abs().max(self.max.abs());
        ChannelStats {
            peak,
            rms,
            p2p: self.max - self.min,
            crest: if rms > 0.0 { peak / rms } else { 0.0 },
            kurtosis: if variance > 0.0 {
                n * self.m4 / (self.m2 * self.m2)
            } else {
                0.0
            },
        }
    }

    /// Forgets all samples, keeping the accumulator for reuse.
    pub fn reset(&mut self) {
        *self = Self::default();
    }

    /// Folds `other` in, as if its samples had been pushed here (Pébay 2008,
    /// "Formulas for robust, one-pass parallel computation of covariances
    /// and arbitrary-order statistical moments").
    pub fn merge(&mut self, other: &RunningStats) {
        if other.count == 0 {
            return;
        }
        if self.count == 0 {
            *self = other.clone();
            return;
        }
        let (na, nb) = (self.count as f64, other.count as f64);
        let n = na + nb;
        let delta = other.mean - self.mean;
        let delta2 = delta * delta;
        let (m2a, m3a, m4a) = (self.m2, self.m3, self.m4);
        let (m2b, m3b, m4b) = (other.m2, other.m3, other.m4);

        self.m4 = m4a
            + m4b
            + delta2 * delta2 * na * nb * (na * na - na * nb + nb * nb) / (n * n * n)
            + 6.0 * delta2 * (na * na * m2b + nb * nb * m2a) / (n * n)
            + 4.0 * delta * (na * m3b - nb * m3a) / n;
        self.m3 = m3a
            + m3b
            + delta2 * delta * na * nb * (na - nb) / (n * n)
            + 3.0 * delta * (na * m2b - nb * m2a) / n;
        self.m2 = m2a + m2b + delta2 * na * nb / n;
        self.mean += delta * nb / n;
        self.count += other.count;
        self.min = self.min.min(other.min);
        self.max = self.max.max(other.max);
    }
}

/// Rows of samples per block of [`BlockStats`]: large enough that the
/// per-block merge is negligible, small enough that a block of every series
/// stays in the first-level cache.
const BLOCK_ROWS: usize = 256;

/// Statistics of `K` series pushed together, one row of `K` values per
/// sample time, in blocks.
///
/// Per-sample Welford updates cost a division and a dependent chain of
/// moment updates per value; a simulation pushes 18 series at 50 kHz, and
/// that was a fifth of its time. Here each block of rows is summarised by
/// an exact two-pass computation (its mean, then the central sums), which
/// the compiler vectorises across the `K` series, and folded into the
/// running totals with [`RunningStats::merge`]. The two-pass block is at
/// least as accurate as Welford under a large static offset.
#[derive(Debug, Clone)]
pub struct BlockStats<const K: usize> {
    /// The current block's rows, `len` of them filled.
    block: Box<[[f64; K]; BLOCK_ROWS]>,
    len: usize,
    totals: [RunningStats; K],
}

impl<const K: usize> Default for BlockStats<K> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const K: usize> BlockStats<K> {
    pub fn new() -> Self {
        Self {
            block: Box::new([[0.0; K]; BLOCK_ROWS]),
            len: 0,
            totals: std::array::from_fn(|_| RunningStats::new()),
        }
    }

    /// Adds one sample of every series.
    #[inline(always)]
    pub fn push(&mut self, row: &[f64; K]) {
        // In two halves: a copy of 18 values (144 bytes) is past the size
        // the compiler copies inline and became a call to `memmove` per
        // sample, 3.6 % of a simulation; two of 72 bytes are a few moves.
        let (low, high) = self.next_row().split_at_mut(K / 2);
        low.copy_from_slice(&row[..K / 2]);
        high.copy_from_slice(&row[K / 2..]);
        self.commit_row();
    }

    /// The row the next sample is to be written into, for a caller that
    /// fills it in place (every one of its `K` values: the row holds an
    /// earlier block's) and then [`Self::commit_row`]s it: a row built
    /// elsewhere and copied in ([`Self::push`]) is read back in wide loads
    /// before its narrow stores have landed, which stalls the copy.
    #[inline(always)]
    pub fn next_row(&mut self) -> &mut [f64; K] {
        &mut self.block[self.len]
    }

    /// Adds the row written through [`Self::next_row`].
    #[inline(always)]
    pub fn commit_row(&mut self) {
        self.len += 1;
        if self.len == BLOCK_ROWS {
            self.flush();
        }
    }

    /// The statistics of every series pushed so far.
    pub fn summaries(&mut self) -> [ChannelStats; K] {
        self.flush();
        std::array::from_fn(|k| self.totals[k].summary())
    }

    /// The running totals of every series pushed so far.
    pub fn totals(&mut self) -> &[RunningStats; K] {
        self.flush();
        &self.totals
    }

    /// Forgets all samples, keeping the buffers for reuse.
    pub fn reset(&mut self) {
        self.len = 0;
        self.totals.iter_mut().for_each(RunningStats::reset);
    }

    #[inline(always)]
    fn flush(&mut self) {
        if self.len == 0 {
            return;
        }
        let rows = &self.block[..self.len];
        let n = rows.len() as f64;
        let mut mean = [0.0; K];
        let mut min = rows[0];
        let mut max = rows[0];
        for row in rows {
            for k in 0..K {
                mean[k] += row[k];
                // Selects, not `f64::min`/`max`: the recorded values are
                // finite (a diverging case stops before it records), and a
                // select is one `minpd`/`maxpd` where the library's NaN
                // rule costs a compare and a blend more per lane.
                min[k] = if row[k] < min[k] { row[k] } else { min[k] };
                max[k] = if row[k] > max[k] { row[k] } else { max[k] };
            }
        }
        mean.iter_mut().for_each(|m| *m /= n);
        let (mut m2, mut m3, mut m4) = ([0.0; K], [0.0; K], [0.0; K]);
        for row in rows {
            for k in 0..K {
                let d = row[k] - mean[k];
                let d2 = d * d;
                m2[k] += d2;
                m3[k] += d2 * d;
                m4[k] += d2 * d2;
            }
        }
        for k in 0..K {
            let block = RunningStats {
                count: rows.len() as u64,
                mean: mean[k],
                m2: m2[k],
                m3: m3[k],
                m4: m4[k],
                min: min[k],
                max: max[k],
            };
            self.totals[k].merge(&block);
        }
        self.len = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::signal::testing::uniform;
    use std::f64::consts::{PI, SQRT_2};

    fn rel_close(actual: f64, expected: f64, tol: f64) -> bool {
        (actual - expected).abs() <= tol * expected.abs().max(f64::MIN_POSITIVE)
    }

    fn two_pass(s: &[f64]) -> ChannelStats {
        let n = s.len() as f64;
        let mean = s.iter().sum::<f64>() / n;
        let var = s.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
        let m4 = s.iter().map(|x| (x - mean).powi(4)).sum::<f64>() / n;
        let rms = (s.iter().map(|x| x * x).sum::<f64>() / n).sqrt();
        let peak = s.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
        let max = s.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let min = s.iter().copied().fold(f64::INFINITY, f64::min);
        ChannelStats {
            peak,
            rms,
            p2p: max - min,
            crest: peak / rms,
            kurtosis: m4 / (var * var),
        }
    }

    fn one_pass(s: &[f64]) -> RunningStats {
        let mut stats = RunningStats::new();
        s.iter().for_each(|&x| stats.push(x));
        stats
    }

    fn assert_stats_close(a: ChannelStats, b: ChannelStats, tol: f64) {
        for (name, x, y) in [
            ("peak", a.peak, b.peak),
            ("rms", a.rms, b.rms),
            ("p2p", a.p2p, b.p2p),
            ("crest", a.crest, b.crest),
            ("kurtosis", a.kurtosis, b.kurtosis),
        ] {
            assert!(rel_close(x, y, tol), "{name}: {x} vs {y}");
        }
    }

    /// A skewed, heavy-tailed, offset series: exercises M3 and M4 properly.
    fn skewed_samples() -> Vec<f64> {
        uniform(7, 5000)
            .into_iter()
            .map(|u| 1.0 + 10.0 * u.powi(3))
            .collect()
    }

    #[test]
    fn matches_two_pass() {
        let s = skewed_samples();
        let stats = one_pass(&s);
        assert_eq!(stats.count(), 5000);
        let mean = s.iter().sum::<f64>() / s.len() as f64;
        assert!(rel_close(stats.mean(), mean, 1e-12));
        assert_stats_close(stats.summary(), two_pass(&s), 1e-10);
    }

    #[test]
    fn sine() {
        // 37 whole periods, sampled so the discrete moments are exact.
        let n = 10_000;
        let s: Vec<f64> = (0..n)
            .map(|i| (2.0 * PI * 37.0 * i as f64 / n as f64).sin())
            .collect();
        let summary = one_pass(&s).summary();
        assert!(rel_close(summary.rms, 1.0 / SQRT_2, 1e-12));
        assert!(rel_close(summary.crest, SQRT_2, 1e-6));
        assert!(rel_close(summary.kurtosis, 1.5, 1e-12));
        assert!(rel_close(summary.p2p, 2.0, 1e-6));
    }

    #[test]
    fn offset_sine_keeps_its_shape() {
        // A micron-scale static offset with nanometre vibration: power sums
        // would lose every digit of the kurtosis here.
        let n = 10_000;
        let s: Vec<f64> = (0..n)
            .map(|i| 1e-5 + 1e-9 * (2.0 * PI * 37.0 * i as f64 / n as f64).sin())
            .collect();
        let stats = one_pass(&s);
        let summary = stats.summary();
        assert!(
            rel_close(summary.kurtosis, 1.5, 1e-6),
            "{}",
            summary.kurtosis
        );
        assert!(rel_close(stats.mean(), 1e-5, 1e-12));
        assert!(rel_close(summary.p2p, 2e-9, 1e-6));
        let rms = (1e-10 + 0.5e-18_f64).sqrt();
        assert!(rel_close(summary.rms, rms, 1e-12));
    }

    #[test]
    fn merge_equals_one_pass() {
        let s = skewed_samples();
        let whole = one_pass(&s);
        // Unequal halves, so the (na - nb) terms of the merge matter.
        let (left, right) = s.split_at(1234);
        let mut merged = one_pass(left);
        merged.merge(&one_pass(right));
        assert_eq!(merged.count(), whole.count());
        assert!(rel_close(merged.mean(), whole.mean(), 1e-12));
        assert_stats_close(merged.summary(), whole.summary(), 1e-10);

        // Empty on either side is the identity.
        let mut empty = RunningStats::new();
        empty.merge(&whole);
        empty.merge(&RunningStats::new());
        assert_stats_close(empty.summary(), whole.summary(), 0.0);
    }

    #[test]
    fn blocks_agree_with_one_pass_on_every_series() {
        // Three series of different scale and offset, with a length that
        // leaves a partial last block.
        let s = skewed_samples();
        let series: [Vec<f64>; 3] = [
            s.clone(),
            s.iter().map(|x| 1e-5 + 1e-9 * x).collect(),
            s.iter().map(|x| -3.0 * x).collect(),
        ];
        let mut blocks = BlockStats::<3>::new();
        for ((a, b), c) in series[0].iter().zip(&series[1]).zip(&series[2]) {
            blocks.push(&[*a, *b, *c]);
        }
        let summaries = blocks.summaries();
        for (k, values) in series.iter().enumerate() {
            assert_eq!(blocks.totals()[k].count(), s.len() as u64);
            assert_stats_close(summaries[k], two_pass(values), 1e-10);
            assert_stats_close(summaries[k], one_pass(values).summary(), 1e-10);
        }
        blocks.reset();
        assert_eq!(blocks.summaries(), [ChannelStats::default(); 3]);
    }

    #[test]
    fn degenerate_series_give_finite_zeros() {
        assert_eq!(RunningStats::new().summary(), ChannelStats::default());
        assert_eq!(RunningStats::new().mean(), 0.0);

        let constant = one_pass(&[2.5; 100]).summary();
        assert_eq!(constant.kurtosis, 0.0);
        assert_eq!(constant.p2p, 0.0);
        assert_eq!(constant.peak, 2.5);
        assert!(rel_close(constant.rms, 2.5, 1e-15));
        assert!(rel_close(constant.crest, 1.0, 1e-15));

        let zeros = one_pass(&[0.0; 100]).summary();
        assert_eq!(zeros, ChannelStats::default());

        let mut reused = one_pass(&skewed_samples());
        reused.reset();
        assert_eq!(reused.count(), 0);
        assert_eq!(reused.summary(), ChannelStats::default());
    }
}
