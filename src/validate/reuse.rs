//! `--reuse DIR`: a run whose `DIR/<case>/<run>/case.toml` is exactly the text this invocation
//! assembles, which finished (`gauges.csv`, and a `summary.json` that reads as the solver's
//! summary), whose numerics are those this build resolves from that text (its defaults filled
//! in), and whose vegetation is what this build derives from it, is copied instead of being run
//! again. The case text alone does not say which defaults a run had: a case that leaves
//! `[numerics]` to the defaults reads the same before and after a default changes.

use super::record::validated_case;
use crate::case::Case;
use crate::run::RunSummary;
use std::path::Path;

/// Whether `dir` holds a finished run of exactly `text` made with this build's numerics
/// (`same_numerics`) and vegetation (`same_vegetation`); `base` resolves relative paths of
/// the case.
pub fn reusable(dir: &Path, text: &str, base: &Path) -> bool {
    if !(std::fs::read_to_string(dir.join("case.toml")).is_ok_and(|t| t == text)
        && dir.join("gauges.csv").is_file())
    {
        return false;
    }
    let Some(used) = std::fs::read_to_string(dir.join("summary.json"))
        .ok()
        .and_then(|s| serde_json::from_str::<RunSummary>(&s).ok())
    else {
        return false;
    };
    let Ok(case) = validated_case(text, base, "reuse") else {
        return false;
    };
    same_numerics(&used, &case) && same_vegetation(&used, &case) && same_gauges(&used, &case)
}

/// Whether the run's gauges are of the kinds this build resolves from the same case text. A
/// summary without the record was written when a gauge without `kind` was the SWL `elevation`
/// gauge; it is taken only if every elevation gauge of the case resolves to `elevation` now (a
/// gauge written `kind = "column"` then is not told from a defaulted one, and runs again).
fn same_gauges(used: &RunSummary, case: &Case) -> bool {
    use crate::case::gauges::{records, GaugeKind};
    match &used.gauges {
        Some(g) => *g == records(&case.gauges),
        None => case.gauges.iter().all(|g| g.kind != GaugeKind::Column),
    }
}

/// Whether the run used the numerics this build resolves from the same case text. A summary
/// that records them must equal them; an older one (without the record) must at least agree
/// with what they imply here — the smoothing length (coefh), the sound speed (coefsound) and the
/// number of wall particles (the wall model's layers) of the flume this build sets up — to one
/// part in 10¹²; a run of other defaults that imply the same three is not caught.
fn same_numerics(used: &RunSummary, case: &Case) -> bool {
    if let Some(n) = &used.numerics {
        return *n == case.numerics;
    }
    let Ok((sim, _)) = crate::run::setup::build(case) else {
        return false;
    };
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs());
    close(used.h, sim.par.h)
        && close(used.c0, sim.par.eos.c0)
        && used.boundary_particles == sim.p.nb
        && used.fluid_particles == sim.p.nf()
}

/// Whether the run's `summary.json` reports the vegetation (Cd, the relation's Re/KC/Q, drag
/// heights, the particles' drag cell: [`crate::sph::vegetation::VegetationDrag::report`]) that
/// this build derives from the same case. A Cd relation's inputs can change with the code while the case text does not;
/// such a run is run again rather than reused with a stale Cd.
fn same_vegetation(used: &RunSummary, case: &Case) -> bool {
    let now = crate::run::setup::vegetation_of(case)
        .map(|v| v.report())
        .unwrap_or_default();
    match (
        serde_json::to_value(now),
        serde_json::to_value(&used.vegetation),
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
