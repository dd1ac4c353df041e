//! An attempt names the object under its grasp pixel: an object's centre, projected through the
//! camera model, is aimed at that object (unless another lies over it), and bare tote floor at none.

use crate::common;

use pickmap::evaluation::tasks::aimed_object;
use pickmap::geometry::camera::Camera;
use pickmap::geometry::grasp::ImageGrasp;

#[test]
fn the_pixel_over_each_object_names_it() {
    let list = ["YcbTomatoSoupCan", "YcbTennisBall", "YcbFoamBrick"];
    let mut sim = common::sim::sim_with(&list);
    let mut renderer = common::renderer();
    let camera = Camera::homework_top_down();
    let (mut named, mut total) = (0, 0);
    for seed in 0..6 {
        // The three objects in changing spawn orders: a mask id matched to the wrong object would
        // name the wrong one.
        let order: Vec<String> = (0..list.len())
            .map(|i| list[(i + seed) % list.len()].to_string())
            .collect();
        sim.reset(seed as u64, &order).unwrap();
        let obs = renderer.observe(&sim.snapshot(false), &camera).unwrap();
        for o in sim.objects() {
            let pixel = camera.world_to_pixel(&sim.object_position(o)).unwrap();
            let grasp = ImageGrasp::new(pixel.x, pixel.y, 0.0);
            let aimed = aimed_object(&obs, &sim, &grasp);
            total += 1;
            // Another object lying over this one's centre would be named instead; count, don't fail.
            named += (aimed.as_deref() == Some(o.name.as_str())) as usize;
        }
    }
    assert_eq!(total, 18);
    assert!(
        named >= 15,
        "only {named} of {total} centres named their own object"
    );
    // The floor at the image centre of an empty tote is no object.
    sim.reset(0, &[]).unwrap();
    let empty = renderer.observe(&sim.snapshot(false), &camera).unwrap();
    assert_eq!(
        aimed_object(&empty, &sim, &ImageGrasp::new(64.0, 64.0, 0.0)),
        None
    );
}
