//! The quick tier's regression baseline, `validation/baseline_quick.json`: every quick-tier
//! check's computed value and reference, with the commit whose build produced them.
//!
//! The physical tolerances of the quick tier are wide (±25–35 %: its resolution is coarse), so
//! they would let a 20 % change of a result through unnoticed. The runs are bitwise reproducible
//! (any thread count, any number of cases at once), so the quick-tier test
//! (`tests/validation.rs`) also compares every value with this file and fails when one moves by
//! more than [`REL_BOUND`] relative (or [`ABS_BOUND`] absolute, for values near zero), or when a
//! check appears or disappears. A change that moves them on purpose regenerates the file with
//! `meadow validate --tier quick --update-baseline` (`--replay DIR` re-evaluates saved runs
//! instead of running them) and commits it with the change, saying in the commit message why the
//! values moved.

use super::spec::Tier;
use super::CaseReport;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// The baseline's file name, in the validation folder.
pub const FILE: &str = "baseline_quick.json";

/// Largest relative change of a value accepted against the baseline. The runs are bitwise
/// reproducible, so on one machine any change at all is a change of the code or of the
/// toolchain; the bound absorbs the decimal text of the file and last-bit differences of the
/// platform's maths library in the analysis, and is far below any change of the physics.
pub const REL_BOUND: f64 = 1e-6;

/// Largest absolute change accepted for values within `ABS_BOUND / REL_BOUND` of zero.
pub const ABS_BOUND: f64 = 1e-15;

/// The file.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Baseline {
    /// How the file is made and what it is for.
    pub about: String,
    /// The tier (always quick).
    pub tier: Tier,
    /// `git rev-parse HEAD` of the build that computed the values.
    pub commit: String,
    /// Whether that build had uncommitted changes under `src/`, `validation/`, `data/` or the
    /// manifests (then `commit` is only its parent).
    pub uncommitted_changes: bool,
    /// Case → check label → values.
    pub cases: BTreeMap<String, BTreeMap<String, Entry>>,
}

/// One check's numbers.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Entry {
    /// meadow's value (`null`: it could not be computed).
    pub value: Option<f64>,
    /// The reference (`null`: none, or it could not be computed).
    pub reference: Option<f64>,
}

const ABOUT: &str = "Quick-tier regression baseline: every quick-tier check's value and \
reference (src/validate/baseline.rs). Regenerate with `meadow validate --tier quick \
--update-baseline` and commit it with the change that moved the values, saying why in the \
commit message.";

/// The baseline entries of the reports' checks (the failures of runs, labelled `run completed`,
/// are not values and are left out: the test fails on them anyway).
pub fn entries(reports: &[CaseReport]) -> BTreeMap<String, BTreeMap<String, Entry>> {
    reports
        .iter()
        .map(|c| {
            let checks = c
                .checks
                .iter()
                .filter(|k| k.quantity != super::RUN_COMPLETED)
                .map(|k| {
                    let finite = |v: Option<f64>| v.filter(|x| x.is_finite());
                    let e = Entry {
                        value: finite(k.value),
                        reference: finite(k.reference),
                    };
                    (k.quantity.clone(), e)
                })
                .collect();
            (c.name.clone(), checks)
        })
        .collect()
}

/// Read the baseline at `path`.
pub fn read(path: &Path) -> Result<Baseline, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// Write the baseline of `reports` to `path`, keeping the entries of cases not in `reports`
/// from the file already there; `repo_root` is asked for the commit.
pub fn update(path: &Path, reports: &[CaseReport], repo_root: &Path) -> Result<Baseline, String> {
    let mut cases = read(path).map(|b| b.cases).unwrap_or_default();
    cases.extend(entries(reports));
    let (commit, uncommitted_changes) = git_state(repo_root, path);
    let b = Baseline {
        about: ABOUT.into(),
        tier: Tier::Quick,
        commit,
        uncommitted_changes,
        cases,
    };
    let text = serde_json::to_string_pretty(&b).map_err(|e| e.to_string())?;
    std::fs::write(path, text + "\n").map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(b)
}

/// Every difference between the baseline and the reports: a value or reference that moved
/// beyond the bounds, or a check or case present in one and not the other. Cases of the
/// baseline that `reports` does not hold are compared only if `all_cases`.
pub fn compare(b: &Baseline, reports: &[CaseReport], all_cases: bool) -> Vec<String> {
    let now = entries(reports);
    let mut out = Vec::new();
    for (case, checks) in &now {
        let Some(was) = b.cases.get(case) else {
            out.push(format!("case `{case}` is not in the baseline"));
            continue;
        };
        for (label, e) in checks {
            match was.get(label) {
                None => out.push(format!("{case}: `{label}` is not in the baseline")),
                Some(w) => out.extend(moved(case, label, w, e)),
            }
        }
        for label in was.keys().filter(|l| !checks.contains_key(*l)) {
            out.push(format!(
                "{case}: `{label}` is in the baseline but was not evaluated"
            ));
        }
    }
    if all_cases {
        for case in b.cases.keys().filter(|c| !now.contains_key(*c)) {
            out.push(format!("case `{case}` is in the baseline but was not run"));
        }
    }
    out
}

fn moved(case: &str, label: &str, was: &Entry, now: &Entry) -> Vec<String> {
    let mut out = Vec::new();
    for (what, a, b) in [
        ("value", was.value, now.value),
        ("reference", was.reference, now.reference),
    ] {
        let same = match (a, b) {
            (Some(a), Some(b)) => (a - b).abs() <= (REL_BOUND * a.abs()).max(ABS_BOUND),
            (None, None) => true,
            _ => false,
        };
        if !same {
            let rel = match (a, b) {
                (Some(a), Some(b)) if a != 0.0 => format!(" ({:+.3e} relative)", (b - a) / a.abs()),
                _ => String::new(),
            };
            out.push(format!(
                "{case}: `{label}`: {what} {} in the baseline, {} now{rel}",
                show(a),
                show(b)
            ));
        }
    }
    out
}

fn show(v: Option<f64>) -> String {
    v.map_or("none".into(), |x| format!("{x:e}"))
}

/// `(HEAD commit, whether the tree has uncommitted changes that can change the values)`;
/// `("unknown", true)` without git.
fn git_state(repo_root: &Path, baseline: &Path) -> (String, bool) {
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .arg("-C")
            .arg(repo_root)
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).into_owned())
    };
    let Some(head) = git(&["rev-parse", "HEAD"]) else {
        return ("unknown".into(), true);
    };
    let own = baseline
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default();
    let status = git(&[
        "status",
        "--porcelain",
        "--",
        "src",
        "validation",
        "data",
        "Cargo.toml",
        "Cargo.lock",
    ])
    .unwrap_or_default();
    let dirty = status.lines().any(|l| !l.ends_with(&own));
    (head.trim().to_string(), dirty)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Updating the baseline for one case leaves the other cases' entries exactly as they were
    /// in the file: the values read back are the values written (serde_json's float_roundtrip;
    /// without it 0.15156261252502035 came back as …037).
    #[test]
    fn other_cases_survive_an_update_bit_for_bit() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("baseline.json");
        let values = [
            0.15156261252502035,
            1.4318181818181819,
            0.09918693926880785,
            1e-300,
        ];
        let mut checks = BTreeMap::new();
        for (i, v) in values.iter().enumerate() {
            checks.insert(
                format!("check {i}"),
                Entry {
                    value: Some(*v),
                    reference: Some(v / 3.0),
                },
            );
        }
        let mut cases = BTreeMap::new();
        cases.insert("other".to_string(), checks.clone());
        let b = Baseline {
            about: ABOUT.into(),
            tier: Tier::Quick,
            commit: "x".into(),
            uncommitted_changes: false,
            cases,
        };
        std::fs::write(&path, serde_json::to_string_pretty(&b).unwrap()).unwrap();
        let after = update(&path, &[], dir.path()).unwrap();
        let back = read(&path).unwrap();
        for b in [&after, &back] {
            for (k, e) in &checks {
                let got = &b.cases["other"][k];
                assert_eq!(got.value.unwrap().to_bits(), e.value.unwrap().to_bits());
                assert_eq!(
                    got.reference.unwrap().to_bits(),
                    e.reference.unwrap().to_bits()
                );
            }
        }
    }
}
