//! Fast CPU convolutions for training. candle 0.11's stock conv2d backward runs a direct-loop
//! transposed convolution; here a 3x3 "same" convolution (bias and optional ReLU fused) is one custom
//! op whose forward and both gradients are GEMMs over im2col tiles of a few thousand pixels, held in a
//! per-thread scratch buffer (no batch-sized im2col matrix, no fresh allocation per tile).

use std::cell::RefCell;

use candle_core::{CpuStorage, CustomOp1, CustomOp2, CustomOp3, Layout, Result, Shape, Tensor};
use gemm::Parallelism;
use rayon::prelude::*;

/// Output pixels per im2col tile: big enough for efficient GEMMs, small enough to stay in cache.
const TILE_PIXELS: usize = 2048;

thread_local! {
    /// im2col / gradient-column / Winograd scratch, reused across tiles, layers and steps on each
    /// thread (no op holds it while another runs).
    static SCRATCH: RefCell<Vec<f32>> = const { RefCell::new(Vec::new()) };
}

pub(super) fn contiguous_f32<'a>(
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

/// Image geometry of one convolution: `c` input and `o` output channels on an `h x w` grid.
#[derive(Clone, Copy)]
pub(super) struct Geometry {
    pub(super) c: usize,
    pub(super) o: usize,
    pub(super) h: usize,
    pub(super) w: usize,
}

impl Geometry {
    fn hw(&self) -> usize {
        self.h * self.w
    }

    /// Output rows per tile.
    fn tile_rows(&self) -> usize {
        (TILE_PIXELS / self.w).clamp(1, self.h)
    }

    /// `(y0, y1)` row ranges covering the image.
    fn tiles(&self) -> impl Iterator<Item = (usize, usize)> + use<> {
        let (rows, h) = (self.tile_rows(), self.h);
        (0..h.div_ceil(rows)).map(move |t| (t * rows, ((t + 1) * rows).min(h)))
    }

    /// Rows of the im2col matrix (`c * 9`).
    fn k(&self) -> usize {
        self.c * 9
    }

    /// Calls `f(y0, y1, cols)` for each tile of output rows, `cols` being this thread's scratch
    /// sized `k x (y1 - y0) * w` (its contents are left from earlier tiles).
    fn for_each_tile(&self, mut f: impl FnMut(usize, usize, &mut [f32])) {
        with_scratch(self.k() * self.tile_rows() * self.w, |scratch| {
            for (y0, y1) in self.tiles() {
                f(y0, y1, &mut scratch[..self.k() * (y1 - y0) * self.w]);
            }
        });
    }
}

/// GEMM threading for a batch of `n` images: across images when there are enough of them, inside
/// each GEMM otherwise.
pub(super) fn batch_parallelism(n: usize) -> Parallelism {
    if n >= rayon::current_num_threads() {
        Parallelism::None
    } else {
        Parallelism::Rayon(0)
    }
}

/// Writes the im2col tile of output rows `y0..y1` of one image `x` (`c x h x w`) into `cols`
/// (`c*9 x (y1-y0)*w`, row `c*9 + ky*3 + kx` = the input shifted by `(ky - 1, kx - 1)`, zero outside).
fn im2col_tile(x: &[f32], g: Geometry, y0: usize, y1: usize, cols: &mut [f32]) {
    let (h, w, hw) = (g.h, g.w, g.hw());
    let n = (y1 - y0) * w;
    for c in 0..g.c {
        let src = &x[c * hw..(c + 1) * hw];
        for ky in 0..3 {
            for kx in 0..3 {
                let row = &mut cols[(c * 9 + ky * 3 + kx) * n..(c * 9 + ky * 3 + kx + 1) * n];
                for y in y0..y1 {
                    let dst = &mut row[(y - y0) * w..(y - y0 + 1) * w];
                    let sy = y as isize + ky as isize - 1;
                    if sy < 0 || sy >= h as isize {
                        dst.fill(0.0);
                        continue;
                    }
                    let s = &src[sy as usize * w..(sy as usize + 1) * w];
                    match kx {
                        0 => {
                            dst[0] = 0.0;
                            dst[1..].copy_from_slice(&s[..w - 1]);
                        }
                        1 => dst.copy_from_slice(s),
                        _ => {
                            dst[..w - 1].copy_from_slice(&s[1..]);
                            dst[w - 1] = 0.0;
                        }
                    }
                }
            }
        }
    }
}

/// The adjoint of [`im2col_tile`]: adds the column tile `cols` back into one image gradient `dx`.
fn col2im_tile_add(cols: &[f32], g: Geometry, y0: usize, y1: usize, dx: &mut [f32]) {
    let (h, w, hw) = (g.h, g.w, g.hw());
    let n = (y1 - y0) * w;
    for c in 0..g.c {
        let dst_channel = &mut dx[c * hw..(c + 1) * hw];
        for ky in 0..3 {
            for kx in 0..3 {
                let row = &cols[(c * 9 + ky * 3 + kx) * n..(c * 9 + ky * 3 + kx + 1) * n];
                for y in y0..y1 {
                    let sy = y as isize + ky as isize - 1;
                    if sy < 0 || sy >= h as isize {
                        continue;
                    }
                    let s = &row[(y - y0) * w..(y - y0 + 1) * w];
                    let d = &mut dst_channel[sy as usize * w..(sy as usize + 1) * w];
                    let (d, s) = match kx {
                        0 => (&mut d[..w - 1], &s[1..]),
                        1 => (&mut d[..], s),
                        _ => (&mut d[1..], &s[..w - 1]),
                    };
                    d.iter_mut().zip(s).for_each(|(a, b)| *a += b);
                }
            }
        }
    }
}

/// Runs `f` with this thread's scratch buffer grown to at least `len` values.
pub(super) fn with_scratch<R>(len: usize, f: impl FnOnce(&mut [f32]) -> R) -> R {
    SCRATCH.with(|cell| {
        let mut buf = cell.borrow_mut();
        if buf.len() < len {
            buf.resize(len, 0.0);
        }
        f(&mut buf[..len])
    })
}

/// `dst (m x n, row stride dst_rs) = [dst +] lhs (m x k) * rhs (k x n)`, each operand given by its
/// row and column strides.
#[allow(clippy::too_many_arguments)]
pub(super) fn gemm_f32(
    (m, n, k): (usize, usize, usize),
    dst: &mut [f32],
    dst_rs: usize,
    accumulate: bool,
    lhs: &[f32],
    (lhs_rs, lhs_cs): (usize, usize),
    rhs: &[f32],
    (rhs_rs, rhs_cs): (usize, usize),
    parallelism: Parallelism,
) {
    // Bounds of the strided views, so the unsafe call below only touches these slices.
    let extent = |rows: usize, cols: usize, rs: usize, cs: usize| {
        if rows == 0 || cols == 0 {
            0
        } else {
            (rows - 1) * rs + (cols - 1) * cs + 1
        }
    };
    assert!(dst.len() >= extent(m, n, dst_rs, 1));
    assert!(lhs.len() >= extent(m, k, lhs_rs, lhs_cs));
    assert!(rhs.len() >= extent(k, n, rhs_rs, rhs_cs));
    // SAFETY: the asserts above keep every strided access inside the three slices, and `dst` is
    // borrowed mutably so it cannot alias `lhs` or `rhs`.
    unsafe {
        gemm::gemm(
            m,
            n,
            k,
            dst.as_mut_ptr(),
            1,
            dst_rs as isize,
            accumulate,
            lhs.as_ptr(),
            lhs_cs as isize,
            lhs_rs as isize,
            rhs.as_ptr(),
            rhs_cs as isize,
            rhs_rs as isize,
            1.0,
            1.0,
            false,
            false,
            false,
            parallelism,
        )
    }
}

/// `relu(conv3x3(x, weight) + bias)` (or without the ReLU): `x` `N x C x H x W`, `weight`
/// `O x C x 3 x 3`, `bias` `O`; padding 1, stride 1.
struct Conv3x3 {
    relu: bool,
}

/// Input gradient of a 3x3 convolution: `(grad_out N x O x H x W, weight) -> N x C x H x W`.
struct Conv3x3GradInput;

/// Weight gradient of a 3x3 convolution: `(x N x C x H x W, grad_out N x O x H x W) -> O x C x 3 x 3`.
struct Conv3x3GradWeight;

/// `grad * (out > 0)`: the ReLU gradient taken from the op's output.
struct ReluMask;

/// `N x O x H x W -> O`: the bias gradient (candle's `sum((0, 2, 3))` runs on one thread).
pub(super) struct ChannelSum;

/// The checked operands of a 3x3 convolution op `(x, weight, bias)`.
pub(super) struct Conv3x3Operands<'a> {
    pub(super) n: usize,
    pub(super) g: Geometry,
    pub(super) x: &'a [f32],
    pub(super) weight: &'a [f32],
    pub(super) bias: &'a [f32],
}

/// Checks the shapes of a 3x3 convolution op's inputs and borrows them as contiguous f32.
pub(super) fn conv3x3_operands<'a>(
    op: &'static str,
    (xs, xl): (&'a CpuStorage, &Layout),
    (ws, wl): (&'a CpuStorage, &Layout),
    (bs, bl): (&'a CpuStorage, &Layout),
) -> Result<Conv3x3Operands<'a>> {
    let (n, g) = dims_checked_3x3(xl, wl, op)?;
    let (x, weight, bias) = (
        contiguous_f32(xs, xl, op)?,
        contiguous_f32(ws, wl, op)?,
        contiguous_f32(bs, bl, op)?,
    );
    if bias.len() != g.o {
        candle_core::bail!("{op}: bias has {} values for {} channels", bias.len(), g.o)
    }
    Ok(Conv3x3Operands {
        n,
        g,
        x,
        weight,
        bias,
    })
}

fn dims_checked_3x3(x: &Layout, weight: &Layout, op: &'static str) -> Result<(usize, Geometry)> {
    let (n, c, h, w) = x.shape().dims4()?;
    let (o, wc, kh, kw) = weight.shape().dims4()?;
    if (wc, kh, kw) != (c, 3, 3) {
        candle_core::bail!("{op}: weight {o}x{wc}x{kh}x{kw} does not fit {c} input channels")
    }
    if h == 0 || w == 0 {
        candle_core::bail!("{op}: empty image {h}x{w}")
    }
    Ok((n, Geometry { c, o, h, w }))
}

impl CustomOp3 for Conv3x3 {
    fn name(&self) -> &'static str {
        "conv3x3"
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
        let _timer =
            super::op_profile::OpTimer::start(|| super::op_profile::label(self.name(), xl.dims()));
        let Conv3x3Operands {
            n,
            g,
            x,
            weight,
            bias,
        } = conv3x3_operands(self.name(), (xs, xl), (ws, wl), (bs, bl))?;
        let (hw, k) = (g.hw(), g.k());
        let par = batch_parallelism(n);
        let mut out = vec![0f32; n * g.o * hw];
        out.par_chunks_mut(g.o * hw)
            .zip(x.par_chunks(g.c * hw))
            .for_each(|(out_n, x_n)| {
                for (row, b) in out_n.chunks_mut(hw).zip(bias) {
                    row.fill(*b);
                }
                g.for_each_tile(|y0, y1, cols| {
                    im2col_tile(x_n, g, y0, y1, cols);
                    let tn = (y1 - y0) * g.w;
                    // out_n[:, tile] (o x tn) += weight (o x k) * cols (k x tn)
                    gemm_f32(
                        (g.o, tn, k),
                        &mut out_n[y0 * g.w..],
                        hw,
                        true,
                        weight,
                        (k, 1),
                        cols,
                        (tn, 1),
                        par,
                    );
                });
                if self.relu {
                    out_n.iter_mut().for_each(|v| *v = v.max(0.0));
                }
            });
        Ok((CpuStorage::F32(out), Shape::from((n, g.o, g.h, g.w))))
    }

    fn bwd(
        &self,
        x: &Tensor,
        weight: &Tensor,
        _bias: &Tensor,
        res: &Tensor,
        grad_res: &Tensor,
    ) -> Result<(Option<Tensor>, Option<Tensor>, Option<Tensor>)> {
        conv3x3_gradients(x, weight, res, grad_res, self.relu, im2col_input_gradient)
    }
}

/// The input gradient of a 3x3 convolution by im2col GEMMs.
pub(super) fn im2col_input_gradient(grad: &Tensor, weight: &Tensor) -> Result<Tensor> {
    grad.apply_op2_no_bwd(&weight.contiguous()?, &Conv3x3GradInput)
}

/// The gradients `(x, weight, bias)` of `relu?(conv3x3(x, weight) + bias)` from the op's output
/// `res` and its gradient; `input_gradient(grad, weight)` computes the input's (im2col or Winograd).
pub(super) fn conv3x3_gradients(
    x: &Tensor,
    weight: &Tensor,
    res: &Tensor,
    grad_res: &Tensor,
    relu: bool,
    input_gradient: impl FnOnce(&Tensor, &Tensor) -> Result<Tensor>,
) -> Result<(Option<Tensor>, Option<Tensor>, Option<Tensor>)> {
    let grad = if relu {
        grad_res.contiguous()?.apply_op2_no_bwd(res, &ReluMask)?
    } else {
        grad_res.contiguous()?
    };
    // The network input needs no gradient; skipping it saves the largest GEMM of the first layer.
    let grad_x = if x.track_op() {
        Some(input_gradient(&grad, weight)?)
    } else {
        None
    };
    let grad_weight = x
        .contiguous()?
        .apply_op2_no_bwd(&grad, &Conv3x3GradWeight)?;
    let grad_bias = grad.apply_op1_no_bwd(&ChannelSum)?;
    Ok((grad_x, Some(grad_weight), Some(grad_bias)))
}

impl CustomOp2 for ReluMask {
    fn name(&self) -> &'static str {
        "relu_mask"
    }

    fn cpu_fwd(
        &self,
        gs: &CpuStorage,
        gl: &Layout,
        os: &CpuStorage,
        ol: &Layout,
    ) -> Result<(CpuStorage, Shape)> {
        let _timer =
            super::op_profile::OpTimer::start(|| super::op_profile::label(self.name(), gl.dims()));
        let (grad, out) = (
            contiguous_f32(gs, gl, self.name())?,
            contiguous_f32(os, ol, self.name())?,
        );
        if grad.len() != out.len() {
            candle_core::bail!(
                "relu_mask: {} gradients for {} outputs",
                grad.len(),
                out.len()
            )
        }
        let mut masked = vec![0f32; grad.len()];
        masked
            .par_chunks_mut(1 << 16)
            .zip(grad.par_chunks(1 << 16).zip(out.par_chunks(1 << 16)))
            .for_each(|(m, (g, o))| {
                for ((m, g), o) in m.iter_mut().zip(g).zip(o) {
                    *m = if *o > 0.0 { *g } else { 0.0 };
                }
            });
        Ok((CpuStorage::F32(masked), gl.shape().clone()))
    }
}

impl CustomOp1 for ChannelSum {
    fn name(&self) -> &'static str {
        "channel_sum"
    }

    fn cpu_fwd(&self, storage: &CpuStorage, layout: &Layout) -> Result<(CpuStorage, Shape)> {
        let _timer = super::op_profile::OpTimer::start(|| {
            super::op_profile::label(self.name(), layout.dims())
        });
        let grad = contiguous_f32(storage, layout, self.name())?;
        let (n, o, h, w) = layout.shape().dims4()?;
        let hw = h * w;
        let sums = (0..o)
            .into_par_iter()
            .map(|c| {
                (0..n)
                    .map(|i| {
                        let plane = &grad[(i * o + c) * hw..(i * o + c + 1) * hw];
                        plane.iter().map(|v| *v as f64).sum::<f64>()
                    })
                    .sum::<f64>() as f32
            })
            .collect();
        Ok((CpuStorage::F32(sums), Shape::from(o)))
    }
}

impl CustomOp2 for Conv3x3GradInput {
    fn name(&self) -> &'static str {
        "conv3x3_grad_input"
    }

    fn cpu_fwd(
        &self,
        gs: &CpuStorage,
        gl: &Layout,
        ws: &CpuStorage,
        wl: &Layout,
    ) -> Result<(CpuStorage, Shape)> {
        let _timer =
            super::op_profile::OpTimer::start(|| super::op_profile::label(self.name(), gl.dims()));
        let (grad, weight) = (
            contiguous_f32(gs, gl, self.name())?,
            contiguous_f32(ws, wl, self.name())?,
        );
        let (n, o, h, w) = gl.shape().dims4()?;
        let (wo, c, _, _) = wl.shape().dims4()?;
        if wo != o {
            candle_core::bail!("conv3x3_grad_input: {o} gradient channels for {wo} filters")
        }
        let g = Geometry { c, o, h, w };
        let (hw, k) = (g.hw(), g.k());
        let par = batch_parallelism(n);
        let mut dx = vec![0f32; n * c * hw];
        dx.par_chunks_mut(c * hw)
            .zip(grad.par_chunks(o * hw))
            .for_each(|(dx_n, grad_n)| {
                g.for_each_tile(|y0, y1, cols| {
                    let tn = (y1 - y0) * w;
                    // cols (k x tn) = weight^T (k x o) * grad_n[:, tile] (o x tn)
                    gemm_f32(
                        (k, tn, o),
                        cols,
                        tn,
                        false,
                        weight,
                        (1, k),
                        &grad_n[y0 * w..],
                        (hw, 1),
                        par,
                    );
                    col2im_tile_add(cols, g, y0, y1, dx_n);
                });
            });
        Ok((CpuStorage::F32(dx), Shape::from((n, c, h, w))))
    }
}

impl CustomOp2 for Conv3x3GradWeight {
    fn name(&self) -> &'static str {
        "conv3x3_grad_weight"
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
        let (n, c, h, w) = xl.shape().dims4()?;
        let (gn, o, gh, gw) = gl.shape().dims4()?;
        if (gn, gh, gw) != (n, h, w) {
            candle_core::bail!(
                "conv3x3_grad_weight: gradient {gn}x{o}x{gh}x{gw} does not fit input {n}x{c}x{h}x{w}"
            )
        }
        let g = Geometry { c, o, h, w };
        let (hw, k) = (g.hw(), g.k());
        let par = batch_parallelism(n);
        // One partial sum per image, added up in image order: the same bits whatever the thread
        // count or work stealing did (training is reproducible from its seed).
        let partials: Vec<Vec<f32>> = x
            .par_chunks(c * hw)
            .zip(grad.par_chunks(o * hw))
            .map(|(x_n, grad_n)| {
                let mut dw = vec![0f32; o * k];
                g.for_each_tile(|y0, y1, cols| {
                    let tn = (y1 - y0) * w;
                    im2col_tile(x_n, g, y0, y1, cols);
                    // dw (o x k) += grad_n[:, tile] (o x tn) * cols^T (tn x k)
                    gemm_f32(
                        (o, k, tn),
                        &mut dw,
                        k,
                        true,
                        &grad_n[y0 * w..],
                        (hw, 1),
                        cols,
                        (1, tn),
                        par,
                    );
                });
                dw
            })
            .collect();
        let mut dw = vec![0f32; o * k];
        for partial in &partials {
            dw.iter_mut().zip(partial).for_each(|(a, b)| *a += b);
        }
        Ok((CpuStorage::F32(dw), Shape::from((o, c, 3, 3))))
    }
}

/// 3x3 convolution with padding 1 and stride 1 (PyTorch semantics): `x` is `N x C x H x W`,
/// `weight` `O x C x 3 x 3`, `bias` `O`.
pub fn conv3x3(x: &Tensor, weight: &Tensor, bias: &Tensor) -> Result<Tensor> {
    x.contiguous()?.apply_op3(
        &weight.contiguous()?,
        &bias.contiguous()?,
        Conv3x3 { relu: false },
    )
}

/// `relu(conv3x3(x, weight, bias))` in one op (the ReLU gradient reuses the op's output).
pub fn conv3x3_relu(x: &Tensor, weight: &Tensor, bias: &Tensor) -> Result<Tensor> {
    x.contiguous()?.apply_op3(
        &weight.contiguous()?,
        &bias.contiguous()?,
        Conv3x3 { relu: true },
    )
}
