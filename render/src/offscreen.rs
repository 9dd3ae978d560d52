//! Drawing a view: its target textures (colour, 4× multisampled where the adapter allows and
//! resolved; depth) for a UI to show, and the offscreen image read back as RGBA rows.

use crate::gpu::{Gpu, OFFSCREEN_FORMAT, RenderError};
use crate::renderer::{DEPTH_FORMAT, Renderer};
use crate::scene::Scene;

/// An RGBA image, 8 bits a channel, sRGB, rows top to bottom.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Image {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// `width × height × 4` bytes.
    pub rgba: Vec<u8>,
}

impl Image {
    /// The pixel at (x, y).
    #[must_use]
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = ((y * self.width + x) * 4) as usize;
        [self.rgba[i], self.rgba[i + 1], self.rgba[i + 2], self.rgba[i + 3]]
    }
}

fn texture(
    device: &wgpu::Device,
    width: u32,
    height: u32,
    samples: u32,
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some("view"),
        size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: samples,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    })
}

/// The textures a view is drawn into: colour (multisampled when the renderer is, then resolved),
/// depth, and the single-sampled result (which can be copied, or shown by a UI as a texture).
pub struct ViewTarget {
    width: u32,
    height: u32,
    colour: wgpu::TextureView,
    resolved: wgpu::Texture,
    resolved_view: wgpu::TextureView,
    multisampled: bool,
    depth: wgpu::TextureView,
}

impl ViewTarget {
    /// Textures of `width` × `height` for `renderer` in `format`.
    ///
    /// # Errors
    /// [`RenderError::Size`] for a zero size or one beyond the device's limits.
    pub fn new(
        device: &wgpu::Device,
        renderer: &Renderer,
        format: wgpu::TextureFormat,
        width: u32,
        height: u32,
    ) -> Result<Self, RenderError> {
        let max = device.limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::Size { width, height, max });
        }
        let samples = renderer.samples();
        let attach = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let shown = attach | wgpu::TextureUsages::COPY_SRC | wgpu::TextureUsages::TEXTURE_BINDING;
        let resolved = texture(device, width, height, 1, format, shown);
        let resolved_view = resolved.create_view(&wgpu::TextureViewDescriptor::default());
        let (colour, multisampled) = if samples > 1 {
            (
                texture(device, width, height, samples, format, attach)
                    .create_view(&wgpu::TextureViewDescriptor::default()),
                true,
            )
        } else {
            (resolved.create_view(&wgpu::TextureViewDescriptor::default()), false)
        };
        let depth = texture(device, width, height, samples, DEPTH_FORMAT, attach)
            .create_view(&wgpu::TextureViewDescriptor::default());
        Ok(Self { width, height, colour, resolved, resolved_view, multisampled, depth })
    }

    /// Width and height, pixels.
    #[must_use]
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// The result, to show or to copy.
    #[must_use]
    pub fn texture(&self) -> &wgpu::Texture {
        &self.resolved
    }

    /// A view of the result (for a UI to sample).
    #[must_use]
    pub fn view(&self) -> &wgpu::TextureView {
        &self.resolved_view
    }

    /// Records the draw of the scene `renderer` has prepared into `encoder`.
    ///
    /// # Errors
    /// [`RenderError::Labels`].
    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        renderer: &Renderer,
    ) -> Result<(), RenderError> {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("scene"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &self.colour,
                depth_slice: None,
                resolve_target: self.multisampled.then_some(&self.resolved_view),
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(renderer.clear_colour()),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &self.depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        renderer.paint(&mut pass)
    }
}

/// An offscreen target whose images are read back.
pub struct Offscreen {
    target: ViewTarget,
    readback: wgpu::Buffer,
    row_bytes: u32,
}

impl Offscreen {
    /// Targets for `width` × `height` images drawn by `renderer`.
    ///
    /// # Errors
    /// [`RenderError::Size`] for a zero size or one beyond the device's limits.
    pub fn new(
        gpu: &Gpu,
        renderer: &Renderer,
        width: u32,
        height: u32,
    ) -> Result<Self, RenderError> {
        let target = ViewTarget::new(&gpu.device, renderer, renderer.format(), width, height)?;
        let row_bytes = (width * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
            * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let readback = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: u64::from(row_bytes) * u64::from(height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Ok(Self { target, readback, row_bytes })
    }

    /// The textures it draws into.
    #[must_use]
    pub fn target(&self) -> &ViewTarget {
        &self.target
    }

    /// Draws `scene` and reads the image back.
    ///
    /// # Errors
    /// [`RenderError::Labels`] or [`RenderError::Readback`].
    pub fn render(
        &self,
        gpu: &Gpu,
        renderer: &mut Renderer,
        scene: &Scene,
    ) -> Result<Image, RenderError> {
        let (device, queue) = (&gpu.device, &gpu.queue);
        let (width, height) = self.target.size();
        renderer.prepare(device, queue, scene, width, height)?;
        let mut encoder = device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("offscreen") });
        self.target.record(&mut encoder, renderer)?;
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: self.target.texture(),
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &self.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.row_bytes),
                    rows_per_image: Some(height),
                },
            },
            wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        );
        queue.submit(Some(encoder.finish()));
        let slice = self.readback.slice(..);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        rx.recv()
            .map_err(|e| RenderError::Readback(e.to_string()))?
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let mut rgba = Vec::with_capacity((width * height * 4) as usize);
        {
            let data =
                slice.get_mapped_range().map_err(|e| RenderError::Readback(e.to_string()))?;
            for row in data.chunks_exact(self.row_bytes as usize) {
                rgba.extend_from_slice(&row[..(width * 4) as usize]);
            }
        }
        self.readback.unmap();
        renderer.trim();
        Ok(Image { width, height, rgba })
    }
}

/// Draws one scene to an image on a headless device: the short way for the command line.
///
/// # Errors
/// Any [`RenderError`].
pub fn render_image(
    scene: &Scene,
    width: u32,
    height: u32,
) -> Result<(Image, String), RenderError> {
    let gpu = Gpu::headless()?;
    let mut renderer =
        Renderer::new(&gpu.device, &gpu.queue, OFFSCREEN_FORMAT, if gpu.msaa { 4 } else { 1 });
    let target = Offscreen::new(&gpu, &renderer, width, height)?;
    let image = target.render(&gpu, &mut renderer, scene)?;
    Ok((image, gpu.describe()))
}
