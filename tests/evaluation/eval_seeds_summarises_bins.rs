//! empty_bin over several seeds: each bin equals a run of that seed alone (fresh policy, no state
//! carried from the bin before), the mean and worst are those of the bins' own results.json files,
//! and a failed run leaves no summary behind.

use crate::common;

use std::path::{Path, PathBuf};

use pickmap::evaluation::seeds::{EvalSeedsError, SUMMARY_FILE, bin_dir, run_empty_bin_seeds};
use pickmap::evaluation::tasks::{AttemptRecord, EvalConfig, EvalTask, run_eval};
use pickmap::learning::model::{ModelKind, Net};
use pickmap::policy::{LearnedPolicy, Policy, PolicySpec, PolicySpecError};
use pickmap::sim::Sim;

const MODEL: &str = "data/affordance_improved/best.safetensors";

fn load_model() -> Result<Box<dyn Policy>, PolicySpecError> {
    Net::load(
        ModelKind::Affordance,
        Path::new(MODEL),
        &candle_core::Device::Cpu,
    )
    .map(|(net, _)| -> Box<dyn Policy> { Box::new(LearnedPolicy::new(net, "affordance", 0, None)) })
    .map_err(|e| PolicySpecError::Load {
        policy: "affordance".into(),
        kind: "affordance",
        path: MODEL.into(),
        source: Box::new(e),
    })
}

fn config(names: &[String], out: &Path) -> EvalConfig {
    EvalConfig {
        task: EvalTask::EmptyBin,
        objects: names.to_vec(),
        seed: 0,
        attempts_per_object: 3,
        empty_bin_attempts: 4,
        n_past_actions: 0,
        out_dir: out.to_path_buf(),
        checkpoint: Some(PathBuf::from(MODEL)),
        command_line: "test".into(),
    }
}

fn grasps(report_json: &serde_json::Value) -> Vec<String> {
    report_json["attempts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| format!("{} {}", a["image_grasp"], a["success"]))
        .collect()
}

fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn bins_match_single_runs_and_the_summary_their_reports() {
    let set = common::sim::object_set();
    let names = set.names.clone();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let mut sim = common::sim::sim_with(&refs);
    let mut renderer = common::renderer();
    let out = common::temp_dir("eval-seeds");
    let template = config(&names, out.path());
    let mut started = Vec::new();
    let summary = run_empty_bin_seeds(
        &mut sim,
        &mut renderer,
        &mut |_| load_model(),
        &template,
        &[2, 1],
        &mut |seed| started.push(seed),
        &mut |_: &AttemptRecord, _: &Sim| {},
    )
    .unwrap();
    assert_eq!(started, vec![2, 1]);
    assert_eq!(
        summary.bins.iter().map(|b| b.seed).collect::<Vec<_>>(),
        vec![2, 1]
    );

    // The mean and worst are those of the two bins' own reports, read back from disk.
    let lefts: Vec<u64> = summary
        .bins
        .iter()
        .map(|b| read_json(&b.results)["objects_left"].as_u64().unwrap())
        .collect();
    assert!(lefts.iter().all(|&l| l <= 15));
    assert_eq!(
        summary.mean_objects_left,
        (lefts[0] + lefts[1]) as f64 / 2.0
    );
    assert_eq!(
        summary.worst_objects_left as u64,
        *lefts.iter().max().unwrap()
    );
    // Failures by reason add up to the bin's failed attempts.
    for b in &summary.bins {
        let failed = read_json(&b.results)["attempts"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|a| a["success"] == false)
            .count();
        assert_eq!(
            b.failures.values().sum::<usize>(),
            failed,
            "seed {}",
            b.seed
        );
        assert_eq!(b.attempts - b.successes, failed);
    }
    assert_eq!(
        summary.meets_target,
        summary.mean_objects_left <= 2.0 && summary.worst_objects_left <= 3
    );
    let on_disk = read_json(&out.path().join(SUMMARY_FILE));
    assert_eq!(
        on_disk["mean_objects_left"].as_f64(),
        Some(summary.mean_objects_left)
    );
    assert_eq!(on_disk["bins"].as_array().unwrap().len(), 2);

    // Seed 1 ran second, after seed 2 had moved objects and used the policy; alone it must give
    // the same attempts.
    let alone = common::temp_dir("eval-seed-alone");
    let mut policy = load_model().unwrap();
    let single = run_eval(
        &mut sim,
        &mut renderer,
        policy.as_mut(),
        &EvalConfig {
            seed: 1,
            out_dir: alone.path().to_path_buf(),
            ..template.clone()
        },
        &mut |_: &AttemptRecord, _: &Sim| {},
    )
    .unwrap();
    let in_series = read_json(
        &bin_dir(out.path(), 1)
            .join(EvalTask::EmptyBin.vis_dir_name())
            .join("results.json"),
    );
    assert_eq!(Some(single.objects_left.unwrap() as u64), Some(lefts[1]));
    assert_eq!(
        grasps(&in_series),
        grasps(&read_json(
            &alone
                .path()
                .join(EvalTask::EmptyBin.vis_dir_name())
                .join("results.json")
        ))
    );
}

#[test]
fn a_failed_run_leaves_no_summary_and_pick_tasks_are_refused() {
    let names = common::sim::names(&["YcbTomatoSoupCan", "YcbMustardBottle"]);
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let mut sim = common::sim::sim_with(&refs);
    let mut renderer = common::renderer();
    let out = common::temp_dir("eval-seeds-fail");
    let stale = out.path().join(SUMMARY_FILE);
    std::fs::write(&stale, b"{\"from\": \"an earlier run\"}").unwrap();
    let template = EvalConfig {
        empty_bin_attempts: 1,
        ..config(&names, out.path())
    };
    let err = run_empty_bin_seeds(
        &mut sim,
        &mut renderer,
        &mut |seed| {
            if seed == 8 {
                // The checkpoint went missing between bins.
                PolicySpec::Model {
                    label: "affordance".into(),
                    kind: ModelKind::Affordance,
                    checkpoint: out.path().join("missing/best.safetensors"),
                }
                .build(0, seed)
            } else {
                load_model()
            }
        },
        &template,
        &[7, 8],
        &mut |_| {},
        &mut |_: &AttemptRecord, _: &Sim| {},
    )
    .unwrap_err();
    assert!(
        matches!(&err, EvalSeedsError::Policy { seed: 8, source } if source.to_string().contains("missing")),
        "{err}"
    );
    assert!(
        !stale.exists(),
        "the earlier summary must not pass for this run's"
    );
    // The bin that did run keeps its own report.
    assert!(
        bin_dir(out.path(), 7)
            .join(EvalTask::EmptyBin.vis_dir_name())
            .join("results.json")
            .is_file()
    );

    let err = run_empty_bin_seeds(
        &mut sim,
        &mut renderer,
        &mut |_| load_model(),
        &EvalConfig {
            task: EvalTask::PickTraining,
            ..template.clone()
        },
        &[1],
        &mut |_| {},
        &mut |_: &AttemptRecord, _: &Sim| {},
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            EvalSeedsError::NotEmptyBin {
                task: "pick_training"
            }
        ),
        "{err}"
    );
}
