//! Synthetic sweep tables with the agreed schema, and checks of the files
//! a report writes.

use bearing_dynamics::{Channel, Quantity};
use bearing_report::{Column, Table};
use bearing_table::{Stat, Statistic};
use std::path::Path;

pub const KINDS: [&str; 3] = ["none", "outer", "ball"];
pub const RADII: [f64; 3] = [0.2, 0.4, 0.6];

/// One synthetic case.
pub struct Case {
    pub kind: &'static str,
    pub width_mm: f64,
    pub speed_rpm: f64,
    pub failed: bool,
}

/// A defect study like `sweeps/paper-6307.toml`, over two speeds: kinds x
/// radii x speeds, the healthy case once per radius (as a factorial plan
/// makes it); `fail` lists case indices that failed.
pub fn study(fail: &[usize]) -> Vec<Case> {
    let mut cases = Vec::new();
    for kind in KINDS {
        for r in RADII {
            for speed_rpm in [1500.0, 3000.0] {
                let failed = fail.contains(&cases.len());
                let width_mm = if kind == "none" { 0.0 } else { 2.0 * r };
                cases.push(Case {
                    kind,
                    width_mm,
                    speed_rpm,
                    failed,
                });
            }
        }
    }
    cases
}

/// The synthetic statistic of a case: grows with width and speed, ball
/// above outer, over a healthy level scaled by `healthy_scale` (1e-12 puts
/// the healthy bearing at round-off).
pub fn stat(case: &Case, channel: usize, quantity: &str, stat: &str, healthy_scale: f64) -> f64 {
    let base = match quantity {
        "displacement" => 1e-7,
        "velocity" => 1e-5,
        _ => 0.05,
    };
    let kind = match case.kind {
        "none" => 0.0,
        "outer" => 1.0,
        _ => 1.7,
    };
    let speed = case.speed_rpm / 3000.0;
    let defect = kind
        * case.width_mm
        * if quantity == "acceleration" {
            20.0
        } else {
            2.0
        };
    let channel_factor = 1.0 + 0.25 * channel as f64;
    let stat_factor = match stat {
        "peak" => 1.0,
        "rms" => 0.4,
        "p2p" => 1.9,
        "crest" => return 2.5 + defect,
        _ => return 3.0 + defect,
    };
    base * (healthy_scale + defect) * speed * channel_factor * stat_factor
}

pub fn table(cases: &[Case], healthy_scale: f64) -> Table {
    let n = cases.len();
    let text = |f: &dyn Fn(usize, &Case) -> Option<String>| {
        Column::Text(cases.iter().enumerate().map(|(i, c)| f(i, c)).collect())
    };
    let num = |f: &dyn Fn(usize, &Case) -> Option<f64>| {
        Column::Num(cases.iter().enumerate().map(|(i, c)| f(i, c)).collect())
    };
    let mut t = Table::new();
    t.push("case_index", num(&|i, _| Some(i as f64)));
    t.push(
        "case_id",
        text(&|i, _| Some(format!("{:016x}", 0xabc000 + i))),
    );
    t.push(
        "status",
        text(&|_, c| Some(if c.failed { "failed" } else { "ok" }.into())),
    );
    t.push(
        "error",
        text(&|_, c| {
            c.failed
                .then(|| "integration failed: step size too small at t = 0.01 s".into())
        }),
    );
    t.push("defect_kind", text(&|_, c| Some(c.kind.into())));
    t.push("size_mm", num(&|_, c| Some(c.width_mm)));
    t.push("model", text(&|_, _| Some("rigid-ring-6dof".into())));
    t.push("bearing_name", text(&|_, _| Some("6307".into())));
    t.push("ball_count", num(&|_, _| Some(8.0)));
    t.push("speed_rpm", num(&|_, c| Some(c.speed_rpm)));
    t.push("radial_load_n", num(&|_, _| Some(2000.0)));
    t.push("defect0_kind", text(&|_, c| Some(c.kind.into())));
    t.push(
        "defect0_width_mm",
        num(&|_, c| (c.kind != "none").then_some(c.width_mm)),
    );
    t.push(
        "defect0_angle_deg",
        num(&|_, c| (c.kind == "outer").then_some(-90.0)),
    );
    t.push(
        "defect0_ball",
        num(&|_, c| (c.kind == "ball").then_some(0.0)),
    );
    for (ci, channel) in [
        "shaft_x",
        "shaft_y",
        "pedestal_x",
        "pedestal_y",
        "resonator_y",
    ]
    .iter()
    .enumerate()
    {
        for quantity in ["displacement", "velocity", "acceleration"] {
            for s in ["peak", "rms", "p2p", "crest", "kurtosis"] {
                let name = Statistic::new(
                    Channel::from_name(channel).unwrap(),
                    Quantity::from_name(quantity).unwrap(),
                    Stat::from_name(s).unwrap(),
                )
                .column();
                t.push(
                    name,
                    num(&|_, c| (!c.failed).then(|| stat(c, ci, quantity, s, healthy_scale))),
                );
            }
        }
    }
    t.push(
        "envelope_bpfo_m2_per_s4",
        num(&|_, c| (!c.failed).then_some(1.0)),
    );
    t.push("bpfo_hz", num(&|_, c| Some(153.0 * c.speed_rpm / 3000.0)));
    t.push("solver_steps", num(&|i, _| Some(1000.0 + i as f64)));
    t.push("wall_s", num(&|i, _| Some(0.5 + 0.01 * i as f64)));
    assert_eq!(t.rows(), n);
    t.metadata
        .insert(bearing_table::keys::MODEL.into(), "rigid-ring-6dof".into());
    t.metadata.insert(
        bearing_table::keys::SPEC.into(),
        "name = \"synthetic\"\n[base]\nmodel = \"rigid-ring-6dof\"\n".into(),
    );
    t
}

/// Decodes a PNG; returns (width, height, distinct colours, variance of
/// the grey level).
pub fn png_stats(path: &Path) -> (u32, u32, usize, f64) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let decoder = png::Decoder::new(std::io::BufReader::new(file));
    let mut reader = decoder.read_info().expect("a PNG header");
    let mut buffer = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buffer).expect("PNG data");
    let bytes = &buffer[..info.buffer_size()];
    let channels = info.color_type.samples();
    let mut colours = std::collections::HashSet::new();
    let (mut sum, mut sum2, mut n) = (0.0, 0.0, 0.0);
    for px in bytes.chunks(channels) {
        colours.insert(px.to_vec());
        let grey = px.iter().take(3).map(|&b| b as f64).sum::<f64>() / 3.0_f64.min(channels as f64);
        sum += grey;
        sum2 += grey * grey;
        n += 1.0;
    }
    let mean = sum / n;
    (
        info.width,
        info.height,
        colours.len(),
        sum2 / n - mean * mean,
    )
}

/// Checks a PNG: the expected size, and not blank.
pub fn assert_png(path: &Path, size: (u32, u32)) {
    let (w, h, colours, variance) = png_stats(path);
    assert_eq!((w, h), size, "{}: size", path.display());
    assert!(
        colours > 8,
        "{}: only {colours} colours, blank?",
        path.display()
    );
    assert!(
        variance > 50.0,
        "{}: grey variance {variance}, blank?",
        path.display()
    );
}

/// Checks an SVG: its size attributes and some drawing and text.
pub fn assert_svg(path: &Path, size: (u32, u32)) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        text.trim_start().starts_with("<svg") || text.contains("<svg "),
        "{}: no <svg",
        path.display()
    );
    assert!(
        text.contains(&format!("width=\"{}\"", size.0)),
        "{}: width",
        path.display()
    );
    assert!(
        text.contains(&format!("height=\"{}\"", size.1)),
        "{}: height",
        path.display()
    );
    assert!(
        text.trim_end().ends_with("</svg>"),
        "{}: not closed",
        path.display()
    );
    let drawing = ["<path", "<polyline", "<rect", "<line", "<circle"]
        .iter()
        .map(|tag| text.matches(tag).count())
        .sum::<usize>();
    assert!(
        drawing > 10,
        "{}: {drawing} drawing elements",
        path.display()
    );
    assert!(
        text.matches("<text").count() > 3,
        "{}: no text",
        path.display()
    );
}

/// The cells of the first Markdown table after a heading, header row first.
pub fn markdown_table(markdown: &str, heading: &str) -> Vec<Vec<String>> {
    let start = markdown
        .find(heading)
        .unwrap_or_else(|| panic!("no heading `{heading}`"));
    markdown[start..]
        .lines()
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .filter(|l| !l.starts_with("| ---"))
        .map(|l| {
            l.trim()
                .trim_start_matches('|')
                .trim_end_matches('|')
                .split(" | ")
                .map(|c| c.trim().to_string())
                .collect()
        })
        .collect()
}
