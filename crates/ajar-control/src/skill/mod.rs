//! One attempt at opening a front, as a pipeline of stages on a [`Skill`] value: perceive,
//! choose a stance, navigate, look again and replan, pre-grasp, touch, grasp, replan from the
//! grasp, pull. Written against [`Robot`]; the 2-D detections (the learned detector, or the
//! simulator's labels in an ablation) and the planning scene come from the caller.
//!
//! Each stage is a method with explicit inputs (what earlier stages produced) and outputs, and
//! returns `Result<_, StageFailure>`: a stage that cannot go on names itself and says why; an
//! error from the robot or the scene becomes a failure of stage `robot`. [`open_front`] runs
//! them in order and records one [`Outcome`] on the [`Attempt`]. What this module is not: the
//! motions themselves (navigation, touch and looking live in their own modules) or the
//! judgement of success (the evaluator decides whether the front opened).

use serde::{Deserialize, Serialize};

use ajar_core::{Articulation, Error, Primitive, Result, RgbdFrame};
use ajar_perception::{Detection, Lifted, MapSettings};
use ajar_planning::{Plan, PlanSettings};
use ajar_robot::{Robot, StretchModel};

use crate::comply::{ComplianceSettings, GiveRecord};
use crate::contact::{CorrectionSettings, TouchMotion};
use crate::inject::InjectedError;
use crate::navigate::NavigationSettings;
use crate::settle::SettleSettings;
use crate::timing::{Step, StepTime, Stopwatch};

mod mapping;
mod motion;
mod stages;

pub use mapping::body_spheres;
use mapping::Mapping;

pub use stages::{Approach, PreGrasp};

/// Where an attempt failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    /// No usable detection or lifting failed.
    Perception,
    /// No plan reaching 7 of 10 waypoints.
    Planning,
    /// The base could not get there.
    Navigation,
    /// Touch found nothing.
    Contact,
    /// The gripper closed on nothing.
    Grasp,
    /// The handle was lost or the front stopped following.
    Pull,
    /// The robot refused or failed a command (a driver error; in the simulator, a command
    /// outside the joint, velocity or effort limits).
    Robot,
}

/// Knobs of the skill.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SkillSettings {
    /// Navigation bounds.
    pub navigation: NavigationSettings,
    /// Touch bounds.
    pub correction: CorrectionSettings,
    /// Correct by touch (off for the ablation).
    pub contact_correction: bool,
    /// How far short of the planned grasp the arm stops before touching (m).
    pub approach_gap_m: f64,
    /// How far the hand eases back off the front after touching it, before closing (m).
    pub back_off_m: f64,
    /// How far the hand eases back after a close that reads a load, to tell a held handle
    /// (which follows) from a finger stalled on the panel (which comes free) (m).
    pub tug_m: f64,
    /// Closes tried before the grasp fails.
    pub grasp_tries: usize,
    /// Gripper angle when open / closed (rad).
    pub gripper_open: f64,
    /// Gripper angle commanded to close.
    pub gripper_closed: f64,
    /// Gripper load that means a handle is held (percent).
    pub holding_load_pct: f64,
    /// Timeout of a joint motion (s).
    pub motion_timeout_s: f64,
    /// Waiting for the joints to stop before a frame or the next increment.
    pub settle: SettleSettings,
    /// Looks (and replans) at most this often before the pre-grasp; 0 trusts odometry and the
    /// first sighting, as the authors did.
    pub max_looks: usize,
    /// Drive to the first waypoint and look again when it lies farther than this (m) ...
    pub look_again_beyond_m: f64,
    /// ... or turned more than this (rad).
    pub look_again_beyond_rad: f64,
    /// How far the hand moves per increment of the pull (m).
    pub pull_increment_m: f64,
    /// The wrist giving way to the load across the grip during the pull.
    pub compliance: ComplianceSettings,
    /// Planning (solver, arm-only ablation); navigation is fixed by the skill where it replans.
    pub planning: PlanSettings,
    /// Added to every sighting of the target (zero but in studies of error tolerance).
    pub injected: InjectedError,
    /// The attempt's own map from every look's depth, added to the caller's planning scene;
    /// `None` plans against the caller's scene alone (the simulator's truth in an ablation, or
    /// nothing).
    pub map: Option<MapSettings>,
}

impl Default for SkillSettings {
    fn default() -> Self {
        Self {
            navigation: NavigationSettings::default(),
            correction: CorrectionSettings::default(),
            contact_correction: true,
            approach_gap_m: 0.03,
            back_off_m: 0.01,
            tug_m: 0.005,
            grasp_tries: 3,
            // Inside the finger range stretch_driver clamps commands to (about -0.38..0.20).
            gripper_open: 0.2,
            gripper_closed: -0.25,
            holding_load_pct: 10.0,
            motion_timeout_s: 20.0,
            settle: SettleSettings::default(),
            pull_increment_m: 0.01,
            compliance: ComplianceSettings::default(),
            max_looks: 3,
            look_again_beyond_m: 0.05,
            look_again_beyond_rad: 0.1,
            planning: PlanSettings::default(),
            injected: InjectedError::default(),
            map: Some(MapSettings::default()),
        }
    }
}

/// Why a stage could not go on.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct StageFailure {
    /// The stage that failed.
    pub stage: Stage,
    /// Why, in words.
    pub reason: String,
}

impl StageFailure {
    /// A failure of `stage` for `reason`.
    pub fn new(stage: Stage, reason: impl Into<String>) -> Self {
        Self {
            stage,
            reason: reason.into(),
        }
    }
}

impl std::fmt::Display for StageFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:?}: {}", self.stage, self.reason)
    }
}

/// An error from the robot, or from the planning scene it was asked for, ends the attempt in
/// stage `robot` (the skill then leaves the robot still).
impl From<Error> for StageFailure {
    fn from(e: Error) -> Self {
        Self::new(Stage::Robot, e.to_string())
    }
}

/// How an attempt ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Every stage ran to its end (whether the front opened is for the evaluator to judge).
    Completed,
    /// A stage could not go on.
    Failed(StageFailure),
}

/// What happened.
#[derive(Debug, Clone, Serialize)]
pub struct Attempt {
    /// How it ended.
    pub outcome: Outcome,
    /// Waypoints executed (of the plan's).
    pub waypoints_executed: usize,
    /// The id of the detection chosen as the target (the one nearest the image centre), when
    /// the detector names its detections.
    pub target_detection: Option<String>,
    /// What the first look lifted (camera frame of the first frame), for overlays.
    #[serde(skip)]
    pub first_detections: Vec<Lifted>,
    /// Which of those was taken as the target.
    #[serde(skip)]
    pub first_target: Option<usize>,
    /// The target as first perceived (start base frame).
    #[serde(skip)]
    pub articulation: Option<Articulation>,
    /// The target as last seen before the pre-grasp, which the pull was planned from (base
    /// frame where the robot then stood).
    #[serde(skip)]
    pub planned_from: Option<Articulation>,
    /// The plan executed (frame where the robot stood after navigating).
    pub plan: Option<Plan>,
    /// What `plan` was planned against, in its frame: the caller's scene and the attempt's own
    /// map (what the planner knew, for pictures and for reading a failure).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub planned_against: Vec<Primitive>,
    /// Camera frames: before navigation, after navigation, pre-grasp, mid-pull, after the pull.
    #[serde(skip)]
    pub frames: Vec<(String, RgbdFrame)>,
    /// How touch closed the last gap (chosen from where the gripper points at pre-grasp).
    pub touch_motion: Option<TouchMotion>,
    /// Contact correction found contact after this much extension (m).
    pub contact_extension_m: Option<f64>,
    /// ... and this much base turn (rad).
    pub contact_turn_rad: Option<f64>,
    /// Looks before the pre-grasp (1 = once after navigating, 0 = none).
    pub looks: usize,
    /// Closes of the gripper it took to hold the handle.
    pub grasp_tries: usize,
    /// How far the target had moved when seen again after navigating (m).
    pub look_again_shift_m: Option<f64>,
    /// The joints that gave way to the loads across the grip during the pull: how each load
    /// answered the probe and the largest offset from the plan it took (none: compliance off,
    /// or no load answered).
    pub compliance: Vec<GiveRecord>,
    /// Time spent in each step reached, in order.
    pub timings: Vec<StepTime>,
    /// The attempt's own map when it planned last: looks taken into it and voxels that are
    /// obstacles (absent when it planned against the caller's scene alone).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub map: Option<MapRecord>,
}

/// The size of the attempt's own map.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct MapRecord {
    /// Looks integrated.
    pub looks: usize,
    /// Voxels that are obstacles.
    pub voxels: usize,
    /// Boxes the planner got from it last.
    pub boxes: usize,
}

impl Attempt {
    fn new() -> Self {
        Self {
            outcome: Outcome::Completed,
            waypoints_executed: 0,
            target_detection: None,
            first_detections: Vec::new(),
            first_target: None,
            articulation: None,
            planned_from: None,
            plan: None,
            planned_against: Vec::new(),
            frames: Vec::new(),
            touch_motion: None,
            contact_extension_m: None,
            contact_turn_rad: None,
            look_again_shift_m: None,
            looks: 0,
            grasp_tries: 0,
            compliance: Vec::new(),
            timings: Vec::new(),
            map: None,
        }
    }

    /// The failure that ended the attempt, if one did.
    pub fn failure(&self) -> Option<&StageFailure> {
        match &self.outcome {
            Outcome::Completed => None,
            Outcome::Failed(failure) => Some(failure),
        }
    }
}

/// The 2-D detections in a camera frame just taken (raw pixels).
pub type DetectFn<'a, R> = dyn FnMut(&mut R, &RgbdFrame) -> Result<Vec<Detection>> + 'a;
/// The planning scene in the robot's current base frame.
pub type SceneFn<'a, R> = dyn FnMut(&mut R) -> Result<Vec<Primitive>> + 'a;

/// One attempt under way: the robot, the model it is planned with, where detections and the
/// planning scene come from, the settings, and the attempt's record so far. Run its stages in
/// order ([`Skill::run`]), or one at a time to test a stage alone.
pub struct Skill<'a, R: Robot> {
    robot: &'a mut R,
    model: &'a StretchModel,
    detect: &'a mut DetectFn<'a, R>,
    scene: &'a mut SceneFn<'a, R>,
    settings: &'a SkillSettings,
    attempt: Attempt,
    watch: Stopwatch,
    mapping: Option<Mapping>,
}

/// One attempt. `detect` returns the 2-D detections in a camera frame just taken (raw pixels);
/// `scene` the planning scene in the robot's current base frame. A failing stage ends the
/// attempt with its stage and reason; so does an error from the robot (stage `robot`), keeping
/// what was done.
pub fn open_front<'a, R: Robot>(
    robot: &'a mut R,
    model: &'a StretchModel,
    detect: &'a mut DetectFn<'a, R>,
    scene: &'a mut SceneFn<'a, R>,
    settings: &'a SkillSettings,
) -> Attempt {
    let mut skill = Skill::new(robot, model, detect, scene, settings);
    let result = skill.run();
    skill.finish(result)
}

impl<'a, R: Robot> Skill<'a, R> {
    /// A new attempt; its clock starts now, in the perceive step.
    pub fn new(
        robot: &'a mut R,
        model: &'a StretchModel,
        detect: &'a mut DetectFn<'a, R>,
        scene: &'a mut SceneFn<'a, R>,
        settings: &'a SkillSettings,
    ) -> Self {
        let watch = Stopwatch::start(robot, Step::Perceive);
        Self {
            robot,
            model,
            detect,
            scene,
            settings,
            attempt: Attempt::new(),
            watch,
            mapping: settings.map.map(Mapping::new),
        }
    }

    /// Every stage in order, each fed what the ones before produced.
    pub fn run(&mut self) -> std::result::Result<(), StageFailure> {
        // Position mode before anything moves (a driver left in navigation mode refuses joint
        // goals), and a homed robot.
        self.robot.prepare()?;
        let target = self.perceive()?;
        let stance = self.choose_stance(&target)?;
        self.navigate(&stance)?;
        let approach = self.look_again(&target, &stance)?;
        let pre_grasp = self.pre_grasp(&approach.waypoints)?;
        self.touch(&pre_grasp)?;
        self.grasp(&pre_grasp)?;
        let waypoints = self.replan_from_grasp(&approach, &pre_grasp)?;
        self.pull(&waypoints, &pre_grasp)
    }

    /// The record so far.
    pub fn attempt(&self) -> &Attempt {
        &self.attempt
    }

    /// The robot, between stages.
    pub fn robot(&mut self) -> &mut R {
        self.robot
    }

    /// Ends the attempt with `result`: stops the clock, and after a robot error leaves the robot
    /// still.
    pub fn finish(self, result: std::result::Result<(), StageFailure>) -> Attempt {
        let Self {
            robot,
            watch,
            mut attempt,
            ..
        } = self;
        watch.finish(robot, &mut attempt.timings);
        if let Err(failure) = result {
            if failure.stage == Stage::Robot {
                // A second error here has nothing left to report to.
                let _ = robot.stop();
            }
            attempt.outcome = Outcome::Failed(failure);
        }
        attempt
    }
}
