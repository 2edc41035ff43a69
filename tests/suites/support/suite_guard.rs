//! No test file is silently left out: with `autotests = false` (Cargo.toml) cargo builds
//! only the `[[test]]` targets, tests/suites/*.rs, so a tests/NAME.rs that no suite
//! declares would never compile nor run. This test fails, naming the file, when one is
//! missing from the suites or declared twice, when a suite is not a `[[test]]` target, or
//! when a DDS test file (tests/ros_*.rs, run in a network namespace) is not in
//! tests/suites/dds.rs, or another file is.

use std::collections::BTreeMap;
use std::path::Path;

/// The `mod NAME;` declarations of a suite root (the modules of its tests).
fn declared(text: &str) -> Vec<String> {
    text.lines()
        .filter_map(|l| l.trim().strip_prefix("mod ")?.strip_suffix(';'))
        .map(|name| name.trim().to_string())
        .collect()
}

#[test]
fn every_test_file_is_in_exactly_one_suite() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let cargo_toml = std::fs::read_to_string(root.join("Cargo.toml")).unwrap();
    let mut suite_of: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for entry in std::fs::read_dir(root.join("tests/suites")).unwrap() {
        let path = entry.unwrap().path();
        if !path.is_file() || path.extension().is_none_or(|e| e != "rs") {
            continue;
        }
        let suite = path.file_stem().unwrap().to_string_lossy().to_string();
        let target = format!("path = \"tests/suites/{suite}.rs\"");
        assert!(
            cargo_toml.contains(&target),
            "tests/suites/{suite}.rs is not a [[test]] target in Cargo.toml (add one with \
             {target})"
        );
        for name in declared(&std::fs::read_to_string(&path).unwrap()) {
            suite_of.entry(name).or_default().push(suite.clone());
        }
    }
    let mut problems = Vec::new();
    for entry in std::fs::read_dir(root.join("tests")).unwrap() {
        let path = entry.unwrap().path();
        if !path.is_file() || path.extension().is_none_or(|e| e != "rs") {
            continue;
        }
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        let want = if name.starts_with("ros_") {
            "dds"
        } else {
            "integration"
        };
        match suite_of.get(&name).map(Vec::as_slice) {
            None | Some([]) => problems.push(format!(
                "tests/{name}.rs is in no suite: add `#[path = \"../{name}.rs\"] mod {name};` \
                 to tests/suites/{want}.rs"
            )),
            Some([one]) if one == want => {}
            Some([one]) => problems.push(format!(
                "tests/{name}.rs is in tests/suites/{one}.rs, belongs in tests/suites/{want}.rs \
                 (DDS tests are tests/ros_*.rs, in dds.rs)"
            )),
            Some(many) => problems.push(format!("tests/{name}.rs is in several suites: {many:?}")),
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// The binaries are `test = false` in Cargo.toml (no test harness built for them: their
/// logic is in the library, tested there): a unit test written in one would never run.
#[test]
fn no_binary_holds_a_unit_test() {
    let bins = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/bin");
    for entry in std::fs::read_dir(bins).unwrap() {
        let path = entry.unwrap().path();
        if !path.is_file() {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            !text.contains("#[test]") && !text.contains("#[cfg(test)]"),
            "{} holds a unit test, but its [[bin]] is `test = false` in Cargo.toml: move the \
             test to the library, or set `test = true` (and run it in test-fast.sh)",
            path.display()
        );
    }
}
