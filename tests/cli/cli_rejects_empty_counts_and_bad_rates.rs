//! Counts of 0 (epochs, attempts, labels, scenes) and non-positive or non-finite learning rates are
//! refused at the command line, before anything runs or is written.

use crate::common;

use std::process::Command;

#[test]
fn zero_counts_and_bad_rates_are_refused_before_anything_runs() {
    let dir = common::temp_dir("cli-counts");
    let out = dir.path().join("out");
    let out_arg = out.display().to_string();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["train", "--learning-rate=-1", "--out", &out_arg],
            "finite number above 0",
        ),
        (
            vec!["train", "--learning-rate", "NaN", "--out", &out_arg],
            "finite number above 0",
        ),
        (
            vec!["train", "--learning-rate", "0", "--out", &out_arg],
            "finite number above 0",
        ),
        (
            vec!["train", "--epochs", "0", "--out", &out_arg],
            "at least 1",
        ),
        (
            vec![
                "eval",
                "--model",
                "oracle",
                "--headless",
                "--attempts",
                "0",
                "--out",
                &out_arg,
            ],
            "at least 1",
        ),
        (
            vec![
                "eval",
                "--model",
                "oracle",
                "--headless",
                "--attempts-per-object",
                "0",
                "--out",
                &out_arg,
            ],
            "at least 1",
        ),
        (
            vec![
                "label",
                "--headless",
                "--per-object",
                "0",
                "--out",
                &out_arg,
            ],
            "at least 1",
        ),
        (
            vec!["collect", "--headless", "--scenes", "0", "--out", &out_arg],
            "at least 1",
        ),
    ];
    for (args, says) in cases {
        let output = Command::new(env!("CARGO_BIN_EXE_pickmap"))
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .args(&args)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(!output.status.success(), "{args:?} was accepted");
        assert!(
            stderr.contains(says),
            "{args:?}: expected '{says}' in: {stderr}"
        );
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
}
