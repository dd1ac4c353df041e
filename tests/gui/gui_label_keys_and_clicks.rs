//! The label panel in an egui_kittest harness: a click on a known camera pixel, D twice and Enter
//! hand the core exactly that label; A from 0 gives 157.5; Q confirms like Enter; a failed grasp
//! leaves the labels unchanged; the banner over the camera names each outcome, failures numbered.

use crate::common;

use egui::{Key, Vec2};
use egui_kittest::Harness;
use pickmap::geometry::grasp::ImageGrasp;
use pickmap::gui::App;
use pickmap::labeling::session::LabelEvent;

fn app(labels: &std::path::Path) -> App {
    let mut app = common::gui::label_app(labels);
    app.label.animate = false; // confirm runs the grasp to its end at once
    app
}

fn harness(app: App) -> Harness<'static, App> {
    let mut h = Harness::builder()
        .with_size(Vec2::new(1400.0, 900.0))
        .build_ui_state(|ui, app: &mut App| app.draw(ui), app);
    h.run_steps(2);
    h
}

fn press(h: &mut Harness<'static, App>, key: Key) {
    h.key_press(key);
    h.run_steps(1);
}

fn pending(h: &Harness<'static, App>) -> Option<ImageGrasp> {
    h.state().label.session.as_ref().unwrap().pending()
}

#[test]
fn click_d_d_enter_hands_the_core_that_pixel_at_45_degrees() {
    let labels = common::temp_dir("gui-label");
    let mut h = harness(app(labels.path()));
    // The oracle's best grasp on the first scene, at its pixel; turned to 45 degrees with D twice.
    let obs = h
        .state()
        .label
        .session
        .as_ref()
        .unwrap()
        .observation()
        .clone();
    let camera = pickmap::geometry::camera::Camera::homework_top_down();
    let candidate = pickmap::policy::oracle_planner::candidates(
        &obs,
        &camera,
        1,
        &common::workcell().gripper_geometry,
    )
    .into_iter()
    .find(|c| c.grasp.nearest_bin() == 2)
    .map(|c| c.grasp);
    let (x, y) = candidate.map_or((64, 64), |g| (g.x.round() as u32, g.y.round() as u32));
    common::gui::click_pixel(&mut h, x, y);
    assert_eq!(pending(&h), Some(ImageGrasp::new(x as f64, y as f64, 0.0)));
    press(&mut h, Key::D);
    press(&mut h, Key::D);
    assert_eq!(pending(&h), Some(ImageGrasp::new(x as f64, y as f64, 45.0)));
    press(&mut h, Key::Enter);
    let session = h.state().label.session.as_ref().unwrap();
    match h.state().label.last_event() {
        Some(LabelEvent::Saved { object, index: 0 }) => {
            assert_eq!(object, "YcbHammer");
            assert_eq!(
                session.labels().by_object["YcbHammer"],
                vec![ImageGrasp::new(x as f64, y as f64, 45.0)]
            );
            assert!(labels.path().join("YcbHammer_0_rgb.png").is_file());
            let banner = h.state().label.outcome_banner();
            assert_eq!(
                banner,
                Some(("lifted YcbHammer: label 1 saved".to_string(), true))
            );
        }
        Some(LabelEvent::Failed { .. }) => assert_eq!(session.labels().total(), 0),
        other => panic!("Enter did not try the grasp: {other:?}"),
    }
}

#[test]
fn a_from_zero_wraps_to_157_5_and_q_confirms_a_failing_grasp() {
    let labels = common::temp_dir("gui-label-a");
    let mut h = harness(app(labels.path()));
    // A tote-floor corner far from the single object: the fingers close on nothing.
    let obs = h
        .state()
        .label
        .session
        .as_ref()
        .unwrap()
        .observation()
        .clone();
    let (mut x, mut y) = (30u32, 35u32);
    'search: for yy in (30..100).step_by(5) {
        for xx in (20..108).step_by(5) {
            let near = (0..obs.height as i64).any(|j| {
                (0..obs.width as i64).any(|i| {
                    obs.mask_at(i, j).unwrap() != 0
                        && (i - xx as i64).pow(2) + (j - yy as i64).pow(2) < 20 * 20
                })
            });
            if !near {
                (x, y) = (xx, yy);
                break 'search;
            }
        }
    }
    common::gui::click_pixel(&mut h, x, y);
    press(&mut h, Key::A);
    assert_eq!(pending(&h).unwrap().angle_deg, 157.5);
    press(&mut h, Key::Q);
    assert!(
        matches!(
            h.state().label.last_event(),
            Some(LabelEvent::Failed { .. })
        ),
        "{:?}",
        h.state().label.last_event()
    );
    let session = h.state().label.session.as_ref().unwrap();
    assert_eq!(session.labels().total(), 0);
    assert!(!labels.path().join("labels.json").exists());
    // The banner over the camera says so, in red, numbered.
    let (text, success) = h.state().label.outcome_banner().unwrap();
    assert!(
        !success && text.starts_with("attempt 1 on this scene failed"),
        "{text}"
    );
    // The same scene comes back for another try; a second failure reads as a new attempt.
    assert_eq!(session.scene_seed(), Some(0));
    common::gui::click_pixel(&mut h, x, y);
    press(&mut h, Key::Q);
    let (text, success) = h.state().label.outcome_banner().unwrap();
    assert!(
        !success && text.starts_with("attempt 2 on this scene failed"),
        "{text}"
    );
    // Esc clears a grasp.
    common::gui::click_pixel(&mut h, x, y);
    press(&mut h, Key::Escape);
    assert_eq!(pending(&h), None);
}
