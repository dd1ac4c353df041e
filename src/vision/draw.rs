//! Drawing a grasp on an image the way the saved visualisations show it: a line between the two
//! finger points and three dots (both fingers and the centre), so the closing direction and the
//! finger width are visible.

use image::{Rgb, RgbImage};
use imageproc::drawing::{draw_filled_circle_mut, draw_line_segment_mut};

use crate::geometry::grasp::ImageGrasp;

/// Half-distance between the drawn finger points (px), the homework's `w`.
pub const DRAWN_FINGER_HALF_WIDTH_PX: f64 = 10.0;

/// Draws `grasp` onto `image` in `color` (clipped at the borders).
pub fn draw_grasp(image: &mut RgbImage, grasp: &ImageGrasp, color: [u8; 3]) {
    let [a, b] = grasp.finger_points(DRAWN_FINGER_HALF_WIDTH_PX);
    let c = Rgb(color);
    draw_line_segment_mut(image, (a.0 as f32, a.1 as f32), (b.0 as f32, b.1 as f32), c);
    for (p, r) in [(a, 2), (b, 2), ((grasp.x, grasp.y), 1)] {
        draw_filled_circle_mut(image, (p.0.round() as i32, p.1.round() as i32), r, c);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fingers_lie_along_the_angle() {
        let mut img = RgbImage::new(64, 64);
        draw_grasp(
            &mut img,
            &ImageGrasp::new(32.0, 32.0, 90.0),
            [255, 255, 255],
        );
        // 90 degrees: the fingers are 10 px above and below the centre (OpenCV, y down).
        assert_eq!(img.get_pixel(32, 22).0, [255, 255, 255]);
        assert_eq!(img.get_pixel(32, 42).0, [255, 255, 255]);
        assert_eq!(img.get_pixel(42, 32).0, [0, 0, 0]);
    }

    #[test]
    fn a_grasp_off_the_image_is_clipped_not_a_panic() {
        let mut img = RgbImage::new(16, 16);
        draw_grasp(&mut img, &ImageGrasp::new(-30.0, 200.0, 45.0), [0, 255, 0]);
    }
}
