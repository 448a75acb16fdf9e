//! Tables as files: Parquet (polars) and CSV, always written atomically
//! (see [`crate::fsio`]), and read back for the reduction stage; and the
//! columns of a table read into plain vectors ([`f64s`], [`strs`],
//! [`bools`]) for the verdicts and the report.

use crate::fsio::{FileError, write_atomic};
use polars::prelude::*;
use std::path::Path;

/// A table file could not be written or read.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    /// polars refused the data or the file.
    #[error("{path}: {message}")]
    Polars {
        /// The file.
        path: String,
        /// polars' message.
        message: String,
    },
    /// An I/O failure.
    #[error(transparent)]
    File(#[from] FileError),
}

fn polars_err(path: &Path, e: impl std::fmt::Display) -> TableError {
    TableError::Polars {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// Writes `df` as Parquet to `path`, atomically.
pub fn write_parquet(path: &Path, df: &mut DataFrame) -> Result<(), TableError> {
    let mut failure = None;
    write_atomic(path, |w| {
        ParquetWriter::new(w).finish(df).map(|_| ()).map_err(|e| {
            failure = Some(e.to_string());
            std::io::Error::other("parquet")
        })
    })
    .map_err(|e| match failure.take() {
        Some(m) => polars_err(path, m),
        None => TableError::File(e),
    })
}

/// Writes `df` as CSV (with a header) to `path`, atomically.
pub fn write_csv(path: &Path, df: &mut DataFrame) -> Result<(), TableError> {
    let mut failure = None;
    write_atomic(path, |w| {
        CsvWriter::new(w)
            .include_header(true)
            .finish(df)
            .map_err(|e| {
                failure = Some(e.to_string());
                std::io::Error::other("csv")
            })
    })
    .map_err(|e| match failure.take() {
        Some(m) => polars_err(path, m),
        None => TableError::File(e),
    })
}

/// Reads a Parquet file.
pub fn read_parquet(path: &Path) -> Result<DataFrame, TableError> {
    let f = std::fs::File::open(path).map_err(|e| TableError::File(FileError::new(path, e)))?;
    ParquetReader::new(f)
        .finish()
        .map_err(|e| polars_err(path, e))
}

/// Column `name` cast to f64, nulls as `None`.
pub fn f64s(df: &DataFrame, name: &str) -> PolarsResult<Vec<Option<f64>>> {
    let c = df.column(name)?.cast(&DataType::Float64)?;
    Ok(c.f64()?.iter().collect())
}

/// Column `name` cast to text, nulls as `None`.
pub fn strs(df: &DataFrame, name: &str) -> PolarsResult<Vec<Option<String>>> {
    let c = df.column(name)?.cast(&DataType::String)?;
    Ok(c.str()?.iter().map(|s| s.map(str::to_string)).collect())
}

/// Boolean column `name`, nulls as `None`.
pub fn bools(df: &DataFrame, name: &str) -> PolarsResult<Vec<Option<bool>>> {
    Ok(df.column(name)?.bool()?.iter().collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parquet_round_trip_and_csv() {
        let dir = tempfile::tempdir().unwrap();
        let mut df = df!("time_s" => [0.0, 1e-4], "force_kn" => [107.5, 108.1]).unwrap();
        let p = dir.path().join("a.parquet");
        write_parquet(&p, &mut df).unwrap();
        let back = read_parquet(&p).unwrap();
        assert!(back.equals(&df));
        let c = dir.path().join("a.csv");
        write_csv(&c, &mut df).unwrap();
        let text = std::fs::read_to_string(&c).unwrap();
        assert!(text.starts_with("time_s,force_kn\n"), "{text}");
    }

    #[test]
    fn columns_read_as_plain_vectors() {
        let df = df!(
            "n" => [Some(1u32), None],
            "s" => [Some("a"), None],
            "b" => [Some(true), None],
        )
        .unwrap();
        assert_eq!(f64s(&df, "n").unwrap(), [Some(1.0), None]);
        assert_eq!(strs(&df, "s").unwrap(), [Some("a".to_string()), None]);
        assert_eq!(strs(&df, "n").unwrap(), [Some("1".to_string()), None]);
        assert_eq!(bools(&df, "b").unwrap(), [Some(true), None]);
        assert!(f64s(&df, "missing").is_err());
    }
}
