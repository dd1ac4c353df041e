//! The `pickmap` command line: subcommands for every job, `--headless` for CI and batch work.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::{Args, Parser, Subcommand};

use pickmap::geometry::camera::{Camera, OrbitCamera};
use pickmap::geometry::grasp::ImageGrasp;
use pickmap::kinematics::ur5;
use pickmap::render::{RenderDevice, Renderer, RendererChoice};
use pickmap::scene::ObjectSet;
use pickmap::scene::object_set::assets_dir;
use pickmap::scene::setup::StaticScene;
use pickmap::sim::Sim;

#[derive(Parser)]
#[command(
    name = "pickmap",
    version,
    about = "Learn robot grasps from a handful of human labels"
)]
struct Cli {
    /// Run without a window (CI and batch work).
    #[arg(long, global = true)]
    headless: bool,
    /// Who draws the camera images and views: a GPU adapter when there is one (auto), the GPU or
    /// an error (gpu), or the CPU rasteriser (cpu). Default: $PICKMAP_RENDERER, else auto.
    #[arg(long, global = true, value_enum)]
    renderer: Option<RendererArg>,
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum RendererArg {
    Auto,
    Gpu,
    Cpu,
}

impl From<RendererArg> for RendererChoice {
    fn from(arg: RendererArg) -> Self {
        match arg {
            RendererArg::Auto => Self::Auto,
            RendererArg::Gpu => Self::Gpu,
            RendererArg::Cpu => Self::Cpu,
        }
    }
}

/// The renderer asked for on the command line (set once in `run`).
static RENDERER_CHOICE: std::sync::OnceLock<Option<RendererChoice>> = std::sync::OnceLock::new();

/// The command line's renderer choice, else `$PICKMAP_RENDERER`, else auto.
fn renderer_choice() -> Result<RendererChoice> {
    match RENDERER_CHOICE.get().copied().flatten() {
        Some(choice) => Ok(choice),
        None => Ok(RendererChoice::from_env()?),
    }
}

/// The render device for this run (see [`renderer_choice`]).
fn render_device() -> Result<RenderDevice> {
    Ok(RenderDevice::choose(renderer_choice()?)?)
}

#[derive(Subcommand)]
enum Command {
    /// Render the top-down camera observation (RGB, depth, mask) of objects standing in tote 1.
    Render(RenderArgs),
    /// Measure performance.
    #[command(subcommand)]
    Bench(BenchCommand),
    /// Print the GPU adapter, the asset folder and the objects of an object set.
    Info(ObjectSetArg),
    /// Try one image grasp on a seeded scene and print the outcome.
    Grasp(GraspArgs),
    /// Make grasp labels in the homework format (--headless: the oracle labels them).
    Label(LabelArgs),
    /// Oracle labels in cluttered bins: empty seeded bins with the oracle, saving each success as a
    /// label (homework format), on top of a copy of a base labels folder.
    Collect(CollectArgs),
    /// Write an object set for domain randomisation: the shipped objects plus seeded procedural
    /// boxes, cylinders, spheres and T/L shapes (Proc000, ...), for `collect --extras-per-scene`.
    #[command(name = "make-objects")]
    MakeObjects {
        /// Output folder (a fresh one).
        #[arg(long)]
        out: PathBuf,
        /// Procedural objects to write.
        #[arg(long, default_value_t = 40)]
        count: usize,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Write every object as meshes, as the homework's YCB files are: a visual OBJ with its
        /// colours, a collision OBJ of one convex part per shape, `<robot name="model.urdf">`
        /// (with `--count 0`: the shipped objects as a mesh set).
        #[arg(long)]
        meshes: bool,
        #[command(flatten)]
        set: ObjectSetArg,
    },
    /// Train a model on a labels folder (the homework protocol).
    Train(TrainArgs),
    /// Run a homework evaluation (pick_training, pick_testing, empty_bin) with a trained model.
    Eval(EvalArgs),
    /// Oracle labels, training of both models and all evaluations in one go, with a Markdown report.
    Pipeline(PipelineArgs),
    /// Open the desktop app (the default without a subcommand).
    Gui(GuiArgs),
    /// Check an affordance checkpoint on the test split: where each label's bin map peaks.
    #[command(name = "check-peaks")]
    CheckPeaks {
        #[arg(long, default_value = "data/affordance/best.safetensors")]
        checkpoint: PathBuf,
        #[arg(long, default_value = "data/labels")]
        labels: PathBuf,
        /// Which images: the test split (the peak check's own), the train split, or all.
        #[arg(long, default_value = "test")]
        split: pickmap::learning::train::SplitPart,
    },
    /// Turn a homework PyTorch checkpoint ({"model_state_dict": ...}) into an affordance checkpoint.
    #[command(name = "import-torch")]
    ImportTorch {
        /// The .ckpt / .pth file written by the homework's train.py.
        file: PathBuf,
        /// Where best.safetensors and best.json go.
        #[arg(long, default_value = "data/affordance")]
        out: PathBuf,
    },
}

#[derive(Args)]
struct TrainArgs {
    /// affordance (the MiniUNet) or action_regression.
    #[arg(long, default_value = "affordance")]
    model: pickmap::learning::model::ModelKind,
    /// Augment the training split (affine with keypoints, p = 0.7).
    #[arg(long)]
    augmentation: bool,
    /// Epochs (default: the homework's, 101 for affordance and 201 for action_regression).
    #[arg(long, value_parser = at_least_one)]
    epochs: Option<usize>,
    #[arg(long, default_value = "data/labels")]
    labels: PathBuf,
    /// Output folder (default: data/<model>).
    #[arg(long)]
    out: Option<PathBuf>,
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Adam's learning rate (the homework's is 1e-3).
    #[arg(long = "learning-rate", alias = "lr", default_value_t = 1e-3, value_parser = positive_rate)]
    learning_rate: f64,
    /// Start from this checkpoint (same model kind) instead of a fresh seeded network.
    #[arg(long, value_name = "CHECKPOINT")]
    init: Option<PathBuf>,
    /// Train on the labels only, leaving the folder's failures.json (failed grasps) out.
    #[arg(long)]
    ignore_failures: bool,
    /// What the affordance network sees: rgb (the homework) or rgb_height (RGB plus the height
    /// above the tote floor; every label needs its _height.png, which label and collect write).
    #[arg(long, default_value = "rgb")]
    input: pickmap::learning::model::input::ModelInput,
}

#[derive(Args, Default)]
struct GuiArgs {
    /// The panel to open: label, train, eval or dataset.
    #[arg(long, default_value = "label")]
    mode: String,
    /// Labels folder (homework format).
    #[arg(long, default_value = "data/labels")]
    labels: PathBuf,
    /// Folder of the trained models (data/<model>/best.safetensors).
    #[arg(long, default_value = "data")]
    data: PathBuf,
    #[command(flatten)]
    set: ObjectSetArg,
    /// Save a PNG screenshot of the window after --frames frames and close (CI).
    #[arg(long)]
    screenshot: Option<PathBuf>,
    #[arg(long, default_value_t = 30)]
    frames: u32,
    /// Write the UI thread's frame times (ms) to this file on close.
    #[arg(long)]
    frame_times: Option<PathBuf>,
    /// Start training at once (train mode), e.g. to measure the frame time while it runs.
    #[arg(long)]
    start_training: bool,
    /// Start the evaluation at once (eval mode, with the panel's defaults).
    #[arg(long)]
    start_eval: bool,
    /// Predict on the first label scene at once (label mode: heat maps and their overlay).
    #[arg(long)]
    predict: bool,
    /// Let the robot try the oracle's best grasp on the first label scene at once (label mode: to
    /// watch, or to time, the animation; a success saves the label like any other).
    #[arg(long)]
    oracle_grasp: bool,
    /// The window's size in points, WIDTHxHEIGHT (default: the size it had when last closed, else
    /// 1280x800).
    #[arg(long, value_parser = parse_window_size)]
    window_size: Option<[f32; 2]>,
}

fn parse_window_size(s: &str) -> std::result::Result<[f32; 2], String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("expected WIDTHxHEIGHT such as 1920x1080, not '{s}'"))?;
    let parse = |v: &str| {
        v.trim()
            .parse::<f32>()
            .ok()
            .filter(|v| v.is_finite() && (200.0..=10000.0).contains(v))
            .ok_or_else(|| format!("'{v}' in '{s}' is not a size from 200 to 10000"))
    };
    Ok([parse(w)?, parse(h)?])
}

#[derive(Args)]
struct PipelineArgs {
    /// The CI-sized run: 16 affordance and 2 action-regression epochs, pick_testing once per object, one empty_bin seed of 5 attempts.
    #[arg(long)]
    quick: bool,
    /// Where labels, models, evaluations and report.md go.
    #[arg(long, default_value = "out/pipeline")]
    out: PathBuf,
    /// Training and baseline seed.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    #[command(flatten)]
    set: ObjectSetArg,
}

#[derive(Args)]
struct EvalArgs {
    /// oracle, random (the baseline), affordance, action_regression, affordance_improved, or the path
    /// of a checkpoint whose .json sidecar names its kind.
    #[arg(long, default_value = "affordance")]
    model: String,
    /// pick_training, pick_testing or empty_bin.
    #[arg(long, default_value = "empty_bin")]
    task: pickmap::evaluation::tasks::EvalTask,
    /// empty_bin's scene seed (pick tasks use the homework seeds n*100 + i + 10000); also seeds the
    /// random baseline.
    #[arg(long, default_value_t = pickmap::evaluation::protocol::EMPTY_BIN_SEED)]
    seed: u64,
    /// empty_bin over several bins: `homework` (10000000,1,2,3,4, the seeds the target is stated
    /// on), seeds separated by commas, or ranges `A..=B`. Each bin goes to
    /// <out>/empty_bin_seed<S>/, the mean and worst to <out>/empty_bin_seeds.json.
    #[arg(long, conflicts_with = "seed", value_parser = parse_seeds)]
    seeds: Option<Seeds>,
    /// Failure suppression: suppress the last K attempts in the affordance maps (0: off).
    #[arg(long = "n-past-actions", alias = "n_past_actions", default_value_t = 0)]
    n_past_actions: usize,
    /// Checkpoint (default: data/<model>/best.safetensors).
    #[arg(long)]
    checkpoint: Option<PathBuf>,
    /// Where eval_<task>_vis/ goes (default: the checkpoint's folder).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Attempts per object in the pick tasks.
    #[arg(long, default_value_t = pickmap::evaluation::protocol::PICK_ATTEMPTS_PER_OBJECT, value_parser = at_least_one)]
    attempts_per_object: usize,
    /// Attempts in empty_bin.
    #[arg(long, default_value_t = pickmap::evaluation::protocol::EMPTY_BIN_ATTEMPTS, value_parser = at_least_one)]
    attempts: usize,
    #[command(flatten)]
    set: ObjectSetArg,
}

/// A parsed `--seeds` list (a newtype so clap does not take `Vec` as "many values").
#[derive(Clone, Debug)]
struct Seeds(Vec<u64>);

fn parse_seeds(s: &str) -> Result<Seeds, String> {
    pickmap::evaluation::seeds::parse_seed_list(s)
        .map(Seeds)
        .map_err(|e| e.to_string())
}

/// A count that must be at least 1 (0 epochs, attempts or labels would report on nothing).
fn at_least_one(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(0) => Err("must be at least 1".into()),
        Ok(n) => Ok(n),
        Err(_) => Err(format!("'{s}' is not a whole number")),
    }
}

/// A rate that must be a finite number above 0.
fn positive_rate(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(v) => Err(format!("must be a finite number above 0, not {v}")),
        Err(_) => Err(format!("'{s}' is not a number")),
    }
}

#[derive(Args)]
struct LabelArgs {
    /// Objects to label (default: the set's training split).
    #[arg(long, num_args = 1.., value_name = "NAME")]
    objects: Vec<String>,
    #[command(flatten)]
    set: ObjectSetArg,
    /// Labels per object.
    #[arg(long, default_value_t = 12, value_parser = at_least_one)]
    per_object: usize,
    /// Output folder (labels.json and <Name>_<i>_rgb.png).
    #[arg(long, default_value = "data/labels")]
    out: PathBuf,
    /// Oracle candidates tried on one scene before it is skipped.
    #[arg(long, default_value_t = 12, value_parser = at_least_one)]
    max_tries: usize,
}

#[derive(Args)]
struct CollectArgs {
    /// Objects in every bin (default: the set's training split, so the test objects stay unseen).
    #[arg(long, num_args = 1.., value_name = "NAME")]
    objects: Vec<String>,
    #[command(flatten)]
    set: ObjectSetArg,
    /// Bins to empty; scene k has seed first-seed + k.
    #[arg(long, default_value_t = 60, value_parser = at_least_one)]
    scenes: usize,
    /// Seed of the first bin (away from the labeling and evaluation seeds).
    #[arg(long, default_value_t = 30_000_000)]
    first_seed: u64,
    /// Oracle attempts per bin.
    #[arg(long, default_value_t = 10, value_parser = at_least_one)]
    attempts: usize,
    /// Labels copied into the output first.
    #[arg(long, default_value = "data/labels")]
    base: PathBuf,
    /// Start from no labels (only the bins' own).
    #[arg(long, conflicts_with = "base")]
    no_base: bool,
    /// Output folder (must not hold a labels.json yet).
    #[arg(long, default_value = "data/labels_clutter")]
    out: PathBuf,
    /// Self-supervised: an affordance checkpoint chooses the grasps instead of the oracle, and every
    /// grasp that lifts an object becomes a label.
    #[arg(long, value_name = "CHECKPOINT")]
    policy: Option<PathBuf>,
    /// Failure suppression for --policy: the last K attempts in the bin (alias --n_past_actions).
    #[arg(long, alias = "n_past_actions", default_value_t = 5)]
    n_past_actions: usize,
    /// Domain randomisation: add K procedural objects (the set's Proc* objects, from
    /// `make-objects`) to every bin, drawn with the bin's seed.
    #[arg(long, default_value_t = 0)]
    extras_per_scene: usize,
}

#[derive(Args)]
struct GraspArgs {
    /// Scene seed (objects are dropped into tote 1 as the homework does).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Objects to drop (default: YcbHammer).
    #[arg(long, num_args = 1.., value_name = "NAME")]
    objects: Vec<String>,
    #[command(flatten)]
    set: ObjectSetArg,
    /// Image grasp `x,y,angle_deg` (OpenCV pixels, clockwise degrees); default: the oracle's best on object 1.
    #[arg(long, value_name = "X,Y,ANGLE", value_parser = parse_grasp, allow_hyphen_values = true)]
    at: Option<ImageGrasp>,
    /// Also place the held object into tote 2 on success.
    #[arg(long)]
    place: bool,
    /// Write before.png / after.png (camera) and view.png (free view) here.
    #[arg(long)]
    out: Option<PathBuf>,
}

fn parse_grasp(s: &str) -> Result<ImageGrasp, String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|p| {
            p.trim()
                .parse::<f64>()
                .map_err(|_| format!("'{p}' is not a number"))
        })
        .collect::<Result<_, _>>()?;
    let [x, y, a] = v[..] else {
        return Err(format!("expected X,Y,ANGLE, got '{s}'"));
    };
    if !(x.is_finite() && y.is_finite() && a.is_finite()) {
        return Err(format!("grasp '{s}' is not finite"));
    }
    Ok(ImageGrasp::new(x, y, a))
}

#[derive(Subcommand)]
enum BenchCommand {
    /// Clutter benchmark: every policy empties the same seeded bins (all objects, place on
    /// success), on worker threads; objects left (mean, standard error, 95 % interval, worst), grasp
    /// success, declutter rate, lost, transport, and paired differences, in DIR/clutter.md and
    /// DIR/clutter.json.
    Clutter(ClutterArgs),
    /// Median time of a batch-8 MiniUNet training step (forward, BCE, backward, Adam) and of an
    /// 8-rotation inference batch at 128 x 128, with the fast CPU ops (and candle's stock ops with --stock).
    Train {
        #[arg(long, default_value_t = 5)]
        steps: usize,
        /// Also time candle's stock convolutions (slow: about a minute a step on 2 cores).
        #[arg(long)]
        stock: bool,
        /// Python with torch for the interleaved PyTorch twin (benches/mini_unet_torch.py); skipped
        /// with a note when it cannot start.
        #[arg(long, default_value = "python3")]
        python: String,
        /// After timing, one more training step and inference with a table of the time per custom
        /// op (forward and backward, by input shape); the rest is candle's stock ops.
        #[arg(long)]
        profile: bool,
    },
    /// Physics steps per second with 15 resting objects, and the median wall time of a pick-and-place.
    Sim {
        #[arg(long, default_value_t = 10, value_parser = at_least_one)]
        attempts: usize,
        #[arg(long, default_value_t = 10000000)]
        seed: u64,
        #[command(flatten)]
        set: ObjectSetArg,
    },
    /// Median time of one 128x128 observation render + readback (RGB, depth, mask).
    Render {
        #[arg(long, default_value_t = 200, value_parser = at_least_one)]
        iterations: usize,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[command(flatten)]
        set: ObjectSetArg,
    },
}

#[derive(Args)]
struct ClutterArgs {
    /// oracle, random, affordance, affordance_improved, action_regression, or the path of a
    /// checkpoint (its kind read from the .json sidecar beside it). Repeat for several policies:
    /// every policy sees the same bins.
    #[arg(long = "policy", required = true, value_name = "P")]
    policies: Vec<String>,
    /// Bins, with seeds first-seed, first-seed + 1, ...
    #[arg(long, default_value_t = pickmap::bench::clutter::DEFAULT_BINS)]
    bins: usize,
    /// Seed of the first bin (evaluation bins start at 50000000, validation bins at 40000000).
    #[arg(long, default_value_t = pickmap::bench::clutter::EVALUATION_FIRST_SEED)]
    first_seed: u64,
    /// Instead of --bins and --first-seed: a seed list as in `eval --seeds` (`homework`, `A..=B`,
    /// commas).
    #[arg(long, conflicts_with_all = ["bins", "first_seed"], value_parser = parse_seeds)]
    seeds: Option<Seeds>,
    /// Attempt budget per bin.
    #[arg(long, default_value_t = pickmap::evaluation::protocol::EMPTY_BIN_ATTEMPTS, value_parser = at_least_one)]
    attempts: usize,
    /// Failure suppression of the learned policies: the last K attempts of the bin (0: off).
    #[arg(long = "n-past-actions", alias = "n_past_actions", default_value_t = 0)]
    n_past_actions: usize,
    /// Worker threads, each with its own simulator and renderer (default: the number of cores).
    #[arg(long)]
    jobs: Option<usize>,
    #[command(flatten)]
    set: ObjectSetArg,
    /// Objects dropped into every bin (default: every object of the set).
    #[arg(long, num_args = 1.., value_name = "NAME")]
    objects: Vec<String>,
    /// Folder of the shipped models (<data>/<model>/best.safetensors).
    #[arg(long, default_value = "data")]
    data: PathBuf,
    /// Where clutter.md and clutter.json go.
    #[arg(long, default_value = "out/clutter")]
    out: PathBuf,
}

#[derive(Args, Clone, Default)]
struct ObjectSetArg {
    /// Folder of objects in the homework layout (<DIR>/<Name>/model.urdf); default: the shipped set.
    #[arg(long = "object-set", alias = "object_set", value_name = "DIR")]
    object_set: Option<PathBuf>,
}

impl ObjectSetArg {
    fn open(&self) -> Result<ObjectSet> {
        let dir = self
            .object_set
            .clone()
            .unwrap_or_else(ObjectSet::default_dir);
        ObjectSet::open(&dir).with_context(|| format!("opening the object set {}", dir.display()))
    }
}

#[derive(Args)]
struct RenderArgs {
    /// Seed of the object placement.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Objects to place (default: every object of the set).
    #[arg(long, num_args = 1.., value_name = "NAME")]
    objects: Vec<String>,
    #[command(flatten)]
    set: ObjectSetArg,
    /// Output folder.
    #[arg(long, default_value = "out/render")]
    out: PathBuf,
    /// Also write view.png, a free view of the whole workcell with the robot at home, of this size.
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    view: Option<(u32, u32)>,
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once('x')
        .ok_or_else(|| format!("expected WxH, got '{s}'"))?;
    let parse = |v: &str| {
        v.trim()
            .parse::<u32>()
            .map_err(|_| format!("'{v}' is not a pixel count"))
    };
    Ok((parse(w)?, parse(h)?))
}

fn main() {
    let tuned = pickmap::util::malloc_tuning::keep_freed_memory();
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| "info,wgpu=warn,naga=warn".into()),
        )
        .with_writer(std::io::stderr)
        .init();
    tracing::debug!(tuned, "malloc keeps freed buffers");
    if let Err(e) = run(Cli::parse()) {
        eprintln!("error: {}", user_message(&e));
        std::process::exit(1);
    }
}

/// The error and its causes on one line, each cause once: a message that already quotes its cause
/// (`cannot read X: <os error>`) does not repeat it, and a captured backtrace (candle adds one when
/// RUST_BACKTRACE is set) is left out.
fn user_message(e: &anyhow::Error) -> String {
    let without_backtrace = |text: String| -> String {
        let mut kept = Vec::new();
        for line in text.lines() {
            let t = line.trim_start();
            let frame = t
                .split_once(": ")
                .is_some_and(|(n, _)| !n.is_empty() && n.chars().all(|c| c.is_ascii_digit()));
            if frame && !kept.is_empty() {
                break;
            }
            kept.push(line);
        }
        kept.join("\n").trim_end().to_string()
    };
    let mut out = String::new();
    for cause in e.chain() {
        let text = without_backtrace(cause.to_string());
        if text.is_empty() || out.contains(&text) {
            continue;
        }
        if !out.is_empty() {
            out.push_str(": ");
        }
        out.push_str(&text);
    }
    out
}

/// An output folder that exists as a file cannot be written into: say so before anything runs.
fn check_out_dir(out: &Path) -> Result<()> {
    if out.exists() && !out.is_dir() {
        anyhow::bail!(
            "the output folder {} exists and is a file, not a folder; name a folder",
            out.display()
        );
    }
    Ok(())
}

fn run(cli: Cli) -> Result<()> {
    let _ = RENDERER_CHOICE.set(cli.renderer.map(RendererChoice::from));
    match cli.command {
        Some(Command::Render(args)) => render(args),
        Some(Command::Bench(BenchCommand::Render {
            iterations,
            seed,
            set,
        })) => bench_render(iterations, seed, &set),
        Some(Command::Info(set)) => info(&set),
        Some(Command::Grasp(args)) => grasp(args),
        Some(Command::Train(args)) => train(args),
        Some(Command::Collect(args)) => collect(args),
        Some(Command::MakeObjects {
            out,
            count,
            seed,
            meshes,
            set,
        }) => {
            let shipped = set.open()?;
            let names =
                pickmap::scene::procedural::write_object_set(&shipped, &out, count, seed, meshes)
                    .with_context(|| format!("writing the object set {}", out.display()))?;
            println!(
                "wrote {} shipped and {} procedural objects ({} .. {}){} to {}",
                shipped.names.len(),
                names.len(),
                names.first().map_or("-", String::as_str),
                names.last().map_or("-", String::as_str),
                if meshes { " as meshes" } else { "" },
                out.display()
            );
            Ok(())
        }
        Some(Command::Eval(args)) => eval(args),
        Some(Command::Pipeline(args)) => pipeline(args),
        Some(Command::ImportTorch { file, out }) => import_torch(&file, &out),
        Some(Command::Label(args)) => {
            if !cli.headless {
                return gui(GuiArgs {
                    mode: "label".into(),
                    labels: args.out,
                    data: PathBuf::from("data"),
                    set: args.set,
                    frames: 30,
                    ..Default::default()
                });
            }
            label(args)
        }
        Some(Command::Gui(args)) => gui(args),
        Some(Command::CheckPeaks {
            checkpoint,
            labels,
            split,
        }) => check_peaks(&checkpoint, &labels, split),
        Some(Command::Bench(BenchCommand::Sim {
            attempts,
            seed,
            set,
        })) => bench_sim(attempts, seed, &set),
        Some(Command::Bench(BenchCommand::Train {
            steps,
            stock,
            python,
            profile,
        })) => bench_train(steps, stock, &python, profile),
        Some(Command::Bench(BenchCommand::Clutter(args))) => bench_clutter(args),
        None => {
            if cli.headless {
                bail!("nothing to do: name a subcommand (see `pickmap --help`)");
            }
            gui(GuiArgs {
                mode: "label".into(),
                labels: PathBuf::from("data/labels"),
                data: PathBuf::from("data"),
                frames: 30,
                ..Default::default()
            })
        }
    }
}

/// The requested objects (checked against the set), or the set's training split when none are named.
fn requested_or_training(set: &ObjectSet, requested: &[String]) -> Result<Vec<String>> {
    if requested.is_empty() {
        Ok(set.names_in(pickmap::scene::object_set::Split::Train)?)
    } else {
        object_names(set, requested)
    }
}

fn object_names(set: &ObjectSet, requested: &[String]) -> Result<Vec<String>> {
    if requested.is_empty() {
        return Ok(set.names.clone());
    }
    for name in requested {
        if !set.names.contains(name) {
            bail!(
                "object '{name}' is not in {} (it has: {})",
                set.dir.display(),
                set.names.join(", ")
            );
        }
    }
    Ok(requested.to_vec())
}

fn render(args: RenderArgs) -> Result<()> {
    let set = args.set.open()?;
    let names = object_names(&set, &args.objects)?;
    let scene =
        StaticScene::build(&assets_dir(), &set, &names, args.seed).context("building the scene")?;
    let mut renderer = Renderer::new(render_device()?);
    let observation = renderer.observe(&scene.camera_snapshot(), &Camera::homework_top_down())?;
    let mut written = observation.save(&args.out)?;
    if let Some((w, h)) = args.view {
        let mut snapshot = scene.camera_snapshot();
        snapshot.extend(
            scene
                .workcell
                .robot_snapshot(&ur5::HOME_JOINTS_RAD, scene.workcell.open_finger_m()),
        );
        let view = renderer.render_view(&snapshot, &OrbitCamera::default().camera(w, h))?;
        let path = args.out.join("view.png");
        view.save(&path)
            .with_context(|| format!("writing {}", path.display()))?;
        written.push(path);
    }
    let legend: Vec<String> = names
        .iter()
        .enumerate()
        .map(|(i, n)| format!("{}={n}", i + 1))
        .collect();
    println!(
        "seed {}: {} objects (mask ids {})",
        args.seed,
        names.len(),
        legend.join(", ")
    );
    for path in written {
        println!("wrote {}", path.display());
    }
    Ok(())
}

fn bench_render(iterations: usize, seed: u64, set: &ObjectSetArg) -> Result<()> {
    let set = set.open()?;
    let scene = StaticScene::build(&assets_dir(), &set, &set.names.clone(), seed)?;
    let snapshot = scene.camera_snapshot();
    let camera = Camera::homework_top_down();
    let mut renderer = Renderer::new(render_device()?);
    let mut time_ms =
        |snapshot: &pickmap::scene::SceneSnapshot, camera: &Camera| -> Result<Vec<f64>> {
            renderer.render(snapshot, camera)?; // warm-up: uploads meshes, builds targets
            let mut times_ms = Vec::with_capacity(iterations);
            for _ in 0..iterations.max(1) {
                let start = Instant::now();
                std::hint::black_box(renderer.render(snapshot, camera)?);
                times_ms.push(start.elapsed().as_secs_f64() * 1e3);
            }
            times_ms.sort_by(f64::total_cmp);
            Ok(times_ms)
        };
    let pct = |t: &[f64], p: f64| t[((t.len() - 1) as f64 * p).round() as usize];
    let observation = time_ms(&snapshot, &camera)?;
    let mut with_robot = snapshot.clone();
    with_robot.extend(
        scene
            .workcell
            .robot_snapshot(&ur5::HOME_JOINTS_RAD, scene.workcell.open_finger_m()),
    );
    let view = time_ms(&with_robot, &OrbitCamera::default().camera(640, 480))?;
    println!(
        "observation 128x128 (rgb+depth+mask, {} draw items, {} objects) on {}:",
        snapshot.items.len(),
        scene.objects.len(),
        renderer.device().describe()
    );
    println!(
        "  median {:.3} ms, p10 {:.3} ms, p90 {:.3} ms over {} renders",
        pct(&observation, 0.5),
        pct(&observation, 0.1),
        pct(&observation, 0.9),
        observation.len()
    );
    println!(
        "  reference PyBullet camera here: 134 ms -> {:.0}x faster",
        134.0 / pct(&observation, 0.5)
    );
    println!(
        "free view 640x480 with the robot: median {:.3} ms, p90 {:.3} ms",
        pct(&view, 0.5),
        pct(&view, 0.9)
    );
    Ok(())
}

fn info(set: &ObjectSetArg) -> Result<()> {
    println!("assets: {}", assets_dir().display());
    let set = set.open()?;
    println!(
        "object set {}: {} objects",
        set.dir.display(),
        set.names.len()
    );
    for name in &set.names {
        let model = set.load(name)?;
        println!(
            "  {name}: {} links, {:.3} kg",
            model.links.len(),
            model.mass_kg()
        );
    }
    let device = render_device()?;
    println!(
        "renderer: {}{}",
        device.describe(),
        if device.is_software() {
            " [software]"
        } else {
            ""
        }
    );
    Ok(())
}

fn load_sim(set: &ObjectSet, names: &[String]) -> Result<Sim> {
    let workcell = pickmap::scene::Workcell::load(&assets_dir()).context("loading the workcell")?;
    let mut models = Vec::new();
    for name in names {
        if !models
            .iter()
            .any(|m: &pickmap::scene::Model| &m.name == name)
        {
            models.push(set.load(name)?);
        }
    }
    Ok(Sim::new(workcell, models)?)
}

fn grasp(args: GraspArgs) -> Result<()> {
    let set = args.set.open()?;
    let names = if args.objects.is_empty() {
        vec!["YcbHammer".to_string()]
    } else {
        object_names(&set, &args.objects)?
    };
    let mut sim = load_sim(&set, &names)?;
    let start = Instant::now();
    let report = sim.reset(args.seed, &names)?;
    let spawn_s = start.elapsed().as_secs_f64();
    let camera = Camera::homework_top_down();
    let mut renderer = Renderer::new(render_device()?);
    let before = renderer.observe(&sim.snapshot(false), &camera)?;
    if let Some(out) = &args.out {
        // Written first, so a scene the oracle cannot grasp can still be looked at.
        before.save(&out.join("before"))?;
    }
    let image_grasp = match args.at {
        Some(g) => g,
        None => pickmap::policy::oracle_planner::candidates(&before, &camera, 1)
            .first()
            .map(|c| c.grasp)
            .context("the oracle found no grasp on object 1")?,
    };
    let world_grasp = before
        .world_grasp(&camera, &image_grasp)
        .with_context(|| format!("grasp pixel ({}, {})", image_grasp.x, image_grasp.y))?;
    let start = Instant::now();
    let outcome = sim.execute_grasp(&world_grasp);
    let grasp_s = start.elapsed().as_secs_f64();
    println!(
        "seed {}: spawned {} in {:.3} s ({} steps, never rested: {:?}, out of tote: {:?})",
        args.seed,
        names.join(", "),
        spawn_s,
        report.steps,
        report.never_rested,
        report.out_of_tote
    );
    println!(
        "image grasp ({:.1}, {:.1}, {:.1} deg) -> world ({:.4}, {:.4}, {:.4}) yaw {:.1} deg",
        image_grasp.x,
        image_grasp.y,
        image_grasp.angle_deg,
        world_grasp.position_m.x,
        world_grasp.position_m.y,
        world_grasp.position_m.z,
        world_grasp.yaw_rad.to_degrees()
    );
    println!(
        "grasp: success {} object {:?} reason {:?} opening {:.4} m, {:.2} s simulated in {:.3} s wall",
        outcome.success,
        outcome.object,
        outcome.reason,
        outcome.opening_m,
        outcome.sim_time_s,
        grasp_s
    );
    if args.place && outcome.success {
        let start = Instant::now();
        let placed = sim.execute_place();
        println!(
            "place: object {:?} in tote 2: {} ({:.2} s simulated in {:.3} s wall)",
            placed.object,
            placed.in_tote_2,
            placed.sim_time_s,
            start.elapsed().as_secs_f64()
        );
    }
    let counts = sim.counts();
    println!(
        "objects: {} in tote 1, {} in tote 2, {} elsewhere",
        counts.in_tote_1, counts.in_tote_2, counts.elsewhere
    );
    if let Some(out) = args.out {
        renderer
            .observe(&sim.snapshot(false), &camera)?
            .save(&out.join("after"))?;
        let view = renderer.render_view(
            &sim.snapshot(true),
            &OrbitCamera::default().camera(640, 480),
        )?;
        view.save(out.join("view.png"))?;
    }
    Ok(())
}

fn collect(args: CollectArgs) -> Result<()> {
    use pickmap::labeling::collect::{CollectConfig, collect_labels};
    use pickmap::scene::procedural::PROCEDURAL_PREFIX;
    check_out_dir(&args.out)?;
    let set = args.set.open()?;
    let is_procedural = |n: &String| n.starts_with(PROCEDURAL_PREFIX);
    let mut objects = requested_or_training(&set, &args.objects)?;
    if args.objects.is_empty() {
        objects.retain(|n| !is_procedural(n));
    }
    let extra_objects: Vec<String> = match args.extras_per_scene {
        0 => Vec::new(),
        _ => set
            .names
            .iter()
            .filter(|n| is_procedural(n))
            .cloned()
            .collect(),
    };
    if extra_objects.len() < args.extras_per_scene {
        anyhow::bail!(
            "--extras-per-scene {} needs at least that many {PROCEDURAL_PREFIX}* objects in {} \
             (it has {}; write a set with `pickmap make-objects --out DIR` and pass --object-set DIR)",
            args.extras_per_scene,
            set.dir.display(),
            extra_objects.len()
        );
    }
    let all: Vec<String> = objects.iter().chain(&extra_objects).cloned().collect();
    let mut sim = load_sim(&set, &all)?;
    let mut renderer = Renderer::new(render_device()?);
    let config = CollectConfig {
        objects,
        extra_objects,
        extras_per_scene: args.extras_per_scene,
        scenes: args.scenes,
        first_seed: args.first_seed,
        attempts_per_scene: args.attempts,
        base_dir: (!args.no_base).then(|| args.base.clone()),
        out_dir: args.out.clone(),
    };
    let mut policy: Box<dyn pickmap::policy::Policy> = match &args.policy {
        None => Box::new(pickmap::policy::OraclePolicy::bin_picker()),
        Some(path) => {
            let (net, _) = pickmap::learning::model::Net::load(
                pickmap::learning::model::ModelKind::Affordance,
                path,
                &candle_core::Device::Cpu,
            )
            .with_context(|| format!("loading the --policy checkpoint {}", path.display()))?;
            Box::new(
                pickmap::policy::LearnedPolicy::new(
                    net,
                    "self-supervised",
                    args.n_past_actions,
                    Some(path.clone()),
                )
                // No clearance check here: the grasps it would pass over are negatives worth collecting.
                .with_failure_memory(),
            )
        }
    };
    let start = Instant::now();
    let report = collect_labels(&mut sim, &mut renderer, &config, policy.as_mut(), |p| {
        if p.attempt == 0 {
            println!("bin {} (seed {})", p.scene + 1, p.seed);
        }
    })
    .with_context(|| format!("collecting clutter labels into {}", args.out.display()))?;
    println!(
        "\n{} bins, {} attempts, {} new labels ({} lifted another object than aimed at), {} base labels, {:.1} s",
        report.scenes,
        report.attempts,
        report.labels_added,
        report.wrong_object,
        report.base_labels,
        start.elapsed().as_secs_f64()
    );
    for (name, n) in &report.added_by_object {
        println!("  {name:<18} +{n}");
    }
    let failed: usize = report.failures_by_reason.values().sum();
    println!(
        "{failed} failed grasps kept in failures.json ({} from the base)",
        report.base_failures
    );
    for (reason, n) in &report.failures_by_reason {
        println!("  {reason:<18} +{n}");
    }
    let left: usize = report.left_per_scene.iter().sum();
    println!(
        "objects left in tote 1 after the bins: {left} of {}",
        report.objects_dropped
    );
    let path = args.out.join("collect_report.json");
    std::fs::write(&path, serde_json::to_string_pretty(&report)?)
        .with_context(|| format!("writing {}", path.display()))?;
    println!("wrote {}", path.display());
    Ok(())
}

fn label(args: LabelArgs) -> Result<()> {
    use pickmap::labeling::oracle_labels::{LabelingConfig, label_with_oracle};
    check_out_dir(&args.out)?;
    let set = args.set.open()?;
    let objects = requested_or_training(&set, &args.objects)?;
    let mut sim = load_sim(&set, &objects)?;
    let mut renderer = Renderer::new(render_device()?);
    let config = LabelingConfig {
        objects: objects.clone(),
        per_object: args.per_object,
        out_dir: args.out.clone(),
        max_tries: args.max_tries,
        max_skips: pickmap::evaluation::protocol::LABEL_MAX_SKIPS,
    };
    let start = Instant::now();
    let stats = label_with_oracle(&mut sim, &mut renderer, &config, |r| {
        let n = objects.iter().position(|o| o == &r.object).unwrap_or(0) + 1;
        println!(
            "{} {}/{} - object {} of {}: seed {} {} after {} tr{}",
            r.object,
            r.label_index + 1,
            args.per_object,
            n,
            objects.len(),
            r.seed,
            if r.success { "labeled" } else { "skipped" },
            r.tries,
            if r.tries == 1 { "y" } else { "ies" }
        );
    })?;
    println!(
        "\n{:<18} {:>6} {:>4} {:>7} {:>10} {:>8} {:>7} {:>7} {:>6} {:>6}",
        "object",
        "labels",
        "new",
        "scenes",
        "first-try",
        "attempts",
        "missed",
        "slipped",
        "unreach",
        "collis"
    );
    let (mut scenes, mut first, mut hw_scenes, mut hw_first) = (0, 0, 0, 0);
    for s in &stats {
        scenes += s.scenes;
        first += s.first_try_successes;
        hw_scenes += s.homework_scenes;
        hw_first += s.homework_first_try;
        println!(
            "{:<18} {:>6} {:>4} {:>7} {:>10} {:>8} {:>7} {:>7} {:>6} {:>6}",
            s.name,
            s.labels,
            s.new_labels,
            s.scenes,
            s.first_try_successes,
            s.attempts,
            s.missed,
            s.slipped,
            s.unreachable,
            s.collision
        );
    }
    if scenes > 0 {
        println!(
            "first-try success: {hw_first}/{hw_scenes} = {:.1}% of the homework scenes (seeds n*100+i, i < {}), {first}/{scenes} = {:.1}% of all scenes tried; {:.1} s wall",
            100.0 * hw_first as f64 / hw_scenes.max(1) as f64,
            args.per_object,
            100.0 * first as f64 / scenes as f64,
            start.elapsed().as_secs_f64()
        );
    }
    let summary = args.out.join("labeling_stats.json");
    std::fs::write(&summary, serde_json::to_string_pretty(&stats)?)
        .with_context(|| format!("writing {}", summary.display()))?;
    Ok(())
}

fn bench_sim(attempts: usize, seed: u64, set: &ObjectSetArg) -> Result<()> {
    let set = set.open()?;
    let names = set.names.clone();
    let mut sim = load_sim(&set, &names)?;
    let start = Instant::now();
    sim.reset(seed, &names)?;
    println!(
        "spawn and settle of {} objects: {:.3} s wall, {} steps",
        names.len(),
        start.elapsed().as_secs_f64(),
        sim.steps()
    );
    // Physics rate with the pile at rest and the arm holding still.
    let n = 2400;
    let start = Instant::now();
    for _ in 0..n {
        sim.drive_arm(sim.arm_joints());
        sim.step();
    }
    let rate = n as f64 / start.elapsed().as_secs_f64();
    println!(
        "physics with {} objects at rest: {:.0} steps/s ({:.1}x real time at 240 Hz)",
        names.len(),
        rate,
        rate / 240.0
    );
    let camera = Camera::homework_top_down();
    let mut renderer = Renderer::new(render_device()?);
    let mut attempt_times = Vec::new();
    let mut cycle_times = Vec::new();
    let mut history = Vec::new();
    for index in 0..attempts {
        let start = Instant::now();
        let spec = pickmap::evaluation::attempt::AttemptSpec {
            index,
            target_object: None,
            scene_seed: seed,
            place: true,
            visualisation: None,
        };
        let policy = &mut pickmap::policy::OraclePolicy::bin_picker();
        let attempt = pickmap::evaluation::attempt::run_attempt(
            &mut sim,
            &mut renderer,
            &camera,
            policy,
            &history,
            &spec,
            &mut |_| {},
        )?;
        let Some(attempt) = attempt else { break };
        if attempt.record.placed_in_tote_2.is_some() {
            cycle_times.push(start.elapsed().as_secs_f64());
        }
        attempt_times.push(start.elapsed().as_secs_f64());
        history.push(attempt.record);
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
    };
    let n_attempts = attempt_times.len();
    let n_cycles = cycle_times.len();
    println!(
        "full tote: median {:.3} s wall per successful pick-and-place (grasp + place, {n_cycles} cycles), {:.3} s per attempt ({n_attempts} attempts); the reference PyBullet system needed about 15 s",
        median(&mut cycle_times),
        median(&mut attempt_times),
    );
    Ok(())
}

fn bench_clutter(args: ClutterArgs) -> Result<()> {
    use pickmap::bench::clutter::{ClutterConfig, run_clutter};
    use pickmap::policy::PolicySpec;
    check_out_dir(&args.out)?;
    let set = args.set.open()?;
    let objects = object_names(&set, &args.objects)?;
    let policies = (args.policies.iter())
        .map(|p| PolicySpec::parse(p, &args.data))
        .collect::<Result<Vec<_>, _>>()?;
    if args.bins > pickmap::bench::clutter::MAX_BINS {
        bail!(
            "--bins {} is more than {} (a typo?)",
            args.bins,
            pickmap::bench::clutter::MAX_BINS
        );
    }
    let seeds = match args.seeds {
        Some(Seeds(seeds)) => seeds,
        None => (0..args.bins as u64)
            .map(|i| args.first_seed.checked_add(i))
            .collect::<Option<Vec<u64>>>()
            .context("--first-seed + --bins runs past the largest seed")?,
    };
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let config = ClutterConfig {
        policies,
        seeds,
        attempts: args.attempts,
        n_past_actions: args.n_past_actions,
        jobs,
        objects: objects.clone(),
        object_set: set.dir.clone(),
        out_dir: args.out.clone(),
        command_line: std::env::args().collect::<Vec<_>>().join(" "),
    };
    // Everything that can be wrong is said before the first bin (and before the GPU starts).
    config.validate()?;
    let workcell = pickmap::scene::Workcell::load(&assets_dir()).context("loading the workcell")?;
    let models = (objects.iter())
        .map(|n| set.load(n))
        .collect::<Result<Vec<_>, _>>()?;
    let device = render_device()?;
    let total = config.policies.len() * config.seeds.len();
    let interactive = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let bar = if interactive {
        indicatif::ProgressBar::new(total as u64).with_style(
            indicatif::ProgressStyle::with_template(
                "{bar:30} {pos}/{len} bins {msg} [{elapsed_precise} elapsed, ETA {eta_precise}]",
            )
            .expect("valid template"),
        )
    } else {
        indicatif::ProgressBar::hidden()
    };
    println!(
        "{} policies x {} bins ({} objects, at most {} attempts) on {} worker(s), {}",
        config.policies.len(),
        config.seeds.len(),
        objects.len(),
        config.attempts,
        config.jobs.min(total),
        device.describe()
    );
    let make_sim = || pickmap::sim::Sim::new(workcell.clone(), models.clone());
    let report = run_clutter(&config, &device, &make_sim, &|done| {
        let r = done.record;
        let line = format!(
            "[{}/{}] {} seed {}: {} left, {} moved, {} lost, {}/{} successes ({:.1} s)",
            done.done,
            done.total,
            done.policy,
            r.seed,
            r.left,
            r.moved,
            r.lost,
            r.successes,
            r.attempts,
            r.wall_s
        );
        if interactive {
            bar.set_position(done.done as u64);
            bar.println(line);
        } else {
            println!("{line}");
        }
    })
    .with_context(|| format!("running the clutter benchmark into {}", args.out.display()))?;
    bar.finish_and_clear();
    println!("{}", report.terminal_summary());
    println!(
        "wall time {:.1} s; wrote {} and {}",
        report.wall_s,
        args.out
            .join(pickmap::bench::clutter::report::MARKDOWN_FILE)
            .display(),
        args.out
            .join(pickmap::bench::clutter::report::JSON_FILE)
            .display()
    );
    Ok(())
}

fn check_peaks(
    checkpoint: &std::path::Path,
    labels: &std::path::Path,
    split: pickmap::learning::train::SplitPart,
) -> Result<()> {
    use pickmap::learning::model::{ModelKind, Net};
    let (net, _) = Net::load(ModelKind::Affordance, checkpoint, &candle_core::Device::Cpu)?;
    let Net::Affordance(model) = net else {
        unreachable!("loaded as affordance")
    };
    let checks = pickmap::learning::train::split_peaks(&model, labels, split)?;
    let within = checks.iter().filter(|c| c.distance_px <= 3.0).count();
    for c in &checks {
        println!(
            "{}_{}: peak {:.1} px from the label (dx {:+.1}, dy {:+.1}; p {:.3}){}",
            c.object,
            c.index,
            c.distance_px,
            c.offset_px.0,
            c.offset_px.1,
            c.peak_probability,
            if c.distance_px <= 3.0 {
                ""
            } else {
                " (more than 3 px)"
            }
        );
    }
    println!(
        "{within} of {} {} images peak within 3 px",
        checks.len(),
        split.name()
    );
    Ok(())
}

fn gui(args: GuiArgs) -> Result<()> {
    use pickmap::gui::{AppOptions, Tab};
    let tab: Tab = args.mode.parse().map_err(anyhow::Error::msg)?;
    // A scripted run (screenshot or frame times) neither reads nor changes the remembered layout.
    let scripted = args.screenshot.is_some() || args.frame_times.is_some();
    pickmap::gui::run(AppOptions {
        object_set: args.set.object_set,
        screenshot: args.screenshot,
        screenshot_after_frames: args.frames,
        frame_times: args.frame_times,
        start_training: args.start_training,
        start_eval: args.start_eval,
        predict_on_start: args.predict,
        oracle_grasp_on_start: args.oracle_grasp,
        window_size: args.window_size,
        state_file: (!scripted).then(pickmap::gui::window_state_path).flatten(),
        cpu_renderer: renderer_choice()? == RendererChoice::Cpu,
        ..AppOptions::new(tab, args.labels, args.data)
    })
    .map_err(|e| anyhow::anyhow!("the desktop app failed: {e} (no display? use --headless subcommands, or run under xvfb-run)"))
}

fn import_torch(file: &std::path::Path, out: &std::path::Path) -> Result<()> {
    use pickmap::learning::model::{ModelKind, Net, checkpoint};
    let kind = ModelKind::Affordance;
    let tensors = checkpoint::import_torch(file, &kind.param_specs())?;
    let (_, varmap) = Net::new_seeded(kind, 0, &candle_core::Device::Cpu)?;
    checkpoint::assign(&varmap, &tensors)?;
    let target = out.join("best.safetensors");
    checkpoint::save(&varmap, &target)?;
    let info = serde_json::json!({
        "model": kind,
        "imported_from": file.display().to_string(),
        "source_hash": pickmap::evaluation::tasks::file_hash(file),
        "tensors": tensors.len(),
    });
    pickmap::dataset::labels::write_atomic(
        &out.join("best.json"),
        serde_json::to_string_pretty(&info)?.as_bytes(),
    )?;
    println!(
        "imported {} tensors from {} into {}",
        tensors.len(),
        file.display(),
        target.display()
    );
    Ok(())
}

fn pipeline(args: PipelineArgs) -> Result<()> {
    use pickmap::evaluation::pipeline::{PipelineConfig, run_pipeline};
    check_out_dir(&args.out)?;
    let set = args.set.open()?;
    let mut renderer = Renderer::new(render_device()?);
    let start = Instant::now();
    let report = run_pipeline(
        &assets_dir(),
        &set,
        &mut renderer,
        &PipelineConfig {
            out_dir: args.out.clone(),
            quick: args.quick,
            seed: args.seed,
        },
        |line| println!("[{:6.0} s] {line}", start.elapsed().as_secs_f64()),
    )?;
    println!("wrote {}", report.report_path.display());
    Ok(())
}

fn eval(args: EvalArgs) -> Result<()> {
    use pickmap::evaluation::tasks::{EvalConfig, EvalTask, run_eval};
    use pickmap::policy::PolicySpec;
    use pickmap::scene::object_set::Split;
    if let Some(out) = &args.out {
        check_out_dir(out)?;
    }
    let set = args.set.open()?;
    let spec = match (
        PolicySpec::parse(&args.model, std::path::Path::new("data"))?,
        &args.checkpoint,
    ) {
        (PolicySpec::Model { label, kind, .. }, Some(path)) => PolicySpec::Model {
            label,
            kind,
            checkpoint: path.clone(),
        },
        (other, Some(_)) => bail!("--checkpoint is for trained models, not {}", other.label()),
        (spec, None) => spec,
    };
    let default_out = match spec.checkpoint() {
        Some(path) => path.parent().map(PathBuf::from).unwrap_or_default(),
        None => PathBuf::from("out").join(spec.label()),
    };
    let build = |seed: u64| {
        spec.build(args.n_past_actions, seed)
            .map_err(|e| match &spec {
                PolicySpec::Model { kind, .. } => anyhow::Error::new(e).context(format!(
                    "loading the {} policy (train one with `pickmap train --model {}`)",
                    spec.label(),
                    kind.name()
                )),
                _ => anyhow::Error::new(e),
            })
    };
    // Fails here, before the simulator and the GPU start, on a missing or bad checkpoint.
    let mut policy = build(args.seed)?;
    let objects = match args.task {
        EvalTask::PickTraining => set.names_in(Split::Train)?,
        EvalTask::PickTesting => set.names_in(Split::Test)?,
        EvalTask::EmptyBin => set.names.clone(),
    };
    let config = EvalConfig {
        task: args.task,
        objects: objects.clone(),
        seed: args.seed,
        attempts_per_object: args.attempts_per_object,
        empty_bin_attempts: args.attempts,
        n_past_actions: args.n_past_actions,
        out_dir: args.out.clone().unwrap_or(default_out),
        checkpoint: spec.checkpoint().map(PathBuf::from),
        command_line: std::env::args().collect::<Vec<_>>().join(" "),
    };
    let mut sim = load_sim(&set, &objects)?;
    let mut renderer = Renderer::new(render_device()?);
    let print_attempt = &mut |a: &pickmap::evaluation::tasks::AttemptRecord,
                              _: &pickmap::sim::Sim| {
        println!("attempt {}", a.summary_line())
    };
    if let Some(Seeds(seeds)) = &args.seeds {
        let summary = pickmap::evaluation::seeds::run_empty_bin_seeds(
            &mut sim,
            &mut renderer,
            &mut |seed| build(seed).map_err(|e| format!("{e:#}")),
            &config,
            seeds,
            &mut |seed| println!("== empty_bin seed {seed}"),
            print_attempt,
        )?;
        println!("{}", summary.table());
        println!(
            "wrote {}",
            config
                .out_dir
                .join(pickmap::evaluation::seeds::SUMMARY_FILE)
                .display()
        );
        return Ok(());
    }
    let report = run_eval(
        &mut sim,
        &mut renderer,
        policy.as_mut(),
        &config,
        print_attempt,
    )?;
    println!("{}", report.summary());
    println!(
        "wrote {}",
        config
            .out_dir
            .join(args.task.vis_dir_name())
            .join("results.json")
            .display()
    );
    Ok(())
}

/// The PyTorch MiniUNet of `benches/mini_unet_torch.py`, stepped over a pipe.
struct TorchTwin {
    child: std::process::Child,
    stdin: std::process::ChildStdin,
    stdout: std::io::BufReader<std::process::ChildStdout>,
    version: String,
}

impl TorchTwin {
    fn start(python: &str) -> Result<Self> {
        use std::io::BufRead;
        let script = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("benches/mini_unet_torch.py");
        let mut child = std::process::Command::new(python)
            .arg(&script)
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::null())
            .spawn()
            .with_context(|| format!("starting {python} {}", script.display()))?;
        let stdin = child.stdin.take().context("twin stdin")?;
        let mut stdout = std::io::BufReader::new(child.stdout.take().context("twin stdout")?);
        let mut line = String::new();
        stdout.read_line(&mut line)?;
        let Some(version) = line.trim().strip_prefix("ready ") else {
            let _ = child.kill();
            bail!("{python} could not run the PyTorch twin (is torch installed?)");
        };
        let version = version.to_string();
        Ok(Self {
            child,
            stdin,
            stdout,
            version,
        })
    }

    /// Seconds the twin reports for one `train` or `infer` command.
    fn time(&mut self, command: &str) -> Result<f64> {
        use std::io::{BufRead, Write};
        writeln!(self.stdin, "{command}")?;
        self.stdin.flush()?;
        let mut line = String::new();
        self.stdout.read_line(&mut line)?;
        line.trim()
            .parse()
            .with_context(|| format!("the PyTorch twin answered {line:?} to {command}"))
    }
}

impl Drop for TorchTwin {
    fn drop(&mut self) {
        use std::io::Write;
        let _ = writeln!(self.stdin, "quit");
        let _ = self.child.wait();
    }
}

fn bench_train(steps: usize, stock: bool, python: &str, profile: bool) -> Result<()> {
    use candle_core::{Device, Tensor};
    use candle_nn::Optimizer;
    use pickmap::learning::model::loss::bce_with_logits;
    use pickmap::learning::model::mini_unet::MiniUNet;
    let device = Device::Cpu;
    let (model, varmap) = MiniUNet::new_seeded(0, &device)?;
    let mut opt = pickmap::learning::model::adam(varmap.all_vars(), 1e-3)?;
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
            .flat_map(|k| {
                pickmap::vision::gaussian::gaussian_map(
                    128,
                    128,
                    (20.0 + 10.0 * k as f64, 64.0),
                    1.0,
                )
            })
            .collect::<Vec<f32>>(),
        (8, 1, 128, 128),
        &device,
    )?;
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let mut twin = match TorchTwin::start(python) {
        Ok(t) => Some(t),
        Err(e) => {
            println!("PyTorch twin not run: {e:#}");
            None
        }
    };
    type Times = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);
    let mut run = |fast: bool, steps: usize, twin: &mut Option<TorchTwin>| -> Result<Times> {
        let (mut train, mut infer, mut im2col_infer) = (Vec::new(), Vec::new(), Vec::new());
        let (mut torch_train, mut torch_infer) = (Vec::new(), Vec::new());
        for _ in 0..steps.max(1) {
            let start = Instant::now();
            let out = if fast {
                model.forward_fast(&x)?
            } else {
                model.forward(&x)?
            };
            let loss = bce_with_logits(&out, &y)?;
            opt.backward_step(&loss)?;
            train.push(start.elapsed().as_secs_f64());
            if let Some(t) = twin.as_mut() {
                torch_train.push(t.time("train")?);
            }
            let start = Instant::now();
            let logits = if fast {
                model.forward_fast(&x)?
            } else {
                model.forward(&x)?
            };
            std::hint::black_box(
                candle_nn::ops::sigmoid(&logits)?
                    .sum_all()?
                    .to_scalar::<f32>()?,
            );
            infer.push(start.elapsed().as_secs_f64());
            if let Some(t) = twin.as_mut() {
                torch_infer.push(t.time("infer")?);
            }
            if fast {
                // Every 3x3 layer by im2col, interleaved: what Winograd saves.
                let start = Instant::now();
                let logits = model.forward_im2col(&x)?;
                std::hint::black_box(
                    candle_nn::ops::sigmoid(&logits)?
                        .sum_all()?
                        .to_scalar::<f32>()?,
                );
                im2col_infer.push(start.elapsed().as_secs_f64());
            }
        }
        Ok((train, infer, torch_train, torch_infer, im2col_infer))
    };
    // One warm-up step each (first-touch allocations, thread pools), not counted.
    run(true, 1, &mut twin)?;
    let (train, infer, torch_train, torch_infer, im2col_infer) = run(true, steps, &mut twin)?;
    let (train, infer) = (median(train), median(infer));
    println!(
        "fast ops:  batch-8 training step median {train:.3} s, 8-rotation inference median {infer:.3} s over {steps} steps"
    );
    println!(
        "           inference with im2col convolutions instead of Winograd: median {:.3} s",
        median(im2col_infer)
    );
    if let Some(t) = &twin {
        let (tt, ti) = (median(torch_train), median(torch_infer));
        println!(
            "PyTorch {} (interleaved): training step median {tt:.3} s, inference median {ti:.3} s; candle / PyTorch = {:.2}x training, {:.2}x inference",
            t.version,
            train / tt,
            infer / ti
        );
    }
    if stock {
        let (train_s, infer_s, _, _, _) = run(false, 1, &mut None)?;
        let (train_s, infer_s) = (median(train_s), median(infer_s));
        println!(
            "stock ops: batch-8 training step {train_s:.3} s, 8-rotation inference {infer_s:.3} s (1 step): {:.1}x / {:.1}x slower",
            train_s / train,
            infer_s / infer
        );
    }
    if profile {
        use pickmap::learning::model::op_profile;
        let print_table = |title: &str, total_s: f64| {
            let totals = op_profile::take();
            let mut rows: Vec<_> = totals.into_iter().collect();
            rows.sort_by(|a, b| b.1.seconds.total_cmp(&a.1.seconds));
            println!("\n{title}: {total_s:.3} s");
            println!(
                "{:<52} {:>5} {:>9} {:>6}",
                "op (input shape)", "calls", "ms", "share"
            );
            let mut custom = 0.0;
            for (label, t) in &rows {
                custom += t.seconds;
                println!(
                    "{label:<52} {:>5} {:>9.1} {:>5.1}%",
                    t.calls,
                    t.seconds * 1e3,
                    100.0 * t.seconds / total_s
                );
            }
            let rest = (total_s - custom).max(0.0);
            println!(
                "{:<52} {:>5} {:>9.1} {:>5.1}%",
                "other (candle's stock ops, autograd, Adam)",
                "",
                rest * 1e3,
                100.0 * rest / total_s
            );
        };
        op_profile::set_enabled(true);
        let start = Instant::now();
        let out = model.forward_fast(&x)?;
        let forward_s = start.elapsed().as_secs_f64();
        print_table("training forward", forward_s);
        let start = Instant::now();
        let loss = bce_with_logits(&out, &y)?;
        opt.backward_step(&loss)?;
        print_table(
            "training loss, backward and Adam step",
            start.elapsed().as_secs_f64(),
        );
        let start = Instant::now();
        let logits = model.forward_fast(&x)?;
        std::hint::black_box(
            candle_nn::ops::sigmoid(&logits)?
                .sum_all()?
                .to_scalar::<f32>()?,
        );
        print_table("8-rotation inference", start.elapsed().as_secs_f64());
        op_profile::set_enabled(false);
    }
    Ok(())
}

fn train(args: TrainArgs) -> Result<()> {
    use pickmap::learning::train::{TrainConfig, TrainEvent};
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("data").join(args.model.name()));
    check_out_dir(&out)?;
    let homework = TrainConfig::homework(args.model, args.labels.clone(), out.clone());
    let config = TrainConfig {
        epochs: args.epochs.unwrap_or(homework.epochs),
        augmentation: args.augmentation,
        seed: args.seed,
        learning_rate: args.learning_rate,
        init_checkpoint: args.init.clone(),
        ignore_failures: args.ignore_failures,
        input: args.input,
        ..homework
    };
    let (tx, rx) = std::sync::mpsc::channel();
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    {
        // Ctrl-C finishes the running epoch and stops; the best checkpoint so far stays.
        let stop = stop.clone();
        let _ = ctrlc::set_handler(move || {
            eprintln!("stopping after this epoch (the best checkpoint so far is kept)");
            stop.store(true, std::sync::atomic::Ordering::Relaxed);
        });
    }
    let worker = {
        let (config, stop) = (config.clone(), stop.clone());
        std::thread::spawn(move || pickmap::learning::train::train(&config, &tx, &stop))
    };
    let interactive = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let bar = if interactive {
        indicatif::ProgressBar::new(config.epochs as u64).with_style(
            indicatif::ProgressStyle::with_template(
                "{bar:30} epoch {pos}/{len} {msg} [{elapsed_precise} elapsed, ETA {eta_precise}]",
            )
            .expect("valid template"),
        )
    } else {
        indicatif::ProgressBar::hidden()
    };
    let say = |line: String| {
        if interactive {
            bar.println(line)
        } else {
            println!("{line}")
        }
    };
    for event in rx {
        match event {
            TrainEvent::Started {
                train,
                test,
                failures,
            } => say(format!(
                "training {} on {train} samples, testing on {test}{}, {} epochs",
                config.model.name(),
                match failures {
                    0 => String::new(),
                    n => format!(" ({n} of them failed grasps from failures.json)"),
                },
                config.epochs
            )),
            TrainEvent::Epoch {
                epoch,
                train_loss,
                test_loss,
                learning_rate,
                saved,
                elapsed_s,
            } => {
                bar.set_position(epoch as u64 + 1);
                bar.set_message(format!("test {test_loss:.5}"));
                say(format!(
                    "epoch {epoch:3}/{}: train {train_loss:.5} test {test_loss:.5} lr {learning_rate:.0e}{} ({elapsed_s:.0} s)",
                    config.epochs - 1,
                    if saved { " saved" } else { "" }
                ))
            }
            TrainEvent::Finished {
                best_epoch,
                best_test_loss,
            } => say(format!(
                "best checkpoint: epoch {best_epoch:?}, test loss {best_test_loss:.5}, in {}",
                out.display()
            )),
            TrainEvent::Stopped { epoch } => say(format!("stopped before epoch {epoch}")),
            TrainEvent::Preview(_) => {}
        }
    }
    bar.finish_and_clear();
    worker
        .join()
        .map_err(|_| anyhow::anyhow!("the training thread panicked"))??;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::user_message;

    #[test]
    fn user_message_names_each_cause_once_and_drops_backtraces() {
        let os = std::io::Error::new(std::io::ErrorKind::NotFound, "No such file (os error 2)");
        let quoted = anyhow::Error::new(pickmap::scene::SceneError::Io {
            path: "set".into(),
            source: os,
        });
        let text = user_message(&quoted);
        assert_eq!(text.matches("os error 2").count(), 1, "{text}");

        let candle = candle_core::Error::WithBacktrace {
            inner: Box::new(candle_core::Error::Msg("shape mismatch".into())),
            backtrace: Box::new(std::backtrace::Backtrace::force_capture()),
        };
        let text = user_message(&anyhow::Error::new(candle).context("loading the model"));
        assert_eq!(text, "loading the model: shape mismatch");
    }
}
