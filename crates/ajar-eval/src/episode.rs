//! One simulated episode: a scene under a condition, the robot placed facing a front, one
//! attempt of the skill, the outcome judged from the simulator's joint, and what perception got
//! wrong judged from the simulator's truth.

use std::time::Instant;

use anyhow::{Context, Result};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};

use ajar_control::{open_front, Attempt, InjectedError, Stage, StepTime, TouchMotion};
use ajar_core::{Articulation, ArticulationKind, RgbdFrame};
use ajar_perception::Detection;
use ajar_robot::StretchModel;
use ajar_sim::{
    front_truths, initial_joints, sample_view_with, FloorType, FrontTruth, SensorNoise, SimRobot,
    SimRobotSetup, ViewOptions,
};

use crate::condition::{Condition, Injection, Perception, PlanningScene};
use crate::suite::EpisodeSpec;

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

/// What a record written before `closed_at_start` existed says: every front started shut.
fn started_closed() -> bool {
    true
}

/// A door opened past this counts as open (the paper's criterion).
pub(crate) const DOOR_OPEN_RAD: f64 = 60.0 * std::f64::consts::PI / 180.0;
/// A drawer out this far counts as open (m): 70% of the 0.21 m the 7th waypoint asks, the rest
/// being the grasp's give; a grasp that held to the 7th waypoint always gets there.
pub(crate) const DRAWER_OPEN_M: f64 = 0.15;
/// Waypoints that must be executed for a success (of 10).
pub(crate) const WAYPOINTS_FOR_SUCCESS: usize = 7;
/// A handle first believed farther than this from the truth (m) is a perception error (seen
/// from 1.5 m through a typical calibration error, a correct detection is 2-8 cm off; looking
/// again after navigating and touch take that out) ...
pub(crate) const HANDLE_ERROR_LIMIT_M: f64 = 0.1;
/// ... and so is a door radius off by more than this (m).
pub(crate) const RADIUS_ERROR_LIMIT_M: f64 = 0.1;

/// How what the skill believed of its target compares with the simulator's truth: the handle's
/// position as first seen (in the frame where the robot started, where the truth is known), the
/// type, handle orientation and radius as last seen before the pull was planned (a second look
/// may have put right what the first got wrong).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeliefCheck {
    /// The articulation type was right.
    pub kind_correct: bool,
    /// The handle orientation was right.
    pub orientation_correct: bool,
    /// Distance from the believed handle to the true one (m).
    pub handle_error_m: f64,
    /// Believed minus true radius (m), for doors believed and true.
    pub radius_error_m: Option<f64>,
    /// Angle between the believed and the true outward normal (degrees).
    pub normal_error_deg: f64,
}

impl BeliefCheck {
    /// Whether perception was wrong enough to explain a failure.
    pub fn wrong(&self) -> bool {
        !self.kind_correct
            || !self.orientation_correct
            || self.handle_error_m > HANDLE_ERROR_LIMIT_M
            || self
                .radius_error_m
                .is_some_and(|e| e.abs() > RADIUS_ERROR_LIMIT_M)
    }
}

/// The root cause of a failure: the stage at fault, [`Stage::Perception`] whenever what the
/// skill believed of its target was wrong ([`BeliefCheck::wrong`]), whatever stage then failed.
pub(crate) fn root_cause(stage: Stage, belief: Option<&BeliefCheck>) -> Stage {
    if belief.is_some_and(BeliefCheck::wrong) {
        Stage::Perception
    } else {
        stage
    }
}

/// What one episode did: a line of `episodes.jsonl`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EpisodeRecord {
    /// Position in the run (spec-major over the injected errors); shards keep it.
    pub index: usize,
    /// The suite's episode id (with the injected errors, when swept).
    pub id: String,
    /// The spec's id.
    pub object: String,
    /// Episode seed.
    pub seed: u64,
    /// Kind of place.
    pub environment: String,
    /// Where the scene came from.
    pub source: String,
    /// The front the robot pulled: the one held at the end, else the one that moved most, else
    /// the aimed one.
    pub target: String,
    /// The front the robot was placed facing (its head aimed at that handle), and is judged on.
    pub aimed_target: String,
    /// The aimed front's articulation type.
    pub kind: ArticulationKind,
    /// The floor the base drove on.
    pub floor: FloorType,
    /// Injected radius error (m).
    pub radius_error_m: f64,
    /// Injected handle position error (m).
    pub handle_error_m: f64,
    /// At least 7 waypoints executed, and the aimed front open: a door past 60 degrees, a
    /// drawer out 0.15 m (ours: stricter than the paper's for drawers), closed at the start.
    pub success: bool,
    /// The paper's rule: at least 7 waypoints executed and a door past 60 degrees (a drawer
    /// needs no distance), closed at the start. Records written before it lack it (false).
    #[serde(default)]
    pub success_paper_rule: bool,
    /// The aimed front was closed at the start (within 1 cm or 2 degrees); one that was not is
    /// reported and no success. Records written before it lack it (true: fronts started shut).
    #[serde(default = "started_closed")]
    pub closed_at_start: bool,
    /// The aimed front's opening at the start (m or degrees, as `opening`).
    #[serde(default)]
    pub opening_at_start: f64,
    /// Waypoints executed (of 10).
    pub waypoints_executed: usize,
    /// The aimed front's final opening from the simulator's joint (m for drawers, degrees for
    /// doors).
    pub opening: f64,
    /// `m` or `deg`.
    pub opening_unit: String,
    /// Where it failed (`None` for a success): the skill's stage; `perception` when every
    /// waypoint ran on another front than the aimed one; `pull` when every waypoint ran but the
    /// front did not open far enough.
    pub stage: Option<Stage>,
    /// Why it failed, by root cause (see [`root_cause`]).
    pub cause: Option<Stage>,
    /// Why it failed, in words, or what ended a success after the 7th waypoint.
    pub reason: Option<String>,
    /// Where the detections came from.
    pub perception: Perception,
    /// What the skill first believed of its target, against the truth (`None` when nothing
    /// was perceived).
    pub belief: Option<BeliefCheck>,
    /// How touch closed the last gap: by extending the arm or turning the base.
    pub touch_motion: Option<TouchMotion>,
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
    /// The robot's own map when it planned last (looks, obstacle voxels, boxes); absent when
    /// the planner got the simulator's truth or nothing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub map: Option<ajar_control::MapRecord>,
    /// Collisions: a robot link that started pressing past 10 N on something other than what the
    /// gripper works on (fixed geometry, or any front for a link other than the gripper's), and
    /// the base stopped by a wall, a unit or an open front; in words, in time order. Records
    /// written before they were counted lack them.
    #[serde(default)]
    pub collisions: Vec<String>,
    /// Commands the simulated robot refused as outside its limits.
    pub limit_violations: Vec<String>,
    /// Simulated motion time (s).
    pub motion_time_s: f64,
    /// Time per step (wall and simulated).
    pub timings: Vec<StepTime>,
    /// Wall time of the episode (s); the only field that differs between two runs.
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
                mask: ajar_core::decode_rle(&o.mask_rle, &o.id)?,
                handle_px: o.handle_px,
                handle_orientation: o.handle_orientation,
                score: 1.0,
                id: Some(o.id.clone()),
            })
        })
        .collect()
}

/// The direction of an injected handle error, in the handle frame: uniform on the sphere, from
/// the episode's seed (the same for every magnitude of a sweep).
pub(crate) fn handle_error_direction(seed: u64) -> Vector3<f64> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x6861_6e64_6c65);
    let z: f64 = rng.random_range(-1.0..1.0);
    let phi: f64 = rng.random_range(0.0..std::f64::consts::TAU);
    let r = (1.0 - z * z).sqrt();
    Vector3::new(r * phi.cos(), r * phi.sin(), z)
}

/// `believed` (start base frame) against the truth (room frame), the robot having started at
/// `start` in the room.
fn check_belief(
    first: &Articulation,
    last: &Articulation,
    truth: &FrontTruth,
    start: &ajar_core::BasePose,
) -> BeliefCheck {
    let believed = last;
    let base_from_room = start.world_from_base().inverse();
    let handle = base_from_room * truth.handle_room;
    let normal = base_from_room.rotation * truth.normal_room;
    let orientation_correct = match (truth.handle_orientation, believed.handle_orientation) {
        (Some(t), b) => t == b,
        (None, _) => true,
    };
    let radius_error_m = match (believed.radius, truth.radius) {
        (Some(b), Some(t)) if believed.kind == truth.kind => Some(b - t),
        _ => None,
    };
    BeliefCheck {
        kind_correct: believed.kind == truth.kind,
        orientation_correct,
        handle_error_m: (first.handle_position - handle).norm(),
        radius_error_m,
        normal_error_deg: first
            .surface_normal
            .dot(&normal)
            .clamp(-1.0, 1.0)
            .acos()
            .to_degrees(),
    }
}

/// Whether a front of `kind` at joint value `q` (m or rad) counts as opened.
pub(crate) fn is_open(kind: ArticulationKind, q: f64) -> bool {
    match kind {
        ArticulationKind::Drawer => q >= DRAWER_OPEN_M,
        _ => q > DOOR_OPEN_RAD,
    }
}

/// A front within this of its closed stop at the start counts as closed: 1 cm for a drawer,
/// 2 degrees for a door.
const CLOSED_DRAWER_M: f64 = 0.01;
const CLOSED_DOOR_RAD: f64 = 2.0 * std::f64::consts::PI / 180.0;

/// How one episode is judged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Judgement {
    /// The front was closed when the attempt began (else it is reported, not judged).
    pub closed_at_start: bool,
    /// The paper's rule: at least 7 of 10 waypoints executed, and a door past 60 degrees.
    pub paper: bool,
    /// Ours: the paper's, and a drawer out 0.15 m as well.
    pub ours: bool,
}

/// Judges a front of `kind` that was at `start` and ended at `end` (m or rad) after
/// `executed` waypoints. A front open at the start is no success under either rule.
pub(crate) fn judge(kind: ArticulationKind, start: f64, end: f64, executed: usize) -> Judgement {
    let closed_at_start = match kind {
        ArticulationKind::Drawer => start.abs() <= CLOSED_DRAWER_M,
        _ => start.abs() <= CLOSED_DOOR_RAD,
    };
    let waypoints = executed >= WAYPOINTS_FOR_SUCCESS;
    let paper = closed_at_start
        && waypoints
        && match kind {
            ArticulationKind::Drawer => true,
            _ => end > DOOR_OPEN_RAD,
        };
    Judgement {
        closed_at_start,
        paper,
        ours: closed_at_start && waypoints && is_open(kind, end),
    }
}

/// The front moved farthest, in units of its opening bar, if any moved past a tenth of it.
fn most_moved(kinds: &[ArticulationKind], openings: &[f64]) -> Option<usize> {
    let bar = |kind: ArticulationKind| match kind {
        ArticulationKind::Drawer => DRAWER_OPEN_M,
        _ => DOOR_OPEN_RAD,
    };
    kinds
        .iter()
        .zip(openings)
        .map(|(&kind, &q)| q / bar(kind))
        .enumerate()
        .filter(|&(_, moved)| moved > 0.1)
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i)
}

/// What one run of an episode is: its spec, its place in the run and the errors injected.
#[derive(Debug, Clone, Copy)]
pub struct EpisodeRun<'a> {
    /// The spec.
    pub spec: &'a EpisodeSpec,
    /// Position in the run.
    pub index: usize,
    /// The injected errors.
    pub injection: Injection,
    /// Whether the run sweeps errors (then ids carry them).
    pub swept: bool,
}

/// Runs one episode under `condition`.
pub fn run_episode(
    run: &EpisodeRun,
    condition: &Condition,
    perception: Detections,
) -> Result<Episode> {
    run_episode_with(run, condition, perception, |_| {})
}

/// An episode's world before the attempt: the simulated robot placed facing its front.
pub struct World {
    /// The simulated Stretch in its room.
    pub robot: SimRobot,
    /// The model the robot believes it is (the nominal one; the true one carries the
    /// calibration error).
    pub believed: StretchModel,
    /// The front the robot faces.
    pub aimed: String,
    /// Every front's truth at the start.
    pub truths: Vec<FrontTruth>,
    /// Where the robot started in the room.
    pub start: ajar_core::BasePose,
}

/// Builds the world of `run` under `condition`: the scene with the condition applied, the
/// robot placed (and its calibration error and sensor drawn) from the episode's seed.
pub fn prepare(run: &EpisodeRun, condition: &Condition) -> Result<World> {
    prepare_with_model(run, condition, StretchModel::builtin())
}

/// [`prepare`] with the robot built from `believed` (a robot's own URDF, say one without the
/// dex wrist) instead of the built-in model: the true robot is `believed` off by the seed's
/// calibration error.
pub fn prepare_with_model(
    run: &EpisodeRun,
    condition: &Condition,
    believed: StretchModel,
) -> Result<World> {
    let spec = run.spec;
    let seed = spec.seed;
    let mut scene = spec.scene.build();
    condition.apply_to_scene(&mut scene);
    let target = match &spec.target {
        Some(id) => Some(
            scene
                .fronts()
                .position(|(_, f)| &f.id == id)
                .with_context(|| format!("{}: the scene has no front {id}", spec.id))?,
        ),
        None => None,
    };
    // The episode's camera is a unit of its own (its depth scale error drawn from the seed);
    // the condition scales everything the depth sensor does.
    let unit = SensorNoise::d435_unit(seed);
    let noise = SensorNoise {
        depth_noise: unit.depth_noise * condition.depth_noise,
        holes: unit.holes * condition.depth_noise,
        flying_pixels: unit.flying_pixels * condition.depth_noise,
        depth_scale_error: unit.depth_scale_error * condition.depth_noise,
        ..unit
    };
    let options = ViewOptions {
        target,
        placement: spec.placement,
        calibration_level: condition.calibration_error,
        noise,
    };
    let (view, calibration) = sample_view_with(&scene, seed, &options)
        .with_context(|| format!("{}: placing the robot (seed {seed})", spec.id))?;
    let aimed = view
        .labels
        .target
        .clone()
        .with_context(|| format!("{}: the scene has no target", spec.id))?;
    let true_model = believed.with_calibration(&calibration)?;
    let truths = front_truths(&scene, &initial_joints(&scene));
    let mut robot = SimRobot::new(SimRobotSetup {
        scene,
        true_model,
        believed_model: believed.clone(),
        intrinsics: view.intrinsics.clone(),
        base_in_room: view.placement.base,
        joints: view.placement.joints,
        seed,
    });
    robot.noise = noise;
    robot.driver = condition.driver;
    Ok(World {
        robot,
        believed,
        aimed,
        truths,
        start: view.placement.base,
    })
}

/// [`run_episode`] with a change to the simulated world before the attempt (a slippery
/// gripper, a stiffer spring): for tests and studies of one factor.
pub fn run_episode_with(
    run: &EpisodeRun,
    condition: &Condition,
    perception: Detections,
    change: impl FnOnce(&mut SimRobot),
) -> Result<Episode> {
    let start = Instant::now();
    let spec = run.spec;
    let seed = spec.seed;
    let World {
        mut robot,
        believed,
        aimed,
        truths,
        start: start_pose,
    } = prepare(run, condition)?;
    let floor = robot.scene().room.floor;
    change(&mut robot);
    let mut detect = |robot: &mut SimRobot, frame: &RgbdFrame| match perception {
        Detections::Gt2d => gt_detections(robot, frame),
        Detections::Model(detector, device) => {
            let k = &frame.intrinsics;
            Ok(ajar_detector::detect_raw_frame(
                detector,
                &frame.rgb,
                k.width as usize,
                k.height as usize,
                device,
            ))
        }
    };
    let injected = InjectedError {
        radius_m: run.injection.radius_error_m,
        handle_offset_m: handle_error_direction(seed) * run.injection.handle_error_m,
    };
    let settings = condition.skill_settings(injected);
    let attempt = open_front(
        &mut robot,
        &believed,
        &mut detect,
        // The truth only in its ablation; else the skill plans against its own map (or nothing).
        &mut |r: &mut SimRobot| {
            Ok(if condition.scene == PlanningScene::Truth {
                r.planning_scene_in_base(3.0)
            } else {
                Vec::new()
            })
        },
        &settings,
    );
    // Judged on the front the robot was placed facing, as a person pointing at it would judge.
    // The front it pulled is the one the gripper holds at the end (else the one that moved
    // most): a look that settles on a neighbour opens the wrong drawer, which is no success.
    let fronts: Vec<ArticulationKind> = robot
        .scene()
        .fronts()
        .map(|(_, f)| ajar_sim::articulation_kind(f))
        .collect();
    let openings: Vec<f64> = robot.physics.state.iter().map(|s| s.q).collect();
    let aimed_index = truths
        .iter()
        .position(|t| t.id == aimed)
        .with_context(|| format!("{}: front {aimed} missing", spec.id))?;
    let pulled = robot
        .physics
        .grasp
        .map(|g| g.front)
        .or_else(|| most_moved(&fronts, &openings))
        .unwrap_or(aimed_index);
    let kind = fronts[aimed_index];
    let opening = openings[aimed_index];
    let door = kind != ArticulationKind::Drawer;
    let opening_at_start = truths[aimed_index].joint;
    let judged = judge(kind, opening_at_start, opening, attempt.waypoints_executed);
    let success = judged.ours;
    let failure = attempt.failure();
    let (stage, reason) = match (failure.map(|f| f.stage), failure.map(|f| f.reason.clone())) {
        // Past 7 waypoints the skill may still stop early (a slip at the 9th): a success.
        (_, reason) if success => (None, reason),
        (stage, _) if !judged.closed_at_start => (
            stage,
            Some(format!(
                "not judged: the front was open {} at the start",
                if door {
                    format!("{:.0} degrees", opening_at_start.to_degrees())
                } else {
                    format!("{opening_at_start:.2} m")
                }
            )),
        ),
        (Some(stage), reason) => (Some(stage), reason),
        (None, _) if pulled != aimed_index => (
            Some(Stage::Perception),
            Some(format!(
                "every waypoint ran, on {} rather than the target {aimed}",
                truths[pulled].id
            )),
        ),
        (None, _) => (
            Some(Stage::Pull),
            Some(if door {
                format!(
                    "every waypoint ran but the door opened only {:.0} degrees",
                    opening.to_degrees()
                )
            } else {
                format!("every waypoint ran but the drawer came out only {opening:.2} m")
            }),
        ),
    };
    let belief = attempt.articulation.as_ref().map(|first| {
        let last = attempt.planned_from.as_ref().unwrap_or(first);
        check_belief(first, last, &truths[aimed_index], &start_pose)
    });
    let cause = stage.map(|stage| root_cause(stage, belief.as_ref()));
    let id = if run.swept {
        // Centimetres to 0.1 mm (`validate` keeps swept values that far apart): 2.5, not 3.
        let cm = |m: f64| (m * 1e4).round() / 100.0;
        format!(
            "{}-r{}cm-h{}cm",
            spec.id,
            cm(run.injection.radius_error_m),
            cm(run.injection.handle_error_m)
        )
    } else {
        spec.id.clone()
    };
    let record = EpisodeRecord {
        index: run.index,
        id,
        object: spec.id.clone(),
        seed,
        environment: spec.environment.clone(),
        source: spec.source.clone(),
        target: truths[pulled].id.clone(),
        aimed_target: aimed,
        kind,
        floor,
        radius_error_m: run.injection.radius_error_m,
        handle_error_m: run.injection.handle_error_m,
        success,
        success_paper_rule: judged.paper,
        closed_at_start: judged.closed_at_start,
        opening_at_start: if door {
            opening_at_start.to_degrees()
        } else {
            opening_at_start
        },
        waypoints_executed: attempt.waypoints_executed,
        opening: if door { opening.to_degrees() } else { opening },
        opening_unit: if door { "deg" } else { "m" }.into(),
        stage,
        cause,
        reason,
        perception: perception.kind(),
        belief,
        touch_motion: attempt.touch_motion,
        contact_extension_m: attempt.contact_extension_m,
        contact_turn_deg: attempt.contact_turn_rad.map(f64::to_degrees),
        looks: attempt.looks,
        grasp_tries: attempt.grasp_tries,
        look_again_shift_m: attempt.look_again_shift_m,
        map: attempt.map,
        collisions: robot
            .physics
            .collisions
            .iter()
            .map(|c| {
                let what = match c.touched {
                    ajar_sim::Touched::Fixed => "fixed geometry".to_string(),
                    ajar_sim::Touched::Front(i) => truths
                        .get(i)
                        .map_or_else(|| format!("front {i}"), |t| t.id.clone()),
                };
                format!(
                    "{:.1} s: {} against {what} ({:.0} N)",
                    c.time_s, c.link, c.force_n
                )
            })
            .collect(),
        limit_violations: robot.violations.clone(),
        motion_time_s: robot.motion_time_s,
        timings: attempt.timings.clone(),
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
    use crate::suite::{DemoEpisode, Suite};

    fn gt2d_condition() -> Condition {
        Condition {
            perception: Perception::Gt2d,
            model: None,
            ..Condition::default()
        }
    }

    fn gt2d(seed: u64) -> EpisodeRecord {
        let demo = DemoEpisode::of_seed(seed).unwrap();
        run_episode(&demo.run(), &gt2d_condition(), Detections::Gt2d)
            .unwrap()
            .record
    }

    #[test]
    fn the_papers_rule_and_ours_judge_drawers_doors_and_fronts_open_at_the_start() {
        use ArticulationKind::*;
        let deg = |d: f64| d.to_radians();
        // A drawer: the paper needs 7 waypoints; ours also 0.15 m out.
        let j = judge(Drawer, 0.0, 0.10, 7);
        assert!(j.paper && !j.ours && j.closed_at_start);
        let j = judge(Drawer, 0.0, 0.15, 7);
        assert!(j.paper && j.ours);
        assert!(!judge(Drawer, 0.0, 0.30, 6).paper);
        // A door: both need more than 60 degrees.
        let j = judge(LeftHinged, 0.0, deg(59.0), 10);
        assert!(!j.paper && !j.ours);
        let j = judge(RightHinged, deg(1.0), deg(61.0), 7);
        assert!(j.paper && j.ours && j.closed_at_start);
        // Open at the start: reported, never a success.
        let j = judge(LeftHinged, deg(10.0), deg(90.0), 10);
        assert!(!j.closed_at_start && !j.paper && !j.ours);
        let j = judge(Drawer, 0.05, 0.30, 10);
        assert!(!j.closed_at_start && !j.ours);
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
            // Every step reached is timed, in order, on both clocks; a pull takes a while.
            assert_eq!(r.timings[0].step, ajar_control::Step::Perceive);
            assert!(
                r.timings.windows(2).all(|w| w[0].step < w[1].step),
                "{:?}",
                r.timings
            );
            assert!(r
                .timings
                .iter()
                .all(|t| t.robot_s.is_some_and(|s| s >= 0.0)));
            if r.waypoints_executed >= WAYPOINTS_FOR_SUCCESS {
                let pull = r.timings.last().unwrap();
                assert_eq!(pull.step, ajar_control::Step::Pull);
                assert!(pull.robot_s.unwrap() > 1.0, "seed {seed}: {pull:?}");
            }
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
        let belief = normal.belief.clone().unwrap();
        assert!(!belief.wrong(), "{belief:?}");
        // ... and with pads that barely grip, the handle slides out: never a success.
        let demo = DemoEpisode::of_seed(5).unwrap();
        let slippery = run_episode_with(&demo.run(), &gt2d_condition(), Detections::Gt2d, |r| {
            r.physics.params.pad_friction = 0.02
        })
        .unwrap()
        .record;
        assert!(!slippery.success, "{slippery:?}");
        assert!(
            matches!(slippery.stage, Some(Stage::Grasp | Stage::Pull)),
            "{slippery:?}"
        );
        assert_eq!(slippery.cause.map(|c| c != Stage::Perception), Some(true));
        assert!(slippery.waypoints_executed < 7, "{slippery:?}");
        assert!(slippery.opening < normal.opening / 2.0, "{slippery:?}");
    }

    #[test]
    fn an_injected_handle_error_shows_in_the_belief_check() {
        let suite = Suite::build("large", Some(1), Some(5)).unwrap();
        let run = EpisodeRun {
            spec: &suite.specs[0],
            index: 0,
            injection: Injection {
                radius_error_m: 0.0,
                handle_error_m: 0.2,
            },
            swept: true,
        };
        let r = run_episode(&run, &gt2d_condition(), Detections::Gt2d)
            .unwrap()
            .record;
        let belief = r.belief.clone().unwrap();
        // 20 cm were added to perception's own error (a few centimetres, more at the first
        // look's range under the head's calibration error): the two add as vectors, so the
        // error seen lies within the own error of 20 cm.
        let own = run_episode(
            &EpisodeRun {
                injection: Injection::default(),
                ..run
            },
            &gt2d_condition(),
            Detections::Gt2d,
        )
        .unwrap()
        .record
        .belief
        .unwrap()
        .handle_error_m;
        assert!(own < 0.1, "perception's own error {own}");
        assert!(
            (belief.handle_error_m - 0.2).abs() <= own + 1e-6,
            "{belief:?}, own error {own}"
        );
        assert!(belief.wrong());
        assert_eq!(r.id, "seed-5-r0cm-h20cm");
        if !r.success {
            assert_eq!(r.cause, Some(Stage::Perception), "{r:?}");
        }
    }

    #[test]
    fn handle_error_directions_are_unit_and_seeded() {
        for seed in 0..50 {
            let d = handle_error_direction(seed);
            assert!((d.norm() - 1.0).abs() < 1e-12);
            assert_eq!(d, handle_error_direction(seed));
        }
        assert_ne!(handle_error_direction(1), handle_error_direction(2));
    }
}
