//! A grasp opens the jaw first: an object still held from an earlier grasp drops out, and a new
//! grasp that picks it up again is an honest success, not the "stuck in gripper" failure that is
//! kept for objects wedged in the fully open jaw.

use crate::common;

use common::sim::{names, oracle_world_grasp, sim_with};
use pickmap::scene::workcell::Tote;
use pickmap::sim::task::FailureReason;

#[test]
fn grasping_again_without_placing_drops_the_object_and_can_pick_it_again() {
    let can = "YcbTomatoSoupCan";
    let mut renderer = common::renderer();
    let mut sim = sim_with(&[can]);
    sim.reset(401, &names(&[can])).unwrap();
    let (grasp, _) = oracle_world_grasp(&sim, &mut renderer, 1).unwrap();
    let first = sim.execute_grasp(&grasp);
    assert_eq!(first.held_object(), Some(can), "{first:?}");
    assert!(sim.object_between_pads().is_some());

    // The same grasp again, from home: the jaw opens first and the can falls out, so whatever
    // this grasp ends with, it is not an object wedged in the open jaw.
    let again = sim.execute_grasp(&grasp);
    assert_ne!(
        again.failure(),
        Some(FailureReason::StuckInGripper),
        "a can that dropped out of the open jaw is not wedged: {again:?}"
    );
    if again.success() {
        return;
    }
    // It fell back into tote 1 and nothing holds it; fresh grasps on where it lies lift it.
    let lying = sim.object_position(&sim.objects()[0]);
    assert!(Tote::One.contains(&lying), "the can fell to {lying:?}");
    assert!(sim.object_between_pads().is_none(), "{again:?}");
    // Not every oracle grasp on a can lying where it fell holds (with the shipped recipe the first,
    // 18 mm below the lying can's axis, closes on nothing), so it gets three tries, each planned
    // on where the can lies then.
    let mut tries = Vec::new();
    for _ in 0..3 {
        let (fresh, _) = oracle_world_grasp(&sim, &mut renderer, 1).unwrap();
        let outcome = sim.execute_grasp(&fresh);
        if outcome.held_object() == Some(can) {
            return;
        }
        tries.push(outcome);
    }
    panic!("three fresh grasps did not lift the can again: {tries:?}");
}
