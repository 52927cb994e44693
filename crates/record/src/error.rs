//! The error type of this crate.

use std::path::PathBuf;

/// Everything that can go wrong while recording or reading back a run log.
///
/// Each variant names the file (or, for in-memory sinks, the sink) it concerns and what went
/// wrong.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// An I/O operation on a file failed.
    #[error("cannot {action} {}: {source}", path.display())]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// What was being done, e.g. `"create"`, `"write"`, `"rename to target"`.
        action: &'static str,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// Reading or writing CSV failed.
    #[error("CSV error in {}: {source}", path.display())]
    Csv {
        /// The CSV file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: csv::Error,
    },
    /// Writing Parquet failed.
    #[error("Parquet error in {}: {source}", path.display())]
    Parquet {
        /// The Parquet file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: parquet::errors::ParquetError,
    },
    /// Serialising JSON failed.
    #[error("JSON error for {}: {source}", path.display())]
    Json {
        /// The JSON file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: serde_json::Error,
    },
    /// A row did not have one value per channel.
    #[error("{sink}: row {row} has {got} values, expected {expected} (one per channel)")]
    RowLength {
        /// The sink: a file path or `"memory sink"`.
        sink: String,
        /// Zero-based index of the offending row.
        row: u64,
        /// Number of channels.
        expected: usize,
        /// Number of values given.
        got: usize,
    },
    /// The channel list given to [`Sink::begin`](crate::Sink::begin) is unusable.
    #[error("{sink}: bad channel list: {what}")]
    Channels {
        /// The sink: a file path or `"memory sink"`.
        sink: String,
        /// What is wrong, e.g. a duplicate name.
        what: String,
    },
    /// The sink's methods were called out of order (e.g. `row` before `begin`).
    #[error("{sink}: {what}")]
    State {
        /// The sink: a file path or `"memory sink"`.
        sink: String,
        /// What was called out of order.
        what: &'static str,
    },
    /// A CSV log could not be read back as a table.
    #[error("{}: line {line}: {what}", path.display())]
    Parse {
        /// The CSV file.
        path: PathBuf,
        /// One-based line number in the file.
        line: u64,
        /// What is wrong, e.g. a field that is not a number.
        what: String,
    },
}
