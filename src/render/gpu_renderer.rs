//! Draws scene snapshots with wgpu into colour, linear depth and mask targets and reads them back.

use std::collections::HashMap;

use nalgebra::Matrix4;

use super::batch::{Batch, Vertex};
use super::cache::{TextureCache, texture_bind_group};
use super::gpu::{Gpu, RenderError};
use super::projection::clip_from_camera;
use super::renderer::{RenderOutput, image_size};
use super::shaders::SCENE_WGSL;
use super::shading::{AMBIENT, BACKGROUND_RGB, DIFFUSE, light_dir_world};
use crate::geometry::camera::Camera;
use crate::scene::snapshot::SceneSnapshot;
use crate::scene::texture::Texture;

const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
const DEPTH_M_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Float;
const MASK_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;
const Z_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct FrameUniform {
    clip_from_world: [[f32; 4]; 4],
    camera_from_world: [[f32; 4]; 4],
    light_dir_world: [f32; 4],
    lighting: [f32; 4],
}

struct Targets {
    color: wgpu::Texture,
    depth_m: wgpu::Texture,
    mask: wgpu::Texture,
    z: wgpu::TextureView,
    readback: [wgpu::Buffer; 3],
    padded_row_bytes: u32,
}

/// The wgpu renderer; it never creates a window and works with any [`Gpu`].
pub struct GpuRenderer {
    gpu: Gpu,
    /// Two-sided (meshes from files) and back-face culled (closed primitives).
    pipelines: [wgpu::RenderPipeline; 2],
    frame_buffer: wgpu::Buffer,
    frame_bind_group: wgpu::BindGroup,
    texture_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    white: wgpu::BindGroup,
    textures: TextureCache,
    batch: Batch,
    vertex_buffer: Option<wgpu::Buffer>,
    index_buffer: Option<wgpu::Buffer>,
    targets: HashMap<(u32, u32), Targets>,
}

fn to_f32_cols(m: &Matrix4<f64>) -> [[f32; 4]; 4] {
    std::array::from_fn(|c| std::array::from_fn(|r| m[(r, c)] as f32))
}

/// A buffer of at least `bytes` (grown to the next power of two), reusing `current` when it fits.
fn ensure_buffer(
    device: &wgpu::Device,
    current: &mut Option<wgpu::Buffer>,
    bytes: u64,
    usage: wgpu::BufferUsages,
    label: &str,
) {
    if current.as_ref().is_some_and(|b| b.size() >= bytes) {
        return;
    }
    *current = Some(device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: bytes.next_power_of_two().max(1024),
        usage: usage | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    }));
}

impl GpuRenderer {
    pub fn new(gpu: Gpu) -> Self {
        let device = &gpu.device;
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("scene.wgsl"),
            source: wgpu::ShaderSource::Wgsl(SCENE_WGSL.into()),
        });
        let frame_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame layout"),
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
        let texture_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("texture layout"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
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
            label: Some("scene pipeline layout"),
            bind_group_layouts: &[Some(&frame_layout), Some(&texture_layout)],
            immediate_size: 0,
        });
        let vertex_attributes = wgpu::vertex_attr_array![
            0 => Float32x3, 1 => Float32x3, 2 => Float32x2, 3 => Float32x4, 4 => Uint32x2
        ];
        let plain = |format| {
            Some(wgpu::ColorTargetState {
                format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })
        };
        let pipeline = |cull_mode| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("scene pipeline"),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &shader,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: std::mem::size_of::<Vertex>() as u64,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &vertex_attributes,
                    })],
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    cull_mode,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: Z_FORMAT,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(wgpu::CompareFunction::Less),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &shader,
                    entry_point: Some("fs_main"),
                    compilation_options: Default::default(),
                    targets: &[
                        plain(COLOR_FORMAT),
                        plain(DEPTH_M_FORMAT),
                        plain(MASK_FORMAT),
                    ],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        // Culling halves the rasteriser's work on software adapters; meshes from files may have
        // either winding, so they are drawn two-sided.
        let pipelines = [pipeline(None), pipeline(Some(wgpu::Face::Back))];
        let frame_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame uniform"),
            size: std::mem::size_of::<FrameUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let frame_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame bind group"),
            layout: &frame_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: frame_buffer.as_entire_binding(),
            }],
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("diffuse sampler"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let white = texture_bind_group(
            device,
            &gpu.queue,
            &texture_layout,
            &sampler,
            &Texture::from_rgba(1, 1, vec![255; 4]),
        );
        Self {
            pipelines,
            frame_buffer,
            frame_bind_group,
            texture_layout,
            sampler,
            white,
            textures: TextureCache::default(),
            batch: Batch::default(),
            vertex_buffer: None,
            index_buffer: None,
            targets: HashMap::new(),
            gpu,
        }
    }

    fn targets(&mut self, width: u32, height: u32) -> &Targets {
        let device = &self.gpu.device;
        self.targets.entry((width, height)).or_insert_with(|| {
            let size = wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            };
            let texture = |label, format, usage| {
                device.create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size,
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage,
                    view_formats: &[],
                })
            };
            let readable = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC;
            // All three targets have 4 bytes per pixel; rows are padded to 256 bytes for the copy.
            let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
            let padded_row_bytes = (width * 4).div_ceil(align) * align;
            let readback = |label| {
                device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(label),
                    size: padded_row_bytes as u64 * height as u64,
                    usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                })
            };
            Targets {
                color: texture("colour target", COLOR_FORMAT, readable),
                depth_m: texture("depth target", DEPTH_M_FORMAT, readable),
                mask: texture("mask target", MASK_FORMAT, readable),
                z: texture("z buffer", Z_FORMAT, wgpu::TextureUsages::RENDER_ATTACHMENT)
                    .create_view(&wgpu::TextureViewDescriptor::default()),
                readback: [
                    readback("colour readback"),
                    readback("depth readback"),
                    readback("mask readback"),
                ],
                padded_row_bytes,
            }
        })
    }

    /// Renders `snapshot` through `camera` and reads back colour, depth and mask.
    pub fn render(
        &mut self,
        snapshot: &SceneSnapshot,
        camera: &Camera,
    ) -> Result<RenderOutput, RenderError> {
        let max = self.gpu.device.limits().max_texture_dimension_2d;
        let (width, height) = image_size(camera, max)?;
        let k = camera.intrinsics;
        let device = self.gpu.device.clone();
        let queue = self.gpu.queue.clone();

        let camera_from_world = camera.camera_from_world().to_homogeneous();
        let light = light_dir_world();
        let frame = FrameUniform {
            clip_from_world: to_f32_cols(&(clip_from_camera(&k) * camera_from_world)),
            camera_from_world: to_f32_cols(&camera_from_world),
            light_dir_world: [light[0], light[1], light[2], 0.0],
            lighting: [AMBIENT, DIFFUSE, 0.0, 0.0],
        };
        queue.write_buffer(&self.frame_buffer, 0, bytemuck::bytes_of(&frame));

        self.targets(width, height);
        self.batch.build(snapshot);
        for item in &snapshot.items {
            if let Some(t) = &item.material.texture {
                self.textures
                    .ensure(&device, &queue, &self.texture_layout, &self.sampler, t);
            }
        }
        let vertex_bytes: &[u8] = bytemuck::cast_slice(&self.batch.vertices);
        let index_bytes: &[u8] = bytemuck::cast_slice(&self.batch.indices);
        ensure_buffer(
            &device,
            &mut self.vertex_buffer,
            vertex_bytes.len() as u64,
            wgpu::BufferUsages::VERTEX,
            "vertices",
        );
        ensure_buffer(
            &device,
            &mut self.index_buffer,
            index_bytes.len() as u64,
            wgpu::BufferUsages::INDEX,
            "indices",
        );
        let (vertex_buffer, index_buffer) = (
            self.vertex_buffer.as_ref().unwrap(),
            self.index_buffer.as_ref().unwrap(),
        );
        if !vertex_bytes.is_empty() {
            queue.write_buffer(vertex_buffer, 0, vertex_bytes);
            queue.write_buffer(index_buffer, 0, index_bytes);
        }

        let targets = &self.targets[&(width, height)];
        let views = [&targets.color, &targets.depth_m, &targets.mask]
            .map(|t| t.create_view(&Default::default()));
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("render"),
        });
        {
            let attachment = |view, clear: wgpu::Color| {
                Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(clear),
                        store: wgpu::StoreOp::Store,
                    },
                })
            };
            // A pale sky where nothing is drawn (free views); the far plane in the depth target.
            let background = wgpu::Color {
                r: BACKGROUND_RGB[0] as f64,
                g: BACKGROUND_RGB[1] as f64,
                b: BACKGROUND_RGB[2] as f64,
                a: 1.0,
            };
            let far = wgpu::Color {
                r: k.far_m,
                g: 0.0,
                b: 0.0,
                a: 0.0,
            };
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("scene pass"),
                color_attachments: &[
                    attachment(&views[0], background),
                    attachment(&views[1], far),
                    attachment(&views[2], wgpu::Color::TRANSPARENT),
                ],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &targets.z,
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
            pass.set_bind_group(0, &self.frame_bind_group, &[]);
            pass.set_vertex_buffer(0, vertex_buffer.slice(..));
            pass.set_index_buffer(index_buffer.slice(..), wgpu::IndexFormat::Uint32);
            // One draw per texture: state changes and draw calls dominate on software adapters.
            for range in &self.batch.ranges {
                pass.set_pipeline(&self.pipelines[range.cull_back_faces as usize]);
                let group = range
                    .texture
                    .map(|id| &self.textures.textures[&id])
                    .unwrap_or(&self.white);
                pass.set_bind_group(1, group, &[]);
                pass.draw_indexed(range.indices.clone(), 0, 0..1);
            }
        }
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        for (texture, buffer) in [&targets.color, &targets.depth_m, &targets.mask]
            .into_iter()
            .zip(&targets.readback)
        {
            encoder.copy_texture_to_buffer(
                texture.as_image_copy(),
                wgpu::TexelCopyBufferInfo {
                    buffer,
                    layout: wgpu::TexelCopyBufferLayout {
                        offset: 0,
                        bytes_per_row: Some(targets.padded_row_bytes),
                        rows_per_image: Some(height),
                    },
                },
                size,
            );
        }
        queue.submit([encoder.finish()]);

        let (tx, rx) = std::sync::mpsc::channel();
        for (i, buffer) in targets.readback.iter().enumerate() {
            let tx = tx.clone();
            buffer.slice(..).map_async(wgpu::MapMode::Read, move |r| {
                let _ = tx.send((i, r));
            });
        }
        drop(tx);
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| RenderError::Readback {
                what: "all",
                reason: e.to_string(),
            })?;
        const NAMES: [&str; 3] = ["colour", "depth", "mask"];
        for _ in 0..targets.readback.len() {
            let (i, result) = rx.recv().map_err(|_| RenderError::Readback {
                what: "all",
                reason: "map callback never ran".into(),
            })?;
            result.map_err(|e| RenderError::Readback {
                what: NAMES[i],
                reason: e.to_string(),
            })?;
        }
        let row = (width * 4) as usize;
        let unpad = |buffer: &wgpu::Buffer, what: &'static str| -> Result<Vec<u8>, RenderError> {
            let data = buffer
                .slice(..)
                .get_mapped_range()
                .map_err(|e| RenderError::Readback {
                    what,
                    reason: e.to_string(),
                })?;
            let mut out = Vec::with_capacity(row * height as usize);
            for r in 0..height as usize {
                let start = r * targets.padded_row_bytes as usize;
                out.extend_from_slice(&data[start..start + row]);
            }
            Ok(out)
        };
        let results = (
            unpad(&targets.readback[0], NAMES[0]),
            unpad(&targets.readback[1], NAMES[1]),
            unpad(&targets.readback[2], NAMES[2]),
        );
        for buffer in &targets.readback {
            buffer.unmap();
        }
        let rgba = results.0?;
        let depth_m: Vec<f32> = bytemuck::pod_collect_to_vec(&results.1?);
        let mask: Vec<u32> = bytemuck::pod_collect_to_vec(&results.2?);
        Ok(RenderOutput {
            width,
            height,
            rgba,
            depth_m,
            mask,
        })
    }
}
