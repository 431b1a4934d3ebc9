//! The `data/` reference tables a case reads: CSV with a header row, `#` lines are comments
//! (the provenance header), cells trimmed.

use std::collections::BTreeMap;
use std::path::Path;

/// Variables of an expression: numeric cells of a row, calibrated values, lookups.
pub type Vars = BTreeMap<String, f64>;

/// A table: its path as the case names it, its columns, its rows (column → cell text).
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The path relative to the repository root, as written in `checks.toml`.
    pub path: String,
    /// Column names in file order.
    pub columns: Vec<String>,
    /// Rows, each column → cell text.
    pub rows: Vec<Row>,
}

impl Table {
    /// Read `path` (relative to `repo_root`).
    pub fn read(repo_root: &Path, path: &str) -> Result<Table, String> {
        let full = repo_root.join(path);
        let text = std::fs::read_to_string(&full).map_err(|e| format!("table `{path}`: {e}"))?;
        let (columns, rows) = parse(&text).map_err(|e| format!("table `{path}`: {e}"))?;
        Ok(Table {
            path: path.to_string(),
            columns,
            rows,
        })
    }

    /// An error unless `column` is one of the table's.
    pub fn require_column(&self, column: &str) -> Result<(), String> {
        if self.columns.iter().any(|c| c == column) {
            Ok(())
        } else {
            Err(format!(
                "`{column}` is not a column of {} (columns: {})",
                self.path,
                self.columns.join(", ")
            ))
        }
    }

    /// The number in `column` of row `i`; an error naming the table, row and text otherwise.
    pub fn number(&self, i: usize, column: &str) -> Result<f64, String> {
        self.require_column(column)?;
        let text = &self.rows[i][column];
        text.parse::<f64>().map_err(|_| {
            format!(
                "{} row {}: column `{column}` holds `{text}`, not a number",
                self.path,
                i + 1
            )
        })
    }

    /// The numeric cells of row `i`.
    pub fn vars(&self, i: usize) -> Vars {
        self.rows[i]
            .iter()
            .filter_map(|(k, v)| v.parse::<f64>().ok().map(|x| (k.clone(), x)))
            .collect()
    }

    /// The index of the one row whose `key` columns hold the given values (numbers compare as
    /// numbers, so `gauge = 1` finds the cell `1` and `x = 0.5` the cell `0.50`).
    pub fn find(&self, key: &BTreeMap<String, toml::Value>) -> Result<usize, String> {
        for c in key.keys() {
            self.require_column(c)?;
        }
        let matches: Vec<usize> = (0..self.rows.len())
            .filter(|&i| key.iter().all(|(c, v)| cell_matches(&self.rows[i][c], v)))
            .collect();
        let shown = || {
            key.iter()
                .map(|(c, v)| format!("{c} = {v}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        match matches.as_slice() {
            [i] => Ok(*i),
            [] => Err(format!("no row of {} has {}", self.path, shown())),
            _ => Err(format!(
                "{} rows of {} have {} (a key must select one)",
                matches.len(),
                self.path,
                shown()
            )),
        }
    }
}

fn cell_matches(cell: &str, v: &toml::Value) -> bool {
    let number = match v {
        toml::Value::Integer(i) => Some(*i as f64),
        toml::Value::Float(x) => Some(*x),
        toml::Value::String(s) => return cell == s,
        _ => None,
    };
    number.is_some_and(|x| cell.parse::<f64>().is_ok_and(|c| c == x))
}

/// A table row: column → cell text.
pub type Row = BTreeMap<String, String>;

/// Parse CSV text with `#` comment lines into the header and rows of (column → text).
pub fn parse(text: &str) -> Result<(Vec<String>, Vec<Row>), String> {
    let body: String = text
        .lines()
        .filter(|l| !l.trim_start().starts_with('#'))
        .collect::<Vec<_>>()
        .join("\n");
    let mut rdr = csv::ReaderBuilder::new().from_reader(body.as_bytes());
    let headers: Vec<String> = rdr
        .headers()
        .map_err(|e| e.to_string())?
        .iter()
        .map(|h| h.trim().to_string())
        .collect();
    let mut rows = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| e.to_string())?;
        rows.push(
            headers
                .iter()
                .zip(rec.iter())
                .map(|(h, v)| (h.clone(), v.trim().to_string()))
                .collect(),
        );
    }
    Ok((headers, rows))
}
