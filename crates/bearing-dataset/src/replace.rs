//! What the data-set writers may replace: a file or an export folder they
//! wrote themselves on an earlier run, recognised by its content; never
//! anything else (a user's folder named like the export, a file that
//! happens to share a series' name). Every target is checked before
//! anything is written, so a refusal leaves the disk as it was.

use crate::error::DatasetError;
use std::io::Read;
use std::path::Path;

/// What a file of ours starts with.
#[derive(Debug, Clone, Copy)]
pub enum Ours {
    /// A series as CSV: its header starts `t_s,`.
    SeriesCsv,
    /// A MAT file whose header text names this tool.
    Mat,
    /// A series manifest, CSV: its header starts with these columns.
    ManifestCsv,
    /// A series manifest, Parquet: its first columns are these.
    ManifestParquet,
}

/// The first columns of a series manifest ([`crate::manifest`]).
pub const MANIFEST_COLUMNS: [&str; 3] = ["path", "name", "case_id"];

impl Ours {
    fn recognises(self, path: &Path) -> bool {
        let head = |n: usize| -> Vec<u8> {
            let mut buffer = Vec::with_capacity(n);
            let _ =
                std::fs::File::open(path).and_then(|f| f.take(n as u64).read_to_end(&mut buffer));
            buffer
        };
        match self {
            Ours::SeriesCsv => head(4) == b"t_s,",
            Ours::Mat => head(64).starts_with(crate::mat::HEADER_START.as_bytes()),
            Ours::ManifestCsv => {
                head(64).starts_with(format!("{},", MANIFEST_COLUMNS.join(",")).as_bytes())
            }
            Ours::ManifestParquet => parquet_starts_with(path, &MANIFEST_COLUMNS),
        }
    }
}

fn parquet_starts_with(path: &Path, names: &[&str]) -> bool {
    use parquet::file::reader::FileReader;
    let Ok(file) = std::fs::File::open(path) else {
        return false;
    };
    let Ok(reader) = parquet::file::reader::SerializedFileReader::new(file) else {
        return false;
    };
    let schema = reader.metadata().file_metadata().schema_descr();
    names.len() <= schema.num_columns()
        && names
            .iter()
            .enumerate()
            .all(|(i, name)| schema.column(i).name() == *name)
}

/// Refuses `paths` unless each is absent or a regular file of ours, `kind`.
pub fn check_files<'a>(
    paths: impl IntoIterator<Item = &'a Path>,
    kind: Ours,
) -> Result<(), DatasetError> {
    for path in paths {
        let Ok(meta) = std::fs::symlink_metadata(path) else {
            continue;
        };
        if !meta.is_file() || !kind.recognises(path) {
            return Err(DatasetError::invalid(
                path,
                "exists and was not written by bearing-sweep: nothing was written; give another --out",
            ));
        }
    }
    Ok(())
}

/// Refuses `dir` unless it is absent or a data set this tool exported:
/// a folder holding only `manifest.json` (its generator bearing-sweep),
/// `metadata.parquet` and `signals/` with the signal file.
pub fn check_export_dir(dir: &Path) -> Result<(), DatasetError> {
    let Ok(meta) = std::fs::symlink_metadata(dir) else {
        return Ok(());
    };
    let refuse = |why: &str| {
        Err(DatasetError::invalid(
            dir,
            format!(
                "exists and is not a data set exported by bearing-sweep ({why}): nothing was written; give another --name or --out"
            ),
        ))
    };
    if !meta.is_dir() {
        return refuse("not a folder");
    }
    let names = |d: &Path| -> Vec<String> {
        std::fs::read_dir(d)
            .map(|entries| {
                entries
                    .filter_map(Result::ok)
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .collect()
            })
            .unwrap_or_default()
    };
    for name in names(dir) {
        if !["manifest.json", "metadata.parquet", "signals"].contains(&name.as_str()) {
            return refuse(&format!("it holds {name}"));
        }
    }
    for name in names(&dir.join("signals")) {
        if name != crate::export::SIGNAL_FILE {
            return refuse(&format!("signals/ holds {name}"));
        }
    }
    let generator = std::fs::read_to_string(dir.join("manifest.json"))
        .ok()
        .and_then(|text| serde_json::from_str::<serde_json::Value>(&text).ok())
        .and_then(|m| m["generator"].as_str().map(str::to_string));
    if !generator.is_some_and(|g| g.starts_with("bearing-sweep")) {
        return refuse("its manifest.json is not one of ours");
    }
    Ok(())
}
