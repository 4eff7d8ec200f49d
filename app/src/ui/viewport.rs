//! The 3D viewport inside egui: an egui_wgpu paint callback. `prepare` renders the [`Frame`]
//! into an off-screen target the size of the viewport times its render scale (the same
//! [`SceneRenderer`] as `taskman render`); `paint` copies it into egui's render pass with a
//! one-triangle blit, filtered where the scale is below 1 (a software rasterizer shades a
//! quarter of the pixels at 0.5).
//! Mouse: drag to orbit, right/middle-drag or shift-drag to pan, scroll to zoom.

use crate::render::gpu::{RenderTarget, SceneRenderer};
use crate::render::{Camera, Frame};

/// GPU resources of the viewport, kept in egui_wgpu's callback resources.
pub struct ViewportResources {
    renderer: SceneRenderer,
    target: Option<RenderTarget>,
    blit: wgpu::RenderPipeline,
    blit_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    bind_group: Option<wgpu::BindGroup>,
    scale: f32,
}

/// The render scales the viewport accepts (its target's size over the viewport's).
pub const RENDER_SCALES: std::ops::RangeInclusive<f32> = 0.25..=1.0;

/// The render scale where none is asked for: half on a CPU device (a software rasterizer
/// such as Mesa's lavapipe shades every pixel on the CPU), full otherwise.
pub fn default_render_scale(cpu_device: bool) -> f32 {
    if cpu_device { 0.5 } else { 1.0 }
}

impl ViewportResources {
    /// Creates the scene renderer and the blit into a framebuffer of `target_format`; the
    /// scene is rendered at `scale` × the viewport's pixels (clamped to [`RENDER_SCALES`]).
    pub fn new(device: &wgpu::Device, target_format: wgpu::TextureFormat, scale: f32) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("taskman blit shader"),
            source: wgpu::ShaderSource::Wgsl(include_str!("../render/blit.wgsl").into()),
        });
        let blit_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("taskman blit layout"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        multisampled: false,
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("taskman blit pipeline layout"),
            bind_group_layouts: &[Some(&blit_layout)],
            immediate_size: 0,
        });
        let blit = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("taskman blit"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                buffers: &[],
                compilation_options: wgpu::PipelineCompilationOptions::default(),
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some(if target_format.is_srgb() {
                    "fs_main_srgb_target"
                } else {
                    "fs_main"
                }),
                targets: &[Some(wgpu::ColorTargetState {
                    format: target_format,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
                compilation_options: wgpu::PipelineCompilationOptions::default(),
            }),
            multiview_mask: None,
            cache: None,
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("taskman blit sampler"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let scale = if scale.is_finite() {
            scale.clamp(*RENDER_SCALES.start(), *RENDER_SCALES.end())
        } else {
            1.0
        };
        Self {
            renderer: SceneRenderer::new(device),
            target: None,
            blit,
            blit_layout,
            sampler,
            bind_group: None,
            scale,
        }
    }
}

/// One frame of the viewport: what to draw, from where, at which pixel size.
pub struct ViewportCallback {
    /// The scene.
    pub frame: Frame,
    /// The camera.
    pub camera: Camera,
    /// Viewport size in physical pixels.
    pub size_px: (u32, u32),
}

impl egui_wgpu::CallbackTrait for ViewportCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &egui_wgpu::ScreenDescriptor,
        encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(r) = resources.get_mut::<ViewportResources>() else {
            return Vec::new();
        };
        let max = device.limits().max_texture_dimension_2d.clamp(1, 8192);
        let scaled = |px: u32| ((px as f32 * r.scale).round() as u32).clamp(1, max);
        let size = (scaled(self.size_px.0), scaled(self.size_px.1));
        if r.target.as_ref().is_none_or(|t| t.size != size) {
            let t = RenderTarget::new(device, size.0, size.1);
            let view = &t.view;
            r.bind_group = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("taskman blit bind group"),
                layout: &r.blit_layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::TextureView(view),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::Sampler(&r.sampler),
                    },
                ],
            }));
            r.target = Some(t);
        }
        if let Some(t) = &r.target {
            r.renderer
                .render(device, queue, encoder, t, &self.frame, &self.camera);
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        let Some(r) = resources.get::<ViewportResources>() else {
            return;
        };
        let Some(bg) = &r.bind_group else { return };
        pass.set_pipeline(&r.blit);
        pass.set_bind_group(0, bg, &[]);
        pass.draw(0..3, 0..1);
    }
}

/// Shows the 3D view filling `ui`'s available space; handles orbit/pan/zoom on `camera`.
/// Without a wgpu render state (e.g. in UI tests) it shows a placeholder text instead.
/// A double click returns the camera to `home`.
pub fn show(ui: &mut egui::Ui, camera: &mut Camera, home: Camera, frame: Frame, has_gpu: bool) {
    let size = ui.available_size().max(egui::vec2(64.0, 64.0));
    let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
    let shift = ui.input(|i| i.modifiers.shift);
    let d = response.drag_delta();
    if response.dragged_by(egui::PointerButton::Primary) && !shift {
        camera.orbit(d.x, d.y);
    } else if response.dragged_by(egui::PointerButton::Secondary)
        || response.dragged_by(egui::PointerButton::Middle)
        || (response.dragged_by(egui::PointerButton::Primary) && shift)
    {
        camera.pan(d.x, d.y, rect.height());
    }
    if response.hovered() {
        let scroll = ui.input(|i| i.smooth_scroll_delta.y);
        if scroll != 0.0 {
            camera.zoom((-scroll * 0.002).exp());
        }
    }
    if response.double_clicked() {
        *camera = home;
    }
    if !has_gpu {
        ui.painter()
            .rect_filled(rect, 0.0, egui::Color32::from_gray(30));
        ui.painter().text(
            rect.center(),
            egui::Align2::CENTER_CENTER,
            format!(
                "3D view needs the wgpu renderer ({} instances)",
                frame.items.len()
            ),
            egui::FontId::proportional(14.0),
            egui::Color32::GRAY,
        );
        return;
    }
    let ppp = ui.ctx().pixels_per_point();
    let size_px = (
        (rect.width() * ppp).round() as u32,
        (rect.height() * ppp).round() as u32,
    );
    ui.painter().add(egui_wgpu::Callback::new_paint_callback(
        rect,
        ViewportCallback {
            frame,
            camera: *camera,
            size_px,
        },
    ));
}
