//! A series as CSV: `t_s` and one column a series, each name with its
//! unit's suffix (`pedestal_y_acceleration_m_per_s2`), SI, every number
//! written so that it reads back to the same bits.

use crate::error::DatasetError;
use crate::frame::{Frame, Values, write_text};
use crate::source::{Recording, Sweep};
use std::path::{Path, PathBuf};

/// `pedestal_y_acceleration_m_per_s2`: a series' CSV column name.
pub fn csv_column(signal: &crate::source::Signal) -> String {
    bearing_table::quantity_unit(signal.quantity).name(&signal.name())
}

/// The CSV text of time and series.
pub fn series_csv(time_s: &[f64], signals: &[crate::source::Signal]) -> String {
    let mut frame = Frame::default();
    frame.push("t_s", "", Values::Float(time_s.to_vec()));
    for signal in signals {
        frame.push(
            &csv_column(signal),
            "",
            Values::Float(signal.values.clone()),
        );
    }
    frame.to_csv()
}

/// Writes one CSV a recording into `dir`, named by `name_of`; returns the paths.
pub fn write_csvs(
    sweep: &Sweep,
    dir: &Path,
    name_of: impl Fn(usize, &Recording) -> String,
) -> Result<Vec<PathBuf>, DatasetError> {
    let paths: Vec<PathBuf> = (sweep.recordings.iter().enumerate())
        .map(|(i, r)| dir.join(format!("{}.csv", name_of(i, r))))
        .collect();
    crate::replace::check_files(
        paths.iter().map(PathBuf::as_path),
        crate::replace::Ours::SeriesCsv,
    )?;
    std::fs::create_dir_all(dir).map_err(DatasetError::io(dir))?;
    for (recording, path) in sweep.recordings.iter().zip(&paths) {
        write_text(path, &series_csv(&recording.time_s, &recording.signals))?;
    }
    Ok(paths)
}
