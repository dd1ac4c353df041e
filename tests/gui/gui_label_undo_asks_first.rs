//! Undo in the label tab removes a saved label and its image only when asked twice: the first
//! Backspace names the label it would remove, another labeling key keeps it, a second Backspace
//! (or the "remove it" button) removes it.

use crate::common;

use egui::Key;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use pickmap::gui::App;
use pickmap::labeling::session::LabelEvent;

fn press(h: &mut Harness<'static, App>, key: Key) {
    h.key_press(key);
    h.run_steps(1);
}

fn saved(h: &Harness<'static, App>) -> usize {
    h.state().label.session.as_ref().unwrap().labels().total()
}

#[test]
fn backspace_asks_before_it_removes_a_saved_label() {
    let (labels, mut h) = common::gui::instant_label_harness("gui-label-undo");
    // Save a label: the oracle's best grasp on the first scene, turned to its angle with D.
    let best = common::gui::oracle_best_on_label_scene(h.state());
    common::gui::click_pixel(&mut h, best.x.round() as u32, best.y.round() as u32);
    for _ in 0..(best.angle_deg / 22.5).round() as usize {
        press(&mut h, Key::D);
    }
    press(&mut h, Key::Enter);
    assert!(
        matches!(h.state().label.last_event(), Some(LabelEvent::Saved { .. })),
        "the oracle's best grasp should lift the hammer: {:?}",
        h.state().label.last_event()
    );
    let image = labels.path().join("YcbHammer_0_rgb.png");
    assert_eq!(saved(&h), 1);

    // First Backspace: a question naming the label, nothing removed.
    press(&mut h, Key::Backspace);
    assert_eq!(
        h.state().label.undo_awaiting_confirmation(),
        Some(&("YcbHammer".to_string(), 0))
    );
    assert!(
        h.query_by_label_contains("Remove the saved label YcbHammer 1")
            .is_some(),
        "the question is shown"
    );
    assert_eq!(saved(&h), 1);
    assert!(image.is_file());

    // Esc keeps it (and the question goes away).
    press(&mut h, Key::Escape);
    assert!(h.state().label.undo_awaiting_confirmation().is_none());
    assert_eq!(saved(&h), 1);

    // Backspace twice removes it, image and all.
    press(&mut h, Key::Backspace);
    press(&mut h, Key::Backspace);
    assert_eq!(saved(&h), 0);
    assert!(!image.exists());
    assert!(matches!(
        h.state().label.last_event(),
        Some(LabelEvent::Undone { index: 0, .. })
    ));

    // With nothing saved, Backspace asks nothing.
    press(&mut h, Key::Backspace);
    assert!(h.state().label.undo_awaiting_confirmation().is_none());
}
