//! Bad grasps are typed outcomes or errors, never panics: outside the image, no depth, non-finite, unreachable.

mod common;

use std::process::Command;

use nalgebra::Point3;
use pickmap::camera::{Camera, CameraError};
use pickmap::grasp::{ImageGrasp, WorldGrasp};
use pickmap::sim::task::FailureReason;

#[test]
fn unreachable_world_grasp_is_an_outcome() {
    let mut sim = common::sim::sim_with(&["YcbTennisBall"]);
    sim.reset(1, &common::sim::names(&["YcbTennisBall"]))
        .unwrap();
    let far = WorldGrasp {
        position_m: Point3::new(2.5, 0.0, 0.02),
        yaw_rad: 0.0,
    };
    let outcome = sim.execute_grasp(&far);
    assert!(!outcome.success);
    assert_eq!(outcome.reason, Some(FailureReason::Unreachable));
}

#[test]
fn image_grasps_outside_or_without_depth_are_errors() {
    let camera = Camera::homework_top_down();
    let err = camera
        .image_grasp_to_world(&ImageGrasp::new(128.0, 5.0, 0.0), 0.6)
        .unwrap_err();
    assert!(matches!(err, CameraError::PixelOutside { .. }), "{err}");
    let err = camera
        .image_grasp_to_world(&ImageGrasp::new(10.0, 5.0, 0.0), f64::NAN)
        .unwrap_err();
    assert!(matches!(err, CameraError::BadDepth { .. }), "{err}");
    let err = camera
        .image_grasp_to_world(&ImageGrasp::new(10.0, 5.0, 0.0), camera.intrinsics.far_m)
        .unwrap_err();
    assert!(matches!(err, CameraError::BadDepth { .. }), "{err}");
}

#[test]
fn cli_rejects_bad_grasps_with_a_message() {
    let run = |at: &str| {
        Command::new(env!("CARGO_BIN_EXE_pickmap"))
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .args([
                "grasp",
                "--headless",
                "--seed",
                "1",
                "--objects",
                "YcbTennisBall",
                "--at",
                at,
            ])
            .output()
            .unwrap()
    };
    let r = run("200,5,0");
    assert!(!r.status.success());
    assert!(
        String::from_utf8_lossy(&r.stderr).contains("outside the 128x128"),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    let r = run("20,5,nan");
    assert!(!r.status.success());
    assert!(String::from_utf8_lossy(&r.stderr).contains("not finite"));
    let r = run("20,5");
    assert!(!r.status.success());
    assert!(String::from_utf8_lossy(&r.stderr).contains("X,Y,ANGLE"));
}
