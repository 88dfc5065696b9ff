//! Time series and envelope spectra of chosen cases, for figures.
//!
//! A sweep table keeps statistics, not series, so a case is simulated again
//! here. The dynamics are deterministic: the re-run gives the table's
//! numbers, and the report says whether it did.

use crate::error::ReportError;
use crate::plot::{Line, Marker, Panel, PanelFigure, decimate};
use bearing_case::ResolvedCase;
use bearing_dynamics::{
    Channel, FaultFrequencies, Quantity, Sample, SampleSink, SimulationOptions, SimulationReport,
    Workspace, simulate,
};

/// The series a report draws: pedestal velocity and acceleration in x and
/// y, the seed paper's Figs. 2-5.
pub const SERIES: [(Channel, Quantity); 4] = [
    (Channel::PedestalX, Quantity::Velocity),
    (Channel::PedestalY, Quantity::Velocity),
    (Channel::PedestalX, Quantity::Acceleration),
    (Channel::PedestalY, Quantity::Acceleration),
];

/// One re-simulated case.
#[derive(Debug, Clone)]
pub struct CaseSeries {
    /// How the report names the case: its `case_id`, or the file name.
    pub label: String,
    /// A short description (`ball 0.8 mm`).
    pub description: String,
    pub time: Vec<f64>,
    /// The [`SERIES`], in that order, SI.
    pub values: [Vec<f64>; 4],
    /// Squared envelope spectrum of the resonator's acceleration, bin `k`
    /// at `k * bin_width_hz`.
    pub spectrum: Vec<f64>,
    pub bin_width_hz: f64,
    pub envelope_band_hz: (f64, f64),
    pub frequencies: FaultFrequencies,
    pub report: SimulationReport,
}

#[derive(Default)]
struct Recorder {
    time: Vec<f64>,
    values: [Vec<f64>; 4],
}

impl SampleSink for Recorder {
    fn record(&mut self, _index: usize, t: f64, sample: &Sample) {
        self.time.push(t);
        for (column, (channel, quantity)) in self.values.iter_mut().zip(SERIES) {
            column.push(sample.get(channel, quantity));
        }
    }
}

/// Simulates `case` and keeps what the figures need.
pub fn simulate_series(label: &str, case: &ResolvedCase) -> Result<CaseSeries, ReportError> {
    let mut workspace = Workspace::new();
    let mut recorder = Recorder::default();
    let report = simulate(
        &case.case,
        SimulationOptions::default(),
        &mut workspace,
        &mut recorder,
    )
    .map_err(|e| ReportError::Simulation {
        case: label.to_string(),
        message: e.to_string(),
    })?;
    let (spectrum, bin_width_hz) = workspace.envelope_spectrum();
    let labels = &case.labels;
    let description = match labels.defect_kind.as_str() {
        "none" => "healthy".to_string(),
        kind => format!(
            "{kind} defect, width {} mm",
            crate::format::plain(labels.size_mm)
        ),
    };
    Ok(CaseSeries {
        label: label.to_string(),
        description,
        time: recorder.time,
        values: recorder.values,
        spectrum: spectrum.to_vec(),
        bin_width_hz,
        envelope_band_hz: report.envelope_band,
        frequencies: report.frequencies,
        report,
    })
}

impl CaseSeries {
    /// Pedestal velocity and acceleration in x and y against time.
    pub fn time_figure(&self) -> PanelFigure {
        let panels = SERIES
            .iter()
            .zip(&self.values)
            .enumerate()
            .map(|(i, (&(channel, quantity), values))| {
                let (scale, unit) = crate::columns::display_unit(quantity);
                let scaled: Vec<f64> = values.iter().map(|v| v * scale).collect();
                let axis = channel.name().trim_start_matches("pedestal_");
                let mut panel = Panel::new(
                    format!("pedestal {} {axis}", quantity.name()),
                    "t (s)",
                    format!("{} ({unit})", quantity.name()),
                );
                panel.lines.push(Line {
                    label: String::new(),
                    points: decimate(&self.time, &scaled, 450),
                    color: i % 2,
                    secondary: false,
                    width: 1,
                });
                panel
            })
            .collect();
        PanelFigure {
            title: format!("{}: {}", self.label, self.description),
            grid: (2, 2),
            size: (900, 600),
            panels,
        }
    }

    /// The squared envelope spectrum with the fault frequencies marked.
    pub fn spectrum_figure(&self) -> PanelFigure {
        let f = &self.frequencies;
        let marks = [
            ("FTF", f.ftf),
            ("BPFO", f.bpfo),
            ("BPFI", f.bpfi),
            ("BSF", f.bsf),
            ("2xBSF", 2.0 * f.bsf),
        ];
        let top = marks.iter().map(|m| m.1).fold(0.0, f64::max);
        let x_max = (top * 1.6).max(100.0);
        let points: Vec<(f64, f64)> = self
            .spectrum
            .iter()
            .enumerate()
            .map(|(k, &a)| (k as f64 * self.bin_width_hz, a))
            .take_while(|p| p.0 <= x_max)
            // The lowest bins hold the envelope's mean, not a line.
            .filter(|p| p.0 >= 0.5 * f.ftf)
            .collect();
        let mut panel = Panel::new(
            format!(
                "resonator y acceleration, band {:.0}-{:.0} Hz",
                self.envelope_band_hz.0, self.envelope_band_hz.1
            ),
            "frequency (Hz)",
            "squared envelope (m²/s⁴)",
        );
        panel.x_range = Some((0.0, x_max));
        panel.lines.push(Line {
            label: String::new(),
            points,
            color: 7,
            secondary: false,
            width: 1,
        });
        panel.markers = marks
            .iter()
            .enumerate()
            .map(|(i, (name, x))| Marker {
                x: *x,
                label: format!("{name} {x:.1} Hz"),
                color: [0, 1, 2, 3, 4][i],
            })
            .collect();
        PanelFigure {
            title: format!(
                "{}: {}, squared envelope spectrum",
                self.label, self.description
            ),
            grid: (1, 1),
            size: (900, 500),
            panels: vec![panel],
        }
    }
}
