//! The desktop app in a kittest harness: a label-mode window and clicks on camera pixels.

use egui::{Event, Modifiers, PointerButton, Pos2};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use pickmap::gui::{App, AppOptions, CAMERA_VIEW_LABEL, Tab};

/// The app in label mode over `labels` (also its data folder), with the renderer the program would pick here.
pub fn label_app(labels: &std::path::Path) -> App {
    app_with_data(Tab::Label, labels, labels)
}

/// The app on `tab` with its labels and data folders, with the renderer the program would pick here.
pub fn app_with_data(tab: Tab, labels: &std::path::Path, data: &std::path::Path) -> App {
    App::new(
        super::render_device(),
        AppOptions::new(tab, labels.to_path_buf(), data.to_path_buf()),
    )
}

/// Clicks image pixel `(x, y)` of the camera view.
pub fn click_pixel(h: &mut Harness<'static, App>, x: u32, y: u32) {
    let rect = h.get_by_label(CAMERA_VIEW_LABEL).rect();
    // The view is fitted to its panel: screen points per image pixel from its drawn width.
    let zoom = rect.width() / 128.0;
    let pos = Pos2::new(
        rect.min.x + (x as f32 + 0.5) * zoom,
        rect.min.y + (y as f32 + 0.5) * zoom,
    );
    h.event(Event::PointerMoved(pos));
    for pressed in [true, false] {
        h.event(Event::PointerButton {
            pos,
            button: PointerButton::Primary,
            pressed,
            modifiers: Modifiers::NONE,
        });
        h.run_steps(1);
    }
}

/// Clicks "predict" in the label tab and lets frames run until the prediction's worker is done.
pub fn predict_and_wait(h: &mut Harness<'static, App>) {
    h.get_by_label("predict").click();
    h.run_steps(1);
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    while h.state().label.is_predicting() {
        assert!(
            std::time::Instant::now() < deadline,
            "the prediction did not end"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
        h.run_steps(1);
    }
    h.run_steps(1);
}

/// `app` in a 1400 x 900 kittest harness drawing the whole window, two frames in.
pub fn app_harness(app: App) -> Harness<'static, App> {
    let mut h = Harness::builder()
        .with_size(egui::Vec2::new(1400.0, 900.0))
        .build_ui_state(|ui, app: &mut App| app.draw(ui), app);
    h.run_steps(2);
    h
}

/// A label-mode window over a fresh labels folder named after `name`, the animation off (grasps
/// end within the frame that confirms them), in the 1400 x 900 harness.
pub fn instant_label_harness(name: &str) -> (tempfile::TempDir, Harness<'static, App>) {
    let labels = super::temp_dir(name);
    let mut app = label_app(labels.path());
    app.label.animate = false;
    (labels, app_harness(app))
}

/// Copies the shipped affordance models into `<data>/affordance/` and
/// `<data>/affordance_improved/` (the label panel predicts with the latter unless told otherwise).
pub fn copy_shipped_affordance(data: &std::path::Path) {
    for folder in ["affordance", "affordance_improved"] {
        let to = data.join(folder);
        std::fs::create_dir_all(&to).unwrap();
        let shipped = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("data")
            .join(folder);
        for name in ["best.safetensors", "best.json"] {
            std::fs::copy(shipped.join(name), to.join(name)).unwrap();
        }
    }
}

/// The oracle's best grasp (sub-pixel) on object 1 of the label panel's current scene.
pub fn oracle_best_on_label_scene(app: &App) -> pickmap::geometry::grasp::ImageGrasp {
    let s = app
        .label
        .session
        .as_ref()
        .expect("the label panel has a session");
    pickmap::policy::oracle_planner::candidates(s.observation(), s.camera(), 1, &s.gripper())[0]
        .grasp
}
