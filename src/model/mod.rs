//! candle models: the homework's MiniUNet (affordance) with its seeded initialisation, the stable
//! BCE-with-logits loss and checkpoint files.

pub mod checkpoint;
pub mod fast_conv;
pub mod init;
pub mod loss;
pub mod mini_unet;

/// Typed errors of the model code, carrying the file or tensor at fault.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    #[error(transparent)]
    Candle(#[from] candle_core::Error),
    #[error("checkpoint {path}: {message}")]
    Checkpoint {
        path: std::path::PathBuf,
        message: String,
    },
    #[error("checkpoint {path} is missing tensor '{name}' (is it a checkpoint of another model?)")]
    MissingTensor {
        path: std::path::PathBuf,
        name: String,
    },
    #[error(
        "checkpoint {path}: tensor '{name}' has shape {found:?}, this model needs {expected:?}"
    )]
    WrongShape {
        path: std::path::PathBuf,
        name: String,
        found: Vec<usize>,
        expected: Vec<usize>,
    },
}
