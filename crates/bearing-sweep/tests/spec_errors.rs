//! Bad specs: each is refused before any work, naming the field as written
//! and its line.

use crate::support::{BASE, line_of, spec_text};
use bearing_case::FieldError;
use bearing_sweep::{BaseSource, Format, Plan, SpecSource};

/// The error of a spec that must be refused; its field and line are
/// checked against `field` and the line holding `at`.
fn refused(text: &str, field: &str, at: &str) -> FieldError {
    let e = Plan::build(&SpecSource::toml(text)).expect_err("the spec was accepted");
    assert_eq!(e.field, field, "{e}");
    assert_eq!(e.line, Some(line_of(text, at)), "{e}");
    assert!(
        e.to_string()
            .starts_with(&format!("line {}: {field}: ", line_of(text, at))),
        "{e}"
    );
    e
}

#[test]
fn unknown_fields() {
    let text = spec_text("max_case = 10", "");
    let e = refused(&text, "max_case", "max_case = 10");
    assert!(e.message.contains("unknown field `max_case`"), "{e}");
    assert!(
        e.message.contains("max_cases"),
        "the valid keys are listed: {e}"
    );

    let text = spec_text(
        "",
        "[[axes]]\npath = \"operating.speed_rpm\"\nrange = { start = 1, stop = 2, stpe = 1 }\n",
    );
    refused(&text, "axes[0].range.stpe", "stpe");

    // A path that no case has.
    let text = spec_text(
        "",
        "[[axes]]\npath = \"operating.sped_rpm\"\nvalues = [1000]\n",
    );
    let e = refused(&text, "axes[0].path", "sped_rpm");
    assert!(e.message.contains("unknown field `sped_rpm`"), "{e}");
    assert!(e.message.contains("speed_rpm"), "{e}");

    // A misspelt key of the inline base case.
    let text = spec_text("", "").replace("axial_load_n = 0.0", "axial_lod_n = 0.0");
    let e = refused(&text, "base.operating.axial_lod_n", "axial_lod_n");
    assert!(e.message.contains("unknown field"), "{e}");
}

#[test]
fn wrong_types() {
    let text = spec_text(
        "",
        "[[axes]]\npath = \"operating.speed_rpm\"\nvalues = \"fast\"\n",
    );
    let e = refused(&text, "axes[0].values", "values = \"fast\"");
    assert!(e.message.contains("expected a list"), "{e}");

    // A value of the wrong type for the case field it lands on.
    let text = spec_text(
        "",
        "[[axes]]\npath = \"operating.speed_rpm\"\nvalues = [\n  1000,\n  \"fast\",\n]\n",
    );
    let e = refused(&text, "axes[0].values[1]", "\"fast\",");
    assert!(e.message.contains("operating.speed_rpm"), "{e}");
    assert!(e.message.contains("expected a number"), "{e}");

    let text = spec_text(
        "",
        "[[axes]]\npath = \"defects[0].width_mm\"\nlinspace = { start = 0.1, stop = 1.0, num = 2.5 }\n",
    );
    refused(&text, "axes[0].linspace.num", "num = 2.5");

    // A float range on an integer field.
    let text = spec_text(
        "",
        "[[axes]]\npath = \"bearing.ball_count\"\nrange = { start = 8.0, stop = 10.0, step = 1.0 }\n",
    );
    let e = refused(&text, "axes[0].range", "range =");
    assert!(e.message.contains("bearing.ball_count"), "{e}");
}

#[test]
fn empty_ranges_and_lists() {
    let text = spec_text(
        "",
        "[[axes]]\npath = \"operating.speed_rpm\"\nrange = { start = 3000, stop = 1000, step = 500 }\n",
    );
    let e = refused(&text, "axes[0].range", "range =");
    assert!(e.message.contains("empty"), "{e}");

    let text = spec_text(
        "",
        "[[axes]]\npath = \"operating.speed_rpm\"\nvalues = []\n",
    );
    let e = refused(&text, "axes[0].values", "values = []");
    assert!(e.message.contains("empty"), "{e}");

    let text = spec_text(
        "",
        "[[axes]]\npath = \"defects[0].width_mm\"\nlinspace = { start = 0.1, stop = 1.0, num = 0 }\n",
    );
    refused(&text, "axes[0].linspace.num", "num = 0");

    let text = spec_text(
        "",
        "[design]\nkind = \"lhs\"\nsamples = 4\n[[axes]]\npath = \"defects[0].width_mm\"\nuniform = { low = 1.0, high = 0.5 }\n",
    );
    refused(&text, "axes[0].uniform.high", "uniform =");
}

#[test]
fn zero_step() {
    let text = spec_text(
        "",
        "[[axes]]\npath = \"operating.speed_rpm\"\nrange = { start = 1000, stop = 3000, step = 0 }\n",
    );
    let e = refused(&text, "axes[0].range.step", "step = 0");
    assert_eq!(e.message, "must not be zero");
}

#[test]
fn plans_over_the_cap() {
    let axes = "[[axes]]\npath = \"operating.speed_rpm\"\nrange = { start = 1, stop = 200, step = 1 }\n\
                [[axes]]\npath = \"operating.radial_load_n\"\nrange = { start = 1, stop = 200, step = 1 }\n\
                [[axes]]\npath = \"defects[0].width_mm\"\nlinspace = { start = 0.1, stop = 1.0, num = 200 }\n";
    // The default cap of 1,000,000.
    let text = spec_text("", axes);
    let e = refused(&text, "axes", "[[axes]]");
    assert!(e.message.contains("8000000 cases (200 x 200 x 200)"), "{e}");
    assert!(e.message.contains("1000000"), "{e}");

    let text = spec_text("max_cases = 1000", axes);
    let e = refused(&text, "max_cases", "max_cases = 1000");
    assert!(e.message.contains("more than the cap of 1000 cases"), "{e}");

    // An axis alone over the cap is refused before its values are made.
    let text = spec_text(
        "max_cases = 10",
        "[[axes]]\npath = \"operating.speed_rpm\"\nrange = { start = 0, stop = 1e15, step = 1 }\n",
    );
    refused(&text, "axes[0].range", "range =");
}

#[test]
fn unknown_bearings_and_models() {
    let text = spec_text(
        "",
        "[[axes]]\npath = \"bearing.name\"\nvalues = [\n  \"6205\",\n  \"9999\",\n]\n",
    );
    let e = refused(&text, "axes[0].values[1]", "\"9999\"");
    assert!(e.message.contains("unknown bearing `9999`"), "{e}");
    assert!(
        e.message.contains("6307"),
        "the known names are listed: {e}"
    );

    let text = spec_text("", "").replace("name = \"6205\"", "name = \"6206\"");
    let e = refused(&text, "base.bearing.name", "\"6206\"");
    assert!(e.message.contains("unknown bearing `6206`"), "{e}");

    let text = spec_text(
        "",
        "[[axes]]\npath = \"model\"\nvalues = [\"rigid-ring-6dof\", \"lagrange\"]\n",
    );
    let e = refused(&text, "axes[0].values[1]", "lagrange");
    assert!(e.message.contains("unknown model `lagrange`"), "{e}");
}

#[test]
fn design_and_axis_mistakes() {
    let text = spec_text(
        "",
        "[design]\nkind = \"lhs\"\n[[axes]]\npath = \"defects[0].width_mm\"\nuniform = { low = 0.1, high = 1.0 }\n",
    );
    let e = refused(&text, "design.samples", "[design]");
    assert!(e.message.contains("needs the number of samples"), "{e}");

    let text = spec_text(
        "",
        "[[axes]]\npath = \"defects[0].width_mm\"\nuniform = { low = 0.1, high = 1.0 }\n",
    );
    let e = refused(&text, "axes[0]", "[[axes]]");
    assert!(e.message.contains("lhs"), "{e}");

    let text = spec_text(
        "",
        "[design]\nkind = \"zip\"\n[[axes]]\npath = \"operating.speed_rpm\"\nvalues = [1, 2]\n[[axes]]\npath = \"operating.radial_load_n\"\nvalues = [1, 2, 3]\n",
    );
    let e = Plan::build(&SpecSource::toml(text.as_str())).unwrap_err();
    // An error about a whole axis is at its `[[axes]]` header.
    assert_eq!(e.field, "axes[1]");
    assert_eq!(
        e.line,
        Some(line_of(&text, "path = \"operating.radial_load_n\"") - 1),
        "{e}"
    );
    assert!(e.message.contains("one length"), "{e}");

    let text = spec_text("", "[design]\nkind = \"latin\"\n");
    let e = refused(&text, "design.kind", "\"latin\"");
    assert!(e.message.contains("factorial"), "{e}");

    let text = spec_text(
        "",
        "[[axes]]\npath = \"operating.speed_rpm\"\nvalues = [1]\nrange = { start = 1, stop = 2, step = 1 }\n",
    );
    let e = refused(&text, "axes[0].range", "range =");
    assert!(e.message.contains("exactly one of"), "{e}");

    let text = spec_text(
        "",
        "[[axes]]\npath = \"operating.speed_rpm\"\nvalues = [1]\n[[axes]]\npath = \"operating.speed_rpm\"\nvalues = [2]\n",
    );
    let e = Plan::build(&SpecSource::toml(text.as_str())).unwrap_err();
    assert_eq!(
        (e.field.as_str(), e.line),
        ("axes[1].path", Some(line_of(&text, "values = [2]") - 1)),
        "{e}"
    );
    assert!(e.message.contains("already swept by axes[0]"), "{e}");

    let text = spec_text(
        "",
        "[[axes]]\npath = \"defects[x].width_mm\"\nvalues = [1]\n",
    );
    refused(&text, "axes[0].path", "defects[x]");

    let text = spec_text(
        "",
        "[[axes]]\npath = \"defects[3].width_mm\"\nvalues = [1]\n",
    );
    let e = refused(&text, "axes[0].path", "defects[3]");
    assert!(e.message.contains("does not exist"), "{e}");
}

#[test]
fn series_mistakes() {
    let text = spec_text(
        "",
        "[series]\nchannels = [\"pedestal_y_acceleration\", \"pedestal_q\"]\n",
    );
    let e = refused(&text, "series.channels[1]", "channels =");
    assert!(e.message.contains("unknown series `pedestal_q`"), "{e}");

    let text = spec_text(
        "",
        "[series]\nchannels = [\"pedestal_y\"]\ncase_ids = [\"0123456789abcdef\"]\n",
    );
    let e = refused(&text, "series.case_ids[0]", "case_ids");
    assert!(e.message.contains("not a case of this plan"), "{e}");

    // The series stay under the table's folder.
    for dir in ["../elsewhere", "/tmp/series", "a/../../b"] {
        let text = spec_text(
            "",
            &format!("[series]\nchannels = [\"pedestal_y\"]\ndir = \"{dir}\"\n"),
        );
        let e = refused(&text, "series.dir", "dir =");
        assert!(e.message.contains("leaves the table's folder"), "{e}");
    }
    let text = spec_text(
        "",
        "[series]\nchannels = [\"pedestal_y\"]\ndir = \"./shared/series\"\n",
    );
    assert!(Plan::build(&SpecSource::toml(&text)).is_ok());
}

#[test]
fn a_missing_base_is_named() {
    let text = "[[axes]]\npath = \"operating.speed_rpm\"\nvalues = [1]\n";
    let e = Plan::build(&SpecSource::toml(text)).unwrap_err();
    assert_eq!(e.field, "base");
    assert!(e.message.contains("missing field `base`"), "{e}");
}

#[test]
fn errors_in_a_base_case_file_name_the_file_and_its_line() {
    let base_text =
        "[bearing]\nname = \"6205\"\n[operating]\nspeed_rpm = 1797\nradial_lod_n = 500\n";
    let text = "# spec\nbase = \"cases/b.toml\"\n";
    let source = SpecSource {
        name: "s.toml".into(),
        text: text.into(),
        format: Format::Toml,
        base: Some(BaseSource {
            path: "cases/b.toml".into(),
            text: base_text.into(),
            format: Format::Toml,
        }),
    };
    let e = Plan::build(&source).unwrap_err();
    assert_eq!((e.field.as_str(), e.line), ("base", Some(2)), "{e}");
    assert!(
        e.message
            .starts_with("cases/b.toml: line 5: operating.radial_lod_n: unknown field"),
        "{e}"
    );
}

#[test]
fn json_specs_say_where_too() {
    let base: toml::Value = toml::from_str(BASE).unwrap();
    let mut json = serde_json::to_value(&base).unwrap();
    json["axes"] = serde_json::json!([{"path": "operating.speed_rpm", "range": {"start": 1, "stop": 5, "step": 0}}]);
    let text = serde_json::to_string_pretty(&json).unwrap();
    let source = SpecSource {
        name: "s.json".into(),
        text: text.clone(),
        format: Format::Json,
        base: None,
    };
    let e = Plan::build(&source).unwrap_err();
    assert_eq!(e.field, "axes[0].range.step");
    assert_eq!(e.line, Some(line_of(&text, "\"step\"")), "{e}");
}

/// Issue 21: values the user never wrote (an overflowing grid, NaN) are
/// refused at plan time, `-0.0` is the case `0.0` is, and two axes on one
/// quantity are refused.
#[test]
fn values_the_user_never_wrote_and_two_axes_on_one_quantity() {
    let axis = |body: &str| spec_text("", &format!("[[axes]]\n{body}\n"));
    let text = axis("path = \"operating.speed_rpm\"\nvalues = [1000, nan]");
    let e = refused(&text, "axes[0].values", "values =");
    assert!(e.message.contains("values[1] holds NaN"), "{e}");
    let text = axis("path = \"operating.speed_rpm\"\nvalues = [1000, -inf]");
    refused(&text, "axes[0].values", "values =");
    let text = axis(
        "path = \"operating.speed_rpm\"\nlinspace = { start = -1e308, stop = 1e308, num = 3 }",
    );
    let e = refused(&text, "axes[0].linspace", "linspace =");
    assert!(e.message.contains("too far apart"), "{e}");
    let text = spec_text(
        "",
        "[design]\nkind = \"random\"\nsamples = 3\n[[axes]]\npath = \"operating.speed_rpm\"\nuniform = { low = -1e308, high = 1e308 }\n",
    );
    let e = refused(&text, "axes[0].uniform.high", "uniform =");
    assert!(e.message.contains("overflow"), "{e}");

    let text = axis("path = \"operating.radial_load_n\"\nvalues = [0.0, -0.0]");
    let plan = Plan::build(&SpecSource::toml(text.as_str())).unwrap();
    assert_eq!(plan.len(), 1, "0.0 and -0.0 are one case");

    let text = axis(
        "path = \"defects[0].width_mm\"\nvalues = [0.3]\n[[axes]]\npath = \"defects[0].radius_mm\"\nvalues = [0.2]",
    );
    let e = Plan::build(&SpecSource::toml(text.as_str())).unwrap_err();
    assert_eq!(e.field, "axes[1].path", "{e}");
    assert!(
        e.message
            .contains("`defects[0].radius_mm` sets what `defects[0].width_mm` (axes[0]) sets"),
        "{e}"
    );
    let text = axis(
        "path = \"defects[0]\"\nvalues = [{ kind = \"outer\", width_mm = 0.3, depth_mm = 0.1 }]\n[[axes]]\npath = \"defects[0].depth_mm\"\nvalues = [0.2]",
    );
    let e = Plan::build(&SpecSource::toml(text.as_str())).unwrap_err();
    assert_eq!(e.field, "axes[1].path", "{e}");
    // Two defects' widths are two quantities.
    let text = axis(
        "path = \"defects[0].width_mm\"\nvalues = [0.3]\n[[axes]]\npath = \"defects[1].radius_mm\"\nvalues = [0.2]",
    );
    if let Err(e) = Plan::build(&SpecSource::toml(text.as_str())) {
        assert!(!e.message.contains("sets what"), "{e}");
    }
}

/// Issue 21: an integer beyond 64-bit signed (TOML's range, and every
/// format's here) names its field and line, in TOML and in JSON.
#[test]
fn an_integer_beyond_64_bit_signed_names_its_field_and_line() {
    let lhs = "[design]\nkind = \"lhs\"\nsamples = 4\nseed = 18446744073709551615\n";
    let uniform =
        "[[axes]]\npath = \"operating.speed_rpm\"\nuniform = { low = 1000, high = 2000 }\n";
    let e = refused(&spec_text(lhs, uniform), "design.seed", "seed =");
    assert!(e.message.contains("at most 2^63 - 1"), "{e}");
    let text = spec_text(
        "",
        "[[axes]]\npath = \"noise.seed\"\nvalues = [1, 99999999999999999999]\n",
    );
    let e = refused(&text, "axes[0].values[1]", "values =");
    assert!(
        e.message.contains("99999999999999999999 is too large"),
        "{e}"
    );

    let base: toml::Value = toml::from_str(BASE).unwrap();
    let mut json = serde_json::to_value(&base).unwrap();
    json["design"] = serde_json::json!({"kind": "lhs", "samples": 4, "seed": u64::MAX});
    json["axes"] = serde_json::json!([{"path": "operating.speed_rpm", "uniform": {"low": 1000, "high": 2000}}]);
    let text = serde_json::to_string_pretty(&json).unwrap();
    let source = SpecSource {
        name: "s.json".into(),
        text: text.clone(),
        format: Format::Json,
        base: None,
    };
    let e = Plan::build(&source).unwrap_err();
    assert_eq!(e.field, "design.seed", "{e}");
    assert_eq!(e.line, Some(line_of(&text, "\"seed\"")), "{e}");
}
