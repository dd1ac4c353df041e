//! A homework-made labels folder loads unchanged; bad folders give errors naming the file.

use crate::common;

use pickmap::dataset::samples::{DatasetError, load_samples};

fn write_image(dir: &std::path::Path, name: &str, size: u32) {
    image::RgbImage::from_pixel(size, size, image::Rgb([10, 20, 30]))
        .save(dir.join(name))
        .unwrap();
}

#[test]
fn homework_folder_loads_with_integer_labels() {
    let dir = common::temp_dir("hw-labels");
    // As the homework writes it: integer pixels, angles in degrees.
    std::fs::write(
        dir.path().join("labels.json"),
        r#"{"YcbHammer": [[12, 100, 45], [64, 64, 157.5]], "YcbPowerDrill": [[3, 4, 0]]}"#,
    )
    .unwrap();
    for name in [
        "YcbHammer_0_rgb.png",
        "YcbHammer_1_rgb.png",
        "YcbPowerDrill_0_rgb.png",
    ] {
        write_image(dir.path(), name, 128);
    }
    let samples = load_samples(dir.path()).unwrap();
    assert_eq!(samples.len(), 3);
    assert_eq!(
        (
            samples[0].object.as_str(),
            samples[0].index,
            samples[0].grasp.x,
            samples[0].grasp.angle_deg
        ),
        ("YcbHammer", 0, 12.0, 45.0)
    );
    assert_eq!(samples[2].object, "YcbPowerDrill");
    assert_eq!(samples[1].image.get_pixel(5, 5).0, [10, 20, 30]);
}

#[test]
fn bad_folders_are_clear_errors() {
    let case = |json: &str, images: &[(&str, u32)]| {
        let dir = common::temp_dir("bad-labels");
        std::fs::write(dir.path().join("labels.json"), json).unwrap();
        for (name, size) in images {
            write_image(dir.path(), name, *size);
        }
        let err = load_samples(dir.path()).unwrap_err();
        (err.to_string(), err, dir)
    };
    let (msg, err, dir) = case(r#"{"YcbHammer": [[1, 2, 0]]}"#, &[]);
    assert!(matches!(err, DatasetError::MissingImage { .. }));
    assert!(
        msg.contains(&dir.path().join("YcbHammer_0_rgb.png").display().to_string()),
        "{msg}"
    );
    let (msg, err, _d) = case(
        r#"{"YcbHammer": [[1, 2, 0]]}"#,
        &[("YcbHammer_0_rgb.png", 64)],
    );
    assert!(
        matches!(err, DatasetError::WrongSize { width: 64, .. }),
        "{msg}"
    );
    let (msg, err, _d) = case(
        r#"{"YcbHammer": [[130, 2, 0]]}"#,
        &[("YcbHammer_0_rgb.png", 128)],
    );
    assert!(
        matches!(err, DatasetError::LabelOutside { .. }) && msg.contains("labels.json"),
        "{msg}"
    );
    let (msg, _, _d) = case(
        r#"{"YcbHammer": [[1, 2, 1e999]]}"#,
        &[("YcbHammer_0_rgb.png", 128)],
    );
    assert!(msg.contains("labels.json"), "{msg}");
    let (msg, err, _d) = case(r#"{}"#, &[]);
    assert!(matches!(err, DatasetError::Empty { .. }), "{msg}");
    let (msg, _, _d) = case(r#"{"YcbHammer": [[1, 2, 0]]}"#, &[]);
    assert!(msg.contains("missing image"), "{msg}");
}
