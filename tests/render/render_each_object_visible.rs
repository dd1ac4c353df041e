//! Each of the 15 objects, standing alone in tote 1, shows in the mask with a colour distinct from the tote.

use crate::common;

use pickmap::geometry::camera::Camera;
use pickmap::scene::ObjectSet;
use pickmap::scene::setup::StaticScene;

#[test]
fn every_object_has_a_mask_and_its_own_colour() {
    let set = ObjectSet::open(&common::assets().join("objects")).unwrap();
    assert_eq!(set.names.len(), 15);
    let mut renderer = common::renderer();
    let camera = Camera::homework_top_down();
    let empty = renderer
        .observe(&common::workcell().environment_snapshot(), &camera)
        .unwrap();
    let tote_rgb = empty.rgb_at(64, 64).unwrap().map(f64::from);
    for (i, name) in set.names.iter().enumerate() {
        let scene = StaticScene::build(
            &common::assets(),
            &set,
            std::slice::from_ref(name),
            i as u64,
        )
        .unwrap();
        let obs = renderer.observe(&scene.camera_snapshot(), &camera).unwrap();
        let pixels: Vec<usize> = (0..obs.mask.len()).filter(|&p| obs.mask[p] == 1).collect();
        assert!(
            pixels.len() >= 10,
            "{name}: only {} mask pixels",
            pixels.len()
        );
        let mut mean = [0.0f64; 3];
        for &p in &pixels {
            for (c, m) in mean.iter_mut().enumerate() {
                *m += obs.rgb[p * 3 + c] as f64 / pixels.len() as f64;
            }
        }
        let distance = (0..3)
            .map(|c| (mean[c] - tote_rgb[c]).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(
            distance > 40.0,
            "{name}: mean colour {mean:?} too close to the tote's {tote_rgb:?} ({distance:.1})"
        );
    }
}
