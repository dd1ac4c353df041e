//! The oracle as a bin-emptying policy: observe, pick with [`oracle::next_pick`], grasp, and place on
//! success; failed grasps and failed places (an object jammed between the open fingers) count against
//! that object, so the next attempt tries another candidate or another object.

use crate::camera::Camera;
use crate::grasp::ImageGrasp;
use crate::observation::{GraspPixelError, Observation};
use crate::oracle;
use crate::render::{RenderError, Renderer};
use crate::sim::Sim;
use crate::sim::task::{GraspOutcome, PlaceOutcome};

#[derive(Debug, thiserror::Error)]
pub enum PickError {
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error(transparent)]
    GraspPixel(#[from] GraspPixelError),
}

/// What one attempt did.
#[derive(Debug, Clone, PartialEq)]
pub enum PickAttempt {
    /// No object in view has a candidate left.
    NoPick,
    Tried {
        mask_id: u32,
        /// The image grasp tried, on the observation the attempt returned.
        image_grasp: ImageGrasp,
        grasp: GraspOutcome,
        place: Option<PlaceOutcome>,
    },
}

/// Failure counts per mask id across attempts on one scene.
pub struct OraclePicker {
    failures: Vec<usize>,
}

impl OraclePicker {
    /// A fresh policy for a scene of `objects` objects.
    pub fn new(objects: usize) -> Self {
        Self {
            failures: vec![0; objects + 1],
        }
    }

    /// One attempt: grasp the oracle's next pick and, if it is held, place it into tote 2.
    pub fn attempt(
        &mut self,
        sim: &mut Sim,
        renderer: &mut Renderer,
        camera: &Camera,
    ) -> Result<PickAttempt, PickError> {
        self.attempt_observed(sim, renderer, camera)
            .map(|(_, attempt)| attempt)
    }

    /// [`Self::attempt`], also handing back the observation the pick was chosen on.
    pub fn attempt_observed(
        &mut self,
        sim: &mut Sim,
        renderer: &mut Renderer,
        camera: &Camera,
    ) -> Result<(Observation, PickAttempt), PickError> {
        let obs = renderer.observe(&sim.snapshot(false), camera)?;
        let Some((mask_id, candidate)) = oracle::next_pick(&obs, camera, &self.failures) else {
            for o in sim.objects() {
                let pixels = obs.mask.iter().filter(|&&m| m == o.mask_id).count();
                let n = oracle::candidates_with(&obs, camera, o.mask_id, false).len();
                tracing::debug!(object = %o.name, pixels, candidates_without_clearance = n, "no pick left");
            }
            return Ok((obs, PickAttempt::NoPick));
        };
        let world = obs.world_grasp(camera, &candidate.grasp)?;
        let grasp = sim.execute_grasp(&world);
        let place = grasp.success.then(|| sim.execute_place());
        if !place.as_ref().is_some_and(|p| p.in_tote_2)
            && let Some(slot) = self.failures.get_mut(mask_id as usize)
        {
            *slot += 1;
        }
        if let Some(p) = place.as_ref().filter(|p| !p.in_tote_2)
            && let Some(o) = sim
                .objects()
                .iter()
                .find(|o| Some(&o.name) == p.object.as_ref())
        {
            tracing::warn!(object = %o.name, at = ?sim.object_position(o).coords.as_slice(), "placed object did not land in tote 2");
        }
        Ok((
            obs,
            PickAttempt::Tried {
                mask_id,
                image_grasp: candidate.grasp,
                grasp,
                place,
            },
        ))
    }
}
