//! Which renderer draws: wgpu on a GPU adapter, or the CPU rasteriser; chosen once per run and logged.

use super::gpu::{Gpu, RenderError};

/// The environment variable read when no choice is given: `auto`, `gpu` or `cpu`.
pub const RENDERER_ENV: &str = "PICKMAP_RENDERER";

/// What the user asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum RendererChoice {
    /// A GPU adapter when there is one (a software Vulkan such as lavapipe counts), else the CPU.
    #[default]
    Auto,
    /// A GPU adapter or an error naming what is missing.
    Gpu,
    /// The CPU rasteriser, even where an adapter exists.
    Cpu,
}

impl std::str::FromStr for RendererChoice {
    type Err = RenderError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "auto" | "" => Ok(Self::Auto),
            "gpu" => Ok(Self::Gpu),
            "cpu" => Ok(Self::Cpu),
            _ => Err(RenderError::BadChoice { given: s.into() }),
        }
    }
}

impl RendererChoice {
    /// The choice in [`RENDERER_ENV`], or `Auto` when it is unset.
    pub fn from_env() -> Result<Self, RenderError> {
        match std::env::var(RENDERER_ENV) {
            Ok(value) => value.parse(),
            Err(_) => Ok(Self::Auto),
        }
    }
}

/// The device renderers are built on: a wgpu device, or the CPU.
// One per run, cloned a few times: the size of the GPU variant does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum RenderDevice {
    Gpu(Gpu),
    Cpu,
}

impl From<Gpu> for RenderDevice {
    fn from(gpu: Gpu) -> Self {
        Self::Gpu(gpu)
    }
}

impl RenderDevice {
    /// Resolves `choice`, logging once which renderer draws and why.
    pub fn choose(choice: RendererChoice) -> Result<Self, RenderError> {
        match choice {
            RendererChoice::Gpu => Ok(Self::Gpu(Gpu::headless()?)),
            RendererChoice::Cpu => {
                tracing::info!("rendering on the CPU (asked for)");
                Ok(Self::Cpu)
            }
            RendererChoice::Auto => match Gpu::headless() {
                Ok(gpu) => Ok(Self::Gpu(gpu)),
                Err(RenderError::NoAdapter { reason }) => {
                    tracing::info!("rendering on the CPU: no usable GPU adapter ({reason})");
                    Ok(Self::Cpu)
                }
                Err(e @ RenderError::NoDevice { .. }) => {
                    tracing::info!("rendering on the CPU: no usable GPU adapter ({e})");
                    Ok(Self::Cpu)
                }
                Err(e) => Err(e),
            },
        }
    }

    /// The choice in [`RENDERER_ENV`] (default `auto`), resolved.
    pub fn from_env() -> Result<Self, RenderError> {
        Self::choose(RendererChoice::from_env()?)
    }

    pub fn gpu(&self) -> Option<&Gpu> {
        match self {
            Self::Gpu(gpu) => Some(gpu),
            Self::Cpu => None,
        }
    }

    /// Whether drawing runs on the CPU: the CPU renderer or a software adapter (lavapipe).
    pub fn is_software(&self) -> bool {
        self.gpu().is_none_or(Gpu::is_software)
    }

    /// One line naming the renderer (and the adapter behind it).
    pub fn describe(&self) -> String {
        match self {
            Self::Gpu(gpu) => gpu.describe(),
            Self::Cpu => "CPU rasteriser (pickmap)".into(),
        }
    }
}
