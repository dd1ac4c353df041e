//! Grasp values: an image grasp `(x, y, angle_deg)` in OpenCV pixels and a world grasp (position, yaw).

use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

/// Number of rotation bins of the affordance model.
pub const ROTATION_BINS: usize = 8;
/// Width of one rotation bin in degrees.
pub const BIN_DEG: f64 = 180.0 / ROTATION_BINS as f64;

/// A grasp on the camera image. Fingers sit at `(x, y) ± w (cos a, sin a)` in pixels; the angle is
/// clockwise positive on screen (OpenCV), in degrees. `a` and `a + 180` are the same grasp.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ImageGrasp {
    pub x: f64,
    pub y: f64,
    pub angle_deg: f64,
}

impl ImageGrasp {
    pub fn new(x: f64, y: f64, angle_deg: f64) -> Self {
        Self { x, y, angle_deg }
    }

    /// The two finger points at half-width `w_px`.
    pub fn finger_points(&self, w_px: f64) -> [(f64, f64); 2] {
        let a = self.angle_deg.to_radians();
        let (dx, dy) = (w_px * a.cos(), w_px * a.sin());
        [(self.x - dx, self.y - dy), (self.x + dx, self.y + dy)]
    }

    /// Index of the nearest rotation bin `k` (bin angles `22.5 k`, k = 0..7), using the jaw's symmetry.
    pub fn nearest_bin(&self) -> usize {
        nearest_bin(self.angle_deg)
    }
}

/// Nearest bin of `angle_deg` modulo 180 degrees.
pub fn nearest_bin(angle_deg: f64) -> usize {
    let a = angle_deg.rem_euclid(180.0);
    ((a / BIN_DEG).round() as usize) % ROTATION_BINS
}

/// Angle of bin `k` in degrees.
pub fn bin_angle_deg(k: usize) -> f64 {
    BIN_DEG * k as f64
}

impl std::str::FromStr for ImageGrasp {
    type Err = String;

    /// `x,y,angle_deg` (OpenCV pixels, clockwise degrees), each finite.
    fn from_str(s: &str) -> Result<Self, String> {
        let v: Vec<f64> = s
            .split(',')
            .map(|p| {
                p.trim()
                    .parse::<f64>()
                    .map_err(|_| format!("'{p}' is not a number"))
            })
            .collect::<Result<_, _>>()?;
        let [x, y, a] = v[..] else {
            return Err(format!("expected X,Y,ANGLE, got '{s}'"));
        };
        if !(x.is_finite() && y.is_finite() && a.is_finite()) {
            return Err(format!("grasp '{s}' is not finite"));
        }
        Ok(Self::new(x, y, a))
    }
}

/// A grasp in the world: the point between the pads at closing time and the yaw of the finger-closing axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WorldGrasp {
    pub position_m: Point3<f64>,
    /// Angle of the finger-closing axis from world +x towards +y, in (-pi/2, pi/2].
    pub yaw_rad: f64,
}

impl WorldGrasp {
    /// Unit vector along which the fingers close (one of its two signs).
    pub fn closing_direction(&self) -> Vector3<f64> {
        Vector3::new(self.yaw_rad.cos(), self.yaw_rad.sin(), 0.0)
    }
}

/// Wraps an axis angle into (-pi/2, pi/2]: a parallel jaw is symmetric under a half turn.
pub fn wrap_half_turn(angle_rad: f64) -> f64 {
    use std::f64::consts::PI;
    let mut a = angle_rad.rem_euclid(PI); // [0, pi)
    if a > PI / 2.0 + 1e-12 {
        a -= PI;
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins_round_to_nearest_and_wrap() {
        assert_eq!(nearest_bin(0.0), 0);
        assert_eq!(nearest_bin(11.0), 0);
        assert_eq!(nearest_bin(12.0), 1);
        assert_eq!(nearest_bin(45.0), 2);
        assert_eq!(nearest_bin(170.0), 0);
        assert_eq!(nearest_bin(157.5), 7);
        assert_eq!(nearest_bin(-22.5), 7);
        assert_eq!(nearest_bin(202.5), 1);
        assert_eq!(bin_angle_deg(3), 67.5);
    }

    #[test]
    fn finger_points_are_symmetric_about_the_centre() {
        let g = ImageGrasp::new(10.0, 20.0, 90.0);
        let [a, b] = g.finger_points(10.0);
        assert!(
            (a.0 - 10.0).abs() < 1e-12 && (a.1 - 10.0).abs() < 1e-12,
            "{a:?}"
        );
        assert!(
            (b.0 - 10.0).abs() < 1e-12 && (b.1 - 30.0).abs() < 1e-12,
            "{b:?}"
        );
    }

    #[test]
    fn half_turn_wrap_range() {
        use std::f64::consts::PI;
        assert!((wrap_half_turn(PI) - 0.0).abs() < 1e-12);
        assert!((wrap_half_turn(-PI / 4.0) + PI / 4.0).abs() < 1e-12);
        assert!((wrap_half_turn(3.0 * PI / 4.0) + PI / 4.0).abs() < 1e-12);
        assert!((wrap_half_turn(PI / 2.0) - PI / 2.0).abs() < 1e-12);
    }
}
