//! Integration tests: `checks.toml` is validated on load (see tests.rs for the list).
//!
//! * every unknown name — run, gauge, tier, quantity field, table column — is an error that
//!   names the file, the check and the value;
//! * a check whose run failed is a failed check in the report, never an absent one;
//! * table-driven checks (`for_each`), table cells (`table`/`key`/`column`), gauge sets,
//!   lookups and gauge offsets give the numbers of the tables, on synthetic records whose answer
//!   is known;
//! * the quick-tier baseline notices a moved value and a missing check.

use meadow::validate::{self, baseline, Options, RunContext, RunFailure, Tier};
use std::f64::consts::PI;
use std::path::Path;

const CASE: &str = r#"
[flume]
length = 20.0
depth = 0.5
[wavemaker]
kind = "regular"
height = 0.1
period = 2.0
[run]
duration = 60.0
[[gauges]]
name = "a"
x = 2.0
[[gauges]]
name = "b"
x = 2.5
[[gauges]]
name = "c"
x = 6.0
[[gauges]]
name = "u"
x = 3.0
z = -0.2
kind = "velocity"
"#;

/// A case folder `tmp/case` with `CASE` and `checks`, and `tmp/data/t.csv`.
fn folder(tmp: &Path, checks: &str) -> std::path::PathBuf {
    let dir = tmp.join("case");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::create_dir_all(tmp.join("data")).unwrap();
    std::fs::write(dir.join("case.toml"), CASE).unwrap();
    std::fs::write(dir.join("checks.toml"), checks).unwrap();
    std::fs::write(
        tmp.join("data/t.csv"),
        "# test table\nid,gauge,x_from_a,height\n1,a,0.0,0.1\n2,b,0.5,0.08\n3,c,4.0,0.06\n",
    )
    .unwrap();
    dir
}

/// The load error of `checks`, as text.
fn load_error(checks: &str) -> String {
    let tmp = tempfile::tempdir().unwrap();
    let dir = folder(tmp.path(), checks);
    validate::load(&dir, tmp.path()).unwrap_err().to_string()
}

/// One run `r` and one check with the given quantity and tolerance.
fn one_check(quantity: &str, tolerance: &str) -> String {
    format!(
        "[[runs]]\nname = \"r\"\n[[checks]]\nlabel = \"the check\"\nquantity = {quantity}\n\
         reference = {{ value = 0.1 }}\ntolerance = {tolerance}\nsource = \"test\"\n"
    )
}

fn assert_names(e: &str, parts: &[&str]) {
    for p in parts {
        assert!(e.contains(p), "`{p}` missing from: {e}");
    }
}

#[test]
fn unknown_run_is_an_error_naming_file_check_and_run() {
    let e = load_error(&one_check(
        r#"{ kind = "hrms", run = "rr", at = "a" }"#,
        "{ quick = { rel = 0.1 } }",
    ));
    assert_names(
        &e,
        &[
            "checks.toml",
            "check 1 `the check`",
            "unknown run `rr`",
            "runs: r",
        ],
    );
}

#[test]
fn unknown_gauge_is_an_error_naming_file_check_and_gauge() {
    let e = load_error(&one_check(
        r#"{ kind = "hm0", run = "r", mean_over = ["a", "d"] }"#,
        "{ quick = { rel = 0.1 } }",
    ));
    assert_names(
        &e,
        &[
            "checks.toml",
            "check 1 `the check`",
            "unknown gauge `d`",
            "a, b, c",
        ],
    );
    // A velocity probe is not an elevation gauge.
    let e = load_error(&one_check(
        r#"{ kind = "hrms", run = "r", at = "u" }"#,
        "{ quick = { rel = 0.1 } }",
    ));
    assert_names(&e, &["check 1", "`u`", "velocity probe"]);
    // Nor is a gauge set that does not exist.
    let e = load_error(&one_check(
        r#"{ kind = "hm0", run = "r", mean_over = "along" }"#,
        "{ quick = { rel = 0.1 } }",
    ));
    assert_names(&e, &["check 1", "unknown gauge set `along`"]);
}

#[test]
fn unknown_tier_is_an_error_naming_file_check_and_tier() {
    let e = load_error(&one_check(
        r#"{ kind = "hrms", run = "r", at = "a" }"#,
        "{ fast = { rel = 0.1 } }",
    ));
    assert_names(
        &e,
        &[
            "checks.toml",
            "check 1 `the check`",
            "unknown field `fast`",
            "quick",
        ],
    );
    let runs = one_check(
        r#"{ kind = "hrms", run = "r", at = "a" }"#,
        "{ full = { rel = 0.1 } }",
    )
    .replace("name = \"r\"\n", "name = \"r\"\ntiers = [\"fast\"]\n");
    let e = load_error(&runs);
    assert_names(&e, &["checks.toml", "unknown variant `fast`", "quick"]);
}

#[test]
fn unknown_quantity_field_is_an_error_naming_file_check_and_field() {
    // The old one-letter spelling of a one-gauge quantity is not accepted.
    let e = load_error(&one_check(
        r#"{ kind = "hrms", run = "r", gauge = "a" }"#,
        "{ quick = { rel = 0.1 } }",
    ));
    assert_names(
        &e,
        &[
            "checks.toml",
            "check 1 `the check`",
            "unknown field `gauge`",
            "mean_over",
        ],
    );
    // A one-gauge quantity needs exactly one of at / mean_over.
    let e = load_error(&one_check(
        r#"{ kind = "hrms", run = "r", at = "a", mean_over = ["b"] }"#,
        "{ quick = { rel = 0.1 } }",
    ));
    assert_names(&e, &["check 1", "`at`", "`mean_over`"]);
}

#[test]
fn unknown_table_column_is_an_error_naming_file_check_and_column() {
    let checks = r#"
[[runs]]
name = "r"
[[checks]]
label = "H at {gauge}"
for_each = { table = "data/t.csv" }
quantity = { kind = "hrms", run = "r", at = "{gauge}" }
reference = { column = "heigth" }
tolerance = { quick = { rel = 0.1 } }
source = "test"
"#;
    let e = load_error(checks);
    assert_names(
        &e,
        &[
            "checks.toml",
            "check 1 `H at {gauge}`",
            "row 1 of data/t.csv",
            "`heigth`",
            "columns: id, gauge, x_from_a, height",
        ],
    );
    let e = load_error(
        &checks
            .replace("label = \"H at {gauge}\"", "label = \"H at {gauje}\"")
            .replace("heigth", "height"),
    );
    assert_names(&e, &["`{gauje}` is not a column"]);
    let e = load_error(
        &one_check(
            r#"{ kind = "hrms", run = "r", at = "a" }"#,
            "{ quick = { rel = 0.1 } }",
        )
        .replace(
            "reference = { value = 0.1 }",
            "reference = { table = \"data/t.csv\", key = { id = 2 }, column = \"hight\" }",
        ),
    );
    assert_names(
        &e,
        &[
            "check 1 `the check`",
            "`hight` is not a column of data/t.csv",
        ],
    );
    let e = load_error(
        &one_check(
            r#"{ kind = "hrms", run = "r", at = "a" }"#,
            "{ quick = { rel = 0.1 } }",
        )
        .replace(
            "reference = { value = 0.1 }",
            "reference = { table = \"data/t.csv\", key = { id = 7 }, column = \"height\" }",
        ),
    );
    assert_names(
        &e,
        &["check 1 `the check`", "no row of data/t.csv has id = 7"],
    );
}

/// A regular wave of height H(x) at each gauge: a sine of amplitude H/2 at 0.5 Hz, 20 Hz
/// sampling (so the zero-down-crossing Hrms is H exactly, the crests are sampled).
fn write_sines(toml: &str, out: &Path, height: &dyn Fn(f64) -> f64) {
    let case: toml::Value = toml::from_str(toml).unwrap();
    let gauges: Vec<(String, f64)> = case["gauges"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|g| g.get("kind").is_none())
        .map(|g| {
            (
                g["name"].as_str().unwrap().into(),
                g["x"].as_float().unwrap(),
            )
        })
        .collect();
    let mut s = String::from("time");
    for (n, _) in &gauges {
        s += &format!(",{n}");
    }
    s.push('\n');
    for i in 0..=1200 {
        let t = i as f64 / 20.0;
        s += &format!("{t}");
        for (_, x) in &gauges {
            s += &format!(",{:e}", 0.5 * height(*x) * (PI * t).cos());
        }
        s.push('\n');
    }
    std::fs::write(out.join("gauges.csv"), s).unwrap();
}

fn opts<'a>(tmp: &Path, runner: validate::Runner<'a>) -> Options<'a> {
    Options {
        tier: Tier::Quick,
        repo_root: tmp.to_path_buf(),
        reports: tmp.join("reports"),
        threads: 1,
        runner,
        reads_back: false,
        rows: Default::default(),
        reuse: None,
        resume: false,
        display: None,
    }
}

/// Heights 0.1, 0.08, 0.06 at the gauges a, b, c (those of the test table).
fn table_height(x: f64) -> f64 {
    if x < 2.2 {
        0.1
    } else if x < 3.0 {
        0.08
    } else {
        0.06
    }
}

/// Two runs, `good` and `bad`, and one check on each: the Hrms 0.1 of [`table_height`] at `a`.
const GOOD_AND_BAD: &str = r#"
[[runs]]
name = "good"
[[runs]]
name = "bad"
[[checks]]
quantity = { kind = "hrms", run = "good", at = "a" }
reference = { value = 0.1 }
tolerance = { quick = { rel = 1e-9 } }
source = "closed form"
[[checks]]
quantity = { kind = "hrms", run = "bad", at = "a" }
reference = { value = 0.1 }
tolerance = { quick = { rel = 1e-9 } }
source = "closed form"
"#;

/// The report of [`GOOD_AND_BAD`] when run `bad` failed: the check on `good` passes, the one on
/// `bad` is there, failed and naming the run, and a `run completed` failure says why (every
/// part of `why`).
fn assert_only_the_bad_run_failed(r: &validate::CaseReport, why: &[&str]) {
    let labels: Vec<&str> = r.checks.iter().map(|c| c.quantity.as_str()).collect();
    assert_eq!(labels, ["Hrms good@a", "Hrms bad@a", "run completed"]);
    assert!(r.checks[0].pass, "{:?}", r.checks[0]);
    assert!(!r.checks[1].pass && r.checks[1].note.as_deref().unwrap().contains("`bad`"));
    let note = r.checks[2].note.as_deref().unwrap();
    assert!(
        !r.checks[2].pass && why.iter().all(|w| note.contains(w)),
        "{note}"
    );
    assert!(!r.passed());
}

/// A run that fails leaves every check on it in the report, failed, with the reason, and a
/// `run completed` failure; the checks on the run that worked are evaluated.
#[test]
fn a_check_on_a_failed_run_is_failed_not_absent() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = folder(tmp.path(), GOOD_AND_BAD);
    let runner = |toml: &str, name: &str, _: &Path, out: &Path, _: &RunContext| {
        if name == "bad" {
            return Err(RunFailure("the solver stopped".into()));
        }
        write_sines(toml, out, &table_height);
        Ok(())
    };
    let r = validate::run_case_dir(&dir, &opts(tmp.path(), &runner)).unwrap();
    assert_only_the_bad_run_failed(&r, &["the solver stopped"]);
}

/// A run whose runner panics (a defect in the solver, say) is failed with the panic's message
/// like any failed run; the invocation does not wait for it forever (it did: the driver's channel
/// kept a sender alive while the panicking thread never reported). The case runs on a thread of
/// its own so that a regression fails this test after a minute instead of hanging it.
#[test]
fn a_run_that_panics_is_failed_not_waited_for() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = folder(tmp.path(), GOOD_AND_BAD);
    let root = tmp.path().to_path_buf();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let runner = |toml: &str, name: &str, _: &Path, out: &Path, _: &RunContext| {
            if name == "bad" {
                panic!("index 7 out of range in the bad run");
            }
            write_sines(toml, out, &table_height);
            Ok(())
        };
        let _ =
            tx.send(validate::run_case_dir(&dir, &opts(&root, &runner)).map_err(|e| e.to_string()));
    });
    let r = rx
        .recv_timeout(std::time::Duration::from_secs(60))
        .expect("the case finishes within a minute although a run panicked")
        .unwrap();
    assert_only_the_bad_run_failed(&r, &["panicked", "index 7 out of range"]);
}

/// `for_each` makes one check per table row — label, gauge (by name, and by offset from a gauge)
/// and reference from the row —, a `table`/`key`/`column` reference reads one cell, a gauge set
/// averages, and a `[lookup]` bound comes from the table: all compared with the heights the
/// records were made with.
#[test]
fn table_driven_checks_read_the_table() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = folder(
        tmp.path(),
        r#"
[analysis]
t_start = 0.0
[gauge_sets]
near = ["a", "b"]
[lookup]
smallest = { table = "data/t.csv", key = { id = 3 }, column = "height" }
[[runs]]
name = "r"
[[checks]]
label = "H at {gauge} (row {id})"
for_each = { table = "data/t.csv" }
quantity = { kind = "hrms", run = "r", at = "{gauge}" }
reference = { column = "height" }
tolerance = { quick = { rel = 1e-12 } }
source = "data/t.csv"
[[checks]]
label = "H {x_from_a} m from a"
for_each = { table = "data/t.csv" }
quantity = { kind = "hrms", run = "r", at = { x = "{x_from_a}", from = "a" } }
reference = { column = "height", scale = 2.0 }
tolerance = { quick = { rel = 1e-12 } }
source = "data/t.csv, doubled: fails"
[[checks]]
quantity = { kind = "hrms", run = "r", at = "b" }
reference = { table = "data/t.csv", key = { gauge = "b" }, column = "height" }
tolerance = { quick = { rel = 1e-12 } }
source = "data/t.csv"
[[checks]]
quantity = { kind = "hrms", run = "r", mean_over = "near" }
tolerance = { quick = { min = "{smallest}" } }
source = "data/t.csv"
"#,
    );
    let runner = |toml: &str, _: &str, _: &Path, out: &Path, _: &RunContext| {
        write_sines(toml, out, &table_height);
        Ok(())
    };
    let r = validate::run_case_dir(&dir, &opts(tmp.path(), &runner)).unwrap();
    let got: Vec<(&str, f64, Option<f64>, bool)> = r
        .checks
        .iter()
        .map(|c| (c.quantity.as_str(), c.value.unwrap(), c.reference, c.pass))
        .collect();
    let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
    let want = [
        ("H at a (row 1)", 0.1, Some(0.1), true),
        ("H at b (row 2)", 0.08, Some(0.08), true),
        ("H at c (row 3)", 0.06, Some(0.06), true),
        ("H 0.0 m from a", 0.1, Some(0.2), false),
        ("H 0.5 m from a", 0.08, Some(0.16), false),
        ("H 4.0 m from a", 0.06, Some(0.12), false),
        ("Hrms r@b", 0.08, Some(0.08), true),
        ("Hrms r@a+b", 0.09, None, true),
    ];
    assert_eq!(got.len(), want.len(), "{got:?}");
    for (g, w) in got.iter().zip(&want) {
        assert_eq!((g.0, g.3), (w.0, w.3), "{g:?}");
        assert!(close(g.1, w.1), "{g:?} vs {w:?}");
        assert_eq!(g.2.is_some(), w.2.is_some(), "{g:?}");
        if let (Some(a), Some(b)) = (g.2, w.2) {
            assert!(close(a, b), "{g:?} vs {w:?}");
        }
    }
    assert_eq!(r.checks[7].tolerance, "≥ 0.06");
}

/// `height = "spectral_hrms"` is √(8 m0): for a sine of height H that is H, the same as its
/// zero-down-crossing Hrms, so a decay fit and an attenuation read with it equal the ones read
/// with `hrms` and the heights the records were made with (1 − 0.06/0.1 = 0.4).
#[test]
fn spectral_hrms_of_a_sine_is_its_height() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = folder(
        tmp.path(),
        r#"
[analysis]
t_start = 0.0
[[runs]]
name = "r"
[[checks]]
quantity = { kind = "decay_beta", run = "r", gauges = ["a", "b", "c"], height = "spectral_hrms" }
reference = { measured = { kind = "decay_beta", run = "r", gauges = ["a", "b", "c"], height = "hrms" } }
tolerance = { quick = { rel = 1e-9 } }
source = "zero-down-crossing Hrms of a sine = its height"
[[checks]]
quantity = { kind = "attenuation", run = "r", from = "a", to = "c", height = "spectral_hrms" }
reference = { value = 0.4 }
tolerance = { quick = { rel = 1e-9 } }
source = "the record's heights"
[[runs]]
name = "v"
[runs.set]
vegetation = [{ x_start = 2.0, x_end = 6.0, height = 0.2, n = 1000.0, b = 0.01, cd = 1.0 }]
[[checks]]
label = "M&L spectral"
quantity = { kind = "hrms", run = "v", at = "a" }
reference = { theory = { name = "mendez_losada", run = "v", at = "a", height = "spectral_hrms" } }
tolerance = { quick = { rel = 100.0 } }
source = "Mendez & Losada with H0 = sqrt(8 m0)"
[[checks]]
label = "M&L crossing"
quantity = { kind = "hrms", run = "v", at = "a" }
reference = { theory = { name = "mendez_losada", run = "v", at = "a", height = "hrms" } }
tolerance = { quick = { rel = 100.0 } }
source = "Mendez & Losada with the zero-crossing H0"
"#,
    );
    let runner = |toml: &str, _: &str, _: &Path, out: &Path, _: &RunContext| {
        write_sines(toml, out, &table_height);
        Ok(())
    };
    let r = validate::run_case_dir(&dir, &opts(tmp.path(), &runner)).unwrap();
    assert_eq!(r.checks.len(), 4, "{:?}", r.checks);
    for c in &r.checks {
        assert!(c.pass, "{c:?}");
    }
    assert!(r.checks[0].value.unwrap() > 0.0, "{:?}", r.checks[0]);
    // Mendez & Losada's beta is proportional to H0: the same with either Hrms of a sine (the
    // Welch band holds the whole line: 1e-6), and not the sqrt(2) of an Hm0.
    let (spectral, crossing) = (
        r.checks[2].reference.unwrap(),
        r.checks[3].reference.unwrap(),
    );
    assert!(crossing > 0.0);
    assert!(
        (spectral / crossing - 1.0).abs() < 1e-6,
        "{spectral} vs {crossing}"
    );
}

/// The H0 of Dalrymple's and Mendez & Losada's decay is a wave height or an Hrms: `hm0`
/// (√2 Hrms) is a load error naming the theory and the allowed heights.
#[test]
fn vegetation_theories_refuse_hm0_as_their_height() {
    for (name, allowed) in [
        ("dalrymple", "`spectral_hrms`"),
        ("mendez_losada", "`spectral_hrms`"),
    ] {
        let checks = format!(
            "[[runs]]\nname = \"r\"\n[[checks]]\nlabel = \"the check\"\n\
             quantity = {{ kind = \"decay_beta\", run = \"r\", gauges = [\"a\", \"b\", \"c\"] }}\n\
             reference = {{ theory = {{ name = \"{name}\", run = \"r\", at = \"a\", height = \"hm0\" }} }}\n\
             tolerance = {{ quick = {{ rel = 0.1 }} }}\nsource = \"test\"\n"
        );
        let e = load_error(&checks);
        assert_names(
            &e,
            &[
                "checks.toml",
                "check 1 `the check`",
                name,
                "not `hm0`",
                allowed,
            ],
        );
    }
}

/// With a series, a check bound to a row (`row = "{id}"` in a `for_each` check) is evaluated on
/// that row only; a `--case NAME:ROW` selection that leaves its row out lists it as not
/// selected (and a bound row outside a tier's rows is a load error).
#[test]
fn row_bound_checks_follow_the_selection() {
    let tmp = tempfile::tempdir().unwrap();
    let checks = r#"
[series]
table = "data/t.csv"
key = "id"
[[runs]]
name = "r"
[[checks]]
label = "H at {gauge} on row {id}"
for_each = { table = "data/t.csv" }
row = "{id}"
quantity = { kind = "hrms", run = "r", at = "{gauge}" }
reference = { column = "height" }
tolerance = { quick = { rel = 1e-12 } }
source = "data/t.csv"
"#;
    let dir = folder(tmp.path(), checks);
    let runner = |toml: &str, _: &str, _: &Path, out: &Path, _: &RunContext| {
        write_sines(toml, out, &table_height);
        Ok(())
    };
    let mut o = opts(tmp.path(), &runner);
    let all = validate::run_case_dir(&dir, &o).unwrap();
    assert_eq!(all.checks.len(), 3);
    assert!(all.passed(), "{:?}", all.checks);
    o.rows.insert("case".into(), vec!["2".into()]);
    let one = validate::run_case_dir(&dir, &o).unwrap();
    let labels: Vec<&str> = one.checks.iter().map(|c| c.quantity.as_str()).collect();
    assert_eq!(labels, ["H at b on row 2"]);
    assert_eq!(one.not_selected, ["H at a on row 1", "H at c on row 3"]);
    let e = load_error(&format!("{checks}[tier.quick]\nrows = [\"1\"]\n"));
    assert_names(
        &e,
        &["check 1", "row `2` is not among the quick tier's rows (1)"],
    );
}

fn report(value: f64) -> validate::CaseReport {
    validate::CaseReport {
        name: "c".into(),
        tier: Tier::Quick,
        description: String::new(),
        status: "ok".into(),
        checks: vec![validate::CheckResult {
            quantity: "Hm0 r@a".into(),
            reference: Some(0.1),
            value: Some(value),
            error: None,
            tolerance: "±10%".into(),
            pass: true,
            source: "test".into(),
            note: None,
            axis: "Hm0 [m]",
            allowed: (Some(0.09), Some(0.11)),
        }],
        not_selected: Vec::new(),
        run_seconds: Default::default(),
    }
}

/// The baseline keeps what it was given (with the commit), accepts the same values, and names a
/// value that moved by more than its bound, a check it does not know and a case that was not
/// run.
#[test]
fn baseline_notices_moved_values_and_missing_checks() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join(baseline::FILE);
    let b = baseline::update(&path, &[report(0.0873)], tmp.path()).unwrap();
    assert_eq!(b, baseline::read(&path).unwrap());
    assert_eq!(b.cases["c"]["Hm0 r@a"].value, Some(0.0873));
    assert!(baseline::compare(&b, &[report(0.0873)], true).is_empty());
    let tiny = 0.0873 * (1.0 + 0.1 * baseline::REL_BOUND);
    assert!(baseline::compare(&b, &[report(tiny)], true).is_empty());
    let moved = baseline::compare(&b, &[report(0.0873 * 1.001)], true);
    assert_eq!(moved.len(), 1, "{moved:?}");
    assert_names(&moved[0], &["c: `Hm0 r@a`: value", "+1.000e-3 relative"]);
    let mut other = report(0.0873);
    other.checks[0].quantity = "Hm0 r@b".into();
    let d = baseline::compare(&b, &[other], true);
    assert_eq!(d.len(), 2, "{d:?}");
    assert!(d[0].contains("`Hm0 r@b` is not in the baseline"), "{d:?}");
    assert!(
        d[1].contains("`Hm0 r@a` is in the baseline but was not evaluated"),
        "{d:?}"
    );
    let d = baseline::compare(&b, &[], true);
    assert_eq!(d, ["case `c` is in the baseline but was not run"]);
    assert!(baseline::compare(&b, &[], false).is_empty());
}
