//! The tabs' shared layout pieces: frames that leave the background to the window's clear colour,
//! and a resizable side panel whose width is remembered.

/// `frame` without its fill: on a software rasteriser every filled pixel is shaded, and the window's
/// clear colour is the same grey.
pub fn bare(frame: egui::Frame) -> egui::Frame {
    frame.fill(egui::Color32::TRANSPARENT)
}

/// A resizable left panel `id`, `width` wide when remembered, else `share` of the space `ui` has,
/// never narrower than `range.0` or wider than `range.1`.
pub fn side_panel(
    id: &'static str,
    ui: &egui::Ui,
    width: Option<f32>,
    share: f32,
    range: (f32, f32),
) -> egui::Panel {
    egui::Panel::left(id)
        .resizable(true)
        .default_size(
            width
                .unwrap_or(share * ui.available_width())
                .clamp(range.0, range.1),
        )
        .size_range(range.0..=range.1)
        .frame(bare(egui::Frame::side_top_panel(ui.style())))
}
