//! `ajar eval`: a study (see the `ajar-eval` crate) from the command line, and `ajar eval merge`.

use std::path::{Path, PathBuf};

use anyhow::Result;

use ajar_eval::parse_lengths;
use ajar_eval::{
    Condition, Detections, FloorChoice, FrameKeeping, Perception, PlanningScene, RunOptions, Shard,
    Suite,
};
use ajar_planning::Solver;

use crate::common::{choice, load_detector, progress_bar, DriverChoice};

/// What `ajar eval` was asked: a run, or `merge`.
#[derive(clap::Args)]
pub(crate) struct EvalArgs {
    #[command(subcommand)]
    merge: Option<EvalCommand>,
    #[command(flatten)]
    study: StudyArgs,
}

#[derive(clap::Subcommand)]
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

/// Runs `ajar eval` or `ajar eval merge`.
pub(crate) fn run(args: EvalArgs) -> Result<String> {
    match args.merge {
        Some(EvalCommand::Merge { dirs, out }) => merge(&dirs, &out),
        None => study(&args.study),
    }
}

/// The command line's description of a run.
#[derive(clap::Args)]
struct StudyArgs {
    /// `paper31` (31 objects in 13 rooms, the paper's study), `large` (N generated rooms),
    /// `wide` (the same rooms with wider front designs: bars along door edges, corner knobs,
    /// tall pull-outs) or `dir:PATH` (every scene file or URDF object in a folder).
    #[arg(long, default_value = "paper31")]
    suite: String,
    /// Episodes of `large` or `wide` (default 300; episode k uses the room of seed S + k).
    #[arg(long)]
    episodes: Option<usize>,
    /// First seed S of `large` (default 1000000, rooms the detector never saw) or of the
    /// rooms `dir:` places URDF objects in.
    #[arg(long)]
    seed: Option<u64>,
    /// Floor: `tile`, `carpet` or `mixed` (as each room was generated).
    #[arg(long, default_value = "mixed", value_parser = choice::<FloorChoice>("floor"))]
    floor: FloorChoice,
    /// Calibration error level (1 = a typical uncalibrated Stretch, 0 = perfect).
    #[arg(long, default_value_t = 1.0)]
    calibration_error: f64,
    /// Depth noise level (1 = a realistic D435i, 0 = perfect depth).
    #[arg(long, default_value_t = 1.0)]
    depth_noise: f64,
    /// Remove every front's recoil spring.
    #[arg(long)]
    no_recoil: bool,
    /// How the simulated driver ends goals: `ideal` (every joint arrived, the caller's timeout)
    /// or `stretch` (as stretch_driver: done within tolerance, a fixed 10 s, default contact
    /// thresholds, the signed gripper load).
    #[arg(long, default_value = "stretch", value_parser = choice::<DriverChoice>("driver"))]
    driver: DriverChoice,
    /// Detections: `model` (the learned detector) or `gt2d` (the simulator's 2-D labels).
    #[arg(long, default_value = "model", value_parser = choice::<Perception>("source"))]
    perception: Perception,
    /// What the planner knows of the world: `perceived` (the robot's own map from its looks'
    /// depth and odometry), `truth` (the simulator's exact geometry: an ablation) or `none`.
    #[arg(long, default_value = "perceived", value_parser = choice::<PlanningScene>("scene"))]
    scene: PlanningScene,
    /// Detector weights for `--perception model`; default: the shipped model.
    #[arg(long)]
    model: Option<PathBuf>,
    /// `ajar` (ours) or `baseline` (the authors' SeqIK recipe).
    #[arg(long, alias = "solver", default_value = "ajar", value_parser = choice::<Solver>("planner"))]
    planner: Solver,
    /// Go straight to the planned grasp instead of closing the last centimetres by touch.
    #[arg(long)]
    no_contact_correction: bool,
    /// Keep the base still after navigating: plan the pull with lift, arm and wrist only.
    #[arg(long, alias = "arm-only")]
    no_whole_body: bool,
    /// Trust odometry after navigating instead of looking again (the authors' way).
    #[arg(long)]
    no_look_again: bool,
    /// Pull as planned, without the wrist giving way to the load across the grip.
    #[arg(long)]
    no_wrist_compliance: bool,
    /// Radius error injected into doors (m, negative: the hinge believed nearer the handle); a
    /// list (0,0.05,0.1) runs every episode at each.
    #[arg(long, default_value = "0", allow_hyphen_values = true)]
    radius_error: String,
    /// Handle position error injected (m, seeded direction); a list sweeps it.
    #[arg(long, default_value = "0", allow_hyphen_values = true)]
    handle_error: String,
    /// Run only shard i of n (episode k belongs to shard k % n); join with `ajar eval merge`.
    #[arg(long)]
    shard: Option<String>,
    /// Camera frames kept: `all` (frames, strip and page per episode), `strip`, `none`.
    #[arg(long, default_value = "all", value_parser = choice::<FrameKeeping>("choice"))]
    frames: FrameKeeping,
    /// Output folder.
    #[arg(long, default_value = "out/eval")]
    out: PathBuf,
    /// Continue the interrupted run in --out (same suite, condition and shard): episodes its
    /// journal holds are kept, the rest run.
    #[arg(long)]
    resume: bool,
}

/// Runs the study the arguments describe.
fn study(args: &StudyArgs) -> Result<String> {
    let perception = args.perception;
    let condition = Condition {
        floor: args.floor,
        calibration_error: args.calibration_error,
        depth_noise: args.depth_noise,
        recoil: !args.no_recoil,
        perception,
        model: match perception {
            Perception::Gt2d => None,
            Perception::Model => Some(
                args.model
                    .as_ref()
                    .map_or("shipped".into(), |p| p.display().to_string()),
            ),
        },
        planner: args.planner,
        contact_correction: !args.no_contact_correction,
        whole_body: !args.no_whole_body,
        look_again: !args.no_look_again,
        wrist_compliance: !args.no_wrist_compliance,
        radius_error_m: parse_lengths("--radius-error", &args.radius_error)?,
        handle_error_m: parse_lengths("--handle-error", &args.handle_error)?,
        driver: args.driver.into(),
        scene: args.scene,
    };
    condition.validate()?;
    let options = RunOptions {
        shard: args.shard.as_deref().map(Shard::parse).transpose()?,
        frames: args.frames,
        resume: args.resume,
    };
    let suite = Suite::build(&args.suite, args.episodes, args.seed)?;
    let loaded = match perception {
        Perception::Gt2d => None,
        Perception::Model => Some(load_detector(args.model.as_deref())?),
    };
    let detections = match &loaded {
        Some((detector, device, _)) => Detections::Model(detector, device),
        None => Detections::Gt2d,
    };
    let total = suite.specs.len() * condition.injections().len();
    let mine = match options.shard {
        Some(s) => (0..total).filter(|&k| s.holds(k)).count(),
        None => total,
    };
    let bar = progress_bar(mine, "episodes")?;
    let opened = std::sync::atomic::AtomicUsize::new(0);
    let summary = ajar_eval::run(&suite, &condition, detections, &options, &args.out, &|r| {
        if r.success {
            opened.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        }
        bar.inc(1);
        bar.set_message(format!(
            ", {} opened",
            opened.load(std::sync::atomic::Ordering::Relaxed)
        ));
    })?;
    bar.finish_and_clear();
    Ok(format!(
        "{}wrote {}\n",
        ajar_eval::table(&summary),
        files(&args.out)
    ))
}

fn files(out: &Path) -> String {
    ["summary.json", "episodes.jsonl", "report.html"]
        .map(|f| out.join(f).display().to_string())
        .join(", ")
}

/// Joins shard folders into `out`.
fn merge(dirs: &[PathBuf], out: &Path) -> Result<String> {
    let summary = ajar_eval::merge(dirs, out)?;
    Ok(format!(
        "merged {} shards\n{}wrote {}\n",
        dirs.len(),
        ajar_eval::table(&summary),
        files(out)
    ))
}
