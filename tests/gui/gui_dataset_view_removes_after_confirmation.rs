//! The dataset tab lists a labels folder's images per object with their counts, and removes a bad
//! label only after a confirmation: the label's image moves to removed/, the later image takes its
//! index, labels.json loses exactly that grasp, and the label tab's session reloads the folder (so
//! a later save cannot write the removed label back).

use crate::common;

use egui_kittest::kittest::Queryable;
use pickmap::dataset::labels::{Labels, image_name};
use pickmap::gui::Tab;

#[test]
fn a_label_is_removed_only_when_confirmed() {
    let dir = common::temp_dir("gui-dataset");
    let d = dir.path();
    // Two hammer labels from the shipped homework labels, with their images.
    let shipped = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/labels");
    let all = Labels::load(&shipped).unwrap();
    let mut two = Labels::default();
    let hammer = all.by_object["YcbHammer"][..2].to_vec();
    two.by_object.insert("YcbHammer".into(), hammer.clone());
    two.save(d).unwrap();
    for i in 0..2 {
        std::fs::copy(
            shipped.join(image_name("YcbHammer", i)),
            d.join(image_name("YcbHammer", i)),
        )
        .unwrap();
    }
    let second_image = std::fs::read(d.join(image_name("YcbHammer", 1))).unwrap();

    let app = common::gui::app_with_data(Tab::Dataset, d, d);
    let mut h = common::gui::app_harness(app);
    assert!(
        h.query_by_label("YcbHammer (2)").is_some(),
        "counts per object"
    );
    assert_eq!(
        h.state().label.session.as_ref().unwrap().labels().total(),
        2
    );

    // Select the first thumbnail, ask to remove it: nothing happens before the confirmation.
    h.state_mut().dataset.selected = Some(0);
    h.run_steps(1);
    h.get_by_label("remove...").click();
    h.run_steps(1);
    assert!(h.state().dataset.removal_awaiting_confirmation().is_some());
    assert!(
        h.query_by_label_contains("Remove YcbHammer 1 from labels.json?")
            .is_some()
    );
    h.get_by_label("cancel").click();
    h.run_steps(1);
    assert_eq!(Labels::load(d).unwrap(), two, "cancel keeps the label");

    h.state_mut().dataset.selected = Some(0);
    h.run_steps(1);
    h.get_by_label("remove...").click();
    h.run_steps(1);
    // A path typed meanwhile, not opened, changes nothing: the removal is in the loaded folder.
    h.state_mut().dataset.folder = "somewhere/else".into();
    h.get_by_label("yes, remove it").click();
    h.run_steps(2);
    let now = Labels::load(d).unwrap();
    assert_eq!(now.by_object["YcbHammer"], hammer[1..].to_vec());
    // The second label's image is now label 0's; the removed one is kept.
    assert_eq!(
        std::fs::read(d.join(image_name("YcbHammer", 0))).unwrap(),
        second_image
    );
    assert!(!d.join(image_name("YcbHammer", 1)).exists());
    assert!(d.join("removed").join("YcbHammer_0_rgb.png").is_file());
    // The label tab's session sees the folder as it is now.
    let session = h.state().label.session.as_ref().unwrap();
    assert_eq!(session.labels().total(), 1);
    assert_eq!(session.scene_seed(), Some(1));
}
