//! The headless core of hand labeling: the homework labeler as state plus `apply(LabelCommand)`.
//! The GUI turns clicks and keys into commands and draws the state; tests drive it the same way.
//!
//! Label `i` of object `n` is made on the scene with seed `n*100 + i`; a failed grasp resets the same
//! scene; a success saves the label and its camera image at once (atomically) and moves on.

use std::path::PathBuf;

use crate::dataset::labels::{
    Labels, LabelsError, height_image_name, image_name, save_frame_atomic,
};
use crate::evaluation::protocol;
use crate::geometry::camera::Camera;
use crate::geometry::grasp::{BIN_DEG, ImageGrasp};
use crate::geometry::observation::Observation;
use crate::render::{RenderError, Renderer};
use crate::scene::SceneSnapshot;
use crate::sim::outcome::FailureReason;
use crate::sim::task::{Task, TaskResult, TaskStatus};
use crate::sim::{Sim, SimError};

/// What a person can do while labeling.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LabelCommand {
    /// Put the grasp centre on image pixel `(x, y)` (keeps the angle).
    SetPixel { x: u32, y: u32 },
    /// A: 22.5 degrees counter-clockwise on screen.
    RotateCounterClockwise,
    /// D: 22.5 degrees clockwise on screen.
    RotateClockwise,
    /// Q / Enter: the robot tries the grasp.
    Confirm,
    /// Esc: forget the grasp.
    Clear,
    /// Remove the last saved label (and its image) and go back to its scene.
    Undo,
    /// Finish a running grasp at once (no animation).
    Skip,
    /// Label object `index` (of the session's list) next; refused while it has all its labels.
    ChooseObject { index: usize },
}

/// What a command or a tick led to.
#[derive(Debug, Clone, PartialEq)]
pub enum LabelEvent {
    Started,
    Saved {
        object: String,
        index: usize,
    },
    Failed {
        reason: FailureReason,
    },
    Undone {
        object: String,
        index: usize,
    },
    /// The person chose which object to label next; its next scene is shown.
    Chosen {
        object: String,
    },
    AllDone,
}

#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    #[error(transparent)]
    Labels(#[from] LabelsError),
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error(transparent)]
    Render(#[from] RenderError),
}

/// The hand-labeling session.
pub struct LabelSession {
    sim: Sim,
    renderer: Renderer,
    camera: Camera,
    objects: Vec<String>,
    per_object: usize,
    out_dir: PathBuf,
    labels: Labels,
    object_index: usize,
    observation: Observation,
    pending: Option<ImageGrasp>,
    running: Option<(Task, ImageGrasp)>,
    /// Objects (positions) of the labels saved in this session, newest last: an undo removes the
    /// newest, whichever object the person chose to label.
    saved_order: Vec<usize>,
    /// The scene as the last successful grasp ended (the object held at home), before the next
    /// scene replaced it: the app shows it a moment so the lift is seen.
    lifted_scene: Option<SceneSnapshot>,
    /// The last thing that happened, for the status line.
    pub message: String,
}

impl LabelSession {
    /// Opens `out_dir` (resuming its labels) and shows the first scene still missing labels.
    pub fn new(
        sim: Sim,
        renderer: Renderer,
        objects: Vec<String>,
        per_object: usize,
        out_dir: PathBuf,
    ) -> Result<Self, SessionError> {
        let labels = Labels::load(&out_dir)?;
        let n =
            (crate::geometry::camera::IMAGE_SIZE * crate::geometry::camera::IMAGE_SIZE) as usize;
        // Replaced by the first scene's render below.
        let observation = Observation {
            width: crate::geometry::camera::IMAGE_SIZE,
            height: crate::geometry::camera::IMAGE_SIZE,
            rgb: vec![0; 3 * n],
            depth_m: vec![f32::INFINITY; n],
            mask: vec![0; n],
        };
        let mut s = Self {
            sim,
            renderer,
            camera: Camera::homework_top_down(),
            objects,
            per_object,
            out_dir,
            labels,
            object_index: 0,
            observation,
            pending: None,
            running: None,
            saved_order: Vec::new(),
            lifted_scene: None,
            message: String::new(),
        };
        s.advance_to_open_object();
        s.load_scene()?;
        Ok(s)
    }

    /// Moves to the first object from the current one on (wrapping round to the start, since a
    /// person may have chosen to label a later object first) that still misses labels; past the
    /// end when none does.
    fn advance_to_open_object(&mut self) {
        let n = self.objects.len();
        let start = self.object_index.min(n);
        self.object_index = (0..n)
            .map(|k| (start + k) % n)
            .find(|&k| self.labels.count(&self.objects[k]) < self.per_object)
            .unwrap_or(n);
    }

    /// Reads labels.json again (another view removed a label) and shows the first scene still
    /// missing labels from the current object on; a running grasp is finished (and a success
    /// saved) after the reload.
    pub fn reload_labels(&mut self) -> Result<(), SessionError> {
        self.labels = Labels::load(&self.out_dir)?;
        self.saved_order.clear();
        // A grasp still running ends now; a success is saved after the reloaded labels.
        self.finish_running()?;
        self.pending = None;
        self.advance_to_open_object();
        self.load_scene()?;
        self.message = format!("labels reloaded: {}", self.labels.total());
        Ok(())
    }

    /// The folder the labels are saved in.
    pub fn out_dir(&self) -> &std::path::Path {
        &self.out_dir
    }

    /// The objects to label, in the session's order.
    pub fn objects(&self) -> &[String] {
        &self.objects
    }

    /// How many labels each object gets.
    pub fn per_object(&self) -> usize {
        self.per_object
    }

    /// The object being labeled (None when all are done).
    pub fn current_object(&self) -> Option<&str> {
        self.objects.get(self.object_index).map(String::as_str)
    }

    /// The homework seed of the current scene.
    pub fn scene_seed(&self) -> Option<u64> {
        let name = self.current_object()?;
        Some(protocol::label_seed(
            self.object_index,
            self.labels.count(name),
        ))
    }

    fn load_scene(&mut self) -> Result<(), SessionError> {
        let scene = match (self.current_object().map(str::to_string), self.scene_seed()) {
            (Some(name), Some(seed)) => Some((name, seed)),
            // All done: show the last label's scene, so there is still something to look at.
            _ => self.objects.last().map(|name| {
                let n = self.objects.len() - 1;
                let i = self.labels.count(name).saturating_sub(1);
                (name.clone(), protocol::label_seed(n, i))
            }),
        };
        if let Some((name, seed)) = scene {
            self.sim.reset(seed, &[name])?;
            self.observation = self
                .renderer
                .observe(&self.sim.snapshot(false), &self.camera)?;
        }
        Ok(())
    }

    /// "YcbHammer 4/12 - object 1 of 5" (the label being made), or "all N labels done".
    pub fn progress(&self) -> String {
        match self.current_object() {
            Some(name) => format!(
                "{name} {}/{} - object {} of {}",
                self.labels.count(name) + 1,
                self.per_object,
                self.object_index + 1,
                self.objects.len()
            ),
            None => format!("all {} labels done", self.labels.total()),
        }
    }

    pub fn labels(&self) -> &Labels {
        &self.labels
    }

    /// The camera the observations are taken with.
    pub fn camera(&self) -> &Camera {
        &self.camera
    }

    pub fn observation(&self) -> &Observation {
        &self.observation
    }

    /// The dimensions of the gripper the robot grasps with.
    pub fn gripper(&self) -> crate::scene::GripperGeometry {
        self.sim.workcell().gripper_geometry
    }

    pub fn pending(&self) -> Option<ImageGrasp> {
        self.pending
    }

    pub fn is_running(&self) -> bool {
        self.running.is_some()
    }

    /// The scene with the robot, for the 3D view.
    pub fn scene_snapshot(&self) -> SceneSnapshot {
        self.sim.snapshot(true)
    }

    /// The scene at the end of the last successful grasp (taken once: later calls give None).
    pub fn take_lifted_scene(&mut self) -> Option<SceneSnapshot> {
        self.lifted_scene.take()
    }

    pub fn renderer_mut(&mut self) -> &mut Renderer {
        &mut self.renderer
    }

    /// Applies one command. Commands that make no sense now (rotate with no grasp, confirm while the
    /// robot moves) do nothing.
    pub fn apply(&mut self, command: LabelCommand) -> Result<Option<LabelEvent>, SessionError> {
        if self.running.is_some() {
            return match command {
                LabelCommand::Skip => self.finish_running(),
                _ => Ok(None),
            };
        }
        match command {
            LabelCommand::SetPixel { x, y } => {
                let size = self.observation.width.min(self.observation.height);
                if x < size && y < size {
                    let angle = self.pending.map_or(0.0, |g| g.angle_deg);
                    self.pending = Some(ImageGrasp::new(x as f64, y as f64, angle));
                }
                Ok(None)
            }
            LabelCommand::RotateCounterClockwise | LabelCommand::RotateClockwise => {
                if let Some(g) = self.pending.as_mut() {
                    let step = if command == LabelCommand::RotateClockwise {
                        BIN_DEG
                    } else {
                        -BIN_DEG
                    };
                    g.angle_deg = (g.angle_deg + step).rem_euclid(180.0);
                }
                Ok(None)
            }
            LabelCommand::Clear => {
                self.pending = None;
                Ok(None)
            }
            LabelCommand::Confirm => self.confirm(),
            LabelCommand::Undo => self.undo(),
            LabelCommand::Skip => Ok(None),
            LabelCommand::ChooseObject { index } => self.choose_object(index),
        }
    }

    fn choose_object(&mut self, index: usize) -> Result<Option<LabelEvent>, SessionError> {
        let Some(name) = self.objects.get(index).cloned() else {
            return Ok(None);
        };
        if index == self.object_index {
            return Ok(None);
        }
        if self.labels.count(&name) >= self.per_object {
            self.message = format!("{name} has all its {} labels", self.per_object);
            return Ok(None);
        }
        self.object_index = index;
        self.pending = None;
        self.load_scene()?;
        self.message = format!("labeling {name} next");
        Ok(Some(LabelEvent::Chosen { object: name }))
    }

    fn confirm(&mut self) -> Result<Option<LabelEvent>, SessionError> {
        let (Some(grasp), Some(_)) = (self.pending, self.current_object()) else {
            return Ok(None);
        };
        let world = match self.observation.world_grasp(&self.camera, &grasp) {
            Ok(w) => w,
            Err(e) => {
                self.message = format!("cannot grasp there: {e}");
                return Ok(Some(LabelEvent::Failed {
                    reason: FailureReason::InvalidPixel,
                }));
            }
        };
        match Task::grasp(&self.sim, &world) {
            Ok(task) => {
                self.running = Some((task, grasp));
                self.message = "the robot is trying the grasp".into();
                Ok(Some(LabelEvent::Started))
            }
            Err(e) => {
                self.message = format!("unreachable: {e}");
                Ok(Some(LabelEvent::Failed {
                    reason: FailureReason::Unreachable,
                }))
            }
        }
    }

    /// Advances a running grasp by `steps` physics steps (the GUI's animation).
    pub fn tick(&mut self, steps: usize) -> Result<Option<LabelEvent>, SessionError> {
        let Some((task, _)) = self.running.as_mut() else {
            return Ok(None);
        };
        for _ in 0..steps {
            if let TaskStatus::Finished(result) = task.step(&mut self.sim) {
                let (_, grasp) = self.running.take().expect("running");
                return self.conclude(result, grasp);
            }
        }
        Ok(None)
    }

    fn finish_running(&mut self) -> Result<Option<LabelEvent>, SessionError> {
        let Some((task, grasp)) = self.running.take() else {
            return Ok(None);
        };
        let result = task.run(&mut self.sim);
        self.conclude(result, grasp)
    }

    fn conclude(
        &mut self,
        result: TaskResult,
        grasp: ImageGrasp,
    ) -> Result<Option<LabelEvent>, SessionError> {
        let name = self.current_object().unwrap_or_default().to_string();
        let TaskResult::Grasp(outcome) = result else {
            return Ok(None);
        };
        if outcome.held_object() == Some(name.as_str()) {
            let index = self.labels.count(&name);
            save_frame_atomic(
                &self.out_dir,
                &image_name(&name, index),
                &self.observation,
                &self.camera,
            )?;
            self.labels
                .by_object
                .entry(name.clone())
                .or_default()
                .push(grasp);
            self.labels.save(&self.out_dir)?;
            self.saved_order.push(self.object_index);
            self.lifted_scene = Some(self.sim.snapshot(true));
            self.message = format!("saved {name} label {}", index + 1);
            self.pending = None;
            self.advance_to_open_object();
            self.load_scene()?;
            if self.current_object().is_none() {
                return Ok(Some(LabelEvent::AllDone));
            }
            return Ok(Some(LabelEvent::Saved {
                object: name,
                index,
            }));
        }
        let reason = outcome
            .failure()
            .unwrap_or(FailureReason::HeldAnotherObject);
        self.message = format!("grasp failed ({reason}); the same scene again");
        self.load_scene()?;
        Ok(Some(LabelEvent::Failed { reason }))
    }

    /// The label an undo would remove, as (object, index): the current object's last, or the
    /// previous object's when it has none.
    pub fn undo_target(&self) -> Option<(String, usize)> {
        self.undo_position()
            .map(|(k, index)| (self.objects[k].clone(), index))
    }

    /// [`Self::undo_target`] as (object position, label index).
    fn undo_position(&self) -> Option<(usize, usize)> {
        if let Some(&k) = self.saved_order.last() {
            let n = self.labels.count(&self.objects[k]);
            if n > 0 {
                return Some((k, n - 1));
            }
        }
        let last = self.objects.len().checked_sub(1)?;
        (0..=self.object_index.min(last)).rev().find_map(|k| {
            let n = self.labels.count(&self.objects[k]);
            (n > 0).then_some((k, n - 1))
        })
    }

    fn undo(&mut self) -> Result<Option<LabelEvent>, SessionError> {
        let Some((k, index)) = self.undo_position() else {
            return Ok(None);
        };
        let name = self.objects[k].clone();
        if self.saved_order.last() == Some(&k) {
            self.saved_order.pop();
        }
        if let Some(list) = self.labels.by_object.get_mut(&name) {
            list.pop();
            if list.is_empty() {
                self.labels.by_object.remove(&name);
            }
        }
        self.labels.save(&self.out_dir)?;
        let rgb_name = image_name(&name, index);
        let _ = std::fs::remove_file(self.out_dir.join(height_image_name(&rgb_name)));
        let _ = std::fs::remove_file(self.out_dir.join(rgb_name));
        self.object_index = k;
        self.pending = None;
        self.load_scene()?;
        self.message = format!("removed {name} label {}", index + 1);
        Ok(Some(LabelEvent::Undone {
            object: name,
            index,
        }))
    }
}
