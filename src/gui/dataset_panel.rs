//! The dataset view: the labelled images of a labels folder with their grasps drawn, per object
//! (and the failed grasps of failures.json per reason), their counts, and removal of a bad entry
//! after a confirmation.

use std::collections::BTreeMap;
use std::path::PathBuf;

use egui::{Color32, Vec2};

use super::texture::TextureSlot;
use crate::dataset::labels::Labels;
use crate::dataset::removal::{EntryList, REMOVED_DIR, remove_entry};
use crate::geometry::grasp::ImageGrasp;
use crate::vision::draw::draw_grasp;

/// Thumbnails are drawn at this size (points); the selected image at twice it.
const THUMBNAIL: f32 = 128.0;

pub struct DatasetPanel {
    /// The labels folder as typed (the app's `--labels` at first); it is read on "open".
    pub folder: String,
    /// The folder whose labels are loaded: removals and thumbnails use this one, never a path
    /// typed since.
    loaded: PathBuf,
    labels: Labels,
    failures: Labels,
    /// Which list is shown, and which of its keys.
    pub list: EntryList,
    pub key: Option<String>,
    pub selected: Option<usize>,
    /// A removal asked for and not confirmed yet: (list, key, index).
    confirm_remove: Option<(EntryList, String, usize)>,
    thumbnails: BTreeMap<(EntryList, String, usize), TextureSlot>,
    message: String,
    /// Set when a removal changed the folder on disk (the label session must reload it).
    changed: bool,
}

impl DatasetPanel {
    pub fn new(labels_dir: PathBuf) -> Self {
        let mut panel = Self {
            folder: labels_dir.display().to_string(),
            loaded: labels_dir.clone(),
            labels: Labels::default(),
            failures: Labels::default(),
            list: EntryList::Labels,
            key: None,
            selected: None,
            confirm_remove: None,
            thumbnails: BTreeMap::new(),
            message: String::new(),
            changed: false,
        };
        panel.reload();
        panel
    }

    /// The folder whose labels are shown.
    pub fn folder_path(&self) -> PathBuf {
        self.loaded.clone()
    }

    /// Reads labels.json and failures.json of the typed folder (both may be missing: empty).
    pub fn reload(&mut self) {
        let dir = PathBuf::from(self.folder.trim());
        self.loaded = dir.clone();
        self.thumbnails.clear();
        self.confirm_remove = None;
        self.message.clear();
        self.labels = match Labels::load(&dir) {
            Ok(l) => l,
            Err(e) => {
                self.message = format!("error: {e}");
                Labels::default()
            }
        };
        self.failures = match Labels::load_file(&dir, EntryList::Failures.file()) {
            Ok(l) => l,
            Err(e) => {
                self.message = format!("error: {e}");
                Labels::default()
            }
        };
        let entries = self.entries();
        if self
            .key
            .as_ref()
            .is_none_or(|k| !entries.by_object.contains_key(k))
        {
            self.key = entries.by_object.keys().next().cloned();
            self.selected = None;
        }
        if self.message.is_empty() {
            self.message = format!(
                "{}: {} labels, {} failed grasps",
                dir.display(),
                self.labels.total(),
                self.failures.total()
            );
        }
    }

    fn entries(&self) -> &Labels {
        match self.list {
            EntryList::Labels => &self.labels,
            EntryList::Failures => &self.failures,
        }
    }

    pub fn status(&self) -> String {
        self.message.clone()
    }

    /// Whether a removal changed the folder since the last call (then the caller reloads what
    /// else holds those labels).
    pub fn take_changed(&mut self) -> bool {
        std::mem::take(&mut self.changed)
    }

    /// The entry a removal awaits confirmation for.
    pub fn removal_awaiting_confirmation(&self) -> Option<&(EntryList, String, usize)> {
        self.confirm_remove.as_ref()
    }

    /// Asks to remove entry `index` under `key` of the shown list (nothing happens until confirmed).
    pub fn ask_to_remove(&mut self, key: &str, index: usize) {
        self.confirm_remove = Some((self.list, key.to_string(), index));
    }

    /// Removes the entry awaiting confirmation: its images go to `removed/`, the later ones are
    /// renumbered and the JSON rewritten.
    pub fn confirm_removal(&mut self) {
        let Some((list, key, index)) = self.confirm_remove.take() else {
            return;
        };
        let dir = self.folder_path();
        let entries = match list {
            EntryList::Labels => &mut self.labels,
            EntryList::Failures => &mut self.failures,
        };
        let result = remove_entry(&dir, list, entries, &key, index);
        // Only a removed label concerns the label tab's session (a failure is not its data).
        self.changed = list == EntryList::Labels;
        match result {
            Ok(moved) => {
                self.message = format!(
                    "removed {key} {} from {}; its image is kept as {}",
                    index + 1,
                    list.file(),
                    moved.display()
                );
                self.thumbnails.clear();
                self.selected = None;
            }
            Err(e) => {
                // Show the folder as it now is on disk (the images may have moved).
                self.reload();
                self.message = format!("error: {e}");
            }
        }
    }

    /// The grasps under the shown key.
    pub fn shown(&self) -> Vec<ImageGrasp> {
        let entries = self.entries();
        self.key
            .as_ref()
            .and_then(|k| entries.by_object.get(k))
            .cloned()
            .unwrap_or_default()
    }

    pub fn ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            let label = ui.label("labels folder");
            let r = ui
                .add(egui::TextEdit::singleline(&mut self.folder).desired_width(360.0))
                .labelled_by(label.id);
            if ui.button("open").clicked()
                || (r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)))
            {
                self.reload();
            }
            if ui.button("reload").clicked() {
                self.reload();
            }
            ui.separator();
            let before = self.list;
            ui.selectable_value(
                &mut self.list,
                EntryList::Labels,
                format!("labels ({})", self.labels.total()),
            );
            ui.selectable_value(
                &mut self.list,
                EntryList::Failures,
                format!("failed grasps ({})", self.failures.total()),
            );
            if before != self.list {
                self.key = self.entries().by_object.keys().next().cloned();
                self.selected = None;
                self.confirm_remove = None;
            }
        });
        ui.horizontal_wrapped(|ui| {
            let counts: Vec<(String, usize)> = (self.entries().by_object.iter())
                .map(|(k, v)| (k.clone(), v.len()))
                .collect();
            if counts.is_empty() {
                ui.label(format!("no entries in {}", self.list.file()));
            }
            for (key, n) in counts {
                let chosen = self.key.as_deref() == Some(key.as_str());
                if ui
                    .selectable_label(chosen, format!("{key} ({n})"))
                    .clicked()
                {
                    self.key = Some(key);
                    self.selected = None;
                    self.confirm_remove = None;
                }
            }
        });
        ui.separator();
        let Some(key) = self.key.clone() else {
            return;
        };
        let grasps = self.shown();
        let dir = self.folder_path();
        if let Some(i) = self.selected.filter(|&i| i < grasps.len()) {
            let g = grasps[i];
            ui.horizontal_top(|ui| {
                self.thumbnail(ui, (self.list, &key, i), &g, 2.0 * THUMBNAIL);
                ui.label(format!(
                    "{key} {} of {}: pixel ({:.1}, {:.1}), angle {:.1} deg, {}",
                    i + 1,
                    grasps.len(),
                    g.x,
                    g.y,
                    g.angle_deg,
                    self.list.image_name(&key, i)
                ));
                if ui.button("remove...").clicked() {
                    self.ask_to_remove(&key, i);
                }
            });
        }
        if let Some((list, k, i)) = self.confirm_remove.clone() {
            ui.horizontal(|ui| {
                ui.colored_label(
                    Color32::from_rgb(255, 170, 40),
                    format!(
                        "Remove {k} {} from {}? Its image moves to {}/ and the later images \
                         are renumbered (so the next label of {k} is made on the scene of its \
                         present last one).",
                        i + 1,
                        list.file(),
                        dir.join(REMOVED_DIR).display()
                    ),
                );
                if ui.button("yes, remove it").clicked() {
                    self.confirm_removal();
                }
                if ui.button("cancel").clicked() {
                    self.confirm_remove = None;
                }
            });
        }
        let list = self.list;
        // Rows of as many thumbnails as fit the width (a wrapping layout would not wrap groups).
        let spacing = ui.spacing().item_spacing.x;
        let per_row =
            (((ui.available_width() + spacing) / (THUMBNAIL + spacing)).floor() as usize).max(1);
        egui::ScrollArea::vertical()
            .id_salt("dataset thumbnails")
            .auto_shrink([false, false])
            .show(ui, |ui| {
                for row in (0..grasps.len()).collect::<Vec<_>>().chunks(per_row) {
                    ui.horizontal_top(|ui| {
                        for &i in row {
                            ui.vertical(|ui| {
                                let g = &grasps[i];
                                if let Some(r) = self.thumbnail(ui, (list, &key, i), g, THUMBNAIL) {
                                    if self.selected == Some(i) {
                                        ui.painter().rect_stroke(
                                            r.rect.expand(2.0),
                                            0.0,
                                            egui::Stroke::new(2.0, Color32::WHITE),
                                            egui::StrokeKind::Outside,
                                        );
                                    }
                                    if r.clicked() {
                                        self.selected = Some(i);
                                    }
                                }
                                ui.small(format!(
                                    "{} ({:.0}, {:.0}) {:.1} deg",
                                    i + 1,
                                    g.x,
                                    g.y,
                                    g.angle_deg
                                ));
                            });
                        }
                    });
                }
            });
    }

    /// Draws entry `i` of `key` in `list` (its image with the grasp drawn, loaded once) at `size`
    /// points; a missing image is named instead.
    fn thumbnail(
        &mut self,
        ui: &mut egui::Ui,
        (list, key, i): (EntryList, &str, usize),
        g: &ImageGrasp,
        size: f32,
    ) -> Option<egui::Response> {
        let path = self.folder_path().join(list.image_name(key, i));
        let slot = self
            .thumbnails
            .entry((list, key.to_string(), i))
            .or_insert_with(|| {
                let mut slot = TextureSlot::default();
                if let Ok(img) = image::open(&path) {
                    let mut rgb = img.to_rgb8();
                    draw_grasp(&mut rgb, g, [255, 60, 60]);
                    slot.set_rgb(ui.ctx(), &path.display().to_string(), &rgb, true);
                }
                slot
            });
        match slot.get() {
            Some(t) => Some(
                ui.add(egui::Image::new((t.id(), Vec2::splat(size))).sense(egui::Sense::click())),
            ),
            None => {
                ui.colored_label(
                    Color32::from_rgb(255, 110, 90),
                    format!("{} missing", list.image_name(key, i)),
                );
                None
            }
        }
    }
}
