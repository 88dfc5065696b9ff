//! Comparing two reports the way docs/model.md section 6 does: values under a
//! quantity's floor count as zero, and the convergence rule looks at the
//! pedestal's peaks and rms.

use super::channels::{Channel, Quantity};
use super::report::SimulationReport;

/// Floors of docs/model.md section 6: a value under its quantity's floor counts
/// as zero in comparisons (m, m/s, m/s^2).
pub fn comparison_floor(quantity: Quantity) -> f64 {
    match quantity {
        Quantity::Displacement => 1e-12,
        Quantity::Velocity => 1e-9,
        Quantity::Acceleration => 1e-6,
    }
}

/// Which pedestal statistics [`pedestal_deviation`] compares.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PedestalStatistics {
    /// Peak and rms: docs/model.md's convergence rule.
    PeakAndRms,
    /// Peak, rms, peak-to-peak, crest factor and kurtosis.
    All,
}

/// The largest relative difference of a pedestal statistic (`x_p`, `y_p`;
/// displacement, velocity, acceleration) of `a` from `b`, and a description
/// of it. Series whose rms is under the floor in both runs are left out, and
/// so is a peak or peak-to-peak under the floor in both: docs/model.md counts
/// those as zero.
pub fn pedestal_deviation(
    a: &SimulationReport,
    b: &SimulationReport,
    statistics: PedestalStatistics,
) -> (f64, String) {
    let mut worst = (0.0, String::new());
    for channel in [Channel::PedestalX, Channel::PedestalY] {
        for quantity in Quantity::ALL {
            let floor = comparison_floor(quantity);
            let (sa, sb) = (
                a.channels.get(channel, quantity),
                b.channels.get(channel, quantity),
            );
            if sa.rms < floor && sb.rms < floor {
                continue;
            }
            let mut compared = vec![
                ("peak", sa.peak, sb.peak, true),
                ("rms", sa.rms, sb.rms, true),
            ];
            if statistics == PedestalStatistics::All {
                compared.extend([
                    ("p2p", sa.p2p, sb.p2p, true),
                    ("crest", sa.crest, sb.crest, false),
                    ("kurtosis", sa.kurtosis, sb.kurtosis, false),
                ]);
            }
            for (name, va, vb, dimensional) in compared {
                if dimensional && va.abs() < floor && vb.abs() < floor {
                    continue;
                }
                let change = (va - vb).abs() / vb.abs();
                if change > worst.0 || change.is_nan() {
                    worst = (
                        change,
                        format!(
                            "{} {} {name}: {va:.6e} vs {vb:.6e}",
                            channel.name(),
                            quantity.name()
                        ),
                    );
                }
            }
        }
    }
    worst
}
