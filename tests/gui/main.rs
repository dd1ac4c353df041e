//! The desktop app: panels driven with egui_kittest, and the real window under Xvfb.
//!
//! One test binary per tier (each links wgpu, candle and eframe once); one behaviour per file.

#[path = "../common/mod.rs"]
mod common;

mod gui_dataset_view_removes_after_confirmation;
mod gui_eval_panel_streams_attempts;
mod gui_label_grasp_plays_in_real_time;
mod gui_label_keys_and_clicks;
mod gui_label_keys_ignored_while_typing;
mod gui_label_object_order_is_chosen;
mod gui_label_prediction_follows_the_scene;
mod gui_label_undo_asks_first;
mod gui_layout_adapts_to_the_window;
mod gui_panels_read_and_write_the_data_folder;
mod gui_screenshots_under_xvfb;
mod gui_status_shows_the_newest_message;
mod gui_train_panel_shows_epochs;
