//! CSV time series: a header line, one time column in seconds (the first, or the one named), and
//! one or more value columns (all, or a named subset).
//!
//! Checks on reading, each failing with an error that names the problem and the value:
//! at least two columns (time + one series); at least [`MIN_SAMPLES`] rows; every cell a finite
//! number; strictly increasing, **uniform** sampling: every step `t[i+1] − t[i]` must equal the
//! mean step `dt = (t[N−1] − t[0])/(N − 1)` within a relative tolerance [`DT_REL_TOL`] = 1e-3
//! (0.1 % of dt: generous enough for times printed with six decimals at 1 ms steps, and far below
//! what would bias a spectrum — a 0.1 % timing jitter is a phase error of 2π·10⁻³ per sample at the
//! Nyquist frequency and far less at wave frequencies).
//!
//! Lines starting with `#` are comments (provenance headers), skipped wherever they appear.
//!
//! [`write_csv`] writes the same layout with Rust's shortest round-trip float formatting, so a
//! series written and read back is bit-identical.

use std::io::Write;
use std::path::{Path, PathBuf};

/// Relative tolerance on the sampling step (module doc).
pub const DT_REL_TOL: f64 = 1e-3;
/// Fewest rows accepted.
pub const MIN_SAMPLES: usize = 4;

/// A uniformly sampled multi-column time series.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSeries {
    /// Name of the time column.
    pub time_name: String,
    /// Sample times \[s\].
    pub t: Vec<f64>,
    /// Mean sampling interval \[s\].
    pub dt: f64,
    /// Column names, in the order of `columns`.
    pub names: Vec<String>,
    /// The value columns.
    pub columns: Vec<Vec<f64>>,
}

impl TimeSeries {
    /// Sampling frequency `1/dt` \[Hz\].
    pub fn fs(&self) -> f64 {
        1.0 / self.dt
    }

    /// The column called `name`, if any.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.columns[i].as_slice())
    }
}

impl TimeSeries {
    /// Write this series as CSV (time column first, then the value columns) with [`write_csv`].
    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        let mut header = vec![self.time_name.as_str()];
        header.extend(self.names.iter().map(String::as_str));
        let mut cols: Vec<&[f64]> = vec![&self.t];
        cols.extend(self.columns.iter().map(Vec::as_slice));
        write_csv(path, &header, &cols)
    }
}

/// What can be wrong with a time-series CSV.
#[derive(Debug, thiserror::Error)]
pub enum TimeSeriesError {
    /// The file could not be opened or read.
    #[error("cannot read `{path}`: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// Malformed CSV.
    #[error("`{path}`: malformed CSV: {message}")]
    Csv {
        /// The file.
        path: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// Fewer than two columns.
    #[error("`{path}` has {found} column(s): need a time column and at least one series (2 columns or more)")]
    TooFewColumns {
        /// The file.
        path: PathBuf,
        /// Columns found.
        found: usize,
    },
    /// A named column does not exist.
    #[error("`{path}`: no column named `{name}` (columns: {available})")]
    MissingColumn {
        /// The file.
        path: PathBuf,
        /// The name asked for.
        name: String,
        /// The header, comma-separated.
        available: String,
    },
    /// Too few rows.
    #[error("`{path}` has {found} samples: need at least {needed}")]
    TooFewSamples {
        /// The file.
        path: PathBuf,
        /// Rows found.
        found: usize,
        /// Rows needed.
        needed: usize,
    },
    /// A cell is not a finite number.
    #[error("`{path}` row {row}, column `{column}`: value `{value}` is not a finite number")]
    NotFinite {
        /// The file.
        path: PathBuf,
        /// 1-based data row (the header is row 0).
        row: usize,
        /// Column name.
        column: String,
        /// The cell as written.
        value: String,
    },
    /// Sampling not uniform (or time not increasing).
    #[error(
        "`{path}`: non-uniform sampling at row {row}: step t[{row}] − t[{prev}] = {step} s but the \
         mean step is {dt} s (allowed relative deviation {tol})"
    )]
    NonUniform {
        /// The file.
        path: PathBuf,
        /// 1-based row of the later sample.
        row: usize,
        /// 1-based row of the earlier sample.
        prev: usize,
        /// The step found \[s\].
        step: f64,
        /// The mean step \[s\].
        dt: f64,
        /// The relative tolerance.
        tol: f64,
    },
}

/// Check that `t` is uniformly sampled (module doc); returns the mean step. `path` is for the
/// error message.
pub fn check_uniform(path: &Path, t: &[f64]) -> Result<f64, TimeSeriesError> {
    let n = t.len();
    let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
    for i in 1..n {
        let step = t[i] - t[i - 1];
        if !(dt > 0.0 && (step - dt).abs() <= DT_REL_TOL * dt) {
            return Err(TimeSeriesError::NonUniform {
                path: path.to_path_buf(),
                row: i + 1,
                prev: i,
                step,
                dt,
                tol: DT_REL_TOL,
            });
        }
    }
    Ok(dt)
}

/// Read a time-series CSV. `time`: the time column's name (default: the first column).
/// `columns`: the value columns to keep (default: every column but the time).
pub fn read_csv(
    path: &Path,
    time: Option<&str>,
    columns: Option<&[String]>,
) -> Result<TimeSeries, TimeSeriesError> {
    let csv_err = |e: csv::Error| TimeSeriesError::Csv {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let file = std::fs::File::open(path).map_err(|source| TimeSeriesError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(file);
    let header: Vec<String> = rdr
        .headers()
        .map_err(csv_err)?
        .iter()
        .map(String::from)
        .collect();
    if header.len() < 2 {
        return Err(TimeSeriesError::TooFewColumns {
            path: path.to_path_buf(),
            found: header.len(),
        });
    }
    let find = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| TimeSeriesError::MissingColumn {
                path: path.to_path_buf(),
                name: name.to_string(),
                available: header.join(","),
            })
    };
    let it = match time {
        Some(name) => find(name)?,
        None => 0,
    };
    let keep: Vec<usize> = match columns {
        Some(names) => names.iter().map(|n| find(n)).collect::<Result<_, _>>()?,
        None => (0..header.len()).filter(|&i| i != it).collect(),
    };
    let mut t = Vec::new();
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); keep.len()];
    // One reused byte record: no allocation per row (a 10⁶-row file reads in a few tenths of a
    // second).
    let mut rec = csv::ByteRecord::new();
    let mut r = 0;
    while rdr.read_byte_record(&mut rec).map_err(csv_err)? {
        r += 1;
        let parse = |i: usize| -> Result<f64, TimeSeriesError> {
            let cell = rec.get(i).unwrap_or(b"");
            let text = std::str::from_utf8(cell).unwrap_or("");
            match text.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(TimeSeriesError::NotFinite {
                    path: path.to_path_buf(),
                    row: r,
                    column: header[i].clone(),
                    value: String::from_utf8_lossy(cell).into_owned(),
                }),
            }
        };
        t.push(parse(it)?);
        for (c, &i) in cols.iter_mut().zip(&keep) {
            c.push(parse(i)?);
        }
    }
    if t.len() < MIN_SAMPLES {
        return Err(TimeSeriesError::TooFewSamples {
            path: path.to_path_buf(),
            found: t.len(),
            needed: MIN_SAMPLES,
        });
    }
    let dt = check_uniform(path, &t)?;
    Ok(TimeSeries {
        time_name: header[it].clone(),
        t,
        dt,
        names: keep.iter().map(|&i| header[i].clone()).collect(),
        columns: cols,
    })
}

/// Write columns of equal length under `header` (one name per column) as CSV, floats in
/// shortest round-trip form. Used for time series (`t` first) and for spectra (`f` first).
pub fn write_csv(path: &Path, header: &[&str], columns: &[&[f64]]) -> std::io::Result<()> {
    assert_eq!(
        header.len(),
        columns.len(),
        "write_csv: one header name per column"
    );
    let n = columns.first().map_or(0, |c| c.len());
    assert!(
        columns.iter().all(|c| c.len() == n),
        "write_csv: columns of equal length"
    );
    let mut w = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(w, "{}", header.join(","))?;
    let mut line = String::new();
    for i in 0..n {
        line.clear();
        for (j, c) in columns.iter().enumerate() {
            if j > 0 {
                line.push(',');
            }
            line.push_str(&format!("{}", c[i]));
        }
        writeln!(w, "{line}")?;
    }
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_is_bitwise() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.csv");
        let t: Vec<f64> = (0..10).map(|i| i as f64 * 0.1).collect();
        let a: Vec<f64> = (0..10).map(|i| (i as f64 * 0.7).sin() / 3.0).collect();
        write_csv(&p, &["time", "g1"], &[&t, &a]).unwrap();
        let ts = read_csv(&p, None, None).unwrap();
        assert_eq!(ts.columns[0], a);
        assert_eq!(ts.names, vec!["g1".to_string()]);
        assert!((ts.dt - 0.1).abs() < 1e-15);
        let q = dir.path().join("b.csv");
        ts.write(&q).unwrap();
        assert_eq!(read_csv(&q, Some("time"), None).unwrap(), ts);
    }

    #[test]
    fn comments_and_column_choice() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("c.csv");
        std::fs::write(
            &p,
            "# provenance: test\na,t,b\n1,0,5\n# mid-file note\n2,0.5,6\n3,1,7\n4,1.5,8\n",
        )
        .unwrap();
        let ts = read_csv(&p, Some("t"), Some(&["b".to_string()])).unwrap();
        assert_eq!(ts.t, vec![0.0, 0.5, 1.0, 1.5]);
        assert_eq!(ts.names, vec!["b".to_string()]);
        assert_eq!(ts.columns[0], vec![5.0, 6.0, 7.0, 8.0]);
    }
}
