//! The plan: pinned order and ids, duplicates, designs, shards, and how
//! axis values are set in the base case.

use crate::support::{plan, spec};
use bearing_sweep::{FieldPath, Format, Plan, Shard, SpecSource};
use std::collections::HashSet;
use std::path::Path;

const FACTORIAL: &str = r#"
[[axes]]
path = "defects[0].kind"
values = ["outer", "ball"]

[[axes]]
path = "defects[0].width_mm"
values = [0.2, 0.4]

[[axes]]
path = "operating.speed_rpm"
range = { start = 1000, stop = 2000, step = 1000 }
"#;

fn describe(plan: &Plan, i: usize) -> String {
    plan.describe(&plan.cases()[i])
        .into_iter()
        .map(|(path, value)| format!("{path}={value}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The first axis varies slowest, the last fastest; ids are pinned: they
/// change only if the resolved case or the case file's schema changes.
#[test]
fn factorial_order_and_case_ids_are_pinned() {
    let plan = plan("", FACTORIAL);
    assert_eq!(plan.len(), 8);
    let rows: Vec<(String, String)> = (0..plan.len())
        .map(|i| (plan.cases()[i].id.to_string(), describe(&plan, i)))
        .collect();
    let expected = [
        (
            "927cd8deb49dba87",
            "defects[0].kind=\"outer\" defects[0].width_mm=0.2 operating.speed_rpm=1000",
        ),
        (
            "2eddf4acee75b046",
            "defects[0].kind=\"outer\" defects[0].width_mm=0.2 operating.speed_rpm=2000",
        ),
        (
            "84e09512cbfdac19",
            "defects[0].kind=\"outer\" defects[0].width_mm=0.4 operating.speed_rpm=1000",
        ),
        (
            "ab993589a120244a",
            "defects[0].kind=\"outer\" defects[0].width_mm=0.4 operating.speed_rpm=2000",
        ),
        (
            "69832653082c7393",
            "defects[0].kind=\"ball\" defects[0].width_mm=0.2 operating.speed_rpm=1000",
        ),
        (
            "d1279c801940c6a8",
            "defects[0].kind=\"ball\" defects[0].width_mm=0.2 operating.speed_rpm=2000",
        ),
        (
            "a4bcee65a016ff8a",
            "defects[0].kind=\"ball\" defects[0].width_mm=0.4 operating.speed_rpm=1000",
        ),
        (
            "f244e6f482b6d40a",
            "defects[0].kind=\"ball\" defects[0].width_mm=0.4 operating.speed_rpm=2000",
        ),
    ];
    for (i, (row, (id, axes))) in rows.iter().zip(expected).enumerate() {
        assert_eq!(row.1, axes, "case {i}");
        assert_eq!(row.0, id, "case {i}: {}", row.1);
        assert_eq!(plan.cases()[i].index, i as u64);
    }
}

/// A case id depends on the resolved case only: not on the plan around it,
/// nor on how the case was spelled.
#[test]
fn case_ids_do_not_depend_on_the_plan_or_the_spelling() {
    let whole = plan("", FACTORIAL);
    let one = plan(
        "",
        r#"
[[axes]]
path = "defects[0].radius_mm"
values = [0.2]

[[axes]]
path = "operating.speed_rpm"
values = [2000.0]
"#,
    );
    // An outer defect of radius 0.2 mm is width 0.4 mm: case 3 above.
    assert_eq!(one.cases()[0].id, whole.cases()[3].id);
}

/// A healthy bearing is one case whatever defect size the plan pairs it
/// with: the duplicates are dropped and the plan positions close up.
#[test]
fn combinations_that_resolve_alike_are_one_case() {
    let plan = plan(
        "",
        r#"
[[axes]]
path = "defects[0].kind"
values = ["none", "outer"]

[[axes]]
path = "defects[0].width_mm"
values = [0.2, 0.4, 0.6]
"#,
    );
    assert_eq!(plan.combinations(), 6);
    assert_eq!(plan.len(), 4);
    let combinations: Vec<u64> = plan.cases().iter().map(|c| c.combination).collect();
    assert_eq!(combinations, [0, 3, 4, 5]);
    let indices: Vec<u64> = plan.cases().iter().map(|c| c.index).collect();
    assert_eq!(indices, [0, 1, 2, 3]);
    let ids: HashSet<_> = plan.cases().iter().map(|c| c.id).collect();
    assert_eq!(ids.len(), 4);
}

#[test]
fn zip_pairs_values_by_position() {
    let plan = plan(
        "",
        r#"
[design]
kind = "zip"

[[axes]]
path = "operating.speed_rpm"
values = [600, 1200, 1800]

[[axes]]
path = "operating.radial_load_n"
linspace = { start = 100, stop = 300, num = 3 }
"#,
    );
    assert_eq!(plan.len(), 3);
    assert_eq!(
        describe(&plan, 2),
        "operating.speed_rpm=1800 operating.radial_load_n=300.0"
    );
}

fn value_at(plan: &Plan, case: usize, path: &str) -> toml::Value {
    let value = plan.case_value(plan.cases()[case].combination);
    FieldPath::parse(path).unwrap().get(&value).unwrap().clone()
}

/// Latin hypercube: along each continuous axis, each of the `samples`
/// strata holds exactly one case (per combination of the discrete axes,
/// which all get the same points); a log axis is stratified in the log.
#[test]
fn latin_hypercube_hits_every_stratum_once() {
    let n = 40;
    let plan = plan(
        "",
        &format!(
            r#"
[design]
kind = "lhs"
samples = {n}
seed = 7

[[axes]]
path = "defects[0].kind"
values = ["outer", "inner"]

[[axes]]
path = "defects[0].width_mm"
uniform = {{ low = 0.1, high = 1.1 }}

[[axes]]
path = "operating.speed_rpm"
log_uniform = {{ low = 300, high = 3000 }}
"#
        ),
    );
    assert_eq!(plan.len(), 2 * n);
    for block in 0..2 {
        let mut width_strata = vec![0; n];
        let mut speed_strata = vec![0; n];
        for s in 0..n {
            let case = block * n + s;
            let kind = value_at(&plan, case, "defects[0].kind");
            assert_eq!(kind.as_str(), Some(["outer", "inner"][block]));
            let w = value_at(&plan, case, "defects[0].width_mm")
                .as_float()
                .unwrap();
            let v = value_at(&plan, case, "operating.speed_rpm")
                .as_float()
                .unwrap();
            assert!((0.1..1.1).contains(&w) && (300.0..3000.0).contains(&v));
            width_strata[((w - 0.1) / 1.0 * n as f64).floor() as usize] += 1;
            speed_strata[((v / 300.0).ln() / 10f64.ln() * n as f64).floor() as usize] += 1;
            if block == 1 {
                let twin = value_at(&plan, s, "defects[0].width_mm")
                    .as_float()
                    .unwrap();
                assert_eq!(w, twin, "the blocks share their points");
            }
        }
        assert!(width_strata.iter().all(|&h| h == 1), "{width_strata:?}");
        assert!(speed_strata.iter().all(|&h| h == 1), "{speed_strata:?}");
    }
}

const RANDOM: &str = r#"
[design]
kind = "random"
samples = 25
seed = SEED

[[axes]]
path = "operating.radial_load_n"
uniform = { low = 100, high = 2000 }
"#;

#[test]
fn random_designs_are_seeded() {
    let ids = |seed: &str| -> Vec<String> {
        plan("", &RANDOM.replace("SEED", seed))
            .cases()
            .iter()
            .map(|c| c.id.to_string())
            .collect()
    };
    assert_eq!(ids("3"), ids("3"));
    assert_ne!(ids("3"), ids("4"));
    let p = plan("", &RANDOM.replace("SEED", "3"));
    for case in 0..p.len() {
        let load = value_at(&p, case, "operating.radial_load_n")
            .as_float()
            .unwrap();
        assert!((100.0..2000.0).contains(&load), "{load}");
    }
}

/// Shard K of N holds the cases whose index is K mod N: interleaved, so
/// every shard gets a share of every region of the plan.
#[test]
fn shards_interleave_and_cover_the_plan() {
    let plan = plan("", FACTORIAL);
    let mut seen = Vec::new();
    for k in 0..3 {
        let shard: Shard = format!("{k}/3").parse().unwrap();
        let indices: Vec<u64> = plan.shard_cases(shard).map(|c| c.index).collect();
        assert!(indices.iter().all(|i| i % 3 == k));
        seen.extend(indices);
    }
    seen.sort();
    assert_eq!(seen, (0..8).collect::<Vec<u64>>());
    assert!("3/3".parse::<Shard>().unwrap_err().contains("K is 0 to 2"));
    assert!("1/0".parse::<Shard>().is_err());
    assert!("x".parse::<Shard>().is_err());
}

/// Setting a defect's kind drops the placement keys the kind does not use;
/// setting a width drops a radius; setting a bearing name takes the
/// geometry from the catalogue.
#[test]
fn companion_fields_follow_the_swept_one() {
    let plan = plan(
        "",
        r#"
[[axes]]
path = "bearing.name"
values = ["6205", "6203"]

[[axes]]
path = "defects[0].kind"
values = ["outer", "ball"]
"#,
    );
    assert_eq!(plan.len(), 4);
    for case in plan.cases() {
        let prepared = plan.prepare(case);
        let resolved = prepared.resolved.unwrap_or_else(|e| panic!("{e}"));
        let value = plan.case_value(case.combination);
        let defect = &value["defects"][0];
        if defect["kind"].as_str() == Some("ball") {
            assert!(defect.get("angle_deg").is_none());
        }
        let name = resolved.user.bearing.name.as_deref().unwrap();
        let expected = bearing_dynamics::catalogue::lookup(name)
            .unwrap()
            .ball_count;
        assert_eq!(resolved.case.geometry.ball_count, expected, "{name}");
    }
}

/// A combination that does not resolve is a case of the plan; running it
/// gives a failed row with the message.
#[test]
fn a_combination_that_does_not_resolve_is_still_a_case() {
    let plan = plan(
        "",
        r#"
[[axes]]
path = "defects[0].width_mm"
values = [0.5, 20.0]
"#,
    );
    assert_eq!(plan.len(), 2);
    let bad = plan.prepare(&plan.cases()[1]);
    let message = bad.resolved.unwrap_err();
    assert!(message.contains("defects[0].width_mm"), "{message}");
    // Its row is still identified by the values as given.
    assert!(
        bad.params
            .iter()
            .any(|(k, v)| k == "defect0_width_mm" && *v == bearing_case::ColumnValue::F64(20.0)),
        "{:?}",
        bad.params
    );
    assert!(plan.columns().iter().any(|c| c.name == "defect0_width_mm"));
}

/// JSON specs are read with the same schema.
#[test]
fn json_specs_plan_like_toml() {
    let toml_plan = plan("", FACTORIAL);
    let base: toml::Value = toml::from_str(crate::support::BASE).unwrap();
    let mut json = serde_json::to_value(&base).unwrap();
    json["axes"] = serde_json::json!([
        {"path": "defects[0].kind", "values": ["outer", "ball"]},
        {"path": "defects[0].width_mm", "values": [0.2, 0.4]},
        {"path": "operating.speed_rpm", "range": {"start": 1000, "stop": 2000, "step": 1000}},
    ]);
    let source = bearing_sweep::SpecSource {
        name: "spec.json".into(),
        text: serde_json::to_string_pretty(&json).unwrap(),
        format: bearing_sweep::Format::Json,
        base: None,
    };
    let json_plan = Plan::build(&source).unwrap();
    let ids = |p: &Plan| p.cases().iter().map(|c| c.id).collect::<Vec<_>>();
    assert_eq!(ids(&json_plan), ids(&toml_plan));
    let _ = spec("", FACTORIAL);
}

/// An axis over a key the case's defect kind does not use is dropped for
/// that case, and the cases that become one are one.
#[test]
fn a_placement_key_the_kind_does_not_use_is_dropped() {
    let plan = plan(
        "",
        r#"
[[axes]]
path = "defects[0].kind"
values = ["outer", "ball"]

[[axes]]
path = "defects[0].angle_deg"
values = [-90.0, 0.0]
"#,
    );
    assert_eq!((plan.combinations(), plan.len()), (4, 3));
    assert_eq!(
        describe(&plan, 2),
        "defects[0].kind=\"ball\" defects[0].angle_deg=(dropped)"
    );
}

/// A spec given as text reads its base case relative to the folder it is
/// given, as a spec file does relative to its own, and is the same sweep.
#[test]
fn a_spec_given_as_text_reads_its_base_from_the_folder_given() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let sweeps = root.join("sweeps");
    let from_file = SpecSource::load(&sweeps.join("smoke.toml")).unwrap();
    let text = std::fs::read_to_string(sweeps.join("smoke.toml")).unwrap();
    let given =
        SpecSource::from_text("<inline>".into(), text.clone(), Format::Toml, &sweeps).unwrap();
    assert_eq!(given.base, from_file.base);
    assert!(given.base.is_some());
    assert_eq!(given.sha256(), from_file.sha256());
    let e = SpecSource::from_text("<inline>".into(), text, Format::Toml, &root).unwrap_err();
    assert!(
        e.to_string().starts_with(
            "<inline>: line 13: base: cannot read the base case `cases/cwru-6205-outer.toml`"
        ),
        "{e}"
    );
}

/// `[series] every = 2` over a factorial whose last axis is the speed: the
/// multiples of 2 alone are all at the first speed. The chosen cases hold
/// every value of every axis, as many as those multiples, the same each
/// time.
#[test]
fn series_every_spreads_over_every_axis_value() {
    let spec =
        format!("{FACTORIAL}\n[series]\nchannels = [\"pedestal_y_acceleration\"]\nevery = 2\n");
    let plan = plan("", &spec);
    let chosen: Vec<_> = plan
        .cases()
        .iter()
        .filter(|c| plan.wants_series(c))
        .collect();
    assert_eq!(chosen.len(), plan.len().div_ceil(2));
    for path in [
        "defects[0].kind",
        "defects[0].width_mm",
        "operating.speed_rpm",
    ] {
        let all: HashSet<String> = plan
            .cases()
            .iter()
            .map(|c| value_at(&plan, c.index as usize, path).to_string())
            .collect();
        let with_series: HashSet<String> = chosen
            .iter()
            .map(|c| value_at(&plan, c.index as usize, path).to_string())
            .collect();
        assert_eq!(with_series, all, "{path}");
    }
    let again = self::plan("", &spec);
    let ids = |p: &Plan| {
        p.cases()
            .iter()
            .filter(|c| p.wants_series(c))
            .map(|c| c.id)
            .collect::<Vec<_>>()
    };
    assert_eq!(ids(&plan), ids(&again));
}

/// Issue 27: the ramp's end speed is a case field like any other, so a
/// sweep sets it, its column is a parameter and the case gets the ramp.
#[test]
fn the_end_speed_of_a_ramp_is_a_sweep_axis() {
    let plan = plan(
        "",
        r#"
[[axes]]
path = "operating.end_speed_rpm"
values = [1500, 2000]
"#,
    );
    assert_eq!(plan.len(), 2);
    assert_eq!(describe(&plan, 1), "operating.end_speed_rpm=2000");
    let prepared = plan.prepare(&plan.cases()[1]);
    let case = prepared.resolved.expect("resolves").case;
    let profile = case.speed_profile.expect("a ramp");
    let end = profile.points.last().expect("points")[1];
    assert!((end - 2000.0 * std::f64::consts::PI / 30.0).abs() < 1e-9);
    assert!(
        prepared
            .params
            .iter()
            .any(|(name, _)| name == "end_speed_rpm"),
        "{:?}",
        prepared.params
    );
}

/// Issue 22: a raceway's roughness is swept like any case field, its rms
/// and seed becoming parameters of the case.
#[test]
fn roughness_is_a_sweep_axis() {
    let plan = plan(
        "",
        r#"
[[axes]]
path = "surface.outer_roughness_um"
values = [0.02, 0.04]

[[axes]]
path = "surface.outer_roughness_correlation_um"
values = [10.0]

[[axes]]
path = "surface.roughness_seed"
values = [1, 2]
"#,
    );
    assert_eq!(plan.len(), 4);
    let prepared = plan.prepare(&plan.cases()[3]);
    let case = prepared.resolved.expect("resolves").case;
    let roughness = case.surface.roughness[0];
    assert!((roughness.rms - 0.04e-6).abs() < 1e-20, "{roughness:?}");
    assert_eq!(roughness.seed, 2);
    for column in ["outer_roughness_um", "roughness_seed"] {
        assert!(
            prepared.params.iter().any(|(name, _)| name == column),
            "{column} not in {:?}",
            prepared.params
        );
    }
}

/// Issue 22: a case's own velocity bands are table columns named from
/// them, after the ISO 15242 ones, which every table has.
#[test]
fn velocity_bands_are_columns_named_from_the_bands() {
    let plan = plan(
        "",
        r#"
[[axes]]
path = "simulation.velocity_bands_hz"
values = ["50-300, 300-1800, 1800-10000", "100-1000, 50-300", "12.5-40"]
"#,
    );
    assert_eq!(
        plan.velocity_bands(),
        &[[100.0, 1000.0], [50.0, 300.0], [12.5, 40.0]]
    );
    let schema = bearing_sweep::TableLayout::new(&plan).schema();
    let names: Vec<&str> = schema.fields().iter().map(|f| f.name().as_str()).collect();
    let bands: Vec<&str> = names
        .iter()
        .copied()
        .filter(|n| n.starts_with("pedestal_y_velocity_rms_") && n.ends_with("_hz_m_per_s"))
        .collect();
    assert_eq!(
        bands,
        [
            "pedestal_y_velocity_rms_50_300_hz_m_per_s",
            "pedestal_y_velocity_rms_300_1800_hz_m_per_s",
            "pedestal_y_velocity_rms_1800_10000_hz_m_per_s",
            "pedestal_y_velocity_rms_100_1000_hz_m_per_s",
            "pedestal_y_velocity_rms_12p5_40_hz_m_per_s",
        ]
    );
    for name in bands {
        assert_eq!(
            bearing_table::role(name),
            bearing_table::Role::Output,
            "{name}"
        );
    }
}

/// Issue 27: every slip parameter is a case field, so a sweep sets it and
/// its column is a parameter; the case gets the slip.
#[test]
fn slip_parameters_are_sweep_axes() {
    let plan = plan(
        "",
        r#"
[[axes]]
path = "operating.slip"
values = [0.01, 0.02]

[[axes]]
path = "operating.slip_std"
values = [0.0, 0.01]

[[axes]]
path = "operating.slip_seed"
values = [1, 2]
"#,
    );
    assert_eq!(plan.len(), 8);
    let last = &plan.cases()[7];
    assert_eq!(
        describe(&plan, 7),
        "operating.slip=0.02 operating.slip_std=0.01 operating.slip_seed=2"
    );
    let prepared = plan.prepare(last);
    let case = prepared.resolved.expect("resolves").case;
    let slip = case.slip.expect("a slip");
    assert_eq!((slip.mean, slip.cage_std, slip.seed), (0.02, 0.01, 2));
    for name in ["slip", "slip_std", "slip_seed"] {
        assert!(
            prepared.params.iter().any(|(n, _)| n == name),
            "{name}: {:?}",
            prepared.params
        );
    }
}
