//! The eval panel: choose model, task, seed and failure suppression, run the homework evaluation on
//! a worker thread, and watch the attempts, the running counts and each attempt's visualisation.
//! It writes the same results.json as `pickmap eval`.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::mpsc::Receiver;
use std::thread::JoinHandle;

use egui::Vec2;

use super::scene_view::SceneView;
use super::texture::TextureSlot;
use crate::eval::{
    AttemptRecord, EMPTY_BIN_SEED, EvalConfig, EvalReport, EvalTask, Policy, random_policy,
    run_eval,
};
use crate::model::{ModelKind, Net};
use crate::render::{Gpu, Renderer};
use crate::scene::object_set::Split;
use crate::scene::{ObjectSet, SceneSnapshot, Workcell};
use crate::sim::Sim;

enum Message {
    /// An attempt and the scene (with the robot) it left.
    Attempt(AttemptRecord, Box<SceneSnapshot>),
    Done(Result<EvalReport, String>),
}

pub struct EvalPanel {
    gpu: Arc<Gpu>,
    data_dir: PathBuf,
    object_set: Option<PathBuf>,
    /// "affordance", "action_regression" or "random".
    pub model: String,
    pub task: EvalTask,
    pub seed: u64,
    pub n_past_actions: usize,
    running: Option<(Receiver<Message>, JoinHandle<()>)>,
    pub attempts: Vec<AttemptRecord>,
    pub report: Option<EvalReport>,
    vis_dir: PathBuf,
    selected: Option<usize>,
    vis: TextureSlot,
    vis_shown: Option<usize>,
    message: String,
    /// The scene after the latest attempt, drawn in the scene view.
    scene: Option<SceneSnapshot>,
    scene_view: SceneView,
    renderer: Renderer,
}

impl EvalPanel {
    pub fn new(gpu: Arc<Gpu>, data_dir: PathBuf, object_set: Option<PathBuf>) -> Self {
        Self {
            gpu: gpu.clone(),
            data_dir,
            object_set,
            model: "affordance".into(),
            task: EvalTask::PickTraining,
            seed: EMPTY_BIN_SEED,
            n_past_actions: 0,
            running: None,
            attempts: Vec::new(),
            report: None,
            vis_dir: PathBuf::new(),
            selected: None,
            vis: TextureSlot::default(),
            vis_shown: None,
            message: "choose a model and a task, then run".into(),
            scene: None,
            scene_view: SceneView::default(),
            renderer: Renderer::new((*gpu).clone()),
        }
    }

    pub fn status(&self) -> String {
        self.message.clone()
    }

    pub fn start(&mut self) {
        if self.running.is_some() {
            return;
        }
        let (tx, rx) = std::sync::mpsc::channel();
        let (gpu, model, task, seed, n_past) = (
            self.gpu.clone(),
            self.model.clone(),
            self.task,
            self.seed,
            self.n_past_actions,
        );
        let (data_dir, set_dir) = (
            self.data_dir.clone(),
            self.object_set
                .clone()
                .unwrap_or_else(ObjectSet::default_dir),
        );
        self.vis_dir = if model == "random" {
            PathBuf::from("out/random")
        } else {
            data_dir.join(&model)
        }
        .join(task.vis_dir_name());
        let out_dir = self.vis_dir.parent().map(PathBuf::from).unwrap_or_default();
        let worker = std::thread::spawn(move || {
            let run = || -> Result<EvalReport, String> {
                let set = ObjectSet::open(&set_dir).map_err(|e| e.to_string())?;
                let objects = match task {
                    EvalTask::PickTraining => set.names_in(Split::Train),
                    EvalTask::PickTesting => set.names_in(Split::Test),
                    EvalTask::EmptyBin => set.names.clone(),
                };
                let (mut policy, checkpoint) = if model == "random" {
                    (random_policy(seed), None)
                } else {
                    let kind: ModelKind = model.parse()?;
                    let path = data_dir.join(kind.name()).join("best.safetensors");
                    let (net, _) = Net::load(kind, &path, &candle_core::Device::Cpu)
                        .map_err(|e| e.to_string())?;
                    (Policy::Model(net), Some(path))
                };
                let models = objects
                    .iter()
                    .map(|n| set.load(n))
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(|e| e.to_string())?;
                let workcell = Workcell::load(&crate::scene::object_set::assets_dir())
                    .map_err(|e| e.to_string())?;
                let mut sim = Sim::new(workcell, models).map_err(|e| e.to_string())?;
                let mut renderer = Renderer::new((*gpu).clone());
                let config = EvalConfig {
                    task,
                    objects,
                    seed,
                    attempts_per_object: crate::eval::PICK_ATTEMPTS_PER_OBJECT,
                    empty_bin_attempts: crate::eval::EMPTY_BIN_ATTEMPTS,
                    n_past_actions: n_past,
                    out_dir,
                    checkpoint,
                    command_line: "pickmap gui (eval panel)".into(),
                };
                run_eval(&mut sim, &mut renderer, &mut policy, &config, |a, sim| {
                    let _ = tx.send(Message::Attempt(a.clone(), Box::new(sim.snapshot(true))));
                })
                .map_err(|e| e.to_string())
            };
            let result = run();
            let _ = tx.send(Message::Done(result));
        });
        self.attempts.clear();
        self.report = None;
        self.selected = None;
        self.message = format!("running {} with {}", self.task.name(), self.model);
        self.running = Some((rx, worker));
    }

    fn poll(&mut self) {
        let Some((rx, _)) = &self.running else { return };
        let mut done = None;
        for m in rx.try_iter() {
            match m {
                Message::Attempt(a, scene) => {
                    self.selected = Some(self.attempts.len());
                    self.attempts.push(a);
                    self.scene = Some(*scene);
                }
                Message::Done(r) => done = Some(r),
            }
        }
        let successes = self.attempts.iter().filter(|a| a.success).count();
        self.message = format!(
            "{} with {}: {} attempts, {} successes",
            self.task.name(),
            self.model,
            self.attempts.len(),
            successes
        );
        if let Some(r) = done {
            if let Some((_, worker)) = self.running.take() {
                let _ = worker.join();
            }
            match r {
                Ok(report) => {
                    self.message = format!(
                        "done: {}/{} successes ({:.0}%){}; results.json in {}",
                        report.successes,
                        report.attempts.len(),
                        100.0 * report.success_rate,
                        report
                            .objects_left
                            .map(|l| format!(", {l} objects left"))
                            .unwrap_or_default(),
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
            ui.ctx()
                .request_repaint_after(std::time::Duration::from_millis(200));
        }
        ui.add_enabled_ui(self.running.is_none(), |ui| {
            ui.horizontal(|ui| {
                for m in ["affordance", "action_regression", "random"] {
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
                ui.add(egui::DragValue::new(&mut self.seed).prefix("seed "));
                ui.add(
                    egui::DragValue::new(&mut self.n_past_actions)
                        .range(0..=25)
                        .prefix("n past actions "),
                );
                if ui.button("run").clicked() {
                    self.start();
                }
            });
        });
        ui.horizontal_top(|ui| {
            ui.vertical(|ui| {
                ui.set_width(420.0);
                egui::ScrollArea::vertical()
                    .max_height(520.0)
                    .show(ui, |ui| {
                        for (i, a) in self.attempts.iter().enumerate() {
                            let text = a.summary_line();
                            if ui
                                .selectable_label(
                                    self.selected == Some(i),
                                    egui::RichText::new(text).monospace(),
                                )
                                .clicked()
                            {
                                self.selected = Some(i);
                            }
                        }
                    });
            });
            ui.vertical(|ui| {
                if let Some(i) = self.selected
                    && let Some(a) = self.attempts.get(i)
                {
                    if self.vis_shown != Some(i)
                        && let Ok(img) = image::open(self.vis_dir.join(&a.visualisation))
                    {
                        self.vis.set_rgb(ui.ctx(), "eval vis", &img.to_rgb8(), true);
                        self.vis_shown = Some(i);
                    }
                    if let Some(scene) = &self.scene {
                        let w = ui.available_width().clamp(200.0, 520.0);
                        self.scene_view
                            .ui(ui, &mut self.renderer, scene, Vec2::new(w, w * 0.6));
                    }
                    if let Some(t) = self.vis.get() {
                        let size = t.size_vec2();
                        let scale = (ui.available_width() / size.x).min(560.0 / size.y).min(2.0);
                        ui.add(egui::Image::new((
                            t.id(),
                            Vec2::new(size.x * scale, size.y * scale),
                        )));
                    }
                }
            });
        });
    }
}
