//! `pipeline --quick` (the CI-sized homework): oracle labels, 16 epochs of the affordance model and
//! 2 of action regression, the three evaluations for both models and the random baseline, and a
//! Markdown report, with numbers that add up; the affordance model must beat random grasps on
//! pick_training by at least `MARGIN` successes of 15.

use crate::common;

use pickmap::evaluation::pipeline::{PipelineConfig, run_pipeline};
use pickmap::evaluation::tasks::EvalTask;

/// Successes (of 15) by which the quick affordance model must beat the random baseline on
/// pick_training. Measured on the dev machine: 5 against 1; the slack allows for another CPU's
/// floating-point path through 16 epochs of training.
const MARGIN: usize = 2;

#[test]
fn quick_pipeline_writes_labels_models_evaluations_and_report() {
    // As `pickmap pipeline` does first thing (its training would page-fault on every big tensor).
    pickmap::util::malloc_tuning::keep_freed_memory();
    let out = common::temp_dir("pipeline");
    let set = common::sim::object_set();
    let mut renderer = common::renderer();
    let config = PipelineConfig {
        out_dir: out.path().to_path_buf(),
        quick: true,
        seed: 0,
        physics: Default::default(),
    };
    let report = run_pipeline(&common::assets(), &set, &mut renderer, &config, |l| {
        eprintln!("{l}")
    })
    .unwrap();
    assert_eq!(report.labels, 60);
    assert_eq!(report.models.len(), 2);
    for m in &report.models {
        assert!(m.best_test_loss.is_finite(), "{:?}", m.kind);
        assert!(m.dir.join("best.safetensors").is_file());
        assert!(m.dir.join("loss_curve.png").is_file());
    }
    for policy in ["affordance", "action_regression", "random"] {
        let pick = report
            .eval(policy, EvalTask::PickTraining)
            .expect("pick_training ran");
        assert_eq!(pick.attempts.len(), 15, "{policy}: 5 objects x 3 attempts");
        let testing = report
            .eval(policy, EvalTask::PickTesting)
            .expect("pick_testing ran");
        assert_eq!(
            testing.attempts.len(),
            10,
            "{policy}: 10 objects x 1 attempt"
        );
        let bin = report
            .eval(policy, EvalTask::EmptyBin)
            .expect("empty_bin ran");
        assert!(bin.attempts.len() <= 5);
        assert_eq!(
            bin.objects_left.unwrap() + bin.objects_moved.unwrap() + bin.objects_lost.unwrap(),
            15,
            "{policy}: every object is counted"
        );
        // The per-policy summary over the bins (one in quick) agrees with the bin's own report.
        let summary_path = config.out_dir.join(policy).join("empty_bin_seeds.json");
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&summary_path).unwrap()).unwrap();
        assert_eq!(
            summary["mean_objects_left"].as_f64(),
            Some(bin.objects_left.unwrap() as f64),
            "{policy}: {summary}"
        );
        assert_eq!(summary["bins"][0]["seed"].as_u64(), Some(bin.seed));
    }
    let learned = report.eval("affordance", EvalTask::PickTraining).unwrap();
    let random = report.eval("random", EvalTask::PickTraining).unwrap();
    assert!(
        learned.successes >= random.successes + MARGIN,
        "the quick affordance model picked {} of 15, random {} (margin {MARGIN})",
        learned.successes,
        random.successes
    );
    let md = std::fs::read_to_string(&report.report_path).unwrap();
    assert!(md.contains("| affordance | pick_training |"), "{md}");
    assert!(md.contains("loss_curve.png"));
    let random_bin = report.eval("random", EvalTask::EmptyBin).unwrap();
    let left = random_bin.objects_left.unwrap();
    assert!(
        md.contains(&format!(
            "- random, empty_bin objects left over 1 bins: {left} -> mean {left}.00, worst {left} "
        )),
        "{md}"
    );
}
