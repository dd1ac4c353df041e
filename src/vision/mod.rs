//! Pure image operations (no GPU, no physics).

pub mod colormap;
pub mod gaussian;
pub mod warp;
