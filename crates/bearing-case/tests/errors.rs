//! Bad cases: each is rejected with the user's field name and its line.

use crate::util::shipped_case;
use bearing_case::{FieldError, parse_case_toml, resolve_case_table, resolve_case_value};

fn cwru() -> String {
    std::fs::read_to_string(shipped_case("cwru-6205-outer.toml")).unwrap()
}

fn paper() -> String {
    std::fs::read_to_string(shipped_case("paper-6307-ball.toml")).unwrap()
}

/// 1-based line of the only line of `text` that starts with `start`.
fn line_starting(text: &str, start: &str) -> usize {
    let lines: Vec<usize> = text
        .lines()
        .enumerate()
        .filter(|(_, l)| l.starts_with(start))
        .map(|(i, _)| i + 1)
        .collect();
    assert_eq!(lines.len(), 1, "`{start}` is not on exactly one line");
    lines[0]
}

/// `text` with the line starting `key` replaced by `line`; the error must
/// name `field` at that line.
fn rejected(text: &str, key: &str, line: &str, field: &str) -> FieldError {
    let at = line_starting(text, key);
    let bad: String = text
        .lines()
        .enumerate()
        .map(|(i, l)| if i + 1 == at { line } else { l })
        .collect::<Vec<_>>()
        .join("\n");
    let e = parse_case_toml(&bad).expect_err(&format!("`{line}` was accepted"));
    assert_eq!(e.field, field, "{e}");
    assert_eq!(e.line, Some(at), "{e}");
    e
}

#[test]
fn unknown_field() {
    let e = rejected(
        &cwru(),
        "ball_diameter_mm",
        "ball_diameter = 7.94",
        "bearing.ball_diameter",
    );
    assert!(e.message.contains("unknown field `ball_diameter`"), "{e}");
    assert!(e.message.contains("ball_diameter_mm"), "{e}");
    rejected(&cwru(), "profile", "shape = \"pivot\"", "defects[0].shape");
    rejected(&cwru(), "model", "modle = \"rigid-ring-6dof\"", "modle");
}

#[test]
fn wrong_type() {
    let e = rejected(
        &cwru(),
        "speed_rpm",
        "speed_rpm = \"fast\"",
        "operating.speed_rpm",
    );
    assert!(e.message.contains("expected a number"), "{e}");
    rejected(
        &cwru(),
        "ball_count",
        "ball_count = 9.5",
        "bearing.ball_count",
    );
    rejected(
        &cwru(),
        "ball_count",
        "ball_count = -9",
        "bearing.ball_count",
    );
}

#[test]
fn negative_load() {
    let e = rejected(
        &cwru(),
        "radial_load_n",
        "radial_load_n = -500",
        "operating.radial_load_n",
    );
    assert_eq!(e.message, "a load must be zero or positive, got -500 N");
    let at = line_starting(&cwru(), "radial_load_n");
    assert_eq!(
        e.to_string(),
        format!("line {at}: operating.radial_load_n: a load must be zero or positive, got -500 N")
    );
    rejected(
        &paper(),
        "axial_load_n",
        "axial_load_n = -1",
        "operating.axial_load_n",
    );
}

#[test]
fn negative_speed_and_bad_support() {
    let e = rejected(
        &cwru(),
        "speed_rpm",
        "speed_rpm = -1797",
        "operating.speed_rpm",
    );
    assert!(e.message.contains("-1797 rpm"), "{e}");
    let e = rejected(
        &cwru(),
        "pedestal_mass_kg",
        "pedestal_mass_kg = 0",
        "support.pedestal_mass_kg",
    );
    assert_eq!(e.message, "must be positive, got 0 kg");
    let e = rejected(
        &cwru(),
        "shaft_damping_ns_per_m",
        "shaft_damping_ns_per_m = -1",
        "support.shaft_damping_ns_per_m",
    );
    assert!(e.message.contains("N s/m"), "{e}");
    rejected(
        &cwru(),
        "pedestal_stiffness_n_per_m",
        "pedestal_stiffness_n_per_m = 0",
        "support.pedestal_stiffness_n_per_m",
    );
    rejected(
        &cwru(),
        "shaft_mass_kg",
        "shaft_mass_kg = nan",
        "support.shaft_mass_kg",
    );
}

#[test]
fn zero_or_too_few_balls() {
    let e = rejected(
        &cwru(),
        "ball_count",
        "ball_count = 0",
        "bearing.ball_count",
    );
    assert!(e.message.contains("at least 3 balls, got 0"), "{e}");
    rejected(
        &cwru(),
        "ball_count",
        "ball_count = 2",
        "bearing.ball_count",
    );
    // 20 balls of 7.94 mm do not fit on a 39.04 mm pitch circle.
    let e = rejected(
        &cwru(),
        "ball_count",
        "ball_count = 20",
        "bearing.ball_count",
    );
    assert!(e.message.contains("do not fit"), "{e}");
}

#[test]
fn bad_diameters() {
    rejected(
        &cwru(),
        "ball_diameter_mm",
        "ball_diameter_mm = 0",
        "bearing.ball_diameter_mm",
    );
    let e = rejected(
        &cwru(),
        "pitch_diameter_mm",
        "pitch_diameter_mm = 7.94",
        "bearing.pitch_diameter_mm",
    );
    assert!(
        e.message
            .contains("must exceed the ball diameter (7.94 mm)"),
        "{e}"
    );
}

#[test]
fn defect_wider_than_the_gap_between_two_balls() {
    // 2 pi R_o / Z = 2 pi 23.49 mm / 9 = 16.40 mm.
    let e = rejected(
        &cwru(),
        "width_mm",
        "width_mm = 16.5",
        "defects[0].width_mm",
    );
    assert!(e.message.contains("16.3991 mm"), "{e}");
    assert!(
        e.message
            .contains("gap between two balls on the outer raceway"),
        "{e}"
    );
    // A ball defect: pi D / 2 = 21.2 mm; given as a radius, the radius is named.
    let e = rejected(
        &paper(),
        "radius_mm",
        "radius_mm = 11",
        "defects[0].radius_mm",
    );
    assert!(e.message.contains("ball"), "{e}");
}

#[test]
fn bad_defect_fields() {
    let e = rejected(
        &cwru(),
        "width_mm",
        "width_mm = -0.5",
        "defects[0].width_mm",
    );
    let at = line_starting(&cwru(), "width_mm");
    assert_eq!(
        e.to_string(),
        format!("line {at}: defects[0].width_mm: must be positive, got -0.5 mm")
    );
    rejected(&cwru(), "depth_mm", "depth_mm = 0", "defects[0].depth_mm");
    let e = rejected(&paper(), "ball =", "ball = 8", "defects[0].ball");
    assert!(e.message.contains("balls 0 to 7"), "{e}");
    // A field the kind does not use.
    let e = rejected(&cwru(), "profile", "ball = 1", "defects[0].ball");
    assert!(e.message.contains("not used by an outer defect"), "{e}");
    rejected(
        &paper(),
        "profile",
        "angle_deg = 10",
        "defects[0].angle_deg",
    );
    let e = rejected(&cwru(), "kind", "kind = \"cage\"", "defects[0].kind");
    assert!(e.message.contains("`outer`"), "{e}");
    rejected(
        &cwru(),
        "profile",
        "profile = \"square\"",
        "defects[0].profile",
    );
}

#[test]
fn both_width_and_radius() {
    let e = rejected(
        &cwru(),
        "profile",
        "radius_mm = 0.25",
        "defects[0].radius_mm",
    );
    assert!(e.message.contains("not both"), "{e}");
}

#[test]
fn neither_width_nor_radius_points_at_the_defect() {
    let text = cwru();
    let header = line_starting(&text, "[[defects]]");
    let bad = text.replace("width_mm = 0.5", "");
    let e = parse_case_toml(&bad).unwrap_err();
    assert_eq!(e.field, "defects[0].width_mm");
    assert_eq!(e.line, Some(header));
    // A missing `kind` is serde's error; it points at the same header.
    let bad = text.replace("kind = \"outer\"", "");
    let e = parse_case_toml(&bad).unwrap_err();
    assert_eq!(e.field, "defects[0].kind");
    assert_eq!(e.line, Some(header));
}

#[test]
fn clearance_making_contact_impossible() {
    // A0 = (0.52 + 0.52 - 1) 7.94 mm = 317.6 um.
    let e = rejected(
        &cwru(),
        "clearance_um",
        "clearance_um = 700",
        "bearing.clearance_um",
    );
    assert!(e.message.contains("makes contact impossible"), "{e}");
    assert!(e.message.contains("317.6"), "{e}");
    rejected(
        &cwru(),
        "clearance_um",
        "clearance_um = -700",
        "bearing.clearance_um",
    );
}

#[test]
fn unknown_bearing_lists_the_known_ones() {
    let e = rejected(&cwru(), "name", "name = \"6999\"", "bearing.name");
    for known in bearing_dynamics::catalogue::names() {
        assert!(e.message.contains(known), "{known} not listed: {e}");
    }
}

#[test]
fn unknown_model() {
    let e = rejected(&cwru(), "model", "model = \"finite-element\"", "model");
    assert!(e.message.contains("rigid-ring-6dof"), "{e}");
}

#[test]
fn missing_required_fields() {
    let e = parse_case_toml("[operating]\nradial_load_n = 1\n[bearing]\nname = \"6205\"\n")
        .unwrap_err();
    assert_eq!(e.field, "operating.speed_rpm");
    assert_eq!(e.line, Some(1));
    let e = parse_case_toml("[operating]\nspeed_rpm = 1\nradial_load_n = 1\n").unwrap_err();
    assert_eq!(e.field, "bearing.ball_count");
    assert_eq!(e.line, None);
    assert!(e.message.contains("6205"), "{e}");
}

#[test]
fn rules_left_to_the_core_are_mapped_to_user_fields() {
    // Fewer than 16 samples: Case::validate's rule.
    let e = rejected(
        &cwru(),
        "record_s",
        "record_s = 0.0001",
        "simulation.record_s",
    );
    assert!(e.message.contains("at least 16"), "{e}");
    // An empty envelope band.
    let text = cwru() + "\n[envelope]\nband_low_hz = 5000\nband_high_hz = 4000\n";
    let e = parse_case_toml(&text).unwrap_err();
    assert_eq!(e.field, "envelope.band_high_hz");
    assert_eq!(e.line, Some(line_starting(&text, "band_high_hz")));
    let text = cwru() + "\n[solver]\nrelative_tolerance = 2\n";
    let e = parse_case_toml(&text).unwrap_err();
    assert_eq!(e.field, "solver.relative_tolerance");
}

#[test]
fn syntax_error_has_its_line() {
    let e = parse_case_toml("[operating]\nspeed_rpm = = 3\n").unwrap_err();
    assert_eq!(e.line, Some(2));
    assert!(e.message.starts_with("not valid TOML"), "{e}");
}

#[test]
fn a_value_case_names_the_field_without_a_line() {
    let mut value: toml::Value = toml::from_str(&cwru()).unwrap();
    value["defects"][0]["width_mm"] = toml::Value::Float(-0.5);
    let e = resolve_case_value(&value).unwrap_err();
    assert_eq!(e.field, "defects[0].width_mm");
    assert_eq!(e.line, None);
    assert_eq!(
        e.to_string(),
        "defects[0].width_mm: must be positive, got -0.5 mm"
    );

    let mut value: toml::Value = toml::from_str(&cwru()).unwrap();
    value["operating"]
        .as_table_mut()
        .unwrap()
        .insert("speed_hz".into(), toml::Value::Float(30.0));
    let e = resolve_case_value(&value).unwrap_err();
    assert_eq!(e.field, "operating.speed_hz");
    assert_eq!(e.line, None);

    let mut value: toml::Value = toml::from_str(&cwru()).unwrap();
    value["operating"]["speed_rpm"] = toml::Value::String("fast".into());
    let e = resolve_case_value(&value).unwrap_err();
    assert_eq!(e.field, "operating.speed_rpm");
}

/// The shipped 6205 case with a `[noise]` table of `lines` at its end.
fn with_noise_table(lines: &str) -> String {
    format!("{}\n[noise]\n{lines}\n", cwru())
}

#[test]
fn noise_levels_are_one_kind_finite_and_not_negative() {
    let text = with_noise_table("snr_db = 10.0\nseed = 2");
    let e = rejected(&text, "snr_db", "snr_db = nan", "noise.snr_db");
    assert!(e.message.contains("finite"), "{e}");
    let e = rejected(
        &with_noise_table("acceleration_rms_m_per_s2 = 0.5"),
        "acceleration_rms_m_per_s2",
        "acceleration_rms_m_per_s2 = -0.5",
        "noise.acceleration_rms_m_per_s2",
    );
    assert!(e.message.contains("got -0.5 m/s^2"), "{e}");
    let e = rejected(
        &with_noise_table("snr_db = 10.0\nvelocity_rms_m_per_s = 1e-5"),
        "snr_db",
        "snr_db = 10.0",
        "noise.snr_db",
    );
    assert!(e.message.contains("not both"), "{e}");
    let e = rejected(&with_noise_table("seed = 2"), "[noise]", "[noise]", "noise");
    assert!(e.message.contains("leave the table out"), "{e}");
    rejected(
        &with_noise_table("snr = 10.0"),
        "snr",
        "snr = 10.0",
        "noise.snr",
    );
    rejected(
        &with_noise_table("seed = -1"),
        "seed",
        "seed = -1",
        "noise.seed",
    );
}

/// Issue 27: a ramp's end speed is checked like the start speed.
#[test]
fn a_negative_end_speed() {
    let e = rejected(
        &cwru(),
        "axial_load_n",
        "end_speed_rpm = -5.0",
        "operating.end_speed_rpm",
    );
    assert_eq!(e.message, "must be zero or positive, got -5 rpm", "{e}");
    // A ramp from rest to rest never turns the shaft in its record.
    let still = cwru()
        .replace("speed_rpm = 1797.0", "speed_rpm = 0.0")
        .replace("axial_load_n = 0.0", "end_speed_rpm = 0.0");
    let e = parse_case_toml(&still).expect_err("a shaft that never turns");
    assert!(e.to_string().contains("the shaft must turn"), "{e}");
}

/// The shipped 6205 case with a `[surface]` table of `lines` at its end.
fn with_surface_table(lines: &str) -> String {
    format!("{}\n[surface]\n{lines}\n", cwru())
}

#[test]
fn roughness_fields_are_finite_in_range_and_complete() {
    let text = with_surface_table(
        "outer_roughness_um = 0.05\nouter_roughness_correlation_um = 10\nroughness_seed = 3",
    );
    let e = rejected(
        &text,
        "outer_roughness_um",
        "outer_roughness_um = nan",
        "surface.outer_roughness_um",
    );
    assert!(e.message.contains("got NaN"), "{e}");
    let e = rejected(
        &text,
        "outer_roughness_um",
        "outer_roughness_um = -0.05",
        "surface.outer_roughness_um",
    );
    assert!(e.message.contains("got -0.05 um"), "{e}");
    let e = rejected(
        &text,
        "outer_roughness_correlation_um",
        "outer_roughness_correlation_um = 0",
        "surface.outer_roughness_correlation_um",
    );
    assert!(e.message.contains("positive"), "{e}");
    let e = rejected(
        &text,
        "roughness_seed",
        "roughness_harmonics = 0",
        "surface.roughness_harmonics",
    );
    assert!(e.message.contains("1 to 4096"), "{e}");
    rejected(
        &text,
        "roughness_seed",
        "roughness_seed = -1",
        "surface.roughness_seed",
    );
    // A roughness without its correlation length, and a correlation
    // length without its roughness: the missing key's table has the line.
    for (given, missing) in [
        (
            "inner_roughness_um = 0.05",
            "surface.inner_roughness_correlation_um",
        ),
        (
            "inner_roughness_correlation_um = 10",
            "surface.inner_roughness_um",
        ),
    ] {
        let text = with_surface_table(given);
        let e = parse_case_toml(&text).expect_err(given);
        assert_eq!(e.field, missing, "{e}");
        assert_eq!(e.line, Some(line_starting(&text, "[surface]")), "{e}");
    }
    let resolved = parse_case_toml(&text).expect("a complete roughness resolves");
    let r = &resolved.case.surface.roughness;
    assert_eq!(r.len(), 1);
    assert_eq!((r[0].seed, r[0].harmonics), (3, 32));
    assert!((r[0].rms - 0.05e-6).abs() < 1e-20 && (r[0].correlation_length - 10e-6).abs() < 1e-18);
}

/// Issue 22: the velocity bands are a list in `[simulation]`; the ISO
/// 15242 bands are the default, given or not.
#[test]
fn velocity_bands_are_a_checked_list_with_the_iso_bands_by_default() {
    let with_bands = |bands: &str| {
        cwru().replace(
            "sample_rate_hz = 50000.0",
            &format!("sample_rate_hz = 50000.0\nvelocity_bands_hz = \"{bands}\""),
        )
    };
    let own = parse_case_toml(&with_bands("100-1000, 12.5-50")).expect("resolves");
    assert_eq!(own.case.velocity_bands, vec![[100.0, 1000.0], [12.5, 50.0]]);
    let iso = parse_case_toml(&with_bands("50-300, 300-1800, 1800-10000")).expect("resolves");
    let default = parse_case_toml(&cwru()).expect("resolves");
    assert!(iso.case.velocity_bands.is_empty());
    assert_eq!(
        iso.user, default.user,
        "the ISO bands given are the default"
    );
    let text = with_bands("100-1000");
    for (bad, says) in [
        (
            "velocity_bands_hz = \"1000-100\"",
            "`1000-100` is not a band",
        ),
        ("velocity_bands_hz = \"100-1000, x\"", "`x` is not a band"),
        ("velocity_bands_hz = \"nan-100\"", "is not a band"),
        (
            "velocity_bands_hz = \"100-30000\"",
            "sample_rate / 2 = 25000 Hz",
        ),
    ] {
        let e = rejected(
            &text,
            "velocity_bands_hz",
            bad,
            "simulation.velocity_bands_hz",
        );
        assert!(e.message.contains(says), "{bad}: {e}");
    }
}

/// Issue 27: the slip's fields are checked against their ranges, and a
/// correlation time too short for the jitter asked is refused at its line.
#[test]
fn slip_out_of_range() {
    let e = rejected(&cwru(), "axial_load_n", "slip = 0.2", "operating.slip");
    assert!(e.message.contains("0.1"), "{e}");
    let e = rejected(
        &cwru(),
        "axial_load_n",
        "slip_std = -0.01",
        "operating.slip_std",
    );
    assert!(e.message.contains("0.05"), "{e}");
    let e = rejected(
        &cwru(),
        "axial_load_n",
        "slip_correlation_time_s = 1e-5\nball_jitter = 0.01",
        "operating.slip_correlation_time_s",
    );
    assert!(e.message.contains("too short"), "{e}");
    let e = rejected(
        &cwru(),
        "axial_load_n",
        "slip_correlation_time_s = inf",
        "operating.slip_correlation_time_s",
    );
    assert!(e.message.contains("positive"), "{e}");
    // In range: the case slips.
    let good = cwru().replace(
        "axial_load_n = 0.0",
        "slip = 0.02\nslip_std = 0.01\nball_jitter = 0.005\nslip_seed = 3",
    );
    let case = parse_case_toml(&good).expect("valid").case;
    let slip = case.slip.expect("a slip");
    assert_eq!(
        (slip.mean, slip.cage_std, slip.ball_jitter, slip.seed),
        (0.02, 0.01, 0.005, 3)
    );
    assert_eq!(slip.correlation_time, 0.01);
}

/// The shipped 6205 case with an `[acquisition]` table of `lines` at its end.
fn with_acquisition_table(lines: &str) -> String {
    format!("{}\n[acquisition]\n{lines}\n", cwru())
}

/// Issue 27: the acquisition chain's fields are checked at their lines,
/// the mounting against the internal Nyquist frequency; an oversampling of
/// 1 without a mounting is no chain at all.
#[test]
fn acquisition_fields_are_in_range() {
    let text = with_acquisition_table("oversampling = 4\nmounting_resonance_hz = 20000");
    for bad in ["oversampling = 0", "oversampling = 17"] {
        let e = rejected(&text, "oversampling", bad, "acquisition.oversampling");
        assert!(e.message.contains("from 1 to 16"), "{bad}: {e}");
    }
    let e = rejected(
        &text,
        "oversampling",
        "oversampling = -2",
        "acquisition.oversampling",
    );
    assert!(!e.message.is_empty());
    // 4 x 50 kHz / 2 = 100 kHz.
    let e = rejected(
        &text,
        "mounting_resonance_hz",
        "mounting_resonance_hz = 100000",
        "acquisition.mounting_resonance_hz",
    );
    assert!(e.message.contains("100000 Hz"), "{e}");
    rejected(
        &text,
        "mounting_resonance_hz",
        "mounting_resonance_hz = -5",
        "acquisition.mounting_resonance_hz",
    );
    let with_ratio = with_acquisition_table(
        "oversampling = 4\nmounting_resonance_hz = 20000\nmounting_damping_ratio = 0.02",
    );
    for bad in ["mounting_damping_ratio = 0", "mounting_damping_ratio = 1.5"] {
        let e = rejected(
            &with_ratio,
            "mounting_damping_ratio",
            bad,
            "acquisition.mounting_damping_ratio",
        );
        assert!(e.message.contains("(0, 1]"), "{bad}: {e}");
    }
    let e = rejected(
        &with_acquisition_table("mounting_damping_ratio = 0.02"),
        "mounting_damping_ratio",
        "mounting_damping_ratio = 0.02",
        "acquisition.mounting_damping_ratio",
    );
    assert!(
        e.message.contains("needs its `mounting_resonance_hz`"),
        "{e}"
    );
    // Too many internal samples for one case.
    let long = cwru().replace("record_s = 0.5 ", "record_s = 150.0 ");
    let e = parse_case_toml(&format!("{long}\n[acquisition]\noversampling = 2\n"))
        .expect_err("3e7 internal samples");
    assert_eq!(e.field, "acquisition.oversampling", "{e}");
    // In range: the chain, with its default damping.
    let chain = parse_case_toml(&text)
        .expect("valid")
        .case
        .acquisition
        .expect("a chain");
    assert_eq!(chain.oversampling, 4);
    let mounting = chain.mounting.expect("a mounting");
    assert_eq!(
        (mounting.natural_frequency, mounting.damping_ratio),
        (20000.0, 0.05)
    );
    let off = parse_case_toml(&with_acquisition_table("oversampling = 1")).expect("valid");
    assert_eq!(off.case.acquisition, None);
    assert_eq!(off.user.acquisition.oversampling, Some(1));
}

/// A case value resolves as its TOML text does, well formed or not: the
/// direct path for well-formed values gives the same case, and a value
/// the direct path would read otherwise (an array for a section, a
/// non-table defect) is refused with the text path's message.
#[test]
fn a_value_resolves_as_its_text_does() {
    let via_text = |value: &toml::Value| {
        parse_case_toml(&toml::to_string(value).unwrap()).map_err(|e| e.at_line(None))
    };
    let base: toml::Value = toml::from_str(&cwru()).unwrap();
    let mut values = vec![base.clone(), toml::from_str(&paper()).unwrap()];
    let mut ints = base.clone();
    ints["operating"]["speed_rpm"] = toml::Value::Integer(1200);
    values.push(ints);
    let mut arrays = base.clone();
    arrays["operating"] = toml::Value::Array(vec![
        toml::Value::Float(1797.0),
        toml::Value::Float(500.0),
        toml::Value::Float(0.0),
    ]);
    values.push(arrays);
    let mut loose = base.clone();
    loose["defects"] = toml::Value::Array(vec![toml::Value::Float(0.5)]);
    values.push(loose);
    let mut nested = base.clone();
    nested["defects"][0]["width_mm"] = toml::Value::Array(vec![toml::Value::Float(0.5)]);
    values.push(nested);
    let mut wrong = base;
    wrong["simulation"]["sample_rate_hz"] = toml::Value::String("fast".into());
    values.push(wrong);
    for (i, value) in values.iter().enumerate() {
        let (direct, text) = (resolve_case_value(value), via_text(value));
        match (&direct, &text) {
            (Ok(a), Ok(b)) => assert_eq!(a, b, "value {i}"),
            (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string(), "value {i}"),
            _ => panic!("value {i}: {direct:?} against {text:?}"),
        }
        // A table given up resolves as its copy does, or is left to the
        // path that names the field.
        match resolve_case_table(value.clone()) {
            Some(Ok(a)) => assert_eq!(Ok(&a), direct.as_ref(), "value {i}"),
            Some(Err(a)) => assert_eq!(
                Some(a.to_string()),
                direct.as_ref().err().map(ToString::to_string),
                "value {i}"
            ),
            None => assert!(direct.is_err() && i >= 3, "value {i}: {direct:?}"),
        }
    }
    let refused = |i: usize| resolve_case_value(&values[i]).unwrap_err().field;
    assert_eq!(refused(3), "operating");
    assert_eq!(refused(4), "defects[0]");
    assert_eq!(refused(5), "defects[0].width_mm");
}
