//! Fast CPU convolutions for training. candle 0.11's stock conv2d backward runs a direct-loop
//! transposed convolution; here a 3x3 "same" convolution is im2col + GEMM (candle's matmul, so its
//! gradients are GEMMs too), with im2col and col2im as custom ops whose backward passes are each other,
//! and ConvTranspose2d(k = 2, s = 2) is one batched matmul plus reshapes.

use candle_core::{CpuStorage, CustomOp1, Layout, Result, Shape, Tensor};
use rayon::prelude::*;

/// `N x C x H x W` -> `N x (C*9) x (H*W)`: row `c*9 + ky*3 + kx` holds the input shifted by
/// `(ky - 1, kx - 1)`, zero outside (padding 1).
struct Im2Col3x3;

/// The adjoint of [`Im2Col3x3`]: `N x (C*9) x (H*W)` -> `N x C x H x W`, summing the shifted copies.
struct Col2Im3x3 {
    c: usize,
    h: usize,
    w: usize,
}

fn contiguous_f32<'a>(
    storage: &'a CpuStorage,
    layout: &Layout,
    op: &'static str,
) -> Result<&'a [f32]> {
    let CpuStorage::F32(data) = storage else {
        candle_core::bail!("{op}: only f32 is supported")
    };
    let Some((start, end)) = layout.contiguous_offsets() else {
        candle_core::bail!("{op}: input must be contiguous")
    };
    Ok(&data[start..end])
}

impl CustomOp1 for Im2Col3x3 {
    fn name(&self) -> &'static str {
        "im2col3x3"
    }

    fn cpu_fwd(&self, storage: &CpuStorage, layout: &Layout) -> Result<(CpuStorage, Shape)> {
        let x = contiguous_f32(storage, layout, self.name())?;
        let (n, c, h, w) = layout.shape().dims4()?;
        let hw = h * w;
        let mut out = vec![0f32; n * c * 9 * hw];
        // One chunk per (image, channel): 9 rows of H*W.
        out.par_chunks_mut(9 * hw)
            .enumerate()
            .for_each(|(nc, rows)| {
                let src = &x[nc * hw..(nc + 1) * hw];
                for ky in 0..3 {
                    for kx in 0..3 {
                        let row = &mut rows[(ky * 3 + kx) * hw..(ky * 3 + kx + 1) * hw];
                        for y in 0..h {
                            let sy = y as isize + ky as isize - 1;
                            if sy < 0 || sy >= h as isize {
                                continue;
                            }
                            let (dst, s) = (
                                &mut row[y * w..(y + 1) * w],
                                &src[sy as usize * w..(sy as usize + 1) * w],
                            );
                            match kx {
                                0 => dst[1..].copy_from_slice(&s[..w - 1]),
                                1 => dst.copy_from_slice(s),
                                _ => dst[..w - 1].copy_from_slice(&s[1..]),
                            }
                        }
                    }
                }
            });
        Ok((CpuStorage::F32(out), Shape::from((n, c * 9, hw))))
    }

    fn bwd(&self, arg: &Tensor, _res: &Tensor, grad_res: &Tensor) -> Result<Option<Tensor>> {
        let (_, c, h, w) = arg.dims4()?;
        Ok(Some(
            grad_res
                .contiguous()?
                .apply_op1_no_bwd(&Col2Im3x3 { c, h, w })?,
        ))
    }
}

impl CustomOp1 for Col2Im3x3 {
    fn name(&self) -> &'static str {
        "col2im3x3"
    }

    fn cpu_fwd(&self, storage: &CpuStorage, layout: &Layout) -> Result<(CpuStorage, Shape)> {
        let cols = contiguous_f32(storage, layout, self.name())?;
        let (n, rows, hw) = layout.shape().dims3()?;
        let (c, h, w) = (self.c, self.h, self.w);
        if rows != c * 9 || hw != h * w {
            candle_core::bail!(
                "col2im3x3: got {rows} x {hw}, expected {} x {}",
                c * 9,
                h * w
            )
        }
        let mut out = vec![0f32; n * c * hw];
        out.par_chunks_mut(hw).enumerate().for_each(|(nc, dst)| {
            let src_rows = &cols[nc * 9 * hw..(nc + 1) * 9 * hw];
            for ky in 0..3 {
                for kx in 0..3 {
                    let row = &src_rows[(ky * 3 + kx) * hw..(ky * 3 + kx + 1) * hw];
                    for y in 0..h {
                        let sy = y as isize + ky as isize - 1;
                        if sy < 0 || sy >= h as isize {
                            continue;
                        }
                        let (d, s) = (
                            &mut dst[sy as usize * w..(sy as usize + 1) * w],
                            &row[y * w..(y + 1) * w],
                        );
                        match kx {
                            0 => d[..w - 1]
                                .iter_mut()
                                .zip(&s[1..])
                                .for_each(|(a, b)| *a += b),
                            1 => d.iter_mut().zip(s).for_each(|(a, b)| *a += b),
                            _ => d[1..]
                                .iter_mut()
                                .zip(&s[..w - 1])
                                .for_each(|(a, b)| *a += b),
                        }
                    }
                }
            }
        });
        Ok((CpuStorage::F32(out), Shape::from((n, c, h, w))))
    }
}

/// 3x3 convolution with padding 1 and stride 1 (PyTorch semantics): `x` is `N x C x H x W`,
/// `weight` `O x C x 3 x 3`, `bias` `O`.
pub fn conv3x3(x: &Tensor, weight: &Tensor, bias: &Tensor) -> Result<Tensor> {
    let (n, c, h, w) = x.dims4()?;
    let o = weight.dim(0)?;
    let cols = x.contiguous()?.apply_op1(Im2Col3x3)?;
    let out = weight.reshape((o, c * 9))?.broadcast_matmul(&cols)?;
    out.reshape((n, o, h, w))?
        .broadcast_add(&bias.reshape((1, o, 1, 1))?)
}

/// ConvTranspose2d with kernel 2 and stride 2 (PyTorch semantics): `x` is `N x C x H x W`,
/// `weight` `C x O x 2 x 2`, `bias` `O`; the output is `N x O x 2H x 2W`.
pub fn conv_transpose2x2(x: &Tensor, weight: &Tensor, bias: &Tensor) -> Result<Tensor> {
    let (n, c, h, w) = x.dims4()?;
    let o = weight.dim(1)?;
    let xm = x.reshape((n, c, h * w))?.transpose(1, 2)?; // N x HW x C
    let y = xm.broadcast_matmul(&weight.reshape((c, o * 4))?)?; // N x HW x (O*2*2)
    let y = y
        .reshape(vec![n, h, w, o, 2, 2])?
        .permute(vec![0, 3, 1, 4, 2, 5])?; // N x O x H x 2 x W x 2
    y.contiguous()?
        .reshape((n, o, 2 * h, 2 * w))?
        .broadcast_add(&bias.reshape((1, o, 1, 1))?)
}
