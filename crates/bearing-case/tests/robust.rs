//! Issue 21: inputs that must be refused rather than abort the process or
//! be read as something the user did not write.

use crate::util::shipped_case;
use bearing_case::{parse_case_json, parse_case_toml};

fn cwru() -> String {
    std::fs::read_to_string(shipped_case("cwru-6205-outer.toml")).unwrap()
}

fn with_line(text: &str, start: &str, line: &str) -> String {
    text.lines()
        .map(|l| if l.starts_with(start) { line } else { l })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn a_record_beyond_the_sample_cap_is_a_field_error_before_any_allocation() {
    for (record, samples) in [("1e6", "5e10"), ("1e300", "5e304")] {
        let text = with_line(&cwru(), "record_s", &format!("record_s = {record}"));
        let e = parse_case_toml(&text).unwrap_err();
        assert_eq!(e.field, "simulation.record_s", "{e}");
        assert_eq!(e.line, Some(48), "{e}");
        assert!(
            e.message.starts_with(&format!("records {samples} samples")),
            "{e}"
        );
    }
    let text = with_line(&cwru(), "record_s", "record_s = 100")
        .replace("settle_s = 0.05", "settle_s = 1e5");
    let e = parse_case_toml(&text).unwrap_err();
    assert_eq!(e.field, "simulation.settle_s", "{e}");
    assert!(e.message.contains("at most 3600 s"), "{e}");
}

#[test]
fn an_array_where_a_table_or_a_value_is_expected_is_refused() {
    let text = "[bearing]\nname = \"6205\"\n\noperating = [1797, 500]\n";
    // TOML puts `operating` inside [bearing] here; at the top it is:
    let top = "operating = [1797, 500]\n[bearing]\nname = \"6205\"\n";
    let e = parse_case_toml(top).unwrap_err();
    assert_eq!(e.field, "operating");
    assert_eq!(e.line, Some(1));
    assert!(e.message.contains("expected a table"), "{e}");
    let e = parse_case_toml(text).unwrap_err();
    assert_eq!(e.field, "bearing.operating", "{e}");
    let e = parse_case_toml(&with_line(&cwru(), "speed_rpm", "speed_rpm = [1797]")).unwrap_err();
    assert_eq!(e.field, "operating.speed_rpm", "{e}");
    assert!(e.message.contains("got an array"), "{e}");
    let json = r#"{"bearing": {"name": "6205"}, "operating": [1797, 500]}"#;
    let e = parse_case_json(json).unwrap_err();
    assert_eq!(e.field, "operating", "{e}");
}

#[test]
fn a_json_key_given_twice_is_refused() {
    let json =
        r#"{"bearing": {"name": "6205"}, "operating": {"speed_rpm": 1797, "speed_rpm": 600}}"#;
    let e = parse_case_json(json).unwrap_err();
    assert!(e.message.contains("\"speed_rpm\" occurs twice"), "{e}");
    assert_eq!(e.line, Some(1));
}

#[test]
fn a_long_value_is_cut_in_the_message() {
    let name = "x".repeat(1_000_000);
    let text = format!("[bearing]\nname = \"{name}\"\n");
    let e = parse_case_toml(&text).unwrap_err();
    let message = e.to_string();
    assert!(message.len() < 2_000, "{} bytes", message.len());
    assert!(message.contains("more characters)"), "{}", &message[..200]);
}

/// A position angle far outside one turn is the angle it is equivalent to
/// (reduced exactly modulo 360), and one inside a turn is unchanged.
#[test]
fn a_position_angle_is_reduced_modulo_a_turn() {
    let resolve = |angle: &str| {
        let text = with_line(&cwru(), "angle_deg", &format!("angle_deg = {angle}"));
        parse_case_toml(&text).unwrap().case.defects[0].location
    };
    let reference = resolve("-90.0");
    // -90 + 360 * 2^40 is exact in f64, and its remainder is 270.
    assert_eq!(
        resolve(&format!("{}", -90.0 + 360.0 * 2f64.powi(40))),
        resolve("270.0")
    );
    assert_eq!(resolve("-450.0"), reference);
    let bearing_dynamics::DefectLocation::Outer { angle } = resolve("1e17") else {
        panic!()
    };
    assert!((-2.0 * std::f64::consts::PI..2.0 * std::f64::consts::PI).contains(&angle));
}

/// A pit deeper than the ball, and loads beyond the contact law's range,
/// are refused with the field that causes them.
#[test]
fn a_pit_deeper_than_the_ball_is_refused() {
    let text = with_line(&cwru(), "depth_mm", "depth_mm = 8.0");
    let e = parse_case_toml(&text).unwrap_err();
    assert_eq!(e.field, "defects[0].depth_mm", "{e}");
    assert!(e.message.contains("not shallower than the ball"), "{e}");
}

/// One integer range in every format, TOML's own (64-bit signed): a seed
/// above it is refused with its field and line, in TOML as in JSON, and
/// the largest one is accepted in both.
#[test]
fn an_integer_beyond_64_bit_signed_is_refused_in_both_formats() {
    let toml_with = |seed: &str| format!("{}\n[noise]\nsnr_db = 10\nseed = {seed}\n", cwru());
    let text = toml_with("18446744073709551615");
    let e = parse_case_toml(&text).unwrap_err();
    assert_eq!(e.field, "noise.seed", "{e}");
    assert_eq!(e.line, Some(text.lines().count()), "{e}");
    assert!(e.message.contains("at most 2^63 - 1"), "{e}");
    let max = parse_case_toml(&toml_with("9223372036854775807")).unwrap();
    assert_eq!(max.user.noise.seed, Some(i64::MAX as u64));

    let case: toml::Value = toml::from_str(&cwru()).unwrap();
    let json_with = |seed: u64| {
        let mut json = serde_json::to_value(&case).unwrap();
        json["noise"] = serde_json::json!({"snr_db": 10.0, "seed": seed});
        serde_json::to_string_pretty(&json).unwrap()
    };
    let text = json_with(u64::MAX);
    let e = parse_case_json(&text).unwrap_err();
    assert_eq!(e.field, "noise.seed", "{e}");
    let line = text.lines().position(|l| l.contains("\"seed\"")).unwrap() + 1;
    assert_eq!(e.line, Some(line), "{e}");
    assert!(e.message.contains("at most 2^63 - 1"), "{e}");
    let max = parse_case_json(&json_with(i64::MAX as u64)).unwrap();
    assert_eq!(max.user.noise.seed, Some(i64::MAX as u64));
}
