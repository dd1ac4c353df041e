//! Physics and scene loading: determinism, settling, grasps that must hold or fail, the UR5 and URDF facts.
//!
//! One test binary per tier (each links wgpu, candle and eframe once); one behaviour per file.

#[path = "../common/mod.rs"]
mod common;

mod bad_scene_input_errors;
mod object_assets_match_design;
mod object_set_refuses_folders_and_splits_that_do_not_match;
mod sim_collision_needs_a_touch;
mod sim_determinism;
mod sim_grasp_bad_input;
mod sim_grip_fails_where_friction_cannot_hold;
mod sim_oracle_grasp_and_place;
mod sim_place_tilts_off_what_stays_on_the_hand;
mod sim_regrasp_releases_what_it_held;
mod sim_settling_fifteen_objects;
mod sim_task_steps_through_phases;
mod soak_random_grasps_keep_the_world_sane;
mod ur5_urdf_matches_dh;
mod urdf_numbers_and_structure_are_checked;
mod workcell_assets_match_design;
