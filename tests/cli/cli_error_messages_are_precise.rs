//! Error messages say what is wrong once and precisely: the OS's reason appears once, an output
//! "folder" that is a file says so, junk mesh files say which format they failed as, and a mesh
//! path that is a device rather than a file is not reported as missing.

use crate::common;

use std::process::Command;

fn run(args: &[&str]) -> String {
    let output = Command::new(env!("CARGO_BIN_EXE_pickmap"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .unwrap();
    assert!(!output.status.success(), "{args:?} succeeded");
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    stderr
        .lines()
        .find(|l| l.starts_with("error: "))
        .unwrap_or_else(|| panic!("{args:?}: no error line in {stderr}"))
        .to_string()
}

fn set_with_mesh(dir: &std::path::Path, mesh: &std::path::Path) -> String {
    let object = dir.join("Junk");
    std::fs::create_dir_all(&object).unwrap();
    let urdf = std::fs::read_to_string(common::assets().join("objects/YcbFoamBrick/model.urdf"))
        .unwrap()
        .replace(
            r#"<geometry><box size="0.077 0.092 0.055"/></geometry>"#,
            &format!(
                r#"<geometry><mesh filename="{}"/></geometry>"#,
                mesh.display()
            ),
        );
    std::fs::write(object.join("model.urdf"), urdf).unwrap();
    dir.display().to_string()
}

#[test]
fn messages_name_the_problem_once() {
    let dir = common::temp_dir("cli-messages");
    let missing = dir.path().join("nowhere");
    let line = run(&["info", "--object-set", &missing.display().to_string()]);
    assert_eq!(line.matches("os error 2").count(), 1, "{line}");

    let file = dir.path().join("a-file");
    std::fs::write(&file, b"x").unwrap();
    let line = run(&[
        "label",
        "--headless",
        "--per-object",
        "1",
        "--out",
        &file.display().to_string(),
    ]);
    assert!(line.contains("is a file, not a folder"), "{line}");

    let stl = dir.path().join("junk.stl");
    std::fs::write(&stl, b"solid x\nfoo bar\n").unwrap();
    let line = run(&[
        "info",
        "--object-set",
        &set_with_mesh(&dir.path().join("s1"), &stl),
    ]);
    assert!(
        line.contains("junk.stl") && line.contains("not a readable STL"),
        "{line}"
    );

    let obj = dir.path().join("junk.obj");
    std::fs::write(&obj, (0..=255u8).cycle().take(600).collect::<Vec<_>>()).unwrap();
    let line = run(&[
        "info",
        "--object-set",
        &set_with_mesh(&dir.path().join("s2"), &obj),
    ]);
    assert!(line.contains("junk.obj") && line.contains("OBJ"), "{line}");

    #[cfg(unix)]
    {
        let line = run(&[
            "info",
            "--object-set",
            &set_with_mesh(
                &dir.path().join("s3"),
                std::path::Path::new("/dev/zero.obj"),
            ),
        ]);
        assert!(line.contains("does not exist"), "{line}");
        let line = run(&[
            "info",
            "--object-set",
            &set_with_mesh(&dir.path().join("s4"), std::path::Path::new("/dev/zero")),
        ]);
        assert!(line.contains("not a regular file"), "{line}");
    }
}
