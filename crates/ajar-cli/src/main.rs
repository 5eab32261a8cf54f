//! `ajar`: the command line of the ajar system. Each subcommand runs one stage on saved inputs and
//! writes what it found; `ajar --help` lists them.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod bench;
mod dataset;
mod demo;
mod detect;
mod eval;
mod perceive;
mod plan;
mod robot;
mod ros;
mod scene;
mod train;

#[derive(Parser)]
#[command(
    name = "ajar",
    version,
    about = "Open cabinets and drawers with a Hello Robot Stretch RE2"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Inspect the robot model: joints and limits, forward kinematics, URDF export.
    #[command(subcommand)]
    Robot(RobotCommand),
    /// Open a cabinet in the simulator and write a report (report.html, episode.json, images).
    Demo {
        /// Scene seed (27: a kitchen, carpet, a right-hinged door).
        #[arg(long, default_value_t = 27)]
        seed: u64,
        /// Detections: `model` (the shipped learned detector) or `gt2d` (the simulator's labels).
        #[arg(long, default_value = "model")]
        perception: String,
        /// Detector weights; default: the shipped model.
        #[arg(long)]
        model: Option<PathBuf>,
        /// Output folder.
        #[arg(long, default_value = "out/demo")]
        out: PathBuf,
    },
    /// The study: run a suite of episodes in the simulator under one condition; write
    /// summary.json, episodes.jsonl, report.html and each episode's frames.
    #[command(args_conflicts_with_subcommands = true)]
    Eval {
        #[command(subcommand)]
        merge: Option<EvalCommand>,
        #[command(flatten)]
        args: eval::EvalArgs,
    },
    /// Detector training data: render simulated views as a COCO dataset, import labelled
    /// photographs from a COCO export, or check a dataset.
    #[command(args_conflicts_with_subcommands = true)]
    Dataset {
        #[command(subcommand)]
        check: Option<DatasetCommand>,
        /// Views to render (view k from seed S + k).
        #[arg(long, default_value_t = 100)]
        n: usize,
        /// First seed S (seeds from 1,000,000 are for evaluation only).
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Output folder (rgb/, depth/, annotations.json).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Simulated scenes: render a generated room, or show a saved or imported one.
    #[command(subcommand)]
    Scene(SceneCommand),
    /// Plan the opening of an articulation: navigation target and whole-body trajectory.
    Plan {
        /// Articulation JSON (base frame = base_link where the robot stands now).
        #[arg(long)]
        articulation: PathBuf,
        /// Planning scene: a scene file (JSON, TOML, URDF; its room frame taken as the start
        /// frame) or a JSON list of primitives.
        #[arg(long)]
        scene: Option<PathBuf>,
        /// A Stretch URDF; default: built-in model.
        #[arg(long)]
        urdf: Option<PathBuf>,
        /// `ajar` (ours) or `baseline` (the authors' recipe).
        #[arg(long, default_value = "ajar")]
        solver: String,
        /// Output folder for plan.json and plan.png.
        #[arg(long)]
        out: PathBuf,
    },
    /// Lift 2-D detections to articulations with the aligned depth image.
    Perceive {
        /// Colour image (PNG, raw orientation).
        #[arg(long)]
        rgb: PathBuf,
        /// Aligned depth (16-bit PNG, mm).
        #[arg(long)]
        depth: PathBuf,
        /// Intrinsics JSON (width, height, fx, fy, cx, cy, distortion).
        #[arg(long)]
        intrinsics: PathBuf,
        /// Detections: the simulator's labels.json or a detector's output in that shape;
        /// without it the learned detector runs.
        #[arg(long)]
        detections: Option<PathBuf>,
        /// Detector weights when --detections is absent; default: the shipped model.
        #[arg(long)]
        model: Option<PathBuf>,
        /// Joint state JSON (names, positions): adds the base frame and the true "up".
        #[arg(long)]
        joint_state: Option<PathBuf>,
        /// Output folder for articulations.json and overlay.png (default: JSON to stdout).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Train the detector on a dataset (`ajar dataset`); checkpoints go to --out as it runs.
    Train {
        /// Dataset folder (annotations.json, rgb/), optionally `DIR:WEIGHT` (how often it is
        /// drawn from relative to the others, default 1); repeat for a mix, e.g. simulated
        /// views and imported real photos. Seeds from 1,000,000 are refused.
        #[arg(long, required = true)]
        data: Vec<String>,
        /// Weights file (safetensors) to write; the loss curves and log go beside it.
        #[arg(long)]
        out: PathBuf,
        /// Network config (TOML or JSON); default: the shipped model's shape.
        #[arg(long)]
        config: Option<PathBuf>,
        /// Training settings (TOML: steps, batch, learning_rate, warmup, ...).
        #[arg(long)]
        settings: Option<PathBuf>,
        /// Continue from a checkpoint written by an earlier run.
        #[arg(long, conflicts_with = "init")]
        resume: Option<PathBuf>,
        /// Fine-tune: start from this model's weights and config, with a fresh log.
        #[arg(long)]
        init: Option<PathBuf>,
        /// The published MobileNetV2 ImageNet weights the trunk of a fresh MobileNetV2
        /// detector starts from (e.g. ../shared/pretrained/mobilenetv2/mobilenetv2_1.0_224_imagenet.safetensors);
        /// overrides the settings' backbone_weights.
        #[arg(long)]
        backbone_weights: Option<PathBuf>,
        /// Total steps (overrides the settings).
        #[arg(long)]
        steps: Option<usize>,
        /// Images per step (overrides the settings).
        #[arg(long)]
        batch: Option<usize>,
        /// Seed (overrides the settings).
        #[arg(long)]
        seed: Option<u64>,
    },
    /// Change a trained model's post-processing.
    #[command(subcommand)]
    Model(ModelCommand),
    /// Evaluate the detector on an annotated dataset (simulated or imported): mask/box AP50,
    /// type, keypoint and orientation figures per class and class-agnostic; recall, precision,
    /// false detections per negative image and the skill's target at the accepted score, and
    /// the accept score these images suggest; overlays of the worst images.
    DetectEval {
        /// Dataset folder (annotations.json; images beside it or at absolute paths).
        #[arg(long)]
        data: PathBuf,
        /// Weights file; default: the shipped model.
        #[arg(long)]
        model: Option<PathBuf>,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        /// Folder for metrics.json and the worst overlays.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Overlays of this many worst images.
        #[arg(long, default_value_t = 12)]
        worst: usize,
    },
    /// Run the demo's pipeline on a robot: over ROS 2, a Stretch behind stretch_driver (or
    /// `ajar sim-driver`); report.html, attempt.json and frames go to --out.
    Run(ros::RunArgs),
    /// Serve the simulated Stretch (the demo's episode of --seed) as stretch_driver on ROS 2:
    /// joint states, odometry, camera, FollowJointTrajectory, the mode/stop/home/stow services.
    SimDriver(ros::SimDriverArgs),
    /// Print joint states heard on ROS 2 (checked as `ajar run` checks them), as JSON lines.
    JointStates {
        /// ROS domain (default: $ROS_DOMAIN_ID, else 0).
        #[arg(long)]
        domain: Option<u16>,
        /// How many.
        #[arg(long, default_value_t = 1)]
        count: usize,
    },
    /// Measure speed.
    #[command(subcommand)]
    Bench(BenchCommand),
}

#[derive(Subcommand)]
enum EvalCommand {
    /// Join the folders of a sharded run into the files the whole run writes.
    Merge {
        /// Shard output folders.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
    },
}

#[derive(Subcommand)]
enum DatasetCommand {
    /// Check a dataset of ajar's COCO schema (annotations.json, images, depth), made here or
    /// elsewhere; names the first fault.
    Check {
        /// The dataset folder.
        dir: PathBuf,
    },
    /// Import labelled photographs from COCO instances JSON (as CVAT or Label Studio export
    /// it: polygons, RLE or boxes only; one `handle` keypoint; attributes.handle_orientation)
    /// into OUT/annotations.json in ajar's schema; images are referred to, not copied.
    Import {
        /// The COCO file.
        #[arg(long)]
        coco: PathBuf,
        /// The folder the COCO file's `file_name`s are relative to.
        #[arg(long)]
        images: PathBuf,
        /// Output folder (annotations.json).
        #[arg(long)]
        out: PathBuf,
        /// Category names onto ours, FROM=TO,...; TO is drawer, left_hinged, right_hinged,
        /// front (a front of unknown type), not_a_front (hard negative), handle (a handle box
        /// giving its front the handle point and orientation) or ignore. drawer, left_hinged,
        /// right_hinged map to themselves. DoorDetect: cabinet_door=front,handle=handle,
        /// door=not_a_front,refrigerator_door=not_a_front
        #[arg(long)]
        map: Option<String>,
    },
}

#[derive(Subcommand)]
enum SceneCommand {
    /// Generate a room from a seed, place the robot ~1.5 m from a front and render what it sees.
    Render {
        /// Scene seed (the same seed gives the same files).
        #[arg(long)]
        seed: u64,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
    },
    /// The same for a saved scene file (JSON or TOML).
    Show {
        /// The scene.
        #[arg(long)]
        scene: PathBuf,
        /// Seed for the robot's placement and the sensor.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
    },
}

#[derive(Subcommand)]
enum RobotCommand {
    /// Joints with types and limits; grasp-centre and camera poses at the zero configuration.
    Info {
        /// A Stretch URDF (nominal or a robot's calibrated stretch.urdf); default: built-in model.
        #[arg(long)]
        urdf: Option<PathBuf>,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Pose of every link in base_link, as JSON.
    Fk {
        /// A Stretch URDF; default: built-in model.
        #[arg(long)]
        urdf: Option<PathBuf>,
        /// Joint values by driver name, e.g. joint_lift=0.5,joint_arm=0.3 (unnamed joints are 0).
        #[arg(long, default_value = "")]
        q: String,
    },
    /// Write the model (built-in or loaded) as URDF with its collision primitives.
    Urdf {
        /// A Stretch URDF to read instead of the built-in model.
        #[arg(long)]
        urdf: Option<PathBuf>,
        /// Output file; default: standard output.
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

#[derive(Subcommand)]
enum ModelCommand {
    /// Write a copy of a model with another accept score (the score the robot acts on),
    /// keeping its weights and training log; choose it on held-out views with
    /// `ajar detect-eval`, never on the images you report.
    SetAcceptScore {
        /// The model (weights file).
        #[arg(long)]
        model: PathBuf,
        /// The new accept score, above the model's score_threshold and at most 1.
        #[arg(long)]
        score: f32,
        /// Where to write the copy (may be --model itself).
        #[arg(long)]
        out: PathBuf,
    },
}

#[derive(Subcommand)]
enum BenchCommand {
    /// Frames per second of a 640x480 RGB-D render of a kitchen.
    Sim {
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        /// Frames to time.
        #[arg(long, default_value_t = 60)]
        frames: usize,
    },
    /// Median time of the detector plus lifting on 640x480 simulated frames.
    Perceive {
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        /// Frames to time.
        #[arg(long, default_value_t = 30)]
        frames: usize,
        /// Weights file; default: the shipped model.
        #[arg(long)]
        model: Option<PathBuf>,
    },
    /// Accuracy of lifting (ours and the authors') on simulated views, and its speed.
    Lift {
        /// Number of views.
        #[arg(long, default_value_t = 500)]
        n: usize,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Success rate and median plan time of both solvers on the seeded benchmark set.
    Plan {
        /// Number of articulations.
        #[arg(long, default_value_t = 1000)]
        n: usize,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        /// Run ours only (the baseline can take minutes).
        #[arg(long)]
        skip_baseline: bool,
    },
    /// Median time of grasp-centre FK plus the whole-body Jacobian (built-in and URDF-loaded).
    Robot {
        /// URDF for the URDF-loaded measurement; default: the official file from ../shared if
        /// found, else the built-in model exported to URDF and read back.
        #[arg(long)]
        urdf: Option<PathBuf>,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        /// Number of timed batches per figure (the median is over these).
        #[arg(long, default_value_t = 301)]
        samples: usize,
    },
}

fn parse_solver(name: &str) -> anyhow::Result<ajar_planning::Solver> {
    match name {
        "ajar" => Ok(ajar_planning::Solver::Ajar),
        "baseline" => Ok(ajar_planning::Solver::Baseline),
        other => anyhow::bail!("--solver: unknown solver {other:?}; use ajar or baseline"),
    }
}

/// A progress bar over `n` items named `items` (`episodes`, `views`), with a message slot.
fn progress_bar(n: usize, items: &str) -> anyhow::Result<indicatif::ProgressBar> {
    let style = indicatif::ProgressStyle::with_template(&format!(
        "{{elapsed_precise}} [{{bar:40}}] {{pos}}/{{len}} {items}{{msg}} (eta {{eta}})"
    ))?
    .progress_chars("=> ");
    Ok(indicatif::ProgressBar::new(n as u64).with_style(style))
}

/// Writes a command's output; a closed pipe (`ajar ... | head`) is not an error.
fn write_stdout(text: &str) -> anyhow::Result<()> {
    use std::io::Write;
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e.into()),
        _ => Ok(()),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Robot(RobotCommand::Info { urdf, json }) => robot::info(urdf.as_deref(), json),
        Command::Robot(RobotCommand::Fk { urdf, q }) => robot::fk(urdf.as_deref(), &q),
        Command::Robot(RobotCommand::Urdf { urdf, out }) => {
            robot::export(urdf.as_deref(), out.as_deref())
        }
        Command::Demo {
            seed,
            perception,
            model,
            out,
        } => ajar_eval::Perception::parse(&perception)
            .and_then(|p| demo::demo(seed, p, model.as_deref(), &out)),
        Command::Dataset {
            check: Some(DatasetCommand::Check { dir }),
            ..
        } => dataset::check(&dir),
        Command::Dataset {
            check:
                Some(DatasetCommand::Import {
                    coco,
                    images,
                    out,
                    map,
                }),
            ..
        } => dataset::import(&coco, &images, &out, map.as_deref()),
        Command::Dataset {
            check: None,
            n,
            seed,
            out,
        } => match out {
            Some(out) => dataset::generate(n, seed, &out),
            None => Err(anyhow::anyhow!("ajar dataset: --out DIR is required")),
        },
        Command::Eval {
            merge: Some(EvalCommand::Merge { dirs, out }),
            ..
        } => eval::merge(&dirs, &out),
        Command::Eval { merge: None, args } => eval::eval(&args),
        Command::Run(args) => ros::run(&args),
        Command::JointStates { domain, count } => ros::joint_states(domain, count),
        Command::SimDriver(args) => ros::sim_driver(&args),
        Command::Train {
            data,
            out,
            config,
            settings,
            resume,
            init,
            backbone_weights,
            steps,
            batch,
            seed,
        } => train::train(&train::TrainArgs {
            data,
            out,
            config,
            resume,
            init,
            backbone_weights,
            settings,
            steps,
            batch,
            seed,
        }),
        Command::Scene(SceneCommand::Render { seed, out }) => scene::render(seed, &out),
        Command::Scene(SceneCommand::Show { scene, seed, out }) => scene::show(&scene, seed, &out),
        Command::Bench(BenchCommand::Sim { json, frames }) => bench::sim(json, frames),
        Command::Bench(BenchCommand::Perceive {
            json,
            frames,
            model,
        }) => perceive::bench_perceive(frames, json, model.as_deref()),
        Command::Model(ModelCommand::SetAcceptScore { model, score, out }) => {
            ajar_detector::weights::set_accept_score(&model, &out, score)
                .map(|config| {
                    format!(
                        "wrote {} with accept_score {:.2}\n",
                        out.display(),
                        config.accept_score
                    )
                })
                .map_err(anyhow::Error::from)
        }
        Command::DetectEval {
            data,
            model,
            json,
            out,
            worst,
        } => detect::detect_eval(&data, model.as_deref(), json, out.as_deref(), worst),
        Command::Bench(BenchCommand::Lift { n, json }) => perceive::bench_lift(n, json),
        Command::Perceive {
            rgb,
            depth,
            intrinsics,
            detections,
            model,
            joint_state,
            out,
        } => perceive::perceive(
            &rgb,
            &depth,
            &intrinsics,
            detections.as_deref(),
            model.as_deref(),
            joint_state.as_deref(),
            out.as_deref(),
        ),
        Command::Bench(BenchCommand::Plan {
            n,
            json,
            skip_baseline,
        }) => plan::bench(n, json, skip_baseline),
        Command::Plan {
            articulation,
            scene,
            urdf,
            solver,
            out,
        } => parse_solver(&solver)
            .and_then(|s| plan::run(&articulation, scene.as_deref(), urdf.as_deref(), s, &out)),
        Command::Bench(BenchCommand::Robot {
            urdf,
            json,
            samples,
        }) => bench::robot(urdf.as_deref(), json, samples),
    };
    match result.and_then(|text| write_stdout(&text)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::from(2)
        }
    }
}
