//! The tote and the gripper have the sizes the scene facts state (docs/ARCHITECTURE.md).

use crate::common;

use nalgebra::{Isometry3, Point3};
use pickmap::scene::chain::{JointPositions, link_poses};
use pickmap::scene::description::{JointKind, Shape};
use pickmap::scene::placement::model_aabb;
use pickmap::scene::workcell::{TOTE_FLOOR_TOP_M, TOTE_OUTER_SIZE_M};

#[test]
fn tote_outer_size_and_floor_height() {
    let tote = common::workcell().tote;
    let b = model_aabb(&tote);
    for (axis, expected) in TOTE_OUTER_SIZE_M.iter().enumerate() {
        assert!(
            (b.size()[axis] - expected).abs() < 1e-9,
            "axis {axis}: {}",
            b.size()[axis]
        );
    }
    assert!(b.min.z.abs() < 1e-9, "stands on the ground");
    // The scene facts: floor top about z = 0.012-0.016.
    assert!((0.012..=0.016).contains(&TOTE_FLOOR_TOP_M));
    let floor = tote.links[0]
        .collisions
        .iter()
        .find(|c| c.link_from_collision.translation.z < 0.05)
        .unwrap();
    let Shape::Box { size_m } = floor.shape else {
        panic!("floor is a box")
    };
    assert!(
        (floor.link_from_collision.translation.z + size_m.z / 2.0 - TOTE_FLOOR_TOP_M).abs() < 1e-9
    );
    assert_eq!(tote.links[0].collisions.len(), 5, "floor and four walls");
}

#[test]
fn gripper_opening_pads_and_tool_tip() {
    let gripper = common::workcell().gripper;
    let left = gripper.joint_index("left_finger_joint").unwrap();
    let right = gripper.joint_index("right_finger_joint").unwrap();
    for j in [left, right] {
        assert_eq!(gripper.joints[j].kind, JointKind::Prismatic);
        let l = gripper.joints[j].limits.unwrap();
        assert_eq!((l.lower, l.upper), (0.0, 0.0425));
    }
    assert_eq!(common::workcell().open_finger_m(), 0.0425);
    assert_eq!(
        gripper.joints[right].mimic.as_ref().unwrap().joint,
        "left_finger_joint"
    );
    let tip = gripper.link_index("tool_tip").unwrap();
    let pad_faces = |q: f64| {
        let mut positions = JointPositions::new();
        positions.insert("left_finger_joint".into(), q);
        let poses = link_poses(&gripper, &Isometry3::identity(), &positions);
        let l = poses[gripper.joints[left].child] * Point3::origin();
        let r = poses[gripper.joints[right].child] * Point3::origin();
        (l, r, poses[tip] * Point3::origin())
    };
    for q in [0.0, 0.02, 0.0425] {
        let (l, r, tip_point) = pad_faces(q);
        assert!(
            ((r - l).norm() - 2.0 * q).abs() < 1e-12,
            "opening at q = {q}: {}",
            (r - l).norm()
        );
        assert!(
            (tip_point.z - 0.15).abs() < 1e-12,
            "tool tip 0.15 m below the flange"
        );
    }
    // Pads: 0.022 wide x 0.0375 tall, centred on the tool tip height.
    let finger = &gripper.links[gripper.joints[left].child];
    let pad = finger
        .collisions
        .iter()
        .find(|c| matches!(c.shape, Shape::Box { size_m } if (size_m.z - 0.0375).abs() < 1e-9))
        .unwrap();
    let Shape::Box { size_m } = pad.shape else {
        unreachable!()
    };
    assert!((size_m.y - 0.022).abs() < 1e-9);
    assert!((pad.link_from_collision.translation.z - 0.15).abs() < 1e-9);
}
