//! `collect` empties seeded bins with the oracle and saves each lift of the aimed-at object as a label
//! in the homework format, on top of a copy of the base labels, and each miss, slip or collision in
//! failures.json; same seeds, same labels; it never writes over an existing labels folder.

use crate::common;

use common::sim::{names, sim_with};
use pickmap::dataset::labels::{
    FAILURES_FILE, Labels, failure_image_name, height_image_name, image_name,
};
use pickmap::labeling::collect::{CollectConfig, CollectError, collect_clutter_labels};

const OBJECTS: [&str; 3] = ["YcbTomatoSoupCan", "YcbMediumClamp", "YcbMustardBottle"];

fn run(
    out: &std::path::Path,
    base: &std::path::Path,
) -> Result<pickmap::labeling::collect::CollectReport, CollectError> {
    let mut renderer = common::renderer();
    let mut sim = sim_with(&OBJECTS);
    let config = CollectConfig {
        objects: names(&OBJECTS),
        extra_objects: Vec::new(),
        extras_per_scene: 0,
        scenes: 2,
        first_seed: 30_000_000,
        attempts_per_scene: 4,
        base_dir: Some(base.to_path_buf()),
        out_dir: out.to_path_buf(),
    };
    collect_clutter_labels(&mut sim, &mut renderer, &config, |_| {})
}

#[test]
fn collects_labels_in_clutter_over_a_copy_of_the_base() {
    let base = tempfile::tempdir().unwrap();
    // A base of one homework label: the real file and image.
    let shipped = Labels::load(std::path::Path::new("data/labels")).unwrap();
    let first = shipped.by_object["YcbHammer"][0];
    let mut one = Labels::default();
    one.by_object.insert("YcbHammer".into(), vec![first]);
    one.save(base.path()).unwrap();
    std::fs::copy(
        std::path::Path::new("data/labels").join(image_name("YcbHammer", 0)),
        base.path().join(image_name("YcbHammer", 0)),
    )
    .unwrap();
    // And one failed grasp (on the same image), which is copied too.
    let mut base_failures = Labels::default();
    base_failures
        .by_object
        .insert("slipped".into(), vec![first]);
    base_failures.save_file(base.path(), FAILURES_FILE).unwrap();
    std::fs::copy(
        std::path::Path::new("data/labels").join(image_name("YcbHammer", 0)),
        base.path().join(failure_image_name("slipped", 0)),
    )
    .unwrap();

    let out = tempfile::tempdir().unwrap();
    let report = run(out.path(), base.path()).unwrap();
    assert_eq!(report.base_labels, 1);
    assert_eq!(report.scenes, 2);
    assert!(report.attempts >= 2 && report.attempts <= 8, "{report:?}");
    assert!(
        report.labels_added >= 2,
        "the oracle lifts most objects of 3: {report:?}"
    );

    let labels = Labels::load(out.path()).unwrap();
    assert_eq!(labels.total(), 1 + report.labels_added);
    assert_eq!(
        labels.by_object["YcbHammer"],
        vec![first],
        "the base is copied unchanged"
    );
    let added: usize = report.added_by_object.values().sum();
    assert_eq!(added, report.labels_added);
    assert_eq!(report.base_failures, 1);
    let failures = Labels::load_file(out.path(), FAILURES_FILE).unwrap();
    let failed: usize = report.failures_by_reason.values().sum();
    assert_eq!(failures.total(), 1 + failed);
    assert_eq!(failures.by_object["slipped"][0], first);
    assert!(
        report.labels_added + failed <= report.attempts,
        "each attempt is a label, a kept failure or neither: {report:?}"
    );
    for (reason, grasps) in &failures.by_object {
        assert!(
            ["missed", "slipped", "collision"].contains(&reason.as_str()),
            "{reason}"
        );
        for i in 0..grasps.len() {
            let rgb = failure_image_name(reason, i);
            assert!(out.path().join(&rgb).is_file());
            let from_base = base.path().join(&rgb).is_file();
            assert!(
                from_base || out.path().join(height_image_name(&rgb)).is_file(),
                "{rgb}"
            );
        }
    }
    for (object, grasps) in &labels.by_object {
        for (i, g) in grasps.iter().enumerate() {
            let img = image::open(out.path().join(image_name(object, i))).unwrap();
            assert_eq!((img.width(), img.height()), (128, 128));
            // Every new label has its height image (the homework base has none to copy).
            let height = out.path().join(height_image_name(&image_name(object, i)));
            let from_base = base.path().join(image_name(object, i)).is_file();
            assert!(from_base || height.is_file(), "{}", height.display());
            assert!(
                (0.0..128.0).contains(&g.x) && (0.0..128.0).contains(&g.y),
                "{g:?}"
            );
        }
    }

    // Same seeds, same labels.
    let again = tempfile::tempdir().unwrap();
    run(again.path(), base.path()).unwrap();
    for file in ["labels.json", FAILURES_FILE] {
        assert_eq!(
            std::fs::read_to_string(again.path().join(file)).unwrap(),
            std::fs::read_to_string(out.path().join(file)).unwrap()
        );
    }

    // An existing labels folder is never written over.
    let before = std::fs::read(out.path().join("labels.json")).unwrap();
    assert!(matches!(
        run(out.path(), base.path()),
        Err(CollectError::OutputExists { .. })
    ));
    assert_eq!(
        std::fs::read(out.path().join("labels.json")).unwrap(),
        before
    );
}

#[test]
fn a_trained_model_collects_its_own_successes() {
    let net = pickmap::learning::model::Net::load(
        pickmap::learning::model::ModelKind::Affordance,
        std::path::Path::new("data/affordance_improved/best.safetensors"),
        &candle_core::Device::Cpu,
    )
    .unwrap()
    .0;
    let mut policy = pickmap::policy::LearnedPolicy::new(net, "self-supervised", 5, None);
    let out = tempfile::tempdir().unwrap();
    let config = CollectConfig {
        objects: names(&OBJECTS),
        extra_objects: Vec::new(),
        extras_per_scene: 0,
        scenes: 1,
        first_seed: 31_000_000,
        attempts_per_scene: 4,
        base_dir: None,
        out_dir: out.path().to_path_buf(),
    };
    let mut renderer = common::renderer();
    let mut sim = sim_with(&OBJECTS);
    let mut labelled_events = 0;
    let report = pickmap::labeling::collect::collect_labels(
        &mut sim,
        &mut renderer,
        &config,
        &mut policy,
        |p| {
            labelled_events += p.labelled as usize;
            if p.labelled {
                assert!(OBJECTS.contains(&p.target.as_deref().unwrap()), "{p:?}");
            }
        },
    )
    .unwrap();
    assert_eq!(
        report.wrong_object, 0,
        "a model aims at no object in particular"
    );
    assert!(report.attempts >= 1 && report.attempts <= 4, "{report:?}");
    assert_eq!(report.labels_added, labelled_events);
    assert!(
        report.labels_added >= 1,
        "the shipped model lifts something in 4 tries: {report:?}"
    );
    let labels = Labels::load(out.path()).unwrap();
    assert_eq!(labels.total(), report.labels_added);
    let failed: usize = report.failures_by_reason.values().sum();
    assert_eq!(
        Labels::load_file(out.path(), FAILURES_FILE)
            .unwrap()
            .total(),
        failed
    );
}

#[test]
fn procedural_extras_join_every_bin_and_become_labels() {
    use pickmap::scene::procedural::write_object_set;
    let dir = tempfile::tempdir().unwrap();
    let set_dir = dir.path().join("objects");
    let extras = write_object_set(
        &common::sim::object_set(),
        &set_dir,
        pickmap::scene::procedural::ProceduralCounts {
            fitting: 6,
            unfit: 0,
        },
        0,
        false,
    )
    .unwrap();
    let set = pickmap::scene::ObjectSet::open(&set_dir).unwrap();
    let mut models: Vec<_> = OBJECTS.iter().map(|n| set.load(n).unwrap()).collect();
    models.extend(extras.iter().map(|n| set.load(n).unwrap()));
    let mut sim = pickmap::sim::Sim::new(common::workcell(), models).unwrap();
    let out = dir.path().join("labels");
    let config = CollectConfig {
        objects: names(&OBJECTS),
        extra_objects: extras.clone(),
        extras_per_scene: 3,
        scenes: 2,
        first_seed: 34_000_000,
        attempts_per_scene: 8,
        base_dir: None,
        out_dir: out.clone(),
    };
    let mut renderer = common::renderer();
    let report = collect_clutter_labels(&mut sim, &mut renderer, &config, |_| {}).unwrap();
    assert_eq!(report.objects_dropped, 2 * (OBJECTS.len() + 3));
    let labels = Labels::load(&out).unwrap();
    assert_eq!(labels.total(), report.labels_added);
    assert!(
        labels.by_object.keys().any(|k| k.starts_with("Proc")),
        "the oracle lifts procedural objects too: {:?}",
        report.added_by_object
    );
    for name in labels.by_object.keys() {
        assert!(
            OBJECTS.contains(&name.as_str()) || extras.contains(name),
            "{name}"
        );
    }
}
