//! Removing a label from the middle of an object's list keeps the folder in the homework format:
//! the later images move one index down, the removed one is kept under removed/, and labels.json
//! lists the remaining grasps in order. The same for a recorded failure.

use std::path::Path;

use pickmap::dataset::labels::{Labels, failure_image_name, height_image_name, image_name};
use pickmap::dataset::removal::{EntryList, REMOVED_DIR, RemovalError, remove_entry};
use pickmap::geometry::grasp::ImageGrasp;

fn write(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).unwrap();
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap()
}

#[test]
fn a_label_in_the_middle_is_removed_and_the_rest_renumbered() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mut labels = Labels::default();
    for i in 0..4 {
        let g = ImageGrasp::new(10.0 + i as f64, 20.0, 22.5 * i as f64);
        labels
            .by_object
            .entry("YcbHammer".into())
            .or_default()
            .push(g);
        // Each image's content says which label it was made for.
        let rgb = image_name("YcbHammer", i);
        write(d, &rgb, &format!("rgb {i}"));
        write(d, &height_image_name(&rgb), &format!("height {i}"));
    }
    labels.save(d).unwrap();

    let moved = remove_entry(d, EntryList::Labels, &mut labels, "YcbHammer", 1).unwrap();
    assert_eq!(moved, d.join(REMOVED_DIR).join("YcbHammer_1_rgb.png"));
    assert_eq!(read(&moved), "rgb 1");
    assert_eq!(
        read(&d.join(REMOVED_DIR).join("YcbHammer_1_height.png")),
        "height 1"
    );
    // Labels 2 and 3 are now 1 and 2; index 3 is gone.
    for (now, was) in [(0, 0), (1, 2), (2, 3)] {
        let rgb = image_name("YcbHammer", now);
        assert_eq!(read(&d.join(&rgb)), format!("rgb {was}"));
        assert_eq!(
            read(&d.join(height_image_name(&rgb))),
            format!("height {was}")
        );
    }
    assert!(!d.join(image_name("YcbHammer", 3)).exists());
    let on_disk = Labels::load(d).unwrap();
    let xs: Vec<f64> = on_disk.by_object["YcbHammer"].iter().map(|g| g.x).collect();
    assert_eq!(xs, vec![10.0, 12.0, 13.0]);
    assert_eq!(on_disk, labels);

    // A second removal of the same name does not overwrite the first removed image.
    let again = remove_entry(d, EntryList::Labels, &mut labels, "YcbHammer", 1).unwrap();
    assert_eq!(again, d.join(REMOVED_DIR).join("YcbHammer_1.1_rgb.png"));
    assert_eq!(read(&again), "rgb 2");
    assert_eq!(read(&moved), "rgb 1");
}

#[test]
fn a_failure_is_removed_and_a_missing_entry_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mut failures = Labels::default();
    failures
        .by_object
        .insert("slipped".into(), vec![ImageGrasp::new(5.0, 6.0, 0.0)]);
    write(d, &failure_image_name("slipped", 0), "f0");
    failures.save_file(d, EntryList::Failures.file()).unwrap();

    let err = remove_entry(d, EntryList::Failures, &mut failures, "slipped", 3).unwrap_err();
    assert!(matches!(
        err,
        RemovalError::NoSuchEntry {
            index: 3,
            count: 1,
            ..
        }
    ));
    assert!(err.to_string().contains("failures.json"), "{err}");

    remove_entry(d, EntryList::Failures, &mut failures, "slipped", 0).unwrap();
    assert!(!d.join(failure_image_name("slipped", 0)).exists());
    let on_disk = Labels::load_file(d, EntryList::Failures.file()).unwrap();
    assert_eq!(on_disk.total(), 0);
}
