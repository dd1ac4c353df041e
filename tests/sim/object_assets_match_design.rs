//! The shipped objects have the homework names, split, sizes, masses and frictions of the scene facts
//! (docs/ARCHITECTURE.md).

use crate::common;

use pickmap::scene::ObjectSet;
use pickmap::scene::object_set::{Split, TEST_OBJECTS, TRAIN_OBJECTS};
use pickmap::scene::placement::model_aabb;

/// Bounding boxes (x, y, z in the object frame, m) from the scene facts; round objects as diameter.
const SIZES: [(&str, [f64; 3]); 15] = [
    ("YcbBanana", [0.19, 0.08, 0.04]),
    ("YcbChipsCan", [0.079, 0.079, 0.24]),
    ("YcbFoamBrick", [0.077, 0.092, 0.055]),
    ("YcbGelatinBox", [0.073, 0.069, 0.087]),
    ("YcbHammer", [0.13, 0.33, 0.034]),
    ("YcbMasterChefCan", [0.099, 0.099, 0.14]),
    ("YcbMediumClamp", [0.087, 0.077, 0.029]),
    ("YcbMustardBottle", [0.099, 0.059, 0.19]),
    ("YcbPear", [0.066, 0.104, 0.066]),
    ("YcbPottedMeatCan", [0.10, 0.088, 0.084]),
    ("YcbPowerDrill", [0.165, 0.124, 0.188]),
    ("YcbScissors", [0.205, 0.088, 0.02]),
    ("YcbStrawberry", [0.041, 0.053, 0.045]),
    ("YcbTennisBall", [0.064, 0.064, 0.064]),
    ("YcbTomatoSoupCan", [0.066, 0.066, 0.10]),
];

#[test]
fn names_and_split_follow_the_homework() {
    let set = ObjectSet::open(&common::assets().join("objects")).unwrap();
    let mut all: Vec<String> = TRAIN_OBJECTS
        .iter()
        .chain(TEST_OBJECTS.iter())
        .map(|s| s.to_string())
        .collect();
    all.sort();
    assert_eq!(set.names, all);
    assert_eq!(
        set.names_in(Split::Train).unwrap(),
        TRAIN_OBJECTS.map(String::from).to_vec()
    );
    let mut test = set.names_in(Split::Test).unwrap();
    test.sort();
    assert_eq!(test, TEST_OBJECTS.map(String::from).to_vec());
}

#[test]
fn sizes_masses_and_frictions() {
    let set = ObjectSet::open(&common::assets().join("objects")).unwrap();
    for (name, size) in SIZES {
        let model = set.load(name).unwrap();
        let got = model_aabb(&model).size();
        for axis in 0..3 {
            assert!(
                (got[axis] - size[axis]).abs() <= 0.003,
                "{name} axis {axis}: {:.4} vs {}",
                got[axis],
                size[axis]
            );
        }
        let mass = model.mass_kg();
        assert!((0.02..=0.4).contains(&mass), "{name}: {mass} kg");
        let link = &model.links[model.root];
        assert_eq!(link.contact.lateral_friction, Some(0.8), "{name} friction");
        assert_eq!(link.contact.restitution, Some(0.0), "{name} restitution");
        assert!(
            !link.collisions.is_empty() && !link.visuals.is_empty(),
            "{name}"
        );
    }
}

#[test]
fn compound_objects_are_compounds() {
    let set = ObjectSet::open(&common::assets().join("objects")).unwrap();
    let parts = |name: &str| set.load(name).unwrap().links[0].collisions.len();
    assert!(parts("YcbHammer") >= 2, "handle + head");
    assert!(parts("YcbPowerDrill") >= 3, "body + handle + battery");
    assert!(parts("YcbMediumClamp") >= 2);
    assert!(parts("YcbScissors") >= 2);
    assert!(parts("YcbBanana") >= 4, "a bent chain");
}
