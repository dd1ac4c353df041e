//! Draws scene snapshots on the CPU, with the camera model, shading and clear values of the wgpu
//! renderer, for machines without a GPU adapter.

use std::collections::HashMap;

use nalgebra::Matrix4;
use rayon::prelude::*;

use super::batch::{Batch, Vertex};
use super::gpu::RenderError;
use super::projection::clip_from_camera;
use super::raster::{Fragment, Viewport, rasterize_triangle};
use super::renderer::{RenderOutput, image_size};
use super::shading::{BACKGROUND_RGB, light_dir_world, shade, unorm8};
use crate::geometry::camera::Camera;
use crate::scene::snapshot::SceneSnapshot;
use crate::scene::texture::{Texture, TextureId};

/// The largest image side the CPU renderer accepts (as a GPU's usual 2D texture limit).
pub const MAX_SIDE_PX: u32 = 8192;
/// Images up to this many pixels are drawn on the calling thread; larger ones in row bands on
/// rayon's pool (each band rasterises every triangle, so small images gain nothing).
const SERIAL_PIXELS: u32 = 256 * 256;

/// The CPU renderer: keeps its vertex batch and clip-space positions between frames.
#[derive(Default)]
pub struct CpuRenderer {
    batch: Batch,
    /// Clip-space positions; `w` is the depth along the optical axis (m), since the projection's
    /// last row picks the camera frame's z.
    clip: Vec<[f32; 4]>,
}

fn to_f32(m: &Matrix4<f64>) -> Matrix4<f32> {
    m.map(|v| v as f32)
}

fn transform(m: &Matrix4<f32>, p: [f32; 3]) -> [f32; 4] {
    std::array::from_fn(|r| m[(r, 0)] * p[0] + m[(r, 1)] * p[1] + m[(r, 2)] * p[2] + m[(r, 3)])
}

/// Bilinear filtering with repeat addressing, as the GPU sampler is set up; RGBA in [0, 1]. An
/// empty texture or a coordinate that is not a number samples white.
fn sample_bilinear(texture: &Texture, u: f32, v: f32) -> [f32; 4] {
    let (w, h) = (texture.width as i64, texture.height as i64);
    if w == 0 || h == 0 || texture.rgba.len() < (w * h * 4) as usize || !(u + v).is_finite() {
        return [1.0; 4];
    }
    // Repeat first, so huge coordinates stay small integers.
    let (u, v) = (u - u.floor(), v - v.floor());
    let x = u * w as f32 - 0.5;
    let y = v * h as f32 - 0.5;
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let texel = |tx: i64, ty: i64| -> [f32; 4] {
        let i = ((ty.rem_euclid(h) * w + tx.rem_euclid(w)) * 4) as usize;
        std::array::from_fn(|c| texture.rgba[i + c] as f32 / 255.0)
    };
    let (x0, y0) = (x0 as i64, y0 as i64);
    let (a, b, c, d) = (
        texel(x0, y0),
        texel(x0 + 1, y0),
        texel(x0, y0 + 1),
        texel(x0 + 1, y0 + 1),
    );
    std::array::from_fn(|k| {
        let top = a[k] + (b[k] - a[k]) * fx;
        let bottom = c[k] + (d[k] - c[k]) * fx;
        top + (bottom - top) * fy
    })
}

/// One band of rows of the output images.
struct Band<'a> {
    row_begin: u32,
    rgba: &'a mut [u8],
    depth_m: &'a mut [f32],
    mask: &'a mut [u32],
}

/// What every band reads: the batch in clip space and the textures by id.
struct Frame<'a> {
    batch: &'a Batch,
    clip: &'a [[f32; 4]],
    textures: HashMap<TextureId, &'a Texture>,
    light: [f32; 3],
    width: u32,
    height: u32,
}

impl Frame<'_> {
    fn draw_band(&self, band: Band<'_>) {
        let rows = band.depth_m.len() as u32 / self.width;
        let viewport = Viewport {
            width: self.width,
            height: self.height,
            row_begin: band.row_begin,
            row_end: band.row_begin + rows,
        };
        let mut z_buffer = vec![1.0f32; band.depth_m.len()];
        let vertices = &self.batch.vertices;
        for range in &self.batch.ranges {
            let texture = range.texture.and_then(|id| self.textures.get(&id).copied());
            let indices =
                &self.batch.indices[range.indices.start as usize..range.indices.end as usize];
            for tri in indices.chunks_exact(3) {
                let k = [tri[0] as usize, tri[1] as usize, tri[2] as usize];
                // A mesh built in code may index past its vertices; the GPU would read zeros.
                if k.iter().any(|&i| i >= vertices.len()) {
                    continue;
                }
                let v: [&Vertex; 3] = k.map(|i| &vertices[i]);
                let write = |f: Fragment| {
                    let wt = f.weights;
                    let lerp = |a: f32, b: f32, c: f32| wt[0] * a + wt[1] * b + wt[2] * c;
                    let mut n: [f32; 3] = std::array::from_fn(|c| {
                        lerp(
                            v[0].normal_world[c],
                            v[1].normal_world[c],
                            v[2].normal_world[c],
                        )
                    });
                    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
                    let sign = if f.front_facing { 1.0 } else { -1.0 };
                    n = n.map(|c| sign * c / len);
                    // Colour and ids are the item's, equal at all three vertices (the shader
                    // takes the ids from the provoking vertex).
                    let mut albedo = v[0].color;
                    if v[0].ids[1] == 1
                        && let Some(t) = texture
                    {
                        let u = lerp(v[0].uv[0], v[1].uv[0], v[2].uv[0]);
                        let s = lerp(v[0].uv[1], v[1].uv[1], v[2].uv[1]);
                        let texel = sample_bilinear(t, u, s);
                        albedo = std::array::from_fn(|c| albedo[c] * texel[c]);
                    }
                    let lit = shade([albedo[0], albedo[1], albedo[2]], n, self.light);
                    let p = f.index * 4;
                    band.rgba[p..p + 4].copy_from_slice(&[
                        unorm8(lit[0]),
                        unorm8(lit[1]),
                        unorm8(lit[2]),
                        255,
                    ]);
                    band.depth_m[f.index] =
                        lerp(self.clip[k[0]][3], self.clip[k[1]][3], self.clip[k[2]][3]);
                    band.mask[f.index] = v[0].ids[0];
                };
                rasterize_triangle(
                    k.map(|i| self.clip[i]),
                    viewport,
                    range.cull_back_faces,
                    &mut z_buffer,
                    write,
                );
            }
        }
    }
}

impl CpuRenderer {
    pub fn new() -> Self {
        Self::default()
    }

    /// Renders `snapshot` through `camera`: colour, depth along the optical axis (m) and mask.
    pub fn render(
        &mut self,
        snapshot: &SceneSnapshot,
        camera: &Camera,
    ) -> Result<RenderOutput, RenderError> {
        let (width, height) = image_size(camera, MAX_SIDE_PX)?;
        let k = camera.intrinsics;
        let clip_from_world =
            to_f32(&(clip_from_camera(&k) * camera.camera_from_world().to_homogeneous()));

        self.batch.build(snapshot);
        self.clip.clear();
        (self.clip).extend(
            (self.batch.vertices.iter()).map(|v| transform(&clip_from_world, v.position_world)),
        );
        let textures = snapshot
            .items
            .iter()
            .filter_map(|item| item.material.texture.as_deref())
            .map(|t| (t.id, t))
            .collect();
        let frame = Frame {
            batch: &self.batch,
            clip: &self.clip,
            textures,
            light: light_dir_world(),
            width,
            height,
        };

        let pixels = (width * height) as usize;
        let background = BACKGROUND_RGB.map(unorm8);
        let mut rgba: Vec<u8> =
            std::iter::repeat_n([background[0], background[1], background[2], 255], pixels)
                .flatten()
                .collect();
        let mut depth_m = vec![k.far_m as f32; pixels];
        let mut mask = vec![0u32; pixels];
        if width * height <= SERIAL_PIXELS {
            frame.draw_band(Band {
                row_begin: 0,
                rgba: &mut rgba,
                depth_m: &mut depth_m,
                mask: &mut mask,
            });
        } else {
            let rows = height
                .div_ceil(4 * rayon::current_num_threads() as u32)
                .max(16) as usize;
            let w = width as usize;
            rgba.par_chunks_mut(rows * w * 4)
                .zip(depth_m.par_chunks_mut(rows * w))
                .zip(mask.par_chunks_mut(rows * w))
                .enumerate()
                .for_each(|(i, ((rgba, depth_m), mask))| {
                    frame.draw_band(Band {
                        row_begin: (i * rows) as u32,
                        rgba,
                        depth_m,
                        mask,
                    })
                });
        }
        Ok(RenderOutput {
            width,
            height,
            rgba,
            depth_m,
            mask,
        })
    }
}
