//! Streaming Parquet output (low-level writer, no Arrow).

use std::fs::File;
use std::path::Path;
use std::sync::Arc;

use parquet::basic::{Compression, Encoding, Repetition, Type as PhysicalType};
use parquet::data_type::DoubleType;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::{WriterProperties, WriterVersion};
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;

use crate::atomic::TempFile;
use crate::channel::{check_len, validate_channels, Phase};
use crate::{ChannelInfo, RecordError, Sink};

/// Default number of rows per Parquet row group. With the 150 channels of the built-in model a
/// row group buffers 8 192 × 150 × 8 B ≈ 10 MB (65 536 rows held 79 MB, most of a 3-hour sea
/// state's peak memory); a row group of 8 192 rows is still large enough for column-wise reads
/// and Snappy compression.
pub const DEFAULT_ROW_GROUP_ROWS: usize = 8_192;

/// Key-value metadata key of the per-column description: a JSON array with one object
/// `{"column": "<header>", "name": …, "unit": …, "description": …}` per column, in column order.
pub const META_CHANNELS_KEY: &str = "gangway.channels";

/// Key-value metadata key of the caller-supplied run description (a JSON string, see
/// [`ParquetSink::with_run_metadata`]).
pub const META_RUN_KEY: &str = "gangway.run";

/// The fixed `created_by` string written into every Parquet file (no timestamps, no random ids,
/// so identical rows give identical bytes).
pub const PARQUET_CREATED_BY: &str = concat!("gw-record ", env!("CARGO_PKG_VERSION"));

/// Streams a run log to a Parquet file.
///
/// The schema has one `REQUIRED DOUBLE` column per channel, named by its header
/// `name [unit]`. Rows are buffered column-wise and written in row groups of
/// [`DEFAULT_ROW_GROUP_ROWS`] rows (see [`ParquetSink::with_row_group_rows`]), so memory stays
/// bounded. Pages are PLAIN encoded (no dictionary) and Snappy compressed. The file's
/// key-value metadata holds [`META_CHANNELS_KEY`] (units and descriptions) and, when given,
/// [`META_RUN_KEY`].
///
/// Like [`CsvSink`](crate::CsvSink) the file is written to `<path>.tmp` and renamed to `path`
/// in [`Sink::finish`]; dropping the sink unfinished removes the temporary file.
pub struct ParquetSink {
    // Field order matters: the writer (and its file) is dropped before the guard removes the
    // temporary file.
    writer: Option<SerializedFileWriter<File>>,
    file: Option<File>,
    guard: TempFile,
    buffers: Vec<Vec<f64>>,
    row_group_rows: usize,
    run_metadata: Option<String>,
    phase: Phase,
    rows: u64,
    label: String,
}

impl std::fmt::Debug for ParquetSink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ParquetSink")
            .field("path", &self.guard.dest)
            .field("row_group_rows", &self.row_group_rows)
            .field("rows", &self.rows)
            .finish_non_exhaustive()
    }
}

impl ParquetSink {
    /// Creates `<path>.tmp` (truncating it) for writing; the file appears at `path` only when
    /// [`Sink::finish`] succeeds.
    pub fn create(path: impl AsRef<Path>) -> Result<Self, RecordError> {
        let path = path.as_ref();
        let (guard, file) = TempFile::create(path)?;
        Ok(ParquetSink {
            writer: None,
            file: Some(file),
            guard,
            buffers: Vec::new(),
            row_group_rows: DEFAULT_ROW_GROUP_ROWS,
            run_metadata: None,
            phase: Phase::Created,
            rows: 0,
            label: path.display().to_string(),
        })
    }

    /// Sets the number of rows per row group (at least 1; default [`DEFAULT_ROW_GROUP_ROWS`]).
    /// Takes effect only before [`Sink::begin`].
    pub fn with_row_group_rows(mut self, rows: usize) -> Self {
        if self.phase == Phase::Created {
            self.row_group_rows = rows.max(1);
        }
        self
    }

    /// Sets the run description stored under [`META_RUN_KEY`] (builder style). `json` should
    /// be a JSON document (e.g. the scenario and model parameters); it is stored verbatim.
    pub fn with_run_metadata(mut self, json: impl Into<String>) -> Self {
        self.run_metadata = Some(json.into());
        self
    }

    /// Sets or replaces the run description stored under [`META_RUN_KEY`]. May be called at any
    /// time before [`Sink::finish`] (metadata goes into the footer), e.g. with results known
    /// only at the end of the run.
    pub fn set_run_metadata(&mut self, json: impl Into<String>) {
        self.run_metadata = Some(json.into());
    }

    /// The final path of the file.
    pub fn path(&self) -> &Path {
        &self.guard.dest
    }

    /// Number of data rows received so far.
    pub fn rows_written(&self) -> u64 {
        self.rows
    }

    fn pq_err(&self, source: parquet::errors::ParquetError) -> RecordError {
        RecordError::Parquet {
            path: self.guard.tmp.clone(),
            source,
        }
    }

    fn flush_row_group(&mut self) -> Result<(), RecordError> {
        if self.buffers.first().is_none_or(Vec::is_empty) {
            return Ok(());
        }
        let writer = self
            .writer
            .as_mut()
            .expect("Parquet writer present while begun");
        let res = (|| {
            let mut rg = writer.next_row_group()?;
            for buf in &self.buffers {
                let mut col = rg
                    .next_column()?
                    .expect("one Parquet column per channel buffer");
                col.typed::<DoubleType>().write_batch(buf, None, None)?;
                col.close()?;
            }
            rg.close()?;
            Ok(())
        })();
        res.map_err(|e| self.pq_err(e))?;
        for buf in &mut self.buffers {
            buf.clear();
        }
        Ok(())
    }
}

impl Sink for ParquetSink {
    fn begin(&mut self, channels: &[ChannelInfo]) -> Result<(), RecordError> {
        self.phase.check_begin(&self.label)?;
        validate_channels(&self.label, channels)?;
        let file = self
            .file
            .take()
            .expect("Parquet temp file present before begin");
        let row_group_rows = self.row_group_rows;
        let build = move || -> parquet::errors::Result<SerializedFileWriter<File>> {
            let mut fields = Vec::with_capacity(channels.len());
            for c in channels {
                let t = Type::primitive_type_builder(&c.header(), PhysicalType::DOUBLE)
                    .with_repetition(Repetition::REQUIRED)
                    .build()?;
                fields.push(Arc::new(t));
            }
            let schema = Type::group_type_builder("gangway_log")
                .with_fields(fields)
                .build()?;
            let props = WriterProperties::builder()
                .set_created_by(PARQUET_CREATED_BY.to_string())
                .set_writer_version(WriterVersion::PARQUET_1_0)
                .set_compression(Compression::SNAPPY)
                .set_dictionary_enabled(false)
                .set_encoding(Encoding::PLAIN)
                .set_max_row_group_row_count(Some(row_group_rows))
                .build();
            SerializedFileWriter::new(file, Arc::new(schema), Arc::new(props))
        };
        let mut writer = build().map_err(|e| self.pq_err(e))?;
        let meta: Vec<serde_json::Value> = channels
            .iter()
            .map(|c| {
                serde_json::json!({
                    "column": c.header(),
                    "name": c.name,
                    "unit": c.unit,
                    "description": c.description,
                })
            })
            .collect();
        writer.append_key_value_metadata(KeyValue::new(
            META_CHANNELS_KEY.to_string(),
            serde_json::Value::Array(meta).to_string(),
        ));
        self.writer = Some(writer);
        self.buffers = (0..channels.len())
            .map(|_| Vec::with_capacity(self.row_group_rows.min(DEFAULT_ROW_GROUP_ROWS)))
            .collect();
        self.phase = Phase::Begun;
        Ok(())
    }

    fn row(&mut self, values: &[f64]) -> Result<(), RecordError> {
        self.phase.check_row(&self.label)?;
        check_len(&self.label, self.rows, self.buffers.len(), values.len())?;
        for (buf, &v) in self.buffers.iter_mut().zip(values) {
            buf.push(v);
        }
        self.rows += 1;
        if self.buffers[0].len() >= self.row_group_rows {
            self.flush_row_group()?;
        }
        Ok(())
    }

    fn finish(&mut self) -> Result<(), RecordError> {
        self.phase.check_finish(&self.label)?;
        self.phase = Phase::Finished;
        self.flush_row_group()?;
        let mut writer = self
            .writer
            .take()
            .expect("Parquet writer present while begun");
        if let Some(run) = self.run_metadata.take() {
            writer.append_key_value_metadata(KeyValue::new(META_RUN_KEY.to_string(), run));
        }
        let file = writer.into_inner().map_err(|e| self.pq_err(e))?;
        self.guard.commit(file)
    }
}
