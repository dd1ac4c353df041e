//! `pickmap bench clutter` refuses bad input with a clear error before any bin runs.

use crate::common;

fn clutter(args: &[&str], out: &std::path::Path) -> (bool, String, String) {
    let mut all: Vec<std::ffi::OsString> = ["bench", "clutter", "--headless"]
        .iter()
        .chain(args)
        .map(|a| a.into())
        .collect();
    all.extend(["--out".into(), out.as_os_str().to_owned()]);
    common::run_pickmap(&all)
}

fn assert_refused(args: &[&str], out: &std::path::Path, says: &str) {
    let (ok, stdout, stderr) = clutter(args, out);
    assert!(!ok, "{args:?} was accepted: {stdout}");
    assert!(
        stderr.contains(says),
        "{args:?}: expected '{says}' in: {stderr}"
    );
    assert!(!stdout.contains(" seed "), "{args:?} ran a bin: {stdout}");
}

#[test]
fn bad_input_is_refused_before_any_bin() {
    let dir = common::temp_dir("cli-clutter");
    let out = dir.path().join("out");
    assert_refused(&["--policy", "oracle", "--bins", "0"], &out, "no bins");
    assert_refused(&["--policy", "oracel"], &out, "unknown policy 'oracel'");
    assert_refused(
        &["--policy", "oracle", "--policy", "oracle"],
        &out,
        "given twice",
    );
    assert_refused(
        &["--policy", "oracle", "--attempts", "0"],
        &out,
        "'--attempts <ATTEMPTS>': must be at least 1",
    );
    assert_refused(&["--policy", "oracle", "--jobs", "0"], &out, "--jobs");
    assert_refused(
        &["--policy", "oracle", "--bins", "100000"],
        &out,
        "more than 10000",
    );
    // An action-regression checkpoint whose sidecar claims it is an affordance model.
    let fake = dir.path().join("fake.safetensors");
    std::fs::copy("data/action_regression/best.safetensors", &fake).unwrap();
    std::fs::write(dir.path().join("fake.json"), r#"{"model": "affordance"}"#).unwrap();
    assert_refused(
        &["--policy", fake.to_str().unwrap()],
        &out,
        "missing tensor",
    );
    // A checkpoint that is not there, and one without a sidecar, cannot say their kind.
    let typo = dir.path().join("typo.safetensors");
    assert_refused(
        &["--policy", typo.to_str().unwrap()],
        &out,
        "does not exist",
    );
    let bare = dir.path().join("bare.safetensors");
    std::fs::copy("data/affordance/best.safetensors", &bare).unwrap();
    assert_refused(&["--policy", bare.to_str().unwrap()], &out, "sidecar");
    // The output is a file.
    let file = dir.path().join("a-file");
    std::fs::write(&file, "not a folder").unwrap();
    assert_refused(&["--policy", "oracle"], &file, "is a file");
    assert!(!out.exists(), "a refused run wrote {}", out.display());
}
