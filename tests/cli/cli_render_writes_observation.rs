//! `pickmap render --headless` writes the observation files; bad arguments fail with a clear message.

use crate::common;

use std::process::Command;

use pickmap::geometry::observation::read_npy_f32;

fn pickmap() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_pickmap"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

#[test]
fn render_writes_rgb_depth_and_mask() {
    let out = common::temp_dir("cli-render");
    let status = pickmap()
        .args([
            "render",
            "--headless",
            "--seed",
            "3",
            "--objects",
            "YcbHammer",
            "YcbTennisBall",
            "--view",
            "160x120",
            "--out",
        ])
        .arg(out.path())
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    for name in [
        "rgb.png",
        "depth.png",
        "mask.png",
        "mask_color.png",
        "view.png",
    ] {
        let img = image::open(out.path().join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        let expected = if name == "view.png" {
            (160, 120)
        } else {
            (128, 128)
        };
        assert_eq!((img.width(), img.height()), expected, "{name}");
    }
    let (rows, cols, depth) = read_npy_f32(&out.path().join("depth.npy")).unwrap();
    assert_eq!((rows, cols), (128, 128));
    assert!(
        (depth[64 * 128 + 64] - 0.695).abs() < 0.1,
        "depth near the tote floor or an object"
    );
    let mask = image::open(out.path().join("mask.png")).unwrap().to_luma8();
    let ids: std::collections::BTreeSet<u8> = mask.pixels().map(|p| p[0]).collect();
    assert_eq!(
        ids.into_iter().collect::<Vec<_>>(),
        vec![0, 1, 2],
        "background and two objects"
    );
}

/// Runs `render --headless ARGS --out DIR`, expects it to fail, and returns its stderr.
fn failing_render(cmd: &mut Command, args: &[&str]) -> String {
    let out = common::temp_dir("cli-bad");
    let r = cmd
        .arg("render")
        .arg("--headless")
        .args(args)
        .arg("--out")
        .arg(out.path())
        .output()
        .unwrap();
    assert!(!r.status.success(), "render {args:?} should fail");
    String::from_utf8_lossy(&r.stderr).into_owned()
}

#[test]
fn unknown_object_and_missing_object_set_are_reported() {
    let err = failing_render(&mut pickmap(), &["--objects", "YcbUnicorn"]);
    assert!(
        err.contains("YcbUnicorn") && err.contains("YcbHammer"),
        "{err}"
    );
    let err = failing_render(&mut pickmap(), &["--object-set", "/no/such/dir"]);
    assert!(err.contains("/no/such/dir"), "{err}");
}

#[test]
fn without_an_adapter_auto_renders_on_the_cpu_and_gpu_names_the_way_out() {
    // On Linux the Metal backend is not there: asking wgpu for it leaves no adapter at all.
    let err = failing_render(
        pickmap().env("WGPU_BACKEND", "metal"),
        &["--objects", "YcbHammer", "--renderer", "gpu"],
    );
    assert!(
        err.contains("no GPU adapter")
            && err.contains("--renderer cpu")
            && err.contains("mesa-vulkan-drivers"),
        "{err}"
    );
    let out = common::temp_dir("cli-no-adapter");
    let r = pickmap()
        .env("WGPU_BACKEND", "metal")
        .env("RUST_LOG", "info")
        .args(["render", "--headless", "--objects", "YcbHammer", "--out"])
        .arg(out.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert!(r.status.success(), "{stderr}");
    assert!(
        stderr.contains("rendering on the CPU: no usable GPU adapter"),
        "the choice is logged with its reason: {stderr}"
    );
    assert!(out.path().join("rgb.png").is_file());
}
