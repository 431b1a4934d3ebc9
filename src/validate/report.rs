//! `reports/SUMMARY.md` (one row per check: case, quantity, reference, meadow, error, tolerance,
//! pass, source) and `reports/summary.json` (`{"cases": [{"name", "tier", "checks": [{"quantity",
//! "reference", "value", "error", "tolerance", "pass", "source"}]}]}`), and each case's
//! `predicted_vs_reference.png`.

use super::CaseReport;
use crate::plot::validation::CheckPoint;
use std::fmt::Write as _;
use std::path::Path;

fn num(v: Option<f64>) -> String {
    match v {
        Some(x) if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e4) => format!("{x:.3e}"),
        Some(x) => format!("{x:.4}"),
        None => "–".into(),
    }
}

/// The markdown summary table.
pub fn summary_markdown(cases: &[CaseReport]) -> String {
    let mut s = String::from("# meadow validation summary\n\n");
    let n: usize = cases.iter().map(|c| c.checks.len()).sum();
    let p: usize = cases
        .iter()
        .map(|c| c.checks.iter().filter(|x| x.pass).count())
        .sum();
    let _ = writeln!(s, "{p} of {n} checks pass.\n");
    for c in cases {
        let secs: f64 = c.run_seconds.values().sum::<f64>() + 0.0;
        let passed = c.checks.iter().filter(|x| x.pass).count();
        let _ = writeln!(
            s,
            "- **{}** ({} tier, {}; **{passed} of {} checks pass**; {} run{}, {:.0} s of solver \
             time): {}",
            c.name,
            c.tier,
            c.status,
            c.checks.len(),
            c.run_seconds.len(),
            if c.run_seconds.len() == 1 { "" } else { "s" },
            secs,
            c.description
        );
        if !c.not_selected.is_empty() {
            let _ = writeln!(
                s,
                "  - not in this row selection: {}",
                c.not_selected.join("; ")
            );
        }
    }
    s.push_str("\n| case | quantity | reference | meadow | error | tolerance | pass | source |\n");
    s.push_str("|---|---|---|---|---|---|---|---|\n");
    for c in cases {
        for k in &c.checks {
            let err = match (k.error, k.tolerance.contains('%')) {
                (Some(e), true) => format!("{:+.1}%", e * 100.0),
                (e, _) => num(e),
            };
            let pass = if k.pass {
                "yes".to_string()
            } else {
                format!(
                    "**NO**{}",
                    k.note
                        .as_ref()
                        .map(|n| format!(" ({n})"))
                        .unwrap_or_default()
                )
            };
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} | {} |",
                c.name,
                k.quantity,
                num(k.reference),
                num(k.value),
                err,
                k.tolerance,
                pass,
                k.source
            );
        }
    }
    s
}

/// Write `SUMMARY.md` and `summary.json` into `dir`.
pub fn write(dir: &Path, cases: &[CaseReport]) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)?;
    std::fs::write(dir.join("SUMMARY.md"), summary_markdown(cases))?;
    let json = serde_json::json!({ "cases": cases });
    std::fs::write(
        dir.join("summary.json"),
        serde_json::to_string_pretty(&json)?,
    )?;
    for c in cases {
        let pts: Vec<CheckPoint> = c
            .checks
            .iter()
            .filter_map(|k| match (k.reference, k.value) {
                (Some(r), Some(v)) if r.is_finite() && v.is_finite() && !k.axis.is_empty() => {
                    Some(CheckPoint {
                        axis: k.axis.to_string(),
                        reference: r,
                        value: v,
                        allowed: k.allowed,
                        pass: k.pass,
                    })
                }
                _ => None,
            })
            .collect();
        if !pts.is_empty() {
            let p = dir.join(&c.name).join("predicted_vs_reference.png");
            let skipped = c.checks.len() - pts.len();
            crate::plot::validation::predicted_vs_reference(&p, &c.name, &pts, skipped)
                .map_err(|e| anyhow::anyhow!("figure {}: {e}", p.display()))?;
        }
    }
    Ok(())
}
