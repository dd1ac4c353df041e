//! After the release over tote 2 the place checks that the open hand is empty: a block left lying
//! on the gripper's crossbar (as objects riding on another, or hung on a finger, stayed in the
//! bins) is tilted off into tote 2 instead of riding the swing home; without the tilt it comes home
//! with the hand at the carry's speed, and a hand that let go of everything tilts nothing.

use crate::common;

use nalgebra::{Isometry3, Translation3};
use pickmap::kinematics::ur5;
use pickmap::scene::workcell::Tote;
use pickmap::scene::{ObjectSet, Workcell};
use pickmap::sim::task::{Phase, Task, TaskStatus};
use pickmap::sim::{PhysicsParams, Sim};

/// Where the block lies on the palm's crossbar, in the flange frame (x: closing axis, z: toward the
/// tool tip; the crossbar's upper face is 0.07 m below the flange, its end 0.0625 m out): beside the
/// palm's 0.04 m cylinder, above the open finger.
const ON_THE_CROSSBAR_M: [f64; 3] = [0.0535, 0.0, 0.0625];

/// Runs a place with nothing held; once the jaw starts opening over tote 2, a 20 g block is put on
/// the crossbar if `block_on_hand`. Returns the phases seen and where the block ends.
fn place_with_block(block_on_hand: bool, physics: PhysicsParams) -> (Vec<Phase>, Isometry3<f64>) {
    let dir = common::temp_dir("block-on-hand");
    common::fixture::write_box_object(dir.path(), "Block", [0.015; 3], 0.02, 0.8);
    let set = ObjectSet::open(dir.path()).unwrap();
    let workcell = Workcell::load(&common::assets()).unwrap();
    let mut sim = Sim::with_physics(workcell, vec![set.load("Block").unwrap()], physics).unwrap();
    sim.reset(5, &["Block".to_string()]).unwrap();
    let mut task = Task::place(&sim);
    let mut phases: Vec<Phase> = Vec::new();
    let mut steps = 0;
    loop {
        steps += 1;
        assert!(steps < 240 * 60, "the place ends");
        match task.step(&mut sim) {
            TaskStatus::Running(p) => {
                if phases.last() != Some(&p) {
                    phases.push(p);
                    if p == Phase::Release && block_on_hand {
                        let flange = ur5::world_from_flange(&sim.arm_joints());
                        let [x, y, z] = ON_THE_CROSSBAR_M;
                        sim.set_object_pose(0, &(flange * Translation3::new(x, y, z)))
                            .unwrap();
                    }
                }
            }
            TaskStatus::Finished(_) => break,
        }
    }
    // Let whatever fell come to rest.
    for _ in 0..240 {
        sim.step();
    }
    let pose = sim.object_pose(&sim.objects()[0]);
    (phases, pose)
}

#[test]
fn a_block_left_on_the_open_hand_is_tilted_off_into_tote_2() {
    let (phases, pose) = place_with_block(true, PhysicsParams::default());
    assert!(
        phases.contains(&Phase::ShakeOff),
        "the hand still carried 20 g: {phases:?}"
    );
    let at = pose.translation.vector.into();
    assert!(
        Tote::Two.contains(&at) && at.z < 0.1,
        "the block lies in tote 2: {at:?}"
    );

    // No tilt: the block rides home with the hand, at the carry's speed, and is not thrown.
    let still = PhysicsParams {
        shake_tilt_rad: 0.0,
        ..PhysicsParams::default()
    };
    let (phases, pose) = place_with_block(true, still);
    assert!(!phases.contains(&Phase::ShakeOff), "{phases:?}");
    let at = pose.translation.vector.into();
    assert!(
        !Tote::Two.contains(&at) && Tote::One.is_over(&at),
        "the block came home over tote 1: {at:?}"
    );
}

#[test]
fn an_empty_hand_goes_home_without_a_tilt() {
    let (phases, _) = place_with_block(false, PhysicsParams::default());
    assert_eq!(
        phases,
        vec![Phase::MoveToPlace, Phase::Release, Phase::Return]
    );
}
