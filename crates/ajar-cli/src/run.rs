//! `ajar run --backend ros2`: the demo's pipeline on a robot behind stretch_driver (or `ajar
//! sim-driver`): perceive, plan and open a front, or with `--dry-run` only say what it would do.

use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::time::Duration;

use anyhow::{Context, Result};

use ajar_control::{open_front, InjectedError, SkillSettings, Stage};
use ajar_core::{ArticulationKind, RgbdFrame};
use ajar_eval::{write_dry_run, write_robot_report};
use ajar_perception::Detection;
use ajar_robot::StretchModel;
use ajar_ros::{RosRobot, RosSettings};

use crate::common::{choice, load_detector};

/// How `ajar run` reaches the robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Backend {
    /// ROS 2: stretch_driver's topics, action and services.
    Ros2,
}

/// Which front `ajar run` opens.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Target {
    /// The detection nearest the image centre.
    Auto,
    /// The drawer nearest the image centre.
    Drawer,
    /// The left-hinged door nearest the image centre.
    Left,
    /// The right-hinged door nearest the image centre.
    Right,
}

impl Target {
    /// The only type it opens, if one.
    fn kind(self) -> Option<ArticulationKind> {
        match self {
            Self::Auto => None,
            Self::Drawer => Some(ArticulationKind::Drawer),
            Self::Left => Some(ArticulationKind::LeftHinged),
            Self::Right => Some(ArticulationKind::RightHinged),
        }
    }
}

/// What the planner knows of the world on a robot (a robot has no truth to offer).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum RobotScene {
    /// The attempt's own map from its looks' depth, joint states and odometry.
    Perceived,
    /// Nothing: the planner checks only the robot against itself (as the authors' system).
    None,
}

/// What `ajar run` was asked.
#[derive(clap::Args)]
pub(crate) struct RunArgs {
    /// `ros2`.
    #[arg(long, default_value = "ros2", value_parser = choice::<Backend>("backend").note("the simulator without ROS is `ajar demo`"))]
    backend: Backend,
    /// What to open: `auto` (the front nearest the image centre), `drawer`, `left`, `right`.
    #[arg(long, default_value = "auto", value_parser = choice::<Target>("target"))]
    target: Target,
    /// Perceive and plan, print what it would do, move nothing.
    #[arg(long)]
    dry_run: bool,
    /// Detector weights; default: the shipped model.
    #[arg(long)]
    model: Option<PathBuf>,
    /// What the planner knows of the world: `perceived` (the robot's own map from the looks'
    /// depth, joint states and odometry) or `none`. (`truth` exists only in the simulator.)
    #[arg(long, default_value = "perceived", value_parser = choice::<RobotScene>("scene").note("`truth` is the simulator's: use `ajar demo` or `ajar eval`"))]
    scene: RobotScene,
    /// ROS domain, 0 to 232 (default: $ROS_DOMAIN_ID, else 0).
    #[arg(long, value_parser = crate::common::ros_domain)]
    domain: Option<u16>,
    /// Output folder.
    #[arg(long, default_value = "out/run")]
    out: PathBuf,
}

/// The robot's own model: `/robot_description` when the driver publishes it (a calibrated
/// robot's URDF), else the built-in nominal one, with a warning.
fn robot_model(robot: &mut RosRobot) -> Result<(StretchModel, String)> {
    match robot.robot_description(Duration::from_secs(3))? {
        Some(urdf) => Ok((
            StretchModel::from_urdf_str(&urdf, ajar_ros::ROBOT_DESCRIPTION)?,
            format!("the robot's URDF from {}", ajar_ros::ROBOT_DESCRIPTION),
        )),
        None => {
            eprintln!(
                "warning: nothing on {}: planning with the built-in nominal model (calibration error will show)",
                ajar_ros::ROBOT_DESCRIPTION
            );
            Ok((StretchModel::builtin(), "the built-in nominal model".into()))
        }
    }
}

/// Runs the demo's pipeline on a robot over ROS 2.
pub(crate) fn run(args: RunArgs) -> Result<String> {
    let Backend::Ros2 = args.backend;
    let (detector, device, model_name) = load_detector(args.model.as_deref())?;
    let mut robot = connect(&args)?;
    let (model, model_source) = robot_model(&mut robot)?;
    robot.set_model(model.clone());
    let target = args.target.kind();
    let mut detect = |_: &mut RosRobot, frame: &RgbdFrame| {
        let k = &frame.intrinsics;
        let all = ajar_detector::detect_raw_frame(
            &detector,
            &frame.rgb,
            k.width as usize,
            k.height as usize,
            &device,
        );
        Ok(match target {
            None => all,
            Some(kind) => all.into_iter().filter(|d| d.kind == kind).collect(),
        })
    };
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let perception = format!("the learned detector ({model_name}); planning with {model_source}");
    if args.dry_run {
        return dry_run(&mut robot, &model, &mut detect, &args.out, &perception);
    }
    let settings = SkillSettings {
        map: match args.scene {
            RobotScene::Perceived => SkillSettings::default().map,
            RobotScene::None => None,
        },
        ..SkillSettings::default()
    };
    let attempt = open_front(
        &mut robot,
        &model,
        &mut detect,
        // No scene from outside: the skill's own map (`--scene perceived`) or nothing.
        &mut |_: &mut RosRobot| Ok(vec![]),
        &settings,
    );
    let outcome = write_robot_report(&args.out, &attempt, &perception, robot.goals_sent)?;
    let line = format!(
        "{outcome}; {} goals; report {}\n",
        robot.goals_sent,
        args.out.join("report.html").display()
    );
    let interrupted = robot.interrupt_flag().load(Ordering::SeqCst);
    match attempt.failure() {
        None => Ok(line),
        Some(failure) => Err(RunFailure {
            code: if interrupted {
                RunFailure::INTERRUPTED
            } else if failure.stage == Stage::Robot {
                RunFailure::ROBOT_FAULT
            } else {
                RunFailure::NOT_OPENED
            },
            line,
        }
        .into()),
    }
}

/// An attempt that ran and ended in a failed stage: its report is written, and the process
/// exits with a code a script can tell apart from a completed pull (0) and from "did not run"
/// (2: bad input, no driver).
#[derive(Debug)]
pub(crate) struct RunFailure {
    /// The exit code.
    pub(crate) code: u8,
    /// The outcome line (as printed on success).
    pub(crate) line: String,
}

impl RunFailure {
    /// A stage failed: not found, not planned, not reached, not grasped, not pulled.
    pub(crate) const NOT_OPENED: u8 = 3;
    /// The robot or its driver failed (an aborted or refused goal, stale joint states or
    /// frames, a lost driver).
    pub(crate) const ROBOT_FAULT: u8 = 4;
    /// Ctrl-C stopped the robot (the shell's code for SIGINT).
    pub(crate) const INTERRUPTED: u8 = 130;
}

impl std::fmt::Display for RunFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.line.trim_end())
    }
}

impl std::error::Error for RunFailure {}

/// Connects to the driver (moving only without `--dry-run`); Ctrl-C stops the robot at the
/// next check, a second one stops it from a node of its own (the first may be stuck in a wait)
/// and ends the process.
fn connect(args: &RunArgs) -> Result<RosRobot> {
    let mut settings = RosSettings {
        motion: !args.dry_run,
        ..RosSettings::default()
    };
    if let Some(d) = args.domain {
        settings.domain_id = d;
    }
    let robot = RosRobot::connect(settings)?;
    let flag = robot.interrupt_flag();
    let domain_id = settings.domain_id;
    let _ = ctrlc::set_handler(move || {
        if flag.swap(true, Ordering::SeqCst) {
            if let Err(e) = RosRobot::stop_from_new_node(domain_id, Duration::from_secs(3)) {
                eprintln!("ajar: could not stop the robot: {e}");
            }
            std::process::exit(130);
        }
    });
    Ok(robot)
}

/// Perceives and plans, says what it would do, moves nothing (the robot refuses motions).
fn dry_run(
    robot: &mut RosRobot,
    model: &StretchModel,
    detect: &mut dyn FnMut(&mut RosRobot, &RgbdFrame) -> ajar_core::Result<Vec<Detection>>,
    out: &Path,
    perception: &str,
) -> Result<String> {
    let sighting = ajar_control::perceive(robot, model, detect, None, &InjectedError::default())?;
    let plan = ajar_planning::plan(
        model,
        &sighting.target,
        &[],
        &ajar_planning::PlanSettings::default(),
    )?;
    write_dry_run(out, model, &sighting, &plan, perception)
}
