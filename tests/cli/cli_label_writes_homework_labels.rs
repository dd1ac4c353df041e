//! `pickmap label --headless` writes homework-format labels, saves only successes, and resumes.

use crate::common;

use std::process::Command;

use pickmap::dataset::labels::{Labels, image_name};

fn label(out: &std::path::Path, per_object: usize) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_pickmap"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "label",
            "--headless",
            "--objects",
            "YcbTomatoSoupCan",
            "YcbMediumClamp",
            "--per-object",
        ])
        .arg(per_object.to_string())
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

#[test]
fn labels_resume_and_match_the_homework_layout() {
    let dir = common::temp_dir("labels");
    let r = label(dir.path(), 2);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let stdout = String::from_utf8_lossy(&r.stdout);
    assert!(
        stdout.contains("YcbTomatoSoupCan 1/2 - object 1 of 2"),
        "{stdout}"
    );
    let labels = Labels::load(dir.path()).unwrap();
    assert_eq!(labels.count("YcbTomatoSoupCan"), 2);
    assert_eq!(labels.count("YcbMediumClamp"), 2);
    for (name, list) in &labels.by_object {
        for (i, g) in list.iter().enumerate() {
            assert!(
                (0.0..128.0).contains(&g.x) && (0.0..128.0).contains(&g.y),
                "{g:?}"
            );
            assert_eq!(
                g.angle_deg % 22.5,
                0.0,
                "oracle labels sit on rotation bins: {g:?}"
            );
            let img = image::open(dir.path().join(image_name(name, i))).unwrap();
            assert_eq!((img.width(), img.height()), (128, 128));
        }
    }
    // Resume: nothing new at the same count, one more each when asked for three.
    let before = std::fs::read_to_string(dir.path().join("labels.json")).unwrap();
    assert!(label(dir.path(), 2).status.success());
    assert_eq!(
        std::fs::read_to_string(dir.path().join("labels.json")).unwrap(),
        before
    );
    assert!(label(dir.path(), 3).status.success());
    let labels = Labels::load(dir.path()).unwrap();
    assert_eq!(
        (
            labels.count("YcbTomatoSoupCan"),
            labels.count("YcbMediumClamp")
        ),
        (3, 3)
    );
    // The first two labels are untouched by the resume.
    let first = Labels {
        by_object: serde_json::from_str::<std::collections::BTreeMap<String, Vec<[f64; 3]>>>(
            &before,
        )
        .unwrap()
        .into_iter()
        .map(|(k, v)| {
            (
                k,
                v.into_iter()
                    .map(|a| pickmap::geometry::grasp::ImageGrasp::new(a[0], a[1], a[2]))
                    .collect(),
            )
        })
        .collect(),
    };
    for (name, list) in &first.by_object {
        assert_eq!(&labels.by_object[name][..2], &list[..]);
    }
}

#[test]
fn label_without_headless_says_the_gui_is_missing() {
    let r = Command::new(env!("CARGO_BIN_EXE_pickmap"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["label"])
        .output()
        .unwrap();
    assert!(!r.status.success());
    assert!(String::from_utf8_lossy(&r.stderr).contains("--headless"));
}
