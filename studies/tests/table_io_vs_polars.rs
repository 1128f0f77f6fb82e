//! `table_io` against polars' own CSV and Parquet IO, while polars still has them: every committed
//! results.csv reads to the same typed table both ways and is rewritten byte for byte, a fresh
//! results table and the case histories agree, and polars reads our Parquet back equal.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]
use polars::prelude::*;
#[test]
fn same_as_polars() {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../reports");
    let mut files: Vec<_> = std::fs::read_dir(&root)
        .unwrap()
        .flatten()
        .map(|e| e.path().join("results.csv"))
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        let ours = studies::table_io::read_csv_text(&text).unwrap();
        let theirs = studies::results::read_csv(&f).unwrap();
        assert_eq!(ours.dtypes(), theirs.dtypes(), "{}", f.display());
        assert!(ours.equals_missing(&theirs), "{}", f.display());
        let mut buf = Vec::new();
        let mut t = theirs.clone();
        CsvWriter::new(&mut buf)
            .include_header(true)
            .finish(&mut t)
            .unwrap();
        let polars_text = String::from_utf8(buf).unwrap();
        assert_eq!(
            studies::table_io::csv(&theirs).unwrap(),
            polars_text,
            "{}",
            f.display()
        );
        assert_eq!(polars_text, text, "polars rewrite {}", f.display());
        let pq = studies::table_io::parquet(&theirs).unwrap();
        let back = ParquetReader::new(std::io::Cursor::new(pq))
            .finish()
            .unwrap();
        assert!(back.equals_missing(&theirs), "{}: {back}", f.display());
        eprintln!("ok {}", f.display());
    }
}
#[test]
fn fresh_tables_same_as_polars() {
    let study = studies::builtin::load("smoke").unwrap().unwrap();
    let cases = study.expand().unwrap();
    let out = std::env::temp_dir().join("zz-scratch-tio");
    let _ = std::fs::remove_dir_all(&out);
    let run = studies::runner::run_study(
        &study,
        &cases,
        &out,
        &studies::runner::RunOptions {
            jobs: 2,
            ..Default::default()
        },
    )
    .unwrap();
    let mut df = studies::results::table(&study, &run.results).unwrap();
    eprintln!("{:?}", df.dtypes());
    let mut buf = Vec::new();
    CsvWriter::new(&mut buf)
        .include_header(true)
        .finish(&mut df)
        .unwrap();
    assert_eq!(
        studies::table_io::csv(&df).unwrap(),
        String::from_utf8(buf).unwrap()
    );
    let back = ParquetReader::new(std::io::Cursor::new(
        studies::table_io::parquet(&df).unwrap(),
    ))
    .finish()
    .unwrap();
    assert_eq!(back.dtypes(), df.dtypes());
    assert!(back.equals_missing(&df));
    for r in &run.results {
        let p = r.dir.path().join("history.csv");
        let text = std::fs::read_to_string(&p).unwrap();
        let ours = studies::table_io::read_csv_text(&text).unwrap();
        let theirs = studies::results::read_csv(&p).unwrap();
        assert_eq!(ours.dtypes(), theirs.dtypes());
        assert!(ours.equals_missing(&theirs));
    }
}
