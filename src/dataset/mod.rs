//! Datasets on disk: the homework's labels format.

pub mod labels;
