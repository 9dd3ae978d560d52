//! The GPU device: found without a window for headless rendering (Mesa's lavapipe or llvmpipe
//! on a machine without a GPU; `WGPU_BACKEND` picks the backend), or given by a host that already
//! has one (eframe).

use thiserror::Error;

/// Why the view could not be drawn.
#[derive(Debug, Error)]
pub enum RenderError {
    /// No adapter: no GPU and no software renderer (install Mesa's `mesa-vulkan-drivers`).
    #[error(
        "no graphics adapter found ({0}); on a machine without a GPU install Mesa's software Vulkan (mesa-vulkan-drivers)"
    )]
    NoAdapter(String),
    /// The adapter refused a device.
    #[error("the graphics device could not be opened: {0}")]
    Device(String),
    /// Reading the image back failed.
    #[error("reading the image back failed: {0}")]
    Readback(String),
    /// The labels could not be prepared.
    #[error("labels: {0}")]
    Labels(String),
    /// A size of zero or beyond the device's limits.
    #[error("image size {width}×{height} is not drawable (at most {max} a side)")]
    Size {
        /// Width asked for.
        width: u32,
        /// Height asked for.
        height: u32,
        /// The device's limit.
        max: u32,
    },
}

/// A device and its queue.
pub struct Gpu {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// What the adapter is (for reports: "llvmpipe (LLVM 15.0.6)").
    pub adapter: wgpu::AdapterInfo,
    /// Whether 4× multisampling is available for the colour format used.
    pub msaa: bool,
}

/// The colour format of offscreen images: the workstation view's own (the shaders encode sRGB).
/// An sRGB format draws the same image but costs lavapipe a third more for an empty frame at 4×
/// MSAA (11.5 against 7.8 ms at 1280×720), most of it in the resolve.
pub const OFFSCREEN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

impl Gpu {
    /// Opens a device without a window.
    ///
    /// # Errors
    /// [`RenderError::NoAdapter`] or [`RenderError::Device`].
    pub fn headless() -> Result<Self, RenderError> {
        Self::open(wgpu::InstanceDescriptor::new_without_display_handle_from_env())
    }

    /// Opens a device without a window on these backends only (the snapshot tests pin Vulkan:
    /// backends differ by a few pixels on thin lines).
    ///
    /// # Errors
    /// [`RenderError::NoAdapter`] or [`RenderError::Device`].
    pub fn headless_on(backends: wgpu::Backends) -> Result<Self, RenderError> {
        let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle();
        descriptor.backends = backends;
        Self::open(descriptor)
    }

    fn open(descriptor: wgpu::InstanceDescriptor) -> Result<Self, RenderError> {
        let instance = wgpu::Instance::new(descriptor);
        let adapter =
            pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions::default()))
                .map_err(|e| RenderError::NoAdapter(e.to_string()))?;
        let limits = wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits());
        let descriptor = wgpu::DeviceDescriptor {
            label: Some("teleassist"),
            required_limits: limits,
            ..Default::default()
        };
        let (device, queue) = pollster::block_on(adapter.request_device(&descriptor))
            .map_err(|e| RenderError::Device(e.to_string()))?;
        let msaa =
            adapter.get_texture_format_features(OFFSCREEN_FORMAT).flags.sample_count_supported(4);
        Ok(Self { device, queue, adapter: adapter.get_info(), msaa })
    }

    /// A one-line description of the adapter.
    #[must_use]
    pub fn describe(&self) -> String {
        format!(
            "{} ({:?}, {:?})",
            self.adapter.name, self.adapter.backend, self.adapter.device_type
        )
    }
}
