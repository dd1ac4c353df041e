//! Every item of a snapshot moved into the world frame as one vertex and index array, shared by both renderers.

use nalgebra::{Point3, Vector3};

use crate::scene::snapshot::SceneSnapshot;
use crate::scene::texture::TextureId;

/// A vertex already in the world frame, with its item's material and mask id.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct Vertex {
    pub position_world: [f32; 3],
    pub normal_world: [f32; 3],
    pub uv: [f32; 2],
    pub color: [f32; 4],
    /// Mask id, and 1 when the texture applies.
    pub ids: [u32; 2],
}

/// Every item of a snapshot in one vertex and index array, grouped into one range per texture.
#[derive(Default)]
pub(crate) struct Batch {
    pub vertices: Vec<Vertex>,
    pub indices: Vec<u32>,
    pub ranges: Vec<DrawRange>,
}

/// Consecutive indices drawn with one texture (or none) and one culling mode.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DrawRange {
    pub cull_back_faces: bool,
    pub texture: Option<TextureId>,
    pub indices: std::ops::Range<u32>,
}

impl Batch {
    /// Transforms every item into the world on the CPU: a software adapter pays dearly per draw call,
    /// far less per vertex.
    pub fn build(&mut self, snapshot: &SceneSnapshot) {
        self.vertices.clear();
        self.indices.clear();
        self.ranges.clear();
        let mut order: Vec<usize> = (0..snapshot.items.len()).collect();
        let key = |i: usize| {
            let item = &snapshot.items[i];
            (
                item.mesh.outward_winding,
                item.material.texture.as_ref().map(|t| t.id),
            )
        };
        order.sort_by_key(|&i| key(i));
        for i in order {
            let item = &snapshot.items[i];
            let (cull_back_faces, texture) = key(i);
            let start = self.indices.len() as u32;
            let base = self.vertices.len() as u32;
            let pose = item.world_from_mesh;
            let mesh = &item.mesh;
            let ids = [item.mask_id, texture.is_some() as u32];
            for ((p, n), uv) in mesh.positions.iter().zip(&mesh.normals).zip(&mesh.uvs) {
                let p = pose * Point3::new(p[0] as f64, p[1] as f64, p[2] as f64);
                let n = pose.rotation * Vector3::new(n[0] as f64, n[1] as f64, n[2] as f64);
                self.vertices.push(Vertex {
                    position_world: [p.x as f32, p.y as f32, p.z as f32],
                    normal_world: [n.x as f32, n.y as f32, n.z as f32],
                    uv: *uv,
                    color: item.material.rgba,
                    ids,
                });
            }
            self.indices.extend(mesh.indices.iter().map(|&k| k + base));
            let end = self.indices.len() as u32;
            match self.ranges.last_mut() {
                Some(r) if r.texture == texture && r.cull_back_faces == cull_back_faces => {
                    r.indices.end = end
                }
                _ => self.ranges.push(DrawRange {
                    cull_back_faces,
                    texture,
                    indices: start..end,
                }),
            }
        }
    }
}
