//! The 3D scene view: the project's renderer draws the workcell with the robot from an orbit camera
//! into a texture; drag orbits, right-drag pans, scroll zooms.

use egui::{Color32, Rect, Sense, Vec2, pos2};

use super::texture::TextureSlot;
use crate::camera::OrbitCamera;
use crate::render::Renderer;
use crate::scene::SceneSnapshot;

#[derive(Default)]
pub struct SceneView {
    pub orbit: OrbitCamera,
    texture: TextureSlot,
    pub error: Option<String>,
    /// What the texture shows, so an unchanged scene is not rendered again.
    shown: Option<(SceneSnapshot, OrbitCamera, u32, u32)>,
}

impl SceneView {
    /// Renders `snapshot` at the panel's size and shows it; input moves the orbit camera.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        renderer: &mut Renderer,
        snapshot: &SceneSnapshot,
        size: Vec2,
    ) {
        let (rect, response) = ui.allocate_exact_size(size, Sense::click_and_drag());
        if response.dragged_by(egui::PointerButton::Primary) {
            let d = response.drag_delta();
            self.orbit.yaw_rad -= d.x as f64 * 0.01;
            self.orbit.pitch_rad = (self.orbit.pitch_rad + d.y as f64 * 0.01).clamp(0.05, 1.5);
        }
        if response.dragged_by(egui::PointerButton::Secondary) {
            let d = response.drag_delta();
            let (s, c) = self.orbit.yaw_rad.sin_cos();
            let k = 0.002 * self.orbit.distance_m;
            self.orbit.target_m.x += k * (d.x as f64 * s - d.y as f64 * c);
            self.orbit.target_m.y += k * (-d.x as f64 * c - d.y as f64 * s);
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            self.orbit.distance_m =
                (self.orbit.distance_m * (1.0 - scroll as f64 * 0.002)).clamp(0.5, 8.0);
        }
        let (w, h) = (
            rect.width().max(16.0) as u32,
            rect.height().max(16.0) as u32,
        );
        let unchanged = self.shown.as_ref().is_some_and(|(shown, orbit, sw, sh)| {
            (*sw, *sh) == (w, h) && *orbit == self.orbit && shown.same_poses_as(snapshot)
        });
        if !unchanged {
            match renderer.render_view(snapshot, &self.orbit.camera(w, h)) {
                Ok(image) => {
                    self.texture.set_rgba(ui.ctx(), "scene view", &image);
                    self.error = None;
                    self.shown = Some((snapshot.clone(), self.orbit, w, h));
                }
                Err(e) => {
                    self.error = Some(format!("scene view: {e}"));
                    self.shown = None;
                }
            }
        }
        if let Some(t) = self.texture.get() {
            ui.painter_at(rect).image(
                t.id(),
                rect,
                Rect::from_min_max(pos2(0.0, 0.0), pos2(1.0, 1.0)),
                Color32::WHITE,
            );
        }
        response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Image, true, "scene view"));
    }

    pub fn reset(&mut self) {
        self.orbit = OrbitCamera::default();
    }
}
