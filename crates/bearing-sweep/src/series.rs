//! Recorded time series to Parquet: one column per channel and quantity
//! (and per tachometer channel asked for) plus `t_s`, SI units, with the
//! case's labels in the file's key-value metadata so a data set of many
//! files stays self-describing.

use arrow_array::{ArrayRef, Float64Array, RecordBatch};
use arrow_schema::{DataType, Field, Schema};
use bearing_dynamics::{Case, Channel, Quantity, Sample, SampleSink, ShaftMotion, Tachometer};
use parquet::arrow::ArrowWriter;
use parquet::basic::{Compression, ZstdLevel};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

/// A recorded series: a body's coordinate and quantity, or a tachometer
/// channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Series {
    Body(Channel, Quantity),
    Tachometer(Tachometer),
}

impl Series {
    /// The column name: `pedestal_y_acceleration`, `keyphasor`.
    pub fn column(self) -> String {
        match self {
            Series::Body(channel, quantity) => series_column(channel, quantity),
            Series::Tachometer(tachometer) => tachometer.name().to_string(),
        }
    }

    fn unit(self) -> &'static str {
        match self {
            Series::Body(_, quantity) => bearing_table::quantity_unit(quantity).symbol,
            Series::Tachometer(tachometer) => tachometer.unit(),
        }
    }
}

/// Keeps the chosen series of one simulation in memory.
#[derive(Debug, Clone)]
pub struct SeriesRecorder {
    selected: Vec<Series>,
    time: Vec<f64>,
    columns: Vec<Vec<f64>>,
    /// The shaft's motion and the sample interval (s) of the case being
    /// recorded, for the tachometer channels ([`Self::start_case`]).
    shaft: Option<(ShaftMotion, f64)>,
}

impl SeriesRecorder {
    /// Records `selected` series; every body series when `selected` is
    /// empty.
    pub fn new(selected: &[Series]) -> Self {
        let selected: Vec<Series> = if selected.is_empty() {
            all_series().map(|(c, q)| Series::Body(c, q)).collect()
        } else {
            selected.to_vec()
        };
        let columns = vec![Vec::new(); selected.len()];
        Self {
            selected,
            time: Vec::new(),
            columns,
            shaft: None,
        }
    }

    /// Forgets what was recorded and readies the tachometer channels for
    /// `case`; a recorder never told its case records NaN in them.
    pub fn start_case(&mut self, case: &Case) {
        self.clear();
        self.shaft = Some((case.shaft_motion(), 1.0 / case.recording.sample_rate));
    }

    /// Forgets what was recorded, keeping the allocations.
    pub fn clear(&mut self) {
        self.time.clear();
        self.columns.iter_mut().for_each(Vec::clear);
    }

    pub fn len(&self) -> usize {
        self.time.len()
    }

    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    pub fn time(&self) -> &[f64] {
        &self.time
    }

    /// The recorded values of one body series, if it was selected.
    pub fn series(&self, channel: Channel, quantity: Quantity) -> Option<&[f64]> {
        self.values(Series::Body(channel, quantity))
    }

    /// The recorded values of one series, if it was selected.
    pub fn values(&self, series: Series) -> Option<&[f64]> {
        self.selected
            .iter()
            .position(|&s| s == series)
            .map(|i| self.columns[i].as_slice())
    }

    /// The recorded series as one record batch: `t_s`, then each series,
    /// SI, with its unit in the field metadata and `metadata` in the
    /// schema's. The values move into the batch; nothing is copied.
    pub fn into_batch(self, metadata: &[(String, String)]) -> Result<RecordBatch, SeriesError> {
        let mut fields = vec![unit_field("t_s", bearing_case::units::S.symbol)];
        let mut arrays: Vec<ArrayRef> = vec![Arc::new(Float64Array::from(self.time))];
        for (&series, values) in self.selected.iter().zip(self.columns) {
            fields.push(unit_field(&series.column(), series.unit()));
            arrays.push(Arc::new(Float64Array::from(values)));
        }
        // In the Arrow schema too: pyarrow and polars show that one.
        let schema = Arc::new(
            Schema::new(fields).with_metadata(metadata.iter().cloned().collect::<HashMap<_, _>>()),
        );
        Ok(RecordBatch::try_new(schema, arrays)?)
    }

    /// Writes `t_s` and every recorded series to a Parquet file; `metadata`
    /// goes into the file's key-value metadata.
    pub fn write_parquet(
        &self,
        path: &Path,
        metadata: &[(String, String)],
    ) -> Result<(), SeriesError> {
        let batch = self.clone().into_batch(metadata)?;
        let schema = batch.schema();
        let key_values = metadata
            .iter()
            .map(|(k, v)| KeyValue::new(k.clone(), v.clone()))
            .collect();
        let properties = WriterProperties::builder()
            .set_compression(Compression::ZSTD(ZstdLevel::try_new(3)?))
            .set_key_value_metadata(Some(key_values))
            .build();
        // Write beside the target and rename, so a reader never sees half a file.
        let temporary = path.with_extension("parquet.tmp");
        let file =
            std::fs::File::create(&temporary).map_err(|e| SeriesError::Io(temporary.clone(), e))?;
        let mut writer = ArrowWriter::try_new(file, schema, Some(properties))?;
        writer.write(&batch)?;
        writer.close()?;
        std::fs::rename(&temporary, path).map_err(|e| SeriesError::Io(path.to_path_buf(), e))?;
        Ok(())
    }
}

impl SampleSink for SeriesRecorder {
    fn record(&mut self, _index: usize, t: f64, sample: &Sample) {
        self.time.push(t);
        for (&series, column) in self.selected.iter().zip(&mut self.columns) {
            column.push(match (series, &self.shaft) {
                (Series::Body(channel, quantity), _) => sample.get(channel, quantity),
                (Series::Tachometer(tachometer), Some((motion, interval))) => {
                    tachometer.value(motion, t, *interval)
                }
                (Series::Tachometer(_), None) => f64::NAN,
            });
        }
    }
}

/// Every series, channel-major.
pub fn all_series() -> impl Iterator<Item = (Channel, Quantity)> {
    Channel::ALL
        .into_iter()
        .flat_map(|c| Quantity::ALL.into_iter().map(move |q| (c, q)))
}

/// `pedestal_y_acceleration`: the column name of a series.
pub fn series_column(channel: Channel, quantity: Quantity) -> String {
    format!("{}_{}", channel.name(), quantity.name())
}

/// Parses `pedestal_y_acceleration` back; also accepts `pedestal_y` alone,
/// meaning all three quantities, and the tachometer channels
/// (`shaft_speed_rad_per_s`, `keyphasor`).
pub fn parse_series(name: &str) -> Option<Vec<Series>> {
    if let Some(tachometer) = Tachometer::from_name(name) {
        return Some(vec![Series::Tachometer(tachometer)]);
    }
    if let Some(channel) = Channel::from_name(name) {
        return Some(
            Quantity::ALL
                .into_iter()
                .map(|q| Series::Body(channel, q))
                .collect(),
        );
    }
    let (channel, quantity) = name.rsplit_once('_')?;
    Some(vec![Series::Body(
        Channel::from_name(channel)?,
        Quantity::from_name(quantity)?,
    )])
}

/// What an unknown series name is told: the names there are.
pub fn known_series() -> String {
    format!(
        "use a channel ({}) optionally followed by _displacement, _velocity or _acceleration, or a tachometer channel ({})",
        Channel::ALL.map(|c| c.name()).join(", "),
        Tachometer::ALL.map(|c| c.name()).join(", ")
    )
}

/// Series named as `bearing simulate --channels` takes them, each by
/// [`parse_series`], in the order given; an unknown name is an error that
/// says which names are known.
pub fn parse_series_list(names: &[impl AsRef<str>]) -> Result<Vec<Series>, String> {
    let mut selected = Vec::new();
    for name in names {
        let name = name.as_ref();
        selected.extend(
            parse_series(name)
                .ok_or_else(|| format!("unknown series `{name}`; {}", known_series()))?,
        );
    }
    Ok(selected)
}

fn unit_field(name: &str, unit: &str) -> Field {
    Field::new(name, DataType::Float64, false)
        .with_metadata(HashMap::from([("unit".to_string(), unit.to_string())]))
}

#[derive(Debug, thiserror::Error)]
pub enum SeriesError {
    #[error("{0}: {1}")]
    Io(std::path::PathBuf, #[source] std::io::Error),
    #[error(transparent)]
    Parquet(#[from] parquet::errors::ParquetError),
    #[error(transparent)]
    Arrow(#[from] arrow_schema::ArrowError),
}
