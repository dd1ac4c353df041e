//! A grasp task stepped frame by frame (as the GUI will) passes the homework's phases in order and
//! ends as the headless run does.

use crate::common;

use common::sim::{names, oracle_world_grasp, sim_with};
use pickmap::sim::task::{Phase, Task, TaskResult, TaskStatus};

#[test]
fn phases_come_in_homework_order_and_match_the_headless_run() {
    let mut renderer = common::renderer();
    let mut stepped = sim_with(&["YcbTomatoSoupCan"]);
    stepped.reset(401, &names(&["YcbTomatoSoupCan"])).unwrap();
    let (grasp, _) = oracle_world_grasp(&stepped, &mut renderer, 1).unwrap();
    let mut task = Task::grasp(&stepped, &grasp).unwrap();
    let mut phases: Vec<Phase> = Vec::new();
    let mut frames = 0;
    let result = loop {
        frames += 1;
        match task.step(&mut stepped) {
            TaskStatus::Running(p) => {
                if phases.last() != Some(&p) {
                    phases.push(p);
                }
            }
            TaskStatus::Finished(r) => break r,
        }
        assert!(frames < 240 * 30, "the task ends");
    };
    assert_eq!(
        phases,
        vec![
            Phase::Open,
            Phase::MoveAbove,
            Phase::Descend,
            Phase::Close,
            Phase::Lift,
            Phase::GoHome
        ]
    );
    let TaskResult::Grasp(outcome) = result else {
        panic!("a grasp task ends with a grasp outcome")
    };

    let mut headless = sim_with(&["YcbTomatoSoupCan"]);
    headless.reset(401, &names(&["YcbTomatoSoupCan"])).unwrap();
    assert_eq!(headless.execute_grasp(&grasp), outcome);
    assert_eq!(headless.pose_bits(), stepped.pose_bits());
    assert!(outcome.success(), "{outcome:?}");
    // Simulated time is the frames stepped at 240 Hz.
    assert!(
        (outcome.sim_time_s - frames as f64 / 240.0).abs() < 1.0 / 240.0 + 1e-9,
        "{} vs {frames}",
        outcome.sim_time_s
    );
}
