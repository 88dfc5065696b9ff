//! The five statistics of a recorded series, and a statistic of one series
//! as a table column.

use bearing_case::units::{self, Unit};
use bearing_dynamics::{Channel, ChannelStats, Quantity, SimulationReport};

/// A statistic of a series (docs/model.md section 6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Stat {
    /// `max |s|`.
    Peak,
    /// `sqrt(mean(s^2))`.
    Rms,
    /// `max s - min s`.
    P2p,
    /// `peak / rms`.
    Crest,
    /// `mean((s - mean)^4) / var^2`.
    Kurtosis,
}

impl Stat {
    pub const ALL: [Stat; 5] = [
        Stat::Peak,
        Stat::Rms,
        Stat::P2p,
        Stat::Crest,
        Stat::Kurtosis,
    ];

    /// As in column names.
    pub fn name(self) -> &'static str {
        match self {
            Stat::Peak => "peak",
            Stat::Rms => "rms",
            Stat::P2p => "p2p",
            Stat::Crest => "crest",
            Stat::Kurtosis => "kurtosis",
        }
    }

    /// The statistic of a name; `None` for any other name.
    pub fn from_name(name: &str) -> Option<Stat> {
        Stat::ALL.into_iter().find(|s| s.name() == name)
    }

    /// Whether the statistic is in its series' unit (peak, rms,
    /// peak-to-peak); crest factor and kurtosis are dimensionless.
    pub fn has_unit(self) -> bool {
        matches!(self, Stat::Peak | Stat::Rms | Stat::P2p)
    }

    pub fn of(self, stats: &ChannelStats) -> f64 {
        match self {
            Stat::Peak => stats.peak,
            Stat::Rms => stats.rms,
            Stat::P2p => stats.p2p,
            Stat::Crest => stats.crest,
            Stat::Kurtosis => stats.kurtosis,
        }
    }
}

/// The SI unit of a quantity's series.
pub fn quantity_unit(quantity: Quantity) -> Unit {
    match quantity {
        Quantity::Displacement => units::M,
        Quantity::Velocity => units::M_PER_S,
        Quantity::Acceleration => units::M_PER_S2,
    }
}

/// One statistic of one series: a column of the table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Statistic {
    pub channel: Channel,
    pub quantity: Quantity,
    pub stat: Stat,
}

impl Statistic {
    pub fn new(channel: Channel, quantity: Quantity, stat: Stat) -> Self {
        Self {
            channel,
            quantity,
            stat,
        }
    }

    /// Every statistic, in table order: channel-major, then quantity, then
    /// statistic.
    pub fn all() -> impl Iterator<Item = Statistic> {
        Channel::ALL.into_iter().flat_map(|channel| {
            Quantity::ALL.into_iter().flat_map(move |quantity| {
                Stat::ALL
                    .into_iter()
                    .map(move |stat| Statistic::new(channel, quantity, stat))
            })
        })
    }

    /// The series' unit, or `1` for crest factor and kurtosis.
    pub fn unit(self) -> Unit {
        if self.stat.has_unit() {
            quantity_unit(self.quantity)
        } else {
            units::ONE
        }
    }

    /// The name without its unit: `pedestal_y_acceleration_rms`, for names
    /// built on it (`pedestal_y_acceleration_rms_ratio`).
    pub fn stem(self) -> String {
        format!(
            "{}_{}_{}",
            self.channel.name(),
            self.quantity.name(),
            self.stat.name()
        )
    }

    /// The column name: the stem with its unit's suffix,
    /// `pedestal_y_acceleration_rms_m_per_s2`; crest factor and kurtosis
    /// have none (`pedestal_y_acceleration_kurtosis`).
    pub fn column(self) -> String {
        self.unit().name(&self.stem())
    }

    /// The statistic whose column is `name`; `None` for any other name.
    pub fn parse(name: &str) -> Option<Statistic> {
        Statistic::all().find(|s| s.column() == name)
    }

    pub fn value(self, report: &SimulationReport) -> f64 {
        self.stat
            .of(report.channels.get(self.channel, self.quantity))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_carry_the_unit_of_the_series_or_none() {
        let rms = Statistic::new(Channel::PedestalY, Quantity::Acceleration, Stat::Rms);
        assert_eq!(rms.column(), "pedestal_y_acceleration_rms_m_per_s2");
        assert_eq!(rms.stem(), "pedestal_y_acceleration_rms");
        assert_eq!(rms.unit().symbol, "m/s^2");
        let peak = Statistic::new(Channel::PedestalY, Quantity::Velocity, Stat::Peak);
        assert_eq!(peak.column(), "pedestal_y_velocity_peak_m_per_s");
        let p2p = Statistic::new(Channel::ShaftX, Quantity::Displacement, Stat::P2p);
        assert_eq!(p2p.column(), "shaft_x_displacement_p2p_m");
        let crest = Statistic::new(Channel::PedestalY, Quantity::Acceleration, Stat::Crest);
        assert_eq!(crest.column(), "pedestal_y_acceleration_crest");
        assert_eq!(crest.unit().symbol, "1");
        for s in Statistic::all() {
            assert_eq!(Statistic::parse(&s.column()), Some(s));
        }
        assert_eq!(Statistic::all().count(), 6 * 3 * 5);
        assert_eq!(Statistic::parse("pedestal_y_acceleration_rms"), None);
        assert_eq!(Stat::from_name("kurtosis"), Some(Stat::Kurtosis));
        assert_eq!(Stat::from_name("kurtosys"), None);
    }
}
