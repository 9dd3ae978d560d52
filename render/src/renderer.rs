//! The renderer: the meshes kept on the GPU, the labels, and one frame's upload and draw over the
//! pipelines of `pipelines`. It records into a render pass
//! over attachments the caller gives (an offscreen image, or the console's texture).

use std::collections::HashMap;
use std::sync::Arc;

use bytemuck::{Pod, Zeroable};
use wgpu::util::DeviceExt;

use crate::frame::{FlatVertex, Frame, InstanceRaw};
use crate::gpu::RenderError;
use crate::labels::Labels;
use crate::mesh::gpu_count;
use crate::pipelines::Pipelines;
use crate::scene::{Mesh, Scene};

/// The depth format of every target.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub(crate) struct MeshVertex {
    position: [f32; 3],
    normal: [f32; 3],
}

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    eye: [f32; 4],
    right: [f32; 4],
    up: [f32; 4],
    /// x: 1 when the shaders encode sRGB (the target's format does not).
    output: [f32; 4],
}

struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    count: u32,
}

impl GpuMesh {
    fn new(device: &wgpu::Device, mesh: &Mesh) -> Self {
        let vertices: Vec<MeshVertex> = mesh
            .positions
            .iter()
            .zip(&mesh.normals)
            .map(|(p, n)| MeshVertex { position: p.to_array(), normal: n.to_array() })
            .collect();
        let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("mesh vertices"),
            contents: bytemuck::cast_slice(&vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("mesh indices"),
            contents: bytemuck::cast_slice(&mesh.indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        Self { vertices, indices, count: gpu_count(mesh.indices.len()) }
    }
}

/// Which mesh a batch of instances draws.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
enum MeshKey {
    Scene(usize),
    Arrow,
    ArrowCoarse,
    Tube,
}

struct Prepared {
    batches: Vec<(MeshKey, wgpu::Buffer, u32)>,
    spheres: Option<(wgpu::Buffer, u32)>,
    lines: Option<(wgpu::Buffer, u32)>,
    translucent: Option<(wgpu::Buffer, u32)>,
    clear: wgpu::Color,
}

/// Draws scenes.
pub struct Renderer {
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    lit: wgpu::RenderPipeline,
    spheres: wgpu::RenderPipeline,
    lines: wgpu::RenderPipeline,
    translucent: wgpu::RenderPipeline,
    builtin: HashMap<MeshKey, GpuMesh>,
    scene_meshes: HashMap<usize, (Arc<Mesh>, GpuMesh)>,
    labels: Labels,
    prepared: Option<Prepared>,
    samples: u32,
    format: wgpu::TextureFormat,
    encode_srgb: bool,
}

impl Renderer {
    /// A renderer for targets of `format` with `samples` per pixel (1 or 4).
    #[must_use]
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        format: wgpu::TextureFormat,
        samples: u32,
    ) -> Self {
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout: &bind_layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: globals.as_entire_binding() }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("teleassist"),
            bind_group_layouts: &[Some(&bind_layout)],
            immediate_size: 0,
        });
        let Pipelines { lit, spheres, lines, translucent } =
            Pipelines::new(device, &layout, (format, samples));
        let mut builtin = HashMap::new();
        builtin.insert(MeshKey::Arrow, GpuMesh::new(device, &Mesh::arrow()));
        builtin.insert(MeshKey::ArrowCoarse, GpuMesh::new(device, &Mesh::arrow_coarse()));
        builtin.insert(MeshKey::Tube, GpuMesh::new(device, &Mesh::frustum(12, 1.0)));
        let labels = Labels::new(device, queue, format, samples, DEPTH_FORMAT);
        Self {
            globals,
            bind_group,
            lit,
            spheres,
            lines,
            translucent,
            builtin,
            scene_meshes: HashMap::new(),
            labels,
            prepared: None,
            samples,
            format,
            encode_srgb: !format.is_srgb(),
        }
    }

    /// The colour format the renderer draws into.
    #[must_use]
    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    /// Samples per pixel the renderer was made for.
    #[must_use]
    pub fn samples(&self) -> u32 {
        self.samples
    }

    /// Uploads a scene for a `width` × `height` target.
    ///
    /// # Errors
    /// [`RenderError::Labels`] when the labels cannot be prepared.
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        width: u32,
        height: u32,
    ) -> Result<(), RenderError> {
        let frame = Frame::build(scene, width, height);
        let aspect = width as f32 / height.max(1) as f32;
        let view = scene.camera.view();
        let globals = Globals {
            view_proj: scene.camera.view_projection(aspect).to_cols_array_2d(),
            eye: scene.camera.eye().extend(1.0).to_array(),
            right: [view.x_axis.x, view.y_axis.x, view.z_axis.x, 0.0],
            up: [view.x_axis.y, view.y_axis.y, view.z_axis.y, 0.0],
            output: [f32::from(u8::from(self.encode_srgb)), 0.0, 0.0, 0.0],
        };
        queue.write_buffer(&self.globals, 0, bytemuck::bytes_of(&globals));
        // Keep on the GPU the meshes this scene refers to, and only those.
        let present: HashMap<usize, &Arc<Mesh>> =
            scene.meshes.iter().map(|m| (Arc::as_ptr(m) as usize, m)).collect();
        self.scene_meshes.retain(|key, _| present.contains_key(key));
        for (key, mesh) in &present {
            self.scene_meshes
                .entry(*key)
                .or_insert_with(|| (Arc::clone(mesh), GpuMesh::new(device, mesh)));
        }
        let instances = |label: &str, list: &[InstanceRaw]| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(list),
                usage: wgpu::BufferUsages::VERTEX,
            })
        };
        let mut batches = Vec::new();
        for (mesh, list) in &frame.meshes {
            if let Some(m) = scene.meshes.get(*mesh) {
                batches.push((
                    MeshKey::Scene(Arc::as_ptr(m) as usize),
                    instances("instances", list),
                    gpu_count(list.len()),
                ));
            }
        }
        for (key, list) in [
            (MeshKey::Arrow, &frame.arrows),
            (MeshKey::ArrowCoarse, &frame.arrows_coarse),
            (MeshKey::Tube, &frame.tubes),
        ] {
            if !list.is_empty() {
                batches.push((key, instances("markers", list), gpu_count(list.len())));
            }
        }
        let flat = |list: &[FlatVertex]| {
            (!list.is_empty()).then(|| {
                let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("flat"),
                    contents: bytemuck::cast_slice(list),
                    usage: wgpu::BufferUsages::VERTEX,
                });
                (buffer, gpu_count(list.len()))
            })
        };
        let spheres = (!frame.spheres.is_empty()).then(|| {
            let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("spheres"),
                contents: bytemuck::cast_slice(&frame.spheres),
                usage: wgpu::BufferUsages::VERTEX,
            });
            (buffer, gpu_count(frame.spheres.len()))
        });
        let encode = |c: f32| if self.encode_srgb { srgb_encode(c) } else { c };
        let [r, g, b] = [0, 1, 2].map(|i| f64::from(encode(scene.background[i])));
        let a = f64::from(scene.background[3]);
        self.prepared = Some(Prepared {
            batches,
            spheres,
            lines: flat(&frame.lines),
            translucent: flat(&frame.translucent),
            clear: wgpu::Color { r, g, b, a },
        });
        self.labels.prepare(device, queue, &frame.labels, width, height)
    }

    /// The background colour of the prepared scene.
    #[must_use]
    pub fn clear_colour(&self) -> wgpu::Color {
        self.prepared.as_ref().map_or(wgpu::Color::BLACK, |p| p.clear)
    }

    /// Draws the prepared scene into a pass whose attachments match the renderer's format,
    /// samples and [`DEPTH_FORMAT`].
    ///
    /// # Errors
    /// [`RenderError::Labels`].
    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>) -> Result<(), RenderError> {
        let Some(prepared) = &self.prepared else { return Ok(()) };
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_pipeline(&self.lit);
        for (key, instances, count) in &prepared.batches {
            let mesh = match key {
                MeshKey::Scene(k) => self.scene_meshes.get(k).map(|(_, m)| m),
                other => self.builtin.get(other),
            };
            let Some(mesh) = mesh else { continue };
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_vertex_buffer(1, instances.slice(..));
            pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..mesh.count, 0, 0..*count);
        }
        if let Some((buffer, count)) = &prepared.spheres {
            pass.set_pipeline(&self.spheres);
            pass.set_vertex_buffer(0, buffer.slice(..));
            pass.draw(0..3, 0..*count);
        }
        if let Some((buffer, count)) = &prepared.lines {
            pass.set_pipeline(&self.lines);
            pass.set_vertex_buffer(0, buffer.slice(..));
            pass.draw(0..*count, 0..1);
        }
        if let Some((buffer, count)) = &prepared.translucent {
            pass.set_pipeline(&self.translucent);
            pass.set_vertex_buffer(0, buffer.slice(..));
            pass.draw(0..*count, 0..1);
        }
        self.labels.render(pass)
    }

    /// Frees what the last frames no longer use (glyphs).
    pub fn trim(&mut self) {
        self.labels.trim();
    }
}

/// The sRGB encoding of a linear value (what an sRGB target does in hardware).
fn srgb_encode(c: f32) -> f32 {
    let c = c.max(0.0);
    if c <= 0.003_130_8 { c * 12.92 } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 }
}
