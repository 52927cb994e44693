//! Integration tests of the gw-record sinks.

use std::fs::File;
use std::path::Path;

use gw_record::{
    temp_path, write_atomic, write_json_atomic, ChannelInfo, CsvSink, MemorySink, MultiSink,
    ParquetSink, RecordError, Sink, Table, META_CHANNELS_KEY, META_RUN_KEY, PARQUET_CREATED_BY,
};
use parquet::column::reader::ColumnReader;
use parquet::file::reader::{FileReader, SerializedFileReader};

fn channels() -> Vec<ChannelInfo> {
    vec![
        ChannelInfo::new("time", "s", "simulation time"),
        ChannelInfo::new("Luff angle", "deg", "luffing angle, tip up positive"),
        ChannelInfo::new("Tip error norm", "m", "|p_tip - p_ref|"),
        ChannelInfo::new("Luff tot sp", "%", "total luffing valve set point"),
        ChannelInfo::new("Mode", "-", "AMC mode"),
        ChannelInfo::new("Odd, \"quoted\" name", "l/min", "needs CSV quoting"),
    ]
}

/// Rows with awkward values: signed zeros, extremes, subnormals, non-round fractions, NaN, inf.
fn rows() -> Vec<Vec<f64>> {
    let specials = [
        0.0,
        -0.0,
        1e300,
        -1.7976931348623157e308,
        5e-324,
        2.2250738585072014e-308,
        1e-7,
        0.1 + 0.2,
        -123456.789,
        9_999_999_999_999_998.0,
        1e16,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        std::f64::consts::PI,
    ];
    (0..200)
        .map(|i| {
            let t = i as f64 * 0.02;
            vec![
                t,
                9.0 * (0.7 * t).sin(),
                specials[i % specials.len()],
                -specials[(i * 7) % specials.len()],
                (i % 3) as f64,
                1.0 / (i as f64 + 1.0),
            ]
        })
        .collect()
}

fn write_all(sink: &mut dyn Sink, chans: &[ChannelInfo], rows: &[Vec<f64>]) {
    sink.begin(chans).unwrap();
    for r in rows {
        sink.row(r).unwrap();
    }
    sink.finish().unwrap();
}

fn same_bits(a: &[f64], b: &[f64]) {
    assert_eq!(a.len(), b.len());
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        // CSV writes every NaN as `NaN`: the sign and payload of a NaN are not kept.
        if x.is_nan() && y.is_nan() {
            continue;
        }
        assert_eq!(x.to_bits(), y.to_bits(), "row {i}: {x:?} vs {y:?}");
    }
}

#[test]
fn csv_round_trip_is_bit_identical() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("log.csv");
    let chans = channels();
    let rows = rows();
    let mut sink = CsvSink::create(&path).unwrap();
    write_all(&mut sink, &chans, &rows);
    assert!(path.exists());
    assert!(!temp_path(&path).exists());

    let table = Table::read_csv(&path).unwrap();
    assert_eq!(table.len(), rows.len());
    for (i, c) in chans.iter().enumerate() {
        assert_eq!(table.channels[i].name, c.name);
        assert_eq!(table.channels[i].unit, c.unit);
        let expected: Vec<f64> = rows.iter().map(|r| r[i]).collect();
        same_bits(table.column(&c.name).unwrap(), &expected);
    }
    assert!(
        table.column("Luff angle [deg]").is_none(),
        "lookup is by name"
    );
    assert!(table.column("nope").is_none());
}

#[test]
fn csv_header_and_number_format() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("log.csv");
    let mut sink = CsvSink::create(&path).unwrap();
    write_all(
        &mut sink,
        &channels(),
        &[vec![0.0, -0.0, f64::NAN, 1e-7, 3.0, 0.1]],
    );
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(
        text,
        "time [s],Luff angle [deg],Tip error norm [m],Luff tot sp [%],Mode [-],\
         \"Odd, \"\"quoted\"\" name [l/min]\"\n\
         0,-0,NaN,1e-7,3,0.1\n"
    );
}

#[test]
fn dropped_without_finish_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("a.csv");
    let pq = dir.path().join("a.parquet");
    {
        let mut s = CsvSink::create(&csv).unwrap();
        s.begin(&channels()).unwrap();
        for r in rows() {
            s.row(&r).unwrap();
        }
        assert!(temp_path(&csv).exists());
    }
    {
        let mut s = ParquetSink::create(&pq).unwrap().with_row_group_rows(16);
        s.begin(&channels()).unwrap();
        for r in rows() {
            s.row(&r).unwrap();
        }
        assert!(temp_path(&pq).exists());
    }
    {
        let _unbegun = ParquetSink::create(&pq).unwrap();
    }
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn wrong_row_length_and_order_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let chans = channels();
    let mut sinks: Vec<Box<dyn Sink>> = vec![
        Box::new(CsvSink::create(dir.path().join("x.csv")).unwrap()),
        Box::new(ParquetSink::create(dir.path().join("x.parquet")).unwrap()),
        Box::new(MemorySink::new()),
        Box::new(MemorySink::with_max_rows(4)),
    ];
    for s in &mut sinks {
        assert!(matches!(s.row(&[1.0]), Err(RecordError::State { .. })));
        assert!(matches!(s.finish(), Err(RecordError::State { .. })));
        s.begin(&chans).unwrap();
        assert!(matches!(s.begin(&chans), Err(RecordError::State { .. })));
        match s.row(&[1.0, 2.0]) {
            Err(RecordError::RowLength { expected, got, .. }) => {
                assert_eq!((expected, got), (chans.len(), 2));
            }
            other => panic!("expected RowLength, got {other:?}"),
        }
        let err = s.row(&[0.0; 7]).unwrap_err();
        assert!(err.to_string().contains("7 values, expected 6"), "{err}");
        s.row(&[0.0; 6]).unwrap();
        s.finish().unwrap();
        assert!(s.row(&[0.0; 6]).is_err());
        assert!(s.finish().is_err());
    }
}

#[test]
fn bad_channel_lists_are_rejected() {
    let mut m = MemorySink::new();
    assert!(matches!(m.begin(&[]), Err(RecordError::Channels { .. })));
    let dup = [
        ChannelInfo::new("a", "m", ""),
        ChannelInfo::new("a", "s", ""),
    ];
    assert!(matches!(m.begin(&dup), Err(RecordError::Channels { .. })));
}

/// What a Parquet file holds: column names, columns, key-value metadata, `created_by`.
type ParquetContents = (
    Vec<String>,
    Vec<Vec<f64>>,
    Vec<(String, Option<String>)>,
    String,
);

fn read_parquet(path: &Path) -> ParquetContents {
    let reader = SerializedFileReader::new(File::open(path).unwrap()).unwrap();
    let meta = reader.metadata();
    let fm = meta.file_metadata();
    let names: Vec<String> = fm
        .schema_descr()
        .columns()
        .iter()
        .map(|c| c.name().to_string())
        .collect();
    let kv = fm
        .key_value_metadata()
        .map(|kv| {
            kv.iter()
                .map(|k| (k.key.clone(), k.value.clone()))
                .collect()
        })
        .unwrap_or_default();
    let mut cols = vec![Vec::new(); names.len()];
    for rg in 0..meta.num_row_groups() {
        let rgr = reader.get_row_group(rg).unwrap();
        let n = rgr.metadata().num_rows() as usize;
        for (j, col) in cols.iter_mut().enumerate() {
            match rgr.get_column_reader(j).unwrap() {
                ColumnReader::DoubleColumnReader(mut r) => {
                    let mut vals = Vec::new();
                    let (recs, _, _) = r.read_records(n, None, None, &mut vals).unwrap();
                    assert_eq!(recs, n);
                    col.extend(vals);
                }
                _ => panic!("column {j} is not DOUBLE"),
            }
        }
    }
    (names, cols, kv, fm.created_by().unwrap_or("").to_string())
}

#[test]
fn parquet_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("log.parquet");
    let chans = channels();
    let rows = rows();
    let run = r#"{"scenario":"quayside roll","dt_s":0.001}"#;
    // Small row groups so several (and a partial last one) are written.
    let mut sink = ParquetSink::create(&path)
        .unwrap()
        .with_row_group_rows(64)
        .with_run_metadata(run);
    write_all(&mut sink, &chans, &rows);
    assert!(!temp_path(&path).exists());

    let (names, cols, kv, created_by) = read_parquet(&path);
    let headers: Vec<String> = chans.iter().map(ChannelInfo::header).collect();
    assert_eq!(names, headers);
    for (i, col) in cols.iter().enumerate() {
        let expected: Vec<f64> = rows.iter().map(|r| r[i]).collect();
        same_bits(col, &expected);
    }
    assert_eq!(created_by, PARQUET_CREATED_BY);
    let get = |k: &str| {
        kv.iter()
            .find(|(key, _)| key == k)
            .and_then(|(_, v)| v.clone())
            .unwrap_or_else(|| panic!("no {k}"))
    };
    assert_eq!(get(META_RUN_KEY), run);
    let meta: serde_json::Value = serde_json::from_str(&get(META_CHANNELS_KEY)).unwrap();
    let arr = meta.as_array().unwrap();
    assert_eq!(arr.len(), chans.len());
    assert_eq!(arr[1]["column"], "Luff angle [deg]");
    assert_eq!(arr[1]["name"], "Luff angle");
    assert_eq!(arr[1]["unit"], "deg");
    assert_eq!(arr[1]["description"], "luffing angle, tip up positive");
}

#[test]
fn parquet_without_rows_is_valid() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("empty.parquet");
    let mut s = ParquetSink::create(&path).unwrap();
    write_all(&mut s, &channels(), &[]);
    let (names, cols, _, _) = read_parquet(&path);
    assert_eq!(names.len(), 6);
    assert!(cols.iter().all(Vec::is_empty));
}

#[test]
fn output_is_deterministic() {
    let dir = tempfile::tempdir().unwrap();
    let chans = channels();
    let rows = rows();
    let mut bytes = Vec::new();
    for i in 0..2 {
        let csv = dir.path().join(format!("{i}.csv"));
        let pq = dir.path().join(format!("{i}.parquet"));
        let mut c = CsvSink::create(&csv).unwrap();
        write_all(&mut c, &chans, &rows);
        let mut p = ParquetSink::create(&pq)
            .unwrap()
            .with_row_group_rows(50)
            .with_run_metadata("{}");
        write_all(&mut p, &chans, &rows);
        bytes.push((std::fs::read(&csv).unwrap(), std::fs::read(&pq).unwrap()));
    }
    assert!(bytes[0] == bytes[1]);
}

#[test]
fn memory_sink_keeps_everything_without_limit() {
    let mut m = MemorySink::new();
    write_all(&mut m, &channels(), &rows());
    assert_eq!(m.table().len(), 200);
    assert_eq!(m.stride(), 1);
    let t = m.into_table();
    same_bits(
        t.column("time").unwrap(),
        &rows().iter().map(|r| r[0]).collect::<Vec<_>>(),
    );
}

#[test]
fn memory_sink_decimation() {
    let chans = [
        ChannelInfo::new("time", "s", ""),
        ChannelInfo::new("i", "-", ""),
    ];
    for (max, n) in [
        (100usize, 10_000u64),
        (7, 1000),
        (1000, 999),
        (1000, 540_000),
        (1, 50),
    ] {
        let mut m = MemorySink::with_max_rows(max);
        m.begin(&chans).unwrap();
        let mut peak = 0;
        for i in 0..n {
            m.row(&[i as f64 * 0.02, i as f64]).unwrap();
            peak = peak.max(m.table().len());
        }
        m.finish().unwrap();
        assert!(peak <= max, "max {max}: peak {peak}");
        let idx = m.table().column("i").unwrap();
        assert_eq!(idx[0], 0.0, "first row kept");
        if n as usize > max && max > 1 {
            assert!(idx.len() * 2 >= max, "max {max}: only {} rows", idx.len());
        }
        if idx.len() > 1 {
            let k = idx[1] - idx[0];
            assert_eq!(k, m.stride() as f64);
            assert!(idx.windows(2).all(|w| w[1] - w[0] == k), "evenly spaced");
            // The last kept row is the last multiple of k that arrived.
            assert!(*idx.last().unwrap() + k >= n as f64);
        }
    }
}

#[test]
fn multi_sink_fans_out() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("m.csv");
    let mut mem = MemorySink::new();
    let mut dec = MemorySink::with_max_rows(10);
    {
        let mut multi = MultiSink::new()
            .with(&mut mem)
            .with(&mut dec)
            .with(CsvSink::create(&path).unwrap());
        write_all(&mut multi, &channels(), &rows());
        assert!(multi.row(&[1.0]).is_err());
    }
    assert_eq!(mem.table().len(), 200);
    assert!(dec.table().len() <= 10);
    let back = Table::read_csv(&path).unwrap();
    let mem = mem.into_table();
    assert_eq!(back.channels.len(), mem.channels.len());
    for (a, b) in back.columns.iter().zip(&mem.columns) {
        same_bits(a, b);
    }
}

#[test]
fn atomic_writes() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("summary.json");
    std::fs::write(&path, "old").unwrap();
    let v = serde_json::json!({"max_tip_error_m": 0.012, "name": "run"});
    write_json_atomic(&path, &v).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.ends_with("}\n"));
    assert!(text.contains("\n  \"max_tip_error_m\": 0.012"));
    assert_eq!(serde_json::from_str::<serde_json::Value>(&text).unwrap(), v);
    write_atomic(&path, b"raw").unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), b"raw");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);

    let missing = dir.path().join("no/such/dir/x.json");
    let err = write_atomic(&missing, b"x").unwrap_err();
    assert!(matches!(err, RecordError::Io { .. }));
    assert!(err.to_string().contains("no/such/dir"), "{err}");
}

#[test]
fn read_csv_reports_bad_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.csv");
    std::fs::write(&path, "time [s],x [m]\n0,1\n0.1,abc\n").unwrap();
    match Table::read_csv(&path) {
        Err(RecordError::Parse { line, what, .. }) => {
            assert_eq!(line, 3);
            assert!(what.contains("abc") && what.contains("\"x\""), "{what}");
        }
        other => panic!("{other:?}"),
    }
}
