//! The shipped improved model, fed observations from the CPU rasteriser and from the wgpu renderer,
//! picks the same grasps (angle, and pixel within half a pixel) in the 15 pick_training attempts
//! (the homework's scenes, `eval` from the command line); at most one may differ. Skipped, with a notice, where there is no GPU adapter.

use crate::common;

use std::process::Command;

fn pick_training(renderer: &str, out: &std::path::Path) -> serde_json::Value {
    let output = Command::new(env!("CARGO_BIN_EXE_pickmap"))
        .args(["eval", "--headless", "--task", "pick_training"])
        .args([
            "--model",
            "affordance_improved",
            "--renderer",
            renderer,
            "--out",
        ])
        .arg(out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("pickmap runs");
    assert!(
        output.status.success(),
        "eval --renderer {renderer}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let text = std::fs::read_to_string(out.join("eval_pick_training_vis/results.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

#[test]
fn both_renderers_lead_to_the_same_grasps() {
    if common::gpu_or_skip("both_renderers_lead_to_the_same_grasps").is_none() {
        return;
    }
    let dir = common::temp_dir("pick-agreement");
    let gpu = pick_training("gpu", &dir.path().join("gpu"));
    let cpu = pick_training("cpu", &dir.path().join("cpu"));
    let (a, b) = (
        gpu["attempts"].as_array().unwrap(),
        cpu["attempts"].as_array().unwrap(),
    );
    assert_eq!(a.len(), 15);
    assert_eq!(b.len(), 15);
    // The same grasp: the same angle and a pixel within half a pixel (a pick moved onto the middle
    // of its surface is a centroid of world points, which depth a few 1e-7 m apart moves in its
    // last digits).
    let same = |g: &serde_json::Value, h: &serde_json::Value| {
        let f = |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap();
        f(g, "angle_deg") == f(h, "angle_deg")
            && (f(g, "x") - f(h, "x")).hypot(f(g, "y") - f(h, "y")) <= 0.5
    };
    let differ: Vec<usize> = (0..15)
        .filter(|&i| !same(&a[i]["image_grasp"], &b[i]["image_grasp"]))
        .collect();
    eprintln!(
        "{} of 15 grasps differ {differ:?}; successes gpu {} cpu {}",
        differ.len(),
        gpu["successes"],
        cpu["successes"]
    );
    assert!(differ.len() <= 1, "attempts {differ:?} differ");
}
