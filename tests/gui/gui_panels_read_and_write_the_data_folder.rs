//! The desktop app keeps to its data folder: "predict" in the label tab reads
//! `<data>/<model>/best.safetensors` (not a folder beside the labels), and a training run started
//! from the train panel writes a new run folder, leaving the model in `<data>/<model>/` byte for
//! byte until the user confirms replacing it.

use crate::common;

use egui::Vec2;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use pickmap::gui::{Tab, TrainPanel};
use pickmap::learning::model::ModelKind;

#[test]
fn predict_reads_the_data_folder() {
    let root = common::temp_dir("gui-predict-data");
    let (labels, data) = (root.path().join("labels"), root.path().join("elsewhere"));
    std::fs::create_dir_all(&labels).unwrap();
    // No model in the data folder yet: the error names the file it looked for there.
    let mut h = common::gui::app_harness(common::gui::app_with_data(Tab::Label, &labels, &data));
    h.state_mut().label.animate = false;
    common::gui::predict_and_wait(&mut h);
    // The label tab predicts with the best shipped network by default.
    let expected = data.join("affordance_improved").join("best.safetensors");
    let error = h.state().label.error().unwrap_or_default().to_string();
    assert!(
        error.contains(&expected.display().to_string()),
        "the error should name {}: {error}",
        expected.display()
    );
    assert!(h.state().label.predicted().is_none());

    // With the shipped model copied there, the same button predicts a grasp.
    common::gui::copy_shipped_affordance(&data);
    common::gui::predict_and_wait(&mut h);
    assert!(
        h.state().label.predicted().is_some(),
        "{:?}",
        h.state().label.error()
    );
}

#[test]
fn a_panel_training_run_writes_a_run_folder_and_replaces_the_model_only_when_confirmed() {
    let root = common::temp_dir("gui-train-run-folder");
    let (labels, data) = (root.path().join("labels"), root.path().join("data"));
    common::fixture::write_flat_labels(&labels, 10);
    // A "shipped" model the run must not touch.
    let shipped = data.join("action_regression").join("best.safetensors");
    std::fs::create_dir_all(shipped.parent().unwrap()).unwrap();
    let shipped_bytes = b"the user's own model, not a real checkpoint".to_vec();
    std::fs::write(&shipped, &shipped_bytes).unwrap();

    let mut panel = TrainPanel::new(labels.clone(), data.clone());
    panel.model = ModelKind::ActionRegression;
    panel.epochs = 1;
    panel.augmentation = false;
    let mut h = Harness::builder()
        .with_size(Vec2::new(1200.0, 800.0))
        .build_ui_state(|ui, p: &mut TrainPanel| p.ui(ui), panel);
    h.run_steps(1);
    h.get_by_label("start").click();
    h.run_steps(1);
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(300);
    while h.state().is_running() {
        assert!(std::time::Instant::now() < deadline, "training did not end");
        std::thread::sleep(std::time::Duration::from_millis(50));
        h.run_steps(1);
    }
    h.run_steps(1);
    let run = data.join("runs").join("action_regression-001");
    assert_eq!(h.state().run_dir.as_deref(), Some(run.as_path()));
    assert!(
        run.join("best.safetensors").is_file(),
        "{}",
        h.state().status()
    );
    assert_eq!(std::fs::read(&shipped).unwrap(), shipped_bytes);
    assert!(
        h.state().status().starts_with("finished"),
        "{}",
        h.state().status()
    );

    // Asking to use the run shows a confirmation; cancelling keeps the model.
    let use_run = format!("use this run as {}", shipped.parent().unwrap().display());
    h.get_by_label(&use_run).click();
    h.run_steps(2);
    h.get_by_label("cancel").click();
    h.run_steps(2);
    assert_eq!(std::fs::read(&shipped).unwrap(), shipped_bytes);

    // Confirming replaces it with the run's checkpoint.
    h.get_by_label(&use_run).click();
    h.run_steps(2);
    h.get_by_label("yes, replace it").click();
    h.run_steps(2);
    assert_eq!(
        std::fs::read(&shipped).unwrap(),
        std::fs::read(run.join("best.safetensors")).unwrap()
    );
    assert!(
        shipped.with_file_name("best.json").is_file(),
        "the sidecar comes along"
    );

    // The next run gets the next folder.
    h.get_by_label("start").click();
    h.run_steps(1);
    assert_eq!(
        h.state().run_dir.as_deref(),
        Some(data.join("runs").join("action_regression-002").as_path())
    );
    while h.state().is_running() {
        std::thread::sleep(std::time::Duration::from_millis(50));
        h.run_steps(1);
    }
}
