//! ConvTranspose2d with kernel 2 and stride 2 (the MiniUNet's up-convolutions) as one custom op:
//! forward and both gradients are GEMMs over blocks of input rows, the 2x2 interleave done while
//! copying, instead of candle's matmul, permute and copy (and their autograd).
//!
//! With `Wt` the weight viewed as `4O x C` (row `o*4 + dy*2 + dx`) and `P` the output viewed as
//! 4O planes of the input grid (`P[o*4 + dy*2 + dx][y*w + x] = out[o][2y + dy][2x + dx]`):
//! forward `P = Wt X + bias`, input gradient `dX = Wtᵀ dP`, weight gradient `dWt = dP Xᵀ`.

use candle_core::{CpuStorage, CustomOp2, CustomOp3, Layout, Result, Shape, Tensor};
use rayon::prelude::*;

use super::fast_conv::{ChannelSum, batch_parallelism, contiguous_f32, gemm_f32};
use super::op_profile::{OpTimer, label};

/// Input pixels per block: the block's planes (`4O x pixels`) stay in the caches.
const BLOCK_PIXELS: usize = 512;

/// Geometry of one up-convolution: `c` input channels on an `h x w` grid, `o` output channels on
/// `2h x 2w`.
#[derive(Clone, Copy)]
struct UpGeometry {
    c: usize,
    o: usize,
    h: usize,
    w: usize,
}

impl UpGeometry {
    fn hw(&self) -> usize {
        self.h * self.w
    }

    /// `(y0, y1)` input row ranges of about [`BLOCK_PIXELS`] pixels each.
    fn blocks(&self) -> impl Iterator<Item = (usize, usize)> + use<> {
        let rows = (BLOCK_PIXELS / self.w).clamp(1, self.h);
        let h = self.h;
        (0..h.div_ceil(rows)).map(move |b| (b * rows, ((b + 1) * rows).min(h)))
    }

    fn block_len(&self) -> usize {
        4 * self.o * (BLOCK_PIXELS / self.w).clamp(1, self.h) * self.w
    }
}

/// Copies block planes `planes` (`4O x (y1-y0)*w`, input rows `y0..y1`) into one output image
/// (`O x 2h x 2w`).
fn interleave(planes: &[f32], image: &mut [f32], g: UpGeometry, (y0, y1): (usize, usize)) {
    let (w, ow) = (g.w, 2 * g.w);
    let tn = (y1 - y0) * w;
    for o in 0..g.o {
        let out_plane = &mut image[o * 4 * g.hw()..(o + 1) * 4 * g.hw()];
        for dy in 0..2 {
            for dx in 0..2 {
                let p = &planes[(o * 4 + dy * 2 + dx) * tn..(o * 4 + dy * 2 + dx + 1) * tn];
                for y in y0..y1 {
                    let out_row = &mut out_plane[(2 * y + dy) * ow..(2 * y + dy + 1) * ow];
                    let src = &p[(y - y0) * w..(y - y0 + 1) * w];
                    for (x, v) in src.iter().enumerate() {
                        out_row[2 * x + dx] = *v;
                    }
                }
            }
        }
    }
}

/// The reverse of [`interleave`]: gathers block planes from a gradient image (`O x 2h x 2w`).
fn gather(image: &[f32], planes: &mut [f32], g: UpGeometry, (y0, y1): (usize, usize)) {
    let (w, ow) = (g.w, 2 * g.w);
    let tn = (y1 - y0) * w;
    for o in 0..g.o {
        let plane = &image[o * 4 * g.hw()..(o + 1) * 4 * g.hw()];
        for dy in 0..2 {
            for dx in 0..2 {
                let p = &mut planes[(o * 4 + dy * 2 + dx) * tn..(o * 4 + dy * 2 + dx + 1) * tn];
                for y in y0..y1 {
                    let row = &plane[(2 * y + dy) * ow..(2 * y + dy + 1) * ow];
                    let dst = &mut p[(y - y0) * w..(y - y0 + 1) * w];
                    for (x, v) in dst.iter_mut().enumerate() {
                        *v = row[2 * x + dx];
                    }
                }
            }
        }
    }
}

/// `conv_transpose2d(x, weight, stride 2) + bias`: `x` `N x C x H x W`, `weight` `C x O x 2 x 2`,
/// `bias` `O`.
struct ConvTranspose2x2;

/// `(grad_out N x O x 2H x 2W, weight) -> N x C x H x W`.
struct ConvTranspose2x2GradInput;

/// `(x N x C x H x W, grad_out N x O x 2H x 2W) -> C x O x 2 x 2`.
struct ConvTranspose2x2GradWeight;

fn geometry(x: &Layout, weight: &Layout, op: &'static str) -> Result<(usize, UpGeometry)> {
    let (n, c, h, w) = x.shape().dims4()?;
    let (wc, o, kh, kw) = weight.shape().dims4()?;
    if (wc, kh, kw) != (c, 2, 2) {
        candle_core::bail!("{op}: weight {wc}x{o}x{kh}x{kw} does not fit {c} input channels")
    }
    if h == 0 || w == 0 {
        candle_core::bail!("{op}: empty image {h}x{w}")
    }
    Ok((n, UpGeometry { c, o, h, w }))
}

impl CustomOp3 for ConvTranspose2x2 {
    fn name(&self) -> &'static str {
        "conv_transpose2x2"
    }

    fn cpu_fwd(
        &self,
        xs: &CpuStorage,
        xl: &Layout,
        ws: &CpuStorage,
        wl: &Layout,
        bs: &CpuStorage,
        bl: &Layout,
    ) -> Result<(CpuStorage, Shape)> {
        let _timer = OpTimer::start(|| label(self.name(), xl.dims()));
        let (n, g) = geometry(xl, wl, self.name())?;
        let (x, weight, bias) = (
            contiguous_f32(xs, xl, self.name())?,
            contiguous_f32(ws, wl, self.name())?,
            contiguous_f32(bs, bl, self.name())?,
        );
        if bias.len() != g.o {
            candle_core::bail!(
                "conv_transpose2x2: bias has {} values for {} channels",
                bias.len(),
                g.o
            )
        }
        let (hw, o4) = (g.hw(), 4 * g.o);
        let par = batch_parallelism(n);
        let mut out = vec![0f32; n * o4 * hw];
        out.par_chunks_mut(o4 * hw)
            .zip(x.par_chunks(g.c * hw))
            .for_each(|(out_n, x_n)| {
                let mut planes = vec![0f32; g.block_len()];
                for (y0, y1) in g.blocks() {
                    let tn = (y1 - y0) * g.w;
                    let p = &mut planes[..o4 * tn];
                    for (rows, b) in p.chunks_mut(4 * tn).zip(bias) {
                        rows.fill(*b);
                    }
                    // p (4O x tn) += Wt (4O x C) * x_n[:, block] (C x tn)
                    gemm_f32(
                        (o4, tn, g.c),
                        p,
                        tn,
                        true,
                        weight,
                        (1, o4),
                        &x_n[y0 * g.w..],
                        (hw, 1),
                        par,
                    );
                    interleave(p, out_n, g, (y0, y1));
                }
            });
        Ok((
            CpuStorage::F32(out),
            Shape::from((n, g.o, 2 * g.h, 2 * g.w)),
        ))
    }

    fn bwd(
        &self,
        x: &Tensor,
        weight: &Tensor,
        _bias: &Tensor,
        _res: &Tensor,
        grad_res: &Tensor,
    ) -> Result<(Option<Tensor>, Option<Tensor>, Option<Tensor>)> {
        let grad = grad_res.contiguous()?;
        let grad_x = if x.track_op() {
            Some(grad.apply_op2_no_bwd(&weight.contiguous()?, &ConvTranspose2x2GradInput)?)
        } else {
            None
        };
        let grad_weight = x
            .contiguous()?
            .apply_op2_no_bwd(&grad, &ConvTranspose2x2GradWeight)?;
        let grad_bias = grad.apply_op1_no_bwd(&ChannelSum)?;
        Ok((grad_x, Some(grad_weight), Some(grad_bias)))
    }
}

/// The input geometry behind a gradient `N x O x 2H x 2W` and a weight `C x O x 2 x 2`.
fn grad_geometry(
    grad: &Layout,
    weight_c_o: (usize, usize),
    op: &str,
) -> Result<(usize, UpGeometry)> {
    let (n, o, oh, ow) = grad.shape().dims4()?;
    let (c, wo) = weight_c_o;
    if wo != o || oh % 2 != 0 || ow % 2 != 0 || oh == 0 || ow == 0 {
        candle_core::bail!("{op}: gradient {n}x{o}x{oh}x{ow} does not fit a {c}x{wo}x2x2 weight")
    }
    Ok((
        n,
        UpGeometry {
            c,
            o,
            h: oh / 2,
            w: ow / 2,
        },
    ))
}

impl CustomOp2 for ConvTranspose2x2GradInput {
    fn name(&self) -> &'static str {
        "conv_transpose2x2_grad_input"
    }

    fn cpu_fwd(
        &self,
        gs: &CpuStorage,
        gl: &Layout,
        ws: &CpuStorage,
        wl: &Layout,
    ) -> Result<(CpuStorage, Shape)> {
        let _timer = OpTimer::start(|| label(self.name(), gl.dims()));
        let (grad, weight) = (
            contiguous_f32(gs, gl, self.name())?,
            contiguous_f32(ws, wl, self.name())?,
        );
        let (wc, wo, _, _) = wl.shape().dims4()?;
        let (n, g) = grad_geometry(gl, (wc, wo), self.name())?;
        let (hw, o4) = (g.hw(), 4 * g.o);
        let par = batch_parallelism(n);
        let mut dx = vec![0f32; n * g.c * hw];
        dx.par_chunks_mut(g.c * hw)
            .zip(grad.par_chunks(o4 * hw))
            .for_each(|(dx_n, grad_n)| {
                let mut planes = vec![0f32; g.block_len()];
                for (y0, y1) in g.blocks() {
                    let tn = (y1 - y0) * g.w;
                    let p = &mut planes[..o4 * tn];
                    gather(grad_n, p, g, (y0, y1));
                    // dx_n[:, block] (C x tn) = W (C x 4O) * p (4O x tn)
                    gemm_f32(
                        (g.c, tn, o4),
                        &mut dx_n[y0 * g.w..],
                        hw,
                        false,
                        weight,
                        (o4, 1),
                        p,
                        (tn, 1),
                        par,
                    );
                }
            });
        Ok((CpuStorage::F32(dx), Shape::from((n, g.c, g.h, g.w))))
    }
}

impl CustomOp2 for ConvTranspose2x2GradWeight {
    fn name(&self) -> &'static str {
        "conv_transpose2x2_grad_weight"
    }

    fn cpu_fwd(
        &self,
        xs: &CpuStorage,
        xl: &Layout,
        gs: &CpuStorage,
        gl: &Layout,
    ) -> Result<(CpuStorage, Shape)> {
        let _timer = OpTimer::start(|| label(self.name(), xl.dims()));
        let (x, grad) = (
            contiguous_f32(xs, xl, self.name())?,
            contiguous_f32(gs, gl, self.name())?,
        );
        let (n, c, h, w) = xl.shape().dims4()?;
        let o = gl.shape().dims4()?.1;
        let (gn, g) = grad_geometry(gl, (c, o), self.name())?;
        if (gn, g.h, g.w) != (n, h, w) {
            candle_core::bail!(
                "conv_transpose2x2_grad_weight: gradient {:?} does not fit input {n}x{c}x{h}x{w}",
                gl.dims()
            )
        }
        let (hw, o4) = (g.hw(), 4 * g.o);
        let par = batch_parallelism(n);
        // One partial sum per image, added in image order: the same bits whatever the threads did.
        let partials: Vec<Vec<f32>> = x
            .par_chunks(c * hw)
            .zip(grad.par_chunks(o4 * hw))
            .map(|(x_n, grad_n)| {
                let mut dw = vec![0f32; c * o4];
                let mut planes = vec![0f32; g.block_len()];
                for (y0, y1) in g.blocks() {
                    let tn = (y1 - y0) * w;
                    let p = &mut planes[..o4 * tn];
                    gather(grad_n, p, g, (y0, y1));
                    // dw (C x 4O) += x_n[:, block] (C x tn) * p^T (tn x 4O)
                    gemm_f32(
                        (c, o4, tn),
                        &mut dw,
                        o4,
                        true,
                        &x_n[y0 * w..],
                        (hw, 1),
                        p,
                        (1, tn),
                        par,
                    );
                }
                dw
            })
            .collect();
        let mut dw = vec![0f32; c * o4];
        for partial in &partials {
            dw.iter_mut().zip(partial).for_each(|(a, b)| *a += b);
        }
        Ok((CpuStorage::F32(dw), Shape::from((c, o, 2, 2))))
    }
}

/// ConvTranspose2d with kernel 2 and stride 2 (PyTorch semantics): `x` is `N x C x H x W`,
/// `weight` `C x O x 2 x 2`, `bias` `O`; the output is `N x O x 2H x 2W`.
pub fn conv_transpose2x2(x: &Tensor, weight: &Tensor, bias: &Tensor) -> Result<Tensor> {
    x.contiguous()?
        .apply_op3(&weight.contiguous()?, &bias.contiguous()?, ConvTranspose2x2)
}
