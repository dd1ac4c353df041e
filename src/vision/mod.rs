//! Pure image operations (no GPU, no physics).

pub mod colormap;
pub mod draw;
pub mod gaussian;
pub mod overlay;
pub mod plot;
pub mod warp;
