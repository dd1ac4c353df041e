//! Same seed, same poses bit for bit (after spawn-and-settle and after a grasp); another seed differs.

use crate::common;

use common::sim::{names, sim_with};

const OBJECTS: [&str; 3] = ["YcbTomatoSoupCan", "YcbHammer", "YcbFoamBrick"];

#[test]
fn spawn_and_grasp_are_bit_identical_for_a_seed() {
    let list = names(&OBJECTS);
    let mut a = sim_with(&OBJECTS);
    let mut b = sim_with(&OBJECTS);
    a.reset(7, &list).unwrap();
    b.reset(7, &list).unwrap();
    assert_eq!(a.pose_bits(), b.pose_bits(), "after spawn and settle");

    let mut renderer = common::renderer();
    let (grasp, _) =
        common::sim::oracle_world_grasp(&a, &mut renderer, 1).expect("a candidate on the can");
    let ra = a.execute_grasp(&grasp);
    let rb = b.execute_grasp(&grasp);
    assert_eq!(ra, rb);
    assert_eq!(a.pose_bits(), b.pose_bits(), "after a grasp");

    // A reset rebuilds the world: the same seed again gives the same scene.
    a.reset(7, &list).unwrap();
    b.reset(7, &list).unwrap();
    assert_eq!(a.pose_bits(), b.pose_bits());

    b.reset(8, &list).unwrap();
    assert_ne!(
        a.pose_bits(),
        b.pose_bits(),
        "a different seed gives a different scene"
    );
}
