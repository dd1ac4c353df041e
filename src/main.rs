//! The `pickmap` binary: parses the command line (`pickmap::cli`) and hands each subcommand to the
//! library, adding context to its errors and printing its reports.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::Parser;

use pickmap::bench::clutter::{ClutterConfig, report, run_clutter_on_set};
use pickmap::cli::*;
use pickmap::evaluation::seeds::{self, SeedList};
use pickmap::evaluation::tasks::{EvalConfig, run_eval};
use pickmap::evaluation::{pipeline, try_grasp};
use pickmap::labeling::{collect, oracle_labels};
use pickmap::learning::train::{PeakReport, checkpoint_peaks};
use pickmap::policy::PolicySpec;
use pickmap::render::{RenderDevice, Renderer, RendererChoice};
use pickmap::scene::{ObjectSet, procedural};
use pickmap::sim::{PhysicsParams, Sim};
use pickmap::util::messages::one_line;
use pickmap::util::progress::Progress;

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
        eprintln!("error: {}", one_line(e.as_ref()));
        std::process::exit(1);
    }
}

/// An output folder that exists as a file cannot be written into: say so before anything runs.
fn check_out_dir(out: &Path) -> Result<()> {
    if out.exists() && !out.is_dir() {
        bail!(
            "the output folder {} exists and is a file, not a folder; name a folder",
            out.display()
        );
    }
    Ok(())
}

fn open_set(arg: &ObjectSetArg) -> Result<ObjectSet> {
    let dir = arg.dir();
    ObjectSet::open(&dir).with_context(|| format!("opening the object set {}", dir.display()))
}

/// The shipped physics recipe with the `--physics` changes.
fn physics(arg: &PhysicsArg) -> Result<PhysicsParams> {
    arg.params().context("reading --physics")
}

/// The whole command line, for the reports that record how they were made.
fn command_line() -> String {
    std::env::args().collect::<Vec<_>>().join(" ")
}

fn run(cli: Cli) -> Result<()> {
    // The command line's renderer, else $PICKMAP_RENDERER, else auto.
    let choice = match cli.renderer {
        Some(choice) => choice,
        None => RendererChoice::from_env()?,
    };
    let device = || -> Result<RenderDevice> { Ok(RenderDevice::choose(choice)?) };
    let assets = assets_dir();
    let label_gui = |labels: PathBuf, set: ObjectSetArg, physics: PhysicsArg| GuiArgs {
        labels,
        data: PathBuf::from("data"),
        set,
        physics,
        frames: 30,
        ..Default::default()
    };
    match cli.command {
        Some(Command::Render(a)) => {
            let set = open_set(&a.set)?;
            let names = set.resolve(&a.objects)?;
            let written = pickmap::render::scene_images::write_scene_images(
                device()?,
                &assets,
                &set,
                &names,
                a.seed,
                &a.out,
                a.view,
            )?;
            println!("{written}");
        }
        Some(Command::Bench(BenchCommand::Render {
            iterations,
            seed,
            set,
        })) => {
            let set = open_set(&set)?;
            let timings =
                pickmap::bench::render::time_rendering(device()?, &assets, &set, iterations, seed)?;
            println!("{timings}");
        }
        Some(Command::Bench(BenchCommand::Sim {
            attempts,
            seed,
            set,
            physics: changes,
        })) => {
            let set = open_set(&set)?;
            println!(
                "{}",
                pickmap::bench::sim::time_physics(
                    device()?,
                    &assets,
                    &set,
                    attempts,
                    seed,
                    physics(&changes)?,
                )?
            );
        }
        Some(Command::Bench(BenchCommand::Train {
            steps,
            stock,
            python,
            profile,
        })) => {
            let config =
                pickmap::bench::train::TrainBenchConfig::new(steps, stock, python, profile);
            println!("{}", pickmap::bench::train::time_training(&config)?);
        }
        Some(Command::Bench(BenchCommand::Clutter(a))) => bench_clutter(a, &device, &assets)?,
        Some(Command::Bench(BenchCommand::Compare(c))) => println!("{}", c.run()?),
        Some(Command::Info(set)) => {
            println!("assets: {}", assets.display());
            println!("{}", open_set(&set)?.describe()?);
            let device = device()?;
            let software = device.is_software().then_some(" [software]");
            println!("renderer: {}{}", device.describe(), software.unwrap_or(""));
        }
        Some(Command::Grasp(a)) => {
            let set = open_set(&a.set)?;
            let objects = set.resolve(&a.objects)?;
            let mut sim = Sim::for_objects(&assets, &set, &objects, physics(&a.physics)?)?;
            let mut renderer = Renderer::new(device()?);
            let config = try_grasp::TryGraspConfig {
                seed: a.seed,
                objects,
                at: a.at,
                place: a.place,
                out: a.out,
            };
            println!(
                "{}",
                try_grasp::try_grasp(&mut sim, &mut renderer, &config)?
            );
        }
        Some(Command::Physics(a)) => {
            println!("{}", serde_json::to_string_pretty(&physics(&a)?)?)
        }
        Some(Command::Label(a)) if !cli.headless => {
            return gui(label_gui(a.out, a.set, a.physics), choice);
        }
        Some(Command::Label(a)) => label(a, device()?, &assets)?,
        Some(Command::Collect(a)) => collect(a, device()?, &assets)?,
        Some(Command::MakeObjects(a)) => {
            let shipped = open_set(&a.set)?;
            let counts = procedural::ProceduralCounts {
                fitting: a.count,
                unfit: a.unfit,
            };
            let names = procedural::write_object_set(&shipped, &a.out, counts, a.seed, a.meshes)
                .with_context(|| format!("writing the object set {}", a.out.display()))?;
            let summary = procedural::summary(&shipped, &names, a.meshes, &a.out);
            println!("{summary}");
        }
        Some(Command::Train(a)) => train(a)?,
        Some(Command::Eval(a)) => eval(a, device()?, &assets)?,
        Some(Command::Improve(a)) => improve(a, device()?, &assets)?,
        Some(Command::Pipeline(a)) => {
            check_out_dir(&a.out)?;
            let set = open_set(&a.set)?;
            let mut renderer = Renderer::new(device()?);
            let start = Instant::now();
            let config = pipeline::PipelineConfig {
                out_dir: a.out,
                quick: a.quick,
                seed: a.seed,
                physics: physics(&a.physics)?,
            };
            let report = pipeline::run_pipeline(&assets, &set, &mut renderer, &config, |line| {
                println!("[{:6.0} s] {line}", start.elapsed().as_secs_f64())
            })?;
            println!("wrote {}", report.report_path.display());
        }
        Some(Command::Gui(a)) => {
            return gui(a, choice);
        }
        Some(Command::CheckPeaks {
            checkpoint,
            labels,
            split,
        }) => {
            let checks = checkpoint_peaks(&checkpoint, &labels, split)?;
            println!(
                "{}",
                PeakReport {
                    checks: &checks,
                    part: split
                }
            );
        }
        Some(Command::ImportTorch { file, out }) => {
            let (target, tensors) =
                pickmap::learning::model::checkpoint::import_torch_into(&file, &out)?;
            println!(
                "imported {tensors} tensors from {} into {}",
                file.display(),
                target.display()
            );
        }
        None if cli.headless => bail!("nothing to do: name a subcommand (see `pickmap --help`)"),
        None => {
            return gui(
                label_gui("data/labels".into(), Default::default(), Default::default()),
                choice,
            );
        }
    }
    Ok(())
}

fn bench_clutter(
    a: ClutterArgs,
    device: &dyn Fn() -> Result<RenderDevice>,
    assets: &Path,
) -> Result<()> {
    check_out_dir(&a.out)?;
    let set = open_set(&a.set)?;
    let objects = set.resolve(&a.objects)?;
    let policies = (a.policies.iter())
        .map(|p| PolicySpec::parse(p, &a.data))
        .collect::<Result<Vec<_>, _>>()?;
    let jobs = jobs_or_cores(a.jobs);
    let config = ClutterConfig {
        policies,
        seeds: a.seed_list()?,
        attempts: a.attempts,
        n_past_actions: a.n_past_actions,
        jobs,
        objects,
        object_set: set.dir.clone(),
        out_dir: a.out.clone(),
        command_line: command_line(),
        physics: physics(&a.physics)?,
    };
    // Everything that can be wrong is said before the first bin (and before the GPU starts).
    config.validate()?;
    let device = device()?;
    let total = config.policies.len() * config.seeds.len();
    let progress = Progress::new(
        total as u64,
        "{bar:30} {pos}/{len} bins {msg} [{elapsed_precise} elapsed, ETA {eta_precise}]",
    );
    println!(
        "{} policies x {} bins ({} objects, at most {} attempts) on {} worker(s), {}",
        config.policies.len(),
        config.seeds.len(),
        config.objects.len(),
        config.attempts,
        config.jobs.min(total),
        device.describe()
    );
    let report = run_clutter_on_set(&config, &device, assets, &set, &|done| {
        progress.set_position(done.done as u64);
        progress.say(&done.to_string());
    })
    .with_context(|| format!("running the clutter benchmark into {}", a.out.display()))?;
    progress.finish();
    println!("{}", report.terminal_summary());
    println!(
        "wall time {:.1} s; wrote {} and {}",
        report.wall_s,
        a.out.join(report::MARKDOWN_FILE).display(),
        a.out.join(report::JSON_FILE).display()
    );
    Ok(())
}

fn collect(a: CollectArgs, device: RenderDevice, assets: &Path) -> Result<()> {
    check_out_dir(&a.out)?;
    let set = open_set(&a.set)?;
    let (objects, extra_objects) = collect::collect_objects(&set, &a.objects, a.extras_per_scene)?;
    let all: Vec<String> = objects.iter().chain(&extra_objects).cloned().collect();
    let mut sim = Sim::for_objects(assets, &set, &all, physics(&a.physics)?)?;
    let mut renderer = Renderer::new(device);
    let config = a.config(objects, extra_objects);
    let mut policy = collect::collect_policy(a.policy.as_deref(), a.n_past_actions, a.explore)
        .with_context(|| format!("loading the --policy checkpoint {:?}", a.policy))?;
    let start = Instant::now();
    let report = collect::collect_labels(&mut sim, &mut renderer, &config, policy.as_mut(), |p| {
        if p.attempt == 0 {
            println!("bin {} (seed {})", p.scene + 1, p.seed);
        }
    })
    .with_context(|| format!("collecting clutter labels into {}", a.out.display()))?;
    println!("\n{report}\n({:.1} s)", start.elapsed().as_secs_f64());
    let path = a.out.join("collect_report.json");
    pickmap::util::fs::write_atomic(&path, serde_json::to_string_pretty(&report)?.as_bytes())?;
    println!("wrote {}", path.display());
    Ok(())
}

fn label(a: LabelArgs, device: RenderDevice, assets: &Path) -> Result<()> {
    check_out_dir(&a.out)?;
    let set = open_set(&a.set)?;
    let objects = set.resolve_or_training(&a.objects)?;
    let mut sim = Sim::for_objects(assets, &set, &objects, physics(&a.physics)?)?;
    let mut renderer = Renderer::new(device);
    let config = oracle_labels::LabelingConfig {
        objects: objects.clone(),
        per_object: a.per_object,
        out_dir: a.out.clone(),
        max_tries: a.max_tries,
        max_skips: pickmap::evaluation::protocol::LABEL_MAX_SKIPS,
    };
    let start = Instant::now();
    let stats = oracle_labels::label_with_oracle(&mut sim, &mut renderer, &config, |r| {
        let n = objects.iter().position(|o| o == &r.object).unwrap_or(0) + 1;
        let (i, of) = (r.label_index + 1, objects.len());
        println!(
            "{} {i}/{} - object {n} of {of}: {r}",
            r.object, a.per_object
        );
    })?;
    let table = oracle_labels::LabelingTable {
        stats: &stats,
        per_object: a.per_object,
    };
    println!("\n{table}; {:.1} s wall", start.elapsed().as_secs_f64());
    let summary = a.out.join("labeling_stats.json");
    pickmap::util::fs::write_atomic(&summary, serde_json::to_string_pretty(&stats)?.as_bytes())?;
    Ok(())
}

fn eval(a: EvalArgs, device: RenderDevice, assets: &Path) -> Result<()> {
    if let Some(out) = &a.out {
        check_out_dir(out)?;
    }
    let set = open_set(&a.set)?;
    let mut spec = PolicySpec::parse(&a.model, Path::new("data"))?;
    if let Some(path) = &a.checkpoint {
        spec = spec.with_checkpoint(path.clone())?;
    }
    let build = |seed: u64| spec.build(a.n_past_actions, seed);
    // Fails here, before the simulator and the GPU start, on a missing or bad checkpoint.
    let mut policy = build(a.seed)?;
    let objects = a.task.objects(&set)?;
    let config = EvalConfig {
        task: a.task,
        objects: objects.clone(),
        seed: a.seed,
        attempts_per_object: a.attempts_per_object,
        empty_bin_attempts: a.attempts,
        n_past_actions: a.n_past_actions,
        out_dir: a.out.clone().unwrap_or_else(|| spec.default_out_dir()),
        checkpoint: spec.checkpoint().map(PathBuf::from),
        command_line: command_line(),
    };
    let mut sim = Sim::for_objects(assets, &set, &objects, physics(&a.physics)?)?;
    let mut renderer = Renderer::new(device);
    let print_attempt = &mut |r: &pickmap::evaluation::tasks::AttemptRecord, _: &Sim| {
        println!("attempt {}", r.summary_line())
    };
    if let Some(SeedList(bins)) = &a.seeds {
        let summary = seeds::run_empty_bin_seeds(
            &mut sim,
            &mut renderer,
            &mut |seed| build(seed),
            &config,
            bins,
            &mut |seed| println!("== empty_bin seed {seed}"),
            print_attempt,
        )?;
        println!("{}", summary.table());
        println!(
            "wrote {}",
            config.out_dir.join(seeds::SUMMARY_FILE).display()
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
    let results = config
        .out_dir
        .join(a.task.vis_dir_name())
        .join("results.json");
    println!("wrote {}", results.display());
    Ok(())
}

fn train(a: TrainArgs) -> Result<()> {
    let config = a.config();
    check_out_dir(&config.out_dir)?;
    let (tx, rx) = std::sync::mpsc::channel();
    let stop = stop_on_ctrl_c("stopping after this epoch (the best checkpoint so far is kept)");
    let worker = {
        let (config, stop) = (config.clone(), stop.clone());
        std::thread::spawn(move || pickmap::learning::train::train(&config, &tx, &stop))
    };
    let progress = Progress::new(
        config.epochs as u64,
        "{bar:30} epoch {pos}/{len} {msg} [{elapsed_precise} elapsed, ETA {eta_precise}]",
    );
    for event in rx {
        if let pickmap::learning::train::TrainEvent::Epoch {
            epoch, test_loss, ..
        } = &event
        {
            progress.set_position(*epoch as u64 + 1);
            progress.set_message(format!("test {test_loss:.5}"));
        }
        if let Some(line) = event.log_line(&config) {
            progress.say(&line);
        }
    }
    progress.finish();
    worker
        .join()
        .map_err(|_| anyhow::anyhow!("the training thread panicked"))??;
    Ok(())
}

/// A flag Ctrl-C raises (after printing `message`), for work that stops cleanly between steps.
fn stop_on_ctrl_c(message: &'static str) -> Arc<AtomicBool> {
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    let _ = ctrlc::set_handler(move || {
        eprintln!("{message}");
        flag.store(true, Ordering::Relaxed);
    });
    stop
}

fn improve(a: ImproveArgs, device: RenderDevice, assets: &Path) -> Result<()> {
    let config = a.config(physics(&a.physics)?);
    let shipped = open_set(&a.set)?;
    let stop = stop_on_ctrl_c("stopping after this epoch (rerun the same command to resume)");
    let start = Instant::now();
    let say = |line: &str| println!("[{:6.0} s] {line}", start.elapsed().as_secs_f64());
    let report = pickmap::improve::run_improve(&config, assets, &shipped, &device, &say, &stop)
        .with_context(|| format!("running the recipe in {}", config.out_dir.display()))?;
    println!("\n{}", std::fs::read_to_string(&report.report_path)?);
    Ok(())
}

#[cfg(not(feature = "gui"))]
fn gui(_: GuiArgs, _: RendererChoice) -> Result<()> {
    bail!(
        "this pickmap was built without the desktop app (cargo feature `gui`): rebuild with the \
         default features, or run a subcommand with --headless"
    )
}

#[cfg(feature = "gui")]
fn gui(a: GuiArgs, choice: RendererChoice) -> Result<()> {
    use pickmap::gui::AppOptions;
    // A scripted run (screenshot or frame times) neither reads nor changes the remembered layout.
    let scripted = a.screenshot.is_some() || a.frame_times.is_some();
    pickmap::gui::run(AppOptions {
        object_set: a.set.object_set,
        screenshot: a.screenshot,
        screenshot_after_frames: a.frames,
        frame_times: a.frame_times,
        start_training: a.start_training,
        start_eval: a.start_eval,
        predict_on_start: a.predict,
        oracle_grasp_on_start: a.oracle_grasp,
        window_size: a.window_size,
        state_file: (!scripted).then(pickmap::gui::window_state_path).flatten(),
        cpu_renderer: choice == RendererChoice::Cpu,
        physics: physics(&a.physics)?,
        assets_dir: assets_dir(),
        ..AppOptions::new(a.mode, a.labels, a.data)
    })
    .map_err(|e| anyhow::anyhow!("the desktop app failed: {e} (no display? use --headless subcommands, or run under xvfb-run)"))
}
