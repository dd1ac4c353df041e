//! An affordance network that sees RGB and height: it trains on labels with height images, its
//! sidecar records the input, and every mismatch (no height image, a sidecar that disagrees with the
//! weights, an RGB start for an RGB-and-height run) is a clear error.

use crate::common;

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use candle_core::Device;
use pickmap::learning::model::input::{Frame, ModelInput};
use pickmap::learning::model::predict::predict_affordance;
use pickmap::learning::model::{ModelError, ModelKind, Net};
use pickmap::learning::train::{TrainConfig, TrainError, train};

/// Ten labels: a red square raised 50 mm above a flat floor where the grasp is.
fn labels_with_heights() -> tempfile::TempDir {
    let labels = common::temp_dir("rgbh-labels");
    let mut list = Vec::new();
    for i in 0..10u32 {
        let (x, y) = (30 + 6 * i, 40 + 3 * i);
        let mut rgb = image::RgbImage::from_pixel(128, 128, image::Rgb([90, 90, 95]));
        let mut height = image::GrayImage::new(128, 128);
        for dy in 0..6 {
            for dx in 0..6 {
                rgb.put_pixel(x + dx - 3, y + dy - 3, image::Rgb([220, 40, 40]));
                height.put_pixel(x + dx - 3, y + dy - 3, image::Luma([50]));
            }
        }
        rgb.save(labels.path().join(format!("YcbHammer_{i}_rgb.png")))
            .unwrap();
        height
            .save(labels.path().join(format!("YcbHammer_{i}_height.png")))
            .unwrap();
        list.push(serde_json::json!([x, y, 22.5 * (i % 8) as f64]));
    }
    std::fs::write(
        labels.path().join("labels.json"),
        serde_json::json!({ "YcbHammer": list }).to_string(),
    )
    .unwrap();
    labels
}

fn config(labels: &std::path::Path, out: &std::path::Path, input: ModelInput) -> TrainConfig {
    TrainConfig {
        epochs: 1,
        input,
        ..TrainConfig::homework(
            ModelKind::Affordance,
            labels.to_path_buf(),
            out.to_path_buf(),
        )
    }
}

fn run(config: &TrainConfig) -> Result<f64, TrainError> {
    let (tx, _rx) = std::sync::mpsc::channel();
    train(config, &tx, &Arc::new(AtomicBool::new(false)))
}

#[test]
fn trains_records_its_input_and_refuses_mismatches() {
    let labels = labels_with_heights();
    let out = common::temp_dir("rgbh-out");
    run(&config(labels.path(), out.path(), ModelInput::RgbHeight)).unwrap();

    let ckpt = out.path().join("best.safetensors");
    let sidecar: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.path().join("best.json")).unwrap()).unwrap();
    assert_eq!(sidecar["input"], "rgb_height");
    let (net, _) = Net::load(ModelKind::Affordance, &ckpt, &Device::Cpu).unwrap();
    assert_eq!(net.input(), ModelInput::RgbHeight);
    let Net::Affordance(model) = &net else {
        panic!("an affordance network")
    };
    let rgb = image::RgbImage::from_pixel(128, 128, image::Rgb([90, 90, 95]));
    let height = image::GrayImage::new(128, 128);
    let err = predict_affordance(model, Frame::rgb(&rgb), &[]).unwrap_err();
    assert!(err.to_string().contains("height"), "{err}");
    let p = predict_affordance(model, Frame::with_height(&rgb, &height), &[]).unwrap();
    assert_eq!(p.heatmaps.len(), 8);
    assert_eq!(p.rotated[0].dimensions(), (128, 128));

    // Asked for an RGB network, the RGB-and-height checkpoint is refused by name.
    let err = Net::load_expecting(ModelKind::Affordance, ModelInput::Rgb, &ckpt, &Device::Cpu)
        .err()
        .expect("an input mismatch");
    assert!(matches!(err, ModelError::InputMismatch { .. }), "{err}");
    let rgb_start = common::temp_dir("rgbh-rgb-start");
    let err = run(&TrainConfig {
        init_checkpoint: Some(ckpt.clone()),
        ..config(labels.path(), rgb_start.path(), ModelInput::Rgb)
    })
    .unwrap_err();
    assert!(err.to_string().contains("rgb_height"), "{err}");

    // A sidecar that says RGB over 4-channel weights: the error says what the first layer takes.
    let edited = common::temp_dir("rgbh-edited");
    let copy = edited.path().join("best.safetensors");
    std::fs::copy(&ckpt, &copy).unwrap();
    std::fs::write(edited.path().join("best.json"), r#"{"input": "rgb"}"#).unwrap();
    let err = Net::load(ModelKind::Affordance, &copy, &Device::Cpu)
        .err()
        .expect("a wrong input");
    assert!(
        matches!(
            err,
            ModelError::WrongInput {
                recorded: ModelInput::Rgb,
                found_channels: 4,
                ..
            }
        ),
        "{err}"
    );
    // Without a sidecar a checkpoint is the homework's RGB network: the same refusal.
    std::fs::remove_file(edited.path().join("best.json")).unwrap();
    assert!(matches!(
        Net::load(ModelKind::Affordance, &copy, &Device::Cpu),
        Err(ModelError::WrongInput { .. })
    ));
}

#[test]
fn a_label_without_its_height_image_is_named() {
    let labels = labels_with_heights();
    let missing = labels.path().join("YcbHammer_3_height.png");
    std::fs::remove_file(&missing).unwrap();
    let out = common::temp_dir("rgbh-missing");
    let err = run(&config(labels.path(), out.path(), ModelInput::RgbHeight)).unwrap_err();
    assert!(
        err.to_string().contains(&missing.display().to_string()),
        "{err}"
    );
    assert!(!out.path().join("best.safetensors").exists());
    // An RGB network trains on the same folder: height images are only read when needed.
    run(&config(labels.path(), out.path(), ModelInput::Rgb)).unwrap();
    // The regression baseline sees RGB only.
    let err = run(&TrainConfig {
        model: ModelKind::ActionRegression,
        ..config(labels.path(), out.path(), ModelInput::RgbHeight)
    })
    .unwrap_err();
    assert!(matches!(err, TrainError::InputNotTaken { .. }), "{err}");
}
