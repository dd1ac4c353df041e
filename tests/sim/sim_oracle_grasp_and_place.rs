//! Oracle grasps lift single objects, and a place puts the held object into tote 2.

use crate::common;

use common::sim::{names, oracle_world_grasp, sim_with};

#[test]
fn oracle_grasps_lift_training_objects() {
    let mut renderer = common::renderer();
    let mut successes = 0;
    let mut tried = 0;
    for (name, seeds) in [
        ("YcbTomatoSoupCan", [401u64, 402, 406]),
        ("YcbMediumClamp", [100, 101, 102]),
        ("YcbHammer", [1, 2, 3]),
    ] {
        let mut sim = sim_with(&[name]);
        for seed in seeds {
            sim.reset(seed, &names(&[name])).unwrap();
            let Some((grasp, _)) = oracle_world_grasp(&sim, &mut renderer, 1) else {
                continue;
            };
            tried += 1;
            let outcome = sim.execute_grasp(&grasp);
            if outcome.success() {
                assert_eq!(outcome.held_object(), Some(name));
                assert!(
                    outcome.opening_m > 0.002
                        && outcome.opening_m < 2.0 * common::workcell().open_finger_m(),
                    "{outcome:?}"
                );
                successes += 1;
            }
        }
    }
    assert!(
        tried >= 8,
        "the oracle found candidates on {tried} of 9 scenes"
    );
    assert!(
        successes >= 7,
        "{successes} of {tried} oracle grasps lifted their object"
    );
}

#[test]
fn place_moves_the_held_object_to_tote_two_and_a_miss_holds_nothing() {
    let mut renderer = common::renderer();
    let mut sim = sim_with(&["YcbTomatoSoupCan"]);
    sim.reset(401, &names(&["YcbTomatoSoupCan"])).unwrap();
    let (grasp, _) = oracle_world_grasp(&sim, &mut renderer, 1).unwrap();
    let outcome = sim.execute_grasp(&grasp);
    assert!(outcome.success(), "{outcome:?}");
    let placed = sim.execute_place();
    assert!(placed.in_tote_2, "{placed:?}");
    assert_eq!(sim.counts().in_tote_2, 1);

    // A grasp on the empty floor of tote 1 closes on nothing.
    sim.reset(401, &names(&["YcbTomatoSoupCan"])).unwrap();
    let mut empty = grasp;
    empty.position_m.x = 0.35;
    empty.position_m.y = -0.3;
    empty.position_m.z = 0.02;
    let miss = sim.execute_grasp(&empty);
    assert!(!miss.success() && miss.held_object().is_none(), "{miss:?}");
    assert_eq!(
        miss.failure(),
        Some(pickmap::sim::task::FailureReason::Missed)
    );
}
