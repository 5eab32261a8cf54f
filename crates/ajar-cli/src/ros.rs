//! `ajar run --backend ros2` (the demo's pipeline on a robot behind stretch_driver) and
//! `ajar sim-driver` (the simulator behind the same interface).

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use anyhow::{bail, Context, Result};
use serde::Serialize;

use ajar_control::{open_front, InjectedError, SkillSettings};
use ajar_core::ArticulationKind;
use ajar_eval::{prepare, Condition, EpisodeRun, Injection, Suite, World};
use ajar_robot::{Robot, StretchModel};
use ajar_ros::{DriverReport, DriverSettings, RosRobot, RosSettings};

/// Which front `ajar run` opens.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TargetChoice {
    /// The detection nearest the image centre.
    Auto,
    /// Only this type.
    Kind(ArticulationKind),
}

impl TargetChoice {
    /// Parses `--target`.
    pub fn parse(name: &str) -> Result<Self> {
        Ok(match name {
            "auto" => Self::Auto,
            "drawer" => Self::Kind(ArticulationKind::Drawer),
            "left" => Self::Kind(ArticulationKind::LeftHinged),
            "right" => Self::Kind(ArticulationKind::RightHinged),
            other => bail!("--target: unknown target {other:?}; use auto, drawer, left or right"),
        })
    }
}

/// What `ajar run` was asked.
#[derive(clap::Args)]
pub struct RunArgs {
    /// `ros2`.
    #[arg(long, default_value = "ros2")]
    pub backend: String,
    /// What to open: `auto` (the front nearest the image centre), `drawer`, `left`, `right`.
    #[arg(long, default_value = "auto")]
    pub target: String,
    /// Perceive and plan, print what it would do, move nothing.
    #[arg(long)]
    pub dry_run: bool,
    /// Detector weights; default: the shipped model.
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// ROS domain (default: $ROS_DOMAIN_ID, else 0).
    #[arg(long)]
    pub domain: Option<u16>,
    /// Output folder.
    #[arg(long, default_value = "out/run")]
    pub out: PathBuf,
}

/// The robot's own model: `/robot_description` when the driver publishes it (a calibrated
/// robot's URDF), else the built-in nominal one, with a warning.
fn robot_model(robot: &mut RosRobot) -> Result<(StretchModel, String)> {
    match robot.robot_description(Duration::from_secs(3))? {
        Some(urdf) => Ok((
            StretchModel::from_urdf_str(&urdf, ajar_ros::interface::ROBOT_DESCRIPTION)?,
            format!(
                "the robot's URDF from {}",
                ajar_ros::interface::ROBOT_DESCRIPTION
            ),
        )),
        None => {
            eprintln!(
                "warning: nothing on {}: planning with the built-in nominal model (calibration error will show)",
                ajar_ros::interface::ROBOT_DESCRIPTION
            );
            Ok((StretchModel::builtin(), "the built-in nominal model".into()))
        }
    }
}

/// Runs the demo's pipeline on a robot over ROS 2.
pub fn run(args: &RunArgs) -> Result<String> {
    if args.backend != "ros2" {
        bail!(
            "--backend: unknown backend {:?}; use ros2 (the simulator without ROS is `ajar demo`)",
            args.backend
        );
    }
    let target = TargetChoice::parse(&args.target)?;
    let (detector, device, model_name) = crate::detect::load_model(args.model.as_deref())?;
    let mut settings = RosSettings {
        motion: !args.dry_run,
        ..RosSettings::default()
    };
    if let Some(d) = args.domain {
        settings.domain_id = d;
    }
    let mut robot = RosRobot::connect(settings)?;
    let flag = robot.interrupt_flag();
    let domain_id = settings.domain_id;
    // Ctrl-C stops the robot at the next check; a second one stops it from a node of its own
    // (the first may be stuck in a wait) and ends the process.
    let _ = ctrlc::set_handler(move || {
        if flag.swap(true, Ordering::SeqCst) {
            if let Err(e) = RosRobot::stop_from_new_node(domain_id, Duration::from_secs(3)) {
                eprintln!("ajar: could not stop the robot: {e}");
            }
            std::process::exit(130);
        }
    });
    let (model, model_source) = robot_model(&mut robot)?;
    robot.set_model(model.clone());
    let mut detect = |_: &mut RosRobot, frame: &ajar_core::RgbdFrame| {
        let k = &frame.intrinsics;
        let all = ajar_detector::detections::detect_raw_frame(
            &detector,
            &frame.rgb,
            k.width as usize,
            k.height as usize,
            &device,
        );
        Ok(match target {
            TargetChoice::Auto => all,
            TargetChoice::Kind(kind) => all.into_iter().filter(|d| d.kind == kind).collect(),
        })
    };
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let perception = format!("the learned detector ({model_name}); planning with {model_source}");
    if args.dry_run {
        return dry_run(&mut robot, &model, &mut detect, &args.out, &perception);
    }
    let attempt = open_front(
        &mut robot,
        &model,
        &mut detect,
        // A robot has no map here: the planner sees no obstacles (as the authors' system).
        &mut |_: &mut RosRobot| Ok(vec![]),
        &SkillSettings::default(),
    );
    let figures = crate::demo::write_frames(&args.out, &attempt)?;
    crate::demo::write_plan(&args.out, &attempt, &[])?;
    std::fs::write(
        args.out.join("attempt.json"),
        serde_json::to_string_pretty(&attempt)? + "\n",
    )?;
    let outcome = match (&attempt.stage, &attempt.reason) {
        (None, _) => format!(
            "executed {} of 10 waypoints (the paper's success: at least 7)",
            attempt.waypoints_executed
        ),
        (Some(stage), reason) => format!(
            "failed at {stage:?} after {} waypoints: {}",
            attempt.waypoints_executed,
            reason.clone().unwrap_or_default()
        ),
    };
    let details = format!(
        "Over ROS 2 (stretch_driver), perception: {}; {} goals sent; contact found after {} cm.",
        crate::demo::html_escape(&perception),
        robot.goals_sent,
        attempt
            .contact_extension_m
            .map_or("-".into(), |e| format!("{:.1}", e * 100.0)),
    );
    crate::demo::write_page(
        &args.out,
        "ajar run --backend ros2",
        &outcome,
        &details,
        &figures,
        "attempt.json",
    )?;
    Ok(format!(
        "{outcome}; {} goals; report {}\n",
        robot.goals_sent,
        args.out.join("report.html").display()
    ))
}

/// Perceives and plans, says what it would do, moves nothing (the robot refuses motions).
fn dry_run(
    robot: &mut RosRobot,
    model: &StretchModel,
    detect: &mut dyn FnMut(
        &mut RosRobot,
        &ajar_core::RgbdFrame,
    ) -> ajar_core::Result<Vec<ajar_perception::Detection>>,
    out: &Path,
    perception: &str,
) -> Result<String> {
    let sighting =
        ajar_control::look::perceive(robot, model, detect, None, &InjectedError::default())?;
    let plan = ajar_planning::plan(
        model,
        &sighting.target,
        &[],
        &ajar_planning::PlanSettings::default(),
    )?;
    let k = &sighting.frame.intrinsics;
    crate::perceive::overlay(
        &sighting.frame.rgb,
        k.width as usize,
        k.height as usize,
        k,
        &sighting.lifted,
    )
    .write_png(&out.join("frame_0.png"))?;
    crate::plan::draw_plan(model, &plan, &[]).write_png(&out.join("plan.png"))?;
    std::fs::write(
        out.join("plan.json"),
        serde_json::to_string_pretty(&plan)? + "\n",
    )?;
    let nav = plan.navigation_target;
    let mut text = format!(
        "dry run, nothing moved: {perception}\nwould open a {:?} front, handle at ({:.2}, {:.2}, {:.2}) m in base_link\n\
         would drive to x {:.2} m, y {:.2} m, yaw {:.1} degrees, then follow {} of {} waypoints:\n",
        sighting.target.kind,
        sighting.target.handle_position.x,
        sighting.target.handle_position.y,
        sighting.target.handle_position.z,
        nav.x,
        nav.y,
        nav.yaw.to_degrees(),
        plan.executable_count,
        plan.waypoints.len()
    );
    for (k, w) in plan.waypoints.iter().enumerate() {
        let q = w.q.configuration();
        let b = w.q.base();
        text += &format!(
            "  {k}: base ({:.3}, {:.3}, {:.1} deg) lift {:.3} arm {:.3} yaw {:.2} {}\n",
            b.x,
            b.y,
            b.yaw.to_degrees(),
            q.lift,
            q.arm,
            q.wrist_yaw,
            if w.reached { "" } else { "(not reached)" }
        );
    }
    text += &format!(
        "wrote {}, {} and {}\n",
        out.join("frame_0.png").display(),
        out.join("plan.png").display(),
        out.join("plan.json").display()
    );
    Ok(text)
}

/// What `ajar sim-driver` was asked.
#[derive(clap::Args)]
pub struct SimDriverArgs {
    /// Episode seed (as `ajar demo --seed`).
    #[arg(long, default_value_t = 27)]
    pub seed: u64,
    /// ROS domain (default: $ROS_DOMAIN_ID, else 0).
    #[arg(long)]
    pub domain: Option<u16>,
    /// Exit after this many seconds without a goal or a service call.
    #[arg(long)]
    pub idle_exit: Option<f64>,
    /// Exit after this many seconds in all.
    #[arg(long)]
    pub max_seconds: Option<f64>,
    /// Write the final report (driver counts, the world's fronts) to this JSON file too.
    #[arg(long)]
    pub report: Option<PathBuf>,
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

/// Serves the simulated Stretch of the demo's episode `seed` as stretch_driver.
pub fn sim_driver(args: &SimDriverArgs) -> Result<String> {
    let suite = Suite::build("large", Some(1), Some(args.seed))?;
    let run = EpisodeRun {
        spec: &suite.specs[0],
        index: 0,
        injection: Injection::default(),
        swept: false,
    };
    let World {
        mut robot,
        believed,
        aimed,
        ..
    } = prepare(&run, &Condition::default())?;
    let settings = DriverSettings {
        domain_id: args
            .domain
            .unwrap_or_else(|| RosSettings::default().domain_id),
        idle_exit: args.idle_exit.map(Duration::from_secs_f64),
        max_duration: args.max_seconds.map(Duration::from_secs_f64),
        // What an uncalibrated robot publishes: the nominal model (the simulated one is off it
        // by the seed's calibration error).
        robot_description: Some(ajar_robot::urdf::write_urdf(believed.tree())),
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
            let kind = ajar_sim::world::articulation_kind(f);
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
        std::fs::write(path, &json).with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(json)
}

/// Reads `count` joint states from the driver, checked as `ajar run` checks them, as JSON lines:
/// a quick look at whether ajar hears a robot (or any ROS 2 node publishing as it does).
pub fn joint_states(domain: Option<u16>, count: usize) -> Result<String> {
    let mut settings = RosSettings {
        motion: false,
        ..RosSettings::default()
    };
    if let Some(d) = domain {
        settings.domain_id = d;
    }
    let mut robot = RosRobot::connect(settings)?;
    let mut text = String::new();
    for _ in 0..count.max(1) {
        let state = robot.joint_state()?;
        text += &serde_json::to_string(&state)?;
        text.push('\n');
        std::thread::sleep(Duration::from_millis(50));
    }
    Ok(text)
}
