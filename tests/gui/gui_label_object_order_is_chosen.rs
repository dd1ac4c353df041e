//! The label tab lets a person choose which object to label next: a click on "YcbMediumClamp 0/12"
//! shows that object's first homework scene (seed 100) without finishing the hammer's twelve, and
//! an undo then offers the label just saved on it.

use crate::common;

use egui_kittest::kittest::Queryable;

#[test]
fn a_click_on_an_object_labels_it_next() {
    let (_labels, mut h) = common::gui::instant_label_harness("gui-label-order");
    let session = |h: &egui_kittest::Harness<'static, pickmap::gui::App>| {
        let s = h.state().label.session.as_ref().unwrap();
        (s.current_object().map(str::to_string), s.scene_seed())
    };
    assert_eq!(session(&h), (Some("YcbHammer".into()), Some(0)));
    h.get_by_label("YcbMediumClamp 0/12").click();
    h.run_steps(2);
    assert_eq!(session(&h), (Some("YcbMediumClamp".into()), Some(100)));
    // The heading (and the status line) name the chosen object.
    assert!(
        h.query_all_by_label_contains("YcbMediumClamp 1/12 - object 2 of 5")
            .count()
            >= 1
    );

    // A position past the list changes nothing.
    let s = h.state_mut().label.session.as_mut().unwrap();
    let r = s.apply(pickmap::labeling::session::LabelCommand::ChooseObject { index: 99 });
    assert!(matches!(r, Ok(None)));
    assert_eq!(session(&h), (Some("YcbMediumClamp".into()), Some(100)));

    // A label saved on the chosen object is the one an undo offers to remove, not the hammer's.
    let best = common::gui::oracle_best_on_label_scene(h.state());
    h.state_mut().label.try_oracle_grasp();
    h.run_steps(2);
    let saved = h.state().label.session.as_ref().unwrap().labels().clone();
    // The simulation is deterministic: the oracle's best grasp on this scene lifts the clamp.
    assert_eq!(saved.count("YcbMediumClamp"), 1, "{saved:?}");
    assert_eq!(saved.total(), 1);
    assert_eq!(saved.by_object["YcbMediumClamp"][0].x, best.x.round());
    let s = h.state().label.session.as_ref().unwrap();
    assert_eq!(s.undo_target(), Some(("YcbMediumClamp".to_string(), 0)));
}
