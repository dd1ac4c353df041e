//! The eval panel: choose model, checkpoint, task, seed and failure suppression, run the homework
//! evaluation on a worker thread, watch the robot live in the scene view (paced to a chosen speed),
//! the attempts, the running counts and each attempt's visualisation. It writes the same
//! results.json as `pickmap eval`.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::mpsc::{Receiver, Sender};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use egui::Vec2;

use super::checkpoint_field::checkpoint_field;
use super::layout::{bare, side_panel};
use super::scene_view::{SOFTWARE_VIEW_PIXELS, SceneView, budgeted_size};
use super::texture::TextureSlot;
use crate::evaluation::protocol::EMPTY_BIN_SEED;
use crate::evaluation::tasks::{
    AttemptRecord, EvalConfig, EvalObserver, EvalReport, EvalTask, run_eval,
};
use crate::learning::model::IMPROVED_MODEL;
use crate::policy::PolicySpec;
use crate::render::{RenderDevice, Renderer};
use crate::scene::{ObjectSet, SceneSnapshot};
use crate::sim::{PhysicsParams, Sim};
use crate::util::background::spawn_low_priority;

enum Message {
    /// The scene (with the robot) while a grasp or place runs.
    Frame(Box<SceneSnapshot>),
    /// An attempt, the scene it left and the objects still in tote 1.
    Attempt(AttemptRecord, Box<SceneSnapshot>, usize),
    Done(Result<EvalReport, String>),
}

/// Playback speeds offered: simulated seconds per wall second; 0 runs as fast as the CPU allows.
const SPEEDS: [(f32, &str); 4] = [(1.0, "1x"), (4.0, "4x"), (16.0, "16x"), (0.0, "max")];

/// Frames sent to the window at most this often (the window repaints at about this rate).
const FRAME_INTERVAL: Duration = Duration::from_millis(16);

/// The worker's observer: streams scenes to the window and paces the simulation to the chosen speed.
struct LiveStream {
    tx: Sender<Message>,
    /// `f32` bits of the current speed (the window may change it mid-run).
    speed: Arc<AtomicU32>,
    last_frame: Option<Instant>,
    /// Wall clock and simulated time when pacing (re)started.
    pace_origin: Option<(Instant, f64, u32)>,
}

impl EvalObserver for LiveStream {
    fn attempt(&mut self, record: &AttemptRecord, sim: &Sim) {
        let _ = self.tx.send(Message::Attempt(
            record.clone(),
            Box::new(sim.snapshot(true)),
            sim.counts().in_tote_1,
        ));
        self.pace_origin = None;
    }

    fn step(&mut self, sim: &Sim) {
        if self
            .last_frame
            .is_none_or(|t| t.elapsed() >= FRAME_INTERVAL)
        {
            let _ = self.tx.send(Message::Frame(Box::new(sim.snapshot(true))));
            self.last_frame = Some(Instant::now());
        }
        let bits = self.speed.load(Ordering::Relaxed);
        let speed = f32::from_bits(bits) as f64;
        if speed <= 0.0 {
            self.pace_origin = None;
            return;
        }
        // (Re)start the clock at an attempt's first step and whenever the speed changes, so a change
        // takes effect at once.
        let (wall0, sim0) = match self.pace_origin {
            Some((wall0, sim0, b)) if b == bits => (wall0, sim0),
            _ => {
                self.pace_origin = Some((Instant::now(), sim.time_s(), bits));
                return;
            }
        };
        let due = Duration::from_secs_f64(((sim.time_s() - sim0) / speed).max(0.0));
        if let Some(wait) = due.checked_sub(wall0.elapsed()) {
            std::thread::sleep(wait);
        }
    }
}

pub struct EvalPanel {
    device: Arc<RenderDevice>,
    data_dir: PathBuf,
    object_set: Option<PathBuf>,
    /// The physics recipe of every evaluation run from here.
    physics: PhysicsParams,
    /// The workcell's asset folder.
    assets_dir: PathBuf,
    /// "affordance", "affordance_improved", "action_regression" or "random".
    pub model: String,
    pub task: EvalTask,
    pub seed: u64,
    pub n_past_actions: usize,
    /// Checkpoint to load; empty means `<data>/<model>/best.safetensors`.
    pub checkpoint: String,
    /// Playback speed shared with the worker (`f32` bits, see [`SPEEDS`]).
    speed: Arc<AtomicU32>,
    running: Option<(Receiver<Message>, JoinHandle<()>)>,
    pub attempts: Vec<AttemptRecord>,
    pub report: Option<EvalReport>,
    /// Objects in tote 1 after the latest attempt.
    objects_left: Option<usize>,
    /// Live scenes received during the current run.
    pub frames: usize,
    vis_dir: PathBuf,
    selected: Option<usize>,
    vis: TextureSlot,
    vis_shown: Option<usize>,
    message: String,
    /// The latest scene from the worker, drawn in the scene view.
    scene: Option<SceneSnapshot>,
    scene_view: SceneView,
    renderer: Renderer,
    /// Width of the attempts list (points), kept between runs; None: 42 % of the window.
    pub side_width: Option<f32>,
    /// A new attempt arrived: scroll the list to it.
    scroll_to_newest: bool,
}

impl EvalPanel {
    pub fn new(
        device: Arc<RenderDevice>,
        data_dir: PathBuf,
        object_set: Option<PathBuf>,
        physics: PhysicsParams,
        assets_dir: PathBuf,
    ) -> Self {
        Self {
            device: device.clone(),
            data_dir,
            object_set,
            physics,
            assets_dir,
            model: "affordance".into(),
            task: EvalTask::PickTraining,
            seed: EMPTY_BIN_SEED,
            n_past_actions: 0,
            checkpoint: String::new(),
            speed: Arc::new(AtomicU32::new(1f32.to_bits())),
            running: None,
            attempts: Vec::new(),
            report: None,
            objects_left: None,
            frames: 0,
            vis_dir: PathBuf::new(),
            selected: None,
            vis: TextureSlot::default(),
            vis_shown: None,
            message: "choose a model and a task, then run".into(),
            scene: None,
            scene_view: SceneView::default(),
            renderer: Renderer::new((*device).clone()),
            side_width: None,
            scroll_to_newest: false,
        }
    }

    /// Simulated seconds per wall second (0: as fast as possible); also applies to a running eval.
    pub fn set_speed(&self, sim_s_per_wall_s: f32) {
        self.speed
            .store(sim_s_per_wall_s.max(0.0).to_bits(), Ordering::Relaxed);
    }

    pub fn is_running(&self) -> bool {
        self.running.is_some()
    }

    /// Where the current or last run writes its PNGs and results.json.
    pub fn vis_dir(&self) -> &std::path::Path {
        &self.vis_dir
    }

    pub fn status(&self) -> String {
        self.message.clone()
    }

    pub fn start(&mut self) {
        if self.running.is_some() {
            return;
        }
        let (tx, rx) = std::sync::mpsc::channel();
        let (device, model, task, seed, n_past) = (
            self.device.clone(),
            self.model.clone(),
            self.task,
            self.seed,
            self.n_past_actions,
        );
        let (checkpoint_choice, speed) = (self.checkpoint.clone(), self.speed.clone());
        let (physics, assets_dir) = (self.physics.clone(), self.assets_dir.clone());
        let (data_dir, set_dir) = (
            self.data_dir.clone(),
            self.object_set
                .clone()
                .unwrap_or_else(|| ObjectSet::shipped_dir(&self.assets_dir)),
        );
        // Random runs go to <data>/random/ (eval folders there are ignored by git like the others).
        self.vis_dir = data_dir.join(&model).join(task.vis_dir_name());
        let out_dir = self.vis_dir.parent().map(PathBuf::from).unwrap_or_default();
        let worker = spawn_low_priority("eval", move || {
            let run = || -> Result<EvalReport, String> {
                let set = ObjectSet::open(&set_dir).map_err(|e| e.to_string())?;
                let objects = task.objects(&set).map_err(|e| e.to_string())?;
                let mut spec = PolicySpec::parse(&model, &data_dir).map_err(|e| e.to_string())?;
                // An empty checkpoint field means the model's own checkpoint under the data folder.
                if let (PolicySpec::Model { .. }, chosen) = (&spec, checkpoint_choice.trim())
                    && !chosen.is_empty()
                {
                    spec = spec
                        .with_checkpoint(PathBuf::from(chosen))
                        .map_err(|e| e.to_string())?;
                }
                let checkpoint = spec.checkpoint().map(PathBuf::from);
                let mut policy = spec.build(n_past, seed).map_err(|e| e.to_string())?;
                let mut sim = Sim::for_objects(&assets_dir, &set, &objects, physics)
                    .map_err(|e| e.to_string())?;
                let mut renderer = Renderer::new((*device).clone());
                let config = EvalConfig {
                    task,
                    objects,
                    seed,
                    attempts_per_object: crate::evaluation::protocol::PICK_ATTEMPTS_PER_OBJECT,
                    empty_bin_attempts: crate::evaluation::protocol::EMPTY_BIN_ATTEMPTS,
                    n_past_actions: n_past,
                    out_dir,
                    checkpoint,
                    command_line: "pickmap gui (eval panel)".into(),
                };
                let mut stream = LiveStream {
                    tx: tx.clone(),
                    speed,
                    last_frame: None,
                    pace_origin: None,
                };
                run_eval(
                    &mut sim,
                    &mut renderer,
                    policy.as_mut(),
                    &config,
                    &mut stream,
                )
                .map_err(|e| e.to_string())
            };
            let result = run();
            let _ = tx.send(Message::Done(result));
        });
        let worker = match worker {
            Ok(w) => w,
            Err(e) => {
                self.message = format!("cannot start the evaluation thread: {e}");
                return;
            }
        };
        self.attempts.clear();
        self.report = None;
        self.objects_left = None;
        self.frames = 0;
        self.selected = None;
        self.message = format!("running {} with {}", self.task.name(), self.model);
        self.running = Some((rx, worker));
    }

    fn poll(&mut self) {
        let Some((rx, _)) = &self.running else { return };
        let mut done = None;
        for m in rx.try_iter() {
            match m {
                Message::Frame(scene) => {
                    self.frames += 1;
                    self.scene = Some(*scene);
                }
                Message::Attempt(a, scene, left) => {
                    self.objects_left = Some(left);
                    self.selected = Some(self.attempts.len());
                    self.attempts.push(a);
                    self.scroll_to_newest = true;
                    self.scene = Some(*scene);
                }
                Message::Done(r) => done = Some(r),
            }
        }
        let successes = self.attempts.iter().filter(|a| a.success).count();
        self.message = format!(
            "{} with {}: {}, {} ({:.0} %){}",
            self.task.name(),
            self.model,
            counted(self.attempts.len(), "attempt"),
            counted(successes, "success"),
            100.0 * successes as f64 / self.attempts.len().max(1) as f64,
            match (self.task, self.objects_left) {
                (EvalTask::EmptyBin, Some(left)) => {
                    format!(", {} left in tote 1", counted(left, "object"))
                }
                _ => String::new(),
            }
        );
        if let Some(r) = done {
            if let Some((_, worker)) = self.running.take() {
                let _ = worker.join();
            }
            match r {
                Ok(report) => {
                    self.message = format!(
                        "done: {}; results.json in {}",
                        report_summary(&report),
                        self.vis_dir.display()
                    );
                    self.report = Some(report);
                }
                Err(e) => self.message = format!("error: {e}"),
            }
        }
    }

    pub fn ui(&mut self, ui: &mut egui::Ui) {
        self.poll();
        if self.running.is_some() {
            ui.ctx().request_repaint_after(FRAME_INTERVAL * 2);
        }
        ui.add_enabled_ui(self.running.is_none(), |ui| {
            ui.horizontal(|ui| {
                for m in ["affordance", IMPROVED_MODEL, "action_regression", "random"] {
                    ui.selectable_value(&mut self.model, m.to_string(), m);
                }
                ui.separator();
                for t in [
                    EvalTask::PickTraining,
                    EvalTask::PickTesting,
                    EvalTask::EmptyBin,
                ] {
                    ui.selectable_value(&mut self.task, t, t.name());
                }
                // The pick tasks use the homework's scene seeds; the seed picks their random
                // baseline's choices only.
                let seeded = self.task == EvalTask::EmptyBin || self.model == "random";
                ui.add_enabled(seeded, egui::DragValue::new(&mut self.seed).prefix("seed "))
                    .on_disabled_hover_text("pick tasks use the homework's scene seeds");
                ui.add(
                    egui::DragValue::new(&mut self.n_past_actions)
                        .range(0..=25)
                        .prefix("n past actions "),
                );
                if ui.button("run").clicked() {
                    self.start();
                }
            });
            checkpoint_field(ui, &mut self.checkpoint, 360.0);
        });
        ui.horizontal(|ui| {
            // The speed can change while a run goes on; "max" skips the animation.
            ui.label("speed");
            let current = f32::from_bits(self.speed.load(Ordering::Relaxed));
            for (value, name) in SPEEDS {
                if ui.selectable_label(current == value, name).clicked() {
                    self.set_speed(value);
                }
            }
        });
        let newest = self.scroll_to_newest;
        self.scroll_to_newest = false;
        let side = side_panel("eval attempts", ui, self.side_width, 0.42, (300.0, 1000.0)).show(
            ui,
            |ui| {
                ui.label(format!(
                    "attempts ({}), newest at the bottom",
                    self.attempts.len()
                ));
                egui::ScrollArea::vertical()
                    .id_salt("eval attempts scroll")
                    .auto_shrink([false, false])
                    .show(ui, |ui| {
                        for (i, a) in self.attempts.iter().enumerate() {
                            // Successes green, failures red: the list reads at a glance.
                            let colour = if a.success {
                                egui::Color32::from_rgb(110, 210, 120)
                            } else {
                                egui::Color32::from_rgb(240, 110, 100)
                            };
                            let text = egui::RichText::new(a.summary_line())
                                .monospace()
                                .color(colour);
                            let row = ui.selectable_label(self.selected == Some(i), text);
                            if row.clicked() {
                                self.selected = Some(i);
                            }
                            if newest && i + 1 == self.attempts.len() {
                                row.scroll_to_me(Some(egui::Align::BOTTOM));
                            }
                        }
                    });
            },
        );
        self.side_width = Some(side.response.rect.width());
        egui::CentralPanel::default()
            .frame(bare(egui::Frame::central_panel(ui.style())))
            .show(ui, |ui| {
                let picture_height = if self.selected.is_some() { 0.42 } else { 0.0 };
                if let Some(scene) = &self.scene {
                    let w = ui.available_width().max(200.0);
                    let h = (ui.available_height() * (1.0 - picture_height) - 8.0)
                        .min(w * 0.75)
                        .max(160.0);
                    // On a software renderer the live view paints a bounded number of pixels.
                    let budget = self.device.is_software().then_some(SOFTWARE_VIEW_PIXELS);
                    let size = budgeted_size(Vec2::new(w, h), budget);
                    self.scene_view
                        .ui(ui, &mut self.renderer, scene, size, None);
                }
                if let Some(i) = self.selected
                    && let Some(a) = self.attempts.get(i)
                {
                    if self.vis_shown != Some(i)
                        && let Ok(img) = image::open(self.vis_dir.join(&a.visualisation))
                    {
                        self.vis.set_rgb(ui.ctx(), "eval vis", &img.to_rgb8(), true);
                        self.vis_shown = Some(i);
                    }
                    ui.label(format!("attempt {}: {}", i + 1, a.summary_line()));
                    if let Some(t) = self.vis.get() {
                        // The attempt's picture grid at its own size (up to 2x), scrollable both ways.
                        let size = t.size_vec2();
                        let scale = (ui.available_width() / size.x).clamp(0.5, 2.0);
                        egui::ScrollArea::both()
                            .id_salt("eval picture")
                            .auto_shrink([false, false])
                            .show(ui, |ui| {
                                ui.add(egui::Image::new((t.id(), size * scale)));
                            });
                    }
                }
            });
    }
}

/// `n` and the noun, singular for one: "1 attempt", "3 attempts", "2 successes".
fn counted(n: usize, noun: &str) -> String {
    match (n, noun.ends_with('s')) {
        (1, _) => format!("1 {noun}"),
        (_, true) => format!("{n} {noun}es"),
        _ => format!("{n} {noun}s"),
    }
}

/// A finished evaluation in one line: successes of attempts, and for empty_bin the objects left in
/// tote 1 and those lost outside both totes, by name.
pub fn report_summary(report: &EvalReport) -> String {
    let mut line = format!(
        "{} of {} succeeded ({:.0} %)",
        report.successes,
        counted(report.attempts.len(), "attempt"),
        100.0 * report.success_rate
    );
    let named = |n: usize, names: &Option<Vec<String>>| match names {
        Some(names) if !names.is_empty() => format!("{n} ({})", names.join(", ")),
        _ => n.to_string(),
    };
    if let Some(left) = report.objects_left {
        let object = if left == 1 { "object" } else { "objects" };
        line += &format!(
            ", {} {object} left in tote 1",
            named(left, &report.left_in_tote_1)
        );
    }
    if let Some(lost) = report.objects_lost {
        line += &format!(
            ", {} lost outside both totes",
            named(lost, &report.lost_objects)
        );
    }
    line
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_read_as_english() {
        assert_eq!(counted(1, "attempt"), "1 attempt");
        assert_eq!(counted(0, "attempt"), "0 attempts");
        assert_eq!(counted(2, "success"), "2 successes");
        assert_eq!(counted(1, "object"), "1 object");
    }
}
