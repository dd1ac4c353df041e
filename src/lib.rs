//! pickmap: learn top-down robot grasps from a handful of human labels.
//!
//! A simulated UR5 with a parallel-jaw gripper stands between two totes; a 128 x 128 top-down RGB-D
//! camera looks into tote 1. Data flows one way:
//!
//! ```text
//!  seed ─┐
//! assets ─► sim (rapier) ──SceneSnapshot (plain data: mesh, pose, colour)──► render (wgpu) ──► Observation
//!             ▲                                                                     (rgb u8, depth_m f32, mask)
//!             │                          labels.json + PNGs ◄── label (human GUI / oracle) ◄───────┤
//!             │                                 │                                                  │
//!             │                                 ▼                                                  ▼
//!             │                        train (candle) ──► checkpoint ──► predict: 8 rotations ─► ImageGrasp + heatmaps
//!             │                                                                                    │
//!             └──── execute grasp / place ◄── camera: ImageGrasp + depth → WorldGrasp ◄────────────┘
//! ```
//!
//! One line per module, the dependency direction and where to change what: docs/ARCHITECTURE.md.
//! The desktop app ([`gui`]) is the default-on cargo feature `gui`; without it the library and
//! the command line build without eframe, egui and winit.

pub mod bench;
pub mod cli;
pub mod dataset;
pub mod evaluation;
pub mod geometry;
#[cfg(feature = "gui")]
pub mod gui;
pub mod improve;
pub mod kinematics;
pub mod labeling;
pub mod learning;
pub mod policy;
pub mod render;
pub mod scene;
pub mod sim;
pub mod util;
pub mod vision;
