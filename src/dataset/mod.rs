//! Datasets on disk: the homework's labels format.

pub mod labels;
pub mod removal;
pub mod samples;
pub mod split;
pub mod transforms;
