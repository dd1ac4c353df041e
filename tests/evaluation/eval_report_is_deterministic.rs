//! An evaluation writes one visualisation per attempt and a results.json whose content, apart from
//! timings, is the same when the run is repeated with the same seed.

use crate::common;

use pickmap::evaluation::tasks::{AttemptRecord, EvalConfig, EvalObserver, EvalTask, run_eval};
use pickmap::policy::{LearnedPolicy, RandomPolicy};
use pickmap::sim::Sim;

/// Counts attempts and physics steps, and steps that were not seen one by one within an attempt.
#[derive(Default)]
struct Seen {
    attempts: usize,
    steps: usize,
    gaps: usize,
    last_step: Option<u64>,
}

impl EvalObserver for Seen {
    fn attempt(&mut self, _: &AttemptRecord, _: &Sim) {
        self.attempts += 1;
        self.last_step = None;
    }

    fn step(&mut self, sim: &Sim) {
        self.steps += 1;
        if self.last_step.is_some_and(|s| s + 1 != sim.steps()) {
            self.gaps += 1;
        }
        self.last_step = Some(sim.steps());
    }
}
use pickmap::learning::model::{ModelKind, Net};

fn without_timings(mut v: serde_json::Value) -> serde_json::Value {
    v.as_object_mut().unwrap().remove("wall_s");
    for a in v["attempts"].as_array_mut().unwrap() {
        a.as_object_mut().unwrap().remove("timings");
    }
    v
}

fn config(task: EvalTask, objects: &[&str], out: &std::path::Path) -> EvalConfig {
    EvalConfig {
        task,
        objects: common::sim::names(objects),
        seed: 3,
        attempts_per_object: 2,
        empty_bin_attempts: 2,
        n_past_actions: 1,
        out_dir: out.to_path_buf(),
        checkpoint: None,
        command_line: "test".into(),
    }
}

#[test]
fn pick_training_twice_gives_the_same_report() {
    let objects = ["YcbTomatoSoupCan"];
    let mut sim = common::sim::sim_with(&objects);
    let mut renderer = common::renderer();
    let mut reports = Vec::new();
    for run in 0..2 {
        let out = common::temp_dir(&format!("eval-{run}"));
        let cfg = config(EvalTask::PickTraining, &objects, out.path());
        let mut seen = Seen::default();
        let report = run_eval(
            &mut sim,
            &mut renderer,
            &mut RandomPolicy::new(7),
            &cfg,
            &mut seen,
        )
        .unwrap();
        assert_eq!(seen.attempts, 2);
        assert!(seen.steps > 240, "only {} physics steps seen", seen.steps);
        assert_eq!(seen.gaps, 0, "the step observer skipped physics steps");
        assert_eq!(report.attempts.len(), 2);
        // The homework seeds: object 0, attempts 0 and 1.
        assert_eq!(report.attempts[1].scene_seed, 10_001);
        let dir = out.path().join("eval_pick_training_vis");
        for i in 0..2 {
            assert!(dir.join(format!("YcbTomatoSoupCan_{i}.png")).is_file());
        }
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap())
                .unwrap();
        assert_eq!(json["task"], "pick_training");
        assert_eq!(json["model"], "random");
        assert_eq!(json["per_object"]["YcbTomatoSoupCan"]["attempts"], 2);
        reports.push(without_timings(json));
    }
    assert_eq!(reports[0], reports[1]);
}

#[test]
fn empty_bin_with_a_model_records_grasps_and_counts() {
    let objects = ["YcbTomatoSoupCan", "YcbFoamBrick", "YcbTennisBall"];
    let mut sim = common::sim::sim_with(&objects);
    let mut renderer = common::renderer();
    let (net, _) = Net::new_seeded(ModelKind::Affordance, 0, &candle_core::Device::Cpu).unwrap();
    let out = common::temp_dir("eval-empty-bin");
    let cfg = config(EvalTask::EmptyBin, &objects, out.path());
    let report = run_eval(
        &mut sim,
        &mut renderer,
        &mut LearnedPolicy::new(net, "affordance", 0, None),
        &cfg,
        &mut |_: &AttemptRecord, _: &Sim| {},
    )
    .unwrap();
    assert_eq!(report.attempts.len(), 2);
    assert_eq!(
        report.objects_left.unwrap() + report.objects_moved.unwrap() + report.objects_lost.unwrap(),
        3
    );
    let (left, lost) = (report.left_in_tote_1.unwrap(), report.lost_objects.unwrap());
    assert_eq!(left.len(), report.objects_left.unwrap());
    assert_eq!(lost.len(), report.objects_lost.unwrap());
    assert!(
        left.iter()
            .chain(&lost)
            .all(|n| objects.contains(&n.as_str()))
    );
    for a in &report.attempts {
        assert!(a.affordance.is_some());
        assert!(
            a.world_grasp.is_some()
                || a.failure_reason == Some(pickmap::sim::task::FailureReason::InvalidPixel)
        );
    }
    // The homework layout: 4 rows of two (rotated image | heat map) pairs, 2 px grey separators.
    let vis = image::open(out.path().join("eval_empty_bin_vis/0.png")).unwrap();
    assert_eq!((vis.width(), vis.height()), (4 * 128, 4 * 128 + 3 * 2));
    assert!(out.path().join("eval_empty_bin_vis/results.json").is_file());
}
