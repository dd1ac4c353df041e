//! One attempt (observe, let the policy choose, grasp, place on success, record) and one bin (drop
//! the objects with the bin's seed, attempt until tote 1 is empty or the budget is spent): every loop
//! that picks (eval, collect, labeling, the clutter benchmark, the desktop app) runs these.

use std::path::Path;
use std::time::Instant;

use serde::Serialize;

use crate::geometry::camera::Camera;
use crate::geometry::grasp::{ImageGrasp, WorldGrasp};
use crate::geometry::observation::Observation;
use crate::policy::{Choice, Policy, PolicyError, PolicyView};
use crate::render::{RenderError, Renderer};
use crate::sim::outcome::FailureReason;
use crate::sim::{Sim, SimError};
use crate::util::fs::save_png_atomic;

/// One attempt, as reports record it.
#[derive(Debug, Clone, Serialize)]
pub struct AttemptRecord {
    pub index: usize,
    /// The object the scene was made for (single-object scenes) or none (bins).
    pub target_object: Option<String>,
    pub scene_seed: u64,
    pub image_grasp: ImageGrasp,
    pub world_grasp: Option<WorldGrasp>,
    pub affordance: Option<f32>,
    pub success: bool,
    /// The object aimed at: the policy's target when it names one (the oracle), else the object under
    /// the grasp's pixel in the camera's mask (none: background or tote).
    pub aimed_at: Option<String>,
    /// The camera mask id of [`Self::aimed_at`].
    pub aimed_mask: Option<u32>,
    /// The object lifted to home (successes only).
    pub object: Option<String>,
    /// Why the attempt failed (failures only).
    pub failure_reason: Option<FailureReason>,
    /// Whether the held object landed in tote 2 (attempts that place only).
    pub placed_in_tote_2: Option<bool>,
    /// Better-scored picks the policy passed over first because the arm could not make them.
    pub skipped_picks: usize,
    /// The learned policies' clearance check ([`crate::policy::Choice::cleared_depth`]).
    pub cleared_depth: Option<bool>,
    /// The visualisation's file name (empty when none was written).
    pub visualisation: String,
    pub timings: AttemptTimings,
}

#[derive(Debug, Clone, Default, Serialize)]
pub struct AttemptTimings {
    pub predict_s: f64,
    pub grasp_s: f64,
    pub place_s: f64,
}

impl AttemptRecord {
    /// The object this attempt counts for: the scene's object (single-object scenes); in a bin, the
    /// object lifted on a success and the object aimed at on a failure.
    pub fn counted_object(&self) -> Option<&str> {
        (self.target_object.as_deref())
            .or(self.object.as_deref().filter(|_| self.success))
            .or(self.aimed_at.as_deref())
    }

    /// A successful lift that was placed and did not arrive in tote 2 counts as a lift, not a move.
    pub fn arrived_in_tote_2(&self) -> bool {
        self.success && self.placed_in_tote_2 == Some(true)
    }

    /// One line: index, object, image grasp, outcome and reason.
    pub fn summary_line(&self) -> String {
        format!(
            "{:2} {:<18} ({:5.1}, {:5.1}, {:5.1} deg) {}{}{}",
            self.index,
            self.counted_object().unwrap_or("-"),
            self.image_grasp.x,
            self.image_grasp.y,
            self.image_grasp.angle_deg,
            if self.success { "success" } else { "fail" },
            self.failure_reason
                .map(|r| format!(" ({r})"))
                .unwrap_or_default(),
            if self.skipped_picks > 0 {
                format!(
                    " [passed over {} unreachable pick(s) first]",
                    self.skipped_picks
                )
            } else {
                String::new()
            }
        )
    }
}

#[derive(Debug, thiserror::Error)]
pub enum AttemptError {
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error("attempt {attempt}: {source}")]
    Policy {
        attempt: usize,
        source: Box<PolicyError>,
    },
    #[error(transparent)]
    Fs(#[from] crate::util::fs::FsError),
}

/// What one attempt is.
#[derive(Debug, Clone)]
pub struct AttemptSpec<'a> {
    pub index: usize,
    pub target_object: Option<String>,
    pub scene_seed: u64,
    /// Place a held object into tote 2.
    pub place: bool,
    /// Where the choice's visualisation goes (none: not drawn at all).
    pub visualisation: Option<&'a Path>,
}

/// A finished attempt: its record, and the observation and choice it was made on.
pub struct Attempt {
    pub record: AttemptRecord,
    pub observation: Observation,
    pub choice: Choice,
}

/// One attempt on `sim` as it stands; `None` when the policy had nothing to pick (nothing was
/// executed). `step` hears every physics step of the grasp and the place.
pub fn run_attempt(
    sim: &mut Sim,
    renderer: &mut Renderer,
    camera: &Camera,
    policy: &mut dyn Policy,
    history: &[AttemptRecord],
    spec: &AttemptSpec,
    step: &mut dyn FnMut(&Sim),
) -> Result<Option<Attempt>, AttemptError> {
    let observation = renderer.observe(&sim.snapshot(false), camera)?;
    let t = Instant::now();
    let view = PolicyView {
        observation: &observation,
        camera,
        sim,
        history,
    };
    let Some(mut choice) = (policy.choose(&view)).map_err(|source| AttemptError::Policy {
        attempt: spec.index,
        source: Box::new(source),
    })?
    else {
        return Ok(None);
    };
    let predict_s = t.elapsed().as_secs_f64();
    let grasp = choice.grasp;
    let visualisation = match spec.visualisation {
        Some(path) => {
            let image = choice.visualisation(&observation.rgb_image());
            save_png_atomic(path, &image)?;
            (path.file_name())
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default()
        }
        None => String::new(),
    };
    let aimed_mask = choice
        .target_mask
        .or_else(|| mask_under(&observation, &grasp));
    let mut record = AttemptRecord {
        index: spec.index,
        target_object: spec.target_object.clone(),
        scene_seed: spec.scene_seed,
        image_grasp: grasp,
        world_grasp: None,
        affordance: choice.score,
        success: false,
        aimed_at: aimed_mask
            .and_then(|id| sim.object_name_for_mask(id))
            .map(str::to_string),
        aimed_mask,
        object: None,
        failure_reason: None,
        placed_in_tote_2: None,
        skipped_picks: choice.skipped_picks,
        cleared_depth: choice.cleared_depth,
        visualisation,
        timings: AttemptTimings {
            predict_s,
            ..Default::default()
        },
    };
    let world = match observation.world_grasp(camera, &grasp) {
        Ok(w) => w,
        Err(e) => {
            tracing::warn!(attempt = spec.index, error = %e, "the chosen grasp has no usable pixel");
            record.failure_reason = Some(FailureReason::InvalidPixel);
            return Ok(Some(Attempt {
                record,
                observation,
                choice,
            }));
        }
    };
    record.world_grasp = Some(world);
    let lost_before = sim.counts().elsewhere;
    let t = Instant::now();
    let outcome = match choice.planned.take() {
        Some(task) => sim.execute_planned_grasp_observed(task, step),
        None => sim.execute_grasp_observed(&world, step),
    };
    record.timings.grasp_s = t.elapsed().as_secs_f64();
    record.success = outcome.success();
    record.object = outcome.held_object().map(str::to_string);
    record.failure_reason = outcome.failure();
    if spec.place && outcome.success() {
        let t = Instant::now();
        let placed = sim.execute_place_observed(step);
        if !placed.in_tote_2 {
            tracing::debug!(object = ?placed.object, "the placed object did not land in tote 2");
        }
        record.placed_in_tote_2 = Some(placed.in_tote_2);
        record.timings.place_s = t.elapsed().as_secs_f64();
    }
    let lost_after = sim.counts().elsewhere;
    if lost_after != lost_before {
        tracing::debug!(
            seed = spec.scene_seed,
            attempt = spec.index,
            result = ?outcome.result,
            placed_in_tote_2 = ?record.placed_in_tote_2,
            lost = lost_after as i64 - lost_before as i64,
            "objects left both totes during this attempt"
        );
    }
    Ok(Some(Attempt {
        record,
        observation,
        choice,
    }))
}

/// The object mask id under the grasp's (rounded) pixel, if an object is there.
pub fn mask_under(observation: &Observation, grasp: &ImageGrasp) -> Option<u32> {
    observation
        .mask_at(grasp.x.round() as i64, grasp.y.round() as i64)
        .ok()
        .filter(|&id| id != 0)
}

/// One bin to empty.
#[derive(Debug, Clone)]
pub struct BinSpec<'a> {
    pub seed: u64,
    /// Dropped into tote 1 one at a time with `seed` (the homework's spawning).
    pub objects: &'a [String],
    /// The attempt budget.
    pub attempts: usize,
    /// Where `<i>.png` visualisations go (none: not drawn).
    pub visualisation_dir: Option<&'a Path>,
}

/// Hears a bin's attempts as they finish (and, if it wants, every physics step).
pub trait BinObserver<E> {
    fn attempt(&mut self, attempt: &Attempt, sim: &Sim) -> Result<(), E>;
    fn step(&mut self, _sim: &Sim) {}
}

/// Nothing to hear.
pub struct NoObserver;

impl<E> BinObserver<E> for NoObserver {
    fn attempt(&mut self, _attempt: &Attempt, _sim: &Sim) -> Result<(), E> {
        Ok(())
    }
}

/// Drops `bin.objects` with `bin.seed`, tells the policy a bin begins, and attempts (placing on
/// success) until tote 1 is empty, the policy has nothing to pick, or the budget is spent. Returns
/// the attempts; the sim is left as the bin ended.
pub fn run_bin<E: From<AttemptError>>(
    sim: &mut Sim,
    renderer: &mut Renderer,
    camera: &Camera,
    policy: &mut dyn Policy,
    bin: &BinSpec,
    observer: &mut dyn BinObserver<E>,
) -> Result<Vec<AttemptRecord>, E> {
    sim.reset(bin.seed, bin.objects)
        .map_err(AttemptError::from)?;
    policy.begin_bin(bin.seed);
    let mut history: Vec<AttemptRecord> = Vec::new();
    for index in 0..bin.attempts {
        if sim.counts().in_tote_1 == 0 {
            break;
        }
        let vis = bin
            .visualisation_dir
            .map(|d| d.join(format!("{index}.png")));
        let spec = AttemptSpec {
            index,
            target_object: None,
            scene_seed: bin.seed,
            place: true,
            visualisation: vis.as_deref(),
        };
        let attempt = run_attempt(sim, renderer, camera, policy, &history, &spec, &mut |s| {
            observer.step(s)
        })?;
        let Some(attempt) = attempt else { break };
        observer.attempt(&attempt, sim)?;
        history.push(attempt.record);
    }
    Ok(history)
}
