//! The wgpu device the renderer is handed: built headless here, or taken from eframe by the GUI.

use std::sync::Arc;

/// Rendering failed or no adapter could be found.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(
        "no GPU adapter found ({reason}). `--renderer cpu` draws without one; for a faster software \
         Vulkan, install Mesa's: `apt-get install mesa-vulkan-drivers libvulkan1` (Debian/Ubuntu)"
    )]
    NoAdapter { reason: String },
    #[error("the GPU adapter '{adapter}' refused a device: {reason}")]
    NoDevice { adapter: String, reason: String },
    #[error("reading back the {what} target failed: {reason}")]
    Readback { what: &'static str, reason: String },
    #[error("image size {width}x{height} is not renderable (1 to {max} pixels a side)")]
    BadSize { width: u32, height: u32, max: u32 },
    #[error("renderer '{given}' is not one of auto, gpu, cpu")]
    BadChoice { given: String },
}

/// A device and queue plus what is known of the adapter behind them.
#[derive(Clone)]
pub struct Gpu {
    pub device: Arc<wgpu::Device>,
    pub queue: Arc<wgpu::Queue>,
    pub adapter_info: wgpu::AdapterInfo,
}

impl std::fmt::Debug for Gpu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Gpu")
            .field("adapter", &self.adapter_info.name)
            .field("backend", &self.adapter_info.backend)
            .finish()
    }
}

impl Gpu {
    /// A headless device: no window, no surface. Vulkan, Metal or DX12, whichever the platform has
    /// (wgpu's GL backend cannot render to R32Float); `WGPU_ADAPTER_NAME` picks an adapter by name,
    /// `WGPU_BACKEND` the backends.
    pub fn headless() -> Result<Self, RenderError> {
        let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        // `WGPU_BACKEND` may narrow the choice; otherwise the platform's native backends.
        descriptor.backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::PRIMARY);
        let instance = wgpu::Instance::new(descriptor);
        let options = wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            apply_limit_buckets: false,
        };
        let adapter = pollster::block_on(instance.request_adapter(&options)).map_err(|e| {
            RenderError::NoAdapter {
                reason: e.to_string(),
            }
        })?;
        let adapter_info = adapter.get_info();
        let descriptor = wgpu::DeviceDescriptor {
            label: Some("pickmap headless device"),
            required_features: wgpu::Features::empty(),
            required_limits: wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits()),
            ..Default::default()
        };
        let (device, queue) =
            pollster::block_on(adapter.request_device(&descriptor)).map_err(|e| {
                RenderError::NoDevice {
                    adapter: adapter_info.name.clone(),
                    reason: e.to_string(),
                }
            })?;
        let gpu = Self {
            device: Arc::new(device),
            queue: Arc::new(queue),
            adapter_info,
        };
        gpu.log_adapter();
        Ok(gpu)
    }

    /// Wraps a device created elsewhere (the GUI's eframe render state).
    pub fn from_parts(
        device: Arc<wgpu::Device>,
        queue: Arc<wgpu::Queue>,
        adapter_info: wgpu::AdapterInfo,
    ) -> Self {
        let gpu = Self {
            device,
            queue,
            adapter_info,
        };
        gpu.log_adapter();
        gpu
    }

    /// Whether the adapter renders on the CPU (e.g. Mesa's lavapipe).
    pub fn is_software(&self) -> bool {
        self.adapter_info.device_type == wgpu::DeviceType::Cpu
    }

    /// One line naming the adapter and its backend.
    pub fn describe(&self) -> String {
        let i = &self.adapter_info;
        format!(
            "{} ({:?}, {:?}, driver {} {})",
            i.name, i.backend, i.device_type, i.driver, i.driver_info
        )
    }

    fn log_adapter(&self) {
        tracing::info!(adapter = %self.describe(), "GPU adapter");
        if self.is_software() {
            tracing::warn!(
                "rendering on a software adapter ({}): it runs on the CPU, slower than a GPU",
                self.adapter_info.name
            );
        }
    }
}
