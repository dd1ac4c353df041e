//! The status line shows the newest message: an error (predict without a model) is replaced by
//! what happens next (a prediction), and the log keeps both, in order, with their levels and times.

use crate::common;

use egui_kittest::kittest::Queryable;
use pickmap::gui::{Level, Tab};

#[test]
fn an_error_followed_by_a_success_shows_the_success() {
    let root = common::temp_dir("gui-status");
    let (labels, data) = (root.path().join("labels"), root.path().join("data"));
    let mut h = common::gui::app_harness(common::gui::app_with_data(Tab::Label, &labels, &data));
    common::gui::predict_and_wait(&mut h);
    let error = h.state().status_line();
    assert!(error.starts_with("error"), "{error}");
    assert!(
        h.query_by_label_contains(&error).is_some(),
        "the error is shown"
    );

    common::gui::copy_shipped_affordance(&data);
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
