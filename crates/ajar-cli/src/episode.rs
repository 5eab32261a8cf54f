//! One simulated episode: a seeded room, the robot placed facing a target, one attempt of the
//! skill, and the outcome judged from the simulator's joint. `ajar demo` runs one and draws it;
//! `ajar eval` runs many.

use std::time::Instant;

use anyhow::{Context, Result};
use serde::Serialize;

use ajar_control::{open_front, Attempt, SkillSettings, Stage};
use ajar_core::{ArticulationKind, RgbdFrame};
use ajar_perception::Detection;
use ajar_robot::StretchModel;
use ajar_sim::generate::{generate, GenerateParams};
use ajar_sim::scene::FloorType;
use ajar_sim::sim_robot::SimRobot;
use ajar_sim::view::sample_view;

/// Where the 2-D detections come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Perception {
    /// The simulator's labels of what the camera sees (masks, handle keypoints, orientations),
    /// lifted to 3-D by the real geometry.
    Gt2d,
    /// The learned detector on the camera's colour image, lifted by the same geometry.
    Model,
}

impl Perception {
    /// Parses `--perception`.
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "gt2d" => Ok(Self::Gt2d),
            "model" => Ok(Self::Model),
            other => anyhow::bail!("--perception: unknown source {other:?}; use gt2d or model"),
        }
    }
}

/// The detections an episode runs on: the simulator's labels, or a loaded detector.
#[derive(Clone, Copy)]
pub enum Detections<'a> {
    /// Ground-truth 2-D labels.
    Gt2d,
    /// The learned detector and the device it runs on.
    Model(&'a ajar_detector::Detector, &'a ajar_detector::Device),
}

impl Detections<'_> {
    /// The tag recorded with each episode.
    pub fn kind(&self) -> Perception {
        match self {
            Self::Gt2d => Perception::Gt2d,
            Self::Model(..) => Perception::Model,
        }
    }
}

/// A door opened past this counts as open (the paper's criterion).
pub const DOOR_OPEN_RAD: f64 = 60.0 * std::f64::consts::PI / 180.0;
/// Waypoints that must be executed for a success (of 10).
pub const WAYPOINTS_FOR_SUCCESS: usize = 7;

/// What one episode did: a line of `episodes.jsonl`.
#[derive(Debug, Clone, Serialize)]
pub struct EpisodeRecord {
    /// Scene seed.
    pub seed: u64,
    /// The front the skill chose to open, and is judged on.
    pub target: String,
    /// The front the robot was placed facing (its head aimed at that handle).
    pub aimed_target: String,
    /// Its articulation type.
    pub kind: ArticulationKind,
    /// The floor the base drove on.
    pub floor: FloorType,
    /// At least 7 waypoints executed, and a door opened past 60 degrees.
    pub success: bool,
    /// Waypoints executed (of 10).
    pub waypoints_executed: usize,
    /// The front's final opening from the simulator's joint (m for drawers, degrees for doors).
    pub opening: f64,
    /// `m` or `deg`.
    pub opening_unit: &'static str,
    /// Where it failed: the skill's stage, or `pull` when every waypoint ran but the door did not
    /// open far enough.
    pub stage: Option<Stage>,
    /// Why.
    pub reason: Option<String>,
    /// Where the detections came from.
    pub perception: Perception,
    /// How touch closed the last gap: by extending the arm or turning the base.
    pub touch_motion: Option<ajar_control::TouchMotion>,
    /// Touch found the front after this much extension (m) ...
    pub contact_extension_m: Option<f64>,
    /// ... and this much base turn (degrees).
    pub contact_turn_deg: Option<f64>,
    /// Looks (perceive and replan) before the pre-grasp.
    pub looks: usize,
    /// Gripper closes it took to hold the handle (0 when it never got that far).
    pub grasp_tries: usize,
    /// How far the target had moved in the robot's view after navigating (m).
    pub look_again_shift_m: Option<f64>,
    /// Commands the simulated robot refused as outside its limits.
    pub limit_violations: Vec<String>,
    /// Simulated motion time (s).
    pub motion_time_s: f64,
    /// Wall time of the episode (s).
    pub wall_s: f64,
}

/// A finished episode.
pub struct Episode {
    /// The attempt with its frames and plan.
    pub attempt: Attempt,
    /// The robot and world as the attempt left them.
    pub robot: SimRobot,
    /// The outcome.
    pub record: EpisodeRecord,
}

fn gt_detections(robot: &mut SimRobot, _frame: &RgbdFrame) -> ajar_core::Result<Vec<Detection>> {
    let labels = robot.current_labels();
    labels
        .objects
        .iter()
        .map(|o| {
            Ok(Detection {
                kind: o.kind,
                mask: ajar_core::mask::decode_rle(&o.mask_rle, &o.id)?,
                handle_px: o.handle_px,
                handle_orientation: o.handle_orientation,
                score: 1.0,
                id: Some(o.id.clone()),
            })
        })
        .collect()
}

/// Runs one episode on the scene generated from `seed` (calibration error, sensor noise, the
/// room's floor and its fronts' recoil all come from the seed).
pub fn run_episode(seed: u64, perception: Detections, settings: &SkillSettings) -> Result<Episode> {
    run_episode_with(seed, perception, settings, |_| {})
}

/// [`run_episode`] with a change to the simulated world before the attempt (a slippery
/// gripper, a stiffer spring): for tests and studies of one factor.
pub fn run_episode_with(
    seed: u64,
    perception: Detections,
    settings: &SkillSettings,
    change: impl FnOnce(&mut SimRobot),
) -> Result<Episode> {
    let start = Instant::now();
    let scene = generate(seed, &GenerateParams::default());
    let floor = scene.room.floor;
    let (view, calibration) =
        sample_view(&scene, seed).with_context(|| format!("placing the robot (seed {seed})"))?;
    let aimed = view
        .labels
        .target
        .clone()
        .with_context(|| format!("seed {seed}: the scene has no target"))?;
    let believed = StretchModel::builtin();
    let true_model = believed.with_calibration(&calibration)?;
    let mut robot = SimRobot::new(
        scene,
        true_model,
        believed.clone(),
        view.intrinsics.clone(),
        view.placement.base,
        view.placement.joints,
        seed,
    );
    change(&mut robot);
    let mut detect = |robot: &mut SimRobot, frame: &RgbdFrame| match perception {
        Detections::Gt2d => gt_detections(robot, frame),
        Detections::Model(detector, device) => {
            let k = &frame.intrinsics;
            Ok(ajar_detector::detections::detect_raw_frame(
                detector,
                &frame.rgb,
                k.width as usize,
                k.height as usize,
                device,
            ))
        }
    };
    let attempt = open_front(
        &mut robot,
        &believed,
        &mut detect,
        &mut |r: &mut SimRobot| Ok(r.planning_scene_in_base(3.0)),
        settings,
    );
    // Judged on the front the skill chose to open (the detection nearest the image centre):
    // beside a double door's twin, calibration error can put the other handle there.
    let chosen = attempt.target_detection.clone().unwrap_or(aimed.clone());
    let target = robot
        .scene()
        .fronts()
        .position(|(_, f)| f.id == chosen)
        .with_context(|| format!("seed {seed}: front {chosen} missing"))?;
    let (_, front) = robot
        .scene()
        .fronts()
        .nth(target)
        .context("target front missing")?;
    let kind = ajar_sim::world::articulation_kind(front);
    let target_name = front.id.clone();
    let opening = robot.physics.state[target].q;
    let door = kind != ArticulationKind::Drawer;
    let executed = attempt.waypoints_executed >= WAYPOINTS_FOR_SUCCESS;
    let success = executed && (!door || opening > DOOR_OPEN_RAD);
    let (stage, reason) = match (attempt.stage, &attempt.reason) {
        (Some(stage), reason) => (Some(stage), reason.clone()),
        (None, _) if success => (None, None),
        (None, _) => (
            Some(Stage::Pull),
            Some(format!(
                "every waypoint ran but the door opened only {:.0} degrees",
                opening.to_degrees()
            )),
        ),
    };
    let record = EpisodeRecord {
        seed,
        target: target_name,
        aimed_target: aimed,
        kind,
        floor,
        success,
        waypoints_executed: attempt.waypoints_executed,
        opening: if door { opening.to_degrees() } else { opening },
        opening_unit: if door { "deg" } else { "m" },
        stage,
        reason,
        perception: perception.kind(),
        touch_motion: attempt.touch_motion,
        contact_extension_m: attempt.contact_extension_m,
        contact_turn_deg: attempt.contact_turn_rad.map(f64::to_degrees),
        looks: attempt.looks,
        grasp_tries: attempt.grasp_tries,
        look_again_shift_m: attempt.look_again_shift_m,
        limit_violations: robot.violations.clone(),
        motion_time_s: robot.motion_time_s,
        wall_s: start.elapsed().as_secs_f64(),
    };
    Ok(Episode {
        attempt,
        robot,
        record,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gt2d(seed: u64) -> EpisodeRecord {
        run_episode(seed, Detections::Gt2d, &SkillSettings::default())
            .unwrap()
            .record
    }

    #[test]
    fn whole_attempts_stay_inside_the_robots_limits() {
        // Drawers and doors, tile, wood and carpet: every command of every stage is checked by
        // the simulated robot against joint ranges, speeds and effort thresholds.
        for seed in [3, 12, 31, 40, 57] {
            let r = gt2d(seed);
            assert!(
                r.limit_violations.is_empty(),
                "seed {seed}: {:?}",
                r.limit_violations
            );
            assert_ne!(r.stage, Some(Stage::Robot), "seed {seed}: {:?}", r.reason);
        }
    }

    #[test]
    fn a_slipping_grasp_is_a_failure_at_the_grasp_or_the_pull() {
        // Seed 5 opens its drawer (pulled along the fingers, held by friction alone) with the
        // normal gripper ...
        let normal = gt2d(5);
        assert!(
            normal.success && normal.kind == ArticulationKind::Drawer,
            "{normal:?}"
        );
        // ... and with pads that barely grip, the handle slides out: never a success.
        let slippery = run_episode_with(5, Detections::Gt2d, &SkillSettings::default(), |r| {
            r.physics.params.pad_friction = 0.02
        })
        .unwrap()
        .record;
        assert!(!slippery.success, "{slippery:?}");
        assert!(
            matches!(slippery.stage, Some(Stage::Grasp | Stage::Pull)),
            "{slippery:?}"
        );
        assert!(slippery.waypoints_executed < 7, "{slippery:?}");
        assert!(slippery.opening < normal.opening / 2.0, "{slippery:?}");
    }
}
