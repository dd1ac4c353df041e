//! A heat map of one rotation drawn over the camera image: the map, which lives in the frame of its
//! rotated image, is turned back into the camera's frame and alpha-blended in viridis.

use image::{GrayImage, Luma, RgbImage};

use super::colormap::viridis;
use super::warp::rotate_image;

/// The heat map `values` (`width x height`, in the frame of the image rotated by `-angle_deg`, as the
/// model sees rotation bins) turned back into the camera's frame: the value at each camera pixel
/// (quantised to 255 levels of `top`), or None where the rotated image did not reach (its corners).
pub fn heatmap_in_camera_frame(
    values: &[f32],
    width: u32,
    height: u32,
    angle_deg: f64,
    top: f32,
) -> Vec<Option<f32>> {
    let top = top.max(f32::EPSILON);
    // Levels 1..=255 hold the map; 0 marks, after the rotation back, what it did not cover.
    let levels = GrayImage::from_fn(width, height, |x, y| {
        let v = values.get((y * width + x) as usize).copied().unwrap_or(0.0);
        let t = if v.is_finite() {
            (v / top).clamp(0.0, 1.0)
        } else {
            0.0
        };
        Luma([1 + (t * 254.0).round() as u8])
    });
    rotate_image(&levels, angle_deg)
        .pixels()
        .map(|p| (p[0] > 0).then(|| (p[0] - 1) as f32 / 254.0 * top))
        .collect()
}

/// `in_camera` (from [`heatmap_in_camera_frame`], one entry per pixel of `camera`) over `camera`:
/// each pixel blends viridis(t), t = value / `top`, with the camera's colour at `alpha` x (0.25 +
/// 0.75 t), so where the model sees no grasp the camera image stays readable and its peaks stand
/// out. Pixels the map does not cover keep the camera's colour.
pub fn heatmap_over_camera(
    camera: &RgbImage,
    in_camera: &[Option<f32>],
    top: f32,
    alpha: f32,
) -> RgbImage {
    let (w, h) = camera.dimensions();
    let top = top.max(f32::EPSILON);
    let alpha = alpha.clamp(0.0, 1.0);
    RgbImage::from_fn(w, h, |x, y| {
        let c = camera.get_pixel(x, y).0;
        let Some(v) = in_camera.get((y * w + x) as usize).copied().flatten() else {
            return image::Rgb(c);
        };
        let t = (v / top).clamp(0.0, 1.0);
        let m = viridis(t as f64);
        let a = alpha * (0.25 + 0.75 * t);
        image::Rgb(std::array::from_fn(|i| {
            (a * m[i] as f32 + (1.0 - a) * c[i] as f32).round() as u8
        }))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::grasp::bin_angle_deg;
    use crate::vision::warp::rotate_point;

    /// A map with one bright pixel in the frame of rotation bin 2 (45 degrees) comes back to the
    /// camera pixel that rotate_point gives for the inverse rotation.
    #[test]
    fn a_peak_in_a_rotated_frame_lands_where_the_rotation_sends_it() {
        let (w, h) = (128u32, 128u32);
        let angle = bin_angle_deg(2);
        let mut values = vec![0.0f32; (w * h) as usize];
        let (px, py) = (90u32, 40u32);
        values[(py * w + px) as usize] = 0.8;
        let back = heatmap_in_camera_frame(&values, w, h, angle, 0.8);
        let (bx, by) = (0..(w * h) as usize)
            .max_by(|&a, &b| back[a].unwrap_or(0.0).total_cmp(&back[b].unwrap_or(0.0)))
            .map(|i| ((i as u32 % w) as f64, (i as u32 / w) as f64))
            .unwrap();
        // The image was rotated by -angle for the model; back is +angle.
        let (ex, ey) = rotate_point((px as f64, py as f64), angle, w, h);
        assert!(
            (bx - ex).abs() <= 1.0 && (by - ey).abs() <= 1.0,
            "peak at ({bx}, {by}), expected ({ex:.1}, {ey:.1})"
        );
        // The corners of a 45-degree turn were outside the rotated image.
        assert!(back[0].is_none());
    }

    #[test]
    fn blending_keeps_the_camera_where_alpha_is_zero_and_outside_the_map() {
        let camera = RgbImage::from_pixel(16, 16, image::Rgb([200, 10, 10]));
        let over = |values: &[f32], angle: f64, alpha: f32| {
            heatmap_over_camera(
                &camera,
                &heatmap_in_camera_frame(values, 16, 16, angle, 1.0),
                1.0,
                alpha,
            )
        };
        let values = vec![1.0f32; 256];
        let none = over(&values, 0.0, 0.0);
        assert_eq!(none, camera);
        let full = over(&values, 0.0, 1.0);
        assert_eq!(full.get_pixel(8, 8).0, viridis(1.0));
        // A value of 0 tints the camera image by a quarter only.
        let low = over(&[0.0; 256], 0.0, 1.0);
        let dark = viridis(0.0);
        let expected = (0.25 * dark[0] as f32 + 0.75 * 200.0).round() as u8;
        assert_eq!(low.get_pixel(8, 8).0[0], expected);
        // At 45 degrees a corner pixel is not covered and stays the camera's.
        let turned = over(&values, 45.0, 1.0);
        assert_eq!(turned.get_pixel(0, 0).0, [200, 10, 10]);
    }
}
