//! The label tab lets a person choose which object to label next: a click on "YcbMediumClamp 0/12"
//! shows that object's first homework scene (seed 100) without finishing the hammer's twelve.

mod common;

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
    let r = s.apply(pickmap::session::LabelCommand::ChooseObject { index: 99 });
    assert!(matches!(r, Ok(None)));
    assert_eq!(session(&h), (Some("YcbMediumClamp".into()), Some(100)));
}
