//! The desktop app (the only module that names egui/eframe): label, train and evaluate in one window
//! over the headless core. Long work runs on worker threads; panels poll channels and draw.

mod camera_view;
mod checkpoint_field;
mod colour_bar;
mod dataset_panel;
mod eval_panel;
mod label_panel;
mod layout;
mod message_log;
mod scene_view;
mod texture;
mod train_panel;
mod window_state;

pub use camera_view::{CAMERA_VIEW_LABEL, camera_key_commands};
pub use dataset_panel::DatasetPanel;
pub use eval_panel::EvalPanel;
pub use label_panel::LabelPanel;
pub use message_log::{Entry, Level, MessageLog};
pub use scene_view::SOFTWARE_VIEW_PIXELS;
pub use train_panel::TrainPanel;
pub use window_state::{WindowState, default_path as window_state_path};

use std::path::PathBuf;
use std::sync::Arc;

use crate::render::{Gpu, RenderDevice};

pub use crate::cli::Tab;

/// Options of a window.
#[derive(Debug, Clone)]
pub struct AppOptions {
    pub tab: Tab,
    pub labels_dir: PathBuf,
    pub data_dir: PathBuf,
    pub object_set: Option<PathBuf>,
    /// Save a screenshot here after `screenshot_after_frames` frames, then close (CI).
    pub screenshot: Option<PathBuf>,
    pub screenshot_after_frames: u32,
    /// Write the UI thread's work per frame (ms, one a line) here when the window closes.
    pub frame_times: Option<PathBuf>,
    /// Start training as soon as the window opens (train mode).
    pub start_training: bool,
    /// Start the evaluation as soon as the window opens (eval mode).
    pub start_eval: bool,
    /// Predict on the first label scene as soon as the window opens (label mode).
    pub predict_on_start: bool,
    /// Let the robot try the oracle's best grasp on the first label scene at once (label mode).
    pub oracle_grasp_on_start: bool,
    /// The window's inner size (points); None: the remembered size, else 1280 x 800.
    pub window_size: Option<[f32; 2]>,
    /// Where the window remembers its size, tab and panel layout; None: nothing is remembered.
    pub state_file: Option<PathBuf>,
    /// Draw the camera images and scene views with the CPU rasteriser instead of eframe's wgpu
    /// device (the window itself is still painted by wgpu).
    pub cpu_renderer: bool,
    /// The physics recipe of the label and eval panels' simulations.
    pub physics: crate::sim::PhysicsParams,
    /// The workcell's asset folder (and the shipped objects' parent).
    pub assets_dir: PathBuf,
}

impl AppOptions {
    /// Options for `tab` over `labels_dir` and `data_dir`, with nothing else asked for.
    pub fn new(tab: Tab, labels_dir: PathBuf, data_dir: PathBuf) -> Self {
        Self {
            tab,
            labels_dir,
            data_dir,
            object_set: None,
            screenshot: None,
            screenshot_after_frames: 30,
            frame_times: None,
            start_training: false,
            start_eval: false,
            predict_on_start: false,
            oracle_grasp_on_start: false,
            window_size: None,
            state_file: None,
            cpu_renderer: false,
            physics: Default::default(),
            assets_dir: crate::scene::object_set::built_in_assets_dir(),
        }
    }
}

/// The window's state: one panel per tab and a status line.
pub struct App {
    tab: Tab,
    pub label: LabelPanel,
    pub train: TrainPanel,
    pub eval: EvalPanel,
    pub dataset: DatasetPanel,
    options: AppOptions,
    /// What is remembered between runs (updated each frame, written on exit).
    state: WindowState,
    frames: u32,
    screenshot_requested: bool,
    frame_times_ms: Vec<f64>,
    /// Wall time between the starts of successive frames (ms): the whole frame as a user sees it.
    frame_intervals_ms: Vec<f64>,
    last_frame_start: Option<std::time::Instant>,
    /// Every status the panels reported, newest last.
    pub log: MessageLog,
    show_log: bool,
    /// The tab drawn last frame (a switch to the dataset view reloads it).
    shown_tab: Tab,
}

impl App {
    /// The app drawing its camera images and scene views on `device` (eframe's wgpu device in
    /// the desktop app; any device in tests).
    pub fn new(device: impl Into<RenderDevice>, options: AppOptions) -> Self {
        let device = Arc::new(device.into());
        let tab = options.tab;
        let mut app = Self {
            tab: options.tab,
            label: LabelPanel::new(
                device.clone(),
                options.labels_dir.clone(),
                options.data_dir.clone(),
                options.object_set.clone(),
                options.physics.clone(),
                options.assets_dir.clone(),
            ),
            train: TrainPanel::new(options.labels_dir.clone(), options.data_dir.clone()),
            eval: EvalPanel::new(
                device,
                options.data_dir.clone(),
                options.object_set.clone(),
                options.physics.clone(),
                options.assets_dir.clone(),
            ),
            dataset: DatasetPanel::new(options.labels_dir.clone()),
            state: WindowState::default(),
            options,
            frames: 0,
            screenshot_requested: false,
            frame_times_ms: Vec::new(),
            frame_intervals_ms: Vec::new(),
            last_frame_start: None,
            log: MessageLog::default(),
            show_log: false,
            shown_tab: tab,
        };
        if let Some(path) = app.options.state_file.clone() {
            let (state, note) = WindowState::load(&path);
            if let Some(note) = note {
                app.log
                    .observe("app", &format!("error: {note}"), message_log::now_utc_s());
            }
            app.apply_state(state);
        }
        if app.options.start_training {
            app.train.start();
        }
        if app.options.start_eval {
            app.eval.start();
        }
        if app.options.predict_on_start {
            app.label.request_prediction();
        }
        if app.options.oracle_grasp_on_start {
            app.label.try_oracle_grasp();
        }
        app
    }

    /// Takes the remembered layout.
    fn apply_state(&mut self, state: WindowState) {
        if let Some(w) = state.label_side_width {
            self.label.side_width = Some(w);
        }
        if let Some(fit) = state.label_fit_camera {
            self.label.fit_camera = fit;
        }
        if let Some(full) = state.label_full_size_views {
            self.label.full_size_views = full;
        }
        if let Some(z) = state.label_zoom {
            self.label.zoom = z.clamp(2.0, 8.0);
        }
        if let Some(s) = state.label_speed {
            self.label.speed = s.clamp(0.25, 8.0);
        }
        if let Some(a) = state.overlay_alpha {
            self.label.overlay_alpha = a.clamp(0.1, 1.0);
        }
        if let Some(w) = state.eval_side_width {
            self.eval.side_width = Some(w);
        }
        self.state = state;
    }

    /// The layout as it stands, to remember.
    pub fn current_state(&self) -> WindowState {
        WindowState {
            size: self.state.size,
            label_side_width: self.label.side_width,
            label_fit_camera: Some(self.label.fit_camera),
            label_full_size_views: Some(self.label.full_size_views),
            label_zoom: Some(self.label.zoom),
            label_speed: Some(self.label.speed),
            overlay_alpha: Some(self.label.overlay_alpha),
            eval_side_width: self.eval.side_width,
        }
    }

    pub fn tab(&self) -> Tab {
        self.tab
    }

    /// Draws one frame into `ui` (the window's root, or a test harness).
    pub fn draw(&mut self, ui: &mut egui::Ui) {
        let start = std::time::Instant::now();
        if let Some(last) = self.last_frame_start.replace(start) {
            self.frame_intervals_ms
                .push((start - last).as_secs_f64() * 1e3);
        }
        // The panels leave their background to the window's clear colour (the same grey): on a software
        // rasteriser every filled pixel is shaded, and a full-window fill is most of a frame's cost.
        let style = ui.style().clone();
        let bare = layout::bare;
        egui::Panel::top("tabs")
            .frame(bare(egui::Frame::side_top_panel(&style)))
            .show(ui, |ui| {
                ui.horizontal(|ui| {
                    ui.heading("pickmap");
                    ui.separator();
                    ui.selectable_value(&mut self.tab, Tab::Label, "Label");
                    ui.selectable_value(&mut self.tab, Tab::Train, "Train");
                    ui.selectable_value(&mut self.tab, Tab::Eval, "Evaluate");
                    ui.selectable_value(&mut self.tab, Tab::Dataset, "Dataset");
                });
            });
        if self.tab != self.shown_tab {
            // The dataset view reads the folder afresh each time it is opened: the label panel may
            // have saved or removed labels meanwhile.
            if self.tab == Tab::Dataset {
                self.dataset.reload();
            }
            self.shown_tab = self.tab;
        }
        if let Some(rect) = ui.ctx().input(|i| i.viewport().inner_rect) {
            self.state.size = Some([rect.width(), rect.height()]);
        }
        let now = message_log::now_utc_s();
        self.log
            .observe(Tab::Label.source(), &self.label.status(), now);
        self.log
            .observe(Tab::Train.source(), &self.train.status(), now);
        self.log
            .observe(Tab::Eval.source(), &self.eval.status(), now);
        self.log
            .observe(Tab::Dataset.source(), &self.dataset.status(), now);
        egui::Panel::bottom("status")
            .frame(bare(egui::Frame::side_top_panel(&style)))
            .show(ui, |ui| {
                if self.show_log {
                    egui::ScrollArea::vertical()
                        .max_height(160.0)
                        .stick_to_bottom(true)
                        .show(ui, |ui| {
                            for e in self.log.entries() {
                                ui.label(entry_text(e, true));
                            }
                        });
                    ui.separator();
                }
                ui.horizontal(|ui| {
                    let label = format!("log ({})", self.log.len());
                    ui.toggle_value(&mut self.show_log, label);
                    if let Some(e) = self.log.newest_from(self.tab.source()) {
                        ui.label(entry_text(e, false));
                    }
                });
            });
        egui::CentralPanel::default()
            .frame(bare(egui::Frame::central_panel(&style)))
            .show(ui, |ui| match self.tab {
                Tab::Label => self.label.ui(ui),
                Tab::Train => self.train.ui(ui),
                Tab::Eval => self.eval.ui(ui),
                Tab::Dataset => self.dataset.ui(ui),
            });
        if self.dataset.take_changed() {
            self.label.reload_labels_from(&self.dataset.folder_path());
        }
        self.frames += 1;
        // The UI thread's own work per frame (what makes a window feel stuck), not the idle wait.
        self.frame_times_ms
            .push(start.elapsed().as_secs_f64() * 1e3);
    }

    fn handle_screenshot(&mut self, ctx: &egui::Context) {
        let Some(path) = self.options.screenshot.clone() else {
            return;
        };
        if self.frames >= self.options.screenshot_after_frames && !self.screenshot_requested {
            self.screenshot_requested = true;
            let ctx2 = ctx.clone();
            ctx.request_screenshot(move |image| {
                let rgba: Vec<u8> = image.pixels.iter().flat_map(|c| c.to_array()).collect();
                let [w, h] = image.size;
                let result =
                    image::RgbaImage::from_raw(w as u32, h as u32, rgba).map(|img| img.save(&path));
                match result {
                    Some(Ok(())) => println!("wrote {}", path.display()),
                    other => eprintln!("screenshot {} not written: {other:?}", path.display()),
                }
                ctx2.send_viewport_cmd(egui::ViewportCommand::Close);
            });
        }
        ctx.request_repaint();
    }

    /// The status line as shown: the newest message of the shown panel.
    pub fn status_line(&self) -> String {
        (self.log.newest_from(self.tab.source())).map_or(String::new(), |e| e.text.clone())
    }

    /// The median UI frame time so far (ms).
    pub fn median_frame_ms(&self) -> Option<f64> {
        let mut v = self.frame_times_ms.clone();
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied()
    }
}

/// A log entry as the status bar shows it: errors in red; with `stamped`, its time and panel first.
fn entry_text(e: &Entry, stamped: bool) -> egui::RichText {
    let text = if stamped {
        format!("{} {:<5} {}", e.time(), e.source, e.text)
    } else {
        e.text.clone()
    };
    let text = egui::RichText::new(text);
    match e.level {
        Level::Error => text.color(egui::Color32::from_rgb(255, 110, 90)),
        Level::Info => text,
    }
}

impl eframe::App for App {
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        visuals.panel_fill.to_normalized_gamma_f32()
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.draw(ui);
        let ctx = ui.ctx().clone();
        self.handle_screenshot(&ctx);
    }

    fn on_exit(&mut self) {
        if let Some(path) = &self.options.state_file
            && let Err(e) = self.current_state().save(path)
        {
            eprintln!("window layout not remembered in {}: {e}", path.display());
        }
        if let Some(path) = &self.options.frame_times {
            // work_ms: the UI thread's own work in `draw`; interval_ms: since the previous frame began
            // (empty for the first frame).
            let mut text = String::from("work_ms,interval_ms\n");
            for (i, t) in self.frame_times_ms.iter().enumerate() {
                let interval = i
                    .checked_sub(1)
                    .and_then(|k| self.frame_intervals_ms.get(k))
                    .map(|v| format!("{v:.3}"))
                    .unwrap_or_default();
                text.push_str(&format!("{t:.3},{interval}\n"));
            }
            if let Err(e) = std::fs::write(path, text) {
                eprintln!("frame times not written to {}: {e}", path.display());
            }
        }
    }
}

/// Opens the window (blocks until it closes).
pub fn run(options: AppOptions) -> Result<(), String> {
    let remembered = (options.state_file.as_deref())
        .and_then(|p| WindowState::load(p).0.size)
        .filter(|[w, h]| w.is_finite() && h.is_finite() && *w >= 400.0 && *h >= 300.0);
    let size = options
        .window_size
        .or(remembered)
        .unwrap_or([1280.0, 800.0]);
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size(size)
            .with_title("pickmap"),
        ..Default::default()
    };
    eframe::run_native(
        "pickmap",
        native,
        Box::new(move |cc| {
            let state = cc
                .wgpu_render_state
                .as_ref()
                .ok_or("eframe started without a wgpu device")?;
            // The project's renderer draws on eframe's own device unless the CPU is asked for.
            let gpu = Gpu::from_parts(
                Arc::new(state.device.clone()),
                Arc::new(state.queue.clone()),
                state.adapter.get_info(),
            );
            let device = if options.cpu_renderer {
                tracing::info!("camera images and scene views on the CPU (asked for)");
                RenderDevice::Cpu
            } else {
                RenderDevice::Gpu(gpu)
            };
            Ok(Box::new(App::new(device, options)))
        }),
    )
    .map_err(|e| e.to_string())
}
