//! One epoch of affordance training on a tiny labels folder writes the homework outputs and reports
//! its progress over the channel.

use crate::common;

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize};

use pickmap::learning::model::ModelKind;
use pickmap::learning::train::{
    HeatmapPreview, TrainConfig, TrainEvent, train, train_with_preview,
};

/// Ten labels on simple images: a bright square where the grasp is.
fn labels_folder() -> tempfile::TempDir {
    let labels = common::temp_dir("train-labels");
    // Ten labels on simple images: a bright square where the grasp is.
    let mut json = serde_json::Map::new();
    let mut list = Vec::new();
    for i in 0..10u32 {
        let (x, y) = (30 + 6 * i, 40 + 3 * i);
        let mut img = image::RgbImage::from_pixel(128, 128, image::Rgb([90, 90, 95]));
        for dy in 0..6 {
            for dx in 0..6 {
                img.put_pixel(x + dx - 3, y + dy - 3, image::Rgb([220, 40, 40]));
            }
        }
        img.save(labels.path().join(format!("YcbHammer_{i}_rgb.png")))
            .unwrap();
        list.push(serde_json::json!([x, y, 22.5 * (i % 8) as f64]));
    }
    json.insert("YcbHammer".into(), serde_json::Value::Array(list));
    std::fs::write(
        labels.path().join("labels.json"),
        serde_json::Value::Object(json).to_string(),
    )
    .unwrap();
    labels
}

#[test]
fn one_epoch_writes_checkpoint_sidecar_vis_and_history() {
    let labels = labels_folder();
    let out = common::temp_dir("train-out");
    let config = TrainConfig {
        epochs: 1,
        ..TrainConfig::homework(
            ModelKind::Affordance,
            labels.path().to_path_buf(),
            out.path().to_path_buf(),
        )
    };
    let (tx, rx) = std::sync::mpsc::channel();
    // Asks for test image 5 of a 1-image test split: the preview clamps to image 0.
    let preview = AtomicUsize::new(5);
    let best = train_with_preview(
        &config,
        &tx,
        &Arc::new(AtomicBool::new(false)),
        Some(&preview),
    )
    .unwrap();
    assert!(best.is_finite());
    let events: Vec<TrainEvent> = rx.try_iter().collect();
    assert!(
        matches!(
            events[0],
            TrainEvent::Started {
                train: 9,
                test: 1,
                failures: 0
            }
        ),
        "{:?}",
        events[0]
    );
    assert!(events.iter().any(|e| matches!(
        e,
        TrainEvent::Epoch {
            epoch: 0,
            saved: true,
            ..
        }
    )));
    let previews: Vec<&HeatmapPreview> = events
        .iter()
        .filter_map(|e| match e {
            TrainEvent::Preview(p) => Some(p),
            _ => None,
        })
        .collect();
    assert_eq!(previews.len(), 1, "one preview per epoch");
    let HeatmapPreview {
        epoch: 0,
        test_index: 0,
        test_count: 1,
        label_bin,
        width: 128,
        height: 128,
        heatmaps,
        ..
    } = previews[0]
    else {
        panic!("{:?}", previews[0]);
    };
    assert!(*label_bin < 8);
    assert_eq!(heatmaps.len(), 8, "one map per rotation");
    assert!(
        heatmaps
            .iter()
            .all(|m| m.len() == 128 * 128 && m.iter().all(|v| (0.0..=1.0).contains(v)))
    );
    for file in [
        "best.safetensors",
        "best.json",
        "history.csv",
        "loss_curve.png",
        "training_vis/000.png",
    ] {
        assert!(out.path().join(file).is_file(), "{file}");
    }
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.path().join("best.json")).unwrap())
            .unwrap();
    assert_eq!(info["model"], "affordance");
    assert_eq!(info["epoch"], 0);
    let vis = image::open(out.path().join("training_vis/000.png")).unwrap();
    assert_eq!(
        (vis.width(), vis.height()),
        (3 * 128, 128),
        "input | prediction | target for the one test image"
    );
    let history = std::fs::read_to_string(out.path().join("history.csv")).unwrap();
    assert_eq!(history.lines().count(), 2);

    // Too few labels for a split is a clear error.
    let few = common::temp_dir("train-few");
    std::fs::write(
        few.path().join("labels.json"),
        r#"{"YcbHammer": [[10, 10, 0]]}"#,
    )
    .unwrap();
    image::RgbImage::new(128, 128)
        .save(few.path().join("YcbHammer_0_rgb.png"))
        .unwrap();
    let config = TrainConfig {
        epochs: 1,
        ..TrainConfig::homework(
            ModelKind::Affordance,
            few.path().to_path_buf(),
            out.path().to_path_buf(),
        )
    };
    let err = train(&config, &tx, &Arc::new(AtomicBool::new(false))).unwrap_err();
    assert!(err.to_string().contains("too few"), "{err}");
}

#[test]
fn action_regression_trains_and_saves_its_own_checkpoint() {
    let labels = labels_folder();
    let out = common::temp_dir("train-regression-out");
    let config = TrainConfig {
        epochs: 2,
        ..TrainConfig::homework(
            ModelKind::ActionRegression,
            labels.path().to_path_buf(),
            out.path().to_path_buf(),
        )
    };
    assert_eq!(
        TrainConfig::homework(ModelKind::ActionRegression, "a".into(), "b".into()).epochs,
        201
    );
    let (tx, rx) = std::sync::mpsc::channel();
    train(&config, &tx, &Arc::new(AtomicBool::new(false))).unwrap();
    let epochs = rx
        .try_iter()
        .filter(|e| matches!(e, TrainEvent::Epoch { .. }))
        .count();
    assert_eq!(epochs, 2);
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.path().join("best.json")).unwrap())
            .unwrap();
    assert_eq!(info["model"], "action_regression");
    // The checkpoint loads as a regression model and not as an affordance model.
    let ckpt = out.path().join("best.safetensors");
    let device = candle_core::Device::Cpu;
    assert!(
        pickmap::learning::model::Net::load(ModelKind::ActionRegression, &ckpt, &device).is_ok()
    );
    let err = pickmap::learning::model::Net::load(ModelKind::Affordance, &ckpt, &device)
        .err()
        .expect("wrong kind is an error");
    assert!(err.to_string().contains("best.safetensors"), "{err}");
    // The regression visualisation: the one test image with target and prediction drawn.
    let vis = image::open(out.path().join("training_vis/000.png")).unwrap();
    assert_eq!((vis.width(), vis.height()), (128, 128));
}

#[test]
fn init_starts_from_a_checkpoint_and_is_recorded() {
    let labels = labels_folder();
    let first = common::temp_dir("train-init-first");
    let config = TrainConfig {
        epochs: 1,
        ..TrainConfig::homework(
            ModelKind::ActionRegression,
            labels.path().to_path_buf(),
            first.path().to_path_buf(),
        )
    };
    let (tx, _rx) = std::sync::mpsc::channel();
    train(&config, &tx, &Arc::new(AtomicBool::new(false))).unwrap();
    let init = first.path().join("best.safetensors");

    // A rate of 0 leaves the weights where they started, so the new checkpoint equals the init.
    let second = common::temp_dir("train-init-second");
    let config = TrainConfig {
        epochs: 1,
        learning_rate: 0.0,
        init_checkpoint: Some(init.clone()),
        seed: 7, // would give other weights if the seeded initialisation were used
        ..TrainConfig::homework(
            ModelKind::ActionRegression,
            labels.path().to_path_buf(),
            second.path().to_path_buf(),
        )
    };
    train(&config, &tx, &Arc::new(AtomicBool::new(false))).unwrap();
    let device = candle_core::Device::Cpu;
    let specs = ModelKind::ActionRegression.param_specs();
    let a = pickmap::learning::model::checkpoint::load(&init, &specs, &device).unwrap();
    let b = pickmap::learning::model::checkpoint::load(
        &second.path().join("best.safetensors"),
        &specs,
        &device,
    )
    .unwrap();
    for (name, ta) in &a {
        let (va, vb) = (
            ta.flatten_all().unwrap().to_vec1::<f32>().unwrap(),
            b[name].flatten_all().unwrap().to_vec1::<f32>().unwrap(),
        );
        assert!(
            va.iter().zip(&vb).all(|(x, y)| x.to_bits() == y.to_bits()),
            "{name}"
        );
    }
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(second.path().join("best.json")).unwrap())
            .unwrap();
    assert_eq!(
        info["config"]["init_checkpoint"],
        init.to_string_lossy().as_ref()
    );
    // A checkpoint of the other kind is refused with the file named.
    let wrong = TrainConfig {
        init_checkpoint: Some(init.clone()),
        ..TrainConfig::homework(
            ModelKind::Affordance,
            labels.path().into(),
            second.path().into(),
        )
    };
    let err = train(&wrong, &tx, &Arc::new(AtomicBool::new(false))).unwrap_err();
    assert!(err.to_string().contains("best.safetensors"), "{err}");
}
