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

/// A table cell: `|` escaped and line breaks folded, so a run's error message cannot break the
/// table it is quoted in.
fn cell(text: &str) -> String {
    text.replace('|', "\\|").replace(['\n', '\r'], " ")
}

/// A check's error in its tolerance's terms (per cent for a relative tolerance).
fn error_text(k: &super::CheckResult) -> String {
    match (k.error, k.tolerance.contains('%')) {
        (Some(e), true) => format!("{:+.1}%", e * 100.0),
        (e, _) => num(e),
    }
}

/// A check's note, if it has one, as ` (note)` for a table cell.
fn note_text(k: &super::CheckResult) -> String {
    k.note
        .as_ref()
        .map(|n| format!(" ({})", cell(n)))
        .unwrap_or_default()
}

/// A case's misses are folded into one row of the summary's head when at least this many share
/// a [`stem`] and a tolerance.
const FOLD_AT: usize = 4;

/// A check's label with every run of digits (and the decimal points between them) replaced by
/// `#`: the checks of one series (a ratio per gauge, a height per position) share it.
fn stem(label: &str) -> String {
    let mut out = String::with_capacity(label.len());
    let mut chars = label.chars().peekable();
    while let Some(ch) = chars.next() {
        if ch.is_ascii_digit() {
            while chars
                .peek()
                .is_some_and(|c| c.is_ascii_digit() || *c == '.')
            {
                chars.next();
            }
            out.push('#');
        } else {
            out.push(ch);
        }
    }
    out
}

/// The misses grouped by case, stem and tolerance, in the order of each group's first miss.
fn fold_misses<'a>(
    failed: &[(&'a CaseReport, &'a super::CheckResult)],
) -> Vec<Vec<(&'a CaseReport, &'a super::CheckResult)>> {
    let mut groups: Vec<Vec<(&CaseReport, &super::CheckResult)>> = Vec::new();
    for &(c, k) in failed {
        let key = (c.name.as_str(), stem(&k.quantity), k.tolerance.as_str());
        match groups.iter_mut().find(|g| {
            let (gc, gk) = g[0];
            (gc.name.as_str(), stem(&gk.quantity), gk.tolerance.as_str()) == key
        }) {
            Some(g) => g.push((c, k)),
            None => groups.push(vec![(c, k)]),
        }
    }
    groups
}

/// The markdown summary, one screen first: the count, a table of the cases (tier, status,
/// checks passed, runs, solver seconds), then every check that did not pass (four or more misses
/// of one case that differ only in their numbers folded into one row with the ranges of their
/// reference, value and error); below them each
/// case's description and the full table of checks (case, quantity, reference, meadow, error,
/// tolerance, pass, source).
pub fn summary_markdown(cases: &[CaseReport]) -> String {
    let mut s = String::from("# meadow validation summary\n\n");
    let n: usize = cases.iter().map(|c| c.checks.len()).sum();
    let p: usize = cases
        .iter()
        .map(|c| c.checks.iter().filter(|x| x.pass).count())
        .sum();
    let _ = writeln!(s, "{p} of {n} checks pass.\n");
    s.push_str("| case | tier | status | checks passed | runs | solver time [s] |\n");
    s.push_str("|---|---|---|---|---|---|\n");
    for c in cases {
        let secs: f64 = c.run_seconds.values().sum::<f64>() + 0.0;
        let passed = c.checks.iter().filter(|x| x.pass).count();
        let _ = writeln!(
            s,
            "| {} | {} | {} | {passed} of {} | {} | {secs:.0} |",
            c.name,
            c.tier,
            cell(&c.status),
            c.checks.len(),
            c.run_seconds.len(),
        );
    }
    let failed: Vec<(&CaseReport, &super::CheckResult)> = cases
        .iter()
        .flat_map(|c| c.checks.iter().filter(|k| !k.pass).map(move |k| (c, k)))
        .collect();
    if !failed.is_empty() {
        let _ = writeln!(s, "\n## Not passed ({})\n", failed.len());
        s.push_str("| case | quantity | reference | meadow | error | tolerance |\n");
        s.push_str("|---|---|---|---|---|---|\n");
        let groups = fold_misses(&failed);
        let folded = groups.iter().any(|g| g.len() >= FOLD_AT);
        for group in groups {
            let (c, k) = group[0];
            if group.len() < FOLD_AT {
                for (c, k) in group {
                    let _ = writeln!(
                        s,
                        "| {} | {}{} | {} | {} | {} | {} |",
                        c.name,
                        cell(&k.quantity),
                        note_text(k),
                        num(k.reference),
                        num(k.value),
                        error_text(k),
                        k.tolerance,
                    );
                }
                continue;
            }
            let last = group[group.len() - 1].1;
            let of_stem = c
                .checks
                .iter()
                .filter(|x| stem(&x.quantity) == stem(&k.quantity) && x.tolerance == k.tolerance)
                .count();
            let sorted = |g: fn(&super::CheckResult) -> Option<f64>,
                          f: fn(&super::CheckResult) -> String| {
                let mut v: Vec<&super::CheckResult> = group.iter().map(|(_, k)| *k).collect();
                v.sort_by(|a, b| g(a).partial_cmp(&g(b)).unwrap_or(std::cmp::Ordering::Equal));
                let (lo, hi) = (f(v[0]), f(v[v.len() - 1]));
                if lo == hi {
                    lo
                } else {
                    format!("{lo} … {hi}")
                }
            };
            let _ = writeln!(
                s,
                "| {} | {} of {of_stem} checks \"{}\" … \"{}\"{} | {} | {} | {} | {} |",
                c.name,
                group.len(),
                cell(&k.quantity),
                cell(&last.quantity),
                note_text(k),
                sorted(|k| k.reference, |k| num(k.reference)),
                sorted(|k| k.value, |k| num(k.value)),
                sorted(|k| k.error, error_text),
                k.tolerance,
            );
        }
        if folded {
            s.push_str(
                "\n(Misses of one case that differ only in their numbers are folded into one row \
                 when there are at least four; each is in the table of every check below.)\n",
            );
        }
    }
    s.push_str("\n## Cases\n\n");
    for c in cases {
        let _ = writeln!(s, "- **{}**: {}", c.name, c.description);
        if !c.not_selected.is_empty() {
            let _ = writeln!(
                s,
                "  - not in this row selection: {}",
                c.not_selected.join("; ")
            );
        }
    }
    s.push_str("\n## Every check\n\n");
    s.push_str("| case | quantity | reference | meadow | error | tolerance | pass | source |\n");
    s.push_str("|---|---|---|---|---|---|---|---|\n");
    for c in cases {
        for k in &c.checks {
            let pass = if k.pass {
                "yes".to_string()
            } else {
                format!("**NO**{}", note_text(k))
            };
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} | {} |",
                c.name,
                cell(&k.quantity),
                num(k.reference),
                num(k.value),
                error_text(k),
                k.tolerance,
                pass,
                cell(&k.source)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::validate::{CheckResult, Tier};

    fn check(i: usize, pass: bool) -> CheckResult {
        CheckResult {
            quantity: format!("height at gauge {i}"),
            reference: Some(1.0),
            value: Some(if pass { 1.01 } else { 1.5 }),
            error: Some(if pass { 0.01 } else { 0.5 }),
            tolerance: "±10%".into(),
            pass,
            source: "a table".into(),
            note: None,
            axis: "",
            allowed: (Some(0.9), Some(1.1)),
        }
    }

    /// A full-tier case `name` of one run (`veg`, `secs` solver seconds) with these checks.
    fn one_case(name: &str, status: &str, checks: Vec<CheckResult>, secs: f64) -> CaseReport {
        CaseReport {
            name: name.into(),
            tier: Tier::Full,
            description: format!("{} checks", checks.len()),
            status: status.into(),
            checks,
            not_selected: vec![],
            run_seconds: [("veg".to_string(), secs)].into_iter().collect(),
        }
    }

    /// The part above the case descriptions fits a 24-line screen however many checks a case
    /// has: the count, one row per case, and the checks that did not pass (here one of 60 and
    /// a failed run); a run's error quoted in a table cannot break it.
    #[test]
    fn the_summary_opens_with_a_screen_of_cases_and_misses() {
        let mut checks: Vec<CheckResult> = (0..60).map(|i| check(i, i != 7)).collect();
        checks.push(CheckResult::failed_run("solver: p | q\nat t = 1 s"));
        let cases = vec![one_case("many", "failed", checks, 12.4)];
        let md = summary_markdown(&cases);
        let head: Vec<&str> = md.lines().take_while(|l| *l != "## Cases").collect();
        assert!(head.len() <= 24, "{}", head.join("\n"));
        assert!(md.contains("59 of 61 checks pass."), "{md}");
        assert!(
            md.contains("| many | full | failed | 59 of 61 | 1 | 12 |"),
            "{md}"
        );
        assert!(md.contains("## Not passed (2)"), "{md}");
        // two misses of one series stay two rows, and the head says nothing of folding
        let pair = summary_markdown(&[one_case(
            "pair",
            "ok",
            vec![check(1, false), check(2, false)],
            1.0,
        )]);
        assert!(pair.contains("| pair | height at gauge 2 |"), "{pair}");
        assert!(
            !pair.contains("are folded into one row"),
            "nothing folded: {pair}"
        );
        assert!(
            head.iter()
                .any(|l| l.starts_with("| many | height at gauge 7 | 1.0000 | 1.5000 | +50.0% |")),
            "{md}"
        );
        assert!(
            md.contains("run completed (solver: p \\| q at t = 1 s)"),
            "{md}"
        );
        // every check is still listed below, each in one row of eight cells
        let rows: Vec<&str> = md
            .lines()
            .skip_while(|l| *l != "## Every check")
            .filter(|l| l.starts_with("| many |"))
            .collect();
        assert_eq!(rows.len(), 61);
        for r in rows {
            assert_eq!(r.matches(" | ").count(), 7, "{r}");
        }
    }

    /// A series of misses (a height per gauge) takes one row of the head, with how many of the
    /// series missed, its first and last label and the ranges of reference, value and error;
    /// fewer than four stay one row each, and every miss is still in the table of every check.
    #[test]
    fn a_series_of_misses_folds_into_one_row() {
        let mut checks: Vec<CheckResult> = (0..30).map(|i| check(i, i % 3 != 0)).collect();
        for (i, k) in checks.iter_mut().enumerate() {
            if !k.pass {
                k.value = Some(1.2 + 0.01 * i as f64);
                k.error = Some(0.2 + 0.01 * i as f64);
            }
        }
        let mut other = check(99, false);
        other.quantity = "decay coefficient".into();
        checks.push(other);
        let cases = vec![one_case("series", "ok", checks, 1.0)];
        let md = summary_markdown(&cases);
        let head: Vec<&str> = md.lines().take_while(|l| *l != "## Cases").collect();
        assert!(md.contains("## Not passed (11)"), "{md}");
        let folded: Vec<&&str> = head
            .iter()
            .filter(|l| l.starts_with("| series | 10 of 30 checks"))
            .collect();
        assert_eq!(folded.len(), 1, "{md}");
        assert!(
            folded[0].contains("\"height at gauge 0\" … \"height at gauge 27\"")
                && folded[0].contains("| 1.0000 | 1.2000 … 1.4700 | +20.0% … +47.0% | ±10% |"),
            "{}",
            folded[0]
        );
        assert!(
            head.iter()
                .any(|l| l.starts_with("| series | decay coefficient | 1.0000 | 1.5000 |")),
            "{md}"
        );
        assert!(
            !head.iter().any(|l| l.contains("height at gauge 3 |")),
            "{md}"
        );
        let rows = md
            .lines()
            .skip_while(|l| *l != "## Every check")
            .filter(|l| l.contains("**NO**"))
            .count();
        assert_eq!(rows, 11);
    }
}
