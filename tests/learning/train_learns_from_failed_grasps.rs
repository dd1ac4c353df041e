//! A labels folder with `failures.json` trains the affordance map down where grasps failed: one
//! epoch from an RGB network trained on the shipped clutter labels (a fixture: the shipped
//! `affordance_improved` sees height too), with its own first choices on eight images recorded as
//! failed, leaves those spots far lower than the same epoch on the same labels without the failures. A
//! failure whose image is missing is a clear error naming the file.

use crate::common;

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use candle_core::Device;
use pickmap::dataset::labels::{FAILURES_FILE, Labels, failure_image_name, image_name};
use pickmap::dataset::samples::DatasetError;
use pickmap::learning::model::input::Frame;
use pickmap::learning::model::mini_unet::MiniUNet;
use pickmap::learning::model::predict::predict_affordance;
use pickmap::learning::model::{ModelKind, Net};
use pickmap::learning::train::{TrainConfig, TrainError, TrainEvent, train};

const SHIPPED: &str = "data/labels_clutter";
/// The RGB network once shipped as `affordance_improved`, trained on `data/labels_clutter` (which
/// has no height images), kept as a fixture.
const MODEL: &str = "tests/fixtures/affordance_rgb_clutter/best.safetensors";

fn fixture_model() -> Net {
    Net::load(ModelKind::Affordance, Path::new(MODEL), &Device::Cpu)
        .unwrap()
        .0
}

fn unet(net: &Net) -> &MiniUNet {
    match net {
        Net::Affordance(m) => m,
        Net::ActionRegression(_) => panic!("an affordance model"),
    }
}

/// The images the failures are made on: eight clutter scenes of the shipped labels.
fn failure_images() -> Vec<image::RgbImage> {
    (20..28)
        .map(|i| {
            image::open(Path::new(SHIPPED).join(image_name("YcbMediumClamp", i)))
                .unwrap()
                .to_rgb8()
        })
        .collect()
}

/// Eight shipped clutter labels and, with `failures`, the fixture model's own first choice on eight
/// other shipped images, recorded as failed (as `collect --policy` records a failed trial).
fn folder(failures: bool) -> tempfile::TempDir {
    let dir = common::temp_dir("train-failures");
    let shipped = Labels::load(Path::new(SHIPPED)).unwrap();
    let mut labels = Labels::default();
    for (k, i) in (20..28).enumerate() {
        std::fs::copy(
            Path::new(SHIPPED).join(image_name("YcbHammer", i)),
            dir.path().join(image_name("YcbHammer", k)),
        )
        .unwrap();
        let grasp = shipped.by_object["YcbHammer"][i];
        labels
            .by_object
            .entry("YcbHammer".into())
            .or_default()
            .push(grasp);
    }
    labels.save(dir.path()).unwrap();
    if failures {
        let net = fixture_model();
        let mut failed = Labels::default();
        for (k, img) in failure_images().iter().enumerate() {
            let choice = predict_affordance(unet(&net), Frame::rgb(img), &[])
                .unwrap()
                .grasp;
            img.save(dir.path().join(failure_image_name("collision", k)))
                .unwrap();
            failed
                .by_object
                .entry("collision".into())
                .or_default()
                .push(choice);
        }
        failed.save_file(dir.path(), FAILURES_FILE).unwrap();
    }
    dir
}

/// Trains one epoch on `labels`; returns the events and the trained model.
fn train_once(labels: &Path) -> Result<(Vec<TrainEvent>, Net), TrainError> {
    let out = common::temp_dir("train-failures-out");
    let config = TrainConfig {
        epochs: 1,
        init_checkpoint: Some(MODEL.into()),
        ..TrainConfig::homework(
            ModelKind::Affordance,
            labels.to_path_buf(),
            out.path().to_path_buf(),
        )
    };
    let (tx, rx) = std::sync::mpsc::channel();
    train(&config, &tx, &Arc::new(AtomicBool::new(false)))?;
    drop(tx);
    let net = Net::load(
        ModelKind::Affordance,
        &out.path().join("best.safetensors"),
        &Device::Cpu,
    )
    .unwrap()
    .0;
    Ok((rx.iter().collect(), net))
}

/// Mean affordance of `net` at the fixture model's first choices on the failure images (each in the
/// bin and rotated pixel the fixture model chose).
fn affordance_at_failures(net: &Net) -> f32 {
    let fixture = fixture_model();
    let images = failure_images();
    let mut sum = 0.0;
    for img in &images {
        let choice = predict_affordance(unet(&fixture), Frame::rgb(img), &[]).unwrap();
        let p = predict_affordance(unet(net), Frame::rgb(img), &[]).unwrap();
        let (x, y) = choice.pixel_in_rotated;
        sum += p.heatmaps[choice.bin][(y * img.width() + x) as usize];
    }
    sum / images.len() as f32
}

#[test]
fn failed_grasps_lower_the_map_where_they_were_tried() {
    let with = folder(true);
    let (events, net_with) = train_once(with.path()).unwrap();
    // 8 labels split 7/1 and 8 failures split 7/1.
    assert!(
        matches!(
            events[0],
            TrainEvent::Started {
                train: 14,
                test: 2,
                failures: 8
            }
        ),
        "{:?}",
        events[0]
    );
    let without = folder(false);
    let (events, net_without) = train_once(without.path()).unwrap();
    assert!(matches!(
        events[0],
        TrainEvent::Started {
            train: 7,
            test: 1,
            failures: 0
        }
    ));
    let before = affordance_at_failures(&fixture_model());
    let (a_with, a_without) = (
        affordance_at_failures(&net_with),
        affordance_at_failures(&net_without),
    );
    println!("affordance at the failed spots: before {before}, with {a_with}, without {a_without}");
    assert!(
        a_with < 0.5 * a_without,
        "before {before}, with failures {a_with}, without {a_without}"
    );
}

#[test]
fn a_failure_without_its_image_names_the_file() {
    let dir = folder(true);
    std::fs::remove_file(dir.path().join(failure_image_name("collision", 3))).unwrap();
    let err = train_once(dir.path()).err().expect("a missing image fails");
    assert!(
        matches!(
            &err,
            TrainError::Dataset(DatasetError::MissingImage { path, .. })
                if path.ends_with("failed_collision_3_rgb.png")
        ),
        "{err}"
    );
}
