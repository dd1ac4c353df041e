//! Models, training, checkpoints and datasets: against PyTorch, hand calculations and hostile files.
//!
//! One test binary per tier (each links wgpu, candle and eframe once); one behaviour per file.

#[path = "../common/mod.rs"]
mod common;

mod checkpoint_rejects_nan_weights_and_is_world_readable;
mod dataset_loads_homework_labels;
mod dataset_remove_entry_renumbers_images;
mod dataset_requires_rgb_camera_images;
mod import_torch_matches_pytorch;
mod import_torch_rejects_bad_files;
mod labels_reject_duplicate_keys_and_bom;
mod model_action_regression_overfits;
mod model_fast_ops_match_stock;
mod model_mini_unet_checkpoints;
mod model_overfits_four_samples;
mod parsers_survive_random_mutations;
mod predict_affordance_argmax;
mod train_learns_from_failed_grasps;
mod train_matches_pytorch_gradients;
mod train_rgb_height_network;
mod train_writes_homework_outputs;
