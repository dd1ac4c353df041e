//! Pure pinhole camera model: intrinsics, `world_from_camera`, project / unproject, image grasp <-> world grasp.
//!
//! Conventions (docs/ARCHITECTURE.md, scene and camera facts): pixels follow OpenCV (`x` = column, `y` = row,
//! origin at the top-left pixel, integer coordinates at pixel centres); the
//! camera frame is OpenCV's (x right, y down, z along the optical axis);
//! depth is metric distance along the optical axis.

use nalgebra::{
    Isometry3, Matrix3, Point2, Point3, Rotation3, Translation3, UnitQuaternion, Vector3,
};

use crate::geometry::grasp::{ImageGrasp, WorldGrasp};

/// Side of the homework observation image in pixels.
pub const IMAGE_SIZE: u32 = 128;
/// Field of view of the homework camera, horizontal and vertical, in degrees.
pub const HOMEWORK_FOV_DEG: f64 = 80.0;
/// Height of the homework camera above the world origin (m).
#[allow(clippy::approx_constant)] // the homework states 0.70711 (about 1/sqrt 2), not the exact constant
pub const HOMEWORK_CAMERA_HEIGHT_M: f64 = 0.70711;
/// Where the homework camera looks from, in the world (m).
pub const HOMEWORK_CAMERA_POSITION_M: [f64; 3] = [0.5, 0.0, HOMEWORK_CAMERA_HEIGHT_M];
/// The homework's grasp height rule: `z = max(MIN_GRASP_HEIGHT_M, surface z - GRASP_DEPTH_BELOW_SURFACE_M)`.
pub const MIN_GRASP_HEIGHT_M: f64 = 0.022;
/// See [`MIN_GRASP_HEIGHT_M`].
pub const GRASP_DEPTH_BELOW_SURFACE_M: f64 = 0.05;

/// Pinhole intrinsics in pixels plus the clip range in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Intrinsics {
    pub width_px: u32,
    pub height_px: u32,
    pub fx_px: f64,
    pub fy_px: f64,
    pub cx_px: f64,
    pub cy_px: f64,
    pub near_m: f64,
    pub far_m: f64,
}

impl Intrinsics {
    /// Intrinsics for a symmetric field of view: `f = (size / 2) / tan(fov / 2)`, principal point at `size / 2`.
    pub fn from_fov(
        width_px: u32,
        height_px: u32,
        fov_x_deg: f64,
        fov_y_deg: f64,
        near_m: f64,
        far_m: f64,
    ) -> Self {
        let fx_px = (width_px as f64 / 2.0) / (fov_x_deg.to_radians() / 2.0).tan();
        let fy_px = (height_px as f64 / 2.0) / (fov_y_deg.to_radians() / 2.0).tan();
        Self {
            width_px,
            height_px,
            fx_px,
            fy_px,
            cx_px: width_px as f64 / 2.0,
            cy_px: height_px as f64 / 2.0,
            near_m,
            far_m,
        }
    }

    /// The homework camera: 128 x 128, fov 80 degrees, near 0.01, far 10.
    pub fn homework() -> Self {
        Self::from_fov(
            IMAGE_SIZE,
            IMAGE_SIZE,
            HOMEWORK_FOV_DEG,
            HOMEWORK_FOV_DEG,
            0.01,
            10.0,
        )
    }

    /// The 3x3 matrix `K`.
    pub fn matrix(&self) -> Matrix3<f64> {
        Matrix3::new(
            self.fx_px, 0.0, self.cx_px, 0.0, self.fy_px, self.cy_px, 0.0, 0.0, 1.0,
        )
    }
}

/// A camera: intrinsics and its pose in the world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    pub intrinsics: Intrinsics,
    /// Maps points in the OpenCV camera frame to the world frame.
    pub world_from_camera: Isometry3<f64>,
}

/// A pixel that lies outside the image, or a depth that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CameraError {
    #[error("pixel ({x}, {y}) is outside the {width}x{height} image")]
    PixelOutside {
        x: f64,
        y: f64,
        width: u32,
        height: u32,
    },
    #[error("depth {depth_m} m at pixel ({x}, {y}) is not a finite positive distance")]
    BadDepth { x: f64, y: f64, depth_m: f64 },
    #[error("point ({px}, {py}, {pz}) in the world is behind the camera (depth {depth_m} m)")]
    BehindCamera {
        px: f64,
        py: f64,
        pz: f64,
        depth_m: f64,
    },
}

impl Camera {
    /// The homework's top-down camera above tote 1: image +x is world +y, image +y is world +x, looking down -z.
    pub fn homework_top_down() -> Self {
        let [x, y, z] = HOMEWORK_CAMERA_POSITION_M;
        Self::top_down(Intrinsics::homework(), Point3::new(x, y, z))
    }

    /// A camera at `position` looking straight down with the homework's axes
    /// (x_cam = world +y, y_cam = world +x, z_cam = world -z).
    pub fn top_down(intrinsics: Intrinsics, position: Point3<f64>) -> Self {
        let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
            Vector3::new(0.0, 1.0, 0.0),
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(0.0, 0.0, -1.0),
        ]));
        Self {
            intrinsics,
            world_from_camera: Isometry3::from_parts(
                Translation3::from(position.coords),
                UnitQuaternion::from_rotation_matrix(&rotation),
            ),
        }
    }

    /// A camera at `eye` looking at `target`, with `up_hint` pointing up on screen.
    pub fn look_at(
        intrinsics: Intrinsics,
        eye: Point3<f64>,
        target: Point3<f64>,
        up_hint: Vector3<f64>,
    ) -> Self {
        let z_cam = (target - eye).normalize();
        // OpenCV axes: x right = forward x up, y down = forward x right.
        let mut x_cam = z_cam.cross(&up_hint);
        if x_cam.norm() < 1e-9 {
            x_cam = z_cam.cross(&Vector3::new(1.0, 0.0, 0.0));
        }
        let x_cam = x_cam.normalize();
        let y_cam = z_cam.cross(&x_cam);
        let rotation =
            Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x_cam, y_cam, z_cam]));
        Self {
            intrinsics,
            world_from_camera: Isometry3::from_parts(
                Translation3::from(eye.coords),
                UnitQuaternion::from_rotation_matrix(&rotation),
            ),
        }
    }

    pub fn camera_from_world(&self) -> Isometry3<f64> {
        self.world_from_camera.inverse()
    }

    /// Projects a point in the camera frame to a pixel (sub-pixel) and its depth along the optical axis.
    pub fn project_camera_point(&self, point_in_camera: &Point3<f64>) -> (Point2<f64>, f64) {
        let k = &self.intrinsics;
        let z = point_in_camera.z;
        (
            Point2::new(
                k.fx_px * point_in_camera.x / z + k.cx_px,
                k.fy_px * point_in_camera.y / z + k.cy_px,
            ),
            z,
        )
    }

    /// Projects a world point to a pixel (sub-pixel coordinates) and its depth in metres.
    pub fn project(&self, point_in_world: &Point3<f64>) -> Result<(Point2<f64>, f64), CameraError> {
        let point_in_camera = self.camera_from_world() * point_in_world;
        if point_in_camera.z <= 0.0 {
            return Err(CameraError::BehindCamera {
                px: point_in_world.x,
                py: point_in_world.y,
                pz: point_in_world.z,
                depth_m: point_in_camera.z,
            });
        }
        Ok(self.project_camera_point(&point_in_camera))
    }

    /// The camera-frame point seen at pixel `(x, y)` at `depth_m` along the optical axis.
    pub fn unproject_to_camera(&self, pixel: Point2<f64>, depth_m: f64) -> Point3<f64> {
        let k = &self.intrinsics;
        Point3::new(
            (pixel.x - k.cx_px) / k.fx_px * depth_m,
            (pixel.y - k.cy_px) / k.fy_px * depth_m,
            depth_m,
        )
    }

    /// The world point seen at pixel `(x, y)` (sub-pixel allowed) at `depth_m` along the optical axis.
    pub fn unproject(&self, pixel: Point2<f64>, depth_m: f64) -> Point3<f64> {
        self.world_from_camera * self.unproject_to_camera(pixel, depth_m)
    }

    /// [`Camera::unproject`] with checks: the pixel must lie in the image and the depth must be usable.
    pub fn pixel_to_world(&self, x: f64, y: f64, depth_m: f64) -> Result<Point3<f64>, CameraError> {
        self.check_pixel(x, y)?;
        // The far plane is where nothing was drawn: no surface to grasp there.
        if !depth_m.is_finite() || depth_m <= 0.0 || depth_m >= self.intrinsics.far_m {
            return Err(CameraError::BadDepth { x, y, depth_m });
        }
        Ok(self.unproject(Point2::new(x, y), depth_m))
    }

    /// The pixel (sub-pixel) a world point projects to; errors when it lands outside the image.
    pub fn world_to_pixel(&self, point_in_world: &Point3<f64>) -> Result<Point2<f64>, CameraError> {
        let (pixel, _) = self.project(point_in_world)?;
        self.check_pixel(pixel.x, pixel.y)?;
        Ok(pixel)
    }

    /// A pixel is inside when its centre is within `[-0.5, size - 0.5)` on both axes.
    pub fn check_pixel(&self, x: f64, y: f64) -> Result<(), CameraError> {
        let k = &self.intrinsics;
        let inside = x.is_finite()
            && y.is_finite()
            && x >= -0.5
            && y >= -0.5
            && x < k.width_px as f64 - 0.5
            && y < k.height_px as f64 - 0.5;
        if inside {
            Ok(())
        } else {
            Err(CameraError::PixelOutside {
                x,
                y,
                width: k.width_px,
                height: k.height_px,
            })
        }
    }

    /// Image grasp + the depth image's value at its pixel to a world grasp, as the homework does it:
    /// `p = pixel_to_world(x, y, depth)`, `z = max(0.022, p.z - 0.05)`, and the finger-closing
    /// direction is the image direction `(cos a, sin a)` carried into the world by the camera axes.
    pub fn image_grasp_to_world(
        &self,
        grasp: &ImageGrasp,
        depth_m: f64,
    ) -> Result<WorldGrasp, CameraError> {
        let surface = self.pixel_to_world(grasp.x, grasp.y, depth_m)?;
        let angle = grasp.angle_deg.to_radians();
        let direction_in_camera = Vector3::new(angle.cos(), angle.sin(), 0.0);
        let direction_in_world = self.world_from_camera.rotation * direction_in_camera;
        let yaw_rad = direction_in_world.y.atan2(direction_in_world.x);
        Ok(WorldGrasp {
            position_m: Point3::new(
                surface.x,
                surface.y,
                (surface.z - GRASP_DEPTH_BELOW_SURFACE_M).max(MIN_GRASP_HEIGHT_M),
            ),
            yaw_rad: crate::geometry::grasp::wrap_half_turn(yaw_rad),
        })
    }
}

/// An orbit camera for free views: it circles `target` at `distance_m`, turned by `yaw_rad` about world z
/// (at yaw 0 the eye is on the -x side, looking along +x) and raised by `pitch_rad` above the horizon.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitCamera {
    pub target_m: Point3<f64>,
    pub distance_m: f64,
    pub yaw_rad: f64,
    pub pitch_rad: f64,
    pub fov_y_deg: f64,
}

impl Default for OrbitCamera {
    /// A three-quarter view of the whole workcell.
    fn default() -> Self {
        Self {
            target_m: Point3::new(0.0, 0.0, 0.3),
            distance_m: 2.4,
            yaw_rad: (-60f64).to_radians(),
            pitch_rad: 35f64.to_radians(),
            fov_y_deg: 45.0,
        }
    }
}

impl OrbitCamera {
    pub fn eye(&self) -> Point3<f64> {
        let (sy, cy) = self.yaw_rad.sin_cos();
        let (sp, cp) = self.pitch_rad.sin_cos();
        self.target_m + self.distance_m * Vector3::new(-cy * cp, -sy * cp, sp)
    }

    /// The camera for an image of `width_px` x `height_px`.
    pub fn camera(&self, width_px: u32, height_px: u32) -> Camera {
        let fy = (height_px as f64 / 2.0) / (self.fov_y_deg.to_radians() / 2.0).tan();
        let intrinsics = Intrinsics {
            width_px,
            height_px,
            fx_px: fy,
            fy_px: fy,
            cx_px: width_px as f64 / 2.0,
            cy_px: height_px as f64 / 2.0,
            near_m: 0.02,
            far_m: 20.0,
        };
        Camera::look_at(intrinsics, self.eye(), self.target_m, Vector3::z())
    }

    /// Where the ray through `pixel` of a `size_px` view meets the horizontal plane through the
    /// target (None when it runs parallel to it or away from it).
    pub fn point_on_target_plane(
        &self,
        pixel: Point2<f64>,
        size_px: (u32, u32),
    ) -> Option<Point3<f64>> {
        let camera = self.camera(size_px.0, size_px.1);
        let eye = self.eye();
        let direction = camera.unproject(pixel, 1.0) - eye;
        let s = (self.target_m.z - eye.z) / direction.z;
        (direction.z.abs() > 1e-9 && s > 0.0).then(|| eye + s * direction)
    }

    /// Zooms by `factor` (below 1 comes closer) towards the point on the target plane under `pixel`,
    /// so that point stays under the pointer; `distance_range_m` bounds the distance.
    pub fn zoom_towards(
        &mut self,
        pixel: Point2<f64>,
        size_px: (u32, u32),
        factor: f64,
        distance_range_m: (f64, f64),
    ) {
        let distance = (self.distance_m * factor).clamp(distance_range_m.0, distance_range_m.1);
        if let Some(p) = self.point_on_target_plane(pixel, size_px) {
            // The eye moves along the line to `p` in proportion, so `p` keeps its place in the view.
            let k = 1.0 - distance / self.distance_m;
            self.target_m += k * (p - self.target_m);
        }
        self.distance_m = distance;
    }

    /// Pans so that the point on the target plane under `from_px` ends under `to_px` (the scene
    /// follows the pointer, as when grabbing it).
    pub fn pan_grab(&mut self, from_px: Point2<f64>, to_px: Point2<f64>, size_px: (u32, u32)) {
        if let (Some(a), Some(b)) = (
            self.point_on_target_plane(from_px, size_px),
            self.point_on_target_plane(to_px, size_px),
        ) {
            self.target_m += a - b;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grab_pan_and_zoom_keep_the_point_under_the_pointer() {
        let size = (800, 500);
        let mut orbit = OrbitCamera::default();
        let from = Point2::new(300.0, 320.0);
        let grabbed = orbit.point_on_target_plane(from, size).unwrap();
        let to = Point2::new(420.0, 250.0);
        orbit.pan_grab(from, to, size);
        let (seen, _) = orbit.camera(size.0, size.1).project(&grabbed).unwrap();
        assert!((seen - to).norm() < 1e-6, "{seen:?} against {to:?}");

        let under = orbit.point_on_target_plane(to, size).unwrap();
        let before = orbit.distance_m;
        orbit.zoom_towards(to, size, 0.5, (0.5, 8.0));
        assert!((orbit.distance_m - before * 0.5).abs() < 1e-12);
        let (seen, _) = orbit.camera(size.0, size.1).project(&under).unwrap();
        assert!((seen - to).norm() < 1e-6, "{seen:?} against {to:?}");
        // Bounded: no zoom through the target.
        orbit.zoom_towards(to, size, 1e-6, (0.5, 8.0));
        assert_eq!(orbit.distance_m, 0.5);
    }

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn homework_intrinsics_match_design() {
        let k = Intrinsics::homework();
        assert!(close(k.fx_px, 76.272, 1e-3), "fx = {}", k.fx_px);
        assert!(close(k.fy_px, 76.272, 1e-3));
        assert_eq!((k.cx_px, k.cy_px), (64.0, 64.0));
    }

    #[test]
    #[allow(clippy::approx_constant)] // the camera facts state the check with depth 0.7071
    fn pixel_origin_at_design_depth_is_the_stated_world_point() {
        let cam = Camera::homework_top_down();
        let p = cam.pixel_to_world(0.0, 0.0, 0.7071).unwrap();
        assert!(close(p.x, -0.0933, 1e-4), "{p}");
        assert!(close(p.y, -0.5933, 1e-4), "{p}");
        assert!(close(p.z, 0.0, 1e-4), "{p}");
    }

    #[test]
    fn point_below_camera_projects_to_centre_pixel() {
        let cam = Camera::homework_top_down();
        for z in [0.0, 0.1, 0.3] {
            let px = cam.world_to_pixel(&Point3::new(0.5, 0.0, z)).unwrap();
            assert!(close(px.x, 64.0, 1e-9) && close(px.y, 64.0, 1e-9), "{px}");
        }
    }

    #[test]
    fn image_axes_follow_world_axes() {
        let cam = Camera::homework_top_down();
        let right = cam.world_to_pixel(&Point3::new(0.5, 0.1, 0.0)).unwrap();
        assert!(
            right.x > 64.0 && close(right.y, 64.0, 1e-9),
            "world +y is image +x: {right}"
        );
        let down = cam.world_to_pixel(&Point3::new(0.6, 0.0, 0.0)).unwrap();
        assert!(
            down.y > 64.0 && close(down.x, 64.0, 1e-9),
            "world +x is image +y: {down}"
        );
    }

    #[test]
    fn project_unproject_round_trip() {
        let cam = Camera::homework_top_down();
        for &(x, y, z) in &[
            (0.5, 0.0, 0.0),
            (0.3, -0.2, 0.1),
            (0.7, 0.25, 0.05),
            (0.45, 0.1, 0.3),
        ] {
            let p = Point3::new(x, y, z);
            let (px, depth) = cam.project(&p).unwrap();
            let q = cam.unproject(px, depth);
            assert!((p - q).norm() < 1e-12, "{p} -> {px} @ {depth} -> {q}");
        }
    }

    #[test]
    fn look_at_camera_sees_its_target_at_the_principal_point() {
        let k = Intrinsics::from_fov(320, 240, 60.0, 45.0, 0.01, 10.0);
        let cam = Camera::look_at(
            k,
            Point3::new(1.5, -1.0, 1.2),
            Point3::new(0.0, 0.0, 0.3),
            Vector3::z(),
        );
        let (px, _) = cam.project(&Point3::new(0.0, 0.0, 0.3)).unwrap();
        assert!(close(px.x, 160.0, 1e-9) && close(px.y, 120.0, 1e-9), "{px}");
        // World up must appear up on screen (smaller row).
        let (above, _) = cam.project(&Point3::new(0.0, 0.0, 0.5)).unwrap();
        assert!(above.y < 120.0, "{above}");
    }

    #[test]
    fn pixel_outside_and_bad_depth_are_errors() {
        let cam = Camera::homework_top_down();
        assert!(matches!(
            cam.pixel_to_world(128.0, 3.0, 0.7),
            Err(CameraError::PixelOutside { .. })
        ));
        assert!(matches!(
            cam.pixel_to_world(-1.0, 3.0, 0.7),
            Err(CameraError::PixelOutside { .. })
        ));
        assert!(matches!(
            cam.pixel_to_world(3.0, 3.0, f64::NAN),
            Err(CameraError::BadDepth { .. })
        ));
        assert!(matches!(
            cam.pixel_to_world(3.0, 3.0, 0.0),
            Err(CameraError::BadDepth { .. })
        ));
    }

    #[test]
    fn grasp_angles_map_to_world_closing_axes() {
        let cam = Camera::homework_top_down();
        let depth = 0.6;
        let g0 = cam
            .image_grasp_to_world(&ImageGrasp::new(64.0, 64.0, 0.0), depth)
            .unwrap();
        let d0 = g0.closing_direction();
        assert!(
            close(d0.x, 0.0, 1e-12) && close(d0.y.abs(), 1.0, 1e-12),
            "angle 0 closes along world y: {d0}"
        );
        let g90 = cam
            .image_grasp_to_world(&ImageGrasp::new(64.0, 64.0, 90.0), depth)
            .unwrap();
        let d90 = g90.closing_direction();
        assert!(
            close(d90.x.abs(), 1.0, 1e-12) && close(d90.y, 0.0, 1e-12),
            "angle 90 closes along world x: {d90}"
        );
        // The closing direction is (sin a, cos a, 0) up to the jaw's symmetry.
        for k in 0..8 {
            let a = 22.5 * k as f64;
            let g = cam
                .image_grasp_to_world(&ImageGrasp::new(50.0, 70.0, a), depth)
                .unwrap();
            let d = g.closing_direction();
            let expected = Vector3::new(a.to_radians().sin(), a.to_radians().cos(), 0.0);
            assert!(
                close(d.dot(&expected).abs(), 1.0, 1e-12),
                "a = {a}: {d} vs {expected}"
            );
        }
    }

    #[test]
    fn grasp_angle_and_its_half_turn_are_the_same_grasp() {
        let cam = Camera::homework_top_down();
        for a in [0.0, 22.5, 45.0, 67.5, 90.0, 112.5, 135.0, 157.5] {
            let g = cam
                .image_grasp_to_world(&ImageGrasp::new(40.0, 80.0, a), 0.65)
                .unwrap();
            let h = cam
                .image_grasp_to_world(&ImageGrasp::new(40.0, 80.0, a + 180.0), 0.65)
                .unwrap();
            assert!((g.position_m - h.position_m).norm() < 1e-12);
            let same_axis = g.closing_direction().dot(&h.closing_direction()).abs();
            assert!(
                close(same_axis, 1.0, 1e-12),
                "{a}: {} vs {}",
                g.yaw_rad,
                h.yaw_rad
            );
        }
    }

    #[test]
    fn grasp_height_follows_the_homework_rule() {
        let cam = Camera::homework_top_down();
        // Floor under the centre at depth 0.695 -> surface z 0.0121 -> clamped to 0.022.
        let low = cam
            .image_grasp_to_world(&ImageGrasp::new(64.0, 64.0, 0.0), 0.695)
            .unwrap();
        assert!(close(low.position_m.z, MIN_GRASP_HEIGHT_M, 1e-12));
        // A surface 0.2 m up -> z = 0.15.
        let high = cam
            .image_grasp_to_world(
                &ImageGrasp::new(64.0, 64.0, 0.0),
                HOMEWORK_CAMERA_HEIGHT_M - 0.2,
            )
            .unwrap();
        assert!(
            close(high.position_m.z, 0.15, 1e-9),
            "{}",
            high.position_m.z
        );
    }
}
