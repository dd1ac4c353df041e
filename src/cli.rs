//! The command line's arguments (clap): every subcommand and option with its help text and default.
//! `main.rs` parses them and hands each subcommand to the library.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use crate::evaluation::protocol;
use crate::evaluation::seeds::SeedList;
use crate::evaluation::tasks::EvalTask;
use crate::geometry::grasp::ImageGrasp;
use crate::learning::model::ModelKind;
use crate::learning::model::input::ModelInput;
use crate::learning::train::SplitPart;
use crate::render::RendererChoice;
use crate::scene::ObjectSet;
use crate::sim::params::{ParamsError, PhysicsParams};
use crate::util::parse::{at_least_one, non_negative_f32, pixel_size, positive_rate, window_size};

#[derive(Parser)]
#[command(
    name = "pickmap",
    version,
    about = "Learn robot grasps from a handful of human labels"
)]
pub struct Cli {
    /// Run without a window (CI and batch work).
    #[arg(long, global = true)]
    pub headless: bool,
    /// Who draws the camera images and views: a GPU adapter when there is one (auto), the GPU or
    /// an error (gpu), or the CPU rasteriser (cpu). Default: $PICKMAP_RENDERER, else auto.
    #[arg(long, global = true, value_enum)]
    pub renderer: Option<RendererChoice>,
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Subcommand)]
pub enum Command {
    /// Render the top-down camera observation (RGB, depth, mask) of objects standing in tote 1.
    Render(RenderArgs),
    /// Measure performance.
    #[command(subcommand)]
    Bench(BenchCommand),
    /// Print the GPU adapter, the asset folder and the objects of an object set.
    Info(ObjectSetArg),
    /// Print the physics recipe in effect (the shipped values with any --physics changes) as JSON.
    Physics(PhysicsArg),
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
    MakeObjects(MakeObjectsArgs),
    /// Train a model on a labels folder (the homework protocol).
    Train(TrainArgs),
    /// Run a homework evaluation (pick_training, pick_testing, empty_bin) with a trained model.
    Eval(EvalArgs),
    /// Oracle labels, training of both models and all evaluations in one go, with a Markdown report.
    Pipeline(PipelineArgs),
    /// The self-supervised recipe in one resumable run: oracle labels in cluttered bins, rounds of
    /// the network trying grasps itself (failures kept as negatives) and training on them, each
    /// round's model on validation bins, the best one kept.
    Improve(ImproveArgs),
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
        #[arg(long, value_enum, default_value_t = SplitPart::Test)]
        split: SplitPart,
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

#[derive(Args, Clone, Default)]
pub struct ObjectSetArg {
    /// Folder of objects in the homework layout (<DIR>/<Name>/model.urdf); default: the shipped set.
    #[arg(long = "object-set", alias = "object_set", value_name = "DIR")]
    pub object_set: Option<PathBuf>,
}

/// The asset folder the command line uses: `$PICKMAP_ASSETS`, else `./assets` when run from a
/// checkout, else the one the crate was built from.
pub fn assets_dir() -> PathBuf {
    if let Some(dir) = std::env::var_os("PICKMAP_ASSETS") {
        return PathBuf::from(dir);
    }
    let local = PathBuf::from("assets");
    if local.join("objects").is_dir() {
        return local;
    }
    crate::scene::object_set::built_in_assets_dir()
}

/// `--physics KEY=VALUE`, on every command that simulates.
#[derive(Args, Clone, Default)]
pub struct PhysicsArg {
    /// Change one physics parameter for this run, e.g. `--physics grip_force_n=80` (repeatable;
    /// `pickmap physics` prints every parameter with its shipped value).
    #[arg(long = "physics", value_name = "KEY=VALUE")]
    pub physics: Vec<String>,
}

impl PhysicsArg {
    /// The shipped recipe with these changes.
    pub fn params(&self) -> Result<PhysicsParams, ParamsError> {
        PhysicsParams::default().with_overrides(&self.physics)
    }
}

impl ObjectSetArg {
    /// The folder named, else the shipped set's.
    pub fn dir(&self) -> PathBuf {
        (self.object_set.clone()).unwrap_or_else(|| ObjectSet::shipped_dir(&assets_dir()))
    }
}

#[derive(Args)]
pub struct RenderArgs {
    /// Seed of the object placement.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Objects to place (default: every object of the set).
    #[arg(long, num_args = 1.., value_name = "NAME")]
    pub objects: Vec<String>,
    #[command(flatten)]
    pub set: ObjectSetArg,
    /// Output folder.
    #[arg(long, default_value = "out/render")]
    pub out: PathBuf,
    /// Also write view.png, a free view of the whole workcell with the robot at home, of this size.
    #[arg(long, value_name = "WxH", value_parser = pixel_size)]
    pub view: Option<(u32, u32)>,
}

#[derive(Args)]
pub struct CompareArgs {
    /// The run to compare against: a clutter.json, or the folder that holds one.
    pub a: PathBuf,
    /// The run compared with it.
    pub b: PathBuf,
    /// The policy to read from both (needed when a run holds several).
    #[arg(long)]
    pub policy: Option<String>,
    /// The policy to read from B, if it differs from --policy.
    #[arg(long)]
    pub policy_b: Option<String>,
}

impl CompareArgs {
    /// The comparison as markdown.
    pub fn run(&self) -> Result<String, crate::bench::compare::CompareError> {
        use crate::bench::compare::{Run, compare};
        let a = Run::load(&self.a, self.policy.as_deref())?;
        let b = Run::load(&self.b, self.policy_b.as_deref().or(self.policy.as_deref()))?;
        Ok(compare(&a, &b)?.markdown())
    }
}

#[derive(Subcommand)]
pub enum BenchCommand {
    /// Clutter benchmark: every policy empties the same seeded bins (all objects, place on
    /// success), on worker threads; objects left (mean, standard error, 95 % interval, worst), grasp
    /// success, declutter rate, lost, transport, and paired differences, in DIR/clutter.md and
    /// DIR/clutter.json.
    Clutter(ClutterArgs),
    /// Two finished clutter runs compared over the bins (seeds) both ran, e.g. one recipe against
    /// another: objects left paired bin by bin, objects lost with exact 95 % intervals and a test
    /// of equal rates, grasp success, transport (markdown on stdout).
    Compare(CompareArgs),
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
        #[arg(long, default_value_t = protocol::EMPTY_BIN_SEED)]
        seed: u64,
        #[command(flatten)]
        set: ObjectSetArg,
        #[command(flatten)]
        physics: PhysicsArg,
    },
    /// Median time of one 128x128 observation render + readback (RGB, depth, mask), and of a
    /// 640x480 free view.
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
pub struct ClutterArgs {
    /// oracle, random, affordance, affordance_improved, action_regression, or the path of a
    /// checkpoint (its kind read from the .json sidecar beside it). Repeat for several policies:
    /// every policy sees the same bins.
    #[arg(long = "policy", required = true, value_name = "P")]
    pub policies: Vec<String>,
    /// Bins, with seeds first-seed, first-seed + 1, ...
    #[arg(long, default_value_t = crate::bench::clutter::DEFAULT_BINS)]
    pub bins: usize,
    /// Seed of the first bin (evaluation bins start at 50000000, validation bins at 40000000).
    #[arg(long, default_value_t = crate::bench::clutter::EVALUATION_FIRST_SEED)]
    pub first_seed: u64,
    /// Instead of --bins and --first-seed: a seed list as in `eval --seeds` (`homework`, `A..=B`,
    /// commas).
    #[arg(long, conflicts_with_all = ["bins", "first_seed"])]
    pub seeds: Option<SeedList>,
    /// Attempt budget per bin.
    #[arg(long, default_value_t = protocol::EMPTY_BIN_ATTEMPTS, value_parser = at_least_one)]
    pub attempts: usize,
    /// Failure suppression of the learned policies: the last K attempts of the bin (0: off).
    #[arg(long = "n-past-actions", alias = "n_past_actions", default_value_t = 0)]
    pub n_past_actions: usize,
    /// Worker threads, each with its own simulator and renderer (default: the number of cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    #[command(flatten)]
    pub set: ObjectSetArg,
    #[command(flatten)]
    pub physics: PhysicsArg,
    /// Objects dropped into every bin (default: every object of the set).
    #[arg(long, num_args = 1.., value_name = "NAME")]
    pub objects: Vec<String>,
    /// Folder of the shipped models (<data>/<model>/best.safetensors).
    #[arg(long, default_value = "data")]
    pub data: PathBuf,
    /// Where clutter.md and clutter.json go.
    #[arg(long, default_value = "out/clutter")]
    pub out: PathBuf,
}

impl ClutterArgs {
    /// The bins' seeds: `--seeds`, else `--bins` from `--first-seed`.
    pub fn seed_list(&self) -> Result<Vec<u64>, crate::bench::clutter::ClutterError> {
        match &self.seeds {
            Some(SeedList(seeds)) => Ok(seeds.clone()),
            None => crate::bench::clutter::consecutive_seeds(self.first_seed, self.bins),
        }
    }
}

#[derive(Args)]
pub struct GraspArgs {
    /// Scene seed (objects are dropped into tote 1 as the homework does).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Objects to drop.
    #[arg(long, num_args = 1.., value_name = "NAME", default_value = "YcbHammer")]
    pub objects: Vec<String>,
    #[command(flatten)]
    pub set: ObjectSetArg,
    #[command(flatten)]
    pub physics: PhysicsArg,
    /// Image grasp `x,y,angle_deg` (OpenCV pixels, clockwise degrees); default: the oracle's best on object 1.
    #[arg(long, value_name = "X,Y,ANGLE", allow_hyphen_values = true)]
    pub at: Option<ImageGrasp>,
    /// Also place the held object into tote 2 on success.
    #[arg(long)]
    pub place: bool,
    /// Write before.png / after.png (camera) and view.png (free view) here.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(Args)]
pub struct LabelArgs {
    /// Objects to label (default: the set's training split).
    #[arg(long, num_args = 1.., value_name = "NAME")]
    pub objects: Vec<String>,
    #[command(flatten)]
    pub set: ObjectSetArg,
    #[command(flatten)]
    pub physics: PhysicsArg,
    /// Labels per object.
    #[arg(long, default_value_t = protocol::LABELS_PER_OBJECT, value_parser = at_least_one)]
    pub per_object: usize,
    /// Output folder (labels.json and <Name>_<i>_rgb.png).
    #[arg(long, default_value = "data/labels")]
    pub out: PathBuf,
    /// Oracle candidates tried on one scene before it is skipped.
    #[arg(long, default_value_t = protocol::LABEL_MAX_TRIES, value_parser = at_least_one)]
    pub max_tries: usize,
}

#[derive(Args)]
pub struct CollectArgs {
    /// Objects in every bin (default: the set's training split, so the test objects stay unseen).
    #[arg(long, num_args = 1.., value_name = "NAME")]
    pub objects: Vec<String>,
    #[command(flatten)]
    pub set: ObjectSetArg,
    #[command(flatten)]
    pub physics: PhysicsArg,
    /// Bins to empty; scene k has seed first-seed + k.
    #[arg(long, default_value_t = 60, value_parser = at_least_one)]
    pub scenes: usize,
    /// Seed of the first bin (away from the labeling and evaluation seeds).
    #[arg(long, default_value_t = 30_000_000)]
    pub first_seed: u64,
    /// Oracle attempts per bin.
    #[arg(long, default_value_t = 10, value_parser = at_least_one)]
    pub attempts: usize,
    /// Labels copied into the output first.
    #[arg(long, default_value = "data/labels")]
    pub base: PathBuf,
    /// Start from no labels (only the bins' own).
    #[arg(long, conflicts_with = "base")]
    pub no_base: bool,
    /// Output folder (must not hold a labels.json yet).
    #[arg(long, default_value = "data/labels_clutter")]
    pub out: PathBuf,
    /// Self-supervised: an affordance checkpoint chooses the grasps instead of the oracle, and every
    /// grasp that lifts an object becomes a label.
    #[arg(long, value_name = "CHECKPOINT")]
    pub policy: Option<PathBuf>,
    /// Failure suppression for --policy: the last K attempts in the bin (alias --n_past_actions).
    #[arg(long, alias = "n_past_actions", default_value_t = 5)]
    pub n_past_actions: usize,
    /// Exploration for --policy: draw each grasp from the heat maps raised to 1/T (0: the argmax).
    #[arg(long, value_name = "T", default_value_t = 0.0, value_parser = non_negative_f32)]
    pub explore: f32,
    /// Domain randomisation: add K procedural objects (the set's Proc* objects, from
    /// `make-objects`) to every bin, drawn with the bin's seed.
    #[arg(long, default_value_t = 0)]
    pub extras_per_scene: usize,
}

impl CollectArgs {
    /// The collection these options describe, over `objects` and the procedural `extra_objects`.
    pub fn config(
        &self,
        objects: Vec<String>,
        extra_objects: Vec<String>,
    ) -> crate::labeling::collect::CollectConfig {
        crate::labeling::collect::CollectConfig {
            objects,
            extra_objects,
            extras_per_scene: self.extras_per_scene,
            scenes: self.scenes,
            first_seed: self.first_seed,
            attempts_per_scene: self.attempts,
            base_dir: (!self.no_base).then(|| self.base.clone()),
            out_dir: self.out.clone(),
        }
    }
}

#[derive(Args)]
pub struct MakeObjectsArgs {
    /// Output folder (a fresh one).
    #[arg(long)]
    pub out: PathBuf,
    /// Procedural objects to write.
    #[arg(long, default_value_t = 40)]
    pub count: usize,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Procedural objects too wide for the jaw every way (boxes and cans of 0.088 m and up, as the
    /// homework's master chef and potted meat cans), written after the `--count` others.
    #[arg(long, default_value_t = 0)]
    pub unfit: usize,
    /// Write every object as meshes, as the homework's YCB files are: a visual OBJ with its
    /// colours, a collision OBJ of one convex part per shape, `<robot name="model.urdf">`
    /// (with `--count 0`: the shipped objects as a mesh set).
    #[arg(long)]
    pub meshes: bool,
    #[command(flatten)]
    pub set: ObjectSetArg,
}

#[derive(Args)]
pub struct TrainArgs {
    /// Which network: the MiniUNet affordance map or the action-regression baseline.
    #[arg(long, value_enum, default_value_t = ModelKind::Affordance)]
    pub model: ModelKind,
    /// Augment the training split (affine with keypoints, p = 0.7).
    #[arg(long)]
    pub augmentation: bool,
    /// Epochs (default: the homework's, 101 for affordance and 201 for action_regression).
    #[arg(long, value_parser = at_least_one)]
    pub epochs: Option<usize>,
    #[arg(long, default_value = "data/labels")]
    pub labels: PathBuf,
    /// Output folder (default: data/<model>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Adam's learning rate (the homework's is 1e-3).
    #[arg(long = "learning-rate", alias = "lr", default_value_t = 1e-3, value_parser = positive_rate)]
    pub learning_rate: f64,
    /// Start from this checkpoint (same model kind) instead of a fresh seeded network.
    #[arg(long, value_name = "CHECKPOINT")]
    pub init: Option<PathBuf>,
    /// Train on the labels only, leaving the folder's failures.json (failed grasps) out.
    #[arg(long)]
    pub ignore_failures: bool,
    /// What the affordance network sees: RGB (the homework) or RGB plus the height above the tote
    /// floor (every label needs its _height.png, which label and collect write).
    #[arg(long, value_enum, default_value_t = ModelInput::Rgb)]
    pub input: ModelInput,
    /// The affordance network with an extra level (a third pooling), so each pixel sees 46 px across
    /// instead of 22: the whole open jaw and what its fingers come down on.
    #[arg(long)]
    pub deep: bool,
    /// Loss weight of the pixels on other objects than the grasped one in a label's example (1: the
    /// homework's; needs `--input rgb_height` to find the objects).
    #[arg(long, default_value_t = 1.0)]
    pub other_objects_weight: f32,
}

impl TrainArgs {
    /// The homework's training protocol for `--model`, with these options.
    pub fn config(&self) -> crate::learning::train::TrainConfig {
        let out =
            (self.out.clone()).unwrap_or_else(|| PathBuf::from("data").join(self.model.name()));
        let homework =
            crate::learning::train::TrainConfig::homework(self.model, self.labels.clone(), out);
        crate::learning::train::TrainConfig {
            epochs: self.epochs.unwrap_or(homework.epochs),
            augmentation: self.augmentation,
            seed: self.seed,
            learning_rate: self.learning_rate,
            init_checkpoint: self.init.clone(),
            ignore_failures: self.ignore_failures,
            input: self.input,
            deep: self.deep,
            other_objects_weight: self.other_objects_weight,
            ..homework
        }
    }
}

#[derive(Args)]
pub struct EvalArgs {
    /// oracle, random (the baseline), affordance, action_regression, affordance_improved, or the path
    /// of a checkpoint whose .json sidecar names its kind.
    #[arg(long, default_value = "affordance")]
    pub model: String,
    #[arg(long, value_enum, default_value_t = EvalTask::EmptyBin)]
    pub task: EvalTask,
    /// empty_bin's scene seed (pick tasks use the homework seeds n*100 + i + 10000); also seeds the
    /// random baseline.
    #[arg(long, default_value_t = protocol::EMPTY_BIN_SEED)]
    pub seed: u64,
    /// empty_bin over several bins: `homework` (10000000,1,2,3,4, the seeds the target is stated
    /// on), seeds separated by commas, or ranges `A..=B`. Each bin goes to
    /// <out>/empty_bin_seed<S>/, the mean and worst to <out>/empty_bin_seeds.json.
    #[arg(long, conflicts_with = "seed")]
    pub seeds: Option<SeedList>,
    /// Failure suppression: suppress the last K attempts in the affordance maps (0: off).
    #[arg(long = "n-past-actions", alias = "n_past_actions", default_value_t = 0)]
    pub n_past_actions: usize,
    /// Checkpoint (default: data/<model>/best.safetensors).
    #[arg(long)]
    pub checkpoint: Option<PathBuf>,
    /// Where eval_<task>_vis/ goes (default: the checkpoint's folder).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Attempts per object in the pick tasks.
    #[arg(long, default_value_t = protocol::PICK_ATTEMPTS_PER_OBJECT, value_parser = at_least_one)]
    pub attempts_per_object: usize,
    /// Attempts in empty_bin.
    #[arg(long, default_value_t = protocol::EMPTY_BIN_ATTEMPTS, value_parser = at_least_one)]
    pub attempts: usize,
    #[command(flatten)]
    pub set: ObjectSetArg,
    #[command(flatten)]
    pub physics: PhysicsArg,
}

#[derive(Args)]
pub struct PipelineArgs {
    /// The CI-sized run: 16 affordance and 2 action-regression epochs, pick_testing once per object, one empty_bin seed of 5 attempts.
    #[arg(long)]
    pub quick: bool,
    /// Where labels, models, evaluations and report.md go.
    #[arg(long, default_value = "out/pipeline")]
    pub out: PathBuf,
    /// Training and baseline seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    #[command(flatten)]
    pub set: ObjectSetArg,
    #[command(flatten)]
    pub physics: PhysicsArg,
}

#[derive(Args)]
pub struct ImproveArgs {
    /// Where every round's labels, model and validation bins go, `improve.md` and the chosen
    /// `best.safetensors`; rerun with the same folder and options to resume.
    #[arg(long, default_value = "out/improve")]
    pub out: PathBuf,
    /// Training seed (0 to 89); it also shifts the collection bins.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// What the network sees (RGB plus the height above the tote floor, or RGB only).
    #[arg(long, value_enum, default_value_t = ModelInput::RgbHeight)]
    pub input: ModelInput,
    /// The affordance network with an extra level (a third pooling), so each pixel sees 46 px across
    /// instead of 22: the whole open jaw and what its fingers come down on.
    #[arg(long)]
    pub deep: bool,
    /// Loss weight of the pixels on other objects than the grasped one in a label's example (1: the
    /// homework's, every other object taught as not graspable).
    #[arg(long, default_value_t = 1.0)]
    pub other_objects_weight: f32,
    /// Self-supervised rounds after the oracle's round 0.
    #[arg(long, default_value_t = 2)]
    pub rounds: usize,
    /// Bins the oracle empties for round 0.
    #[arg(long, default_value_t = 25)]
    pub oracle_bins: usize,
    /// Bins the network empties in each later round.
    #[arg(long, default_value_t = 40)]
    pub bins_per_round: usize,
    /// Attempts per collection bin.
    #[arg(long, default_value_t = 15)]
    pub attempts: usize,
    /// Procedural objects added to every collection bin beside the five training objects.
    #[arg(long, default_value_t = 10)]
    pub extras_per_scene: usize,
    /// Procedural objects too wide for the jaw every way, beside the 40 that fit, in the set the
    /// extras are drawn from (so the network sees in training what it cannot lift).
    #[arg(long, default_value_t = 0)]
    pub unfit_objects: usize,
    /// Epochs of round 0, from scratch.
    #[arg(long, default_value_t = 16)]
    pub first_epochs: usize,
    /// Epochs of each later round, from the previous round's weights on all data so far.
    #[arg(long, default_value_t = 4)]
    pub round_epochs: usize,
    /// Adam's starting learning rate in the later rounds (round 0 uses the homework's 1e-3).
    #[arg(long, value_name = "LR", default_value_t = 3e-4, value_parser = positive_rate)]
    pub round_learning_rate: f64,
    /// Exploration temperature of the network's own trials (0: its argmax).
    #[arg(long, value_name = "T", default_value_t = 0.1, value_parser = non_negative_f32)]
    pub explore: f32,
    /// Validation bins (from seed 40000000) each round's model empties (10 ranked two seeds' models
    /// the other way round from the 30 evaluation bins).
    #[arg(long, default_value_t = 30)]
    pub validation_bins: usize,
    /// Worker threads of the validation bins (default: one per core).
    #[arg(long)]
    pub jobs: Option<usize>,
    #[command(flatten)]
    pub set: ObjectSetArg,
    #[command(flatten)]
    pub physics: PhysicsArg,
}

/// `--jobs` if given, else one worker per core.
pub fn jobs_or_cores(jobs: Option<usize>) -> usize {
    jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

impl ImproveArgs {
    /// The run these options describe, with the physics recipe `physics`.
    pub fn config(&self, physics: crate::sim::PhysicsParams) -> crate::improve::ImproveConfig {
        crate::improve::ImproveConfig {
            out_dir: self.out.clone(),
            seed: self.seed,
            input: self.input,
            deep: self.deep,
            other_objects_weight: self.other_objects_weight,
            rounds: self.rounds,
            oracle_bins: self.oracle_bins,
            bins_per_round: self.bins_per_round,
            attempts_per_bin: self.attempts,
            procedural_objects: 40,
            unfit_objects: self.unfit_objects,
            extras_per_scene: self.extras_per_scene,
            first_epochs: self.first_epochs,
            round_epochs: self.round_epochs,
            round_learning_rate: self.round_learning_rate,
            temperature: self.explore,
            n_past_actions: 5,
            validation_bins: self.validation_bins,
            jobs: jobs_or_cores(self.jobs),
            physics,
        }
    }
}

#[derive(Args, Default)]
pub struct GuiArgs {
    /// The panel to open.
    #[arg(long, value_enum, default_value_t = Tab::Label)]
    pub mode: Tab,
    /// Labels folder (homework format).
    #[arg(long, default_value = "data/labels")]
    pub labels: PathBuf,
    /// Folder of the trained models (data/<model>/best.safetensors).
    #[arg(long, default_value = "data")]
    pub data: PathBuf,
    #[command(flatten)]
    pub set: ObjectSetArg,
    #[command(flatten)]
    pub physics: PhysicsArg,
    /// Save a PNG screenshot of the window after --frames frames and close (CI).
    #[arg(long)]
    pub screenshot: Option<PathBuf>,
    #[arg(long, default_value_t = 30)]
    pub frames: u32,
    /// Write the UI thread's frame times (ms) to this file on close.
    #[arg(long)]
    pub frame_times: Option<PathBuf>,
    /// Start training at once (train mode), e.g. to measure the frame time while it runs.
    #[arg(long)]
    pub start_training: bool,
    /// Start the evaluation at once (eval mode, with the panel's defaults).
    #[arg(long)]
    pub start_eval: bool,
    /// Predict on the first label scene at once (label mode: heat maps and their overlay).
    #[arg(long)]
    pub predict: bool,
    /// Let the robot try the oracle's best grasp on the first label scene at once (label mode: to
    /// watch, or to time, the animation; a success saves the label like any other).
    #[arg(long)]
    pub oracle_grasp: bool,
    /// The window's size in points, WIDTHxHEIGHT (default: the size it had when last closed, else
    /// 1280x800).
    #[arg(long, value_parser = window_size)]
    pub window_size: Option<[f32; 2]>,
}

/// Which panel of the desktop app is shown (`gui --mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
#[value(rename_all = "snake_case")]
pub enum Tab {
    #[default]
    Label,
    Train,
    Eval,
    Dataset,
}

impl Tab {
    /// The name its panel's messages carry in the log.
    pub fn source(self) -> &'static str {
        match self {
            Self::Label => "label",
            Self::Train => "train",
            Self::Eval => "eval",
            Self::Dataset => "dataset",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_command_line_is_consistent() {
        // clap's own checks: no clashing names, defaults that parse, valid conflicts.
        <Cli as clap::CommandFactory>::command().debug_assert();
    }

    #[test]
    fn choices_parse_by_their_homework_names() {
        let cli = Cli::try_parse_from([
            "pickmap",
            "eval",
            "--task",
            "pick_testing",
            "--seeds",
            "homework",
        ])
        .unwrap();
        let Some(Command::Eval(args)) = cli.command else {
            panic!("not eval")
        };
        assert_eq!(args.task, EvalTask::PickTesting);
        assert_eq!(args.seeds.unwrap().0, protocol::HOMEWORK_EMPTY_BIN_SEEDS);
        let cli =
            Cli::try_parse_from(["pickmap", "train", "--model", "action-regression"]).unwrap();
        let Some(Command::Train(args)) = cli.command else {
            panic!("not train")
        };
        assert_eq!(args.model, ModelKind::ActionRegression);
        assert!(Cli::try_parse_from(["pickmap", "eval", "--task", "pick"]).is_err());
    }
}
