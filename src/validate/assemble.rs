//! Assembling a run's case TOML: the base case, then the tier's overrides, then the run's own,
//! with `{var}` placeholders filled from the series row and the calibrations.
//!
//! The harness works on the TOML value tree, not on the solver's structs, so a case folder only
//! depends on the case-file format, and the assembled text (written next to the run's outputs as
//! `case.toml`) is exactly what was run.

pub use super::tables::Vars;
use std::collections::BTreeMap;
use toml::Value;

/// An error while assembling (names the override and what is wrong).
#[derive(Debug, thiserror::Error)]
#[error("override `{path}`: {message}")]
pub struct AssembleError {
    /// The dotted path or expression.
    pub path: String,
    /// What went wrong.
    pub message: String,
}

/// Evaluate `"{a}*{b}*1.36"`: a product of factors, each a `{variable}` or a number.
pub fn eval_expr(expr: &str, vars: &Vars) -> Result<f64, AssembleError> {
    let mut v = 1.0;
    for factor in expr.split('*') {
        let f = factor.trim();
        let x = if let Some(name) = f.strip_prefix('{').and_then(|s| s.strip_suffix('}')) {
            *vars.get(name).ok_or_else(|| AssembleError {
                path: expr.into(),
                message: format!(
                    "unknown variable `{name}` (known: {})",
                    vars.keys().cloned().collect::<Vec<_>>().join(", ")
                ),
            })?
        } else {
            f.parse::<f64>().map_err(|_| AssembleError {
                path: expr.into(),
                message: format!("factor `{f}` is neither a number nor a {{variable}}"),
            })?
        };
        v *= x;
    }
    Ok(v)
}

/// The variables of an expression `"{a}*{b}*1.36"`, or an error naming the factor that is
/// neither a number nor a `{variable}`.
pub fn expr_vars(expr: &str) -> Result<Vec<String>, AssembleError> {
    let mut out = Vec::new();
    for factor in expr.split('*') {
        let f = factor.trim();
        if let Some(name) = f.strip_prefix('{').and_then(|s| s.strip_suffix('}')) {
            out.push(name.to_string());
        } else if f.parse::<f64>().is_err() {
            return Err(AssembleError {
                path: expr.into(),
                message: format!("factor `{f}` is neither a number nor a {{variable}}"),
            });
        }
    }
    Ok(out)
}

/// Every expression string (those starting with `{`) inside `v`.
pub fn expressions(v: &Value) -> Vec<&str> {
    match v {
        Value::String(s) if s.trim_start().starts_with('{') => vec![s.as_str()],
        Value::Array(a) => a.iter().flat_map(expressions).collect(),
        Value::Table(t) => t.values().flat_map(expressions).collect(),
        _ => Vec::new(),
    }
}

/// Replace placeholder strings (those starting with `{`) inside `v` by numbers.
pub fn resolve(v: &Value, vars: &Vars) -> Result<Value, AssembleError> {
    Ok(match v {
        Value::String(s) if s.trim_start().starts_with('{') => Value::Float(eval_expr(s, vars)?),
        Value::Array(a) => Value::Array(
            a.iter()
                .map(|x| resolve(x, vars))
                .collect::<Result<_, _>>()?,
        ),
        Value::Table(t) => {
            let mut o = toml::map::Map::new();
            for (k, x) in t {
                o.insert(k.clone(), resolve(x, vars)?);
            }
            Value::Table(o)
        }
        other => other.clone(),
    })
}

/// Set `path` (dot-separated; numeric segments index arrays) in `root` to `value`, creating
/// tables on the way.
pub fn set_path(root: &mut Value, path: &str, value: Value) -> Result<(), AssembleError> {
    let err = |m: String| AssembleError {
        path: path.into(),
        message: m,
    };
    let segs: Vec<&str> = path.split('.').collect();
    let mut cur = root;
    for (i, seg) in segs.iter().enumerate() {
        let last = i + 1 == segs.len();
        cur = match cur {
            Value::Table(t) => {
                if last {
                    t.insert((*seg).into(), value);
                    return Ok(());
                }
                t.entry(seg.to_string())
                    .or_insert_with(|| Value::Table(Default::default()))
            }
            Value::Array(a) => {
                let idx: usize = seg
                    .parse()
                    .map_err(|_| err(format!("`{seg}` must be an array index")))?;
                let n = a.len();
                let slot = a
                    .get_mut(idx)
                    .ok_or_else(|| err(format!("index {idx} out of range (array has {n})")))?;
                if last {
                    *slot = value;
                    return Ok(());
                }
                slot
            }
            _ => {
                return Err(err(format!(
                    "`{seg}` is inside a value that is not a table or array"
                )))
            }
        };
    }
    Ok(())
}

/// Apply `sets` (in order: each map's keys are sorted, so the result does not depend on the
/// order the TOML lists them) to `base`, filling placeholders from `vars`.
pub fn assemble(
    base: &Value,
    sets: &[&BTreeMap<String, Value>],
    vars: &Vars,
) -> Result<Value, AssembleError> {
    let mut v = base.clone();
    for set in sets {
        for (path, value) in set.iter() {
            set_path(&mut v, path, resolve(value, vars)?)?;
        }
    }
    Ok(v)
}
