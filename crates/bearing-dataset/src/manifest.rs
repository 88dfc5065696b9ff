//! The manifest of a sweep's series folder: one row per series file, what
//! its case is (label, kind, size, speed, loads, bearing, sample rate,
//! length, characteristic frequencies, noise seed and replicate), so a
//! class is found without opening every file. Parquet and CSV.

use crate::frame::{Frame, Values};
use crate::labels;
use crate::source::Sweep;

/// The manifest of `sweep`'s series files, in table order.
pub fn series_manifest(sweep: &Sweep) -> Frame {
    let recordings = &sweep.recordings;
    let rows: Vec<_> = recordings.iter().map(|r| &r.row).collect();
    let repetitions = labels::repetitions(&rows);
    let relative = |p: &std::path::Path| {
        p.strip_prefix(sweep.table.parent().unwrap_or(std::path::Path::new("")))
            .unwrap_or(p)
            .display()
            .to_string()
    };
    let text = |f: &dyn Fn(usize) -> String| Values::Text((0..recordings.len()).map(f).collect());
    let float = |name: &str| {
        Values::Float(
            rows.iter()
                .map(|r| r.float(name).unwrap_or(f64::NAN))
                .collect(),
        )
    };
    let mut m = Frame::default();
    m.push(
        "path",
        "the series file, relative to the table's folder",
        text(&|i| relative(&recordings[i].series_path)),
    );
    m.push(
        "name",
        "readable name: label, speed, replicate, start of the case id",
        text(&|i| labels::readable_name(rows[i], &recordings[i].case_id, repetitions[i])),
    );
    m.push(
        "case_id",
        "the case's id",
        text(&|i| recordings[i].case_id.clone()),
    );
    m.push(
        "label",
        "the defect class: normal, or fault type and size",
        text(&|i| labels::native_label(rows[i])),
    );
    m.push(
        "defect_kind",
        "the table's defect_kind",
        text(&|i| labels::defect_kind(rows[i]).to_string()),
    );
    m.push(
        "size_mm",
        "defect size in mm, 0 when healthy",
        Values::Float(rows.iter().map(|r| labels::size_mm(r)).collect()),
    );
    for (name, what) in [
        ("speed_rpm", "shaft speed"),
        ("radial_load_n", "radial load"),
        ("axial_load_n", "axial load"),
        ("sample_rate_hz", "sample rate"),
    ] {
        m.push(name, what, float(name));
    }
    m.push(
        "bearing",
        "bearing name",
        text(&|i| rows[i].text("bearing_name").unwrap_or("custom").to_string()),
    );
    m.push(
        "n_samples",
        "samples in the file",
        Values::Int(recordings.iter().map(|r| r.n_samples() as i64).collect()),
    );
    for name in crate::source::FREQUENCIES {
        m.push(name, "characteristic frequency in Hz", float(name));
    }
    m.push(
        "noise_seed",
        "the noise seed; -1 without noise",
        Values::Int(
            rows.iter()
                .map(|r| r.float(labels::NOISE_SEED).map_or(-1, |s| s as i64))
                .collect(),
        ),
    );
    m.push(
        "replicate",
        "rank of the noise seed among the replicates of its condition",
        Values::Int(repetitions),
    );
    m.push(
        "condition_id",
        "the condition: every case field but the noise seed",
        text(&|i| labels::condition_id(rows[i])),
    );
    m
}
