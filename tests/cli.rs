//! Command-line behaviour that spans subcommands: every subcommand answers `--help`, and the
//! README's example case file is a valid case (the README is what users copy from).

use std::process::Command;

fn meadow() -> Command {
    Command::new(env!("CARGO_BIN_EXE_meadow"))
}

/// Every subcommand (and every `theory` calculator) prints its help and exits 0.
#[test]
fn every_subcommand_has_help() {
    let top = meadow().arg("--help").output().unwrap();
    assert!(top.status.success());
    let text = String::from_utf8_lossy(&top.stdout);
    for sub in [
        "analyse",
        "reflection",
        "decay",
        "theory",
        "paddle",
        "run",
        "bench",
        "validate",
        "report",
        "dambreak",
    ] {
        assert!(text.contains(sub), "`meadow --help` does not list {sub}");
        let out = meadow().args([sub, "--help"]).output().unwrap();
        assert!(out.status.success(), "meadow {sub} --help failed");
        assert!(String::from_utf8_lossy(&out.stdout).contains("Usage"));
    }
    for calc in [
        "dispersion",
        "vegetation",
        "cd",
        "madsen",
        "transfer",
        "stream",
    ] {
        let out = meadow().args(["theory", calc, "--help"]).output().unwrap();
        assert!(out.status.success(), "meadow theory {calc} --help failed");
    }
}

/// The case file shown in README.md parses and validates (so users copying it get a valid case).
#[test]
fn readme_case_example_is_valid() {
    let readme = include_str!("../README.md");
    let start = readme
        .find("### A case file")
        .expect("README has a case-file section");
    let block = &readme[start..];
    let open = block.find("```toml\n").unwrap() + "```toml\n".len();
    let close = block[open..].find("```").unwrap();
    let toml_text = &block[open..open + close];
    let file = meadow::case::CaseFile::from_toml(toml_text).expect("README case parses");
    let case = file.validate("readme").expect("README case validates");
    assert_eq!(case.name, "my_case");
    assert_eq!(case.gauges.len(), 1);
    assert_eq!(case.vegetation.len(), 1);
}

/// A bad value in a case file is reported with the field, the value and the allowed range.
#[test]
fn bad_case_value_names_field_value_and_range() {
    let readme = include_str!("../README.md");
    let start = readme.find("### A case file").unwrap();
    let block = &readme[start..];
    let open = block.find("```toml\n").unwrap() + "```toml\n".len();
    let close = block[open..].find("```").unwrap();
    let bad = block[open..open + close].replace("tp = 1.5", "tp = -1.0");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    std::fs::write(&path, bad).unwrap();
    let out = meadow()
        .args(["paddle", path.to_str().unwrap(), "--out"])
        .arg(dir.path().join("out"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("wavemaker.tp") && err.contains("-1"), "{err}");
}

/// The `meadow` commands of the README's shell blocks, continuation lines joined and trailing
/// comments dropped, each as its arguments (without `meadow`).
fn readme_commands() -> Vec<Vec<String>> {
    let readme = include_str!("../README.md");
    let mut out = Vec::new();
    let mut rest = readme;
    while let Some(i) = rest.find("```sh\n") {
        let block = &rest[i + "```sh\n".len()..];
        let end = block.find("```").expect("closed shell block");
        let joined = block[..end].replace("\\\n", " ");
        for line in joined.lines() {
            let words: Vec<String> = line
                .split_whitespace()
                .take_while(|w| !w.starts_with('#'))
                .map(String::from)
                .collect();
            if words.first().map(String::as_str) == Some("meadow") {
                out.push(words[1..].to_vec());
            }
        }
        rest = &block[end + 3..];
    }
    out
}

/// Every `meadow` command the README shows works as shown. The quick ones are run, from a
/// scratch folder holding copies of the repository files they read (so nothing in the
/// repository is rewritten), and must exit 0 and print something. The long ones (a flume run,
/// the benchmark, a validation tier) are parsed with the real command-line definition here; the
/// paths they take are run by `resume_equals_uninterrupted_run` (run, checkpoint, resume),
/// `quick_tier_of_every_case_passes` (validate) and CI (`.ci/run`, which runs `cargo test
/// --release`, the README's test command). A new long command must be added to that list.
#[test]
fn readme_commands_run() {
    use clap::Parser;
    let repo = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let commands = readme_commands();
    assert!(
        commands.len() >= 15,
        "README shows {} commands",
        commands.len()
    );
    let long = ["run", "bench", "validate"];
    let dir = tempfile::tempdir().unwrap();
    let copy = |rel: &str| {
        let from = repo.join(rel);
        let to = dir.path().join(rel);
        if from.is_file() {
            std::fs::create_dir_all(to.parent().unwrap()).unwrap();
            std::fs::copy(&from, &to).unwrap();
        } else if from.is_dir() {
            for e in std::fs::read_dir(&from).unwrap() {
                let e = e.unwrap();
                if e.path().is_file() {
                    std::fs::create_dir_all(&to).unwrap();
                    std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
                }
            }
        }
    };
    let mut ran = 0;
    for args in &commands {
        let shown = format!("meadow {}", args.join(" "));
        let sub = args.first().map(String::as_str).unwrap_or("");
        if long.contains(&sub) {
            let argv = std::iter::once("meadow".to_string()).chain(args.iter().cloned());
            if let Err(e) = meadow::cli::Cli::try_parse_from(argv) {
                panic!("README command `{shown}` does not parse: {e}");
            }
            continue;
        }
        for a in args {
            copy(a);
        }
        let out = meadow()
            .args(args)
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "README command `{shown}` failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(!out.stdout.is_empty(), "`{shown}` printed nothing");
        ran += 1;
    }
    assert!(ran >= 12, "only {ran} README commands were run");
}

/// `meadow validate --replay DIR` reads the runs back from DIR and says so, run by run; it does
/// not print "started … finished in 0 s" for runs it did not make.
#[test]
fn replay_says_it_reads_the_runs_back() {
    let tmp = tempfile::tempdir().unwrap();
    let out = meadow()
        .args([
            "validate",
            "--tier",
            "quick",
            "--case",
            "zhu_2021_kelp5",
            "--replay",
            "reports/quick",
            "--out",
        ])
        .arg(tmp.path())
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{said}");
    for run in ["bare", "veg"] {
        assert!(
            said.contains(&format!("zhu_2021_kelp5/{run}: read back")),
            "{said}"
        );
    }
    assert!(
        !said.contains("started") && !said.contains("finished in"),
        "{said}"
    );
    assert!(tmp.path().join("SUMMARY.md").is_file());
}

/// `meadow validate --tier quick --case tiny_flume --jobs 1` on the test root
/// `tests/data/slurm_root`, into `out`.
fn tiny_validate(out: &std::path::Path) -> Command {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/slurm_root");
    let mut c = meadow();
    c.args([
        "validate",
        "--tier",
        "quick",
        "--case",
        "tiny_flume",
        "--jobs",
        "1",
    ])
    .arg("--root")
    .arg(root)
    .arg("--out")
    .arg(out);
    c
}

/// An interrupted `meadow validate` continues with `--resume`: each run writes a checkpoint at
/// every tenth of its duration; killed during its first run and given the same command with
/// `--resume`, it says that run resumed from its checkpoint, and every run's `gauges.csv` is
/// byte for byte that of an uninterrupted validation; no checkpoint is left behind. Without
/// `--resume` a checkpoint found there is removed and the run starts afresh. A checkpoint whose
/// run was started with other numerics than this build resolves (its `made_with.json`, here with
/// another coefh) is not resumed: `--resume` starts that run afresh and says why, and
/// `meadow run --resume` on its folder stops with an error naming the record.
#[test]
fn validate_resume_continues_an_interrupted_run_bit_for_bit() {
    let tmp = tempfile::tempdir().unwrap();
    let (whole, cut, fresh, other) = (
        tmp.path().join("whole"),
        tmp.path().join("cut"),
        tmp.path().join("fresh"),
        tmp.path().join("other"),
    );
    let o = tiny_validate(&whole).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let interrupt = |out: &std::path::Path| {
        let mut child = tiny_validate(out)
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        let ck = out.join("tiny_flume/cal/checkpoint.bin");
        let t0 = std::time::Instant::now();
        while !ck.is_file() {
            assert!(t0.elapsed().as_secs() < 120, "no checkpoint written");
            assert!(
                child.try_wait().unwrap().is_none(),
                "ended before a checkpoint"
            );
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
        child.kill().unwrap();
        child.wait().unwrap();
        assert!(ck.is_file(), "the killed run left its checkpoint");
    };
    interrupt(&cut);
    let o = tiny_validate(&cut).arg("--resume").output().unwrap();
    let said = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{said}");
    assert!(
        said.contains("tiny_flume/cal: resumed from its checkpoint (run 1 of 3"),
        "{said}"
    );
    assert!(
        said.contains("tiny_flume/order2: started (run 2 of 3"),
        "{said}"
    );
    interrupt(&fresh);
    let o = tiny_validate(&fresh).output().unwrap();
    let said_fresh = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{said_fresh}");
    assert!(
        said_fresh.contains("tiny_flume/cal: started (run 1 of 3"),
        "{said_fresh}"
    );
    interrupt(&other);
    let made = other.join("tiny_flume/cal/made_with.json");
    let mut record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&made).unwrap()).unwrap();
    let coefh = record["numerics"]["coefh"].as_f64().unwrap();
    record["numerics"]["coefh"] = serde_json::json!(coefh * 0.75);
    std::fs::write(&made, record.to_string()).unwrap();
    let o = meadow()
        .arg("run")
        .arg("--resume")
        .arg(other.join("tiny_flume/cal"))
        .output()
        .unwrap();
    let said_run = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{said_run}");
    assert!(
        said_run.contains("other numerics") && said_run.contains("made_with.json"),
        "{said_run}"
    );
    let o = tiny_validate(&other).arg("--resume").output().unwrap();
    let said_other = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{said_other}");
    assert!(
        said_other.contains("tiny_flume/cal: its checkpoint was made with other numerics")
            && said_other.contains("tiny_flume/cal: started (run 1 of 3"),
        "{said_other}"
    );
    for run in ["cal", "order2", "main"] {
        let read = |d: &std::path::Path| {
            std::fs::read(d.join("tiny_flume").join(run).join("gauges.csv")).unwrap()
        };
        assert!(read(&whole) == read(&cut), "{run}: resumed gauges differ");
        assert!(
            read(&whole) == read(&fresh),
            "{run}: restarted gauges differ"
        );
        assert!(
            read(&whole) == read(&other),
            "{run}: restarted (other numerics) gauges differ"
        );
        for d in [&whole, &cut, &fresh, &other] {
            assert!(
                !d.join("tiny_flume")
                    .join(run)
                    .join("checkpoint.bin")
                    .exists(),
                "{run}"
            );
        }
    }
}

/// `meadow validate` names each run it makes by case and plan position, and (its stderr not a
/// terminal, as in a log) writes the run's simulated time, throughput and ETA at every tenth of
/// its duration: nine lines per run between "started" and "finished".
#[test]
fn validate_names_each_run_and_logs_its_progress() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tiny_validate(tmp.path()).output().unwrap();
    let said = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{said}");
    for (k, run) in ["cal", "order2", "main"].iter().enumerate() {
        let label = format!("tiny_flume/{run}");
        let start = said
            .find(&format!("{label}: started (run {} of 3, ", k + 1))
            .unwrap_or_else(|| panic!("no start line for {label}: {said}"));
        let end = said
            .find(&format!("{label}: finished in "))
            .unwrap_or_else(|| panic!("no end line for {label}: {said}"));
        let lines: Vec<&str> = said[start..end]
            .lines()
            .filter(|l| l.starts_with(&format!("{label}: t = ")))
            .collect();
        assert_eq!(lines.len(), 9, "{label}: {lines:?}");
        for (i, l) in lines.iter().enumerate() {
            let t: f64 = l[format!("{label}: t = ").len()..]
                .split(' ')
                .next()
                .unwrap()
                .parse()
                .unwrap();
            let tenth = 0.6 * (i + 1) as f64;
            assert!(
                (tenth..tenth + 0.6).contains(&t)
                    && l.contains(" of 6.0 s, ")
                    && l.contains("ETA "),
                "{l}"
            );
        }
    }
}

/// `meadow dambreak` records, run by run, the numerics each run was made with (so a reader of
/// `summary.json` can tell the pair precision and wall model without knowing the build), and a
/// replay carries that record over instead of writing this build's defaults. The DualSPHysics
/// run's values are those of DualSPHysics 5.4's own 2D dam-break example (coefh 1.0, coefsound
/// 20, α 0.02, Fourtakas δ 0.1, dynamic boundaries), the settings the comparison is defined by.
#[test]
fn dambreak_summary_records_each_runs_numerics() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let st = meadow()
        .args(["dambreak", "--check", "speed", "--threads", "1", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        st.status.code().is_some() && out.join("summary.json").is_file(),
        "meadow dambreak --check speed wrote no summary: {}",
        String::from_utf8_lossy(&st.stderr)
    );
    let read = |p: &std::path::Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(p.join("summary.json")).unwrap()).unwrap()
    };
    let s = read(&out);
    let runs = s["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2, "speed needs the two a/30 runs: {runs:?}");
    let default = meadow::case::flume::Numerics::default();
    for r in runs {
        let n = &r["resolved_numerics"];
        match r["run"].as_str().unwrap() {
            "mm_default_a30" => {
                assert_eq!(n["coefh"].as_f64(), Some(default.coefh));
                assert_eq!(
                    n["pair_precision"],
                    serde_json::to_value(default.pair_precision).unwrap()
                );
            }
            "mm_dsph_a30" => {
                assert_eq!(n["coefh"].as_f64(), Some(1.0));
                assert_eq!(n["coefsound"].as_f64(), Some(20.0));
                assert_eq!(n["viscosity"].as_f64(), Some(0.02));
                assert_eq!(n["delta"].as_f64(), Some(0.1));
                assert_eq!(n["boundary"].as_str(), Some("dbc"), "{n}");
            }
            other => panic!("unexpected run {other}"),
        }
        assert!(n["pair_precision"].is_string(), "{n}");
    }
    let again = dir.path().join("replay");
    let st = meadow()
        .args(["dambreak", "--check", "speed", "--replay"])
        .arg(&out)
        .arg("--out")
        .arg(&again)
        .output()
        .unwrap();
    assert!(st.status.code().is_some());
    assert_eq!(
        read(&again)["runs"],
        s["runs"],
        "the replay changed the run records"
    );
}

/// `meadow validate --case X` against a `--root` that holds no case folder says so and names
/// the root (not an empty list of allowed cases); an unknown case in a real root lists them.
#[test]
fn validate_case_in_an_empty_root_names_the_root() {
    let tmp = tempfile::tempdir().unwrap();
    let out = meadow()
        .args(["validate", "--case", "regular_generation", "--root"])
        .arg(tmp.path())
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("holds no case folder") && err.contains(&*tmp.path().to_string_lossy()),
        "{err}"
    );
    let out = meadow()
        .args(["validate", "--case", "no_such_case"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("no such case") && err.contains("regular_generation"),
        "{err}"
    );
}
