//! Pure maths mapping the camera model onto wgpu's clip space (no GPU).

use nalgebra::Matrix4;

use crate::geometry::camera::Intrinsics;

/// Clip from the OpenCV camera frame for wgpu (NDC x right, y up, z in [0, 1]).
/// Pixel `(u, v)` of the camera model is the centre of framebuffer pixel `(u, v)`, i.e. framebuffer
/// coordinate `(u + 0.5, v + 0.5)`, so the rasteriser samples exactly where `Camera::project` points.
pub fn clip_from_camera(k: &Intrinsics) -> Matrix4<f64> {
    let (w, h) = (k.width_px as f64, k.height_px as f64);
    let (n, f) = (k.near_m, k.far_m);
    Matrix4::new(
        2.0 * k.fx_px / w,
        0.0,
        2.0 * (k.cx_px + 0.5) / w - 1.0,
        0.0,
        0.0,
        -2.0 * k.fy_px / h,
        1.0 - 2.0 * (k.cy_px + 0.5) / h,
        0.0,
        0.0,
        0.0,
        f / (f - n),
        -f * n / (f - n),
        0.0,
        0.0,
        1.0,
        0.0,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::camera::Camera;
    use nalgebra::{Point3, Vector4};

    /// Framebuffer coordinate (pixels, origin top-left corner) of a world point through the matrix.
    fn framebuffer(cam: &Camera, p: Point3<f64>) -> (f64, f64, f64) {
        let c = cam.camera_from_world() * p;
        let clip = clip_from_camera(&cam.intrinsics) * Vector4::new(c.x, c.y, c.z, 1.0);
        let ndc = clip.xyz() / clip.w;
        let k = cam.intrinsics;
        (
            (ndc.x + 1.0) / 2.0 * k.width_px as f64,
            (1.0 - ndc.y) / 2.0 * k.height_px as f64,
            ndc.z,
        )
    }

    #[test]
    fn matrix_agrees_with_camera_projection_at_pixel_centres() {
        let cam = Camera::homework_top_down();
        for p in [
            Point3::new(0.5, 0.0, 0.0),
            Point3::new(0.3, -0.2, 0.05),
            Point3::new(0.62, 0.21, 0.2),
        ] {
            let (px, _) = cam.project(&p).unwrap();
            let (fx, fy, _) = framebuffer(&cam, p);
            assert!(
                (fx - (px.x + 0.5)).abs() < 1e-9 && (fy - (px.y + 0.5)).abs() < 1e-9,
                "{p}: {px} vs {fx},{fy}"
            );
        }
    }

    #[test]
    fn near_and_far_map_to_zero_and_one() {
        let cam = Camera::homework_top_down();
        let k = cam.intrinsics;
        let c = cam.world_from_camera;
        let near = c * Point3::new(0.0, 0.0, k.near_m);
        let far = c * Point3::new(0.0, 0.0, k.far_m);
        assert!(framebuffer(&cam, near).2.abs() < 1e-9);
        assert!((framebuffer(&cam, far).2 - 1.0).abs() < 1e-9);
    }
}
