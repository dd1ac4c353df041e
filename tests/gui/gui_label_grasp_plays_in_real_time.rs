//! A confirmed grasp in the label panel plays at 1x in real time: at 60 frames a second it takes as
//! many frames as the grasp's simulated seconds, under the 4.5 s a grasp may take, and the next scene is in place
//! on the frame the grasp ends. Prints the measured times.

use crate::common;

use egui::{Key, Vec2};
use egui_kittest::Harness;
use pickmap::gui::App;
use pickmap::labeling::session::LabelEvent;

const FRAME_S: f32 = 1.0 / 60.0;

#[test]
fn an_oracle_grasp_plays_in_real_time_and_the_next_scene_follows() {
    let labels = common::temp_dir("gui-label-time");
    let app = common::gui::label_app(labels.path());
    let mut h = Harness::builder()
        .with_size(Vec2::new(1400.0, 900.0))
        .with_step_dt(FRAME_S)
        .build_ui_state(|ui, app: &mut App| app.draw(ui), app);
    h.run_steps(2);
    assert!(h.state().label.animate, "animation is on by default");
    assert_eq!(h.state().label.speed, 1.0, "1x by default");

    // The oracle's best grasp on the first scene (the hammer, seed 0), entered with a click and D.
    let obs = (h.state().label.session.as_ref().unwrap().observation()).clone();
    let camera = pickmap::geometry::camera::Camera::homework_top_down();
    // A click lands on a whole pixel; the oracle's candidates are sub-pixel.
    let best = common::gui::oracle_best_on_label_scene(h.state());
    let best =
        pickmap::geometry::grasp::ImageGrasp::new(best.x.round(), best.y.round(), best.angle_deg);
    common::gui::click_pixel(&mut h, best.x as u32, best.y as u32);
    for _ in 0..best.nearest_bin() {
        h.key_press(Key::D);
        h.run_steps(1);
    }
    assert_eq!(
        h.state().label.session.as_ref().unwrap().pending(),
        Some(best)
    );

    h.key_press(Key::Enter);
    let start = std::time::Instant::now();
    h.run_steps(1); // the frame that takes Enter and starts the grasp
    assert!(h.state().label.session.as_ref().unwrap().is_running());
    let mut frames = 1;
    let mut slowest_frame_s = 0.0f64;
    while h.state().label.session.as_ref().unwrap().is_running() {
        assert!(frames < 600, "the grasp still runs after 10 s of frames");
        let t = std::time::Instant::now();
        h.run_steps(1);
        slowest_frame_s = slowest_frame_s.max(t.elapsed().as_secs_f64());
        frames += 1;
    }
    let wall_s = start.elapsed().as_secs_f64();
    let played_s = frames as f64 * FRAME_S as f64;
    let session = h.state().label.session.as_ref().unwrap();
    assert!(
        matches!(
            h.state().label.last_event(),
            Some(LabelEvent::Saved { index: 0, .. })
        ),
        "the oracle's best grasp on seed 0 succeeds: {:?}",
        h.state().label.last_event()
    );
    // The next scene is already there: label 1 of the hammer, seed 1.
    assert_eq!(session.scene_seed(), Some(1));
    assert_ne!(session.observation().rgb, obs.rgb, "a new scene is shown");

    // Independent check: a headless run of the same grasp on the same scene gives its simulated time.
    let mut sim = common::sim::sim_with(&["YcbHammer"]);
    sim.reset(0, &common::sim::names(&["YcbHammer"])).unwrap();
    let world = obs.world_grasp(&camera, &best).unwrap();
    let outcome = sim.execute_grasp(&world);
    println!(
        "grasp plays {played_s:.2} s at 1x ({frames} frames of 1/60 s; simulated {:.2} s); \
         {wall_s:.2} s of wall time to compute them, slowest frame {:.0} ms (the one that loads the next scene is among them)",
        outcome.sim_time_s,
        slowest_frame_s * 1e3
    );
    assert!(
        (played_s - outcome.sim_time_s).abs() <= 2.0 * FRAME_S as f64,
        "played {played_s} s, simulated {} s",
        outcome.sim_time_s
    );
    // 4 s until the lift paused 0.1 m up to move toward tote 1's middle (+0.24 s; this grasp 4.07 s).
    assert!(
        played_s <= 4.5,
        "a grasp may take at most 4.5 s: {played_s} s"
    );
    assert!(
        slowest_frame_s < 1.0,
        "no frame (the next scene's included) should stall: {slowest_frame_s} s"
    );
}
