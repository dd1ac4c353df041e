//! An external object set in the homework layout (textured OBJ visual, two-part collision OBJ,
//! `<robot name="model.urdf">`) loads, is named by its folder, spawns in the sim and renders with its
//! texture colour.

use crate::common;

use common::fixture;
use pickmap::geometry::camera::Camera;
use pickmap::render::shading::{AMBIENT, DIFFUSE};
use pickmap::scene::ObjectSet;
use pickmap::scene::description::Shape;
use pickmap::scene::setup::StaticScene;

#[test]
fn fixture_loads_with_texture_and_two_collision_parts() {
    let dir = common::temp_dir("fixture");
    fixture::write_homework_object(dir.path());
    let set = ObjectSet::open(dir.path()).unwrap();
    assert_eq!(set.names, vec!["Fixture".to_string()]);
    let model = set.load("Fixture").unwrap();
    assert_eq!(
        model.name, "Fixture",
        "named by its folder, not its URDF robot"
    );
    let link = &model.links[model.root];
    assert_eq!(link.contact.lateral_friction, Some(0.9));
    let Shape::Mesh { parts, .. } = &link.collisions[0].shape else {
        panic!("collision is a mesh")
    };
    assert_eq!(parts.len(), 2, "two convex parts");
    for part in parts {
        let size = part.mesh.aabb().size();
        assert!(
            (size.z - fixture::HALF_M[2]).abs() < 1e-6,
            "each part is half the height: {size}"
        );
    }
    let visual = &link.visuals[0];
    let material = visual.render_parts[0].material.as_ref().unwrap();
    let texture = material.texture.as_ref().expect("map_Kd texture loaded");
    assert_eq!((texture.width, texture.height), (4, 4));
    assert_eq!(&texture.rgba[..3], &fixture::TEXTURE_RGB);
}

#[test]
fn fixture_renders_with_its_texture_colour() {
    let dir = common::temp_dir("fixture-render");
    fixture::write_homework_object(dir.path());
    let set = ObjectSet::open(dir.path()).unwrap();
    let scene = StaticScene::build(&common::assets(), &set, &["Fixture".to_string()], 3).unwrap();
    let camera = Camera::homework_top_down();
    let obs = common::renderer()
        .observe(&scene.camera_snapshot(), &camera)
        .unwrap();
    let top = scene.world_from_objects[0] * nalgebra::Point3::new(0.0, 0.0, fixture::HALF_M[2]);
    let px = camera.world_to_pixel(&top).unwrap();
    let (x, y) = (px.x.round() as i64, px.y.round() as i64);
    assert_eq!(obs.mask_at(x, y).unwrap(), 1);
    // Top face: normal +z, lit by ambient + diffuse * (n . l) with l = normalize(0.4, -0.3, 1).
    let light = AMBIENT as f64 + DIFFUSE as f64 * (1.0 / (0.4f64 * 0.4 + 0.3 * 0.3 + 1.0).sqrt());
    let rgb = obs.rgb_at(x, y).unwrap();
    for c in 0..3 {
        let expected = fixture::TEXTURE_RGB[c] as f64 * light;
        assert!(
            (rgb[c] as f64 - expected).abs() <= 3.0,
            "channel {c}: {} vs {expected:.1} ({rgb:?})",
            rgb[c]
        );
    }
}

#[test]
fn fixture_named_by_its_folder_spawns_in_the_sim() {
    let dir = common::temp_dir("fixture-sim");
    fixture::write_homework_object(dir.path());
    let set = ObjectSet::open(dir.path()).unwrap();
    let model = set.load("Fixture").unwrap();
    let mut sim = pickmap::sim::Sim::new(common::workcell(), vec![model]).unwrap();
    let report = sim.reset(3, &["Fixture".to_string()]).unwrap();
    assert!(report.out_of_tote.is_empty(), "{report:?}");
    assert_eq!(sim.counts().in_tote_1, 1);
}
