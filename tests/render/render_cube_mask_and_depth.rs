//! A 5 cm cube on the floor shows in the mask where `Camera::project` says, at the depth of its top face.

use crate::common;

use nalgebra::{Isometry3, Point3};
use pickmap::geometry::camera::{Camera, HOMEWORK_CAMERA_HEIGHT_M};
use pickmap::scene::workcell::TOTE_FLOOR_TOP_M;

#[test]
fn cube_mask_centroid_and_top_depth() {
    let workcell = common::workcell();
    let mut snapshot = workcell.environment_snapshot();
    let side = 0.05;
    let centre = Point3::new(0.55, 0.10, TOTE_FLOOR_TOP_M + side / 2.0);
    snapshot.items.push(common::box_item(
        [side as f32; 3],
        Isometry3::translation(centre.x, centre.y, centre.z),
        [0.9, 0.2, 0.2, 1.0],
        7,
    ));
    let camera = Camera::homework_top_down();
    let obs = common::renderer().observe(&snapshot, &camera).unwrap();

    let (mut n, mut sx, mut sy) = (0usize, 0.0, 0.0);
    for y in 0..128 {
        for x in 0..128 {
            if obs.mask_at(x, y).unwrap() == 7 {
                n += 1;
                sx += x as f64;
                sy += y as f64;
            }
        }
    }
    assert!(n > 20, "cube covers {n} pixels");
    let (cx, cy) = (sx / n as f64, sy / n as f64);
    let predicted = camera.world_to_pixel(&centre).unwrap();
    assert!(
        (cx - predicted.x).abs() <= 1.0 && (cy - predicted.y).abs() <= 1.0,
        "centroid ({cx}, {cy}) vs {predicted}"
    );
    // About 9 mm a pixel at the floor, so a 5 cm cube is about 6 pixels across (plus its sides in perspective).
    assert!((30..=70).contains(&n), "{n} pixels");

    let top = Point3::new(centre.x, centre.y, TOTE_FLOOR_TOP_M + side);
    let top_pixel = camera.world_to_pixel(&top).unwrap();
    let depth = obs
        .depth_at(top_pixel.x.round() as i64, top_pixel.y.round() as i64)
        .unwrap() as f64;
    let expected = HOMEWORK_CAMERA_HEIGHT_M - top.z;
    assert!(
        (depth - expected).abs() < 0.002,
        "depth {depth} vs top face {expected}"
    );
    // And the pixel it came from unprojects back onto the top face.
    let back = camera
        .pixel_to_world(top_pixel.x.round(), top_pixel.y.round(), depth)
        .unwrap();
    assert!(
        (back.z - top.z).abs() < 0.002
            && (back.x - top.x).abs() < 0.01
            && (back.y - top.y).abs() < 0.01,
        "{back}"
    );
}
