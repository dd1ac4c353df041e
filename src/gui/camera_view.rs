//! The camera view: the 128 x 128 image enlarged with nearest-neighbour sampling, a click picks the
//! grasp pixel, and the gripper is drawn as the saved visualisations draw it (line and three dots).

use egui::{Color32, Pos2, Rect, Sense, Stroke, Vec2, pos2};

use crate::geometry::grasp::ImageGrasp;
use crate::labeling::session::LabelCommand;
use crate::vision::draw::DRAWN_FINGER_HALF_WIDTH_PX;

/// The accessibility label of the camera view (tests find it by this).
pub const CAMERA_VIEW_LABEL: &str = "camera view";

/// Draws `texture` (an image of `size_px`) at `zoom` screen points per pixel with `grasps` on top
/// (each in its colour, later ones over earlier ones). Returns the pixel clicked and the pixel
/// under the pointer, if any.
pub fn camera_view(
    ui: &mut egui::Ui,
    texture: &egui::TextureHandle,
    size_px: [u32; 2],
    zoom: f32,
    grasps: &[(ImageGrasp, Color32)],
) -> CameraViewResponse {
    let size = Vec2::new(size_px[0] as f32 * zoom, size_px[1] as f32 * zoom);
    let (rect, response) = ui.allocate_exact_size(size, Sense::click());
    response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Image, true, CAMERA_VIEW_LABEL));
    let painter = ui.painter_at(rect);
    painter.image(
        texture.id(),
        rect,
        Rect::from_min_max(pos2(0.0, 0.0), pos2(1.0, 1.0)),
        Color32::WHITE,
    );
    for (g, color) in grasps {
        draw_grasp_overlay(&painter, rect.min, zoom, g, *color);
    }
    let clicked = response
        .clicked()
        .then(|| response.interact_pointer_pos())
        .flatten()
        .and_then(|p| pixel_at(rect.min, zoom, p, size_px));
    let hovered = response
        .hover_pos()
        .and_then(|p| pixel_at(rect.min, zoom, p, size_px));
    CameraViewResponse { clicked, hovered }
}

/// What the pointer did on the camera view this frame.
#[derive(Debug, Clone, Copy, Default)]
pub struct CameraViewResponse {
    pub clicked: Option<(u32, u32)>,
    pub hovered: Option<(u32, u32)>,
}

/// The image pixel under screen position `pos` (pixel centres at integer coordinates).
pub fn pixel_at(origin: Pos2, zoom: f32, pos: Pos2, size_px: [u32; 2]) -> Option<(u32, u32)> {
    let x = ((pos.x - origin.x) / zoom).floor();
    let y = ((pos.y - origin.y) / zoom).floor();
    (x >= 0.0 && y >= 0.0 && (x as u32) < size_px[0] && (y as u32) < size_px[1])
        .then_some((x as u32, y as u32))
}

/// Screen position of image point `p` (pixel `(i, j)` covers `[i, i+1) x [j, j+1)`; its centre is
/// drawn at `i + 0.5`).
fn screen(origin: Pos2, zoom: f32, p: (f64, f64)) -> Pos2 {
    pos2(
        origin.x + (p.0 as f32 + 0.5) * zoom,
        origin.y + (p.1 as f32 + 0.5) * zoom,
    )
}

fn draw_grasp_overlay(
    painter: &egui::Painter,
    origin: Pos2,
    zoom: f32,
    g: &ImageGrasp,
    color: Color32,
) {
    let [a, b] = g.finger_points(DRAWN_FINGER_HALF_WIDTH_PX);
    let (a, b, c) = (
        screen(origin, zoom, a),
        screen(origin, zoom, b),
        screen(origin, zoom, (g.x, g.y)),
    );
    painter.line_segment([a, b], Stroke::new(2.0, color));
    painter.circle_filled(a, 2.0 * zoom, color);
    painter.circle_filled(b, 2.0 * zoom, color);
    painter.circle_filled(c, 1.0 * zoom, color);
}

/// The labeling keys pressed this frame as commands: A / D rotate, Q / Enter confirm, Esc clears,
/// Backspace undoes, S skips the animation. None while a text field has the keyboard: typing a path
/// must not turn the grasp, start the robot or undo a saved label.
pub fn camera_key_commands(ctx: &egui::Context) -> Vec<LabelCommand> {
    use egui::Key;
    if ctx.text_edit_focused() {
        return Vec::new();
    }
    ctx.input(|i| {
        let mut out = Vec::new();
        for (key, command) in [
            (Key::A, LabelCommand::RotateCounterClockwise),
            (Key::D, LabelCommand::RotateClockwise),
            (Key::Q, LabelCommand::Confirm),
            (Key::Enter, LabelCommand::Confirm),
            (Key::Escape, LabelCommand::Clear),
            (Key::Backspace, LabelCommand::Undo),
            (Key::S, LabelCommand::Skip),
        ] {
            if i.key_pressed(key) {
                out.push(command);
            }
        }
        out
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pixels_map_from_screen_positions() {
        let o = pos2(100.0, 50.0);
        assert_eq!(
            pixel_at(o, 4.0, pos2(100.0, 50.0), [128, 128]),
            Some((0, 0))
        );
        assert_eq!(
            pixel_at(
                o,
                4.0,
                pos2(100.0 + 4.0 * 20.5, 50.0 + 4.0 * 30.9),
                [128, 128]
            ),
            Some((20, 30))
        );
        assert_eq!(pixel_at(o, 4.0, pos2(99.0, 60.0), [128, 128]), None);
        assert_eq!(
            pixel_at(o, 4.0, pos2(100.0 + 4.0 * 128.0, 60.0), [128, 128]),
            None
        );
    }
}
