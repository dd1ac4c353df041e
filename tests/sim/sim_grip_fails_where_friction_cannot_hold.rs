//! The grip holds what friction at the pads can hold and no more: a heavy box between slippery pads
//! falls out while the same box between rubber pads is carried; a heavy bar grasped at its far end
//! turns in the jaw while one grasped at its middle stays level; a grip force turned down at run
//! time drops the box the shipped force carries; fingers closing on nothing hold nothing.

use crate::common;

use std::path::Path;

use nalgebra::{Point3, Vector3};
use pickmap::geometry::grasp::WorldGrasp;
use pickmap::scene::{ObjectSet, Workcell};
use pickmap::sim::task::FailureReason;
use pickmap::sim::{PhysicsParams, Sim};

/// A simulator whose pads have friction `pad_friction`, able to spawn `name` from `dir`.
fn sim_for(dir: &Path, name: &str, pad_friction: f64) -> Sim {
    sim_with_physics(dir, name, pad_friction, PhysicsParams::default())
}

/// [`sim_for`] with the physics recipe `physics`.
fn sim_with_physics(dir: &Path, name: &str, pad_friction: f64, physics: PhysicsParams) -> Sim {
    let mut workcell = Workcell::load(&common::assets()).unwrap();
    for link in &mut workcell.gripper.links {
        if link.name.contains("finger") {
            link.contact.lateral_friction = Some(pad_friction);
        }
    }
    let set = ObjectSet::open(dir).unwrap();
    Sim::with_physics(workcell, vec![set.load(name).unwrap()], physics).unwrap()
}

/// A grasp across the object's horizontal extent `along_m` from its centre on its long axis,
/// at the height of its centre.
fn grasp_across(sim: &Sim, along_m: f64) -> WorldGrasp {
    let pose = sim.object_pose(&sim.objects()[0]);
    let long_axis = pose.rotation * Vector3::x();
    let point = pose.translation.vector + long_axis * along_m;
    // Close across the long axis.
    let yaw_rad = long_axis.y.atan2(long_axis.x) + std::f64::consts::FRAC_PI_2;
    WorldGrasp {
        position_m: Point3::new(point.x, point.y, pose.translation.z),
        yaw_rad,
    }
}

/// The angle (degrees) between the object's long axis and the horizontal plane.
fn tilt_deg(sim: &Sim) -> f64 {
    let axis = sim.object_pose(&sim.objects()[0]).rotation * Vector3::x();
    axis.z.abs().asin().to_degrees()
}

#[test]
fn a_heavy_box_slips_out_of_slippery_pads_and_not_out_of_rubber_ones() {
    let dir = common::temp_dir("heavy-box");
    // 4 kg (39 N) between two pads squeezing with 100 N each: friction 0.1 carries about 20 N,
    // friction 1.0 about 200 N.
    common::fixture::write_box_object(dir.path(), "HeavyBox", [0.05, 0.05, 0.05], 4.0, 0.1);
    let names = vec!["HeavyBox".to_string()];

    let mut rubber = sim_for(dir.path(), "HeavyBox", 1.0);
    rubber.reset(3, &names).unwrap();
    let grasp = grasp_across(&rubber, 0.0);
    let held = rubber.execute_grasp(&grasp);
    assert!(held.success(), "rubber pads carry 4 kg: {held:?}");

    let mut slippery = sim_for(dir.path(), "HeavyBox", 0.1);
    slippery.reset(3, &names).unwrap();
    let grasp = grasp_across(&slippery, 0.0);
    let dropped = slippery.execute_grasp(&grasp);
    assert!(
        !dropped.success(),
        "pads with friction 0.1 cannot lift 4 kg: {dropped:?}"
    );
    assert_eq!(
        dropped.failure(),
        Some(FailureReason::Slipped),
        "{dropped:?}"
    );
    assert!(slippery.held_object().is_none());
}

#[test]
fn a_grip_force_set_at_run_time_decides_whether_a_heavy_box_is_carried() {
    let dir = common::temp_dir("weak-grip");
    // 2 kg (19.6 N) between rubber pads (friction 1.0 against the box's 0.8, combined with Max):
    // the shipped 100 N a pad carries about 200 N; 5 N a pad carries about 10 N, half the weight.
    common::fixture::write_box_object(dir.path(), "HeavyBox", [0.05, 0.05, 0.05], 2.0, 0.8);
    let names = vec!["HeavyBox".to_string()];
    let weak = PhysicsParams::default()
        .with_overrides(&["grip_force_n=5"])
        .unwrap();
    for (physics, carried) in [(PhysicsParams::default(), true), (weak, false)] {
        let force = physics.grip_force_n;
        let mut sim = sim_with_physics(dir.path(), "HeavyBox", 1.0, physics);
        sim.reset(3, &names).unwrap();
        let outcome = sim.execute_grasp(&grasp_across(&sim, 0.0));
        assert_eq!(
            outcome.success(),
            carried,
            "grip force {force} N a pad on 2 kg: {outcome:?}"
        );
    }
}

#[test]
fn a_long_heavy_bar_turns_in_the_jaw_when_grasped_at_its_end() {
    let dir = common::temp_dir("heavy-bar");
    // 3 kg, 0.4 m long: held 0.16 m from its middle it pulls with about 4.7 N m about the closing
    // axis, more than the pads' torsional friction (about 1 x 200 N x 1 cm); held at the middle, none.
    common::fixture::write_box_object(dir.path(), "HeavyBar", [0.4, 0.03, 0.03], 3.0, 0.8);
    let names = vec!["HeavyBar".to_string()];
    let mut sim = sim_for(dir.path(), "HeavyBar", 1.0);

    sim.reset(5, &names).unwrap();
    assert!(tilt_deg(&sim) < 5.0, "the bar lies flat after the drop");
    let middle = sim.execute_grasp(&grasp_across(&sim, 0.0));
    assert!(middle.success(), "{middle:?}");
    let level = tilt_deg(&sim);
    assert!(
        level < 5.0,
        "held at its middle the bar stays level: {level:.1} deg"
    );

    sim.reset(5, &names).unwrap();
    let end = sim.execute_grasp(&grasp_across(&sim, 0.16));
    let turned = tilt_deg(&sim);
    assert!(
        turned > 30.0,
        "held at its end the bar turns in the jaw: {turned:.1} deg ({end:?})"
    );
}

#[test]
fn fingers_closing_on_nothing_hold_nothing() {
    let dir = common::temp_dir("nothing");
    common::fixture::write_box_object(dir.path(), "SmallBox", [0.04, 0.04, 0.04], 0.1, 0.8);
    let mut sim = sim_for(dir.path(), "SmallBox", 1.0);
    sim.reset(7, &["SmallBox".to_string()]).unwrap();
    let pose = sim.object_pose(&sim.objects()[0]);
    // 0.15 m beside the box.
    let grasp = WorldGrasp {
        position_m: Point3::new(pose.translation.x, pose.translation.y + 0.15, 0.05),
        yaw_rad: 0.0,
    };
    let outcome = sim.execute_grasp(&grasp);
    assert_eq!(
        outcome.failure(),
        Some(FailureReason::Missed),
        "{outcome:?}"
    );
    assert!(sim.held_object().is_none());
}
