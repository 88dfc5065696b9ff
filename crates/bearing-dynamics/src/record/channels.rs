//! The recorded series: six body coordinates (the model's first six state
//! components, in state order) times three quantities, one [`Sample`] of
//! all eighteen per sample time, pushed to the caller's [`SampleSink`] as
//! it is produced, so a sweep never holds a time series it does not want.

use crate::supports::DOF;
use serde::{Deserialize, Serialize};

/// A recorded body coordinate; the order is the model's state order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Channel {
    ShaftX,
    ShaftY,
    ShaftZ,
    PedestalX,
    PedestalY,
    ResonatorY,
}

impl Channel {
    pub const ALL: [Channel; DOF] = [
        Channel::ShaftX,
        Channel::ShaftY,
        Channel::ShaftZ,
        Channel::PedestalX,
        Channel::PedestalY,
        Channel::ResonatorY,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Channel::ShaftX => "shaft_x",
            Channel::ShaftY => "shaft_y",
            Channel::ShaftZ => "shaft_z",
            Channel::PedestalX => "pedestal_x",
            Channel::PedestalY => "pedestal_y",
            Channel::ResonatorY => "resonator_y",
        }
    }

    pub fn from_name(name: &str) -> Option<Channel> {
        Channel::ALL.into_iter().find(|c| c.name() == name)
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// What is recorded of a channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Quantity {
    /// Deviation from the static equilibrium (m).
    Displacement,
    /// m/s
    Velocity,
    /// m/s^2, from the equations of motion.
    Acceleration,
}

impl Quantity {
    pub const ALL: [Quantity; 3] = [
        Quantity::Displacement,
        Quantity::Velocity,
        Quantity::Acceleration,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Quantity::Displacement => "displacement",
            Quantity::Velocity => "velocity",
            Quantity::Acceleration => "acceleration",
        }
    }

    /// SI unit, for column names and plots.
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::Displacement => "m",
            Quantity::Velocity => "m_per_s",
            Quantity::Acceleration => "m_per_s2",
        }
    }

    pub fn from_name(name: &str) -> Option<Quantity> {
        Quantity::ALL.into_iter().find(|q| q.name() == name)
    }
}

/// Number of recorded series: every channel times every quantity.
pub const SERIES_COUNT: usize = DOF * 3;

pub(crate) fn series_index(channel: Channel, quantity: Quantity) -> usize {
    channel.index() * 3 + quantity as usize
}

/// One sample of every recorded series.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(transparent)]
pub struct Sample {
    pub values: [f64; SERIES_COUNT],
}

impl Sample {
    /// A row of values seen as a sample, in place.
    pub(crate) fn in_place(values: &mut [f64; SERIES_COUNT]) -> &mut Sample {
        // SAFETY: `Sample` is `repr(transparent)` over the array.
        unsafe { &mut *(values as *mut [f64; SERIES_COUNT]).cast::<Sample>() }
    }

    pub fn get(&self, channel: Channel, quantity: Quantity) -> f64 {
        self.values[series_index(channel, quantity)]
    }
}

/// Receives the recorded samples in time order.
pub trait SampleSink {
    /// Sample `index` at time `t` (s).
    fn record(&mut self, index: usize, t: f64, sample: &Sample);
}

/// A sink that keeps nothing.
pub struct NoSink;

impl SampleSink for NoSink {
    fn record(&mut self, _index: usize, _t: f64, _sample: &Sample) {}
}
