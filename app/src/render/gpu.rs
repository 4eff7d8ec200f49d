//! The wgpu side: pipeline, uploaded meshes, instance buffer, and the colour + depth target
//! a [`Frame`] is rendered into (read back for PNGs, or drawn into egui by the viewport).

use std::collections::HashMap;
use std::ops::Range;
use std::sync::Arc;

use bytemuck::{Pod, Zeroable};
use engine::model::MeshData;
use wgpu::util::DeviceExt;

use super::camera::Camera;
use super::geometry::{self, MeshGeometry, Vertex};
use super::scene::{Frame, Instance, MeshRef, Prim};

/// Colour format of the scene target: 8-bit RGBA holding sRGB-encoded values (the shader
/// encodes), so no sRGB view formats are needed.
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// Depth format of the scene target.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct Uniforms {
    view_proj: [[f32; 4]; 4],
    eye: [f32; 4],
    light_dir: [f32; 4],
}

struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    count: u32,
}

impl GpuMesh {
    fn new(device: &wgpu::Device, m: &MeshGeometry) -> Option<Self> {
        if m.indices.is_empty() || m.vertices.is_empty() {
            return None;
        }
        Some(Self {
            vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("taskman mesh vertices"),
                contents: bytemuck::cast_slice(&m.vertices),
                usage: wgpu::BufferUsages::VERTEX,
            }),
            indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("taskman mesh indices"),
                contents: bytemuck::cast_slice(&m.indices),
                usage: wgpu::BufferUsages::INDEX,
            }),
            count: m.indices.len() as u32,
        })
    }
}

/// A colour + depth texture pair the scene is rendered into.
pub struct RenderTarget {
    /// The colour texture ([`COLOR_FORMAT`], copyable, sampleable).
    pub color: wgpu::Texture,
    /// The colour view (render attachment; sampling yields sRGB-encoded values).
    pub view: wgpu::TextureView,
    depth: wgpu::TextureView,
    /// Size in pixels.
    pub size: (u32, u32),
}

impl RenderTarget {
    /// A target of `width` × `height` pixels (each clamped to 1..=8192).
    pub fn new(device: &wgpu::Device, width: u32, height: u32) -> Self {
        let size = (width.clamp(1, 8192), height.clamp(1, 8192));
        let extent = wgpu::Extent3d {
            width: size.0,
            height: size.1,
            depth_or_array_layers: 1,
        };
        let color = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("taskman scene colour"),
            size: extent,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: COLOR_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let depth = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("taskman scene depth"),
            size: extent,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: DEPTH_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        });
        let view = color.create_view(&wgpu::TextureViewDescriptor::default());
        Self {
            color,
            view,
            depth: depth.create_view(&wgpu::TextureViewDescriptor::default()),
            size,
        }
    }
}

/// Renders [`Frame`]s: one pipeline, unit primitives and loaded mesh parts uploaded once,
/// one instance buffer rewritten per frame.
pub struct SceneRenderer {
    pipeline: wgpu::RenderPipeline,
    /// The same shading, alpha-blended without depth writes (translucent instances).
    translucent: wgpu::RenderPipeline,
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    prims: [Option<GpuMesh>; 3],
    /// Loaded meshes by `Arc` address; the `Arc` is kept so the address stays unique.
    meshes: HashMap<usize, (Arc<MeshData>, Vec<Option<GpuMesh>>)>,
    instances: wgpu::Buffer,
    instance_capacity: usize,
    scratch: Vec<Instance>,
}

/// Which uploaded mesh a run of instances uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Key {
    Prim(u8),
    Part(usize, usize),
}

fn key(m: &MeshRef) -> Key {
    match m {
        MeshRef::Prim(Prim::Box) => Key::Prim(0),
        MeshRef::Prim(Prim::Cylinder) => Key::Prim(1),
        MeshRef::Prim(Prim::Sphere) => Key::Prim(2),
        MeshRef::Part(mesh, i) => Key::Part(Arc::as_ptr(mesh) as usize, *i),
    }
}

impl SceneRenderer {
    /// Creates the pipeline and uploads the unit primitives.
    pub fn new(device: &wgpu::Device) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("taskman scene shader"),
            source: wgpu::ShaderSource::Wgsl(include_str!("scene.wgsl").into()),
        });
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("taskman scene uniforms"),
            size: std::mem::size_of::<Uniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("taskman scene bind group layout"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("taskman scene bind group"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniforms.as_entire_binding(),
            }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("taskman scene pipeline layout"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let vertex_attrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
        let instance_attrs = wgpu::vertex_attr_array![
            2 => Float32x4, 3 => Float32x4, 4 => Float32x4,
            5 => Float32x4, 6 => Float32x4, 7 => Float32x4
        ];
        let make = |label, blend, depth_write| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_main"),
                    buffers: &[
                        Some(wgpu::VertexBufferLayout {
                            array_stride: std::mem::size_of::<Vertex>() as u64,
                            step_mode: wgpu::VertexStepMode::Vertex,
                            attributes: &vertex_attrs,
                        }),
                        Some(wgpu::VertexBufferLayout {
                            array_stride: std::mem::size_of::<Instance>() as u64,
                            step_mode: wgpu::VertexStepMode::Instance,
                            attributes: &instance_attrs,
                        }),
                    ],
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    cull_mode: None,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(depth_write),
                    depth_compare: Some(wgpu::CompareFunction::Less),
                    stencil: wgpu::StencilState::default(),
                    bias: wgpu::DepthBiasState::default(),
                }),
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("fs_main"),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: COLOR_FORMAT,
                        blend,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let pipeline = make("taskman scene pipeline", None, true);
        // Translucent instances (a replay's ghost): blended over what is drawn, tested against
        // the depth of the opaque scene but not writing it.
        let translucent = make(
            "taskman translucent pipeline",
            Some(wgpu::BlendState::ALPHA_BLENDING),
            false,
        );
        let prims = [
            GpuMesh::new(device, &geometry::unit_box()),
            GpuMesh::new(device, &geometry::unit_cylinder()),
            GpuMesh::new(device, &geometry::unit_sphere()),
        ];
        let instance_capacity = 256;
        Self {
            pipeline,
            translucent,
            uniforms,
            bind_group,
            prims,
            meshes: HashMap::new(),
            instances: Self::instance_buffer(device, instance_capacity),
            instance_capacity,
            scratch: Vec::new(),
        }
    }

    fn instance_buffer(device: &wgpu::Device, n: usize) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("taskman scene instances"),
            size: (n.max(1) * std::mem::size_of::<Instance>()) as u64,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    fn upload_meshes(&mut self, device: &wgpu::Device, frame: &Frame) {
        for it in &frame.items {
            if let MeshRef::Part(mesh, _) = &it.mesh {
                let addr = Arc::as_ptr(mesh) as usize;
                self.meshes.entry(addr).or_insert_with(|| {
                    let parts = mesh
                        .parts
                        .iter()
                        .map(|p| {
                            GpuMesh::new(
                                device,
                                &geometry::from_triangles(&p.vertices, &p.triangles),
                            )
                        })
                        .collect();
                    (mesh.clone(), parts)
                });
            }
        }
    }

    fn mesh(&self, k: Key) -> Option<&GpuMesh> {
        match k {
            Key::Prim(i) => self.prims.get(usize::from(i))?.as_ref(),
            Key::Part(addr, i) => self.meshes.get(&addr)?.1.get(i)?.as_ref(),
        }
    }

    /// Encodes the rendering of `frame` seen by `camera` into `target` (clears it first).
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &RenderTarget,
        frame: &Frame,
        camera: &Camera,
    ) {
        self.upload_meshes(device, frame);
        // Group instances by mesh: one draw call per mesh, the opaque ones first, then the
        // translucent ones (alpha below 1) blended over them.
        let mut order: Vec<((bool, Key), usize)> = frame
            .items
            .iter()
            .enumerate()
            .map(|(i, it)| ((it.instance.color[3] < 1.0, key(&it.mesh)), i))
            .collect();
        order.sort_unstable();
        self.scratch.clear();
        let mut runs: Vec<((bool, Key), Range<u32>)> = Vec::new();
        for &(k, i) in &order {
            let n = self.scratch.len() as u32;
            self.scratch.push(frame.items[i].instance);
            match runs.last_mut() {
                Some((last, r)) if *last == k => r.end = n + 1,
                _ => runs.push((k, n..n + 1)),
            }
        }
        if self.scratch.len() > self.instance_capacity {
            self.instance_capacity = self.scratch.len().next_power_of_two();
            self.instances = Self::instance_buffer(device, self.instance_capacity);
        }
        if !self.scratch.is_empty() {
            queue.write_buffer(&self.instances, 0, bytemuck::cast_slice(&self.scratch));
        }
        let aspect = target.size.0 as f32 / target.size.1 as f32;
        let eye = camera.eye();
        // Key light from above, over the viewer's right shoulder.
        let light = (eye - camera.target).normalize_or_zero() + rapier3d::math::Vec3::Z * 0.8;
        let u = Uniforms {
            view_proj: camera.view_proj(aspect).to_cols_array_2d(),
            eye: [eye.x, eye.y, eye.z, 1.0],
            light_dir: [light.x, light.y, light.z, 0.0],
        };
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&u));
        let bg = frame.background;
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("taskman scene pass"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &target.view,
                resolve_target: None,
                ops: wgpu::Operations {
                    // Stored as given: the target holds sRGB-encoded values.
                    load: wgpu::LoadOp::Clear(wgpu::Color {
                        r: f64::from(bg[0].clamp(0.0, 1.0)),
                        g: f64::from(bg[1].clamp(0.0, 1.0)),
                        b: f64::from(bg[2].clamp(0.0, 1.0)),
                        a: f64::from(bg[3].clamp(0.0, 1.0)),
                    }),
                    store: wgpu::StoreOp::Store,
                },
                depth_slice: None,
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &target.depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            occlusion_query_set: None,
            timestamp_writes: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_vertex_buffer(1, self.instances.slice(..));
        let mut blending = false;
        for ((translucent, k), range) in runs {
            if translucent && !blending {
                pass.set_pipeline(&self.translucent);
                blending = true;
            }
            let Some(m) = self.mesh(k) else { continue };
            pass.set_vertex_buffer(0, m.vertices.slice(..));
            pass.set_index_buffer(m.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..m.count, 0, range);
        }
    }
}
