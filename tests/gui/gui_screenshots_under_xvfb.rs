//! The real app under Xvfb (`xvfb-run`, installed by .ci/run): label mode and train mode open, draw,
//! and their screenshots are not blank (the camera and scene views of label mode have content).
//! The desktop app paints with wgpu, so without a GPU adapter or without `xvfb-run` the test is
//! skipped with a notice (a display stack is the one thing the tests may need).

use crate::common;

use std::path::Path;
use std::process::Command;

fn screenshot(mode: &str, out: &Path) -> image::RgbaImage {
    let status = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1400x900x24"])
        .arg(env!("CARGO_BIN_EXE_pickmap"))
        .args(["gui", "--mode", mode, "--frames", "20", "--screenshot"])
        .arg(out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .status()
        .expect("xvfb-run starts (apt-get install xvfb xauth; .ci/run does)");
    assert!(
        status.success(),
        "pickmap gui --mode {mode} under xvfb-run: {status}"
    );
    image::open(out)
        .expect("the screenshot is a PNG")
        .to_rgba8()
}

/// Distinct colours in a region (a blank region has one or two).
fn colours(img: &image::RgbaImage, x0: u32, y0: u32, w: u32, h: u32) -> usize {
    let mut seen = std::collections::HashSet::new();
    for y in y0..(y0 + h).min(img.height()) {
        for x in x0..(x0 + w).min(img.width()) {
            seen.insert(img.get_pixel(x, y).0);
        }
    }
    seen.len()
}

#[test]
fn label_and_train_windows_draw_content() {
    const NAME: &str = "label_and_train_windows_draw_content";
    if common::gpu_or_skip(NAME).is_none() {
        return;
    }
    if Command::new("xvfb-run").arg("--help").output().is_err() {
        common::skip(NAME, "no xvfb-run (apt-get install xvfb xauth)");
        return;
    }
    let dir = common::temp_dir("xvfb");
    let label = screenshot("label", &dir.path().join("label.png"));
    assert!(
        label.width() >= 800 && label.height() >= 600,
        "{}x{}",
        label.width(),
        label.height()
    );
    // Left: the camera view (512 x 512 points below the tabs); right: the scene view.
    assert!(
        colours(&label, 10, 80, 500, 500) > 50,
        "camera view looks blank"
    );
    assert!(
        colours(&label, 560, 60, 600, 400) > 50,
        "scene view looks blank"
    );
    let train = screenshot("train", &dir.path().join("train.png"));
    assert!(
        colours(&train, 0, 0, train.width(), train.height()) > 20,
        "train window looks blank"
    );
}
