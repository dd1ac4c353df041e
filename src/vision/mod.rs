//! Pure image operations (no GPU, no physics).

pub mod colormap;
