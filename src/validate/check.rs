//! Evaluating one check instance into a [`CheckResult`]: the quantity, the reference and the
//! comparison under the tier's tolerance. A value or reference that cannot be computed (a run
//! that failed, a separation that is ill-conditioned) gives a failed check with the reason.

use super::assemble::Vars;
use super::config::CaseConfig;
use super::evaluate::Ctx;
use super::plan::Instance;
use super::quantity::Tol;
use super::spec::Tier;
use super::CheckResult;

/// Evaluate instance `i` of the plan (`rows`: every row with its variables).
pub fn evaluate(
    ctx: &Ctx,
    cfg: &CaseConfig,
    tier: Tier,
    i: &Instance,
    rows: &[(Option<String>, Vars)],
) -> CheckResult {
    let c = &cfg.checks[i.check];
    let tol = *c.tolerance.get(tier).expect("an instance of this tier");
    let row = i.row.as_deref();
    let vars = rows
        .iter()
        .find(|(k, _)| k.as_deref() == row)
        .map(|(_, v)| v.clone())
        .unwrap_or_else(|| cfg.lookups.clone());
    let mut note = None;
    let value = ctx
        .quantity(&c.quantity, row, rows)
        .map_err(|e| note = Some(e))
        .ok();
    let reference = match c
        .reference
        .as_ref()
        .map(|r| ctx.reference(r, row, &vars, rows))
    {
        Some(Ok(r)) => Some(r),
        Some(Err(e)) => {
            note.get_or_insert(e);
            None
        }
        None => None,
    };
    let (error, pass) = match value {
        Some(v) if !(tol.needs_reference() && reference.is_none()) => compare(v, reference, &tol),
        _ => (None, false),
    };
    CheckResult {
        quantity: i.label.clone(),
        reference,
        value,
        error,
        tolerance: tol_text(&tol),
        pass,
        source: c.source.clone(),
        note,
        axis: c.quantity.axis(),
        allowed: allowed(reference, &tol),
    }
}

/// The interval of values `tol` accepts around `reference` (what [`compare`] passes, less the
/// finiteness test): `(lower, upper)`, `None` where unbounded.
pub fn allowed(reference: Option<f64>, tol: &Tol) -> (Option<f64>, Option<f64>) {
    let (mut lo, mut hi) = (None::<f64>, None::<f64>);
    if let Some(r) = reference {
        let half = tol.rel.map(|t| t * r.abs()).or(tol.abs);
        if let Some(d) = half {
            lo = Some(r - d);
            hi = Some(r + d);
        }
    }
    if let Some(m) = tol.min {
        lo = Some(lo.map_or(m, |l| l.max(m)));
    }
    if let Some(m) = tol.max {
        hi = Some(hi.map_or(m, |h| h.min(m)));
    }
    (lo, hi)
}

/// Compare `value` with `reference` under `tol`: `(error, pass)`. With `rel` the error is
/// relative, with `abs` absolute; `min`/`max` bound the value itself; a value that is not finite
/// fails.
pub fn compare(value: f64, reference: Option<f64>, tol: &Tol) -> (Option<f64>, bool) {
    let mut pass = value.is_finite();
    let mut error = None;
    if let Some(r) = reference {
        if let Some(rel) = tol.rel {
            let e = (value - r) / r.abs();
            pass &= e.abs() <= rel;
            error = Some(e);
        } else if let Some(abs) = tol.abs {
            let e = value - r;
            pass &= e.abs() <= abs;
            error = Some(e);
        }
    }
    if let Some(m) = tol.min {
        pass &= value >= m;
    }
    if let Some(m) = tol.max {
        pass &= value <= m;
    }
    (error, pass)
}

fn g(x: f64) -> String {
    let s = format!("{x:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    if s == "0" || s == "-0" {
        format!("{x:e}")
    } else {
        s
    }
}

/// The tolerance as the report shows it, e.g. `±10%`, `≥ 0.1, ≤ 0.35`.
pub fn tol_text(t: &Tol) -> String {
    let mut parts = Vec::new();
    if let Some(r) = t.rel {
        parts.push(format!("±{}%", g(r * 100.0)));
    }
    if let Some(a) = t.abs {
        parts.push(format!("±{a}"));
    }
    if let Some(m) = t.min {
        parts.push(format!("≥ {m}"));
    }
    if let Some(m) = t.max {
        parts.push(format!("≤ {m}"));
    }
    parts.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The interval `allowed` reports is exactly the set of finite values `compare` passes, for
    /// relative, absolute and bound tolerances and their combinations.
    #[test]
    fn allowed_interval_is_what_compare_passes() {
        let tols = [
            Tol {
                rel: Some(0.1),
                ..Tol::default()
            },
            Tol {
                abs: Some(0.02),
                ..Tol::default()
            },
            Tol {
                min: Some(0.05),
                max: Some(0.45),
                ..Tol::default()
            },
            Tol {
                rel: Some(0.3),
                min: Some(0.5),
                ..Tol::default()
            },
            Tol {
                abs: Some(0.5),
                max: Some(-0.7),
                ..Tol::default()
            },
            Tol {
                max: Some(0.2),
                ..Tol::default()
            },
        ];
        for tol in &tols {
            for reference in [Some(0.6), Some(-0.8), None] {
                if tol.needs_reference() && reference.is_none() {
                    continue;
                }
                let (lo, hi) = allowed(reference, tol);
                for i in 0..=400 {
                    let v = -1.5 + 3.0 * (i as f64 + 0.37) / 400.0;
                    let inside = lo.is_none_or(|l| v >= l) && hi.is_none_or(|h| v <= h);
                    assert_eq!(
                        compare(v, reference, tol).1,
                        inside,
                        "{tol:?} {reference:?} {v}"
                    );
                }
            }
        }
    }
}
