//! A prediction in the label tab runs on a worker, stays drawn beside a grasp being placed, "try prediction" makes
//! the robot execute exactly the predicted grasp, and the next scene starts without the old
//! prediction.

use crate::common;

use egui_kittest::kittest::Queryable;
use pickmap::gui::Tab;
use pickmap::labeling::session::LabelEvent;

#[test]
fn try_prediction_executes_it_and_a_new_scene_clears_it() {
    let root = common::temp_dir("gui-predict-scene");
    let (labels, data) = (root.path().join("labels"), root.path().join("data"));
    common::gui::copy_shipped_affordance(&data);
    let mut h = common::gui::app_harness(common::gui::app_with_data(Tab::Label, &labels, &data));
    h.state_mut().label.animate = false;
    // The prediction runs on a worker: the frame that starts it returns before it ends (loading
    // the model and 8 rotations take most of a second here), and the window keeps drawing.
    h.get_by_label("predict").click();
    let t = std::time::Instant::now();
    h.run_steps(1);
    assert!(
        h.state().label.is_predicting(),
        "the prediction ran on the UI thread"
    );
    assert!(t.elapsed().as_secs_f64() < 0.5, "{:?}", t.elapsed());
    while h.state().label.is_predicting() {
        std::thread::sleep(std::time::Duration::from_millis(20));
        h.run_steps(1);
    }
    let predicted = h.state().label.predicted().expect("a prediction");

    // Placing a grasp by hand keeps the prediction.
    common::gui::click_pixel(&mut h, 10, 10);
    assert_eq!(h.state().label.predicted(), Some(predicted));

    // "try prediction" executes the predicted grasp, not the hand-placed one.
    h.get_by_label("try prediction").click();
    h.run_steps(2);
    let session = h.state().label.session.as_ref().unwrap();
    match h.state().label.last_event() {
        Some(LabelEvent::Saved { object, index: 0 }) => {
            let saved = session.labels().by_object[object][0];
            assert_eq!(
                (saved.x, saved.y),
                (predicted.x.round(), predicted.y.round())
            );
            assert_eq!(saved.angle_deg, predicted.angle_deg);
        }
        Some(LabelEvent::Failed { .. }) => {}
        other => panic!("try prediction did not execute a grasp: {other:?}"),
    }
    // Saved or failed, the scene was (re)loaded: the old prediction is gone.
    assert!(h.state().label.predicted().is_none());
}
