//! A labels.json with the same object twice is an error (serde alone keeps the last list and drops
//! the other's labels); one that starts with a byte order mark says so.

use crate::common;

use pickmap::dataset::labels::{LABELS_FILE, Labels};

#[test]
fn a_duplicate_object_key_is_an_error_naming_the_key() {
    let dir = common::temp_dir("labels-dup");
    let path = dir.path().join(LABELS_FILE);
    std::fs::write(
        &path,
        r#"{"YcbHammer": [[1, 2, 0], [3, 4, 45]], "YcbMustardBottle": [[5, 6, 90]], "YcbHammer": [[7, 8, 0]]}"#,
    )
    .unwrap();
    let err = Labels::load(dir.path()).unwrap_err().to_string();
    assert!(
        err.contains(&path.display().to_string()) && err.contains("\"YcbHammer\" appears twice"),
        "{err}"
    );
    // Distinct keys still load, every label kept.
    std::fs::write(
        &path,
        r#"{"YcbHammer": [[1, 2, 0], [3, 4, 45]], "YcbMustardBottle": [[5, 6, 90]]}"#,
    )
    .unwrap();
    assert_eq!(Labels::load(dir.path()).unwrap().total(), 3);
}

#[test]
fn a_byte_order_mark_is_named() {
    let dir = common::temp_dir("labels-bom");
    std::fs::write(
        dir.path().join(LABELS_FILE),
        "\u{feff}{\"YcbHammer\": [[1, 2, 0]]}",
    )
    .unwrap();
    let err = Labels::load(dir.path()).unwrap_err().to_string();
    assert!(err.contains("byte order mark"), "{err}");
}
