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

    pub fn extend(&mut self, other: SceneSnapshot) {
        self.items.extend(other.items);
    }
}
