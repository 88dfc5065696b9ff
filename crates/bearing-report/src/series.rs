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
    /// A short description (`ball defect, width 0.8 mm`).
    pub description: String,
    /// `none`, `outer`, `inner`, `ball` or `multiple`.
    pub defect_kind: String,
    pub speed_rpm: f64,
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
        defect_kind: labels.defect_kind.clone(),
        speed_rpm: labels.speed_rpm,
        time: recorder.time,
        values: recorder.values,
        spectrum: spectrum.to_vec(),
        bin_width_hz,
        envelope_band_hz: report.envelope_band,
        frequencies: report.frequencies,
        report,
    })
}

/// Harmonics of the defect's own line marked on a spectrum, and zoom
/// windows, in periods of that line.
const HARMONICS: usize = 3;
const ZOOM_PERIODS: f64 = 4.0;

impl CaseSeries {
    /// How figures name the case: what it is, not its hash.
    fn title(&self) -> String {
        format!(
            "{}, {} rpm",
            self.description,
            crate::format::plain(self.speed_rpm)
        )
    }

    /// The line a defect of this kind repeats at: BPFO, BPFI, or 2xBSF (a
    /// ball defect strikes both races once per spin); `None` when healthy
    /// or when several defects are present.
    fn defect_line(&self) -> Option<(&'static str, f64)> {
        let f = &self.frequencies;
        match self.defect_kind.as_str() {
            "outer" => Some(("BPFO", f.bpfo)),
            "inner" => Some(("BPFI", f.bpfi)),
            "ball" => Some(("2xBSF", 2.0 * f.bsf)),
            _ => None,
        }
    }

    /// The samples of `time` in a window of [`ZOOM_PERIODS`] periods of
    /// the defect's line (of the BPFO when there is none) around the
    /// largest acceleration, inside the record.
    fn zoom_window(&self) -> (f64, f64) {
        let (Some(&first), Some(&last)) = (self.time.first(), self.time.last()) else {
            return (0.0, 1.0);
        };
        let frequency = self.defect_line().map_or(self.frequencies.bpfo, |l| l.1);
        let width = (ZOOM_PERIODS / frequency).min(last - first);
        let acceleration = &self.values[3];
        let at = acceleration
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .map_or(first, |(i, _)| self.time[i]);
        let start = (at - width / 2.0).clamp(first, (last - width).max(first));
        (start, start + width)
    }

    /// Pedestal velocity and acceleration in x and y: the whole record on
    /// the left, a few impacts around the largest on the right.
    pub fn time_figure(&self) -> PanelFigure {
        let (from, to) = self.zoom_window();
        let mut panels = Vec::new();
        for (i, (&(channel, quantity), values)) in SERIES.iter().zip(&self.values).enumerate() {
            let (scale, unit) = crate::columns::display_unit(quantity);
            let scaled: Vec<f64> = values.iter().map(|v| v * scale).collect();
            let axis = channel.name().trim_start_matches("pedestal_");
            let name = quantity.name();
            let y_label = format!("{name} ({unit})");
            let mut whole = Panel::new(format!("pedestal {name} {axis}"), "t (s)", &y_label);
            whole.lines.push(Line {
                label: String::new(),
                points: decimate(&self.time, &scaled, 450),
                color: i % 2,
                secondary: false,
                width: 1,
            });
            let inside: Vec<usize> = (0..self.time.len())
                .filter(|&k| self.time[k] >= from && self.time[k] <= to)
                .collect();
            let (t, v): (Vec<f64>, Vec<f64>) =
                inside.iter().map(|&k| (self.time[k], scaled[k])).unzip();
            let mut zoom = Panel::new(
                format!("pedestal {name} {axis}, {ZOOM_PERIODS} defect periods"),
                "t (s)",
                &y_label,
            );
            zoom.x_range = Some((from, to));
            zoom.lines.push(Line {
                label: String::new(),
                points: decimate(&t, &v, 450),
                color: i % 2,
                secondary: false,
                width: 1,
            });
            panels.push(whole);
            panels.push(zoom);
        }
        PanelFigure {
            title: self.title(),
            grid: (4, 2),
            size: (1000, 1000),
            panels,
        }
    }

    /// The fault frequencies as markers: each line once, labelled; the
    /// defect's own line also at its first harmonics and, for an inner-race
    /// or a ball defect, with the sidebands of its turning through the load
    /// zone (at f_s, at FTF), dashed.
    fn markers(&self) -> Vec<Marker> {
        let f = &self.frequencies;
        let lines = [
            ("FTF", f.ftf),
            ("BPFO", f.bpfo),
            ("BPFI", f.bpfi),
            ("BSF", f.bsf),
            ("2xBSF", 2.0 * f.bsf),
        ];
        let mut markers: Vec<Marker> = lines
            .iter()
            .enumerate()
            .map(|(color, (name, x))| Marker {
                x: *x,
                label: format!("{name} {x:.1} Hz"),
                color,
                dashed: false,
            })
            .collect();
        let Some((name, line)) = self.defect_line() else {
            return markers;
        };
        let color = lines.iter().position(|l| l.0 == name).unwrap_or(0);
        for k in 1..=HARMONICS {
            let x = k as f64 * line;
            if k > 1 {
                let label = match name {
                    "2xBSF" => format!("{}xBSF", 2 * k),
                    _ => format!("{k}x{name}"),
                };
                markers.push(Marker {
                    x,
                    label,
                    color,
                    dashed: true,
                });
            }
            // An inner-race defect turns with the shaft, a ball defect with
            // the cage, through the load zone: sidebands at f_s or FTF.
            let sideband = match self.defect_kind.as_str() {
                "inner" => Some(("fs", f.shaft)),
                "ball" => Some(("FTF", f.ftf)),
                _ => None,
            };
            if let Some((by, offset)) = sideband {
                for (sign, side) in [(-1.0, '-'), (1.0, '+')] {
                    markers.push(Marker {
                        x: x + sign * offset,
                        label: if k == 1 {
                            format!("{name}{side}{by}")
                        } else {
                            String::new()
                        },
                        color: 5,
                        dashed: true,
                    });
                }
            }
        }
        markers
    }

    /// The squared envelope spectrum with the fault frequencies marked.
    pub fn spectrum_figure(&self) -> PanelFigure {
        let f = &self.frequencies;
        let markers = self.markers();
        let top = markers.iter().map(|m| m.x).fold(0.0, f64::max);
        let x_max = (top * 1.15).max(2.0 * f.bpfi).max(100.0);
        let points: Vec<(f64, f64)> = self
            .spectrum
            .iter()
            .enumerate()
            .map(|(k, &a)| (k as f64 * self.bin_width_hz, a))
            .take_while(|p| p.0 <= x_max)
            // The lowest bins hold the envelope's mean, not a line.
            .filter(|p| p.0 >= 0.5 * f.ftf)
            .collect();
        // The squared envelope of an acceleration at round-off is round-off
        // squared: say so rather than let its noise pass for lines.
        let floor = crate::columns::floor(Quantity::Acceleration).powi(2);
        let at_round_off = points.iter().all(|p| p.1.abs() < floor);
        let mut panel = Panel::new(
            format!(
                "resonator y acceleration, band {:.0}-{:.0} Hz (case {}){}",
                self.envelope_band_hz.0,
                self.envelope_band_hz.1,
                self.label,
                if at_round_off {
                    ": at round-off, no line"
                } else {
                    ""
                }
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
        panel.markers = markers;
        PanelFigure {
            title: format!("{}: squared envelope spectrum", self.title()),
            grid: (1, 1),
            size: (900, 500),
            panels: vec![panel],
        }
    }
}
