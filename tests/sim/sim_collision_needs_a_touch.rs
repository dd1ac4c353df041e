//! A failed grasp is called a collision only when the arm or palm really touched an object on the
//! way down: the palm's rail passing 1 cm above a box is a miss, the rail coming down on the box's
//! edge is a collision. (The solver keeps speculative contacts out to 2 cm, which are not touches.)

use crate::common;

use nalgebra::{Point3, Vector3};
use pickmap::geometry::grasp::WorldGrasp;
use pickmap::scene::{ObjectSet, Workcell};
use pickmap::sim::Sim;
use pickmap::sim::task::FailureReason;

/// Edge of the cube (m): wider than the 0.085 m jaw, so no grasp near it can lift it.
const CUBE_M: f64 = 0.1;

/// A grasp whose pads come down just beside the cube (2 mm clear of its side, along one of its
/// horizontal edges) with the tool tip at `tip_z_m`; the palm's rail, 4 mm wider than the pads on
/// each side, then overlaps the cube's top by 2 mm.
fn grasp_beside(sim: &Sim, gripper_pad_width_m: f64, tip_z_m: f64) -> WorldGrasp {
    let pose = sim.object_pose(&sim.objects()[0]);
    // The cube's most nearly horizontal axis.
    let axis = [Vector3::x(), Vector3::y(), Vector3::z()]
        .map(|a| pose.rotation * a)
        .into_iter()
        .min_by(|a, b| a.z.abs().total_cmp(&b.z.abs()))
        .unwrap();
    let offset_m = CUBE_M / 2.0 + gripper_pad_width_m / 2.0 + 0.002;
    let point = pose.translation.vector + axis * offset_m;
    WorldGrasp {
        position_m: Point3::new(point.x, point.y, tip_z_m),
        // Close across `axis`, so the pads' width lies along it.
        yaw_rad: axis.y.atan2(axis.x) + std::f64::consts::FRAC_PI_2,
    }
}

#[test]
fn the_rail_passing_above_a_box_is_a_miss_and_landing_on_it_a_collision() {
    let dir = common::temp_dir("collision-touch");
    common::fixture::write_box_object(dir.path(), "Cube", [CUBE_M; 3], 0.3, 0.8);
    let workcell = Workcell::load(&common::assets()).unwrap();
    let g = workcell.gripper_geometry;
    assert!(
        g.palm_bottom_width_m / 2.0 > g.pad_width_m / 2.0 + 0.003,
        "the rail must reach past the pads for this test: {g:?}"
    );
    let set = ObjectSet::open(dir.path()).unwrap();
    let mut sim = Sim::new(workcell, vec![set.load("Cube").unwrap()]).unwrap();
    let names = vec!["Cube".to_string()];

    sim.reset(11, &names).unwrap();
    let top_z_m = sim.object_position(&sim.objects()[0]).z + CUBE_M / 2.0;
    // The rail's lower face 1 cm above the cube's top.
    let tip_z_m = top_z_m + 0.01 - g.palm_above_tip_m;
    assert!(tip_z_m > g.min_tool_tip_z_m(), "{tip_z_m} m");
    let above = sim.execute_grasp(&grasp_beside(&sim, g.pad_width_m, tip_z_m));
    // A miss or a slip (the cube's edge lies between the closing pads' lines), never a collision.
    assert!(
        matches!(
            above.failure(),
            Some(FailureReason::Missed | FailureReason::Slipped)
        ),
        "{above:?}"
    );

    sim.reset(11, &names).unwrap();
    // The lowest tool tip puts the rail's face 2 cm below the cube's top.
    let low_z_m = g.min_tool_tip_z_m();
    assert!(low_z_m + g.palm_above_tip_m < top_z_m - 0.015);
    let onto = sim.execute_grasp(&grasp_beside(&sim, g.pad_width_m, low_z_m));
    assert_eq!(onto.failure(), Some(FailureReason::Collision), "{onto:?}");
}
