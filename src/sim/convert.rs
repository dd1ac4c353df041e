//! The one place where nalgebra (the project's math) meets rapier's glam types.

use nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};
use rapier3d::math::{Pose, Rotation, Vector};

pub fn vector(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x as f32, v.y as f32, v.z as f32)
}

pub fn point(p: &Point3<f64>) -> Vector {
    Vector::new(p.x as f32, p.y as f32, p.z as f32)
}

pub fn to_vector3(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x as f64, v.y as f64, v.z as f64)
}

pub fn to_point3(v: Vector) -> Point3<f64> {
    Point3::new(v.x as f64, v.y as f64, v.z as f64)
}

pub fn rotation(q: &UnitQuaternion<f64>) -> Rotation {
    let c = q.coords; // (i, j, k, w)
    Rotation::from_xyzw(c.x as f32, c.y as f32, c.z as f32, c.w as f32).normalize()
}

pub fn pose(iso: &Isometry3<f64>) -> Pose {
    Pose::from_parts(vector(&iso.translation.vector), rotation(&iso.rotation))
}

pub fn to_isometry(p: &Pose) -> Isometry3<f64> {
    let q = p.rotation;
    Isometry3::from_parts(
        Translation3::from(to_vector3(p.translation)),
        UnitQuaternion::from_quaternion(Quaternion::new(
            q.w as f64, q.x as f64, q.y as f64, q.z as f64,
        )),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pose_round_trip() {
        let iso = Isometry3::from_parts(
            Translation3::new(0.5, -0.2, 0.3),
            UnitQuaternion::from_euler_angles(0.3, -1.1, 2.0),
        );
        let back = to_isometry(&pose(&iso));
        assert!((back.translation.vector - iso.translation.vector).norm() < 1e-6);
        assert!(back.rotation.angle_to(&iso.rotation) < 1e-6);
        // A point moves the same way through both.
        let p = Point3::new(0.1, 0.2, -0.3);
        let a = iso * p;
        let b = to_point3(pose(&iso).transform_point(point(&p)));
        assert!((a - b).norm() < 1e-6);
    }
}
