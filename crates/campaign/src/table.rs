//! The results table: one row per run, written as CSV and Parquet with the same columns.
//!
//! Column kinds: integers (ids, seed, `operable`), texts (key, names, status, limiting
//! criterion), numbers (everything else; missing values are empty in the CSV and null in
//! Parquet, +∞ utilisations `inf`). Numbers are written in Rust's shortest round-trip form
//! (`gw_record::format_value`), so the CSV parses back to the same bits. Both files are
//! byte-for-byte the same for the same rows (no timestamps; Parquet `created_by` fixed).

use std::path::Path;
use std::sync::Arc;

use parquet::basic::{Compression, Encoding, LogicalType, Repetition, Type as PhysicalType};
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::properties::{WriterProperties, WriterVersion};
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;

use crate::input::CampaignError;

/// The Parquet `created_by` of the results table.
pub const CREATED_BY: &str = concat!("gw-campaign ", env!("CARGO_PKG_VERSION"));

/// Kind of a column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// 64-bit integer.
    Int,
    /// 64-bit float.
    Float,
    /// UTF-8 text.
    Text,
}

/// One value.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// An integer.
    Int(i64),
    /// A number (`None`: missing).
    Float(Option<f64>),
    /// A text (`None`: missing).
    Text(Option<String>),
}

/// The results table.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ResultsTable {
    /// Column names and kinds.
    pub columns: Vec<(String, Kind)>,
    /// Rows, each with one value per column.
    pub rows: Vec<Vec<Value>>,
}

fn csv_text(s: &str, out: &mut String) {
    if s.contains([',', '"', '\n', '\r']) {
        out.push('"');
        out.push_str(&s.replace('"', "\"\""));
        out.push('"');
    } else {
        out.push_str(s);
    }
}

impl ResultsTable {
    /// Index of the column `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c.0 == name)
    }

    /// The number in column `name` of row `row` (`None` if missing or not a number).
    pub fn number(&self, row: usize, name: &str) -> Option<f64> {
        match self.rows.get(row)?.get(self.column(name)?)? {
            Value::Float(v) => *v,
            Value::Int(i) => Some(*i as f64),
            Value::Text(_) => None,
        }
    }

    /// The table as CSV text (header line, then one line per row, `\n` line ends).
    pub fn to_csv(&self) -> String {
        let mut s = String::new();
        for (i, (n, _)) in self.columns.iter().enumerate() {
            if i > 0 {
                s.push(',');
            }
            csv_text(n, &mut s);
        }
        s.push('\n');
        for r in &self.rows {
            for (i, v) in r.iter().enumerate() {
                if i > 0 {
                    s.push(',');
                }
                match v {
                    Value::Int(x) => s.push_str(&x.to_string()),
                    Value::Float(Some(x)) if !x.is_nan() => gw_record::format_value(*x, &mut s),
                    Value::Float(_) => {}
                    Value::Text(Some(t)) => csv_text(t, &mut s),
                    Value::Text(None) => {}
                }
            }
            s.push('\n');
        }
        s
    }

    /// The table as a Parquet file (one row group; PLAIN, Snappy).
    pub fn to_parquet(&self) -> Result<Vec<u8>, CampaignError> {
        let perr = |e: parquet::errors::ParquetError| {
            CampaignError::Output(format!("cannot write the Parquet results table: {e}"))
        };
        let mut fields = Vec::with_capacity(self.columns.len());
        for (name, kind) in &self.columns {
            let t = match kind {
                Kind::Int => Type::primitive_type_builder(name, PhysicalType::INT64)
                    .with_repetition(Repetition::REQUIRED)
                    .build(),
                Kind::Float => Type::primitive_type_builder(name, PhysicalType::DOUBLE)
                    .with_repetition(Repetition::OPTIONAL)
                    .build(),
                Kind::Text => Type::primitive_type_builder(name, PhysicalType::BYTE_ARRAY)
                    .with_repetition(Repetition::OPTIONAL)
                    .with_logical_type(Some(LogicalType::String))
                    .build(),
            }
            .map_err(perr)?;
            fields.push(Arc::new(t));
        }
        let schema = Type::group_type_builder("gw_campaign_results")
            .with_fields(fields)
            .build()
            .map_err(perr)?;
        let props = WriterProperties::builder()
            .set_created_by(CREATED_BY.to_string())
            .set_writer_version(WriterVersion::PARQUET_1_0)
            .set_compression(Compression::SNAPPY)
            .set_dictionary_enabled(false)
            .set_encoding(Encoding::PLAIN)
            .build();
        let mut buf: Vec<u8> = Vec::new();
        {
            let mut w = SerializedFileWriter::new(&mut buf, Arc::new(schema), Arc::new(props))
                .map_err(perr)?;
            let mut rg = w.next_row_group().map_err(perr)?;
            for (j, (_, kind)) in self.columns.iter().enumerate() {
                let mut col = rg
                    .next_column()
                    .map_err(perr)?
                    .ok_or_else(|| CampaignError::Output("Parquet writer lost a column".into()))?;
                match kind {
                    Kind::Int => {
                        let v: Vec<i64> = self
                            .rows
                            .iter()
                            .map(|r| match &r[j] {
                                Value::Int(x) => *x,
                                _ => 0,
                            })
                            .collect();
                        col.typed::<Int64Type>()
                            .write_batch(&v, None, None)
                            .map_err(perr)?;
                    }
                    Kind::Float => {
                        let mut v = Vec::new();
                        let mut def = Vec::with_capacity(self.rows.len());
                        for r in &self.rows {
                            match &r[j] {
                                Value::Float(Some(x)) if !x.is_nan() => {
                                    v.push(*x);
                                    def.push(1i16);
                                }
                                _ => def.push(0),
                            }
                        }
                        col.typed::<DoubleType>()
                            .write_batch(&v, Some(&def), None)
                            .map_err(perr)?;
                    }
                    Kind::Text => {
                        let mut v = Vec::new();
                        let mut def = Vec::with_capacity(self.rows.len());
                        for r in &self.rows {
                            match &r[j] {
                                Value::Text(Some(t)) => {
                                    v.push(ByteArray::from(t.as_str()));
                                    def.push(1i16);
                                }
                                _ => def.push(0),
                            }
                        }
                        col.typed::<ByteArrayType>()
                            .write_batch(&v, Some(&def), None)
                            .map_err(perr)?;
                    }
                }
                col.close().map_err(perr)?;
            }
            rg.close().map_err(perr)?;
            w.close().map_err(perr)?;
        }
        Ok(buf)
    }

    /// Writes `results.csv` and `results.parquet` into `dir`, atomically.
    pub fn write(&self, dir: &Path) -> Result<(), CampaignError> {
        let out = |e: gw_record::RecordError| CampaignError::Output(e.to_string());
        gw_record::write_atomic(dir.join("results.csv"), self.to_csv().as_bytes()).map_err(out)?;
        gw_record::write_atomic(dir.join("results.parquet"), &self.to_parquet()?).map_err(out)?;
        Ok(())
    }
}
