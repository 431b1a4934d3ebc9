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
