//! The 3D scene view: the project's renderer draws the workcell with the robot from an orbit camera
//! into a texture; drag orbits, right- or middle-drag grabs and pans, scroll zooms towards the
//! pointer, and a planned grasp is drawn on top (open pads and the approach line).

use egui::{Color32, Pos2, Rect, Sense, Stroke, Vec2, pos2};
use nalgebra::{Point2, Point3, Vector3};

use super::texture::TextureSlot;
use crate::geometry::camera::OrbitCamera;
use crate::geometry::grasp::WorldGrasp;
use crate::render::Renderer;
use crate::scene::GripperGeometry;
use crate::scene::SceneSnapshot;
use crate::sim::task::APPROACH_HEIGHT_M;

/// How close and how far the orbit camera may get (m).
const DISTANCE_RANGE_M: (f64, f64) = (0.3, 8.0);

/// The most pixels the scene view paints on a software renderer (where every painted pixel is
/// shaded on the CPU: about 0.1 s per million pixels on the 2-core development VM).
pub const SOFTWARE_VIEW_PIXELS: f32 = 300_000.0;

/// `wanted` scaled down (keeping its aspect) to at most `max_pixels`, when given.
pub fn budgeted_size(wanted: Vec2, max_pixels: Option<f32>) -> Vec2 {
    match max_pixels {
        Some(max) if wanted.x * wanted.y > max => wanted * (max / (wanted.x * wanted.y)).sqrt(),
        _ => wanted,
    }
}

#[derive(Default)]
pub struct SceneView {
    pub orbit: OrbitCamera,
    texture: TextureSlot,
    pub error: Option<String>,
    /// What the texture shows, so an unchanged scene is not rendered again.
    shown: Option<(SceneSnapshot, OrbitCamera, u32, u32)>,
}

impl SceneView {
    /// Renders `snapshot` at the panel's size and shows it with `grasps` (drawn as the open pads of
    /// `gripper`) over it; input moves the orbit camera.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        renderer: &mut Renderer,
        snapshot: &SceneSnapshot,
        size: Vec2,
        grasps: Option<(&GripperGeometry, &[(WorldGrasp, Color32)])>,
    ) {
        let (rect, response) = ui.allocate_exact_size(size, Sense::click_and_drag());
        let (w, h) = (
            rect.width().max(16.0) as u32,
            rect.height().max(16.0) as u32,
        );
        let local = |p: Pos2| Point2::new((p.x - rect.min.x) as f64, (p.y - rect.min.y) as f64);
        if response.dragged_by(egui::PointerButton::Primary) {
            let d = response.drag_delta();
            self.orbit.yaw_rad -= d.x as f64 * 0.01;
            self.orbit.pitch_rad = (self.orbit.pitch_rad + d.y as f64 * 0.01).clamp(0.05, 1.5);
        }
        if (response.dragged_by(egui::PointerButton::Secondary)
            || response.dragged_by(egui::PointerButton::Middle))
            && let Some(now) = response.interact_pointer_pos()
        {
            let before = now - response.drag_delta();
            self.orbit.pan_grab(local(before), local(now), (w, h));
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0
                && let Some(pointer) = response.hover_pos()
            {
                let factor = (1.0 - scroll as f64 * 0.002).clamp(0.5, 2.0);
                self.orbit
                    .zoom_towards(local(pointer), (w, h), factor, DISTANCE_RANGE_M);
            }
        }
        let unchanged = self.shown.as_ref().is_some_and(|(shown, orbit, sw, sh)| {
            (*sw, *sh) == (w, h) && *orbit == self.orbit && shown.same_poses_as(snapshot)
        });
        let camera = self.orbit.camera(w, h);
        if !unchanged {
            match renderer.render_view(snapshot, &camera) {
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
        let painter = ui.painter_at(rect);
        if let Some(t) = self.texture.get() {
            painter.image(
                t.id(),
                rect,
                Rect::from_min_max(pos2(0.0, 0.0), pos2(1.0, 1.0)),
                Color32::WHITE,
            );
        }
        let to_screen = |p: Point2<f64>| pos2(rect.min.x + p.x as f32, rect.min.y + p.y as f32);
        if let Some((gripper, grasps)) = grasps {
            for (g, color) in grasps {
                for [a, b] in grasp_segments(g, gripper) {
                    if let (Ok((a, _)), Ok((b, _))) = (camera.project(&a), camera.project(&b)) {
                        painter
                            .line_segment([to_screen(a), to_screen(b)], Stroke::new(2.0, *color));
                    }
                }
            }
        }
        response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Image, true, "scene view"));
    }

    pub fn reset(&mut self) {
        self.orbit = OrbitCamera::default();
    }
}

/// The line segments (world, m) that draw a planned grasp: the outline of each open pad's inner
/// face where the tool tip will stop, the closing line between them, and the approach from 0.3 m
/// above.
pub fn grasp_segments(g: &WorldGrasp, gripper: &GripperGeometry) -> Vec<[Point3<f64>; 2]> {
    let mut tip = g.position_m;
    tip.z = gripper.tool_tip_z(tip.z);
    let across = g.closing_direction();
    let along = Vector3::new(-across.y, across.x, 0.0) * (gripper.pad_width_m / 2.0);
    let up = Vector3::z() * gripper.pad_half_height_m;
    let inner_m = gripper.finger_travel_m;
    let mut segments = Vec::new();
    for side in [-1.0, 1.0] {
        let face = tip + across * (side * inner_m);
        let corners = [
            face - along - up,
            face + along - up,
            face + along + up,
            face - along + up,
        ];
        for k in 0..4 {
            segments.push([corners[k], corners[(k + 1) % 4]]);
        }
    }
    segments.push([tip - across * inner_m, tip + across * inner_m]);
    segments.push([tip + Vector3::z() * APPROACH_HEIGHT_M, tip]);
    segments
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_budget_keeps_the_aspect_and_the_pixel_count() {
        let s = budgeted_size(Vec2::new(1200.0, 800.0), Some(300_000.0));
        assert!((s.x * s.y - 300_000.0).abs() < 1.0);
        assert!((s.x / s.y - 1.5).abs() < 1e-4);
        assert_eq!(
            budgeted_size(Vec2::new(400.0, 300.0), Some(300_000.0)),
            Vec2::new(400.0, 300.0)
        );
        assert_eq!(
            budgeted_size(Vec2::new(1200.0, 800.0), None),
            Vec2::new(1200.0, 800.0)
        );
    }

    #[test]
    fn a_grasp_is_drawn_as_two_open_pads_and_its_approach() {
        let g = WorldGrasp {
            position_m: Point3::new(0.5, 0.0, 0.1),
            yaw_rad: 0.0,
        };
        let gripper =
            crate::scene::Workcell::load(&crate::scene::object_set::built_in_assets_dir())
                .unwrap()
                .gripper_geometry;
        let s = grasp_segments(&g, &gripper);
        assert_eq!(s.len(), 10);
        // The closing line spans the open jaw, 0.085 m, along x.
        let closing = s[8];
        assert!(((closing[1] - closing[0]).norm() - 0.085).abs() < 1e-12);
        assert!((closing[1] - closing[0]).y.abs() < 1e-12);
        // The approach comes straight down from 0.3 m above the tool tip.
        let approach = s[9];
        assert!((approach[0].z - approach[1].z - APPROACH_HEIGHT_M).abs() < 1e-12);
        assert_eq!(approach[1].z, gripper.tool_tip_z(0.1));
    }
}
