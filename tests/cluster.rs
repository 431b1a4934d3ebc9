//! Integration tests: `meadow validate --plan` / `--task` / `--collect` (see tests.rs), on the
//! tiny flume of `tests/data/slurm_root/` (three runs of a few seconds, one calibration). The
//! same comparison runs through a real Slurm in `.ci/slurm-test`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/slurm_root")
}

fn meadow() -> Command {
    Command::new(env!("CARGO_BIN_EXE_meadow"))
}

/// Run `cmd`, asserting the exit code; its stdout.
fn run(cmd: &mut Command, code: i32) -> String {
    run_both(cmd, code).0
}

/// [`run`], returning stdout and stderr.
fn run_both(cmd: &mut Command, code: i32) -> (String, String) {
    let out: Output = cmd.output().expect("the command starts");
    assert_eq!(
        out.status.code(),
        Some(code),
        "{cmd:?}\nstdout:\n{}\nstderr:\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    (
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// `SUMMARY.md` and `summary.json` of a reports folder with the solver's wall times taken out
/// (the only thing two makings of the same runs do not share): the last column, solver seconds,
/// of the cases table at the top of `SUMMARY.md`, and the values of `run_seconds` (its keys,
/// the runs, are kept).
fn without_wall_times(dir: &Path) -> (String, String) {
    let md = String::from_utf8(read(&dir.join("SUMMARY.md"))).unwrap();
    let mut in_cases = false;
    let md: Vec<String> = md
        .lines()
        .map(|l| {
            if l.starts_with("| case | tier | status |") {
                in_cases = true;
            } else if !l.starts_with('|') {
                in_cases = false;
            }
            match l.trim_end_matches(" |").rfind(" | ") {
                Some(a) if in_cases && !l.starts_with("|---") => format!("{} | … |", &l[..a]),
                _ => l.to_string(),
            }
        })
        .collect();
    let mut json: serde_json::Value =
        serde_json::from_slice(&read(&dir.join("summary.json"))).unwrap();
    for case in json["cases"].as_array_mut().unwrap() {
        for v in case["run_seconds"].as_object_mut().unwrap().values_mut() {
            *v = serde_json::Value::Null;
        }
    }
    (md.join("\n"), serde_json::to_string_pretty(&json).unwrap())
}

/// `--plan` writes the runs that can be assembled (round 1: `cal` and `order2`; `main` uses the
/// calibration measured on `cal` and waits), each task of the round's sbatch script run here by
/// bash as a Slurm array task would run it (one thread; the local validation runs on all cores),
/// `--plan` again writes round 2 (`main`, assembled with the calibration measured on the
/// finished `cal`), a third `--plan` has nothing left, and `--collect` writes reports equal to a
/// local `meadow validate` of the same case bit for bit: every check's value, reference, error
/// and verdict, the calibration, every run's case text and gauge record, the figures; only the
/// wall times differ. A collection before round 2 does not evaluate `main` silently: its checks
/// fail saying the run was not made. Then: an interrupted task is planned again, a failed one is
/// reported with its reason.
#[test]
fn planned_runs_collect_into_the_local_report_bitwise() {
    let tmp = tempfile::tempdir().unwrap();
    let (local, plan, early, collected) = (
        tmp.path().join("local"),
        tmp.path().join("plan"),
        tmp.path().join("early"),
        tmp.path().join("collected"),
    );
    let root = root();
    let t0 = std::time::Instant::now();
    run(
        meadow()
            .args(["validate", "--root"])
            .arg(&root)
            .arg("--out")
            .arg(&local),
        0,
    );
    let t_local = t0.elapsed().as_secs_f64();
    let plan_cmd = || {
        let mut c = meadow();
        c.args(["validate", "--root"])
            .arg(&root)
            .arg("--plan")
            .arg(&plan);
        c
    };
    // `--collect` of the plan into `out`, expecting exit code `code`.
    let collect = |out: &Path, code: i32| {
        run_both(
            meadow()
                .args(["validate", "--root"])
                .arg(&root)
                .arg("--collect")
                .arg(&plan)
                .arg("--out")
                .arg(out),
            code,
        )
    };
    let mut rounds: Vec<Vec<String>> = Vec::new();
    loop {
        let script = run(&mut plan_cmd(), 0).trim().to_string();
        if script.is_empty() {
            break;
        }
        let n = rounds.len() + 1;
        assert_eq!(
            PathBuf::from(&script),
            plan.canonicalize()
                .unwrap()
                .join(format!("round{n}.sbatch"))
        );
        let text = String::from_utf8(read(Path::new(&script))).unwrap();
        let runs: Vec<String> =
            String::from_utf8(read(&plan.join(format!("round{n}.runs"))).to_vec())
                .unwrap()
                .lines()
                .map(String::from)
                .collect();
        assert!(
            text.contains(&format!("#SBATCH --array=0-{}\n", runs.len() - 1))
                && text.contains("#SBATCH --cpus-per-task=1\n")
                && text.contains(&format!(
                    "MEADOW={}\n",
                    std::fs::canonicalize(env!("CARGO_BIN_EXE_meadow"))
                        .unwrap()
                        .display()
                )),
            "{text}"
        );
        if n == 1 {
            // main waits: its case cannot be assembled before cal is measured
            assert!(!plan.join("tiny_flume/main/case.toml").exists());
        }
        for i in 0..runs.len() {
            run(
                Command::new("bash")
                    .arg(&script)
                    .env("SLURM_ARRAY_TASK_ID", i.to_string())
                    .env("SLURM_CPUS_PER_TASK", "1"),
                0,
            );
        }
        if n == 1 {
            collect(&early, 1);
            let md = String::from_utf8(read(&early.join("SUMMARY.md"))).unwrap();
            assert!(md.contains("main: not made"), "{md}");
        }
        rounds.push(runs);
        assert!(rounds.len() <= 2, "{rounds:?}");
    }
    assert_eq!(
        rounds,
        [
            vec!["tiny_flume/cal".to_string(), "tiny_flume/order2".into()],
            vec!["tiny_flume/main".to_string()]
        ]
    );
    // The collection reads the runs back: it says so, and does not claim to have run them.
    let (_, said) = collect(&collected, 0);
    for run in ["cal", "order2", "main"] {
        assert!(
            said.contains(&format!("tiny_flume/{run}: reused the finished run")),
            "{said}"
        );
    }
    assert!(
        !said.contains("started") && !said.contains("finished in"),
        "{said}"
    );
    let (md_local, json_local) = without_wall_times(&local);
    let (md_collected, json_collected) = without_wall_times(&collected);
    assert_eq!(md_local, md_collected);
    assert_eq!(json_local, json_collected);
    assert!(md_local.contains("4 of 4 checks pass."), "{md_local}");
    let case = Path::new("tiny_flume");
    let mut files = vec![
        case.join("calibration_h_cal.json"),
        case.join("predicted_vs_reference.png"),
        case.join("heights_along_flume.png"),
        case.join("heights_along_flume_hrms.png"),
    ];
    for r in ["cal", "order2", "main"] {
        for f in ["case.toml", "gauges.csv", "timeseries.png", "spectra.png"] {
            files.push(case.join(r).join(f));
        }
    }
    for f in &files {
        assert!(
            read(&local.join(f)) == read(&collected.join(f)),
            "{} differs",
            f.display()
        );
    }
    eprintln!(
        "local validation {t_local:.1} s; plan, tasks and collection {:.1} s",
        t0.elapsed().as_secs_f64() - t_local
    );

    // A task that stopped half-way (no summary.json) is planned again, its outputs cleared...
    let main = plan.join("tiny_flume/main");
    std::fs::remove_file(main.join("summary.json")).unwrap();
    let script = run(&mut plan_cmd(), 0);
    assert!(script.trim().ends_with("round3.sbatch"), "{script}");
    assert_eq!(
        read(&plan.join("round3.runs")),
        b"tiny_flume/main
"
    );
    assert!(!main.join("gauges.csv").exists());
    // ...one the solver failed on (failed.json, as `--task` writes it, of the same case text) is
    // not: the plan is settled and the collection reports the solver's reason as a local run.
    let failed = serde_json::json!({
        "case_toml": String::from_utf8(read(&main.join("case.toml"))).unwrap(),
        "error": "solver: (test) the particles left the flume",
    });
    std::fs::write(main.join("failed.json"), failed.to_string()).unwrap();
    assert_eq!(run(&mut plan_cmd(), 0), "");
    let failed_out = tmp.path().join("failed");
    collect(&failed_out, 1);
    let md = String::from_utf8(read(&failed_out.join("SUMMARY.md"))).unwrap();
    assert!(
        md.contains("main: solver: (test) the particles left the flume"),
        "{md}"
    );
}

/// `--collect` and a second `--plan` refuse other options than the plan's, naming both; `--task`
/// refuses a folder that is not a planned run.
#[test]
fn plan_options_are_kept_and_checked() {
    let tmp = tempfile::tempdir().unwrap();
    let plan = tmp.path().join("plan");
    let root = root();
    let out = meadow()
        .args(["validate", "--tier", "full", "--root"])
        .arg(&root)
        .arg("--plan")
        .arg(&plan)
        .output()
        .unwrap();
    // no full-tier checks: nothing to run, a plan with no round
    assert!(out.status.success(), "{out:?}");
    assert!(out.stdout.is_empty(), "{out:?}");
    let out = meadow()
        .args(["validate", "--root"])
        .arg(&root)
        .arg("--collect")
        .arg(&plan)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("--tier full") && err.contains("--tier quick"),
        "{err}"
    );
    let out = meadow()
        .args(["validate", "--root"])
        .arg(&root)
        .arg("--task")
        .arg(tmp.path().join("nowhere/run"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("--task") && err.contains("no case `nowhere`"),
        "{err}"
    );
}
