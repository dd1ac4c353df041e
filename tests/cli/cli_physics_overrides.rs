//! `--physics KEY=VALUE` changes the simulation's recipe for one run: `pickmap physics` prints the
//! recipe in effect, a misspelt key or a bad value is an error naming the parameters, and a
//! command that does not simulate has no such flag (an error, not a flag silently ignored).

use std::process::{Command, Output};

fn pickmap(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pickmap"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .unwrap()
}

#[test]
fn overrides_show_in_the_recipe_and_bad_ones_are_refused() {
    let shipped = pickmap(&["physics"]);
    assert!(shipped.status.success());
    let shipped: serde_json::Value = serde_json::from_slice(&shipped.stdout).unwrap();
    // The homework's PyBullet step and the 2F-85's grip force.
    assert_eq!(shipped["dt_s"], serde_json::json!(1.0 / 240.0));
    assert_eq!(shipped["grip_force_n"], serde_json::json!(70.0));

    let changed = pickmap(&[
        "physics",
        "--physics",
        "grip_force_n=80",
        "--physics",
        "solver_iterations=12",
    ]);
    assert!(changed.status.success());
    let changed: serde_json::Value = serde_json::from_slice(&changed.stdout).unwrap();
    assert_eq!(changed["grip_force_n"], serde_json::json!(80.0));
    assert_eq!(changed["solver_iterations"], serde_json::json!(12));
    assert_eq!(changed["dt_s"], shipped["dt_s"]);

    for (args, says) in [
        (
            &["physics", "--physics", "grip_force=80"][..],
            "there is no physics parameter 'grip_force'",
        ),
        (
            &["physics", "--physics", "grip_force_n=-3"][..],
            "must be above 0",
        ),
        (
            &["physics", "--physics", "grip_force_n=NaN"][..],
            "not a number",
        ),
        (
            &["physics", "--physics", "grip_force_n"][..],
            "is not KEY=VALUE",
        ),
        (
            &[
                "make-objects",
                "--physics",
                "grip_force_n=80",
                "--out",
                "unused",
            ][..],
            "unexpected argument '--physics'",
        ),
    ] {
        let out = pickmap(args);
        assert!(!out.status.success(), "{args:?} succeeded");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(says), "{args:?}: {stderr}");
    }
}
