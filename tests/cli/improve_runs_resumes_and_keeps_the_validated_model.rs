//! `improve` at its smallest: the oracle's round 0 and one round of the network's own trials, each
//! round trained and benchmarked on a validation bin; the chosen round's weights are the ones kept;
//! a rerun resumes (nothing is redone), a cut-off stage is redone alone, other settings in the same
//! folder are refused, and no test object enters the collected data.

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use crate::common;

use pickmap::improve::{ImproveConfig, ImproveError, ROUND_FILE, RoundRecord, run_improve};
use pickmap::learning::model::input::ModelInput;
use pickmap::scene::object_set::Split;

fn config(out: &std::path::Path) -> ImproveConfig {
    ImproveConfig {
        out_dir: out.to_path_buf(),
        seed: 0,
        input: ModelInput::RgbHeight,
        rounds: 1,
        oracle_bins: 2,
        bins_per_round: 2,
        attempts_per_bin: 4,
        procedural_objects: 12,
        unfit_objects: 0,
        deep: false,
        other_objects_weight: 1.0,
        extras_per_scene: 3,
        first_epochs: 1,
        round_epochs: 1,
        round_learning_rate: 3e-4,
        temperature: 0.1,
        n_past_actions: 5,
        validation_bins: 1,
        jobs: 1,
        physics: Default::default(),
    }
}

fn hash(path: &std::path::Path) -> String {
    pickmap::util::fs::file_hash(path).unwrap_or_else(|| panic!("{} is missing", path.display()))
}

/// The records without their wall times, and to 9 decimals (a JSON round trip may change the last
/// bit of a float).
fn timeless(rounds: &[RoundRecord]) -> Vec<RoundRecord> {
    let round = |x: &mut f64| *x = (*x * 1e9).round() / 1e9;
    let mut rounds = rounds.to_vec();
    for r in &mut rounds {
        if let Some(c) = &mut r.collect {
            c.wall_s = 0.0;
        }
        if let Some(t) = &mut r.train {
            t.wall_s = 0.0;
            round(&mut t.best_test_loss);
        }
        if let Some(v) = &mut r.validation {
            v.wall_s = 0.0;
            for x in [
                &mut v.left_mean,
                &mut v.left_se,
                &mut v.gsr,
                &mut v.lost_mean,
                &mut v.transport,
            ] {
                round(x);
            }
        }
    }
    rounds
}

#[test]
fn improve_collects_trains_validates_and_resumes() {
    let out = common::temp_dir("improve");
    let shipped = common::sim::object_set();
    let device = common::render_device();
    let stop = Arc::new(AtomicBool::new(false));
    let say = |line: &str| eprintln!("{line}");
    let config = config(out.path());
    let report = run_improve(&config, &common::assets(), &shipped, &device, &say, &stop).unwrap();

    assert_eq!(report.rounds.len(), 2);
    let [r0, r1] = [&report.rounds[0], &report.rounds[1]];
    let (c0, c1) = (r0.collect.as_ref().unwrap(), r1.collect.as_ref().unwrap());
    assert_eq!((c0.bins, c1.bins), (2, 2));
    // Round 1 starts from round 0's data and adds its own trials, every attempt a label or a
    // failure unless the arm could not reach it.
    assert_eq!(c1.labels_total, c0.labels_total + c1.labels_added);
    assert_eq!(c1.failures_total, c0.failures_total + c1.failures_added);
    assert!(c1.labels_added + c1.failures_added <= c1.attempts);
    assert!(
        c0.labels_added > 0,
        "the oracle lifts something in 8 attempts"
    );
    for r in &report.rounds {
        let v = r.validation.as_ref().unwrap();
        assert_eq!(v.bins, 1);
        assert!((0.0..=15.0).contains(&v.left_mean));
        assert!(r.train.as_ref().unwrap().best_test_loss.is_finite());
    }
    // Round 0 trains from scratch at the homework's rate, round 1 fine-tunes at its own.
    for (round, rate) in [(0, 1e-3), (1, config.round_learning_rate)] {
        let history = out.path().join(format!("round{round}/model/history.csv"));
        let history = std::fs::read_to_string(&history).unwrap();
        let first_epoch = history.lines().nth(1).unwrap();
        let logged: f64 = first_epoch.split(',').nth(3).unwrap().parse().unwrap();
        assert!(
            (logged - rate).abs() < 1e-9 * rate.max(1.0),
            "round {round}: {first_epoch}"
        );
    }
    // The kept weights are the chosen round's, with its sidecar.
    let chosen = out
        .path()
        .join(format!("round{}", report.chosen))
        .join("model/best.safetensors");
    assert_eq!(hash(&report.best_checkpoint), hash(&chosen));
    assert!(report.best_checkpoint.with_extension("json").is_file());
    let md = std::fs::read_to_string(&report.report_path).unwrap();
    assert!(md.contains("(chosen)"), "{md}");

    // The ten test objects never enter the collection.
    let test_objects = shipped.names_in(Split::Test).unwrap();
    let labels = std::fs::read_to_string(out.path().join("round1/labels/labels.json")).unwrap();
    let labels: serde_json::Map<String, serde_json::Value> = serde_json::from_str(&labels).unwrap();
    assert!(!labels.is_empty());
    for name in labels.keys() {
        assert!(!test_objects.contains(name), "{name} is a test object");
    }

    // A rerun redoes nothing.
    let model_hashes: Vec<String> = (0..2)
        .map(|r| hash(&out.path().join(format!("round{r}/model/best.safetensors"))))
        .collect();
    let again = run_improve(&config, &common::assets(), &shipped, &device, &say, &stop).unwrap();
    assert_eq!(timeless(&again.rounds), timeless(&report.rounds));
    // A cut-off validation is redone alone: the models stay as they are.
    let record_path = out.path().join("round1").join(ROUND_FILE);
    let mut record: RoundRecord =
        serde_json::from_str(&std::fs::read_to_string(&record_path).unwrap()).unwrap();
    record.validation = None;
    std::fs::write(&record_path, serde_json::to_string(&record).unwrap()).unwrap();
    let resumed = run_improve(&config, &common::assets(), &shipped, &device, &say, &stop).unwrap();
    assert_eq!(
        timeless(&resumed.rounds),
        timeless(&report.rounds),
        "the same bins, the same model"
    );
    for (r, h) in model_hashes.iter().enumerate() {
        let path = out.path().join(format!("round{r}/model/best.safetensors"));
        assert_eq!(&hash(&path), h, "round {r} was not retrained");
    }

    // Other settings in the same folder are refused (more rounds would extend the run).
    let other = ImproveConfig {
        temperature: 0.5,
        ..config.clone()
    };
    match run_improve(&other, &common::assets(), &shipped, &device, &say, &stop) {
        Err(ImproveError::OtherRun { .. }) => {}
        r => panic!("expected OtherRun, got {:?}", r.map(|r| r.chosen)),
    }
}
