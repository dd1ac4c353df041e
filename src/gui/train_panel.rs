//! The train panel: choose a model and options, start and stop training on a worker thread, and
//! watch the loss curves, the learning rate, a live heat map and the checkpoint status. Every run
//! writes a new folder `<data>/runs/<model>-<n>/`; the model in `<data>/<model>/` is replaced only
//! when the user asks for it and confirms.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::Receiver;
use std::thread::JoinHandle;

use egui::Vec2;
use egui_plot::{Legend, Line, Plot, Points, uniform_grid_spacer};

use super::colour_bar::colour_bar;
use super::texture::TextureSlot;
use crate::learning::model::ModelKind;
use crate::learning::model::input::ModelInput;
use crate::learning::train::{
    HeatmapPreview, TrainConfig, TrainError, TrainEvent, train_with_preview,
};
use crate::util::background::spawn_low_priority;
use crate::vision::colormap::{strip_maximum, viridis_image};
use crate::vision::plot::{HistoryPoint, TEST_COLOR, TRAIN_COLOR};

struct Running {
    events: Receiver<TrainEvent>,
    stop: Arc<AtomicBool>,
    worker: JoinHandle<Result<f64, TrainError>>,
}

pub struct TrainPanel {
    pub labels_dir: PathBuf,
    pub data_dir: PathBuf,
    pub model: ModelKind,
    pub augmentation: bool,
    /// The affordance network also sees the height above the tote floor (labels need height images).
    pub height_channel: bool,
    pub epochs: usize,
    pub seed: u64,
    running: Option<Running>,
    /// Epochs seen (of the running or the last run).
    pub history: Vec<HistoryPoint>,
    pub best: Option<(usize, f64)>,
    total_epochs: usize,
    heatmap: TextureSlot,
    /// The previewed test image with its label.
    test_image: TextureSlot,
    preview_image_dirty: bool,
    /// Test image whose 8 heat maps the worker sends after each epoch (shared with it).
    pub preview_index: Arc<AtomicUsize>,
    /// The last heat maps received.
    pub preview: Option<HeatmapPreview>,
    preview_dirty: bool,
    message: String,
    /// The folder of the running or the last run of this panel.
    pub run_dir: Option<PathBuf>,
    /// The user asked to replace `<data>/<model>/` with the last run and has not confirmed yet.
    confirm_replace: bool,
}

/// The files of a run that make up a model folder (what `eval` and the other panels read).
const MODEL_FILES: [&str; 4] = [
    "best.safetensors",
    "best.json",
    "history.csv",
    "loss_curve.png",
];

/// Makes the next run folder `<data>/runs/<model>-<n>/` (n from 001, the first not taken).
pub fn create_run_dir(data_dir: &Path, model: ModelKind) -> std::io::Result<PathBuf> {
    let runs = data_dir.join("runs");
    std::fs::create_dir_all(&runs)?;
    for n in 1..100_000 {
        let dir = runs.join(format!("{}-{n:03}", model.name()));
        match std::fs::create_dir(&dir) {
            Ok(()) => return Ok(dir),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
    Err(std::io::Error::other(format!(
        "no free run folder left in {}",
        runs.display()
    )))
}

impl TrainPanel {
    pub fn new(labels_dir: PathBuf, data_dir: PathBuf) -> Self {
        let model = ModelKind::Affordance;
        let mut p = Self {
            labels_dir,
            data_dir,
            model,
            augmentation: true,
            height_channel: false,
            epochs: model.default_epochs(),
            seed: 0,
            running: None,
            history: Vec::new(),
            best: None,
            total_epochs: 0,
            heatmap: TextureSlot::default(),
            test_image: TextureSlot::default(),
            preview_image_dirty: false,
            preview_index: Arc::new(AtomicUsize::new(0)),
            preview: None,
            preview_dirty: false,
            message: String::new(),
            run_dir: None,
            confirm_replace: false,
        };
        p.load_history();
        p
    }

    /// The model folder the other tabs and `eval` read: `<data>/<model>/`.
    pub fn model_dir(&self) -> PathBuf {
        self.data_dir.join(self.model.name())
    }

    /// Shows the last finished run of the chosen model (its history.csv), if there is one.
    pub fn load_history(&mut self) {
        let path = self.model_dir().join("history.csv");
        self.history = read_history(&path);
        self.total_epochs = self.history.len();
        self.best = None;
        self.message = if self.history.is_empty() {
            format!("no training history in {}", self.model_dir().display())
        } else {
            format!("showing {} ({} epochs)", path.display(), self.history.len())
        };
    }

    pub fn is_running(&self) -> bool {
        self.running.is_some()
    }

    pub fn start(&mut self) {
        if self.running.is_some() {
            return;
        }
        let run_dir = match create_run_dir(&self.data_dir, self.model) {
            Ok(d) => d,
            Err(e) => {
                self.message = format!(
                    "cannot make a run folder in {}: {e}",
                    self.data_dir.join("runs").display()
                );
                return;
            }
        };
        let config = TrainConfig {
            epochs: self.epochs,
            augmentation: self.augmentation,
            seed: self.seed,
            input: match self.height_channel && self.model == ModelKind::Affordance {
                true => ModelInput::RgbHeight,
                false => ModelInput::Rgb,
            },
            ..TrainConfig::homework(self.model, self.labels_dir.clone(), run_dir.clone())
        };
        let (tx, rx) = std::sync::mpsc::channel();
        let stop = Arc::new(AtomicBool::new(false));
        // Low priority: the window (and a software rasteriser painting it) stays smooth.
        let worker = {
            let stop = stop.clone();
            let preview = self.preview_index.clone();
            let job = move || train_with_preview(&config, &tx, &stop, Some(&preview));
            match spawn_low_priority("train", job) {
                Ok(w) => w,
                Err(e) => {
                    self.message = format!("cannot start the training thread: {e}");
                    return;
                }
            }
        };
        self.history.clear();
        self.best = None;
        self.total_epochs = self.epochs;
        self.message = format!(
            "training {} for {} epochs into {}",
            self.model.name(),
            self.epochs,
            run_dir.display()
        );
        self.run_dir = Some(run_dir);
        self.confirm_replace = false;
        self.running = Some(Running {
            events: rx,
            stop,
            worker,
        });
    }

    pub fn stop(&mut self) {
        if let Some(r) = &self.running {
            r.stop.store(true, Ordering::Relaxed);
            self.message = "stopping after this epoch".into();
        }
    }

    /// Takes one event of a training run (from the worker, or from a test).
    pub fn feed(&mut self, event: TrainEvent) {
        match event {
            TrainEvent::Started {
                train,
                test,
                failures,
            } => {
                self.message = format!("training on {train} samples, testing on {test}");
                if failures > 0 {
                    self.message += &format!(" ({failures} of them failed grasps)");
                }
            }
            TrainEvent::Epoch {
                epoch,
                train_loss,
                test_loss,
                learning_rate,
                saved,
                elapsed_s,
            } => {
                self.history.push(HistoryPoint {
                    epoch,
                    train_loss,
                    test_loss,
                    learning_rate,
                });
                if saved {
                    self.best = Some((epoch, test_loss));
                }
                self.message = format!(
                    "epoch {}/{}: train {train_loss:.5} test {test_loss:.5} ({elapsed_s:.0} s)",
                    epoch + 1,
                    self.total_epochs.max(epoch + 1)
                );
            }
            TrainEvent::Preview(p) => {
                self.preview = Some(p);
                self.preview_dirty = true;
                self.preview_image_dirty = true;
            }
            TrainEvent::Finished {
                best_epoch,
                best_test_loss,
            } => {
                self.message =
                    format!("finished: best epoch {best_epoch:?}, test loss {best_test_loss:.5}")
            }
            TrainEvent::Stopped { epoch } => self.message = format!("stopped before epoch {epoch}"),
        }
    }

    /// Drains the worker's events; joins it when it is done.
    pub fn poll(&mut self) {
        let Some(r) = &self.running else { return };
        let events: Vec<TrainEvent> = r.events.try_iter().collect();
        for e in events {
            self.feed(e);
        }
        if self
            .running
            .as_ref()
            .is_some_and(|r| r.worker.is_finished())
        {
            let r = self.running.take().expect("running");
            for e in r.events.try_iter().collect::<Vec<_>>() {
                self.feed(e);
            }
            match r.worker.join() {
                Ok(Ok(_)) => {}
                Ok(Err(e)) => self.message = format!("error: {e}"),
                Err(_) => self.message = "error: the training thread panicked".into(),
            }
        }
    }

    pub fn status(&self) -> String {
        self.message.clone()
    }

    /// The last run's checkpoint, once it has one and no run is going.
    pub fn finished_run_checkpoint(&self) -> Option<PathBuf> {
        if self.running.is_some() {
            return None;
        }
        let best = self.run_dir.as_ref()?.join("best.safetensors");
        best.is_file().then_some(best)
    }

    /// Copies the last run's model files over `<data>/<model>/` (each written atomically, the
    /// checkpoint first), after the user confirmed.
    pub fn replace_model_with_run(&mut self) -> Result<PathBuf, String> {
        self.confirm_replace = false;
        let run = (self.finished_run_checkpoint())
            .and_then(|p| p.parent().map(Path::to_path_buf))
            .ok_or_else(|| "no finished run with a checkpoint to use".to_string())?;
        let target = self.model_dir();
        std::fs::create_dir_all(&target)
            .map_err(|e| format!("cannot create {}: {e}", target.display()))?;
        for name in MODEL_FILES {
            let from = run.join(name);
            if !from.is_file() {
                continue;
            }
            let bytes =
                std::fs::read(&from).map_err(|e| format!("cannot read {}: {e}", from.display()))?;
            let to = target.join(name);
            crate::util::fs::write_atomic(&to, &bytes).map_err(|e| e.to_string())?;
        }
        self.message = format!(
            "{} now holds the model of {}",
            target.display(),
            run.display()
        );
        self.load_history_keeping_message();
        Ok(target)
    }

    fn load_history_keeping_message(&mut self) {
        let message = std::mem::take(&mut self.message);
        self.load_history();
        self.message = message;
    }

    pub fn ui(&mut self, ui: &mut egui::Ui) {
        self.poll();
        if self.running.is_some() {
            ui.ctx()
                .request_repaint_after(std::time::Duration::from_millis(200));
        }
        ui.horizontal(|ui| {
            let before = self.model;
            ui.add_enabled_ui(self.running.is_none(), |ui| {
                ui.selectable_value(&mut self.model, ModelKind::Affordance, "affordance");
                ui.selectable_value(
                    &mut self.model,
                    ModelKind::ActionRegression,
                    "action regression",
                );
                ui.checkbox(&mut self.augmentation, "augmentation");
                ui.add_enabled(
                    self.model == ModelKind::Affordance,
                    egui::Checkbox::new(&mut self.height_channel, "height channel"),
                )
                .on_hover_text(
                    "RGB plus the height above the tote floor; every label needs its _height.png \
                     (label and collect write them)",
                );
                ui.add(
                    egui::DragValue::new(&mut self.epochs)
                        .range(1..=1000)
                        .prefix("epochs "),
                );
                ui.add(egui::DragValue::new(&mut self.seed).prefix("seed "));
            });
            if before != self.model {
                self.epochs = self.model.default_epochs();
                self.run_dir = None;
                self.confirm_replace = false;
                self.load_history();
            }
            if self.running.is_none() {
                if ui.button("start").clicked() {
                    self.start();
                }
            } else if ui.button("stop").clicked() {
                self.stop();
            }
        });
        ui.label(match (&self.run_dir, self.best) {
            (Some(run), Some((e, l))) => format!(
                "this run: best epoch {e}, test loss {l:.5}, in {}",
                run.display()
            ),
            (Some(run), None) => format!("this run writes to {}", run.display()),
            (None, _) => format!(
                "model: {} (a run writes to a new folder in {})",
                self.model_dir().join("best.safetensors").display(),
                self.data_dir.join("runs").display()
            ),
        });
        if self.finished_run_checkpoint().is_some() {
            let target = self.model_dir();
            ui.horizontal(|ui| {
                if !self.confirm_replace {
                    if ui
                        .button(format!("use this run as {}", target.display()))
                        .clicked()
                    {
                        self.confirm_replace = true;
                    }
                } else {
                    ui.colored_label(
                        egui::Color32::from_rgb(230, 160, 40),
                        format!("replace the model in {}?", target.display()),
                    );
                    if ui.button("yes, replace it").clicked()
                        && let Err(e) = self.replace_model_with_run()
                    {
                        self.message = format!("error: {e}");
                    }
                    if ui.button("cancel").clicked() {
                        self.confirm_replace = false;
                    }
                }
            });
        }
        let width = ui.available_width().max(300.0);
        // The plots share the height left above the strip (about 200 points), so a large window
        // gets larger plots instead of empty space.
        let room = (ui.available_height() - 230.0).max(300.0);
        let (loss_height, rate_height) = ((room * 0.68).min(640.0), (room * 0.28).min(260.0));
        let log_series = |f: fn(&HistoryPoint) -> f64| -> Vec<[f64; 2]> {
            (self.history.iter())
                .filter(|p| f(p) > 0.0)
                .map(|p| [p.epoch as f64, f(p).log10()])
                .collect()
        };
        let (train, test) = (log_series(|p| p.train_loss), log_series(|p| p.test_loss));
        let rate = log_series(|p| p.learning_rate);
        let colour = |c: [u8; 3]| egui::Color32::from_rgb(c[0], c[1], c[2]);
        let (train_colour, test_colour) = (colour(TRAIN_COLOR), colour(TEST_COLOR));
        // Both plots share the epoch axis; points as well as lines, so a single epoch shows.
        let epochs = egui::Id::unique("train panel epochs");
        epoch_plot("loss curves", "log10 loss", epochs, width, loss_height)
            .legend(Legend::default())
            .show(ui, |plot| {
                plot.line(Line::new("train loss", train.clone()).color(train_colour));
                plot.points(
                    Points::new("train loss", train)
                        .color(train_colour)
                        .radius(3.0),
                );
                plot.line(Line::new("test loss", test.clone()).color(test_colour));
                plot.points(
                    Points::new("test loss", test)
                        .color(test_colour)
                        .radius(3.0),
                );
            });
        epoch_plot("learning rate", "log10 rate", epochs, width, rate_height).show(ui, |plot| {
            plot.line(Line::new("learning rate", rate.clone()));
            plot.points(Points::new("learning rate", rate).radius(3.0));
        });
        if let Some(note) = stalled_rate_note(&self.history) {
            ui.colored_label(egui::Color32::from_rgb(230, 160, 40), note);
        }
        self.preview_ui(ui);
    }

    /// The live strip: the chosen test image's heat maps for the 8 rotations, the label's bin framed.
    fn preview_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            ui.label("live heat maps of the 8 rotations (a_k = 22.5 k, label's bin framed) for");
            let mut index = self.preview_index.load(Ordering::Relaxed);
            let max = self.preview.as_ref().map_or(usize::MAX, |p| p.test_count.max(1) - 1);
            if ui
                .add(
                    egui::DragValue::new(&mut index)
                        .range(0..=max)
                        .prefix("test image "),
                )
                .changed()
            {
                self.preview_index.store(index, Ordering::Relaxed);
            }
            match &self.preview {
                Some(p) => ui.label(format!(
                    "(showing image {} of {} after epoch {}; a new choice shows after the next epoch; \
                     colours span 0 to the strip's maximum, {:.3})",
                    p.test_index,
                    p.test_count,
                    p.epoch,
                    strip_maximum(&p.heatmaps)
                )),
                None => ui.label("(appears after the first epoch of an affordance run)"),
            };
        });
        if self.preview_dirty
            && let Some(p) = &self.preview
        {
            let img = heatmap_strip(p);
            self.heatmap.set_rgb(ui.ctx(), "train preview", &img, true);
            self.preview_dirty = false;
        }
        if self.preview_image_dirty
            && let Some(p) = &self.preview
        {
            self.test_image
                .set_rgb(ui.ctx(), "train preview image", &p.image, true);
            self.preview_image_dirty = false;
        }
        let top = self.preview.as_ref().map(|p| strip_maximum(&p.heatmaps));
        // 96-point tiles: readable, and a software rasteriser shades about half the pixels of 128.
        let tile = 96.0;
        ui.horizontal_top(|ui| {
            // The test image (its label drawn) beside the strip, at the strip's tile size.
            if let Some(t) = self.test_image.get() {
                ui.vertical(|ui| {
                    ui.add(egui::Image::new((t.id(), Vec2::splat(tile))));
                    ui.small("test image, label in red");
                });
            }
            if let Some(t) = self.heatmap.get() {
                let [w, h] = t.size();
                let scale = (ui.available_width() / w as f32).min(tile / 128.0);
                ui.vertical(|ui| {
                    ui.add(egui::Image::new((
                        t.id(),
                        Vec2::new(w as f32, h as f32) * scale,
                    )));
                    if let Some(top) = top {
                        colour_bar(ui, top, (w as f32 * scale).min(320.0));
                    }
                });
            }
        });
    }
}

/// The 8 heat maps side by side (viridis from 0 to [`strip_maximum`], 4 px dark gaps), the label's
/// bin framed in white.
pub fn heatmap_strip(p: &HeatmapPreview) -> image::RgbImage {
    const GAP: u32 = 4;
    let (w, h) = (p.width, p.height);
    let n = p.heatmaps.len() as u32;
    let top = strip_maximum(&p.heatmaps);
    let mut strip =
        image::RgbImage::from_pixel(n * (w + GAP) + GAP, h + 2 * GAP, image::Rgb([20, 20, 20]));
    for (k, map) in p.heatmaps.iter().enumerate() {
        let x0 = GAP + k as u32 * (w + GAP);
        if k == p.label_bin {
            // A white rectangle GAP / 2 wider than the tile on each side; the tile covers its middle.
            let frame = image::RgbImage::from_pixel(w + GAP, h + GAP, image::Rgb([255, 255, 255]));
            let (fx, fy) = ((x0 - GAP / 2) as i64, (GAP / 2) as i64);
            image::imageops::replace(&mut strip, &frame, fx, fy);
        }
        image::imageops::replace(
            &mut strip,
            &viridis_image(map, w, h, 0.0, top),
            x0 as i64,
            GAP as i64,
        );
    }
    strip
}

/// Reads a `history.csv` written by training (missing or malformed rows are skipped).
pub fn read_history(path: &Path) -> Vec<HistoryPoint> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return Vec::new();
    };
    text.lines()
        .skip(1)
        .filter_map(|line| {
            let f: Vec<&str> = line.split(',').collect();
            Some(HistoryPoint {
                epoch: f.first()?.parse().ok()?,
                train_loss: f.get(1)?.parse().ok()?,
                test_loss: f.get(2)?.parse().ok()?,
                learning_rate: f.get(3)?.parse().ok()?,
            })
        })
        .collect()
}

/// Below this learning rate (per step) an Adam step moves a weight by about that much at most:
/// training has in effect stopped.
pub const STALLED_LEARNING_RATE: f64 = 1e-7;

/// A plot over whole epochs, its x axis linked to the others in `epochs`.
fn epoch_plot<'a>(
    name: &'a str,
    y_label: &'a str,
    epochs: egui::Id,
    width: f32,
    height: f32,
) -> Plot<'a> {
    // No filled background: on a software rasteriser it is a third of the frame.
    Plot::new(name)
        .show_background(false)
        .width(width)
        .height(height)
        .x_axis_label("epoch")
        .y_axis_label(y_label)
        .x_grid_spacer(uniform_grid_spacer(|input| epoch_grid_steps(input.bounds)))
        .x_axis_formatter(|mark, _| whole_epoch_label(mark.value))
        .link_axis(epochs, [true, false])
}

/// Grid steps for an epoch axis spanning `bounds`: whole epochs, about ten lines across.
fn epoch_grid_steps(bounds: (f64, f64)) -> [f64; 3] {
    let span = (bounds.1 - bounds.0).abs().max(1.0);
    let fine = [1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0]
        .into_iter()
        .find(|&s| span / s <= 10.0)
        .unwrap_or(1000.0);
    [fine, fine * 5.0, fine * 10.0]
}

/// An epoch axis label: whole epochs only.
fn whole_epoch_label(value: f64) -> String {
    if value >= 0.0 && value.fract() == 0.0 {
        format!("{}", value as i64)
    } else {
        String::new()
    }
}

/// A warning when the schedule has brought the learning rate below [`STALLED_LEARNING_RATE`].
fn stalled_rate_note(history: &[HistoryPoint]) -> Option<String> {
    let last = history.last()?;
    let first = (history.iter()).find(|p| p.learning_rate < STALLED_LEARNING_RATE)?;
    Some(format!(
        "the learning rate is {:.1e} since epoch {} (below {STALLED_LEARNING_RATE:.0e}): Adam's steps \
         move the weights by about that much, so training has in effect stopped",
        last.learning_rate, first.epoch
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strip_puts_each_rotation_in_its_tile_and_frames_the_label_bin() {
        let (w, h) = (4u32, 3u32);
        let heatmaps: Vec<Vec<f32>> = (0..8).map(|k| vec![k as f32 / 7.0; 12]).collect();
        let strip = heatmap_strip(&HeatmapPreview {
            epoch: 0,
            test_index: 0,
            test_count: 1,
            label_bin: 2,
            width: w,
            height: h,
            heatmaps: heatmaps.clone(),
            image: image::RgbImage::new(1, 1),
        });
        assert_eq!(strip.dimensions(), (8 * (w + 4) + 4, h + 8));
        for k in 0..8u32 {
            let tile = viridis_image(&heatmaps[k as usize], w, h, 0.0, 1.0);
            let x0 = 4 + k * (w + 4);
            assert_eq!(
                strip.get_pixel(x0 + 1, 4 + 1),
                tile.get_pixel(1, 1),
                "tile {k}"
            );
            // Just left of the tile: white frame for the label's bin, dark gap otherwise.
            let left = *strip.get_pixel(x0 - 1, 5);
            let white = image::Rgb([255, 255, 255]);
            assert_eq!(left == white, k == 2, "tile {k}");
        }
    }

    #[test]
    fn epoch_axis_has_whole_steps_and_labels() {
        assert_eq!(epoch_grid_steps((0.0, 0.0)), [1.0, 5.0, 10.0]);
        assert_eq!(epoch_grid_steps((0.0, 8.0)), [1.0, 5.0, 10.0]);
        assert_eq!(epoch_grid_steps((0.0, 101.0)), [20.0, 100.0, 200.0]);
        assert_eq!(whole_epoch_label(3.0), "3");
        assert_eq!(whole_epoch_label(0.1), "");
        assert_eq!(whole_epoch_label(-1.0), "");
    }

    #[test]
    fn a_rate_below_anything_that_trains_is_named_with_its_epoch() {
        let point = |epoch, learning_rate| HistoryPoint {
            epoch,
            train_loss: 0.01,
            test_loss: 0.02,
            learning_rate,
        };
        let healthy = [point(0, 1e-3), point(1, 1e-4)];
        assert_eq!(stalled_rate_note(&healthy), None);
        let stalled = [point(0, 1e-3), point(5, 1e-8), point(6, 1e-21)];
        let note = stalled_rate_note(&stalled).unwrap();
        assert!(
            note.contains("1.0e-21") && note.contains("epoch 5"),
            "{note}"
        );
    }

    #[test]
    fn the_strip_is_scaled_to_its_maximum() {
        let heatmaps: Vec<Vec<f32>> = (0..8).map(|k| vec![0.2 * k as f32 / 7.0; 4]).collect();
        assert!((strip_maximum(&heatmaps) - 0.2).abs() < 1e-6);
        let strip = heatmap_strip(&HeatmapPreview {
            epoch: 0,
            test_index: 0,
            test_count: 1,
            label_bin: 0,
            width: 2,
            height: 2,
            heatmaps: heatmaps.clone(),
            image: image::RgbImage::new(1, 1),
        });
        // The map that reaches the maximum gets the top colour of the scale.
        let top = viridis_image(&[1.0], 1, 1, 0.0, 1.0);
        assert_eq!(strip.get_pixel(4 + 7 * 6, 4), top.get_pixel(0, 0));
        assert_eq!(strip_maximum(&[vec![f32::NAN, 0.0]]), 1e-6);
    }
}
