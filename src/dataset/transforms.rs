//! Training transforms of the homework: keypoint-consistent augmentation, the affordance transform
//! (rotate to the label's bin, Gaussian target) and the action-regression target.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use crate::geometry::camera::IMAGE_SIZE;
use crate::geometry::grasp::{ImageGrasp, bin_angle_deg, nearest_bin};
use crate::vision::gaussian::gaussian_map;
use crate::vision::warp::{
    Affine2, Image8, WarpPixel, rotate_image, rotate_point, rotation_centre,
};

/// Probability that a training sample is augmented.
pub const AUGMENT_PROBABILITY: f64 = 0.7;
/// Largest translation, as a fraction of the image size.
pub const MAX_TRANSLATION_FRACTION: f64 = 0.2;
/// Largest rotation (degrees).
pub const MAX_ROTATION_DEG: f64 = 11.25;
/// Half-distance between the finger points used to carry the angle through a warp (px).
pub const FINGER_HALF_WIDTH_PX: f64 = 10.0;
/// Spread of the affordance target (px).
pub const TARGET_SIGMA_PX: f64 = 1.0;
/// Radius of the disc around a failed grasp's centre where its bin is taught 0 (px): the pixels
/// whose grasps would put the jaw within about a finger's width of the failed one.
pub const FAILURE_RADIUS_PX: f64 = 3.0;

/// The homework augmentation: with p = 0.7 a random affine (translation up to ±20 %, rotation up to
/// ±11.25 degrees about the centre) moves the image and the two finger points; the grasp centre and
/// angle are recomputed from where the points land. Otherwise the sample is returned unchanged.
pub fn augment<P: WarpPixel>(
    image: &Image8<P>,
    grasp: &ImageGrasp,
    rng: &mut ChaCha8Rng,
) -> (Image8<P>, ImageGrasp) {
    if !rng.random_bool(AUGMENT_PROBABILITY) {
        return (image.clone(), *grasp);
    }
    let max_t = MAX_TRANSLATION_FRACTION * IMAGE_SIZE as f64;
    let tx = rng.random_range(-max_t..=max_t);
    let ty = rng.random_range(-max_t..=max_t);
    let angle = rng.random_range(-MAX_ROTATION_DEG..=MAX_ROTATION_DEG);
    let (w, h) = image.dimensions();
    let map =
        Affine2::translation(tx, ty).after(&Affine2::rotation_about(rotation_centre(w, h), angle));
    (map.warp(image), warp_grasp(&map, grasp))
}

/// A grasp carried through an affine map by its two finger points.
pub fn warp_grasp(map: &Affine2, grasp: &ImageGrasp) -> ImageGrasp {
    let [a, b] = grasp.finger_points(FINGER_HALF_WIDTH_PX);
    let (a, b) = (map.apply(a), map.apply(b));
    let centre = ((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0);
    let angle = (b.1 - a.1).atan2(b.0 - a.0).to_degrees().rem_euclid(180.0);
    ImageGrasp::new(centre.0, centre.1, angle)
}

/// One affordance training example: the image rotated by minus the label's nearest bin angle (so its
/// grasp is horizontal), and the target heat map with a Gaussian at the rotated grasp centre.
pub struct AffordanceExample<P: WarpPixel> {
    pub input: Image8<P>,
    /// Row-major, same size as `input`, peak 1 (all 0 for a failed grasp).
    pub target: Vec<f32>,
    /// Per-pixel loss weights: None for a label (every pixel counts, the homework loss); for a failed
    /// grasp 1 on a disc of [`FAILURE_RADIUS_PX`] around its centre and 0 elsewhere, since a failure
    /// says nothing about the rest of the image.
    pub weight: Option<Vec<f32>>,
    pub bin: usize,
    pub rotated_centre: (f64, f64),
}

pub fn affordance_example<P: WarpPixel>(
    image: &Image8<P>,
    grasp: &ImageGrasp,
) -> AffordanceExample<P> {
    let bin = nearest_bin(grasp.angle_deg);
    let angle = -bin_angle_deg(bin);
    let (w, h) = image.dimensions();
    let rotated_centre = rotate_point((grasp.x, grasp.y), angle, w, h);
    AffordanceExample {
        input: rotate_image(image, angle),
        target: gaussian_map(w, h, rotated_centre, TARGET_SIGMA_PX),
        weight: None,
        bin,
        rotated_centre,
    }
}

/// The example of a grasp that was tried and failed: rotated like a label, target 0 and weight 1 on
/// a disc around the rotated centre, weight 0 elsewhere.
pub fn failed_affordance_example<P: WarpPixel>(
    image: &Image8<P>,
    grasp: &ImageGrasp,
) -> AffordanceExample<P> {
    let mut ex = affordance_example(image, grasp);
    let (w, h) = image.dimensions();
    let (cx, cy) = ex.rotated_centre;
    let r2 = FAILURE_RADIUS_PX * FAILURE_RADIUS_PX;
    ex.weight = Some(
        (0..h)
            .flat_map(|y| (0..w).map(move |x| (x as f64, y as f64)))
            .map(|(x, y)| f32::from((x - cx).powi(2) + (y - cy).powi(2) <= r2))
            .collect(),
    );
    ex.target.fill(0.0);
    ex
}

/// Action-regression target: `(x / 128, y / 128, (a mod 180) / 180)`.
pub fn regression_target(grasp: &ImageGrasp) -> [f32; 3] {
    let size = IMAGE_SIZE as f64;
    [
        (grasp.x / size) as f32,
        (grasp.y / size) as f32,
        (grasp.angle_deg.rem_euclid(180.0) / 180.0) as f32,
    ]
}

/// The grasp a regression output stands for (inverse of [`regression_target`]).
pub fn recover_action(output: [f32; 3]) -> ImageGrasp {
    let size = IMAGE_SIZE as f64;
    ImageGrasp::new(
        output[0] as f64 * size,
        output[1] as f64 * size,
        output[2] as f64 * 180.0,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::RgbImage;
    use rand::SeedableRng;

    /// An image with two bright dots at the finger points of `g`.
    fn fingers_image(g: &ImageGrasp) -> RgbImage {
        let mut img = RgbImage::new(128, 128);
        for (x, y) in g.finger_points(FINGER_HALF_WIDTH_PX) {
            for dy in -1i64..=1 {
                for dx in -1i64..=1 {
                    let (px, py) = (x.round() as i64 + dx, y.round() as i64 + dy);
                    if (0..128).contains(&px) && (0..128).contains(&py) {
                        img.put_pixel(px as u32, py as u32, image::Rgb([255, 255, 255]));
                    }
                }
            }
        }
        img
    }

    /// Centroids of the bright blobs left and right of the grasp centre.
    fn blob_centroids(img: &RgbImage, g: &ImageGrasp) -> [(f64, f64); 2] {
        let (s, c) = g.angle_deg.to_radians().sin_cos();
        let mut acc = [(0.0, 0.0, 0.0); 2];
        for (x, y, p) in img.enumerate_pixels() {
            let v = p[0] as f64;
            if v < 10.0 {
                continue;
            }
            let side = ((x as f64 - g.x) * c + (y as f64 - g.y) * s > 0.0) as usize;
            acc[side].0 += v * x as f64;
            acc[side].1 += v * y as f64;
            acc[side].2 += v;
        }
        acc.map(|(sx, sy, s)| (sx / s, sy / s))
    }

    #[test]
    fn augmented_grasp_agrees_with_where_the_finger_points_land() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let g = ImageGrasp::new(60.0, 70.0, 30.0);
        let img = fingers_image(&g);
        let mut warped = 0;
        for _ in 0..20 {
            let (out, moved) = augment(&img, &g, &mut rng);
            if moved == g {
                continue;
            }
            warped += 1;
            let [a, b] = blob_centroids(&out, &moved);
            let centre = ((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0);
            assert!(
                (centre.0 - moved.x).abs() < 1.0 && (centre.1 - moved.y).abs() < 1.0,
                "{centre:?} vs {moved:?}"
            );
            let angle = (b.1 - a.1).atan2(b.0 - a.0).to_degrees().rem_euclid(180.0);
            let diff = ((angle - moved.angle_deg + 90.0).rem_euclid(180.0) - 90.0).abs();
            assert!(diff < 3.0, "{angle} vs {}", moved.angle_deg);
            assert!((moved.angle_deg - g.angle_deg).abs() <= MAX_ROTATION_DEG + 1e-9);
        }
        assert!(warped >= 8, "p = 0.7 warps most samples: {warped}/20");
    }

    #[test]
    fn affordance_target_peaks_at_the_rotated_centre_and_makes_the_grasp_horizontal() {
        let g = ImageGrasp::new(90.0, 40.0, 47.0); // nearest bin 2 = 45 degrees
        let ex = affordance_example(&fingers_image(&g), &g);
        assert_eq!(ex.bin, 2);
        let argmax = (0..ex.target.len())
            .max_by(|&a, &b| ex.target[a].total_cmp(&ex.target[b]))
            .unwrap();
        let (px, py) = ((argmax % 128) as f64, (argmax / 128) as f64);
        assert!((px - ex.rotated_centre.0).abs() <= 0.5 && (py - ex.rotated_centre.1).abs() <= 0.5);
        // The finger dots now sit left and right of the centre (angle 47 - 45 = 2 degrees).
        let horizontal = ImageGrasp::new(ex.rotated_centre.0, ex.rotated_centre.1, 0.0);
        let [a, b] = blob_centroids(&ex.input, &horizontal);
        assert!((a.1 - b.1).abs() < 1.5, "{a:?} {b:?}");
        // Rotating the centre back by the bin angle returns the label.
        let back = rotate_point(ex.rotated_centre, bin_angle_deg(ex.bin), 128, 128);
        assert!((back.0 - g.x).abs() < 0.5 && (back.1 - g.y).abs() < 0.5);
    }

    #[test]
    fn failed_example_teaches_zero_on_a_disc_only() {
        let g = ImageGrasp::new(40.0, 64.0, 5.0); // bin 0: no rotation, the disc stays put
        let ex = failed_affordance_example(&fingers_image(&g), &g);
        assert_eq!(ex.bin, 0);
        assert!(ex.target.iter().all(|&t| t == 0.0));
        let w = ex.weight.unwrap();
        // Pixels within 3 px of (40, 64): 29 (the integer points of a radius-3 disc).
        assert_eq!(w.iter().filter(|&&v| v == 1.0).count(), 29);
        assert_eq!(w[64 * 128 + 40], 1.0);
        assert_eq!(w[64 * 128 + 43], 1.0);
        assert_eq!(w[64 * 128 + 44], 0.0);
        assert_eq!(w[62 * 128 + 42], 1.0); // 2^2 + 2^2 = 8 <= 9
        assert_eq!(w[61 * 128 + 42], 0.0); // 2^2 + 3^2 = 13
        assert!(affordance_example(&fingers_image(&g), &g).weight.is_none());
    }

    #[test]
    fn regression_target_round_trips_modulo_half_turn() {
        let g = ImageGrasp::new(32.0, 100.0, 202.5);
        let t = regression_target(&g);
        assert_eq!(t, [0.25, 100.0 / 128.0, 0.125]);
        let r = recover_action(t);
        assert!(
            (r.x - 32.0).abs() < 1e-4
                && (r.y - 100.0).abs() < 1e-4
                && (r.angle_deg - 22.5).abs() < 1e-4
        );
    }
}
