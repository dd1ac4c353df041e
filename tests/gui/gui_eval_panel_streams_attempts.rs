//! The eval panel runs a real evaluation on its worker thread, streams the moving scene while each
//! grasp runs, lists every attempt and writes the same results.json as `pickmap eval`.

use crate::common;

use std::sync::Arc;
use std::time::{Duration, Instant};

use egui::Vec2;
use egui_kittest::Harness;
use pickmap::evaluation::tasks::EvalTask;
use pickmap::gui::EvalPanel;

#[test]
fn a_random_pick_training_run_streams_scenes_and_lists_every_attempt() {
    let data = common::temp_dir("gui-eval-data");
    let device = Arc::new(common::render_device());
    let mut panel = EvalPanel::new(
        device,
        data.path().into(),
        None,
        Default::default(),
        common::assets(),
    );
    panel.model = "random".into();
    panel.task = EvalTask::PickTraining;
    panel.set_speed(0.0);
    let mut h = Harness::builder()
        .with_size(Vec2::new(1200.0, 800.0))
        .build_ui_state(|ui, p: &mut EvalPanel| p.ui(ui), panel);
    h.run_steps(1);
    h.state_mut().start();
    let start = Instant::now();
    while h.state().is_running() {
        assert!(
            start.elapsed() < Duration::from_secs(300),
            "eval did not finish: {}",
            h.state().status()
        );
        std::thread::sleep(Duration::from_millis(50));
        h.run_steps(1);
    }
    let p = h.state();
    // The homework protocol: 5 training objects x 3 attempts.
    assert_eq!(p.attempts.len(), 15, "{}", p.status());
    let report = p
        .report
        .as_ref()
        .unwrap_or_else(|| panic!("{}", p.status()));
    assert_eq!(report.attempts.len(), 15);
    assert!(p.status().starts_with("done: "), "{}", p.status());
    let line = format!(
        "{} of 15 attempts succeeded",
        report.attempts.iter().filter(|a| a.success).count()
    );
    assert!(p.status().contains(&line), "{} lacks {line}", p.status());
    // Scenes arrive while grasps run, not only once per attempt.
    assert!(
        p.frames > p.attempts.len(),
        "{} live scenes for {} attempts",
        p.frames,
        p.attempts.len()
    );
    let results = p.vis_dir().join("results.json");
    assert!(results.starts_with(data.path()), "{}", results.display());
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&results).unwrap()).unwrap();
    assert_eq!(json["attempts"].as_array().unwrap().len(), 15);
    assert_eq!(json["model"], "random");
}
