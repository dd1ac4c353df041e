//! Typing into the label tab's checkpoint field sends no labeling command: the letters of a path
//! (a, d, q, s), Enter and Backspace leave the pending grasp and the saved labels as they were.

use crate::common;

use egui::{Event, Key, Modifiers};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use pickmap::geometry::grasp::ImageGrasp;
use pickmap::gui::App;

fn key(h: &mut Harness<'static, App>, key: Key, text: Option<&str>) {
    for pressed in [true, false] {
        h.event(Event::Key {
            key,
            physical_key: None,
            pressed,
            repeat: false,
            modifiers: Modifiers::NONE,
        });
    }
    if let Some(t) = text {
        h.event(Event::Text(t.into()));
    }
    h.run_steps(1);
}

#[test]
fn keys_typed_into_the_checkpoint_field_do_not_label() {
    let (labels, mut h) = common::gui::instant_label_harness("gui-label-typing");
    common::gui::click_pixel(&mut h, 40, 40);
    let pending = |h: &Harness<'static, App>| h.state().label.session.as_ref().unwrap().pending();
    assert_eq!(pending(&h), Some(ImageGrasp::new(40.0, 40.0, 0.0)));

    // Focus the checkpoint field and type a path, then Enter and Backspace.
    h.get_by_role(egui::accesskit::Role::TextInput).click();
    h.run_steps(1);
    for c in "data/ads/q".chars() {
        let k = match c {
            'a' => Key::A,
            'd' => Key::D,
            's' => Key::S,
            'q' => Key::Q,
            '/' => Key::Slash,
            _ => Key::Space,
        };
        key(&mut h, k, Some(&c.to_string()));
    }
    key(&mut h, Key::Backspace, None);
    key(&mut h, Key::Enter, None);

    assert_eq!(
        pending(&h),
        Some(ImageGrasp::new(40.0, 40.0, 0.0)),
        "the grasp neither turned nor was confirmed or cleared"
    );
    let session = h.state().label.session.as_ref().unwrap();
    assert_eq!(session.labels().total(), 0);
    assert!(!labels.path().join("labels.json").exists());
}
