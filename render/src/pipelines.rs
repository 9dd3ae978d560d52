//! The render pipelines of a frame: lit instanced meshes, sphere impostors, flat lines and
//! translucent patches, all sharing one layout of globals and the same targets.

use crate::frame::{FlatVertex, InstanceRaw, SphereRaw};
use crate::renderer::{DEPTH_FORMAT, MeshVertex};

fn pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    shader: &wgpu::ShaderModule,
    buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
    (format, samples): (wgpu::TextureFormat, u32),
    topology: wgpu::PrimitiveTopology,
    blend: bool,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("teleassist pipeline"),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: shader,
            entry_point: Some("vs_main"),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            buffers,
        },
        primitive: wgpu::PrimitiveState {
            topology,
            cull_mode: if topology == wgpu::PrimitiveTopology::TriangleList && !blend {
                Some(wgpu::Face::Back)
            } else {
                None
            },
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(!blend),
            depth_compare: Some(wgpu::CompareFunction::LessEqual),
            stencil: wgpu::StencilState::default(),
            bias: wgpu::DepthBiasState::default(),
        }),
        multisample: wgpu::MultisampleState { count: samples, ..Default::default() },
        fragment: Some(wgpu::FragmentState {
            module: shader,
            entry_point: Some("fs_main"),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend: Some(if blend {
                    wgpu::BlendState::ALPHA_BLENDING
                } else {
                    wgpu::BlendState::REPLACE
                }),
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

const INSTANCE_ATTRIBUTES: [wgpu::VertexAttribute; 6] = wgpu::vertex_attr_array![2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Float32x4, 6 => Float32x4, 7 => Float32x4];
const MESH_ATTRIBUTES: [wgpu::VertexAttribute; 2] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
const SPHERE_ATTRIBUTES: [wgpu::VertexAttribute; 3] =
    wgpu::vertex_attr_array![0 => Float32x4, 1 => Float32x4, 2 => Float32x4];
const FLAT_ATTRIBUTES: [wgpu::VertexAttribute; 2] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x4];

/// The four pipelines of a frame.
pub(crate) struct Pipelines {
    pub(crate) lit: wgpu::RenderPipeline,
    pub(crate) spheres: wgpu::RenderPipeline,
    pub(crate) lines: wgpu::RenderPipeline,
    pub(crate) translucent: wgpu::RenderPipeline,
}

/// The shader module of `shaders/NAME.wgsl`, with `shaders/globals.wgsl` put before it.
macro_rules! shader {
    ($name:literal) => {
        wgpu::ShaderModuleDescriptor {
            label: Some($name),
            source: wgpu::ShaderSource::Wgsl(std::borrow::Cow::Borrowed(concat!(
                include_str!("../shaders/globals.wgsl"),
                include_str!(concat!("../shaders/", $name, ".wgsl"))
            ))),
        }
    };
}

impl Pipelines {
    pub(crate) fn new(
        device: &wgpu::Device,
        layout: &wgpu::PipelineLayout,
        target: (wgpu::TextureFormat, u32),
    ) -> Self {
        let mesh_shader = device.create_shader_module(shader!("mesh"));
        let flat_shader = device.create_shader_module(shader!("flat"));
        let sphere_shader = device.create_shader_module(shader!("sphere"));
        let sphere_buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<SphereRaw>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &SPHERE_ATTRIBUTES,
        })];
        let mesh_buffers = [
            Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<MeshVertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &MESH_ATTRIBUTES,
            }),
            Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<InstanceRaw>() as u64,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &INSTANCE_ATTRIBUTES,
            }),
        ];
        let flat_buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<FlatVertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &FLAT_ATTRIBUTES,
        })];
        let lit = pipeline(
            device,
            layout,
            &mesh_shader,
            &mesh_buffers,
            target,
            wgpu::PrimitiveTopology::TriangleList,
            false,
        );
        let lines = pipeline(
            device,
            layout,
            &flat_shader,
            &flat_buffers,
            target,
            wgpu::PrimitiveTopology::LineList,
            false,
        );
        let spheres = pipeline(
            device,
            layout,
            &sphere_shader,
            &sphere_buffers,
            target,
            wgpu::PrimitiveTopology::TriangleList,
            false,
        );
        let translucent = pipeline(
            device,
            layout,
            &flat_shader,
            &flat_buffers,
            target,
            wgpu::PrimitiveTopology::TriangleList,
            true,
        );
        Self { lit, spheres, lines, translucent }
    }
}
