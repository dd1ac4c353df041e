//! Learning: the candle models, training and its learning-rate schedule.

pub mod lr_schedule;
pub mod model;
pub mod train;
