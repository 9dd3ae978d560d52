//! Drawing to an image: a colour target (4× multisampled where the adapter allows, resolved),
//! a depth target, and a copy into a mapped buffer read back as RGBA rows.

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

/// The targets of one image size.
pub struct Offscreen {
    width: u32,
    height: u32,
    colour: wgpu::TextureView,
    resolve: Option<(wgpu::Texture, wgpu::TextureView)>,
    single: Option<wgpu::Texture>,
    depth: wgpu::TextureView,
    readback: wgpu::Buffer,
    row_bytes: u32,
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
        label: Some("offscreen"),
        size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: samples,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    })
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
        let max = gpu.device.limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::Size { width, height, max });
        }
        let device = &gpu.device;
        let samples = renderer.samples();
        let attach = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let copy = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC;
        let (colour, resolve, single) = if samples > 1 {
            let msaa = texture(device, width, height, samples, OFFSCREEN_FORMAT, attach);
            let resolved = texture(device, width, height, 1, OFFSCREEN_FORMAT, copy);
            let view = resolved.create_view(&wgpu::TextureViewDescriptor::default());
            (
                msaa.create_view(&wgpu::TextureViewDescriptor::default()),
                Some((resolved, view)),
                None,
            )
        } else {
            let t = texture(device, width, height, 1, OFFSCREEN_FORMAT, copy);
            (t.create_view(&wgpu::TextureViewDescriptor::default()), None, Some(t))
        };
        let depth = texture(device, width, height, samples, DEPTH_FORMAT, attach)
            .create_view(&wgpu::TextureViewDescriptor::default());
        let row_bytes = (width * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
            * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: u64::from(row_bytes) * u64::from(height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Ok(Self { width, height, colour, resolve, single, depth, readback, row_bytes })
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
        renderer.prepare(device, queue, scene, self.width, self.height)?;
        let mut encoder = device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("offscreen") });
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("scene"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &self.colour,
                    depth_slice: None,
                    resolve_target: self.resolve.as_ref().map(|(_, v)| v),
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
            renderer.paint(&mut pass)?;
        }
        let source = self
            .resolve
            .as_ref()
            .map(|(t, _)| t)
            .or(self.single.as_ref())
            .ok_or_else(|| RenderError::Readback("no target".into()))?;
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: source,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &self.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.row_bytes),
                    rows_per_image: Some(self.height),
                },
            },
            wgpu::Extent3d { width: self.width, height: self.height, depth_or_array_layers: 1 },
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
        let mut rgba = Vec::with_capacity((self.width * self.height * 4) as usize);
        {
            let data =
                slice.get_mapped_range().map_err(|e| RenderError::Readback(e.to_string()))?;
            for row in data.chunks_exact(self.row_bytes as usize) {
                rgba.extend_from_slice(&row[..(self.width * 4) as usize]);
            }
        }
        self.readback.unmap();
        renderer.trim();
        Ok(Image { width: self.width, height: self.height, rgba })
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
