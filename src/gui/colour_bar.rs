//! The colour bar under a heat map: viridis from 0 to the maps' top value, with both ends labelled.

use egui::{Color32, Rect, Sense, Vec2, pos2};

use crate::vision::colormap::viridis;

/// Draws a `width` x 12 point viridis bar with "0" under its left end and `top` under its right.
pub fn colour_bar(ui: &mut egui::Ui, top: f32, width: f32) {
    ui.vertical(|ui| {
        let (rect, response) = ui.allocate_exact_size(Vec2::new(width, 12.0), Sense::hover());
        let painter = ui.painter_at(rect);
        const STEPS: usize = 32;
        let step = rect.width() / STEPS as f32;
        for k in 0..STEPS {
            let [r, g, b] = viridis((k as f64 + 0.5) / STEPS as f64);
            let x0 = rect.min.x + k as f32 * step;
            painter.rect_filled(
                Rect::from_min_max(pos2(x0, rect.min.y), pos2(x0 + step + 0.5, rect.max.y)),
                0.0,
                Color32::from_rgb(r, g, b),
            );
        }
        response.on_hover_text(format!("colour scale: 0 (dark) to {top:.3} (yellow)"));
        ui.horizontal(|ui| {
            ui.set_width(width);
            ui.small("0");
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                ui.small(format!("{top:.3}"));
            });
        });
    });
}
