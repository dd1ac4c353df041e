//! Scene snapshots: plain data the renderer draws (mesh, world pose, material, mask id) with no physics handles.

use std::sync::Arc;

use nalgebra::Isometry3;

use super::description::{Material, Model};
use super::mesh::TriMesh;

/// Mask id of everything that is not an object (ground, totes, robot).
pub const BACKGROUND_MASK_ID: u32 = 0;

/// One thing to draw.
#[derive(Debug, Clone)]
pub struct DrawItem {
    pub mesh: Arc<TriMesh>,
    pub world_from_mesh: Isometry3<f64>,
    pub material: Material,
    /// Written to the instance mask: object index + 1, or [`BACKGROUND_MASK_ID`].
    pub mask_id: u32,
}

/// Everything visible at one instant.
#[derive(Debug, Clone, Default)]
pub struct SceneSnapshot {
    pub items: Vec<DrawItem>,
}

impl SceneSnapshot {
    /// Adds every visual of `model` given each link's world pose (indexed like `model.links`).
    pub fn add_model(&mut self, model: &Model, world_from_links: &[Isometry3<f64>], mask_id: u32) {
        for (link, world_from_link) in model.links.iter().zip(world_from_links) {
            for visual in &link.visuals {
                let world_from_visual = world_from_link * visual.link_from_visual;
                for part in &visual.render_parts {
                    self.items.push(DrawItem {
                        mesh: part.mesh.clone(),
                        world_from_mesh: world_from_visual,
                        material: part.material.clone().unwrap_or_default(),
                        mask_id,
                    });
                }
            }
        }
    }

    /// Whether `other` draws the same meshes at the same poses with the same mask ids (materials
    /// belong to the meshes' parts): a view of it need not be rendered again.
    pub fn same_poses_as(&self, other: &SceneSnapshot) -> bool {
        self.items.len() == other.items.len()
            && self.items.iter().zip(&other.items).all(|(a, b)| {
                Arc::ptr_eq(&a.mesh, &b.mesh)
                    && a.world_from_mesh == b.world_from_mesh
                    && a.mask_id == b.mask_id
            })
    }

    pub fn extend(&mut self, other: SceneSnapshot) {
        self.items.extend(other.items);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::mesh::TriMesh;
    use nalgebra::{Translation3, UnitQuaternion};

    fn one(mesh: &Arc<TriMesh>, x: f64) -> SceneSnapshot {
        SceneSnapshot {
            items: vec![DrawItem {
                mesh: mesh.clone(),
                world_from_mesh: Isometry3::from_parts(
                    Translation3::new(x, 0.0, 0.0),
                    UnitQuaternion::identity(),
                ),
                material: Material::default(),
                mask_id: 1,
            }],
        }
    }

    #[test]
    fn same_poses_means_same_meshes_poses_and_ids() {
        let cube = TriMesh::cuboid([0.1, 0.1, 0.1]);
        let other_cube = TriMesh::cuboid([0.1, 0.1, 0.1]);
        assert!(one(&cube, 0.5).same_poses_as(&one(&cube, 0.5)));
        assert!(!one(&cube, 0.5).same_poses_as(&one(&cube, 0.5 + 1e-9)));
        assert!(!one(&cube, 0.5).same_poses_as(&one(&other_cube, 0.5)));
        assert!(!one(&cube, 0.5).same_poses_as(&SceneSnapshot::default()));
        let mut relabelled = one(&cube, 0.5);
        relabelled.items[0].mask_id = 2;
        assert!(!one(&cube, 0.5).same_poses_as(&relabelled));
    }
}
