//! `label` run again on its folder removes the temporary files an interrupted run left, and refuses
//! to resume when an image that labels.json lists is missing, instead of reporting the folder done.

use crate::common;

use std::process::Command;

fn label(out: &std::path::Path) -> (bool, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_pickmap"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "label",
            "--headless",
            "--objects",
            "YcbTomatoSoupCan",
            "--per-object",
            "1",
            "--out",
        ])
        .arg(out)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .unwrap();
    (
        output.status.success(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

#[test]
fn stale_temporaries_go_and_a_missing_image_stops_the_resume() {
    let dir = common::temp_dir("label-resume");
    let out = dir.path().join("labels");
    std::fs::create_dir_all(&out).unwrap();
    // What a run killed during an atomic write leaves (a pid past Linux's pid range, so not alive).
    let ours = out.join("labels.tmp-4194305");
    std::fs::write(&ours, b"{").unwrap();
    // ... and safetensors' own temporary, untouched for two minutes; a fresh one may be in use.
    let old_tmp = out.join(".tmpAb12Cd");
    let fresh_tmp = out.join(".tmpEf34Gh");
    for p in [&old_tmp, &fresh_tmp] {
        std::fs::write(p, b"partial").unwrap();
    }
    std::fs::File::options()
        .write(true)
        .open(&old_tmp)
        .unwrap()
        .set_modified(std::time::SystemTime::now() - std::time::Duration::from_secs(120))
        .unwrap();
    let (ok, stderr) = label(&out);
    assert!(ok, "{stderr}");
    assert!(!ours.exists(), "the stale temporary is still there");
    assert!(
        !old_tmp.exists(),
        "the old safetensors temporary is still there"
    );
    assert!(
        fresh_tmp.exists(),
        "a fresh temporary (maybe in use) was removed"
    );
    let image = out.join("YcbTomatoSoupCan_0_rgb.png");
    assert!(image.is_file());

    std::fs::remove_file(&image).unwrap();
    let (ok, stderr) = label(&out);
    assert!(!ok, "resumed a folder whose image is missing");
    assert!(
        stderr.contains("YcbTomatoSoupCan_0_rgb.png") && stderr.contains("missing"),
        "{stderr}"
    );
}
