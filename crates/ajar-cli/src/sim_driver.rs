//! `ajar sim-driver`: the simulated Stretch of the demo's episode of a seed, served as
//! stretch_driver on ROS 2 (for `ajar run` and any ROS 2 client), with a report of what the
//! world's fronts did at the end.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use anyhow::{Context, Result};
use serde::Serialize;

use ajar_core::ArticulationKind;
use ajar_eval::{prepare_with_model, Condition, DemoEpisode, World};
use ajar_robot::{Robot, StretchModel};

/// The largest URDF `--urdf` reads (the official ones are under 100 kB).
const MAX_URDF_BYTES: u64 = 16 << 20;
use ajar_ros::{DriverReport, DriverSettings, RosSettings};

use crate::common::{choice, DriverChoice};

/// What `ajar sim-driver` was asked.
#[derive(clap::Args)]
pub(crate) struct SimDriverArgs {
    /// Episode seed (as `ajar demo --seed`; its default is the demo's).
    #[arg(long, default_value_t = 45)]
    seed: u64,
    /// ROS domain, 0 to 232 (default: $ROS_DOMAIN_ID, else 0).
    #[arg(long, value_parser = crate::common::ros_domain)]
    domain: Option<u16>,
    /// Exit after this many seconds without a goal or a service call.
    #[arg(long, value_parser = crate::common::seconds, allow_hyphen_values = true)]
    idle_exit: Option<f64>,
    /// Exit after this many seconds in all.
    #[arg(long, value_parser = crate::common::seconds, allow_hyphen_values = true)]
    max_seconds: Option<f64>,
    /// Write the final report (driver counts, the world's fronts) to this JSON file too.
    #[arg(long)]
    report: Option<PathBuf>,
    /// The mode the driver starts in: `position`, or `navigation` as an earlier session may
    /// have left it (joint goals then abort with -100 until `/switch_to_position_mode`).
    #[arg(long, default_value = "position", value_parser = choice::<ModeChoice>("mode"))]
    mode: ModeChoice,
    /// How the simulated robot ends goals: `ideal`, or `stretch` as stretch_driver does (done
    /// within tolerance, a fixed 10 s, default contact thresholds, the signed gripper load).
    #[arg(long, default_value = "stretch", value_parser = choice::<DriverChoice>("driver"))]
    driver: DriverChoice,
    /// The robot's URDF (e.g. a standard-gripper RE2 without the dex wrist): the simulated
    /// Stretch is built from it (off by the seed's calibration error) and it is published, as
    /// written, on `/robot_description`. Default: the built-in model.
    #[arg(long)]
    urdf: Option<PathBuf>,
    /// Start unhomed, as a Stretch is after power-up: `/is_homed` is false and lift and arm
    /// goals are accepted but never move, until `/home_the_robot` is called.
    #[arg(long)]
    not_homed: bool,
}

/// The driver's mode at start (`--mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum ModeChoice {
    /// Joint and incremental base goals.
    Position,
    /// Base velocity on `/stretch/cmd_vel`; joint goals refused.
    Navigation,
}

#[derive(Serialize)]
struct FrontState {
    id: String,
    kind: ArticulationKind,
    opening: f64,
    opening_unit: &'static str,
}

#[derive(Serialize)]
struct SimDriverOutput {
    seed: u64,
    aimed_target: String,
    /// The world's account of the aimed front at the end.
    target: FrontState,
    /// Every front that moved.
    moved: Vec<FrontState>,
    driver: DriverReport,
    limit_violations: Vec<String>,
}

/// The text of `--urdf`: a regular file of at most [`MAX_URDF_BYTES`].
fn read_urdf(path: &std::path::Path) -> Result<String> {
    ajar_core::read_text(path, MAX_URDF_BYTES).with_context(|| "--urdf")
}

/// Serves the simulated Stretch of the demo's episode `seed` as stretch_driver.
pub(crate) fn run(args: SimDriverArgs) -> Result<String> {
    let demo = DemoEpisode::of_seed(args.seed)?;
    let (model, urdf_text) = match &args.urdf {
        Some(path) => {
            let text = read_urdf(path)?;
            let model = StretchModel::from_urdf_str(&text, &path.display().to_string())?;
            (model, Some(text))
        }
        None => (StretchModel::builtin(), None),
    };
    let World {
        mut robot,
        believed,
        aimed,
        ..
    } = prepare_with_model(&demo.run(), &Condition::default(), model)?;
    robot.driver = args.driver.into();
    robot.homed = !args.not_homed;
    let settings = DriverSettings {
        domain_id: args
            .domain
            .unwrap_or_else(|| RosSettings::default().domain_id),
        idle_exit: args.idle_exit.map(Duration::from_secs_f64),
        max_duration: args.max_seconds.map(Duration::from_secs_f64),
        // What an uncalibrated robot publishes: its nominal model (the simulated one is off it
        // by the seed's calibration error); a given URDF as written.
        robot_description: Some(
            urdf_text.unwrap_or_else(|| ajar_robot::write_urdf(believed.tree())),
        ),
        start_in_position_mode: args.mode == ModeChoice::Position,
        ..DriverSettings::default()
    };
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    let _ = ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst));
    eprintln!(
        "ajar sim-driver: seed {}, facing {aimed}, serving stretch_driver's topics, action and services on ROS_DOMAIN_ID {}",
        args.seed, settings.domain_id
    );
    let report = ajar_ros::serve(&mut robot, &settings, &stop)?;
    robot.stop()?;
    let fronts: Vec<FrontState> = robot
        .scene()
        .fronts()
        .enumerate()
        .map(|(k, (_, f))| {
            let kind = ajar_sim::articulation_kind(f);
            let q = robot.physics.state[k].q;
            let door = kind != ArticulationKind::Drawer;
            FrontState {
                id: f.id.clone(),
                kind,
                opening: if door { q.to_degrees() } else { q },
                opening_unit: if door { "deg" } else { "m" },
            }
        })
        .collect();
    let target = fronts
        .iter()
        .position(|f| f.id == aimed)
        .context("the aimed front is missing")?;
    let mut fronts = fronts;
    let target = fronts.remove(target);
    let output = SimDriverOutput {
        seed: args.seed,
        aimed_target: aimed,
        moved: fronts
            .into_iter()
            .filter(|f| f.opening.abs() > 1e-3)
            .collect(),
        target,
        driver: report,
        limit_violations: robot.violations.clone(),
    };
    let json = serde_json::to_string_pretty(&output)? + "\n";
    if let Some(path) = &args.report {
        ajar_core::write_atomic(path, &json)?;
    }
    Ok(json)
}
