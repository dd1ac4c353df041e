//! An attempt names the object under its grasp pixel: object `k` of the spawn order has mask id
//! `k + 1`, so the name is the spawn order's at the mask's id; an object's centre, projected
//! through the camera model, is mostly its own; bare tote floor names none.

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
        assert_eq!(sim.objects().len(), list.len(), "seed {seed}");
        let obs = renderer.observe(&sim.snapshot(false), &camera).unwrap();
        for o in sim.objects() {
            let pixel = camera.world_to_pixel(&sim.object_position(o)).unwrap();
            let grasp = ImageGrasp::new(pixel.x, pixel.y, 0.0);
            let aimed = aimed_object(&obs, &sim, &grasp);
            // Whatever the rendered mask shows there (this object, one lying over it, or the
            // floor) is what the attempt names, by the spawn order.
            let id = obs
                .mask_at(pixel.x.round() as i64, pixel.y.round() as i64)
                .unwrap();
            let expected = (id != 0).then(|| order[id as usize - 1].clone());
            assert_eq!(aimed, expected, "seed {seed}, centre of {}", o.name);
            total += 1;
            named += (aimed.as_deref() == Some(o.name.as_str())) as usize;
        }
    }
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
