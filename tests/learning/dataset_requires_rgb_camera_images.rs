//! A grey (or 16-bit) picture under an `_rgb.png` name is refused with what was found, instead of
//! being converted and trained on.

use crate::common;

use pickmap::dataset::samples::load_samples;

#[test]
fn a_grey_png_is_an_error_saying_what_it_holds() {
    let dir = common::temp_dir("grey-label-image");
    common::fixture::write_flat_labels(dir.path(), 3);
    assert_eq!(load_samples(dir.path()).unwrap().len(), 3);
    let grey = dir.path().join("YcbHammer_1_rgb.png");
    image::GrayImage::from_pixel(128, 128, image::Luma([90]))
        .save(&grey)
        .unwrap();
    let err = load_samples(dir.path()).unwrap_err().to_string();
    assert!(
        err.contains(&grey.display().to_string()) && err.contains("L8") && err.contains("RGB"),
        "{err}"
    );
}
