//! Streaming CSV output.

use std::fs::File;
use std::path::{Path, PathBuf};

use crate::atomic::TempFile;
use crate::channel::{check_len, format_value, validate_channels, Phase};
use crate::{ChannelInfo, RecordError, Sink};

/// Buffer size of the CSV writer [bytes].
const BUFFER_BYTES: usize = 256 * 1024;

/// Streams a run log to a CSV file.
///
/// The file has one header line of `name [unit]` strings (quoted where CSV needs it), then one
/// line per row, fields separated by `,`, lines ended by `\n`. Numbers are written by
/// [`format_value`]: shortest round-trip text, `NaN` for NaN.
///
/// Rows go (buffered) to `<path>.tmp`; [`Sink::finish`] renames it to `path`. Dropping the
/// sink without `finish` removes the temporary file.
#[derive(Debug)]
pub struct CsvSink {
    // Field order matters: the writer (and its file) is dropped before the guard removes the
    // temporary file.
    writer: Option<csv::Writer<File>>,
    guard: TempFile,
    phase: Phase,
    n_channels: usize,
    rows: u64,
    scratch: String,
    label: String,
}

impl CsvSink {
    /// Creates `<path>.tmp` (truncating it) for writing; the log appears at `path` only when
    /// [`Sink::finish`] succeeds.
    pub fn create(path: impl AsRef<Path>) -> Result<Self, RecordError> {
        let path = path.as_ref();
        let (guard, file) = TempFile::create(path)?;
        let writer = csv::WriterBuilder::new()
            .buffer_capacity(BUFFER_BYTES)
            .terminator(csv::Terminator::Any(b'\n'))
            .from_writer(file);
        Ok(CsvSink {
            writer: Some(writer),
            guard,
            phase: Phase::Created,
            n_channels: 0,
            rows: 0,
            scratch: String::with_capacity(32),
            label: path.display().to_string(),
        })
    }

    /// The final path of the log.
    pub fn path(&self) -> &Path {
        &self.guard.dest
    }

    /// Number of data rows written so far.
    pub fn rows_written(&self) -> u64 {
        self.rows
    }

    fn csv_err(&self, source: csv::Error) -> RecordError {
        RecordError::Csv {
            path: self.guard.tmp.clone(),
            source,
        }
    }

    fn writer(&mut self) -> &mut csv::Writer<File> {
        // Present until finish(), and every caller checks the phase first.
        self.writer
            .as_mut()
            .expect("CSV writer present before finish")
    }

    fn tmp(&self) -> PathBuf {
        self.guard.tmp.clone()
    }
}

impl Sink for CsvSink {
    fn begin(&mut self, channels: &[ChannelInfo]) -> Result<(), RecordError> {
        self.phase.check_begin(&self.label)?;
        validate_channels(&self.label, channels)?;
        let headers: Vec<String> = channels.iter().map(ChannelInfo::header).collect();
        let res = self.writer().write_record(&headers);
        res.map_err(|e| self.csv_err(e))?;
        self.n_channels = channels.len();
        self.phase = Phase::Begun;
        Ok(())
    }

    fn row(&mut self, values: &[f64]) -> Result<(), RecordError> {
        self.phase.check_row(&self.label)?;
        check_len(&self.label, self.rows, self.n_channels, values.len())?;
        let mut scratch = std::mem::take(&mut self.scratch);
        let mut res = Ok(());
        for &v in values {
            scratch.clear();
            format_value(v, &mut scratch);
            res = self.writer().write_field(scratch.as_bytes());
            if res.is_err() {
                break;
            }
        }
        if res.is_ok() {
            res = self.writer().write_record(None::<&[u8]>);
        }
        self.scratch = scratch;
        res.map_err(|e| self.csv_err(e))?;
        self.rows += 1;
        Ok(())
    }

    fn finish(&mut self) -> Result<(), RecordError> {
        self.phase.check_finish(&self.label)?;
        self.phase = Phase::Finished;
        let writer = self
            .writer
            .take()
            .expect("CSV writer present before finish");
        let tmp = self.tmp();
        let file = writer.into_inner().map_err(|e| RecordError::Io {
            path: tmp,
            action: "flush",
            source: e.into_error(),
        })?;
        self.guard.commit(file)
    }
}
