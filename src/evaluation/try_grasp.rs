//! `pickmap grasp`: one image grasp (given, or the oracle's best on object 1) on a seeded scene, with
//! the spawn, the world grasp, the outcome and the object counts reported.

use std::path::PathBuf;
use std::time::Instant;

use crate::geometry::camera::{Camera, OrbitCamera};
use crate::geometry::grasp::{ImageGrasp, WorldGrasp};
use crate::geometry::observation::{GraspPixelError, ObservationError};
use crate::policy::oracle_planner;
use crate::render::{RenderError, Renderer};
use crate::sim::task::{GraspOutcome, PlaceOutcome};
use crate::sim::{ObjectCounts, Sim, SimError, SpawnReport};

#[derive(Debug, thiserror::Error)]
pub enum TryGraspError {
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error(transparent)]
    Observation(#[from] ObservationError),
    #[error("the oracle found no grasp on object 1 (seed {seed})")]
    NoOracleGrasp { seed: u64 },
    #[error("grasp pixel ({x}, {y}): {source}")]
    Pixel {
        x: f64,
        y: f64,
        source: GraspPixelError,
    },
    #[error("cannot write {path}: {source}")]
    Write {
        path: PathBuf,
        source: image::ImageError,
    },
}

#[derive(Debug, Clone)]
pub struct TryGraspConfig {
    pub seed: u64,
    pub objects: Vec<String>,
    /// The grasp to try; `None`: the oracle's best candidate on object 1.
    pub at: Option<ImageGrasp>,
    /// Place the held object into tote 2 on success.
    pub place: bool,
    /// Where before/, after/ (camera) and view.png (free view) go.
    pub out: Option<PathBuf>,
}

#[derive(Debug, Clone)]
pub struct TryGraspReport {
    pub seed: u64,
    pub objects: Vec<String>,
    pub spawn: SpawnReport,
    pub spawn_s: f64,
    pub image_grasp: ImageGrasp,
    pub world_grasp: WorldGrasp,
    pub outcome: GraspOutcome,
    pub grasp_s: f64,
    /// The place and its wall time, when one was made.
    pub placed: Option<(PlaceOutcome, f64)>,
    pub counts: ObjectCounts,
}

pub fn try_grasp(
    sim: &mut Sim,
    renderer: &mut Renderer,
    config: &TryGraspConfig,
) -> Result<TryGraspReport, TryGraspError> {
    let start = Instant::now();
    let spawn = sim.reset(config.seed, &config.objects)?;
    let spawn_s = start.elapsed().as_secs_f64();
    let camera = Camera::homework_top_down();
    let before = renderer.observe(&sim.snapshot(false), &camera)?;
    if let Some(out) = &config.out {
        // Written first, so a scene the oracle cannot grasp can still be looked at.
        before.save(&out.join("before"))?;
    }
    let image_grasp = match config.at {
        Some(g) => g,
        None => oracle_planner::candidates(&before, &camera, 1, &sim.workcell().gripper_geometry)
            .first()
            .map(|c| c.grasp)
            .ok_or(TryGraspError::NoOracleGrasp { seed: config.seed })?,
    };
    let world_grasp = before
        .world_grasp(&camera, &image_grasp)
        .map_err(|source| TryGraspError::Pixel {
            x: image_grasp.x,
            y: image_grasp.y,
            source,
        })?;
    let start = Instant::now();
    let outcome = sim.execute_grasp(&world_grasp);
    let grasp_s = start.elapsed().as_secs_f64();
    let placed = (config.place && outcome.success()).then(|| {
        let start = Instant::now();
        let placed = sim.execute_place();
        (placed, start.elapsed().as_secs_f64())
    });
    if let Some(out) = &config.out {
        renderer
            .observe(&sim.snapshot(false), &camera)?
            .save(&out.join("after"))?;
        let view = renderer.render_view(
            &sim.snapshot(true),
            &OrbitCamera::default().camera(640, 480),
        )?;
        let path = out.join("view.png");
        view.save(&path)
            .map_err(|source| TryGraspError::Write { path, source })?;
    }
    Ok(TryGraspReport {
        seed: config.seed,
        objects: config.objects.clone(),
        spawn,
        spawn_s,
        image_grasp,
        world_grasp,
        outcome,
        grasp_s,
        placed,
        counts: sim.counts(),
    })
}

impl std::fmt::Display for TryGraspReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (g, w, o) = (&self.image_grasp, &self.world_grasp, &self.outcome);
        writeln!(
            f,
            "seed {}: spawned {} in {:.3} s ({} steps, never rested: {:?}, out of tote: {:?})",
            self.seed,
            self.objects.join(", "),
            self.spawn_s,
            self.spawn.steps,
            self.spawn.never_rested,
            self.spawn.out_of_tote
        )?;
        writeln!(
            f,
            "image grasp ({:.1}, {:.1}, {:.1} deg) -> world ({:.4}, {:.4}, {:.4}) yaw {:.1} deg",
            g.x,
            g.y,
            g.angle_deg,
            w.position_m.x,
            w.position_m.y,
            w.position_m.z,
            w.yaw_rad.to_degrees()
        )?;
        writeln!(
            f,
            "grasp: {} opening {:.4} m, {:.2} s simulated in {:.3} s wall",
            match &o.result {
                Ok(held) => format!("success, holding {}", held.object),
                Err(reason) => format!("failed ({reason})"),
            },
            o.opening_m,
            o.sim_time_s,
            self.grasp_s
        )?;
        if let Some((placed, wall_s)) = &self.placed {
            writeln!(
                f,
                "place: object {:?} in tote 2: {} ({:.2} s simulated in {:.3} s wall)",
                placed.object, placed.in_tote_2, placed.sim_time_s, wall_s
            )?;
        }
        write!(
            f,
            "objects: {} in tote 1, {} in tote 2, {} elsewhere",
            self.counts.in_tote_1, self.counts.in_tote_2, self.counts.elsewhere
        )
    }
}
