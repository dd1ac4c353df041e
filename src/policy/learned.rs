//! A trained network as a policy, with the rules a bin picker needs on top of the argmax: failure
//! suppression over the last attempts, no retry of a failed grasp on an unchanged scene and a
//! discount around every failure of the bin and over its surface (where enabled), each pick moved
//! onto the middle of its surface, and passing over picks on nothing, picks the arm cannot make and
//! picks whose gripper would land on something.

use std::path::{Path, PathBuf};

use super::exploration::Exploration;
use super::failure_memory::FailureMemory;
use super::surface_centring::{centred_on_surface, lands_on_an_object, surface_under};
use super::{Choice, Explanation, Policy, PolicyError, PolicyView};
use crate::geometry::grasp::ImageGrasp;
use crate::learning::model::Net;
use crate::learning::model::input::{Frame, ModelInput};
use crate::learning::model::predict::{predict_action, predict_affordance};
use crate::sim::task::Task;

/// At most this many unreachable picks are passed over in one attempt (then the last one is tried).
pub const MAX_SKIPPED_PICKS: usize = 16;
/// With the clearance check, at most this many picks whose fingers or palm would come down on
/// something the depth image shows are passed over; when all of them are, the picks are taken
/// again with the reach check alone.
pub const MAX_BLOCKED_PICKS: usize = 64;
/// How much of the heat maps' value the failure discount takes away at a failed grasp's pixel, in
/// every rotation (chosen on the 30 validation bins: 0.5, 0.8 and 0.95 with spreads of 4 to 10 px).
pub const FAILURE_DISCOUNT: f32 = 0.8;
/// Spread of the failure discount (px): the homework suppression's.
pub const FAILURE_DISCOUNT_SIGMA_PX: f64 = crate::learning::model::predict::SUPPRESSION_SIGMA_PX;

/// What the heat maps keep over the surface under a failed grasp of the bin, per failure (one value
/// tried on the 30 validation bins: all four training seeds left fewer, by 0.07 to 0.63).
pub const FAILED_SURFACE_FACTOR: f32 = 0.3;
/// How far from a failed grasp its surface is discounted (m): an object's top, not a pile's.
pub const FAILED_SURFACE_REACH_M: f64 = 0.08;

/// A network of either kind.
pub struct LearnedPolicy {
    net: Net,
    name: String,
    /// Failure suppression: the last K attempts of the bin are suppressed in the affordance maps.
    n_past_actions: usize,
    /// Failed grasps of the bin, suppressed while the scene around them is unchanged (None: the
    /// homework's plain argmax).
    memory: Option<FailureMemory>,
    /// Pass over picks whose descending gripper would land on something the depth image shows
    /// ([`crate::policy::oracle_planner::clear_of_gripper`], depth only).
    check_clearance: bool,
    /// Scale the heat maps down around every failed attempt of the bin and over the surface under
    /// it, in every rotation ([`FAILURE_DISCOUNT`], [`FAILED_SURFACE_FACTOR`]), so the objects not
    /// yet failed on come first.
    discount_failures: bool,
    /// Move each pick onto the middle of the surface it lands on ([`centred_on_surface`], depth only).
    centre_on_surface: bool,
    /// Pass over picks whose pixel shows nothing to hold: the bare tote floor, or anything outside
    /// tote 1's walls ([`lands_on_an_object`], depth only).
    require_object: bool,
    /// Self-supervised collection: grasps drawn from the heat maps instead of their argmax.
    exploration: Option<Exploration>,
    checkpoint: Option<PathBuf>,
}

impl LearnedPolicy {
    /// `name` is what reports call it (e.g. `affordance_improved`); `checkpoint` where `net` came from.
    pub fn new(
        net: Net,
        name: impl Into<String>,
        n_past_actions: usize,
        checkpoint: Option<PathBuf>,
    ) -> Self {
        Self {
            net,
            name: name.into(),
            n_past_actions,
            memory: None,
            check_clearance: false,
            discount_failures: false,
            centre_on_surface: false,
            require_object: false,
            exploration: None,
            checkpoint,
        }
    }

    /// Never retries a failed grasp while the scene around it is unchanged ([`FailureMemory`]).
    pub fn with_failure_memory(mut self) -> Self {
        self.memory = Some(FailureMemory::default());
        self
    }

    /// The rules a network gets as a bin-picking policy: the homework's `affordance` keeps its plain
    /// argmax; every other network also gets the failure memory, the failure discount and the
    /// clearance check.
    pub fn with_bin_picking_rules(self) -> Self {
        match self.name == crate::learning::model::ModelKind::Affordance.name() {
            true => self,
            false => self
                .with_failure_memory()
                .with_failure_discount()
                .with_clearance_check()
                .with_surface_centring()
                .with_object_required(),
        }
    }

    /// Passes over picks whose pixel shows nothing to hold ([`lands_on_an_object`]): once a
    /// network rates the objects left below its background (after failures on them, or on a pile
    /// it never saw), its argmax lands on the bare floor or the image's corners outside the tote,
    /// and the jaw closes on nothing, attempt after attempt, while objects remain.
    pub fn with_object_required(mut self) -> Self {
        self.require_object = true;
        self
    }

    /// Moves each pick onto the middle of the surface under it before the clearance check, as a bin
    /// picker refines a grasp on its point cloud: a heat map's peak on a box's edge has the pads
    /// pinch a corner, which slips in the lift ([`centred_on_surface`], depth only).
    pub fn with_surface_centring(mut self) -> Self {
        self.centre_on_surface = true;
        self
    }

    /// Scales the heat maps down around every failed attempt of the bin, in all 8 rotations, and over
    /// the whole surface under it in the current depth image ([`FAILED_SURFACE_FACTOR`]): without it
    /// a network that fails on an object it cannot lift (a can wider than the jaw) turns to the next
    /// rotation or the next pixel of the same object, attempt after attempt. The maps are scaled, not
    /// shifted, so a failed object still comes before nothing; with [`Self::with_object_required`]
    /// the picks never sink to the bare floor.
    pub fn with_failure_discount(mut self) -> Self {
        self.discount_failures = true;
        self
    }

    /// Passes over picks whose open fingers or palm would come down on something the depth image
    /// shows (a neighbour, a wall, the target's own top under a pad), as a bin picker checks its
    /// point cloud: the same depth-only test the oracle uses, no ground truth.
    pub fn with_clearance_check(mut self) -> Self {
        self.check_clearance = true;
        self
    }

    /// Draws each grasp from the heat maps at `temperature` ([`Exploration`]; 0: the argmax), with a
    /// stream restarted from every bin's seed.
    pub fn with_exploration(mut self, temperature: f32) -> Self {
        self.exploration = (temperature > 0.0).then(|| Exploration::new(temperature, 0));
        self
    }

    /// Where the network's weights came from, if from a file.
    pub fn checkpoint(&self) -> Option<&Path> {
        self.checkpoint.as_deref()
    }
}

impl Policy for LearnedPolicy {
    fn name(&self) -> &str {
        &self.name
    }

    fn begin_bin(&mut self, seed: u64) {
        if let Some(exploration) = &mut self.exploration {
            exploration.begin_bin(seed);
        }
    }

    fn choose(&mut self, view: &PolicyView) -> Result<Option<Choice>, PolicyError> {
        let rgb = view.observation.rgb_image();
        // Only a network that sees height needs the height image.
        let height_mm = (self.net.input() == ModelInput::RgbHeight)
            .then(|| view.observation.height_image(view.camera));
        let frame = Frame {
            rgb: &rgb,
            height_mm: height_mm.as_ref(),
        };
        let failed = |source| PolicyError::Model {
            policy: self.name.clone(),
            source,
        };
        let choice = match &self.net {
            Net::Affordance(model) => {
                let mut past = view.recent_grasps(self.n_past_actions);
                if let Some(memory) = &mut self.memory {
                    past.extend(memory.suppressed(view.history, view.observation));
                }
                let mut maps = predict_affordance(model, frame, &past).map_err(failed)?;
                if self.discount_failures {
                    // The maps shown are then the discounted ones.
                    let failures: Vec<ImageGrasp> = (view.history.iter())
                        .filter(|r| !r.success)
                        .map(|r| r.image_grasp)
                        .collect();
                    maps.discount_around(&failures, FAILURE_DISCOUNT, FAILURE_DISCOUNT_SIGMA_PX);
                    maps.scale_by_image(&failed_surfaces_factor(view, &failures));
                    maps.pick(&past);
                }
                if let Some(exploration) = &mut self.exploration {
                    // The maps shown are then the perturbed ones the draw took its argmax of.
                    exploration.perturb(&mut maps.heatmaps);
                    maps.pick(&past);
                }
                // Like any bin picker, pass over picks the arm cannot reach (or whose pixel has no
                // depth), taking the next best: otherwise a static scene repeats the same dead pick.
                let plan = |g: &ImageGrasp| {
                    (view.observation.world_grasp(view.camera, g).ok())
                        .and_then(|w| Task::grasp(view.sim, &w).ok())
                };
                // The pick moved onto the middle of its surface, unless that is a grasp already
                // tried (then the heat map's own pick, which the suppression has passed over).
                let centre_on_surface = self.centre_on_surface;
                let require_object = self.require_object;
                let on_object = |g: &ImageGrasp| {
                    !require_object || lands_on_an_object(view.observation, view.camera, g)
                };
                let executed = |g: &ImageGrasp| {
                    let gripper = &view.sim.workcell().gripper_geometry;
                    (centre_on_surface)
                        .then(|| centred_on_surface(view.observation, view.camera, g, gripper))
                        .flatten()
                        .filter(|c| !past.iter().any(|p| same_grasp(p, c)))
                        .unwrap_or(*g)
                };
                let mut planned = None;
                let mut chosen = maps.grasp;
                let mut rejected = Vec::new();
                if self.check_clearance {
                    rejected = maps.pick_executable(&past, MAX_BLOCKED_PICKS, |g| {
                        chosen = executed(g);
                        planned = (on_object(&chosen) && clear_in_depth(view, &chosen))
                            .then(|| plan(&chosen))
                            .flatten();
                        planned.is_some()
                    });
                }
                let cleared_depth = self.check_clearance.then_some(planned.is_some());
                if planned.is_none() {
                    if self.check_clearance {
                        tracing::debug!(
                            blocked = rejected.len(),
                            "no pick clears the depth image: taking the best the arm can make"
                        );
                        maps.pick(&past); // back to the argmax the blocked picks were passed over from
                    }
                    rejected = maps.pick_executable(&past, MAX_SKIPPED_PICKS, |g| {
                        chosen = executed(g);
                        planned = on_object(&chosen).then(|| plan(&chosen)).flatten();
                        planned.is_some()
                    });
                }
                if !rejected.is_empty() {
                    tracing::debug!(?rejected, "passed over picks the arm cannot make");
                }
                if let Some(memory) = &mut self.memory {
                    memory.chose(chosen, view.history, view.observation);
                }
                Choice {
                    grasp: chosen,
                    score: Some(maps.affordance),
                    target_mask: None,
                    skipped_picks: rejected.len(),
                    cleared_depth,
                    explanation: Explanation::Heatmaps(Box::new(maps)),
                    planned,
                }
            }
            Net::ActionRegression(model) => Choice {
                grasp: predict_action(model, &rgb).map_err(failed)?,
                score: None,
                target_mask: None,
                skipped_picks: 0,
                cleared_depth: None,
                explanation: Explanation::Grasp,
                planned: None,
            },
        };
        Ok(Some(choice))
    }
}

/// An image-frame factor map: [`FAILED_SURFACE_FACTOR`] over the surface under each failed grasp
/// in the current depth image, compounding where failures share a surface.
fn failed_surfaces_factor(view: &PolicyView, failures: &[ImageGrasp]) -> Vec<f32> {
    let obs = view.observation;
    let mut factor = vec![1.0f32; (obs.width * obs.height) as usize];
    for g in failures {
        let pixel = (g.x.round() as i64, g.y.round() as i64);
        for (x, y) in surface_under(obs, view.camera, pixel, FAILED_SURFACE_REACH_M) {
            factor[(y * obs.width as i64 + x) as usize] *= FAILED_SURFACE_FACTOR;
        }
    }
    factor
}

/// Whether two grasps are the same pick: the same pixel (within half a pixel) and rotation.
fn same_grasp(a: &ImageGrasp, b: &ImageGrasp) -> bool {
    (a.x - b.x).hypot(a.y - b.y) <= 0.5 && a.nearest_bin() == b.nearest_bin()
}

/// Whether the gripper coming down on `grasp` clears what the depth image shows.
fn clear_in_depth(view: &PolicyView, grasp: &ImageGrasp) -> bool {
    let (x, y) = (grasp.x.round() as i64, grasp.y.round() as i64);
    view.observation.depth_at(x, y).is_ok_and(|depth_m| {
        crate::policy::oracle_planner::clear_of_gripper(
            view.observation,
            view.camera,
            (grasp.x, grasp.y),
            grasp.angle_deg,
            depth_m as f64,
            &view.sim.workcell().gripper_geometry,
        )
    })
}
