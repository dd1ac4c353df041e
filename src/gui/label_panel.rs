//! Label mode (the homework labeler) with the predict / debug tools: camera view with the grasp
//! overlay, the animated scene view, progress, key legend, and the model's 8 heat maps on demand.

use std::path::PathBuf;
use std::sync::Arc;

use egui::{Color32, Vec2};

use super::camera_view::{camera_key_commands, camera_view};
use super::checkpoint_field::{checkpoint_field, chosen_checkpoint};
use super::colour_bar::colour_bar;
use super::layout::{bare, side_panel};
use super::scene_view::{SOFTWARE_VIEW_PIXELS, SceneView, budgeted_size};
use super::texture::TextureSlot;
use crate::geometry::grasp::{ImageGrasp, ROTATION_BINS, bin_angle_deg};
use crate::labeling::session::{LabelCommand, LabelEvent, LabelSession};
use crate::learning::model::predict::{AffordancePrediction, Prediction, predict};
use crate::learning::model::{ModelKind, Net};
use crate::render::{RenderDevice, Renderer};
use crate::scene::object_set::Split;
use crate::scene::{ObjectSet, Workcell};
use crate::sim::{PhysicsParams, Sim};
use crate::util::background::spawn_low_priority;
use crate::vision::colormap::{strip_maximum, viridis_image};
use crate::vision::overlay::{heatmap_in_camera_frame, heatmap_over_camera};

/// The shipped model a prediction uses (unless a checkpoint is typed): its kind and data folder.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PredictModel {
    /// The homework-protocol model.
    Affordance,
    /// The best shipped affordance network (`data/affordance_improved`).
    AffordanceImproved,
    ActionRegression,
}

impl PredictModel {
    pub const ALL: [Self; 3] = [
        Self::AffordanceImproved,
        Self::Affordance,
        Self::ActionRegression,
    ];

    pub fn kind(self) -> ModelKind {
        match self {
            Self::Affordance | Self::AffordanceImproved => ModelKind::Affordance,
            Self::ActionRegression => ModelKind::ActionRegression,
        }
    }

    /// The folder under the data folder that holds its `best.safetensors`.
    pub fn folder(self) -> &'static str {
        match self {
            Self::AffordanceImproved => "affordance_improved",
            kind => kind.kind().name(),
        }
    }
}

/// Which image the camera view shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CameraImage {
    Rgb,
    Depth,
    Mask,
}

pub struct LabelPanel {
    pub session: Option<LabelSession>,
    error: Option<String>,
    camera_texture: TextureSlot,
    heatmap_textures: Vec<TextureSlot>,
    scene: SceneView,
    pub zoom: f32,
    pub image: CameraImage,
    /// Simulated seconds per real second while the robot moves.
    pub speed: f32,
    pub animate: bool,
    last_event: Option<LabelEvent>,
    /// Failed attempts on the scene shown now (a failed grasp brings the same scene back).
    failures_on_scene: usize,
    prediction: Option<(AffordancePrediction, String)>,
    predicted: Option<ImageGrasp>,
    model: PredictModel,
    /// Checkpoint to predict with; empty means `<data>/<model>/best.safetensors`.
    pub checkpoint: String,
    data_dir: PathBuf,
    camera_dirty: bool,
    pending_command: Option<LabelCommand>,
    pending_predict: bool,
    pending_use: Option<ImageGrasp>,
    /// The heat-map textures need the current prediction uploaded.
    heatmaps_dirty: bool,
    /// An undo asked for and not yet confirmed: the saved label (object, index) it would remove.
    confirm_undo: Option<(String, usize)>,
    /// A prediction running on its worker.
    predicting: Option<PredictionJob>,
    /// Width of the controls panel (points), kept between runs; None: 40 % of the window.
    pub side_width: Option<f32>,
    /// The camera image takes the controls panel's width (else `zoom`).
    pub fit_camera: bool,
    /// The scene and camera views take all their room; off by default on a software renderer,
    /// which then paints at most [`SOFTWARE_VIEW_PIXELS`] of scene view and a 4x camera image.
    pub full_size_views: bool,
    /// The chosen heat map blended over the RGB camera image, and how strongly.
    pub overlay: bool,
    pub overlay_alpha: f32,
    /// The rotation bin shown over the camera image (None: the winning bin).
    overlay_bin: Option<usize>,
    /// The shown overlay's values in the camera frame, for the readout under the pointer.
    overlay_values: Option<Vec<Option<f32>>>,
    /// The scene at the end of the last lift and when it ended: shown a moment before the next.
    lifted: Option<(crate::scene::SceneSnapshot, std::time::Instant)>,
    /// The camera pixel clicked this frame.
    clicked: Option<(u32, u32)>,
}

/// A prediction on its worker: where the result comes, the checkpoint, and the scene it is for.
struct PredictionJob {
    result: std::sync::mpsc::Receiver<Result<Prediction, String>>,
    path: PathBuf,
    scene: (Option<u64>, usize),
}

/// What identifies the scene a prediction is for: its seed and how many labels exist.
fn scene_key(session: &LabelSession) -> (Option<u64>, usize) {
    (session.scene_seed(), session.labels().total())
}

impl LabelPanel {
    /// A label panel saving to `labels_dir`; "predict" reads `<data_dir>/<model>/best.safetensors`
    /// unless a checkpoint is typed in.
    pub fn new(
        device: Arc<RenderDevice>,
        labels_dir: PathBuf,
        data_dir: PathBuf,
        object_set: Option<PathBuf>,
        physics: PhysicsParams,
        assets_dir: PathBuf,
    ) -> Self {
        let (session, error) =
            match open_session(&device, labels_dir, object_set, physics, &assets_dir) {
                Ok(s) => (Some(s), None),
                Err(e) => (None, Some(e)),
            };
        Self {
            session,
            error,
            camera_texture: TextureSlot::default(),
            heatmap_textures: (0..ROTATION_BINS).map(|_| TextureSlot::default()).collect(),
            scene: SceneView::default(),
            zoom: 4.0,
            image: CameraImage::Rgb,
            speed: 1.0,
            animate: true,
            last_event: None,
            prediction: None,
            predicted: None,
            model: PredictModel::AffordanceImproved,
            checkpoint: String::new(),
            data_dir,
            camera_dirty: true,
            pending_command: None,
            pending_predict: false,
            pending_use: None,
            heatmaps_dirty: false,
            confirm_undo: None,
            predicting: None,
            failures_on_scene: 0,
            side_width: None,
            fit_camera: true,
            full_size_views: !device.is_software(),
            overlay: true,
            overlay_alpha: 0.7,
            overlay_bin: None,
            overlay_values: None,
            lifted: None,
            clicked: None,
        }
    }

    /// Applies a command to the session (the GUI's clicks and keys end up here).
    /// An undo removes a saved label and its image, so it asks first: the first undo shows which
    /// label it would remove, a second one removes it, any other command keeps it.
    pub fn apply(&mut self, command: LabelCommand) {
        let Some(session) = self.session.as_mut() else {
            return;
        };
        let asked = self.confirm_undo.take();
        if matches!(command, LabelCommand::Undo) && asked.is_none() {
            self.confirm_undo = session.undo_target();
            return;
        }
        match session.apply(command) {
            Ok(Some(event)) => {
                // Something happened after the error: the status says what, the log keeps both.
                self.error = None;
                if !matches!(event, LabelEvent::Started) {
                    self.camera_dirty = true;
                    self.prediction = None;
                    self.predicted = None;
                }
                if matches!(event, LabelEvent::Started) && !self.animate {
                    let r = session.apply(LabelCommand::Skip);
                    self.note(r);
                    return;
                }
                self.record(event);
            }
            Ok(None) => {}
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// Keeps the last event and counts failed attempts on the scene shown.
    fn record(&mut self, event: LabelEvent) {
        // Whatever happened, an undo asked for before names a label that may no longer be the
        // newest: it must be asked for again.
        self.confirm_undo = None;
        if matches!(event, LabelEvent::Started) {
            // A new grasp plays: the last lift's scene gives way to it.
            self.lifted = None;
        }
        match &event {
            LabelEvent::Failed { .. } => self.failures_on_scene += 1,
            LabelEvent::Started => {}
            _ => self.failures_on_scene = 0,
        }
        self.last_event = Some(event);
    }

    /// What the banner over the camera image says about the last attempt, and whether it
    /// succeeded: `None` before the first attempt and while the robot moves.
    pub fn outcome_banner(&self) -> Option<(String, bool)> {
        match self.last_event.as_ref()? {
            LabelEvent::Saved { object, index } => {
                Some((format!("lifted {object}: label {} saved", index + 1), true))
            }
            LabelEvent::Failed { reason } => Some((
                format!(
                    "attempt {} on this scene failed ({reason}): place another grasp",
                    self.failures_on_scene
                ),
                false,
            )),
            LabelEvent::AllDone => Some(("every label is done".into(), true)),
            LabelEvent::Undone { object, index } => {
                Some((format!("removed label {object} {}", index + 1), true))
            }
            LabelEvent::Chosen { .. } | LabelEvent::Started => None,
        }
    }

    fn note(&mut self, r: Result<Option<LabelEvent>, crate::labeling::session::SessionError>) {
        match r {
            Ok(Some(e)) => {
                self.camera_dirty = true;
                self.error = None;
                if !matches!(e, LabelEvent::Started) {
                    // A new scene (or the same one reset): the old prediction is not about it.
                    self.prediction = None;
                    self.predicted = None;
                }
                self.record(e);
            }
            Ok(None) => {}
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// The saved label an unconfirmed undo would remove.
    pub fn undo_awaiting_confirmation(&self) -> Option<&(String, usize)> {
        self.confirm_undo.as_ref()
    }

    pub fn last_event(&self) -> Option<&LabelEvent> {
        self.last_event.as_ref()
    }

    pub fn status(&self) -> String {
        if let Some(e) = &self.error {
            return format!("error: {e}");
        }
        match &self.session {
            Some(s) if s.is_running() => {
                format!("{} - the robot is trying the grasp (S skips)", s.progress())
            }
            Some(s) if s.message.is_empty() => s.progress(),
            Some(s) => format!("{} - {}", s.progress(), s.message),
            None => "no labeling session".into(),
        }
    }

    /// Puts `text` in the session's status message.
    fn session_message(&mut self, text: String) {
        if let Some(s) = self.session.as_mut() {
            s.message = text;
        }
    }

    /// The last error (a failed prediction, a session that did not open).
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    /// The grasp the last prediction proposed.
    pub fn predicted(&self) -> Option<ImageGrasp> {
        self.predicted
    }

    /// Whether a prediction is running on its worker.
    pub fn is_predicting(&self) -> bool {
        self.predicting.is_some()
    }

    /// Places the oracle's best grasp on the current scene and confirms it (the robot tries it, with
    /// the animation when it is on): a demonstration, and a way to time the animation.
    pub fn try_oracle_grasp(&mut self) {
        let Some(session) = self.session.as_ref() else {
            return;
        };
        let Some(best) = crate::policy::oracle_planner::candidates(
            session.observation(),
            session.camera(),
            1,
            &session.gripper(),
        )
        .first()
        .map(|c| c.grasp) else {
            self.error = Some("the oracle finds no grasp on this scene".into());
            return;
        };
        self.pending_use = Some(best);
    }

    /// Asks for a prediction of the current scene (it starts with the next frame).
    pub fn request_prediction(&mut self) {
        self.pending_predict = true;
    }

    /// Reloads the session's labels when they live in `dir` (the dataset view removed one there),
    /// so a later save cannot write back the removed label.
    pub fn reload_labels_from(&mut self, dir: &std::path::Path) {
        let Some(session) = self.session.as_mut() else {
            return;
        };
        let same = match (dir.canonicalize(), session.out_dir().canonicalize()) {
            (Ok(a), Ok(b)) => a == b,
            _ => dir == session.out_dir(),
        };
        if !same {
            return;
        }
        self.confirm_undo = None;
        self.prediction = None;
        self.predicted = None;
        self.camera_dirty = true;
        if let Err(e) = session.reload_labels() {
            self.error = Some(e.to_string());
        }
    }

    /// Starts a prediction of the current scene on a worker thread (the window keeps drawing).
    fn start_prediction(&mut self) {
        let Some(session) = &self.session else { return };
        if self.predicting.is_some() {
            return;
        }
        let path = chosen_checkpoint(&self.checkpoint, self.model.folder(), &self.data_dir);
        let image = session.observation().rgb_image();
        let height_mm = session.observation().height_image(session.camera());
        let kind = self.model.kind();
        let (tx, rx) = std::sync::mpsc::channel();
        let job_path = path.clone();
        let job = move || {
            let result = Net::load(kind, &job_path, &candle_core::Device::Cpu)
                .map_err(|e| e.to_string())
                .and_then(|(net, _)| {
                    let frame =
                        crate::learning::model::input::Frame::with_height(&image, &height_mm);
                    predict(&net, frame, &[]).map_err(|e| e.to_string())
                });
            let _ = tx.send(result);
        };
        match spawn_low_priority("predict", job) {
            Ok(_) => {
                self.predicting = Some(PredictionJob {
                    result: rx,
                    path,
                    scene: scene_key(session),
                });
                self.session_message("predicting...".into());
            }
            Err(e) => self.error = Some(format!("cannot start the prediction thread: {e}")),
        }
    }

    /// Takes a finished prediction; one made for a scene that has changed since is dropped.
    fn poll_prediction(&mut self) {
        let Some(job) = &self.predicting else { return };
        let result = match job.result.try_recv() {
            Ok(r) => r,
            Err(std::sync::mpsc::TryRecvError::Empty) => return,
            Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                Err("the prediction thread stopped without a result".into())
            }
        };
        let job = self.predicting.take().expect("a job");
        if self.session.as_ref().map(scene_key) != Some(job.scene) {
            self.session_message("the scene changed during the prediction; predict again".into());
            return;
        }
        match result {
            Ok(p) => {
                self.error = None;
                self.session_message(format!("predicted with {}", job.path.display()));
                self.predicted = Some(p.grasp);
                self.prediction = p.heatmaps.map(|h| (h, job.path.display().to_string()));
                self.overlay_bin = None;
                self.heatmaps_dirty = true;
                self.camera_dirty = true;
            }
            Err(e) => self.error = Some(e),
        }
    }

    pub fn ui(&mut self, ui: &mut egui::Ui) {
        self.poll_prediction();
        if self.predicting.is_some() {
            ui.ctx()
                .request_repaint_after(std::time::Duration::from_millis(50));
        }
        let Some(session) = self.session.as_mut() else {
            ui.label(self.error.clone().unwrap_or_default());
            return;
        };
        // Animation: real time by default, scaled by the speed control; frames up to 0.25 s long (a
        // software rasteriser paints 4-8 a second) still advance in real time, only more coarsely.
        if session.is_running() {
            let dt = ui.input(|i| i.stable_dt).min(0.25);
            let steps = ((dt * self.speed * 240.0).round() as usize).max(1);
            let r = session.tick(steps);
            self.note(r);
            ui.ctx().request_repaint();
        }
        for command in camera_key_commands(ui.ctx()) {
            self.apply(command);
        }
        if let Some(scene) = self
            .session
            .as_mut()
            .and_then(LabelSession::take_lifted_scene)
        {
            self.lifted = Some((scene, std::time::Instant::now()));
        }
        if let Some((_, since)) = &self.lifted {
            if since.elapsed() > LIFT_SHOWN_FOR {
                self.lifted = None;
            } else {
                ui.ctx().request_repaint_after(LIFT_SHOWN_FOR);
            }
        }
        let side = side_panel("label controls", ui, self.side_width, 0.4, (320.0, 1200.0)).show(
            ui,
            |ui| {
                egui::ScrollArea::vertical()
                    .id_salt("label controls scroll")
                    .show(ui, |ui| self.controls_ui(ui));
            },
        );
        self.side_width = Some(side.response.rect.width());
        egui::CentralPanel::default()
            .frame(bare(egui::Frame::central_panel(ui.style())))
            .show(ui, |ui| self.scene_ui(ui));
        if let Some((x, y)) = self.clicked.take() {
            self.apply(LabelCommand::SetPixel { x, y });
        }
        if let Some(c) = self.pending_command.take() {
            self.apply(c);
        }
        if std::mem::take(&mut self.pending_predict) {
            self.start_prediction();
        }
        if let Some(g) = self.pending_use.take() {
            self.apply(LabelCommand::SetPixel {
                x: g.x.round().max(0.0) as u32,
                y: g.y.round().max(0.0) as u32,
            });
            let turns = (g.angle_deg / 22.5).round() as usize;
            for _ in 0..turns {
                self.apply(LabelCommand::RotateClockwise);
            }
            self.apply(LabelCommand::Confirm);
        }
    }

    /// The rotation bin the overlay shows: the one chosen in the strip, else the winning one.
    fn overlay_bin(&self) -> Option<usize> {
        let (p, _) = self.prediction.as_ref()?;
        Some(self.overlay_bin.unwrap_or(p.bin))
    }

    /// The camera image as shown: RGB, depth or mask, with the chosen heat map blended over RGB.
    fn camera_image(&mut self) -> Option<image::RgbImage> {
        let session = self.session.as_ref()?;
        let obs = session.observation();
        Some(match self.image {
            CameraImage::Rgb => {
                let rgb = obs.rgb_image();
                match (&self.prediction, self.overlay_bin()) {
                    (Some((p, _)), Some(bin)) if self.overlay => {
                        let top = strip_maximum(&p.heatmaps);
                        let in_camera = heatmap_in_camera_frame(
                            &p.heatmaps[bin],
                            p.width,
                            p.height,
                            bin_angle_deg(bin),
                            top,
                        );
                        let blended =
                            heatmap_over_camera(&rgb, &in_camera, top, self.overlay_alpha);
                        self.overlay_values = Some(in_camera);
                        blended
                    }
                    _ => {
                        self.overlay_values = None;
                        rgb
                    }
                }
            }
            CameraImage::Depth => {
                self.overlay_values = None;
                obs.depth_image()
            }
            CameraImage::Mask => {
                self.overlay_values = None;
                obs.mask_color_image()
            }
        })
    }

    /// The left side: progress, the outcome banner, the camera view (fitted to the panel), the
    /// readout and key legend, the view controls, the object to label next and the prediction tools.
    fn controls_ui(&mut self, ui: &mut egui::Ui) {
        let banner = self.outcome_banner();
        if self.camera_dirty {
            if let Some(img) = self.camera_image() {
                self.camera_texture.set_rgb(ui.ctx(), "camera", &img, true);
            }
            self.camera_dirty = false;
        }
        let Some(session) = self.session.as_ref() else {
            return;
        };
        let (w, h) = (session.observation().width, session.observation().height);
        let pending = session.pending();
        let running = session.is_running();
        ui.heading(session.progress());
        // The last attempt's outcome, unmistakable: green for a saved label, red for a failure,
        // numbered so a repeated failure reads as a new attempt.
        let (text, fill) = match &banner {
            Some((text, true)) => (text.clone(), Color32::from_rgb(30, 120, 50)),
            Some((text, false)) => (text.clone(), Color32::from_rgb(150, 35, 35)),
            None if running => (
                "the robot is trying the grasp".into(),
                Color32::from_gray(60),
            ),
            None => (
                "place a grasp and press Q or Enter".into(),
                Color32::from_gray(60),
            ),
        };
        egui::Frame::new()
            .fill(fill)
            .inner_margin(6.0)
            .corner_radius(4.0)
            .show(ui, |ui| {
                ui.colored_label(Color32::WHITE, egui::RichText::new(text).strong());
            });
        // The camera view takes the panel's width (whole screen points per pixel, 2 to 8; on a
        // software renderer at most 4, since every painted pixel costs), or the zoom chosen by hand.
        let most = if self.full_size_views { 8.0 } else { 4.0 };
        let fit = ((ui.available_width() - 4.0) / w as f32)
            .floor()
            .clamp(2.0, most);
        if self.fit_camera {
            // The slider shows the fitted zoom, so unticking "fit" starts from what is on screen.
            self.zoom = fit;
        }
        let zoom = self.zoom;
        let mut hovered = None;
        if let Some(t) = self.camera_texture.get() {
            // The prediction in green under the grasp being placed in red: both stay visible.
            let shown: Vec<_> = (self.predicted.map(|g| (g, Color32::GREEN)).into_iter())
                .chain(pending.map(|g| (g, Color32::from_rgb(255, 60, 60))))
                .collect();
            let r = camera_view(ui, t, [w, h], zoom, &shown);
            self.clicked = r.clicked;
            hovered = r.hovered;
        }
        match pending {
            Some(g) => ui.monospace(format!(
                "grasp pixel ({:.0}, {:.0}), angle {:.1} deg",
                g.x, g.y, g.angle_deg
            )),
            None => ui.monospace("click the image to place a grasp"),
        };
        // The line is always there while an overlay is shown, so the controls below do not jump
        // as the pointer enters and leaves the image.
        if let Some(values) = &self.overlay_values {
            ui.monospace(match hovered {
                Some((x, y)) => match values.get((y * w + x) as usize).copied().flatten() {
                    Some(v) => format!("heat map {v:.3} at ({x}, {y})"),
                    None => format!("({x}, {y}) is outside this rotation's image"),
                },
                None => "point at the image to read the heat map".to_string(),
            });
        }
        ui.label(
            "Keys: click = grasp point | A = 22.5 deg counter-clockwise | D = clockwise | \
             Q / Enter = try it | Esc = clear | Backspace = undo (asks first) | S = skip animation",
        );
        ui.horizontal_wrapped(|ui| {
            ui.checkbox(&mut self.fit_camera, "fit")
                .on_hover_text("the camera image takes the panel's width");
            ui.add_enabled(
                !self.fit_camera,
                egui::Slider::new(&mut self.zoom, 2.0..=8.0).text("zoom"),
            );
            let before = self.image;
            ui.selectable_value(&mut self.image, CameraImage::Rgb, "RGB");
            ui.selectable_value(&mut self.image, CameraImage::Depth, "depth");
            ui.selectable_value(&mut self.image, CameraImage::Mask, "mask");
            if before != self.image {
                self.camera_dirty = true;
            }
        });
        ui.horizontal_wrapped(|ui| {
            ui.checkbox(&mut self.full_size_views, "full-size views")
                .on_hover_text(
                    "the scene and camera views take all the room they have; off by default on a \
                 software renderer, where every painted pixel costs CPU time (about 0.1 s a \
                 frame per million pixels on a 2-core machine)",
                );
            ui.checkbox(&mut self.animate, "animate");
            ui.add(
                egui::Slider::new(&mut self.speed, 0.25..=8.0)
                    .logarithmic(true)
                    .text("speed"),
            );
        });
        self.object_chooser(ui);
        if let Some((object, index)) = self.confirm_undo.clone() {
            ui.colored_label(
                Color32::from_rgb(255, 170, 40),
                format!(
                    "Remove the saved label {object} {} and its image? Backspace again removes \
                     it; any other labeling key keeps it.",
                    index + 1
                ),
            );
            ui.horizontal(|ui| {
                if ui.button("remove it").clicked() {
                    self.pending_command = Some(LabelCommand::Undo);
                }
                if ui.button("keep it").clicked() {
                    self.confirm_undo = None;
                }
            });
        }
        ui.separator();
        ui.horizontal_wrapped(|ui| {
            ui.label("predict with");
            for model in PredictModel::ALL {
                ui.selectable_value(&mut self.model, model, model.folder().replace('_', " "));
            }
            if ui.button("predict").clicked() {
                self.pending_predict = true;
            }
            if let Some(g) = self.predicted
                && ui
                    .button("try prediction")
                    .on_hover_text("the robot executes the predicted grasp (green)")
                    .clicked()
            {
                self.pending_use = Some(g);
            }
        });
        checkpoint_field(
            ui,
            &mut self.checkpoint,
            (ui.available_width() - 90.0).max(120.0),
        );
        if self.prediction.is_some() {
            ui.horizontal_wrapped(|ui| {
                let before = (self.overlay, self.overlay_alpha);
                ui.checkbox(&mut self.overlay, "heat map over the camera image");
                ui.add(egui::Slider::new(&mut self.overlay_alpha, 0.1..=1.0).text("opacity"));
                if before != (self.overlay, self.overlay_alpha) {
                    self.camera_dirty = true;
                }
            });
        }
    }

    /// "label next": every object with its count; a click moves to that object's next scene.
    fn object_chooser(&mut self, ui: &mut egui::Ui) {
        let Some(session) = self.session.as_ref() else {
            return;
        };
        let current = session.current_object().map(str::to_string);
        let per_object = session.per_object();
        let choices: Vec<(usize, String, usize)> = (session.objects().iter().enumerate())
            .map(|(k, name)| (k, name.clone(), session.labels().count(name)))
            .collect();
        let running = session.is_running();
        ui.horizontal_wrapped(|ui| {
            ui.label("label next:");
            for (k, name, count) in choices {
                let text = format!("{name} {count}/{per_object}");
                let chosen = current.as_deref() == Some(name.as_str());
                let open = count < per_object && !running;
                if ui
                    .add_enabled(open || chosen, egui::Button::selectable(chosen, text))
                    .clicked()
                    && !chosen
                {
                    self.pending_command = Some(LabelCommand::ChooseObject { index: k });
                }
            }
        });
    }

    /// The right side: the scene view filling the space (the planned or running grasp drawn in
    /// it), its buttons, and the prediction's heat maps.
    fn scene_ui(&mut self, ui: &mut egui::Ui) {
        let strip_height = if self.prediction.is_some() {
            190.0
        } else {
            0.0
        };
        let Some(session) = self.session.as_mut() else {
            return;
        };
        let wanted = Vec2::new(
            ui.available_width().max(200.0),
            (ui.available_height() - 40.0 - strip_height).max(200.0),
        );
        let size = budgeted_size(
            wanted,
            (!self.full_size_views).then_some(SOFTWARE_VIEW_PIXELS),
        );
        // Just after a lift the scene at its end (the object held at home) stays a moment; the
        // planned grasps are drawn only while nothing moves.
        let snapshot = match &self.lifted {
            Some((scene, _)) => scene.clone(),
            None => session.scene_snapshot(),
        };
        let still = !session.is_running() && self.lifted.is_none();
        let grasps: Vec<_> = (self.predicted.into_iter().map(|g| (g, Color32::GREEN)))
            .chain(
                session
                    .pending()
                    .map(|g| (g, Color32::from_rgb(255, 60, 60))),
            )
            .filter(|_| still)
            .filter_map(|(g, c)| {
                let world = session
                    .observation()
                    .world_grasp(session.camera(), &g)
                    .ok()?;
                Some((world, c))
            })
            .collect();
        let gripper = session.gripper();
        self.scene.ui(
            ui,
            session.renderer_mut(),
            &snapshot,
            size,
            Some((&gripper, &grasps)),
        );
        ui.horizontal_wrapped(|ui| {
            if ui.button("reset view").clicked() {
                self.scene.reset();
            }
            if ui.button("confirm (Enter)").clicked() {
                self.clicked = None;
                self.pending_command = Some(LabelCommand::Confirm);
            }
            if ui.button("skip animation (S)").clicked() {
                self.pending_command = Some(LabelCommand::Skip);
            }
            if ui.button("undo (Backspace)").clicked() {
                self.pending_command = Some(LabelCommand::Undo);
            }
            ui.label("drag: orbit | right-drag: pan | scroll: zoom at the pointer");
        });
        self.heatmap_strip(ui);
    }

    fn heatmap_strip(&mut self, ui: &mut egui::Ui) {
        let Some((p, source)) = &self.prediction else {
            return;
        };
        ui.separator();
        let top = strip_maximum(&p.heatmaps);
        let shown_bin = self.overlay_bin().unwrap_or(p.bin);
        ui.label(format!(
            "affordance maps of {source}: best bin {} ({} deg), value {:.3}; click a map to show it \
             over the camera image",
            p.bin,
            bin_angle_deg(p.bin),
            p.affordance
        ));
        let hover = ui.ctx().pointer_hover_pos();
        let upload = std::mem::take(&mut self.heatmaps_dirty);
        let tile = ((ui.available_width() - 8.0 * 10.0) / 8.0).clamp(64.0, 128.0);
        let mut chosen = None;
        egui::ScrollArea::horizontal()
            .id_salt("label heat maps")
            .show(ui, |ui| {
                ui.horizontal(|ui| {
                    for k in 0..ROTATION_BINS {
                        if upload {
                            let img = viridis_image(&p.heatmaps[k], p.width, p.height, 0.0, top);
                            self.heatmap_textures[k].set_rgb(
                                ui.ctx(),
                                &format!("heatmap {k}"),
                                &img,
                                true,
                            );
                        }
                        let Some(t) = self.heatmap_textures[k].get() else {
                            continue;
                        };
                        ui.vertical(|ui| {
                            let r = ui.add(
                                egui::Image::new((t.id(), Vec2::splat(tile)))
                                    .sense(egui::Sense::click()),
                            );
                            if k == p.bin {
                                // The winning bin is framed in white, the one shown over the camera
                                // image (when another) in orange.
                                ui.painter().rect_stroke(
                                    r.rect.expand(2.0),
                                    0.0,
                                    egui::Stroke::new(2.0, Color32::WHITE),
                                    egui::StrokeKind::Outside,
                                );
                            } else if k == shown_bin {
                                ui.painter().rect_stroke(
                                    r.rect.expand(2.0),
                                    0.0,
                                    egui::Stroke::new(2.0, Color32::from_rgb(255, 160, 40)),
                                    egui::StrokeKind::Outside,
                                );
                            }
                            if r.clicked() {
                                chosen = Some(k);
                            }
                            let mark = if k == p.bin { " best" } else { "" };
                            ui.label(format!("{} deg{mark}", bin_angle_deg(k)));
                            if let Some(pos) = hover.filter(|pos| r.rect.contains(*pos)) {
                                let x = (((pos.x - r.rect.min.x) / tile * p.width as f32) as u32)
                                    .min(p.width - 1);
                                let y = (((pos.y - r.rect.min.y) / tile * p.height as f32) as u32)
                                    .min(p.height - 1);
                                let v = p.heatmaps[k]
                                    .get((y * p.width + x) as usize)
                                    .copied()
                                    .unwrap_or(0.0);
                                ui.label(format!("{v:.3} at ({x}, {y})"));
                            }
                        });
                    }
                });
            });
        colour_bar(ui, top, (tile * 4.0).min(400.0));
        if let Some(k) = chosen {
            self.overlay_bin = Some(k);
            self.overlay = true;
            self.camera_dirty = true;
        }
    }
}

/// How long the scene at the end of a successful lift stays in the scene view.
const LIFT_SHOWN_FOR: std::time::Duration = std::time::Duration::from_millis(1200);

fn open_session(
    device: &RenderDevice,
    labels_dir: PathBuf,
    object_set: Option<PathBuf>,
    physics: PhysicsParams,
    assets_dir: &std::path::Path,
) -> Result<LabelSession, String> {
    let dir = object_set.unwrap_or_else(|| ObjectSet::shipped_dir(assets_dir));
    let set = ObjectSet::open(&dir).map_err(|e| e.to_string())?;
    let names = set.names_in(Split::Train).map_err(|e| e.to_string())?;
    let models = names
        .iter()
        .map(|n| set.load(n))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| e.to_string())?;
    let workcell = Workcell::load(assets_dir).map_err(|e| e.to_string())?;
    let sim = Sim::with_physics(workcell, models, physics).map_err(|e| e.to_string())?;
    let renderer = Renderer::new(device.clone());
    LabelSession::new(
        sim,
        renderer,
        names,
        crate::evaluation::protocol::LABELS_PER_OBJECT,
        labels_dir,
    )
    .map_err(|e| e.to_string())
}
