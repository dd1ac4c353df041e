//! `pickmap bench compare` pairs two finished clutter runs by seed and says how they differ.

use crate::common;

use std::path::Path;

fn pickmap(args: &[&str]) -> (bool, String, String) {
    common::run_pickmap(args)
}

fn compare(a: &Path, b: &Path, extra: &[&str]) -> (bool, String, String) {
    let mut args = vec!["bench", "compare", a.to_str().unwrap(), b.to_str().unwrap()];
    args.extend_from_slice(extra);
    pickmap(&args)
}

#[test]
fn a_run_against_itself_and_against_an_edited_copy() {
    let dir = common::temp_dir("cli-compare");
    let run = dir.path().join("run");
    let (ok, _, stderr) = pickmap(&[
        "bench",
        "clutter",
        "--headless",
        "--renderer",
        "cpu",
        "--policy",
        "random",
        "--bins",
        "2",
        "--attempts",
        "2",
        "--out",
        run.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");

    let (ok, same, stderr) = compare(&run, &run.join("clutter.json"), &[]);
    assert!(ok, "{stderr}");
    assert!(same.contains("over 2 shared bins"), "{same}");
    assert!(same.contains("paired: +0.00 ± 0.00"), "{same}");
    assert!(same.contains("as many in 2, more in 0"), "{same}");
    assert!(same.contains("p = 1.000"), "{same}");

    // The same run with its first bin leaving two objects fewer, one of them lost.
    let text = std::fs::read_to_string(run.join("clutter.json")).unwrap();
    let report: serde_json::Value = serde_json::from_str(&text).unwrap();
    let edit = |left: i64, lost: i64, name: &str| {
        let mut r = report.clone();
        let bin = &mut r["policies"][0]["per_bin"][0];
        for (key, by) in [("left", left), ("lost", lost)] {
            bin[key] = (bin[key].as_i64().unwrap() + by).into();
        }
        let path = dir.path().join(name);
        std::fs::write(&path, r.to_string()).unwrap();
        path
    };
    let edited = edit(-2, 1, "edited.json");
    let (ok, diff, stderr) = compare(&run, &edited, &["--policy", "random"]);
    assert!(ok, "{stderr}");
    // Differences -2 and 0: mean -1, standard error 1.
    assert!(diff.contains("paired: -1.00 ± 1.00"), "{diff}");
    assert!(
        diff.contains("B left fewer in 1 bins, as many in 1, more in 0"),
        "{diff}"
    );
    // More objects left than were dropped is no run's result.
    let impossible = edit(16, 0, "impossible.json");
    let (ok, _, stderr) = compare(&run, &impossible, &[]);
    assert!(!ok && stderr.contains("seed 50000000"), "{stderr}");

    let (ok, _, stderr) = compare(&run, &edited, &["--policy", "oracle"]);
    assert!(
        !ok && stderr.contains("has no policy 'oracle'; it has: random"),
        "{stderr}"
    );
    let broken = dir.path().join("broken.json");
    std::fs::write(&broken, "{\"policies\": 3}").unwrap();
    let (ok, _, stderr) = compare(&run, &broken, &[]);
    assert!(!ok && stderr.contains("is not a clutter.json"), "{stderr}");
}
