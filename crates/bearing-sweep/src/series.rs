//! Recorded time series to Parquet: one column per channel and quantity
//! plus `t_s`, SI units, with the case's labels in the file's key-value
//! metadata so a data set of many files stays self-describing.

use arrow_array::{ArrayRef, Float64Array, RecordBatch};
use arrow_schema::{DataType, Field, Schema};
use bearing_dynamics::{Channel, Quantity, Sample, SampleSink};
use parquet::arrow::ArrowWriter;
use parquet::basic::{Compression, ZstdLevel};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

/// Keeps the chosen series of one simulation in memory.
#[derive(Debug, Clone)]
pub struct SeriesRecorder {
    selected: Vec<(Channel, Quantity)>,
    time: Vec<f64>,
    columns: Vec<Vec<f64>>,
}

impl SeriesRecorder {
    /// Records `selected` series; every series when `selected` is empty.
    pub fn new(selected: &[(Channel, Quantity)]) -> Self {
        let selected: Vec<(Channel, Quantity)> = if selected.is_empty() {
            all_series().collect()
        } else {
            selected.to_vec()
        };
        let columns = vec![Vec::new(); selected.len()];
        Self {
            selected,
            time: Vec::new(),
            columns,
        }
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

    /// The recorded values of one series, if it was selected.
    pub fn series(&self, channel: Channel, quantity: Quantity) -> Option<&[f64]> {
        self.selected
            .iter()
            .position(|&s| s == (channel, quantity))
            .map(|i| self.columns[i].as_slice())
    }

    /// The recorded series as one record batch: `t_s`, then each series,
    /// SI, with its unit in the field metadata and `metadata` in the
    /// schema's. The values move into the batch; nothing is copied.
    pub fn into_batch(self, metadata: &[(String, String)]) -> Result<RecordBatch, SeriesError> {
        let mut fields = vec![unit_field("t_s", bearing_case::units::S.symbol)];
        let mut arrays: Vec<ArrayRef> = vec![Arc::new(Float64Array::from(self.time))];
        for (&(channel, quantity), values) in self.selected.iter().zip(self.columns) {
            fields.push(unit_field(
                &series_column(channel, quantity),
                bearing_table::quantity_unit(quantity).symbol,
            ));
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
        for (&(channel, quantity), column) in self.selected.iter().zip(&mut self.columns) {
            column.push(sample.get(channel, quantity));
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
/// meaning all three quantities.
pub fn parse_series(name: &str) -> Option<Vec<(Channel, Quantity)>> {
    if let Some(channel) = Channel::from_name(name) {
        return Some(Quantity::ALL.into_iter().map(|q| (channel, q)).collect());
    }
    let (channel, quantity) = name.rsplit_once('_')?;
    Some(vec![(
        Channel::from_name(channel)?,
        Quantity::from_name(quantity)?,
    )])
}

/// Series named as `bearing simulate --channels` takes them, each by
/// [`parse_series`], in the order given; an unknown name is an error that
/// says which names are known.
pub fn parse_series_list(names: &[impl AsRef<str>]) -> Result<Vec<(Channel, Quantity)>, String> {
    let mut selected = Vec::new();
    for name in names {
        let name = name.as_ref();
        selected.extend(parse_series(name).ok_or_else(|| {
            format!(
                "unknown series `{name}`; use a channel ({}) optionally followed by _displacement, _velocity or _acceleration",
                Channel::ALL.map(|c| c.name()).join(", ")
            )
        })?);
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
