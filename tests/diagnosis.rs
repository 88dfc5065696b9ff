//! Reading simulated records as measured ones (issue 28,
//! `bearing_dynamics::signal::diagnosis`): from the pedestal's vertical
//! acceleration under an accelerometer floor alone, the kurtogram's band,
//! then each defect's line and the slip that moved it.

use bearing_dynamics::signal::EnvelopeAnalyzer;
use bearing_dynamics::signal::diagnosis::{
    FaultLine, find_line, kurtogram, most_impulsive, slip_of,
};
use bearing_dynamics::{
    Case, Channel, DefectLocation, FaultFrequencies, MeasurementNoise, NoiseLevel, Quantity, Slip,
};
use bearing_tests::run_keeping;

/// The 6205 rig with `location`'s pit, a cage slipping by `slip`, one
/// second at 50 kHz under the 0.5 m/s^2 floor of `sweeps/dataset-6205.toml`.
fn slipping_case(location: DefectLocation, slip: f64) -> Case {
    let mut case = Case::cwru_6205_outer();
    case.defects[0].location = location;
    case.recording.record_time = 1.0;
    case.slip = Some(Slip {
        mean: slip,
        cage_std: 0.0,
        correlation_time: 0.01,
        ball_jitter: 0.0,
        seed: 0,
    });
    case.noise = Some(MeasurementNoise {
        level: NoiseLevel::Floor {
            displacement: 0.0,
            velocity: 0.0,
            acceleration: 0.5,
        },
        seed: 1,
    });
    case
}

/// The slip found from `line` in the envelope of the kurtogram's band of
/// `case`'s pedestal acceleration, and that band.
fn found_slip(case: &Case, line: FaultLine) -> (f64, (f64, f64)) {
    let (_, samples) = run_keeping(case);
    let signal: Vec<f64> = samples
        .iter()
        .map(|s| s.get(Channel::PedestalY, Quantity::Acceleration))
        .collect();
    let rate = case.recording.sample_rate;
    let mut analyzer = EnvelopeAnalyzer::new(signal.len(), rate);
    let kinematic = FaultFrequencies::new(&case.geometry, case.operating.shaft_speed);
    // Bands wide enough for the sidebands of BPFI: three times it.
    let bands = kurtogram(&mut analyzer, &signal, 6, 3.0 * kinematic.bpfi);
    let best = most_impulsive(&bands).expect("bands");
    let band = (best.low_hz, best.high_hz);
    let width = analyzer.bin_width_hz();
    let spectrum = analyzer.squared_envelope_spectrum(&signal, band).to_vec();
    let found = find_line(&spectrum, width, line.of(&kinematic), 0.05, 5);
    (slip_of(line, &kinematic, found.found_hz), band)
}

#[test]
fn an_outer_and_an_inner_pit_give_their_slip_within_0_2_percent() {
    for (location, line) in [
        (
            DefectLocation::Outer {
                angle: -std::f64::consts::FRAC_PI_2,
            },
            FaultLine::Bpfo,
        ),
        (
            DefectLocation::Inner {
                angle: -std::f64::consts::FRAC_PI_2,
            },
            FaultLine::Bpfi,
        ),
    ] {
        // Two slips at the 0.5 mm pit, and two more sizes at 1 %.
        for (slip, width_mm) in [(0.01, 0.5), (0.025, 0.5), (0.01, 0.25), (0.01, 0.9)] {
            let mut case = slipping_case(location, slip);
            case.defects[0].width = 1e-3 * width_mm;
            let (found, band) = found_slip(&case, line);
            println!(
                "{} {width_mm} mm: slip {slip} found {found:.5} in the band {:.0}-{:.0} Hz",
                location.kind_name(),
                band.0,
                band.1
            );
            assert!(
                (found - slip).abs() <= 0.002,
                "{} {width_mm} mm: slip {slip}, found {found}",
                location.kind_name()
            );
        }
    }
}

/// A ball pit at two sizes: slip moves the cage, not the ball's spin, so
/// the envelope's 2 x BSF line (the pit strikes both raceways once a spin)
/// stays within a bin of its kinematic frequency and stands over the
/// median.
#[test]
fn a_ball_pit_gives_its_two_bsf_line_at_two_sizes() {
    for width_mm in [0.3, 0.7] {
        let mut case = slipping_case(
            DefectLocation::Ball {
                ball: 0,
                spin_phase: 0.0,
            },
            0.01,
        );
        case.defects[0].width = 1e-3 * width_mm;
        let (_, samples) = run_keeping(&case);
        let signal: Vec<f64> = samples
            .iter()
            .map(|s| s.get(Channel::PedestalY, Quantity::Acceleration))
            .collect();
        let rate = case.recording.sample_rate;
        let kinematic = FaultFrequencies::new(&case.geometry, case.operating.shaft_speed);
        let analysis =
            bearing_dynamics::signal::diagnosis::analyze(&signal, rate, &kinematic, None, None);
        let (_, line, over_median) = analysis
            .lines
            .iter()
            .find(|l| l.0 == "bsf2")
            .expect("the 2 x BSF line");
        println!(
            "ball {width_mm} mm: 2 x BSF {:.3} Hz found at {:.3} Hz, {over_median:.1}x the median",
            line.kinematic_hz, line.found_hz
        );
        assert!(
            (line.found_hz - line.kinematic_hz).abs() <= analysis.bin_width_hz,
            "ball {width_mm} mm: {line:?}"
        );
        assert!(*over_median > 3.0, "ball {width_mm} mm: {over_median}");
    }
}
