//! Image warps with keypoints: rotations about the image centre and the homework's affine augmentation.
//!
//! Conventions: OpenCV pixels with integer coordinates at pixel centres; an angle is clockwise positive
//! on screen (x right, y down). imageproc warps with the same conventions, so the maths on keypoints
//! here and the pixels imageproc moves agree (pinned by tests).

use image::{ImageBuffer, Pixel};
use imageproc::geometric_transformations::{Interpolation, Projection, warp};

/// An 8-bit image of any channel count (RGB, or RGB plus height) that the warps move.
pub type Image8<P> = ImageBuffer<P, Vec<u8>>;

/// The pixel types the warps take: 8-bit channels.
pub trait WarpPixel: Pixel<Subpixel = u8> + Send + Sync {}
impl<P: Pixel<Subpixel = u8> + Send + Sync> WarpPixel for P {}

/// The point images rotate about: imageproc's centre `(w/2, h/2)`, pixel (64, 64) for 128 x 128.
pub fn rotation_centre(width: u32, height: u32) -> (f64, f64) {
    (width as f64 / 2.0, height as f64 / 2.0)
}

/// A 2-D affine map of pixel coordinates, `p' = A p + t`, kept in f64 for keypoints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Affine2 {
    pub a: [[f64; 2]; 2],
    pub t: [f64; 2],
}

impl Affine2 {
    pub fn identity() -> Self {
        Self {
            a: [[1.0, 0.0], [0.0, 1.0]],
            t: [0.0, 0.0],
        }
    }

    /// Rotation by `angle_deg` clockwise on screen about `centre`.
    pub fn rotation_about(centre: (f64, f64), angle_deg: f64) -> Self {
        let (s, c) = angle_deg.to_radians().sin_cos();
        let a = [[c, -s], [s, c]];
        // p' = c + R (p - c) = R p + (c - R c)
        let t = [
            centre.0 - (a[0][0] * centre.0 + a[0][1] * centre.1),
            centre.1 - (a[1][0] * centre.0 + a[1][1] * centre.1),
        ];
        Self { a, t }
    }

    /// `self` after `first`: `p -> self(first(p))`.
    pub fn after(&self, first: &Affine2) -> Affine2 {
        let m = |i: usize, j: usize| self.a[i][0] * first.a[0][j] + self.a[i][1] * first.a[1][j];
        Affine2 {
            a: [[m(0, 0), m(0, 1)], [m(1, 0), m(1, 1)]],
            t: [
                self.a[0][0] * first.t[0] + self.a[0][1] * first.t[1] + self.t[0],
                self.a[1][0] * first.t[0] + self.a[1][1] * first.t[1] + self.t[1],
            ],
        }
    }

    pub fn translation(tx: f64, ty: f64) -> Self {
        Self {
            a: [[1.0, 0.0], [0.0, 1.0]],
            t: [tx, ty],
        }
    }

    pub fn apply(&self, p: (f64, f64)) -> (f64, f64) {
        (
            self.a[0][0] * p.0 + self.a[0][1] * p.1 + self.t[0],
            self.a[1][0] * p.0 + self.a[1][1] * p.1 + self.t[1],
        )
    }

    fn projection(&self) -> Projection {
        Projection::from_matrix([
            self.a[0][0] as f32,
            self.a[0][1] as f32,
            self.t[0] as f32,
            self.a[1][0] as f32,
            self.a[1][1] as f32,
            self.t[1] as f32,
            0.0,
            0.0,
            1.0,
        ])
        .expect("rotations and translations are invertible")
    }

    /// Warps `image` so that the content at `p` moves to `self.apply(p)`; bilinear, 0 outside (black,
    /// and for a height channel the floor).
    pub fn warp<P: WarpPixel>(&self, image: &Image8<P>) -> Image8<P> {
        let zero = *P::from_slice(&[0u8; 4][..P::CHANNEL_COUNT as usize]);
        warp(
            image,
            self.projection(),
            Interpolation::Bilinear,
            imageproc::geometric_transformations::Border::Constant(zero),
        )
    }
}

/// The image rotated by `angle_deg` clockwise on screen about its centre (bilinear, black corners).
pub fn rotate_image<P: WarpPixel>(image: &Image8<P>, angle_deg: f64) -> Image8<P> {
    let (w, h) = image.dimensions();
    Affine2::rotation_about(rotation_centre(w, h), angle_deg).warp(image)
}

/// Where pixel `p` lands when the image is rotated by `angle_deg` clockwise about its centre.
pub fn rotate_point(p: (f64, f64), angle_deg: f64, width: u32, height: u32) -> (f64, f64) {
    Affine2::rotation_about(rotation_centre(width, height), angle_deg).apply(p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{Rgb, RgbImage};

    /// Brightness-weighted centroid of an image.
    fn centroid(img: &RgbImage) -> (f64, f64) {
        let (mut sx, mut sy, mut s) = (0.0, 0.0, 0.0);
        for (x, y, p) in img.enumerate_pixels() {
            let v = p[0] as f64;
            sx += v * x as f64;
            sy += v * y as f64;
            s += v;
        }
        (sx / s, sy / s)
    }

    fn dot(x: u32, y: u32) -> RgbImage {
        let mut img = RgbImage::new(128, 128);
        for dy in 0..3 {
            for dx in 0..3 {
                img.put_pixel(x + dx - 1, y + dy - 1, Rgb([255, 255, 255]));
            }
        }
        img
    }

    #[test]
    fn image_and_keypoint_rotations_agree_and_turn_clockwise() {
        for angle in [22.5, 90.0, -45.0, 157.5] {
            let moved = centroid(&rotate_image(&dot(100, 64), angle));
            let predicted = rotate_point((100.0, 64.0), angle, 128, 128);
            assert!(
                (moved.0 - predicted.0).abs() < 0.5 && (moved.1 - predicted.1).abs() < 0.5,
                "{angle}: {moved:?} vs {predicted:?}"
            );
        }
        // Clockwise on screen: a point right of the centre moves down for +90.
        let p = rotate_point((100.0, 64.0), 90.0, 128, 128);
        assert!(
            (p.0 - 64.0).abs() < 1e-9 && (p.1 - 100.0).abs() < 1e-9,
            "{p:?}"
        );
    }

    #[test]
    fn rotating_a_keypoint_there_and_back_returns_it() {
        for k in 0..8 {
            let a = 22.5 * k as f64;
            let p = (37.3, 90.1);
            let q = rotate_point(rotate_point(p, -a, 128, 128), a, 128, 128);
            assert!((p.0 - q.0).abs() < 0.5 && (p.1 - q.1).abs() < 0.5);
            assert!((p.0 - q.0).abs() < 1e-9 && (p.1 - q.1).abs() < 1e-9);
        }
    }

    #[test]
    fn composed_affine_moves_pixels_where_it_moves_keypoints() {
        let m =
            Affine2::translation(12.0, -20.0).after(&Affine2::rotation_about((64.0, 64.0), 11.25));
        let moved = centroid(&m.warp(&dot(80, 50)));
        let predicted = m.apply((80.0, 50.0));
        assert!(
            (moved.0 - predicted.0).abs() < 0.5 && (moved.1 - predicted.1).abs() < 0.5,
            "{moved:?} vs {predicted:?}"
        );
    }
}
