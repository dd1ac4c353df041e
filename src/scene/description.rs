//! Plain descriptions of a loaded URDF: links, joints, visual and collision geometry, materials.

use std::path::PathBuf;
use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Unit, Vector3};

use super::mesh::{Aabb, TriMesh};
use super::texture::Texture;

/// Surface appearance: a base colour (linear RGBA in [0, 1]) times an optional diffuse texture.
#[derive(Debug, Clone)]
pub struct Material {
    pub rgba: [f32; 4],
    pub texture: Option<Arc<Texture>>,
}

impl Material {
    pub fn color(rgba: [f32; 4]) -> Self {
        Self {
            rgba,
            texture: None,
        }
    }
}

impl Default for Material {
    fn default() -> Self {
        Self::color([0.7, 0.7, 0.7, 1.0])
    }
}

/// One part of a mesh file (an OBJ object / material group, or a whole STL), already scaled.
#[derive(Debug, Clone)]
pub struct MeshPart {
    pub mesh: Arc<TriMesh>,
    /// The part's own material from the mesh file (OBJ MTL), if it has one.
    pub material: Option<Material>,
}

/// Geometry of a visual or collision element, in the element's frame (metres).
#[derive(Debug, Clone)]
pub enum Shape {
    Box {
        size_m: Vector3<f64>,
    },
    /// Along z, centred.
    Cylinder {
        radius_m: f64,
        length_m: f64,
    },
    Sphere {
        radius_m: f64,
    },
    /// Along z, centred; `length_m` is the cylindrical part, the total is `length + 2 radius`.
    Capsule {
        radius_m: f64,
        length_m: f64,
    },
    Mesh {
        path: PathBuf,
        scale: Vector3<f64>,
        parts: Vec<MeshPart>,
    },
}

impl Shape {
    /// Exact bounds of the shape placed at `pose` (boxes by corners, round shapes analytically, meshes by vertices).
    pub fn aabb_at(&self, pose: &Isometry3<f64>) -> Aabb {
        let mut b = Aabb::empty();
        let centre = Point3::from(pose.translation.vector);
        let axis = pose.rotation * Vector3::z();
        // Half extent along world axis i of a z-aligned round shape: |a_i| h + r * (disc or sphere term).
        let round = |b: &mut Aabb, h: f64, r: f64, capsule: bool| {
            let half = Vector3::from_fn(|i, _| {
                let a = axis[i].abs();
                a * h
                    + if capsule {
                        r
                    } else {
                        r * (1.0 - a * a).max(0.0).sqrt()
                    }
            });
            b.grow(&(centre - half));
            b.grow(&(centre + half));
        };
        match self {
            Shape::Box { size_m } => {
                for i in 0..8 {
                    let corner = Point3::new(
                        if i & 1 == 0 { -0.5 } else { 0.5 } * size_m.x,
                        if i & 2 == 0 { -0.5 } else { 0.5 } * size_m.y,
                        if i & 4 == 0 { -0.5 } else { 0.5 } * size_m.z,
                    );
                    b.grow(&(pose * corner));
                }
            }
            Shape::Cylinder { radius_m, length_m } => {
                round(&mut b, length_m / 2.0, *radius_m, false)
            }
            Shape::Capsule { radius_m, length_m } => round(&mut b, length_m / 2.0, *radius_m, true),
            Shape::Sphere { radius_m } => round(&mut b, 0.0, *radius_m, true),
            Shape::Mesh { parts, .. } => {
                for part in parts {
                    for p in &part.mesh.positions {
                        b.grow(&(pose * Point3::new(p[0] as f64, p[1] as f64, p[2] as f64)));
                    }
                }
            }
        }
        b
    }

    /// Bounds in the element's frame.
    pub fn aabb(&self) -> Aabb {
        let mut b = Aabb::empty();
        let half = |v: Vector3<f64>| {
            let mut b = Aabb::empty();
            b.grow(&Point3::from(-v));
            b.grow(&Point3::from(v));
            b
        };
        match self {
            Shape::Box { size_m } => b = half(size_m / 2.0),
            Shape::Cylinder { radius_m, length_m } => {
                b = half(Vector3::new(*radius_m, *radius_m, length_m / 2.0))
            }
            Shape::Sphere { radius_m } => b = half(Vector3::repeat(*radius_m)),
            Shape::Capsule { radius_m, length_m } => {
                b = half(Vector3::new(
                    *radius_m,
                    *radius_m,
                    length_m / 2.0 + radius_m,
                ))
            }
            Shape::Mesh { parts, .. } => {
                for p in parts {
                    b.merge(&p.mesh.aabb());
                }
            }
        }
        b
    }
}

/// A visual element: what the renderer draws.
#[derive(Debug, Clone)]
pub struct Visual {
    pub link_from_visual: Isometry3<f64>,
    pub shape: Shape,
    /// The URDF `<material>` (colour, texture), if any.
    pub material: Option<Material>,
    /// Tessellated parts with their resolved materials, ready to draw.
    pub render_parts: Vec<MeshPart>,
}

/// A collision element: what the physics uses.
#[derive(Debug, Clone)]
pub struct Collision {
    pub link_from_collision: Isometry3<f64>,
    pub shape: Shape,
}

/// Mass properties of a link.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertial {
    pub link_from_com: Isometry3<f64>,
    pub mass_kg: f64,
    /// ixx, iyy, izz, ixy, ixz, iyz about the centre of mass (kg m^2).
    pub inertia: [f64; 6],
}

/// Contact parameters (PyBullet's `<contact>` extension of URDF).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactParams {
    pub lateral_friction: Option<f64>,
    pub restitution: Option<f64>,
}

#[derive(Debug, Clone)]
pub struct Link {
    pub name: String,
    pub visuals: Vec<Visual>,
    pub collisions: Vec<Collision>,
    pub inertial: Option<Inertial>,
    pub contact: ContactParams,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    Fixed,
    Revolute,
    Continuous,
    Prismatic,
}

/// `joint = multiplier * mimicked + offset`.
#[derive(Debug, Clone, PartialEq)]
pub struct Mimic {
    pub joint: String,
    pub multiplier: f64,
    pub offset: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    pub lower: f64,
    pub upper: f64,
    pub effort: f64,
    pub velocity: f64,
}

#[derive(Debug, Clone)]
pub struct Joint {
    pub name: String,
    pub kind: JointKind,
    pub parent: usize,
    pub child: usize,
    /// Pose of the joint frame in the parent link's frame at joint position 0.
    pub parent_from_joint: Isometry3<f64>,
    /// Axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    pub limits: Option<JointLimits>,
    pub mimic: Option<Mimic>,
}

/// A loaded URDF model: links (index 0 is not necessarily the root; see `root`) and joints.
#[derive(Debug, Clone)]
pub struct Model {
    pub name: String,
    pub source: PathBuf,
    pub links: Vec<Link>,
    pub joints: Vec<Joint>,
    pub root: usize,
}

impl Model {
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }
    /// Total mass of all links (kg).
    pub fn mass_kg(&self) -> f64 {
        self.links
            .iter()
            .filter_map(|l| l.inertial.map(|i| i.mass_kg))
            .sum()
    }
}
