//! `bench train`: the median time of a batch-8 MiniUNet training step and of an 8-rotation inference
//! batch at 128 x 128, interleaved with the PyTorch twin, and optionally a profile per custom op.

use std::time::Instant;

use candle_core::{Device, Tensor};
use candle_nn::Optimizer;

use super::torch_twin::TorchTwin;
use super::{BenchError, median};
use crate::learning::model::loss::bce_with_logits;
use crate::learning::model::mini_unet::MiniUNet;
use crate::learning::model::{adam, op_profile};
use crate::vision::gaussian::gaussian_map;

/// What to time.
#[derive(Debug, Clone)]
pub struct TrainBenchConfig {
    pub steps: usize,
    /// Also time candle's stock convolutions (about a minute a step on 2 cores).
    pub stock: bool,
    /// Python with torch for the twin; the twin is skipped, with the reason, when it cannot start.
    pub python: String,
    /// A table of the time per custom op after the timing.
    pub profile: bool,
}

impl TrainBenchConfig {
    pub fn new(steps: usize, stock: bool, python: String, profile: bool) -> Self {
        Self {
            steps,
            stock,
            python,
            profile,
        }
    }
}

/// One profiled pass: its wall time and the custom ops' totals, largest first.
#[derive(Debug, Clone)]
pub struct ProfileTable {
    pub title: String,
    pub total_s: f64,
    pub rows: Vec<(String, op_profile::OpTotal)>,
}

#[derive(Debug, Clone)]
pub struct TrainTimings {
    pub steps: usize,
    pub train_s: f64,
    pub infer_s: f64,
    pub im2col_infer_s: f64,
    /// The twin's version and medians (training, inference), or why it did not run.
    pub torch: Result<(String, f64, f64), String>,
    /// candle's stock ops (training, inference), with `stock`.
    pub stock: Option<(f64, f64)>,
    pub profile: Vec<ProfileTable>,
}

/// Medians of (training, inference, PyTorch training, PyTorch inference, im2col inference).
type Times = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);

/// Sigmoid and a sum, read back, so the whole inference graph runs.
fn finish_inference(logits: &Tensor) -> Result<(), BenchError> {
    std::hint::black_box(
        candle_nn::ops::sigmoid(logits)?
            .sum_all()?
            .to_scalar::<f32>()?,
    );
    Ok(())
}

pub fn time_training(config: &TrainBenchConfig) -> Result<TrainTimings, BenchError> {
    let device = Device::Cpu;
    let (model, varmap) = MiniUNet::new_seeded(0, &device)?;
    let mut opt = adam(varmap.all_vars(), 1e-3)?;
    // Fixed inputs: a smooth pattern and a target with one peak per image.
    let n = 8 * 3 * 128 * 128;
    let x = Tensor::from_vec(
        (0..n)
            .map(|i| ((i as f32) * 0.001).sin() * 0.5 + 0.5)
            .collect::<Vec<f32>>(),
        (8, 3, 128, 128),
        &device,
    )?;
    let y = Tensor::from_vec(
        (0..8)
            .flat_map(|k| gaussian_map(128, 128, (20.0 + 10.0 * k as f64, 64.0), 1.0))
            .collect::<Vec<f32>>(),
        (8, 1, 128, 128),
        &device,
    )?;
    let (mut twin, twin_error) = match TorchTwin::start(&config.python) {
        Ok(t) => (Some(t), None),
        Err(e) => (None, Some(e.to_string())),
    };
    let mut run =
        |fast: bool, steps: usize, twin: &mut Option<TorchTwin>| -> Result<Times, BenchError> {
            let (mut train, mut infer, mut im2col_infer) = (Vec::new(), Vec::new(), Vec::new());
            let (mut torch_train, mut torch_infer) = (Vec::new(), Vec::new());
            for _ in 0..steps.max(1) {
                let start = Instant::now();
                let out = match fast {
                    true => model.forward_fast(&x)?,
                    false => model.forward(&x)?,
                };
                let loss = bce_with_logits(&out, &y)?;
                opt.backward_step(&loss)?;
                train.push(start.elapsed().as_secs_f64());
                if let Some(t) = twin.as_mut() {
                    torch_train.push(t.time("train")?);
                }
                let start = Instant::now();
                let logits = match fast {
                    true => model.forward_fast(&x)?,
                    false => model.forward(&x)?,
                };
                finish_inference(&logits)?;
                infer.push(start.elapsed().as_secs_f64());
                if let Some(t) = twin.as_mut() {
                    torch_infer.push(t.time("infer")?);
                }
                if fast {
                    // Every 3x3 layer by im2col, interleaved: what Winograd saves.
                    let start = Instant::now();
                    finish_inference(&model.forward_im2col(&x)?)?;
                    im2col_infer.push(start.elapsed().as_secs_f64());
                }
            }
            Ok((train, infer, torch_train, torch_infer, im2col_infer))
        };
    // One warm-up step each (first-touch allocations, thread pools), not counted.
    run(true, 1, &mut twin)?;
    let (train, infer, torch_train, torch_infer, im2col_infer) =
        run(true, config.steps, &mut twin)?;
    let torch = match (&twin, twin_error) {
        (Some(t), _) => Ok((t.version.clone(), median(torch_train), median(torch_infer))),
        (None, e) => Err(e.unwrap_or_default()),
    };
    let stock = match config.stock {
        true => {
            let (train_s, infer_s, _, _, _) = run(false, 1, &mut None)?;
            Some((median(train_s), median(infer_s)))
        }
        false => None,
    };
    let mut profile = Vec::new();
    if config.profile {
        let mut table = |title: &str, total_s: f64| {
            let mut rows: Vec<_> = op_profile::take().into_iter().collect();
            rows.sort_by(|a, b| b.1.seconds.total_cmp(&a.1.seconds));
            profile.push(ProfileTable {
                title: title.into(),
                total_s,
                rows,
            });
        };
        op_profile::set_enabled(true);
        let start = Instant::now();
        let out = model.forward_fast(&x)?;
        table("training forward", start.elapsed().as_secs_f64());
        let start = Instant::now();
        let loss = bce_with_logits(&out, &y)?;
        opt.backward_step(&loss)?;
        let backward_s = start.elapsed().as_secs_f64();
        table("training loss, backward and Adam step", backward_s);
        let start = Instant::now();
        finish_inference(&model.forward_fast(&x)?)?;
        table("8-rotation inference", start.elapsed().as_secs_f64());
        op_profile::set_enabled(false);
    }
    Ok(TrainTimings {
        steps: config.steps,
        train_s: median(train),
        infer_s: median(infer),
        im2col_infer_s: median(im2col_infer),
        torch,
        stock,
        profile,
    })
}

impl std::fmt::Display for ProfileTable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(f, "{}: {:.3} s", self.title, self.total_s)?;
        writeln!(
            f,
            "{:<52} {:>5} {:>9} {:>6}",
            "op (input shape)", "calls", "ms", "share"
        )?;
        let mut custom = 0.0;
        for (label, t) in &self.rows {
            custom += t.seconds;
            writeln!(
                f,
                "{label:<52} {:>5} {:>9.1} {:>5.1}%",
                t.calls,
                t.seconds * 1e3,
                100.0 * t.seconds / self.total_s
            )?;
        }
        let rest = (self.total_s - custom).max(0.0);
        write!(
            f,
            "{:<52} {:>5} {:>9.1} {:>5.1}%",
            "other (candle's stock ops, autograd, Adam)",
            "",
            rest * 1e3,
            100.0 * rest / self.total_s
        )
    }
}

impl std::fmt::Display for TrainTimings {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (train, infer) = (self.train_s, self.infer_s);
        if let Err(e) = &self.torch {
            writeln!(f, "PyTorch twin not run: {e}")?;
        }
        writeln!(
            f,
            "fast ops:  batch-8 training step median {train:.3} s, 8-rotation inference median {infer:.3} s over {} steps",
            self.steps
        )?;
        write!(
            f,
            "           inference with im2col convolutions instead of Winograd: median {:.3} s",
            self.im2col_infer_s
        )?;
        if let Ok((version, tt, ti)) = &self.torch {
            write!(
                f,
                "\nPyTorch {version} (interleaved): training step median {tt:.3} s, inference median {ti:.3} s; candle / PyTorch = {:.2}x training, {:.2}x inference",
                train / tt,
                infer / ti
            )?;
        }
        if let Some((train_s, infer_s)) = self.stock {
            write!(
                f,
                "\nstock ops: batch-8 training step {train_s:.3} s, 8-rotation inference {infer_s:.3} s (1 step): {:.1}x / {:.1}x slower",
                train_s / train,
                infer_s / infer
            )?;
        }
        for table in &self.profile {
            write!(f, "\n\n{table}")?;
        }
        Ok(())
    }
}
