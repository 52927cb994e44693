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
    writer: Option<File>,
    guard: TempFile,
    phase: Phase,
    n_channels: usize,
    rows: u64,
    scratch: String,
    /// Rows laid out as bytes, written to the file when [`BUFFER_BYTES`] are reached: numbers
    /// never need CSV quoting, so the rows bypass the `csv` writer's per-byte quoting state
    /// machine (same bytes, a fraction of the work).
    lines: Vec<u8>,
    label: String,
}

impl CsvSink {
    /// Creates `<path>.tmp` (truncating it) for writing; the log appears at `path` only when
    /// [`Sink::finish`] succeeds.
    pub fn create(path: impl AsRef<Path>) -> Result<Self, RecordError> {
        let path = path.as_ref();
        let (guard, file) = TempFile::create(path)?;
        Ok(CsvSink {
            writer: Some(file),
            guard,
            phase: Phase::Created,
            n_channels: 0,
            rows: 0,
            scratch: String::with_capacity(32),
            lines: Vec::with_capacity(BUFFER_BYTES + 8 * 1024),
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

    fn writer(&mut self) -> &mut File {
        // Present until finish(), and every caller checks the phase first.
        self.writer
            .as_mut()
            .expect("CSV writer present before finish")
    }

    fn tmp(&self) -> PathBuf {
        self.guard.tmp.clone()
    }

    fn io_err(&self, action: &'static str, source: std::io::Error) -> RecordError {
        RecordError::Io {
            path: self.tmp(),
            action,
            source,
        }
    }

    /// Writes the buffered rows to the file (after the header, which the csv writer flushed).
    fn write_lines(&mut self) -> Result<(), RecordError> {
        use std::io::Write as _;
        if self.lines.is_empty() {
            return Ok(());
        }
        let lines = std::mem::take(&mut self.lines);
        let res = self.writer().write_all(&lines);
        self.lines = lines;
        self.lines.clear();
        res.map_err(|e| self.io_err("write", e))
    }
}

impl Sink for CsvSink {
    fn begin(&mut self, channels: &[ChannelInfo]) -> Result<(), RecordError> {
        self.phase.check_begin(&self.label)?;
        validate_channels(&self.label, channels)?;
        let headers: Vec<String> = channels.iter().map(ChannelInfo::header).collect();
        // the header through the csv writer (quoted where CSV needs it), the rows past it
        let mut w = csv::WriterBuilder::new()
            .terminator(csv::Terminator::Any(b'\n'))
            .from_writer(Vec::new());
        let res = w.write_record(&headers);
        res.map_err(|e| self.csv_err(e))?;
        let header = w
            .into_inner()
            .map_err(|e| self.io_err("write", e.into_error()))?;
        self.lines.extend_from_slice(&header);
        self.n_channels = channels.len();
        self.phase = Phase::Begun;
        Ok(())
    }

    fn row(&mut self, values: &[f64]) -> Result<(), RecordError> {
        self.phase.check_row(&self.label)?;
        check_len(&self.label, self.rows, self.n_channels, values.len())?;
        let mut scratch = std::mem::take(&mut self.scratch);
        for &v in values {
            scratch.clear();
            format_value(v, &mut scratch);
            self.lines.extend_from_slice(scratch.as_bytes());
            self.lines.push(b',');
        }
        self.scratch = scratch;
        // the last separator becomes the line end (at least one channel: validate_channels)
        if let Some(last) = self.lines.last_mut() {
            *last = b'\n';
        }
        if self.lines.len() >= BUFFER_BYTES {
            self.write_lines()?;
        }
        self.rows += 1;
        Ok(())
    }

    fn finish(&mut self) -> Result<(), RecordError> {
        self.phase.check_finish(&self.label)?;
        self.write_lines()?;
        self.phase = Phase::Finished;
        let file = self
            .writer
            .take()
            .expect("CSV writer present before finish");
        self.guard.commit(file)
    }
}
