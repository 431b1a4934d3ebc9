//! `--reuse DIR`: a run whose `DIR/<case>/<run>/case.toml` is exactly the text this invocation
//! assembles, which finished (`gauges.csv`, and a `summary.json` that reads as the solver's
//! summary), and whose vegetation is what this build derives from that text, is copied instead of
//! being run again.

use super::record::validated_case;
use crate::run::RunSummary;
use std::path::Path;

/// Whether `dir` holds a finished run of exactly `text` whose vegetation is current
/// (`same_vegetation`); `base` resolves relative paths of the case.
pub fn reusable(dir: &Path, text: &str, base: &Path) -> bool {
    std::fs::read_to_string(dir.join("case.toml")).is_ok_and(|t| t == text)
        && dir.join("gauges.csv").is_file()
        && same_vegetation(dir, text, base)
}

/// Whether the run's `summary.json` reports the vegetation (Cd, the relation's Re/KC/Q, drag
/// heights: [`crate::sph::vegetation::VegetationDrag::report`]) that this build derives from the
/// same case text. A Cd relation's inputs can change with the code while the case text does not;
/// such a run is run again rather than reused with a stale Cd. A summary that does not read, or a
/// case that does not validate, is not reusable.
fn same_vegetation(dir: &Path, text: &str, base: &Path) -> bool {
    let Some(used) = std::fs::read_to_string(dir.join("summary.json"))
        .ok()
        .and_then(|s| serde_json::from_str::<RunSummary>(&s).ok())
    else {
        return false;
    };
    let Ok(case) = validated_case(text, base, "reuse") else {
        return false;
    };
    let now = crate::sph::vegetation::VegetationDrag::new(&case.vegetation, |_| 0.0).report();
    match (
        serde_json::to_value(now),
        serde_json::to_value(used.vegetation),
    ) {
        (Ok(now), Ok(used)) => json_close(&now, &used),
        _ => false,
    }
}

/// Equal JSON, numbers to 1e-9 relative (a diagnostic such as Q may differ in its last bit
/// between builds that derive the same Cd; a changed input moves it far more).
fn json_close(a: &serde_json::Value, b: &serde_json::Value) -> bool {
    use serde_json::Value as V;
    match (a, b) {
        (V::Number(x), V::Number(y)) => match (x.as_f64(), y.as_f64()) {
            (Some(x), Some(y)) => (x - y).abs() <= 1e-9 * x.abs().max(y.abs()),
            _ => x == y,
        },
        (V::Array(x), V::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(x, y)| json_close(x, y))
        }
        (V::Object(x), V::Object(y)) => {
            x.len() == y.len()
                && x.iter()
                    .all(|(k, v)| y.get(k).is_some_and(|w| json_close(v, w)))
        }
        _ => a == b,
    }
}

/// Copy a finished run's folder (what the evaluation reads, its figures and snapshot folders)
/// from `from` to `to`.
pub fn copy_run(from: &Path, to: &Path) -> std::io::Result<()> {
    if from.canonicalize().ok() == to.canonicalize().ok() {
        return Ok(());
    }
    std::fs::create_dir_all(to)?;
    for e in std::fs::read_dir(from)? {
        let e = e?;
        let ty = e.file_type()?;
        if ty.is_file() {
            std::fs::copy(e.path(), to.join(e.file_name()))?;
        } else if ty.is_dir() {
            copy_run(&e.path(), &to.join(e.file_name()))?;
        }
    }
    Ok(())
}
