//! The homework training loop for both models: seeded 90/10 split, augmentation on the training
//! split, batch 8, Adam 1e-3, ReduceLROnPlateau (patience 3, factor 0.1) on the test loss, and every
//! 5th epoch, if the test loss improved, `best.safetensors` + `best.json` + a `training_vis/NNN.png`;
//! `history.csv` and `loss_curve.png` after every epoch. Events go out over a channel (the GUI draws
//! them); a stop flag ends it cleanly. A labels folder with `failures.json` (failed grasps from
//! `pickmap collect`) adds them to the affordance training as negatives, split 90/10 the same way.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::Sender;
use std::time::Instant;

use candle_core::{Device, Tensor};
use candle_nn::Optimizer;
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::dataset::samples::{DatasetError, Sample, load_failures, load_samples};
use crate::dataset::split::{SPLIT_SEED, train_test_split};
use crate::dataset::transforms::{
    affordance_example, augment, failed_affordance_example, recover_action, regression_target,
};
use crate::learning::model::checkpoint;
use crate::learning::model::input::ModelInput;
use crate::learning::model::loss::{bce_with_logits, mse, weighted_bce_with_logits};
use crate::learning::model::mini_unet::images_to_tensor;
use crate::learning::model::{ModelError, ModelKind, Net};
use crate::vision::colormap::viridis_image;
use crate::vision::draw::draw_grasp;
use crate::vision::plot::{HistoryPoint, loss_curve};
use crate::vision::warp::{Image8, WarpPixel};

/// The homework saves a checkpoint every 5th epoch (when the test loss improved).
pub const HOMEWORK_CHECKPOINT_EVERY: usize = 5;

/// Options of a training run.
#[derive(Debug, Clone, Serialize)]
pub struct TrainConfig {
    pub model: ModelKind,
    pub labels_dir: PathBuf,
    pub out_dir: PathBuf,
    pub epochs: usize,
    pub batch_size: usize,
    pub learning_rate: f64,
    pub augmentation: bool,
    pub seed: u64,
    /// Start from this checkpoint instead of the seeded initialisation (a further round on more
    /// labels); None is the homework's fresh start.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub init_checkpoint: Option<PathBuf>,
    /// Leave the labels folder's failures.json out (labels only, as the homework trains).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub ignore_failures: bool,
    /// What the network sees: RGB (the homework), or RGB and height (every label then needs its
    /// height image).
    pub input: ModelInput,
    /// A checkpoint is saved at epochs that are multiples of this, when the test loss improved
    /// (the homework: 5; 1 saves whenever it improves).
    pub checkpoint_every: usize,
    /// The affordance network with an extra level, for a wider view ([`MiniUNet::is_deep`]); the
    /// homework's network without.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub deep: bool,
    /// Loss weight, in a label's example, of the pixels on other objects (the height channel
    /// between [`OBJECT_LEVELS`]) farther than [`LABEL_RADIUS_PX`] from the label: 1 (the
    /// homework) teaches that every object but the one grasped is not graspable, which a cluttered
    /// bin's label does not say. Needs the height channel.
    #[serde(skip_serializing_if = "is_one")]
    pub other_objects_weight: f32,
}

/// Height levels (mm above the tote floor) that count as an object for
/// [`TrainConfig::other_objects_weight`]: above the floor's noise, below the tote walls' 188 mm.
pub const OBJECT_LEVELS: std::ops::Range<u8> = 8..180;
/// Pixels this close to a label (px, in its rotated frame) keep their full weight.
pub const LABEL_RADIUS_PX: f64 = 4.0;

fn is_one(w: &f32) -> bool {
    *w == 1.0
}

impl TrainConfig {
    /// The homework's settings for `model` (101 / 201 epochs, batch 8, Adam 1e-3, augmentation on).
    pub fn homework(model: ModelKind, labels_dir: PathBuf, out_dir: PathBuf) -> Self {
        Self {
            model,
            labels_dir,
            out_dir,
            epochs: model.default_epochs(),
            batch_size: 8,
            learning_rate: 1e-3,
            augmentation: true,
            seed: 0,
            init_checkpoint: None,
            ignore_failures: false,
            input: ModelInput::Rgb,
            checkpoint_every: HOMEWORK_CHECKPOINT_EVERY,
            deep: false,
            other_objects_weight: 1.0,
        }
    }
}

/// The 8 rotations' heat maps of one test image after an epoch, for a live strip.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatmapPreview {
    pub epoch: usize,
    pub test_index: usize,
    pub test_count: usize,
    /// Rotation bin of that image's label.
    pub label_bin: usize,
    pub width: u32,
    pub height: u32,
    /// Sigmoid, row-major; map `k` in the frame of the image rotated by `-a_k`.
    pub heatmaps: Vec<Vec<f32>>,
    /// The test image itself, with its label's grasp drawn (shown beside the strip).
    pub image: image::RgbImage,
}

/// What a running training reports.
#[derive(Debug, Clone, PartialEq)]
pub enum TrainEvent {
    /// Sample counts; `train` and `test` include the failed grasps, `failures` of them.
    Started {
        train: usize,
        test: usize,
        failures: usize,
    },
    Epoch {
        epoch: usize,
        train_loss: f64,
        test_loss: f64,
        learning_rate: f64,
        saved: bool,
        elapsed_s: f64,
    },
    /// After an epoch, the requested test image's 8 heat maps (affordance model, and only when a
    /// preview was asked for: see [`train_with_preview`]).
    Preview(HeatmapPreview),
    Finished {
        best_epoch: Option<usize>,
        best_test_loss: f64,
    },
    Stopped {
        epoch: usize,
    },
}

#[derive(Debug, thiserror::Error)]
pub enum TrainError {
    #[error(transparent)]
    Dataset(#[from] DatasetError),
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error(transparent)]
    Candle(#[from] candle_core::Error),
    #[error(
        "the training loss became {loss} at epoch {epoch}; stopped, the last good checkpoint is kept"
    )]
    NotFinite { epoch: usize, loss: f64 },
    #[error(transparent)]
    Fs(#[from] crate::util::fs::FsError),
    #[error("{0} labels are too few for a 90/10 train/test split (at least 6 are needed)")]
    TooFew(usize),
    #[error("{} sees RGB only; input '{input}' is for the affordance network", model.name())]
    InputNotTaken { model: ModelKind, input: ModelInput },
    #[error(
        "{path} holds the {} affordance network; training asked for the other one (set --deep to \
         match it)",
        if *deep { "deep" } else { "homework's" }
    )]
    OtherNetwork { path: PathBuf, deep: bool },
    #[error(
        "the other objects' weight {weight} must lie in [0, 1] and needs the height channel \
         (--input rgb_height) to find the objects; the input is {input}"
    )]
    OtherObjectsWeight { weight: f32, input: ModelInput },
}

/// The `best.json` sidecar of a checkpoint.
#[derive(Debug, Clone, Serialize)]
pub struct BestInfo {
    pub model: ModelKind,
    /// What the network sees ([`crate::learning::model::checkpoint::recorded_input`] reads it back).
    pub input: ModelInput,
    pub epoch: usize,
    pub train_loss: f64,
    pub test_loss: f64,
    pub seed: u64,
    pub config: TrainConfig,
    /// FNV-1a 64 of labels.json, to tell which labels trained it.
    pub labels_hash: String,
    /// FNV-1a 64 of failures.json, when failed grasps trained it too.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failures_hash: Option<String>,
}

/// Inputs, targets and (when a failed grasp is among them) per-pixel loss weights of a list of
/// samples as tensors for `kind` (affordance transform or regression target) seeing `input`, with
/// optional augmentation.
fn batch(
    kind: ModelKind,
    input: ModelInput,
    samples: &[&Sample],
    (rng, other_objects_weight): (Option<&mut ChaCha8Rng>, f32),
    device: &Device,
) -> Result<Batch, TrainError> {
    let w = other_objects_weight;
    match input {
        ModelInput::Rgb => batch_of(kind, samples, |s| Ok(s.image.clone()), (rng, w), device),
        ModelInput::RgbHeight => batch_of(kind, samples, |s| Ok(s.rgb_height()?), (rng, w), device),
    }
}

/// [`batch`] with each sample's input image made by `image_of` (RGB, or RGB plus height).
fn batch_of<P: WarpPixel>(
    kind: ModelKind,
    samples: &[&Sample],
    image_of: impl Fn(&Sample) -> Result<Image8<P>, TrainError>,
    (mut rng, other_objects_weight): (Option<&mut ChaCha8Rng>, f32),
    device: &Device,
) -> Result<Batch, TrainError> {
    let mut inputs = Vec::with_capacity(samples.len());
    let mut targets = Vec::new();
    // Only an image with a height channel says where the other objects are.
    let reweight = other_objects_weight != 1.0 && P::CHANNEL_COUNT == 4;
    let weighted = samples.iter().any(|s| s.failed) || reweight;
    let mut weights = Vec::new();
    for s in samples {
        let original = image_of(s)?;
        let (image, grasp) = match rng.as_deref_mut() {
            Some(r) => augment(&original, &s.grasp, r),
            None => (original, s.grasp),
        };
        match kind {
            ModelKind::Affordance => {
                let mut ex = if s.failed {
                    failed_affordance_example(&image, &grasp)
                } else {
                    affordance_example(&image, &grasp)
                };
                if reweight && !s.failed {
                    let (cx, cy) = ex.rotated_centre;
                    let r2 = LABEL_RADIUS_PX * LABEL_RADIUS_PX;
                    let weight = (ex.input.enumerate_pixels())
                        .map(|(x, y, p)| {
                            let on_object = OBJECT_LEVELS.contains(&p.channels()[3]);
                            let near = (x as f64 - cx).powi(2) + (y as f64 - cy).powi(2) <= r2;
                            if on_object && !near {
                                other_objects_weight
                            } else {
                                1.0
                            }
                        })
                        .collect();
                    ex.weight = Some(weight);
                }
                if weighted {
                    match &ex.weight {
                        Some(w) => weights.extend_from_slice(w),
                        None => weights.extend(std::iter::repeat_n(1.0f32, ex.target.len())),
                    }
                }
                targets.extend_from_slice(&ex.target);
                inputs.push(ex.input);
            }
            ModelKind::ActionRegression => {
                targets.extend_from_slice(&regression_target(&grasp));
                inputs.push(image);
            }
        }
    }
    let (w, h) = inputs[0].dimensions();
    let refs: Vec<&Image8<P>> = inputs.iter().collect();
    let x = images_to_tensor(&refs, device)?;
    let map_shape = (samples.len(), 1, h as usize, w as usize);
    let y = match kind {
        ModelKind::Affordance => Tensor::from_vec(targets, map_shape, device)?,
        ModelKind::ActionRegression => Tensor::from_vec(targets, (samples.len(), 3), device)?,
    };
    let weights = match weighted {
        true => Some(Tensor::from_vec(weights, map_shape, device)?),
        false => None,
    };
    Ok(Batch { x, y, weights })
}

/// Batches made ahead of the training step that uses them.
const PREFETCH_BATCHES: usize = 2;

struct Batch {
    x: Tensor,
    y: Tensor,
    /// Per-pixel loss weights (affordance batches holding a failed grasp); None: all 1.
    weights: Option<Tensor>,
}

/// The network's output (affordance: logits; regression: sigmoid outputs) and the loss against
/// the batch's targets.
fn output_and_loss(net: &Net, b: &Batch) -> candle_core::Result<(Tensor, Tensor)> {
    let (x, y) = (&b.x, &b.y);
    match net {
        Net::Affordance(m) => {
            let logits = m.forward_fast(x)?;
            let loss = match &b.weights {
                Some(w) => weighted_bce_with_logits(&logits, y, w)?,
                None => bce_with_logits(&logits, y)?,
            };
            Ok((logits, loss))
        }
        Net::ActionRegression(m) => {
            let out = m.forward(x, true)?;
            let loss = mse(&out, y)?;
            Ok((out, loss))
        }
    }
}

/// Trains `config.model`; returns the best test loss saved.
pub fn train(
    config: &TrainConfig,
    events: &Sender<TrainEvent>,
    stop: &Arc<AtomicBool>,
) -> Result<f64, TrainError> {
    train_with_preview(config, events, stop, None)
}

/// [`train`], also sending after every epoch the 8-rotation heat maps of test image
/// `preview.load()` (clamped to the test split; the caller may change it while training runs). It
/// costs one 8-image forward pass an epoch.
pub fn train_with_preview(
    config: &TrainConfig,
    events: &Sender<TrainEvent>,
    stop: &Arc<AtomicBool>,
    preview: Option<&AtomicUsize>,
) -> Result<f64, TrainError> {
    let device = Device::Cpu;
    crate::util::fs::remove_stale_temporaries(&config.out_dir);
    let samples = load_samples(&config.labels_dir)?;
    if samples.len() < 2 {
        return Err(TrainError::TooFew(samples.len()));
    }
    let labels_hash =
        crate::util::fs::file_hash(&config.labels_dir.join(crate::dataset::labels::LABELS_FILE))
            .unwrap_or_default();
    let (train_idx, test_idx) = train_test_split(samples.len(), SPLIT_SEED);
    if test_idx.is_empty() || train_idx.is_empty() {
        return Err(TrainError::TooFew(samples.len()));
    }
    let test: Vec<&Sample> = test_idx.iter().map(|&i| &samples[i]).collect();
    // Failed grasps teach the affordance map only (a regression target has no "not here").
    let failures = match config.model {
        ModelKind::Affordance if !config.ignore_failures => load_failures(&config.labels_dir)?,
        _ => Vec::new(),
    };
    let failures_hash = match failures.is_empty() {
        true => None,
        false => crate::util::fs::file_hash(
            &config
                .labels_dir
                .join(crate::dataset::labels::FAILURES_FILE),
        ),
    };
    let (failed_train, failed_test) = train_test_split(failures.len(), SPLIT_SEED);
    let train_set: Vec<&Sample> = (train_idx.iter().map(|&i| &samples[i]))
        .chain(failed_train.iter().map(|&i| &failures[i]))
        .collect();
    let test_set: Vec<&Sample> = (test.iter().copied())
        .chain(failed_test.iter().map(|&i| &failures[i]))
        .collect();
    let _ = events.send(TrainEvent::Started {
        train: train_set.len(),
        test: test_set.len(),
        failures: failures.len(),
    });
    let (kind, input) = (config.model, config.input);
    if !kind.takes(input) {
        return Err(TrainError::InputNotTaken { model: kind, input });
    }
    let weight = config.other_objects_weight;
    if weight != 1.0 && !((0.0..=1.0).contains(&weight) && input == ModelInput::RgbHeight) {
        return Err(TrainError::OtherObjectsWeight { weight, input });
    }
    let (net, varmap) = match &config.init_checkpoint {
        Some(path) => Net::load_expecting(kind, input, path, &device)?,
        None => Net::new_seeded_of(kind, input, config.deep, config.seed, &device)?,
    };
    if net.is_deep() != config.deep {
        return Err(TrainError::OtherNetwork {
            path: config.init_checkpoint.clone().unwrap_or_default(),
            deep: net.is_deep(),
        });
    }
    let mut opt = crate::learning::model::adam(varmap.all_vars(), config.learning_rate)?;
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let test_batch = batch(
        kind,
        input,
        &test_set,
        (None, config.other_objects_weight),
        &device,
    )?;
    let vis_dir = config.out_dir.join("training_vis");
    crate::util::fs::create_dir_all(&vis_dir)?;
    let history_path = config.out_dir.join("history.csv");
    let curve_path = config.out_dir.join("loss_curve.png");
    let mut history = String::from("epoch,train_loss,test_loss,learning_rate,saved\n");
    let mut points = Vec::new();
    let mut plateau = crate::learning::lr_schedule::ReduceLrOnPlateau::homework();
    let (mut best_saved, mut best_epoch) = (f64::INFINITY, None);
    let start = Instant::now();
    for epoch in 0..config.epochs {
        if stop.load(Ordering::Relaxed) {
            let _ = events.send(TrainEvent::Stopped { epoch });
            break;
        }
        let mut order: Vec<usize> = (0..train_set.len()).collect();
        order.shuffle(&mut rng);
        // Batches (augmentation included) are made on a second thread, a few ahead of the step that
        // uses them, in the same order and from the same RNG as one thread would.
        let (sum, count) = std::thread::scope(|scope| -> Result<(f64, usize), TrainError> {
            let (to_step, batches) = std::sync::mpsc::sync_channel(PREFETCH_BATCHES);
            let (rng, order, train_set, device) = (&mut rng, &order, &train_set, &device);
            let augmentation = config.augmentation;
            scope.spawn(move || {
                for chunk in order.chunks(config.batch_size) {
                    let batch_samples: Vec<&Sample> = chunk.iter().map(|&i| train_set[i]).collect();
                    let made = batch(
                        kind,
                        input,
                        &batch_samples,
                        (
                            augmentation.then_some(&mut *rng),
                            config.other_objects_weight,
                        ),
                        device,
                    );
                    // A closed channel: the step loop stopped on an error.
                    if to_step.send(made.map(|b| (b, chunk.len()))).is_err() {
                        break;
                    }
                }
            });
            let (mut sum, mut count) = (0.0, 0usize);
            for made in batches {
                let (b, samples) = made?;
                let (_, loss) = output_and_loss(&net, &b)?;
                let value = loss.to_scalar::<f32>()? as f64;
                if !value.is_finite() {
                    return Err(TrainError::NotFinite { epoch, loss: value });
                }
                opt.backward_step(&loss)?;
                sum += value * samples as f64;
                count += samples;
            }
            Ok((sum, count))
        })?;
        let train_loss = sum / count.max(1) as f64;
        let (test_out, test_loss) = output_and_loss(&net, &test_batch)?;
        let test_loss = test_loss.to_scalar::<f32>()? as f64;
        if !test_loss.is_finite() {
            return Err(TrainError::NotFinite {
                epoch,
                loss: test_loss,
            });
        }
        // ReduceLROnPlateau(patience 3, factor 0.1) on the test loss, PyTorch's rule.
        let next_rate = plateau.step(test_loss, opt.learning_rate());
        opt.set_learning_rate(next_rate);
        let saved = epoch % config.checkpoint_every.max(1) == 0 && test_loss < best_saved;
        let prediction = match kind {
            ModelKind::Affordance => candle_nn::ops::sigmoid(&test_out)?,
            ModelKind::ActionRegression => test_out,
        };
        if saved {
            best_saved = test_loss;
            best_epoch = Some(epoch);
            checkpoint::save(&varmap, &config.out_dir.join("best.safetensors"))?;
            let info = BestInfo {
                model: kind,
                input,
                epoch,
                train_loss,
                test_loss,
                seed: config.seed,
                config: config.clone(),
                labels_hash: labels_hash.clone(),
                failures_hash: failures_hash.clone(),
            };
            let json = serde_json::to_string_pretty(&info).expect("info serialises");
            crate::util::fs::write_atomic(&config.out_dir.join("best.json"), json.as_bytes())?;
            let vis_path = vis_dir.join(format!("{epoch:03}.png"));
            match kind {
                ModelKind::Affordance => {
                    save_vis(&vis_path, &test_batch.x, &prediction, &test_batch.y)?
                }
                ModelKind::ActionRegression => {
                    save_regression_vis(&vis_path, &test_batch.x, &prediction, &test_batch.y)?
                }
            }
        }
        history += &format!(
            "{epoch},{train_loss:.6},{test_loss:.6},{:e},{saved}\n",
            opt.learning_rate()
        );
        crate::util::fs::write_atomic(&history_path, history.as_bytes())?;
        points.push(HistoryPoint {
            epoch,
            train_loss,
            test_loss,
            learning_rate: opt.learning_rate(),
        });
        crate::util::fs::save_png_atomic(&curve_path, &loss_curve(&points, 640, 360))?;
        let _ = events.send(TrainEvent::Epoch {
            epoch,
            train_loss,
            test_loss,
            learning_rate: opt.learning_rate(),
            saved,
            elapsed_s: start.elapsed().as_secs_f64(),
        });
        if let (Net::Affordance(model), Some(request)) = (&net, preview) {
            let test_index = request.load(Ordering::Relaxed).min(test.len() - 1);
            let sample = test[test_index];
            let p =
                crate::learning::model::predict::predict_affordance(model, sample.frame(), &[])?;
            let (width, height) = sample.image.dimensions();
            let _ = events.send(TrainEvent::Preview(HeatmapPreview {
                epoch,
                test_index,
                test_count: test.len(),
                label_bin: sample.grasp.nearest_bin(),
                width,
                height,
                heatmaps: p.heatmaps,
                image: {
                    let mut image = sample.image.clone();
                    crate::vision::draw::draw_grasp(&mut image, &sample.grasp, [255, 60, 60]);
                    image
                },
            }));
        }
    }
    let _ = events.send(TrainEvent::Finished {
        best_epoch,
        best_test_loss: best_saved,
    });
    Ok(best_saved)
}

/// The images of a batch `N x C x H x W` in [0, 1] as RGB images (the first 3 channels).
fn batch_images(x: &Tensor) -> Result<Vec<image::RgbImage>, TrainError> {
    let (n, _, h, w) = x.dims4()?;
    let x = x.narrow(1, 0, 3)?;
    (0..n)
        .map(|i| {
            let rgb = x
                .get(i)?
                .permute((1, 2, 0))?
                .flatten_all()?
                .to_vec1::<f32>()?;
            Ok(image::RgbImage::from_raw(
                w as u32,
                h as u32,
                rgb.iter()
                    .map(|v| (v * 255.0).round().clamp(0.0, 255.0) as u8)
                    .collect(),
            )
            .expect("sizes agree"))
        })
        .collect()
}

/// The homework's regression visualisation: each test image with the target grasp in white and the
/// prediction in green, side by side in one row.
fn save_regression_vis(
    path: &Path,
    x: &Tensor,
    prediction: &Tensor,
    target: &Tensor,
) -> Result<(), TrainError> {
    let images = batch_images(x)?;
    let (pred, targ) = (prediction.to_vec2::<f32>()?, target.to_vec2::<f32>()?);
    let (w, h) = images.first().map(|i| i.dimensions()).unwrap_or((1, 1));
    let mut canvas = image::RgbImage::new(w * images.len().max(1) as u32, h);
    for (i, mut img) in images.into_iter().enumerate() {
        draw_grasp(
            &mut img,
            &recover_action([targ[i][0], targ[i][1], targ[i][2]]),
            [255, 255, 255],
        );
        draw_grasp(
            &mut img,
            &recover_action([pred[i][0], pred[i][1], pred[i][2]]),
            [0, 255, 0],
        );
        image::imageops::replace(&mut canvas, &img, (i as u32 * w) as i64, 0);
    }
    Ok(crate::util::fs::save_png_atomic(path, &canvas)?)
}

/// One row per test image: input | prediction | target (viridis).
fn save_vis(
    path: &Path,
    x: &Tensor,
    prediction: &Tensor,
    target: &Tensor,
) -> Result<(), TrainError> {
    let (n, _, h, w) = x.dims4()?;
    let mut canvas = image::RgbImage::new(3 * w as u32, n as u32 * h as u32);
    for (i, img) in batch_images(x)?.into_iter().enumerate() {
        let pred = viridis_image(
            &prediction.get(i)?.flatten_all()?.to_vec1::<f32>()?,
            w as u32,
            h as u32,
            0.0,
            1.0,
        );
        let targ = viridis_image(
            &target.get(i)?.flatten_all()?.to_vec1::<f32>()?,
            w as u32,
            h as u32,
            0.0,
            1.0,
        );
        for (k, part) in [img, pred, targ].iter().enumerate() {
            image::imageops::replace(&mut canvas, part, (k * w) as i64, (i * h) as i64);
        }
    }
    Ok(crate::util::fs::save_png_atomic(path, &canvas)?)
}

/// Where the affordance map of a test image peaks, against its label.
#[derive(Debug, Clone, Serialize)]
pub struct PeakCheck {
    pub object: String,
    pub index: usize,
    /// Distance (px) between the peak of the label's bin map and the label's centre, both in the
    /// rotated frame of that bin.
    pub distance_px: f64,
    /// Where the peak lies from the label's centre (px, rotated frame of that bin).
    pub offset_px: (f64, f64),
    /// The peak's probability (sigmoid of the logit).
    pub peak_probability: f64,
}

/// A peak check's result: every image's line, then how many peak within [`PEAK_WITHIN_PX`].
pub struct PeakReport<'a> {
    pub checks: &'a [PeakCheck],
    pub part: SplitPart,
}

/// The distance (px) within which a bin map's peak counts as on its label.
pub const PEAK_WITHIN_PX: f64 = 3.0;

impl std::fmt::Display for PeakReport<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for c in self.checks {
            writeln!(
                f,
                "{}_{}: peak {:.1} px from the label (dx {:+.1}, dy {:+.1}; p {:.3}){}",
                c.object,
                c.index,
                c.distance_px,
                c.offset_px.0,
                c.offset_px.1,
                c.peak_probability,
                if c.distance_px <= PEAK_WITHIN_PX {
                    ""
                } else {
                    " (more than 3 px)"
                }
            )?;
        }
        let within = (self.checks.iter())
            .filter(|c| c.distance_px <= PEAK_WITHIN_PX)
            .count();
        write!(
            f,
            "{within} of {} {} images peak within 3 px",
            self.checks.len(),
            self.part.name()
        )
    }
}

impl TrainEvent {
    /// The event as one line of a training log (`None` for previews, which have no text).
    pub fn log_line(&self, config: &TrainConfig) -> Option<String> {
        Some(match self {
            Self::Started {
                train,
                test,
                failures,
            } => format!(
                "training {} on {train} samples, testing on {test}{}, {} epochs",
                config.model.name(),
                match failures {
                    0 => String::new(),
                    n => format!(" ({n} of them failed grasps from failures.json)"),
                },
                config.epochs
            ),
            Self::Epoch {
                epoch,
                train_loss,
                test_loss,
                learning_rate,
                saved,
                elapsed_s,
            } => format!(
                "epoch {epoch:3}/{}: train {train_loss:.5} test {test_loss:.5} lr {learning_rate:.0e}{} ({elapsed_s:.0} s)",
                config.epochs - 1,
                if *saved { " saved" } else { "" }
            ),
            Self::Finished {
                best_epoch,
                best_test_loss,
            } => format!(
                "best checkpoint: epoch {best_epoch:?}, test loss {best_test_loss:.5}, in {}",
                config.out_dir.display()
            ),
            Self::Stopped { epoch } => format!("stopped before epoch {epoch}"),
            Self::Preview(_) => return None,
        })
    }
}

/// Which images of a labels folder a peak check looks at (the training split rule decides).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
#[value(rename_all = "snake_case")]
pub enum SplitPart {
    Train,
    Test,
    All,
}

impl SplitPart {
    pub fn name(self) -> &'static str {
        match self {
            SplitPart::Train => "train",
            SplitPart::Test => "test",
            SplitPart::All => "all",
        }
    }
}

/// [`split_peaks`] of the affordance checkpoint at `checkpoint`.
pub fn checkpoint_peaks(
    checkpoint: &Path,
    labels_dir: &Path,
    part: SplitPart,
) -> Result<Vec<PeakCheck>, TrainError> {
    use crate::learning::model::{ModelKind, Net};
    let (net, _) = Net::load(ModelKind::Affordance, checkpoint, &candle_core::Device::Cpu)?;
    let Net::Affordance(model) = net else {
        unreachable!("loaded as affordance")
    };
    split_peaks(&model, labels_dir, part)
}

/// For every image of the chosen part of the split (`Test`: the "peaks within 3 px" check;
/// `Train`: whether the model fits its labels at all, without augmentation), the peak of
/// the label's bin heat map against the labelled centre.
pub fn split_peaks(
    model: &crate::learning::model::mini_unet::MiniUNet,
    labels_dir: &Path,
    part: SplitPart,
) -> Result<Vec<PeakCheck>, TrainError> {
    let samples = load_samples(labels_dir)?;
    let (train_idx, test_idx) = train_test_split(samples.len(), SPLIT_SEED);
    let chosen = match part {
        SplitPart::Train => train_idx,
        SplitPart::Test => test_idx,
        SplitPart::All => (0..samples.len()).collect(),
    };
    let mut out = Vec::new();
    for i in chosen {
        let s = &samples[i];
        let (x, (cx, cy)) = match model.input() {
            ModelInput::Rgb => example_tensor(&s.image, &s.grasp)?,
            ModelInput::RgbHeight => example_tensor(&s.rgb_height()?, &s.grasp)?,
        };
        let logits = model.forward_fast(&x)?.flatten_all()?;
        let best = logits.argmax(0)?.to_scalar::<u32>()? as usize;
        let peak_logit = logits.get(best)?.to_scalar::<f32>()? as f64;
        let w = x.dim(3)?;
        let (px, py) = ((best % w) as f64, (best / w) as f64);
        out.push(PeakCheck {
            object: s.object.clone(),
            index: s.index,
            distance_px: ((px - cx).powi(2) + (py - cy).powi(2)).sqrt(),
            offset_px: (px - cx, py - cy),
            peak_probability: 1.0 / (1.0 + (-peak_logit).exp()),
        });
    }
    Ok(out)
}

/// The affordance example of one image as a 1-image batch, with its rotated label centre.
fn example_tensor<P: WarpPixel>(
    image: &Image8<P>,
    grasp: &crate::geometry::grasp::ImageGrasp,
) -> Result<(Tensor, (f64, f64)), TrainError> {
    let ex = affordance_example(image, grasp);
    Ok((
        images_to_tensor(&[&ex.input], &Device::Cpu)?,
        ex.rotated_centre,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A label at (40, 64), angle 0, on a 30 mm object; a second 30 mm object at (90, 64).
    fn two_objects() -> Sample {
        let height = image::GrayImage::from_fn(128, 128, |x, y| {
            let on = |cx: u32| x.abs_diff(cx) <= 6 && y.abs_diff(64) <= 6;
            image::Luma([if on(40) || on(90) { 30 } else { 0 }])
        });
        Sample {
            object: "Box".into(),
            index: 0,
            image: image::RgbImage::new(128, 128),
            height_mm: Some(height),
            height_path: PathBuf::from("0_height.png"),
            grasp: crate::geometry::grasp::ImageGrasp::new(40.0, 64.0, 0.0),
            failed: false,
        }
    }

    #[test]
    fn other_objects_weigh_less_only_away_from_the_label_and_only_with_height() {
        let s = two_objects();
        let at = |w: &[f32], x: usize, y: usize| w[y * 128 + x];
        let b = batch(
            ModelKind::Affordance,
            ModelInput::RgbHeight,
            &[&s],
            (None, 0.25),
            &Device::Cpu,
        )
        .unwrap();
        let w = b
            .weights
            .unwrap()
            .flatten_all()
            .unwrap()
            .to_vec1::<f32>()
            .unwrap();
        assert_eq!(at(&w, 90, 64), 0.25, "the other object");
        assert_eq!(
            at(&w, 45, 64),
            0.25,
            "the labelled object, 5 px from the label"
        );
        assert_eq!(at(&w, 42, 64), 1.0, "beside the label");
        assert_eq!(at(&w, 10, 10), 1.0, "the floor");
        // The homework's weight, or no height channel: no weights at all.
        for (input, weight) in [(ModelInput::RgbHeight, 1.0), (ModelInput::Rgb, 0.25)] {
            let b = batch(
                ModelKind::Affordance,
                input,
                &[&s],
                (None, weight),
                &Device::Cpu,
            );
            assert!(b.unwrap().weights.is_none(), "{input} {weight}");
        }
    }
}
