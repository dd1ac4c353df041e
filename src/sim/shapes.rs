//! Colliders from URDF collision geometry: primitives as primitives, each mesh part as a convex hull.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use rapier3d::prelude::{ColliderBuilder, SharedShape};

use super::convert;
use crate::scene::description::{Link, Shape};

/// Shapes of a link's collision elements, posed in the link frame. Meshes with no usable hull are skipped
/// (and reported by the caller through an empty result).
pub fn link_shapes(link: &Link) -> Vec<(Isometry3<f64>, SharedShape)> {
    let mut out = Vec::new();
    // rapier's cylinders and capsules run along y; URDF's along z.
    let z_from_y = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
    for c in &link.collisions {
        let pose = c.link_from_collision;
        match &c.shape {
            Shape::Box { size_m } => out.push((
                pose,
                SharedShape::cuboid(
                    size_m.x as f32 / 2.0,
                    size_m.y as f32 / 2.0,
                    size_m.z as f32 / 2.0,
                ),
            )),
            Shape::Sphere { radius_m } => out.push((pose, SharedShape::ball(*radius_m as f32))),
            Shape::Cylinder { radius_m, length_m } => out.push((
                pose * Isometry3::from_parts(Default::default(), z_from_y),
                SharedShape::cylinder(*length_m as f32 / 2.0, *radius_m as f32),
            )),
            Shape::Capsule { radius_m, length_m } => out.push((
                pose,
                SharedShape::capsule_z(*length_m as f32 / 2.0, *radius_m as f32),
            )),
            Shape::Mesh { parts, .. } => {
                for part in parts {
                    let points: Vec<_> = part
                        .mesh
                        .positions
                        .iter()
                        .map(|p| rapier3d::math::Vector::new(p[0], p[1], p[2]))
                        .collect();
                    if let Some(hull) = SharedShape::convex_hull(&points) {
                        out.push((pose, hull));
                    } else {
                        tracing::warn!(
                            part = part.mesh.id.0,
                            "collision mesh part has no convex hull; skipped"
                        );
                    }
                }
            }
        }
    }
    out
}

/// Volume of a shape (m^3), from its mass properties at unit density.
pub fn volume(shape: &SharedShape) -> f64 {
    shape.mass_properties(1.0).mass() as f64
}

/// Colliders for `shapes` with a common density that gives the link `mass_kg` in total.
pub fn colliders_with_mass(
    shapes: &[(Isometry3<f64>, SharedShape)],
    mass_kg: f64,
    friction: f64,
    restitution: f64,
) -> Vec<ColliderBuilder> {
    let total: f64 = shapes
        .iter()
        .map(|(_, s)| volume(s))
        .sum::<f64>()
        .max(1e-12);
    let density = (mass_kg / total) as f32;
    shapes
        .iter()
        .map(|(pose, shape)| {
            ColliderBuilder::new(shape.clone())
                .position(convert::pose(pose))
                .density(density)
                .friction(friction as f32)
                .restitution(restitution as f32)
        })
        .collect()
}
