//! Bad grasps are typed outcomes or errors, never panics: outside the image, no depth, non-finite, unreachable.

use crate::common;

use std::process::Command;

use nalgebra::Point3;
use pickmap::geometry::camera::{Camera, CameraError};
use pickmap::geometry::grasp::{ImageGrasp, WorldGrasp};
use pickmap::sim::task::{FailureReason, Task};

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
    assert!(!outcome.success());
    assert_eq!(outcome.failure(), Some(FailureReason::Unreachable));
}

#[test]
fn a_descent_through_the_unreachable_zone_by_the_base_fails_before_the_arm_moves() {
    // The start and end poses have joint solutions, but the straight descent to this point 0.15 m
    // from the base axis does not (an empty_bin run met it mid-descent before the planning check).
    let mut sim = common::sim::sim_with(&["YcbTennisBall"]);
    sim.reset(1, &common::sim::names(&["YcbTennisBall"]))
        .unwrap();
    let by_the_base = WorldGrasp {
        position_m: Point3::new(-0.026, 0.151, 0.022),
        yaw_rad: 0.785,
    };
    assert!(Task::grasp(&sim, &by_the_base).is_err());
    let before = sim.arm_joints();
    let outcome = sim.execute_grasp(&by_the_base);
    assert_eq!(outcome.failure(), Some(FailureReason::Unreachable));
    assert_eq!(outcome.sim_time_s, 0.0);
    assert_eq!(sim.arm_joints(), before, "the arm must not have moved");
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
