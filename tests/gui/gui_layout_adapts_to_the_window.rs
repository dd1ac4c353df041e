//! The label tab uses the window it has: the camera view is fitted to its side panel (larger in a
//! larger window, whole screen points per pixel), stays inside the window at 1000 x 650, and the
//! key legend stays reachable by scrolling there; the scene view takes the rest of the width with
//! "full-size views", and without them (the default on a software renderer) at most its budget.

use crate::common;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use pickmap::gui::{App, CAMERA_VIEW_LABEL};

fn harness(size: (f32, f32), labels: &std::path::Path, full: bool) -> Harness<'static, App> {
    let mut app = common::gui::label_app(labels);
    assert!(
        !app.label.full_size_views,
        "tests run on lavapipe: budgeted views by default"
    );
    app.label.full_size_views = full;
    let mut h = Harness::builder()
        .with_size(egui::Vec2::new(size.0, size.1))
        .build_ui_state(|ui, app: &mut App| app.draw(ui), app);
    h.run_steps(3);
    h
}

#[test]
fn the_camera_view_fits_its_panel_at_every_window_size() {
    let labels = common::temp_dir("gui-layout");
    let mut widths = Vec::new();
    for size in [(1000.0, 650.0), (1280.0, 800.0), (1920.0, 1080.0)] {
        let h = harness(size, labels.path(), true);
        let camera = h.get_by_label(CAMERA_VIEW_LABEL).rect();
        let scene = h.get_by_label("scene view").rect();
        let zoom = camera.width() / 128.0;
        assert_eq!(
            zoom,
            zoom.round(),
            "whole points per pixel at {size:?}: {zoom}"
        );
        assert!((2.0..=8.0).contains(&zoom), "{zoom}");
        assert!(
            camera.max.x <= size.0 && camera.max.y <= size.1,
            "{camera:?} in {size:?}"
        );
        // Side by side, and together they use most of the width.
        assert!(scene.min.x >= camera.max.x, "{scene:?} right of {camera:?}");
        assert!(
            scene.max.x > 0.9 * size.0,
            "the scene view reaches the right: {scene:?}"
        );
        assert!(
            h.query_by_label_contains("Keys: click = grasp point")
                .is_some(),
            "the legend is in the panel (scrolled to when needed) at {size:?}"
        );
        widths.push(camera.width());
    }
    assert!(
        widths[2] > widths[0],
        "a larger window shows a larger camera view: {widths:?}"
    );
}

#[test]
fn on_the_software_renderer_the_views_keep_to_their_budget() {
    let labels = common::temp_dir("gui-layout-budget");
    let h = harness((1920.0, 1080.0), labels.path(), false);
    let camera = h.get_by_label(CAMERA_VIEW_LABEL).rect();
    let scene = h.get_by_label("scene view").rect();
    assert_eq!(camera.width(), 4.0 * 128.0, "the camera view stops at 4x");
    let area = scene.width() * scene.height();
    assert!(
        area <= pickmap::gui::SOFTWARE_VIEW_PIXELS * 1.01,
        "{area} points of scene view"
    );
    assert!(
        area > 0.9 * pickmap::gui::SOFTWARE_VIEW_PIXELS,
        "{area}: it still uses its budget"
    );
}
