//! The train panel, fed the events of a short real training run, holds its epochs for the plot and
//! draws without panicking.

use crate::common;

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use egui::Vec2;
use egui_kittest::Harness;
use pickmap::gui::TrainPanel;
use pickmap::learning::model::ModelKind;
use pickmap::learning::train::{TrainConfig, TrainEvent, train};

#[test]
fn a_two_epoch_run_appears_in_the_panel() {
    let labels = common::temp_dir("gui-train-labels");
    common::fixture::write_flat_labels(labels.path(), 10);
    let out = common::temp_dir("gui-train-out");
    let config = TrainConfig {
        epochs: 2,
        ..TrainConfig::homework(
            ModelKind::ActionRegression,
            labels.path().into(),
            out.path().into(),
        )
    };
    let (tx, rx) = std::sync::mpsc::channel();
    train(&config, &tx, &Arc::new(AtomicBool::new(false))).unwrap();
    let events: Vec<TrainEvent> = rx.try_iter().collect();

    let panel = TrainPanel::new(labels.path().into(), out.path().into());
    let mut h = Harness::builder()
        .with_size(Vec2::new(1200.0, 700.0))
        .build_ui_state(|ui, p: &mut TrainPanel| p.ui(ui), panel);
    h.run_steps(1);
    for e in events {
        h.state_mut().feed(e);
        h.run_steps(1);
    }
    let p = h.state();
    assert_eq!(p.history.len(), 2);
    assert_eq!(p.history[1].epoch, 1);
    assert!(p.history.iter().all(|e| e.test_loss.is_finite()));
    assert!(p.status().starts_with("finished"), "{}", p.status());
}

#[test]
fn an_affordance_epoch_fills_the_eight_map_strip() {
    let labels = common::temp_dir("gui-train-strip-labels");
    common::fixture::write_flat_labels_at(labels.path(), 10, 45.0);
    let out = common::temp_dir("gui-train-strip-out");
    let config = TrainConfig {
        epochs: 1,
        ..TrainConfig::homework(
            ModelKind::Affordance,
            labels.path().into(),
            out.path().into(),
        )
    };
    let panel = TrainPanel::new(labels.path().into(), out.path().into());
    let (tx, rx) = std::sync::mpsc::channel();
    pickmap::learning::train::train_with_preview(
        &config,
        &tx,
        &Arc::new(AtomicBool::new(false)),
        Some(&panel.preview_index),
    )
    .unwrap();
    let mut h = Harness::builder()
        .with_size(Vec2::new(1200.0, 700.0))
        .build_ui_state(|ui, p: &mut TrainPanel| p.ui(ui), panel);
    h.run_steps(1);
    for e in rx.try_iter() {
        h.state_mut().feed(e);
        h.run_steps(1);
    }
    let strip = h
        .state()
        .preview
        .as_ref()
        .expect("a preview after the epoch");
    assert_eq!(strip.heatmaps.len(), 8);
    assert_eq!(strip.label_bin, 2, "45 degrees is bin 2");
    assert_eq!((strip.test_index, strip.test_count), (0, 1));
}
