//! The status line shows the newest message: an error (predict without a model) is replaced by
//! what happens next (a prediction), and the log keeps both, in order, with their levels and times.

mod common;

use std::path::Path;

use egui::Vec2;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use pickmap::gui::{App, Level, Tab};

#[test]
fn an_error_followed_by_a_success_shows_the_success() {
    let root = common::temp_dir("gui-status");
    let (labels, data) = (root.path().join("labels"), root.path().join("data"));
    let mut h = Harness::builder()
        .with_size(Vec2::new(1400.0, 900.0))
        .build_ui_state(
            |ui, app: &mut App| app.draw(ui),
            common::gui::app_with_data(Tab::Label, &labels, &data),
        );
    h.run_steps(2);
    common::gui::predict_and_wait(&mut h);
    let error = h.state().status_line();
    assert!(error.starts_with("error"), "{error}");
    assert!(
        h.query_by_label_contains(&error).is_some(),
        "the error is shown"
    );

    std::fs::create_dir_all(data.join("affordance")).unwrap();
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/affordance");
    for name in ["best.safetensors", "best.json"] {
        std::fs::copy(shipped.join(name), data.join("affordance").join(name)).unwrap();
    }
    common::gui::predict_and_wait(&mut h);
    let now = h.state().status_line();
    assert!(now.contains("predicted with"), "{now}");
    assert!(h.query_by_label_contains("predicted with").is_some());

    let log: Vec<_> = h.state().log.entries().cloned().collect();
    let e = log
        .iter()
        .position(|e| e.text == error)
        .expect("the error is logged");
    let ok = log
        .iter()
        .position(|e| e.text == now)
        .expect("the success is logged");
    assert!(e < ok);
    assert_eq!(log[e].level, Level::Error);
    assert_eq!(log[ok].level, Level::Info);
    assert_eq!(log[ok].time().len(), 8, "HH:MM:SS");
}
