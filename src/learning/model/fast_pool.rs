//! 2x2 max pooling (stride 2) as a custom op whose backward routes each gradient to its window's
//! maximum in one pass, and the same function from stock ops for reference. candle 0.11's own
//! `max_pool2d` backward is wrong: it multiplies the gradient by the fraction of the window that
//! ties for the maximum instead of dividing by the tie count, so a unique maximum gets 1/4 of its
//! gradient (pinned by a test).

use candle_core::{CpuStorage, CustomOp1, CustomOp2, D, Layout, Result, Shape, Tensor};
use rayon::prelude::*;

use super::fast_conv::contiguous_f32;

struct MaxPool2x2;

/// `(x N x C x H x W, grad N x C x H/2 x W/2) -> N x C x H x W`.
struct MaxPool2x2Grad;

/// Index in the plane (`w` wide) of the first maximum of the window whose top-left is `(2y, 2x)`.
fn argmax_2x2(plane: &[f32], w: usize, y: usize, x: usize) -> usize {
    let top = 2 * y * w + 2 * x;
    [top, top + 1, top + w, top + w + 1]
        .into_iter()
        .fold(top, |best, i| if plane[i] > plane[best] { i } else { best })
}

fn pooled_dims(layout: &Layout, op: &'static str) -> Result<(usize, usize, usize, usize)> {
    let (n, c, h, w) = layout.shape().dims4()?;
    if h % 2 != 0 || w % 2 != 0 {
        candle_core::bail!("{op}: {h}x{w} is not divisible by 2")
    }
    Ok((n, c, h, w))
}

impl CustomOp1 for MaxPool2x2 {
    fn name(&self) -> &'static str {
        "max_pool2x2"
    }

    fn cpu_fwd(&self, storage: &CpuStorage, layout: &Layout) -> Result<(CpuStorage, Shape)> {
        let _timer = super::op_profile::OpTimer::start(|| {
            super::op_profile::label(self.name(), layout.dims())
        });
        let x = contiguous_f32(storage, layout, self.name())?;
        let (n, c, h, w) = pooled_dims(layout, self.name())?;
        let (ph, pw) = (h / 2, w / 2);
        let mut out = vec![0f32; n * c * ph * pw];
        out.par_chunks_mut(ph * pw)
            .zip(x.par_chunks(h * w))
            .for_each(|(o, plane)| {
                for y in 0..ph {
                    for xx in 0..pw {
                        o[y * pw + xx] = plane[argmax_2x2(plane, w, y, xx)];
                    }
                }
            });
        Ok((CpuStorage::F32(out), Shape::from((n, c, ph, pw))))
    }

    fn bwd(&self, arg: &Tensor, _res: &Tensor, grad_res: &Tensor) -> Result<Option<Tensor>> {
        Ok(Some(arg.contiguous()?.apply_op2_no_bwd(
            &grad_res.contiguous()?,
            &MaxPool2x2Grad,
        )?))
    }
}

impl CustomOp2 for MaxPool2x2Grad {
    fn name(&self) -> &'static str {
        "max_pool2x2_grad"
    }

    fn cpu_fwd(
        &self,
        xs: &CpuStorage,
        xl: &Layout,
        gs: &CpuStorage,
        gl: &Layout,
    ) -> Result<(CpuStorage, Shape)> {
        let _timer =
            super::op_profile::OpTimer::start(|| super::op_profile::label(self.name(), xl.dims()));
        let (x, grad) = (
            contiguous_f32(xs, xl, self.name())?,
            contiguous_f32(gs, gl, self.name())?,
        );
        let (n, c, h, w) = pooled_dims(xl, self.name())?;
        let (ph, pw) = (h / 2, w / 2);
        if gl.shape().dims() != [n, c, ph, pw] {
            candle_core::bail!(
                "max_pool2x2_grad: gradient {:?} does not fit input {n}x{c}x{h}x{w}",
                gl.shape().dims()
            )
        }
        let mut dx = vec![0f32; n * c * h * w];
        dx.par_chunks_mut(h * w)
            .zip(x.par_chunks(h * w).zip(grad.par_chunks(ph * pw)))
            .for_each(|(d, (plane, g))| {
                for y in 0..ph {
                    for xx in 0..pw {
                        d[argmax_2x2(plane, w, y, xx)] = g[y * pw + xx];
                    }
                }
            });
        Ok((CpuStorage::F32(dx), xl.shape().clone()))
    }
}

/// 2x2 max pooling with stride 2 (`N x C x H x W`, H and W even); the gradient goes to the first
/// maximum of each window, as in PyTorch.
pub fn max_pool2x2(x: &Tensor) -> Result<Tensor> {
    x.contiguous()?.apply_op1(MaxPool2x2)
}

/// [`max_pool2x2`] from stock candle ops (windows gathered by reshapes, then a max reduction, whose
/// backward is right where `Tensor::max_pool2d`'s is not); slow, for the stock path and tests.
pub fn max_pool2x2_stock_ops(x: &Tensor) -> Result<Tensor> {
    let (n, c, h, w) = x.dims4()?;
    if h % 2 != 0 || w % 2 != 0 {
        candle_core::bail!("max_pool2x2: {h}x{w} is not divisible by 2")
    }
    x.reshape((n, c, h / 2, 2, w / 2, 2))?
        .permute((0, 1, 2, 4, 3, 5))?
        .reshape((n, c, h / 2, w / 2, 4))?
        .max(D::Minus1)
}
