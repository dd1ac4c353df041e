//! Builds the scenes the CLI renders: the workcell plus objects, with mask ids, as one snapshot.

use std::path::Path;

use nalgebra::Isometry3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::scene::chain::{JointPositions, link_poses};
use crate::scene::placement::{PlacementError, place_upright};
use crate::scene::{Model, ObjectSet, SceneError, SceneSnapshot, Workcell};

#[derive(Debug, thiserror::Error)]
pub enum SetupError {
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error(transparent)]
    Placement(#[from] PlacementError),
}

/// Objects standing upright in tote 1 (no physics), with their poses.
pub struct StaticScene {
    pub workcell: Workcell,
    pub objects: Vec<Model>,
    pub world_from_objects: Vec<Isometry3<f64>>,
}

impl StaticScene {
    /// Loads the workcell from `assets` and `names` from `set`, and places them with `seed`.
    pub fn build(
        assets: &Path,
        set: &ObjectSet,
        names: &[String],
        seed: u64,
    ) -> Result<Self, SetupError> {
        let workcell = Workcell::load(assets)?;
        let objects = names
            .iter()
            .map(|n| set.load(n))
            .collect::<Result<Vec<_>, _>>()?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let refs: Vec<&Model> = objects.iter().collect();
        let world_from_objects = place_upright(&refs, &mut rng)?;
        Ok(Self {
            workcell,
            objects,
            world_from_objects,
        })
    }

    /// What the top-down camera sees: ground, totes and objects (object `i` has mask id `i + 1`); no robot.
    pub fn camera_snapshot(&self) -> SceneSnapshot {
        let mut s = self.workcell.environment_snapshot();
        let none = JointPositions::new();
        for (i, (model, pose)) in self
            .objects
            .iter()
            .zip(&self.world_from_objects)
            .enumerate()
        {
            s.add_model(model, &link_poses(model, pose, &none), i as u32 + 1);
        }
        s
    }
}
